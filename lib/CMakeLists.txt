# The core library. Only simd/kernel_<isa>.c get ISA flags (per source file),
# so the rest of the library runs on any x86-64 and the widest backend is
# picked at run time (lib/dispatch.c).
set(RBFVOL_SIMD_DIR ${PROJECT_SOURCE_DIR}/simd)
add_library(rbfvol STATIC
  error.c cpu.c dispatch.c workers.c scene.c bvh.c camera.c rays.c tfn.c frame.c framebuffer.c
  render.c reference.c kernel_rate.c composite.c kdtree.c brick.c brick_render.c
  enum_names.c params.c projection.c reference_projection.c parallel.c grid.c target_error.c steps.c truncation.c
  ${RBFVOL_SIMD_DIR}/kernel_scalar.c
  ${RBFVOL_SIMD_DIR}/kernel_sse.c
  ${RBFVOL_SIMD_DIR}/kernel_avx2.c
  ${RBFVOL_SIMD_DIR}/kernel_avx512.c)
set_source_files_properties(${RBFVOL_SIMD_DIR}/kernel_sse.c PROPERTIES COMPILE_OPTIONS "-msse4.1")
set_source_files_properties(${RBFVOL_SIMD_DIR}/kernel_avx2.c PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
set_source_files_properties(${RBFVOL_SIMD_DIR}/kernel_avx512.c PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512dq")
target_include_directories(rbfvol PUBLIC ${PROJECT_SOURCE_DIR}/include
                                  PRIVATE ${PROJECT_SOURCE_DIR}/lib ${RBFVOL_SIMD_DIR})
# simd/ reaches the kernel<->core contract (lib/kernel_api.h) through this path.
target_compile_definitions(rbfvol PRIVATE _POSIX_C_SOURCE=200809L)
# LTO could inline AVX code into generic callers; keep it off for this target.
set_target_properties(rbfvol PROPERTIES INTERPROCEDURAL_OPTIMIZATION OFF POSITION_INDEPENDENT_CODE ON)
target_link_libraries(rbfvol PUBLIC embree Threads::Threads m)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/CMakeLists.txt)
  add_subdirectory(io)
endif()
# Image output (PNG/EXR/PFM/raw) needs OpenImageIO, as the tools do.
if(RBFVOL_BUILD_TOOLS)
  add_subdirectory(image)
endif()
