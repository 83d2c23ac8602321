/* Entry points for the tests (not part of the public API). */
#ifndef RBF_RENDER_INTERNAL_H
#define RBF_RENDER_INTERNAL_H
#include "backend/dispatch.h"
#include "kernel_api.h"
#include "rbfvol.h"
#include "runtime/workers.h"

/* rbf_render with an observer of every packet's traversal (single thread). */
rbf_status rbf_render_traced(const rbf_scene *scene, const rbf_camera *camera, const rbf_tfn *tfns,
                             int num_tfns, const rbf_render_params *params, rbf_framebuffer *fb,
                             rbf_render_stats *stats, const rbf_trace *trace);

/* Phi_m and grad Phi_m (3 per field) at world point x, in double by the
 * reference's direct sum (Gaussian kernel): the truth of the gradient test. */
rbf_status rbf_reference_field_at(const rbf_scene *scene, float sigma, float kappa,
                                  const double x[3], double *phi, double *grad);

#endif
