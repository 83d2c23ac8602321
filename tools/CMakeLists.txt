# rbfvol tools: rbftools (scene generators, raw particle files, JSON scene
# files, image output through OpenImageIO), rbfrender, rbfbench.
#
# Debian bookworm's OpenImageIO CMake package config is broken, so both
# OpenImageIO and cJSON are found through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)

add_library(rbftools STATIC
  rbft_error.c
  scenes.c
  raw_particles.c
  scene_file.c
  image_io.cpp)
target_include_directories(rbftools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rbftools
  PUBLIC rbfvol
  PRIVATE PkgConfig::CJSON PkgConfig::OIIO m)

# ---- io library (lib/io/CMakeLists.txt, another engineer) -------------------
# When the readers of real particle formats exist, rbfrender --file uses them
# for any --format other than "raw".
set(RBFTOOLS_HAVE_IO OFF)
if(TARGET rbfvol_io)
  set(RBFTOOLS_HAVE_IO ON)
endif()

add_executable(rbfrender rbfrender.c)
target_link_libraries(rbfrender PRIVATE rbftools rbfvol Threads::Threads m)
if(RBFTOOLS_HAVE_IO)
  target_link_libraries(rbfrender PRIVATE rbfvol_io)
  target_compile_definitions(rbfrender PRIVATE RBFVOL_HAVE_IO=1)
  # rbfload and friends (owned by the io engineer).
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists-io.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists-io.cmake)
  endif()
endif()

# ---- rbfbench (owned by another engineer: edit this block freely) ----------
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/rbfbench.c)
  add_executable(rbfbench rbfbench.c)
  target_link_libraries(rbfbench PRIVATE rbftools rbfvol Threads::Threads m)
endif()
# ---- end rbfbench -----------------------------------------------------------
