/* Projection mode (docs/accuracy.md "Projection mode"): shared argument checks and
 * the per-particle line integral in double (the reference). */
#ifndef RBF_PROJECTION_H
#define RBF_PROJECTION_H
#include "camera/camera.h"
#include "frame/kernel_shape.h"
#include "scene/particles.h"
#include "rbfvol.h"

/* Checks the arguments of rbf_render_projection(_reference); out is the
 * caller's array (non-NULL). */
rbf_status rbf_check_projection_args(const rbf_scene *scene, const rbf_camera *camera,
                                     const rbf_render_params *params, const void *out);

/* Particle i's term of P along the ray o + t d, t >= 0 (o, d scene-relative,
 * d unit): kappa k_i times the kernel's line integral. */
static inline double rbf_projection_term(const rbf_particles *p, size_t i,
                                         const rbf_kernel_shape *shape, double sigma,
                                         double kappa, const double o[3], const double d[3])
{
    const double e[3] = {p->x[i] - o[0], p->y[i] - o[1], p->z[i] - o[2]};
    const double tc = e[0] * d[0] + e[1] * d[1] + e[2] * d[2];
    const double c[3] = {e[0] - tc * d[0], e[1] - tc * d[1], e[2] - tc * d[2]};
    const double b2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    const double r = p->radius ? p->radius[i] : p->radius_const;
    const double k = p->value ? p->value[i] : p->value_const;
    return kappa * k * rbf_kernel_line_integral(shape, b2, tc, 0.0, INFINITY, r, sigma);
}

#endif
