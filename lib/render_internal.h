/* Entry points for the tests (not part of the public API). */
#ifndef RBF_RENDER_INTERNAL_H
#define RBF_RENDER_INTERNAL_H
#include "../simd/kernel_api.h"
#include "rbfvol.h"

/* MXCSR of render threads: round to nearest (whatever the caller set, so
 * results do not depend on it), all exceptions masked, flush-to-zero and
 * denormals-are-zero (exp underflow and tiny weights would otherwise take the
 * ~100-cycle denormal path). The caller's MXCSR is restored afterwards. */
#define RBF_WORKER_MXCSR 0x9FC0u

/* rbf_render with an observer of every packet's traversal (single thread). */
rbf_status rbf_render_traced(const rbf_scene *scene, const rbf_camera *camera, const rbf_tfn *tfns,
                             int num_tfns, const rbf_render_params *params, rbf_framebuffer *fb,
                             rbf_render_stats *stats, const rbf_trace *trace);

/* The backend table entry of an ISA (any ISA, supported here or not). */
const rbf_backend *rbf_backend_for(rbf_isa isa);

#endif
