# CMocka tests of the tools (tools/): scene generators, raw particle files,
# JSON scene files, image output, and the rbfrender command line.
# Added from tests/CMakeLists.txt with add_subdirectory(tools); needs the
# rbftools target, i.e. RBFVOL_BUILD_TOOLS=ON.
if(NOT TARGET rbftools)
  return()
endif()

# Debian's cmocka config sets CMOCKA_INCLUDE_DIR and CMOCKA_LIBRARIES only.
find_package(cmocka REQUIRED)

foreach(name scenes raw_particles particle_file scene_file colormaps_paths camera_orbit classify legend
         mp4_check)
  add_executable(test_tools_${name} test_${name}.c)
  target_include_directories(test_tools_${name} PRIVATE ${CMOCKA_INCLUDE_DIR})
  target_link_libraries(test_tools_${name} PRIVATE rbftools rbfvol ${CMOCKA_LIBRARIES} m)
  add_test(NAME tools_${name} COMMAND test_tools_${name})
endforeach()

# The legend's labels are cairo's when rbftools was built with it: the test
# checks that it was (tools/common/legend_text.h).
get_target_property(rbftools_defs rbftools COMPILE_DEFINITIONS)
if(rbftools_defs MATCHES "RBFT_HAVE_CAIRO")
  target_compile_definitions(test_tools_legend PRIVATE RBFT_EXPECT_CAIRO=1)
endif()

# Colour management against matplotlib's 8-bit colours, the sRGB closed form and
# Jmol's CPK table (docs/conventions.md, "Colour spaces").
if(TARGET rbfvol_image)
  add_executable(test_tools_colour_truth test_colour_truth.c)
  target_include_directories(test_tools_colour_truth PRIVATE ${CMOCKA_INCLUDE_DIR}
                             ${PROJECT_SOURCE_DIR}/lib/image)
  target_compile_definitions(test_tools_colour_truth PRIVATE
    DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data" WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  target_link_libraries(test_tools_colour_truth PRIVATE rbftools rbfvol_image rbfvol
                        ${CMOCKA_LIBRARIES} m)
  add_test(NAME tools_colour_truth COMMAND test_tools_colour_truth)
endif()

# The first picture of a protein with no options: 85 % fill, element colours,
# balls and lighting on, --up honoured (issue 22 item 3), through the PNG.
if(TARGET rbfvol_image AND TARGET rbfrender)
  add_executable(test_tools_first_picture test_first_picture.c)
  target_include_directories(test_tools_first_picture PRIVATE ${CMOCKA_INCLUDE_DIR}
                             ${PROJECT_SOURCE_DIR}/lib/image)
  target_compile_definitions(test_tools_first_picture PRIVATE
    RBFRENDER="$<TARGET_FILE:rbfrender>" DATA_DIR="${PROJECT_SOURCE_DIR}/tests/io/data"
    WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}" _POSIX_C_SOURCE=200809L)
  target_link_libraries(test_tools_first_picture PRIVATE rbfvol_image rbfvol
                        ${CMOCKA_LIBRARIES} m)
  add_dependencies(test_tools_first_picture rbfrender)
  add_test(NAME tools_first_picture COMMAND test_tools_first_picture)
endif()

# The scale bar and axes triad through rbfrender's PNG (issue 22 item 2); they
# need cairo (tools/common/overlay_scale.h), without it rbfrender refuses them.
if(TARGET rbfvol_image AND TARGET rbfrender AND rbftools_defs MATCHES "RBFT_HAVE_CAIRO")
  add_executable(test_tools_overlays test_overlays.c)
  target_include_directories(test_tools_overlays PRIVATE ${CMOCKA_INCLUDE_DIR}
                             ${PROJECT_SOURCE_DIR}/lib/image)
  target_compile_definitions(test_tools_overlays PRIVATE
    RBFRENDER="$<TARGET_FILE:rbfrender>" DATA_DIR="${PROJECT_SOURCE_DIR}/tests/io/data"
    WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}" _POSIX_C_SOURCE=200809L)
  target_link_libraries(test_tools_overlays PRIVATE rbftools rbfvol_image rbfvol
                        ${CMOCKA_LIBRARIES} m)
  add_dependencies(test_tools_overlays rbfrender)
  add_test(NAME tools_overlays COMMAND test_tools_overlays)
endif()

# --cell, --wrap and --replicate through rbfrender's PNG and exit codes (issue 23
# item 4, issue 22 item 2): the cell's edges projected by the test's own camera.
if(TARGET rbfvol_image AND TARGET rbfrender AND rbftools_defs MATCHES "RBFT_HAVE_CAIRO")
  add_executable(test_tools_cell_overlay test_cell_overlay.c)
  target_include_directories(test_tools_cell_overlay PRIVATE ${CMOCKA_INCLUDE_DIR}
                             ${PROJECT_SOURCE_DIR}/lib/image)
  target_compile_definitions(test_tools_cell_overlay PRIVATE
    RBFRENDER="$<TARGET_FILE:rbfrender>" WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}"
    _POSIX_C_SOURCE=200809L)
  target_link_libraries(test_tools_cell_overlay PRIVATE rbfvol_image rbfvol ${CMOCKA_LIBRARIES} m)
  add_dependencies(test_tools_cell_overlay rbfrender)
  add_test(NAME tools_cell_overlay COMMAND test_tools_cell_overlay)
endif()

if(TARGET rbfrender)
  add_test(NAME tools_rbfrender_cli
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_rbfrender.sh $<TARGET_FILE:rbfrender>
            ${CMAKE_CURRENT_BINARY_DIR}/rbfrender_cli)
endif()

# rbfbench's command-line smoke test (the script is owned by the rbfbench engineer).
if(TARGET rbfbench AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_rbfbench_cli.sh)
  add_test(NAME tools_rbfbench_cli
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_rbfbench_cli.sh $<TARGET_FILE:rbfbench>)
endif()

# Particle files of every format and colour maps, through rbfrender and rbfbench.
if(TARGET rbfrender AND TARGET rbfbench)
  add_test(NAME tools_file_formats_cli
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_file_formats_cli.sh $<TARGET_FILE:rbfrender>
            $<TARGET_FILE:rbfbench> ${PROJECT_SOURCE_DIR}/tests/io/data
            ${CMAKE_CURRENT_BINARY_DIR}/file_formats_cli)
endif()

# --topology with a DCD (MDAnalysisTests' files; skipped without them).
if(TARGET rbfrender)
  add_test(NAME tools_topology_cli
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_topology_cli.sh $<TARGET_FILE:rbfrender>
            ${CMAKE_CURRENT_BINARY_DIR}/topology_cli)
  set_tests_properties(tools_topology_cli PROPERTIES SKIP_RETURN_CODE 77)
endif()

# mmCIF files render as their PDB twins (MDAnalysisTests'; skipped without them), and a
# multi-file snapshot (written with h5py; skipped without it) as the same particles in one file.
if(TARGET rbfrender)
  add_test(NAME tools_mmcif_cli
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_mmcif_cli.sh $<TARGET_FILE:rbfrender>
            ${CMAKE_CURRENT_BINARY_DIR}/mmcif_cli)
  find_package(Python3 COMPONENTS Interpreter)
  add_test(NAME tools_snapshot_pieces_cli
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_snapshot_pieces_cli.sh $<TARGET_FILE:rbfrender>
            ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/io/data/write_snapshot_pieces.py
            ${CMAKE_CURRENT_BINARY_DIR}/snapshot_pieces_cli)
  set_tests_properties(tools_mmcif_cli tools_snapshot_pieces_cli PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Output checks, --quiet, --help and message wording of rbfrender and rbfload.
if(TARGET rbfrender AND TARGET rbfload)
  add_test(NAME tools_cli_checks
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_checks.sh $<TARGET_FILE:rbfrender>
            $<TARGET_FILE:rbfload> ${CMAKE_CURRENT_BINARY_DIR}/cli_checks)
endif()

# --save-scene records every read option; replays after moving are bit-identical.
if(TARGET rbfrender)
  add_test(NAME tools_save_scene
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_save_scene.sh $<TARGET_FILE:rbfrender>
            ${PROJECT_SOURCE_DIR}/tests/io/data ${CMAKE_CURRENT_BINARY_DIR}/save_scene)
endif()

# Every output rbfrender writes (images, scene files, raw particles, MP4) against
# a full file system, /dev/full, a missing and a read-only directory and kill -9:
# all or nothing (lib/commit).
if(TARGET rbfrender)
  add_test(NAME tools_output_faults
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_output_faults.sh $<TARGET_FILE:rbfrender>
            ${CMAKE_CURRENT_BINARY_DIR}/output_faults)
  set_tests_properties(tools_output_faults PROPERTIES TIMEOUT 600)
endif()

# FIFOs and devices given as inputs are refused, not waited on; a trajectory cut
# inside its last frame keeps the complete ones (XYZ, LAMMPS dump, gzip).
if(TARGET rbfrender)
  add_test(NAME tools_input_faults
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_input_faults.sh $<TARGET_FILE:rbfrender>
            ${CMAKE_CURRENT_BINARY_DIR}/input_faults)
endif()

# --all-frames: numbered images with one camera, timings, MP4 if ffmpeg is installed.
if(TARGET rbfrender)
  add_test(NAME tools_trajectory_cli
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_trajectory_cli.sh $<TARGET_FILE:rbfrender>
            ${CMAKE_CURRENT_BINARY_DIR}/trajectory_cli)
endif()

# Scene files record the analysis features and the image mode: replays are bit-identical.
if(TARGET rbfrender)
  add_test(NAME tools_scene_features
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_scene_features.sh $<TARGET_FILE:rbfrender>
            ${CMAKE_CURRENT_BINARY_DIR}/scene_features)
endif()

# The layering rbfrender and rbfview share (tools/common/scene_layers.h).
add_executable(test_tools_scene_layers test_scene_layers.c)
target_include_directories(test_tools_scene_layers PRIVATE ${CMOCKA_INCLUDE_DIR})
target_link_libraries(test_tools_scene_layers PRIVATE rbftools rbfvol ${CMOCKA_LIBRARIES} m)
add_test(NAME tools_scene_layers COMMAND test_tools_scene_layers)

# File columns (--color-by), --format gro | lammps-data, .npy side files, rbfload options.
if(TARGET rbfrender AND TARGET rbfbench AND TARGET rbfload)
  add_test(NAME tools_read_columns_cli
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_read_columns_cli.sh $<TARGET_FILE:rbfrender>
            $<TARGET_FILE:rbfbench> $<TARGET_FILE:rbfload> ${PROJECT_SOURCE_DIR}/tests/io/data
            ${CMAKE_CURRENT_BINARY_DIR}/read_columns_cli)
endif()

# Colour by attribute: log and symlog against matplotlib's norms, |v| against
# NumPy, the constant-column warning, saved scenes replayed byte-identically.
if(TARGET rbfrender AND TARGET rbfload)
  add_test(NAME tools_color_scale_cli
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_color_scale_cli.sh $<TARGET_FILE:rbfrender>
            $<TARGET_FILE:rbfload> ${CMAKE_CURRENT_BINARY_DIR}/color_scale_cli)
endif()

# rbfrender's option checks, the category/cpk colour maps and the projection legend.
add_executable(test_tools_option_checks test_option_checks.c
  ${PROJECT_SOURCE_DIR}/tools/rbfrender/projection_image.c)
target_include_directories(test_tools_option_checks PRIVATE ${CMOCKA_INCLUDE_DIR} ${PROJECT_SOURCE_DIR}/tools/rbfrender)
target_link_libraries(test_tools_option_checks PRIVATE rbftools rbfvol ${CMOCKA_LIBRARIES} m)
add_test(NAME tools_option_checks COMMAND test_tools_option_checks)

# Value mode mass-density: equal density at two resolutions gives equal columns (writes HDF5).
find_package(HDF5 REQUIRED COMPONENTS C)
add_executable(test_tools_mass_density test_mass_density.c)
target_include_directories(test_tools_mass_density PRIVATE ${CMOCKA_INCLUDE_DIR}
  ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(test_tools_mass_density PRIVATE ${HDF5_C_DEFINITIONS})
target_link_libraries(test_tools_mass_density PRIVATE rbftools rbfvol ${CMOCKA_LIBRARIES}
  ${HDF5_C_LIBRARIES} m)
add_test(NAME tools_mass_density COMMAND test_tools_mass_density)

# rbfrender: bad values and ignored options refused before loading (exit 2), type colours,
# field ids, the projection legend, --target-error's render line, HDF5 density default.
# Every numeric parameter refused or accepted alike by the library, rbfrender's
# options, scene files and rbfbench's options (param_probe prints the library's verdicts).
if(TARGET rbfrender AND TARGET rbfbench)
  add_executable(param_probe param_probe.c)
  target_link_libraries(param_probe PRIVATE rbftools rbfvol m)
  add_test(NAME tools_param_conformance
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_param_conformance.sh $<TARGET_FILE:param_probe>
            $<TARGET_FILE:rbfrender> ${CMAKE_CURRENT_BINARY_DIR}/param_conformance
            $<TARGET_FILE:rbfbench>)
  # --help of rbfrender, rbfbench and rbfview: each parameter's line from the library's table.
  set(param_help_view "")
  if(TARGET rbfview)
    set(param_help_view $<TARGET_FILE:rbfview>)
  endif()
  add_test(NAME tools_param_help
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_param_help.sh $<TARGET_FILE:param_probe>
            $<TARGET_FILE:rbfrender> ${CMAKE_CURRENT_BINARY_DIR}/param_help
            $<TARGET_FILE:rbfbench> ${param_help_view})
endif()
if(TARGET rbfrender)
  add_test(NAME tools_param_docs
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_param_docs.sh $<TARGET_FILE:rbfrender>
            ${PROJECT_SOURCE_DIR}/docs/library.md)
  add_test(NAME tools_render_checks
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_render_checks.sh $<TARGET_FILE:rbfrender>
            ${PROJECT_SOURCE_DIR}/tests/io/data
            ${CMAKE_CURRENT_BINARY_DIR}/render_checks)
endif()

# --target-error at 1e-6 and below it, and the warning for a target the planner cannot reach.
if(TARGET rbfrender)
  add_test(NAME tools_target_error_cli
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_target_error_cli.sh $<TARGET_FILE:rbfrender>
            ${CMAKE_CURRENT_BINARY_DIR}/target_error_cli)
endif()

# rbfbench --subset: nested seeded subsets, every per-particle array kept (tools/rbfbench/bench_subset.c).
add_executable(test_tools_bench_subset test_bench_subset.c
  ${PROJECT_SOURCE_DIR}/tools/rbfbench/bench_subset.c)
target_include_directories(test_tools_bench_subset PRIVATE ${CMOCKA_INCLUDE_DIR} ${PROJECT_SOURCE_DIR}/tools/rbfbench)
target_link_libraries(test_tools_bench_subset PRIVATE rbftools rbfvol ${CMOCKA_LIBRARIES} m)
add_test(NAME tools_bench_subset COMMAND test_tools_bench_subset)

# Every test here may draw the legend's labels with cairo: fontconfig's caches
# live until exit, so LeakSanitizer is told of them (tests/tools/lsan.supp).
get_property(rbfvol_tools_tests DIRECTORY PROPERTY TESTS)
set_property(TEST ${rbfvol_tools_tests} APPEND PROPERTY ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
