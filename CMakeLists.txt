cmake_minimum_required(VERSION 3.18)
project(rbfvol VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RBFVOL_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(RBFVOL_BUILD_TESTS "Build the CMocka tests" ON)
option(RBFVOL_BUILD_TOOLS "Build rbfrender and rbfbench (needs OpenImageIO)" ON)

add_compile_options(-Wall -Wextra -Werror)
if(RBFVOL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(embree 3 REQUIRED)

add_subdirectory(lib)
if(RBFVOL_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(RBFVOL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Install rules, CMake package, pkg-config, shared libraries, version header.
include(cmake/rbfvol_package.cmake)
