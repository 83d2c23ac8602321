# rbfvol tools: rbftools (scene generators, particle files of every format
# through one loader, colour maps, JSON scene files, image output through
# rbfvol_image), rbfrender, rbfbench, rbfload. Needs rbfvol_io (lib/io).
#
# cJSON is found through pkg-config (image output: lib/image, rbfvol_image).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)

add_library(rbftools STATIC
  rbft_error.c
  cli_parse.c
  analysis_options.c
  paths.c
  camera_orbit.c
  tfn_from_data.c
  frame_sequence.c
  mp4_check.c
  legend.c
  legend_text.c
  overlay_scale.c
  overlay_axes.c
  option_checks.c
  param_options.c
  scenes.c
  raw_particles.c
  particle_file.c
  tfn_colormap.c
  scene_file_desc.c
  scene_file_merge.c
  scene_file_values.c
  scene_file_read.c
  scene_file_read_render.c
  scene_file_write.c
  scene_layers.c)
target_include_directories(rbftools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rbftools
  PUBLIC rbfvol rbfvol_io rbfvol_image # rbfvol_image brings lib/commit (commit_file.h)
  PRIVATE PkgConfig::CJSON m)
# Legend text through cairo (libcairo2-dev; the font from fonts-dejavu-core) when
# found; otherwise the built-in 3x5 pixel font (tools/legend_text.h). The scale
# bar and axes triad (overlay_*.c) need cairo: without it rbfrender refuses them.
option(RBFVOL_LEGEND_CAIRO "legend text with cairo when it is found" ON)
if(RBFVOL_LEGEND_CAIRO)
  pkg_check_modules(CAIRO IMPORTED_TARGET cairo)
endif()
if(CAIRO_FOUND)
  target_link_libraries(rbftools PRIVATE PkgConfig::CAIRO)
  target_compile_definitions(rbftools PRIVATE RBFT_HAVE_CAIRO=1)
  message(STATUS "rbftools: legend text with cairo ${CAIRO_VERSION}")
else()
  message(STATUS "rbftools: cairo not found, legend text in the 3x5 pixel font")
endif()

add_executable(rbfrender rbfrender.c rbfrender_args.c rbfrender_checks.c rbfrender_load.c
  rbfrender_frames.c rbfrender_trajectory.c rbfrender_image.c rbfrender_report.c
  projection_image.c)
target_link_libraries(rbfrender PRIVATE rbftools rbfvol Threads::Threads m)
# rbfrender-mpi: rbfrender's single-frame render over MPI ranks
# (docs/distributed.md), only where librbfvol_mpi is built.
if(TARGET rbfvol_mpi)
  add_executable(rbfrender-mpi rbfrender_mpi.c rbfrender_mpi_options.c)
  target_link_libraries(rbfrender-mpi PRIVATE rbftools rbfvol_mpi rbfvol m)
endif()
# rbfload (owned by the io engineer).
include(${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists-io.cmake)
# rbfview (owned by the viewer engineer).
include(${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists-viewer.cmake)

# ---- rbfbench (owned by another engineer: edit this block freely) ----------
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/rbfbench.c)
  add_executable(rbfbench rbfbench.c rbfbench_options.c rbfbench_scene.c rbfbench_run.c
    rbfbench_report.c rbfbench_json_csv.c rbfbench_machine.c bench_variants.c bench_subset.c)
  target_link_libraries(rbfbench PRIVATE rbftools rbfvol Threads::Threads m)
endif()
# ---- end rbfbench -----------------------------------------------------------
