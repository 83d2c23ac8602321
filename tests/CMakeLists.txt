# CMocka tests, registered with CTest. Backend-dependent tests run once per
# backend (RBFVOL_ISA=scalar|sse|avx2|avx512); a backend the CPU lacks makes the
# whole run print "SKIPPED" and report skip (exit 77) rather than pass.
find_package(cmocka REQUIRED)

add_library(rbf_test_util STATIC test_util.c)
target_include_directories(rbf_test_util PUBLIC ${CMOCKA_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rbf_test_util PUBLIC rbfvol ${CMOCKA_LIBRARIES} m)

set(RBFVOL_TEST_ISAS scalar sse avx2 avx512)

# rbf_add_test(name PER_BACKEND|ONCE): test_<name>.c -> executable, CTest entries.
function(rbf_add_test name mode)
  add_executable(test_${name} test_${name}.c)
  target_link_libraries(test_${name} PRIVATE rbf_test_util)
  target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/lib ${PROJECT_SOURCE_DIR}/simd)
  target_compile_definitions(test_${name} PRIVATE _POSIX_C_SOURCE=200809L)
  if(mode STREQUAL "PER_BACKEND")
    foreach(isa ${RBFVOL_TEST_ISAS})
      add_test(NAME ${name}.${isa} COMMAND test_${name})
      # A backend the CPU lacks: the process exits 77 before any test runs
      # (test_util.c), which CTest shows as skipped. Not a "[  SKIPPED ]" regex:
      # CTest calls a run skipped when it matches, even if other tests failed.
      set_tests_properties(${name}.${isa} PROPERTIES ENVIRONMENT "RBFVOL_ISA=${isa}"
                           SKIP_RETURN_CODE 77)
    endforeach()
  else()
    add_test(NAME ${name} COMMAND test_${name})
  endif()
endfunction()

rbf_add_test(render PER_BACKEND)
rbf_add_test(traversal PER_BACKEND)
rbf_add_test(blending PER_BACKEND)
rbf_add_test(kernel PER_BACKEND)
rbf_add_test(exp PER_BACKEND)
rbf_add_test(erf PER_BACKEND)
rbf_add_test(extremes PER_BACKEND)
rbf_add_test(extremes_threads ONCE)
rbf_add_test(errors ONCE)
rbf_add_test(status_names ONCE)
rbf_add_test(params ONCE)
rbf_add_test(dispatch ONCE)
rbf_add_test(reference_grid ONCE)
rbf_add_test(projection ONCE)
rbf_add_test(fit_view ONCE)
rbf_add_test(fit_shared ONCE)
rbf_add_test(projection_packets PER_BACKEND)
rbf_add_test(kernel_shape ONCE)
rbf_add_test(variants ONCE)
rbf_add_test(variants_features PER_BACKEND)
rbf_add_test(spheres PER_BACKEND)
rbf_add_test(rays PER_BACKEND)
if(RBFVOL_BUILD_TOOLS) # rbfrender's analysis options
  add_test(NAME variants_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_variants_cli.sh
                                     $<TARGET_FILE:rbfrender>)
endif()
# lib/'s rooms: file and function sizes, one thread pool, no call cycle.
add_test(NAME lib_rooms COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_lib_rooms.sh
                                ${PROJECT_SOURCE_DIR}/lib)
rbf_add_test(scene_memory ONCE)
rbf_add_test(bvh ONCE)
rbf_add_test(grid ONCE)
rbf_add_test(target_error ONCE)
rbf_add_test(target_error_extremes ONCE)
rbf_add_test(target_error_radii ONCE)
rbf_add_test(target_error_reuse ONCE)
rbf_add_test(smooth_kernel PER_BACKEND)
rbf_add_test(adaptive_steps PER_BACKEND)
rbf_add_test(truncation PER_BACKEND)
rbf_add_test(bricks PER_BACKEND)
rbf_add_test(kdtree ONCE)

# Not a test: lists the entry points a suite run logged (tools/scripts/check_variant_coverage.sh).
add_executable(variant_coverage variant_coverage.c)
target_link_libraries(variant_coverage PRIVATE rbfvol)
target_include_directories(variant_coverage PRIVATE ${PROJECT_SOURCE_DIR}/lib)

foreach(sub io tools viewer mpi)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# The hostile-input corpus (tests/hostile, docs/hostile_inputs.md): each bad input
# refused with exit 1 or 2 and its message, under timeout (and ASan in CI).
if(TARGET rbfrender AND TARGET rbfload)
  add_test(NAME hostile_inputs
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/hostile/replay.sh $<TARGET_FILE:rbfrender>
            $<TARGET_FILE:rbfload> ${CMAKE_CURRENT_SOURCE_DIR}/hostile
            ${CMAKE_CURRENT_BINARY_DIR}/hostile_inputs)
endif()

# tools/scripts/plot_tradeoff.py: its Pareto front on hand-made rbfbench JSON, and the PNG.
add_test(NAME plot_tradeoff
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_tradeoff.sh
                 ${PROJECT_SOURCE_DIR}/tools/scripts/plot_tradeoff.py)
set_tests_properties(plot_tradeoff PROPERTIES SKIP_RETURN_CODE 77)
