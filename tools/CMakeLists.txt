# rbfvol tools, one folder per program over a shared layer (docs/architecture.md):
#   common/         rbftools: the render description (options, scene files and their
#                   layering), particle files of every format through one loader,
#                   scene generators, colour maps, legend and overlays, image output
#   rbfrender/      the batch renderer          rbfrender_mpi/  the same over MPI ranks
#   rbfbench/       the benchmark               rbfview/        the SDL2 viewer
#   rbfload/        the loader benchmark        scripts/        set-up, tests, demo, benchmarks
# Every program is written to build/tools/. Needs rbfvol_io (lib/io).
#
# cJSON is found through pkg-config (image output: lib/image, rbfvol_image).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)

add_library(rbftools STATIC
  common/analysis_options.c
  common/attribute_magnitude.c
  common/attribute_scale.c
  common/camera_orbit.c
  common/cli_parse.c
  common/frame_sequence.c
  common/legend.c
  common/legend_text.c
  common/mp4_check.c
  common/option_checks.c
  common/overlay_axes.c
  common/overlay_cell.c
  common/overlay_scale.c
  common/param_options.c
  common/particle_file.c
  common/particle_trajectory.c
  common/paths.c
  common/raw_particles.c
  common/rbft_error.c
  common/scene_file_desc.c
  common/scene_file_merge.c
  common/scene_file_read.c
  common/scene_file_read_render.c
  common/scene_file_values.c
  common/scene_file_write.c
  common/scene_layers.c
  common/scenes.c
  common/tfn_colormap.c
  common/tfn_from_data.c)
target_include_directories(rbftools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(rbftools
  PUBLIC rbfvol rbfvol_io rbfvol_image # rbfvol_image brings lib/commit (commit_file.h)
  PRIVATE PkgConfig::CJSON m)
# Legend text through cairo (libcairo2-dev; the font from fonts-dejavu-core) when
# found; otherwise the built-in 3x5 pixel font (common/legend_text.h). The scale
# bar and axes triad (common/overlay_*.c) need cairo: without it rbfrender refuses them.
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

add_executable(rbfrender rbfrender/projection_image.c
    rbfrender/rbfrender.c
    rbfrender/rbfrender_args.c
    rbfrender/rbfrender_checks.c
    rbfrender/rbfrender_frames.c
    rbfrender/rbfrender_image.c
    rbfrender/rbfrender_load.c
    rbfrender/rbfrender_report.c
    rbfrender/rbfrender_trajectory.c)
target_include_directories(rbfrender PRIVATE rbfrender)
target_link_libraries(rbfrender PRIVATE rbftools rbfvol Threads::Threads m)

# rbfrender-mpi: rbfrender's single-frame render over MPI ranks
# (docs/distributed.md), only where librbfvol_mpi is built.
if(TARGET rbfvol_mpi)
  add_executable(rbfrender-mpi rbfrender_mpi/rbfrender_mpi.c
    rbfrender_mpi/rbfrender_mpi_options.c rbfrender_mpi/rbfrender_mpi_parallel.c
    rbfrender_mpi/rbfrender_mpi_agree.c)
  target_include_directories(rbfrender-mpi PRIVATE rbfrender_mpi)
  target_link_libraries(rbfrender-mpi PRIVATE rbftools rbfvol_mpi rbfvol m)
endif()

add_executable(rbfbench rbfbench/bench_subset.c
    rbfbench/bench_variants.c
    rbfbench/rbfbench.c
    rbfbench/rbfbench_json_csv.c
    rbfbench/rbfbench_machine.c
    rbfbench/rbfbench_options.c
    rbfbench/rbfbench_report.c
    rbfbench/rbfbench_run.c
    rbfbench/rbfbench_scene.c)
target_include_directories(rbfbench PRIVATE rbfbench)
target_link_libraries(rbfbench PRIVATE rbftools rbfvol Threads::Threads m)

add_executable(rbfload rbfload/rbfload.c)
target_link_libraries(rbfload PRIVATE rbftools rbfvol_io)

# rbfview: an SDL2 window over rbfvol, built when SDL2 is found
# (Debian libsdl2-dev, installed by tools/scripts/setup.sh); tests in tests/viewer.
pkg_check_modules(SDL2 IMPORTED_TARGET sdl2)
if(SDL2_FOUND)
  add_executable(rbfview rbfview/rbfview.c
    rbfview/rbfview_actions.c
    rbfview/rbfview_font.c
    rbfview/rbfview_load.c
    rbfview/rbfview_orbit.c
    rbfview/rbfview_render.c
    rbfview/rbfview_script.c)
  target_include_directories(rbfview PRIVATE rbfview)
  target_link_libraries(rbfview PRIVATE rbftools rbfvol PkgConfig::SDL2 Threads::Threads m)
else()
  message(STATUS "rbfview: SDL2 not found (libsdl2-dev), not built")
endif()
