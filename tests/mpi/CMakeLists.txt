# Tests of librbfvol_mpi under mpirun, at 1, 2, 3 and 4 ranks (more ranks than
# the machine has cores: --oversubscribe). Each has a timeout, so a collective
# that hangs fails the run instead of stalling it. Without MPI one test says
# so and is reported skipped.
if(NOT TARGET rbfvol_mpi)
  add_test(NAME mpi.skipped COMMAND sh -c
    "echo 'SKIPPED: MPI was not found at configure time (install openmpi-bin libopenmpi-dev, or set RBFVOL_MPI=ON to require it); librbfvol_mpi and its tests are not built'; exit 77")
  set_tests_properties(mpi.skipped PROPERTIES SKIP_RETURN_CODE 77)
  return()
endif()

# Open MPI refuses to run as root, and more ranks than cores, unless told; in
# containers its shared-memory single copy (CMA) fails, so it is switched off.
# MPICH needs none of this and ignores these variables.
set(RBFVOL_MPI_ENV
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_btl_vader_single_copy_mechanism=none
  # under CI's ASan run: Open MPI's components stay loaded to MPI_Finalize's end
  # and stacks are unwound fully, so LeakSanitizer can tell MPI's own
  # allocations (lsan.supp) from ours
  OMPI_MCA_mca_base_component_disable_dlclose=1
  LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:fast_unwind_on_malloc=0)
set(RBFVOL_MPI_FLAGS ${MPIEXEC_PREFLAGS})
if(MPI_C_LIBRARY_VERSION_STRING MATCHES "Open MPI")
  list(APPEND RBFVOL_MPI_FLAGS --oversubscribe)
endif()
set(RBFVOL_MPI_RANKS 1 2 3 4)

# rbf_add_mpi_test(name [TWICE] [SUFFIX s] [ENV vars...] [ARGS ...]):
# test_<name>.c, run at each rank count as <name><s>.np<N>; TWICE runs it twice
# and requires the same image digests; ENV adds environment variables.
if(RBFVOL_SANITIZE)
  set(RBFVOL_MPI_TIMEOUT 300)
else()
  set(RBFVOL_MPI_TIMEOUT 120)
endif()
function(rbf_add_mpi_test name)
  cmake_parse_arguments(T "TWICE" "SUFFIX" "ARGS;ENV" ${ARGN})
  if(NOT TARGET test_${name})
    add_executable(test_${name} test_${name}.c)
    target_link_libraries(test_${name} PRIVATE rbfvol_mpi m)
    target_compile_definitions(test_${name} PRIVATE _POSIX_C_SOURCE=200809L)
  endif()
  set(name ${name}${T_SUFFIX})
  set(base test_${name})
  string(REPLACE "${T_SUFFIX}" "" base "${base}")
  foreach(np ${RBFVOL_MPI_RANKS})
    set(cmd ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${RBFVOL_MPI_FLAGS}
            $<TARGET_FILE:${base}> ${MPIEXEC_POSTFLAGS} ${T_ARGS})
    if(T_TWICE)
      add_test(NAME ${name}.np${np} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_twice.sh ${cmd})
    else()
      add_test(NAME ${name}.np${np} COMMAND ${cmd})
    endif()
    set_tests_properties(${name}.np${np} PROPERTIES TIMEOUT ${RBFVOL_MPI_TIMEOUT}
                         ENVIRONMENT "${RBFVOL_MPI_ENV};${T_ENV}" PROCESSORS 2)
  endforeach()
endfunction()

rbf_add_mpi_test(mpi_over_op)
# Open MPI runs basic_linear for a non-commutative MPI_Reduce_scatter_block
# unless told otherwise; docs/distributed.md recommends forcing the butterfly,
# so that is tested too (it keeps the rank order for any rank count).
rbf_add_mpi_test(mpi_over_op SUFFIX _butterfly ENV OMPI_MCA_coll_tuned_use_dynamic_rules=1
                 OMPI_MCA_coll_tuned_reduce_scatter_block_algorithm=4)
# Under the sanitizers (several times slower) the render test takes a fifth of
# the particles, and every MPI test a longer time limit: still a hang guard.
if(RBFVOL_SANITIZE)
  rbf_add_mpi_test(mpi_render TWICE ARGS 30000)
else()
  rbf_add_mpi_test(mpi_render TWICE)
endif()
rbf_add_mpi_test(mpi_failure)
rbf_add_mpi_test(mpi_projection)
# Every rank reads its own slice of a .rbfp (rbf_read_range) and the camera fit,
# support box and Phi samples are computed collectively: equal to the whole read's.
rbf_add_mpi_test(mpi_parallel_read)
target_link_libraries(test_mpi_parallel_read PRIVATE rbfvol_io)

# The command line: rbfrender-mpi against rbfrender with the same options, and
# refused options / a missing file failing on every rank (test_rbfrender_mpi.sh).
if(TARGET rbfrender-mpi AND TARGET rbfrender)
  foreach(np 1 2 3)
    add_test(NAME rbfrender_mpi.np${np}
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_rbfrender_mpi.sh ${np}
                     $<TARGET_FILE:rbfrender> $<TARGET_FILE:rbfrender-mpi>
                     ${PROJECT_SOURCE_DIR}/tests/io/data ${MPIEXEC_EXECUTABLE} ${RBFVOL_MPI_FLAGS})
    set_tests_properties(rbfrender_mpi.np${np} PROPERTIES TIMEOUT 180
                         ENVIRONMENT "${RBFVOL_MPI_ENV}" PROCESSORS 2)
  endforeach()
endif()
