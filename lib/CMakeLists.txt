# The core library. Only simd/kernel_<isa>.c get ISA flags (per source file),
# so the rest of the library runs on any x86-64 and the widest backend is
# picked at run time (lib/backend/dispatch.c).
set(RBFVOL_SIMD_DIR ${PROJECT_SOURCE_DIR}/simd)
# One folder per room (docs/architecture.md); headers are included by their
# path from lib/ ("scene/scene.h"), and lib/kernel_api.h, the contract with
# simd/, sits at the top.
add_library(rbfvol STATIC
  runtime/error.c runtime/workers.c
  backend/cpu.c backend/dispatch.c backend/kernel_rate.c
  camera/camera.c camera/camera_fit.c camera/fit_shared.c
  scene/scene.c scene/scene_commit.c scene/bvh.c scene/bvh_morton.c scene/bvh_flatten.c
  frame/frame.c frame/framebuffer.c frame/rays.c frame/tfn.c frame/steps.c frame/truncation.c
  render/render.c render/frame_render.c render/projection.c render/grid.c
  planner/target_error.c
  planner/screen_radius.c
  planner/plan_reuse.c
  reference/reference.c reference/reference_projection.c
  params/params.c params/enum_names.c
  bricks/kdtree.c bricks/brick.c bricks/brick_render.c bricks/composite.c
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
