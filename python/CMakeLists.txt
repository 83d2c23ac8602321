# The rbfvol Python extension. The C library is built from the repository this
# folder sits in (static, position-independent) and linked into the module, so
# the wheel carries it inside; only Embree, HDF5 and cJSON stay shared system
# libraries (tools/scripts/setup.sh installs them).
cmake_minimum_required(VERSION 3.18)
project(rbfvol_python LANGUAGES C CXX)

find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(nanobind CONFIG REQUIRED)

set(RBFVOL_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(RBFVOL_BUILD_TOOLS OFF CACHE BOOL "" FORCE)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. rbfvol EXCLUDE_FROM_ALL)

nanobind_add_module(_core NB_STATIC src/core.cpp src/classify.cpp)
# Shading, attribute colouring and field subsets are bound when the header has
# them (so the package builds against the library before and after they exist).
include(CheckStructHasMember)
set(CMAKE_REQUIRED_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/../include)
check_struct_has_member("rbf_render_params" attribute_colormap rbfvol.h RBFVOL_PY_ANALYSIS LANGUAGE C)
unset(CMAKE_REQUIRED_INCLUDES)
if(RBFVOL_PY_ANALYSIS)
  target_compile_definitions(_core PRIVATE RBFVOL_PY_ANALYSIS=1)
endif()
target_compile_features(_core PRIVATE cxx_std_17)
# lib/frame/framebuffer.h: rbf_check_image_size, so a projection's size is refused
# before its output is allocated, with the words render uses
target_include_directories(_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../lib)
target_link_libraries(_core PRIVATE rbfvol_io rbfvol m)
# rbfvol.mpi (an mpi4py communicator) when the library builds librbfvol_mpi and
# mpi4py, whose C API header the binding includes, is importable at build time.
if(TARGET rbfvol_mpi)
  execute_process(COMMAND "${Python_EXECUTABLE}" -c "import mpi4py; print(mpi4py.get_include())"
                  OUTPUT_VARIABLE RBFVOL_MPI4PY_INCLUDE OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE mpi4py_missing ERROR_QUIET)
  if(mpi4py_missing EQUAL 0)
    message(STATUS "rbfvol Python: MPI binding on (mpi4py headers in ${RBFVOL_MPI4PY_INCLUDE})")
    # the binding is C++ but calls MPI's C API: not Open MPI's / MPICH's old C++
    # bindings, which mpi.h pulls in otherwise (unresolved at -O0)
    target_compile_definitions(_core PRIVATE RBFVOL_PY_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
    target_include_directories(_core PRIVATE ${RBFVOL_MPI4PY_INCLUDE})
    target_link_libraries(_core PRIVATE rbfvol_mpi)
  else()
    message(STATUS "rbfvol Python: mpi4py not importable, rbfvol.mpi is not built")
  endif()
endif()
install(TARGETS _core LIBRARY DESTINATION rbfvol COMPONENT python)
