# librbfvol_mpi: data-parallel rendering over MPI (include/rbfvol_mpi.h). Built
# only when MPI is found (RBFVOL_MPI in the top CMakeLists.txt); the core
# librbfvol stays MPI-free and this library only calls its public API.
add_library(rbfvol_mpi STATIC
  agree.c over_op.c domain.c decompose.c split_bricks.c exchange.c local_scene.c
  consistency.c ordered_comm.c composite.c render.c projection.c)
set_target_properties(rbfvol_mpi PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(rbfvol_mpi PRIVATE _POSIX_C_SOURCE=200809L)
target_include_directories(rbfvol_mpi PUBLIC ${PROJECT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rbfvol_mpi PUBLIC rbfvol MPI::MPI_C PRIVATE m)
