# rbfvol's examples, built against an installed rbfvol:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/your/prefix
#   cmake --build build-examples && build-examples/render_cloud cloud.png
# -Drbfvol_USE_STATIC_LIBS=ON links the static libraries instead of the shared ones.
cmake_minimum_required(VERSION 3.18)
project(rbfvol_examples LANGUAGES C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
find_package(rbfvol 0.1 REQUIRED)

add_executable(render_cloud render_cloud.c)          # the README's example
target_link_libraries(render_cloud PRIVATE rbfvol::rbfvol rbfvol::image)
add_executable(render_file render_file.c)            # a particle file to an image
target_link_libraries(render_file PRIVATE rbfvol::rbfvol rbfvol::io rbfvol::image)
foreach(example render_cloud render_file)
  target_compile_options(${example} PRIVATE -Wall -Wextra -Werror)
endforeach()

# Rendering over MPI, when rbfvol was built with it: mpirun -np 4 render_mpi out.png
if(rbfvol_HAVE_MPI)
  add_executable(render_mpi render_mpi.c)
  target_link_libraries(render_mpi PRIVATE rbfvol::mpi rbfvol::image)
  target_compile_options(render_mpi PRIVATE -Wall -Wextra -Werror)
endif()
