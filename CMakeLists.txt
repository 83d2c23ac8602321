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
# librbfvol_mpi (include/rbfvol_mpi.h, docs/distributed.md): AUTO builds it when
# CMake finds an MPI C library, ON requires one, OFF never builds it. The core
# librbfvol never links MPI.
set(RBFVOL_MPI AUTO CACHE STRING "Build librbfvol_mpi: AUTO (if MPI is found), ON or OFF")
set_property(CACHE RBFVOL_MPI PROPERTY STRINGS AUTO ON OFF)

add_compile_options(-Wall -Wextra -Werror)
if(RBFVOL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(embree 3 REQUIRED)

add_subdirectory(lib)
if(NOT RBFVOL_MPI STREQUAL "OFF")
  if(RBFVOL_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS C)
  else()
    find_package(MPI COMPONENTS C)
  endif()
  if(MPI_C_FOUND)
    add_subdirectory(lib/mpi)
  else()
    message(STATUS "rbfvol: MPI not found, librbfvol_mpi and its tests are not built")
  endif()
endif()
if(RBFVOL_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(RBFVOL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Install rules, CMake package, pkg-config, shared libraries, version header.
include(cmake/rbfvol_package.cmake)
