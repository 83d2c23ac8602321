/* The projection reference: every pixel sums the closed-form line integral
 * of every particle, in double, without the BVH. Slow (N x pixels) by design:
 * it is what the fast path (lib/render/projection.c) is tested against. */
#include <string.h>

#include "frame/frame.h"
#include "runtime/error.h"
#include "render/projection.h"
#include "scene/scene.h"

rbf_status rbf_render_projection_reference(const rbf_scene *scene, const rbf_camera *camera,
                                           const rbf_render_params *params, double *out)
{
    rbf_status st = rbf_check_projection_args(scene, camera, params, out);
    if (st)
        return st;
    rbf_view view;
    if ((st = rbf_scene_relative_view(scene, camera, params->width, params->height, &view)))
        return st;
    const rbf_particles *p = &scene->p;
    const rbf_kernel_shape shape = rbf_kernel_shape_of(params->kernel, params->sigma);
    const size_t M = p->num_fields;
    for (int j = 0; j < params->height; ++j)
        for (int i = 0; i < params->width; ++i) {
            double o[3], d[3];
            rbf_view_ray(&view, i, j, o, d);
            double *px = out + ((size_t)j * params->width + i) * M;
            memset(px, 0, M * sizeof *px);
            for (size_t q = 0; q < p->n; ++q)
                px[p->field ? p->field[q] : 0] +=
                    rbf_projection_term(p, q, &shape, params->sigma, params->kappa, o, d);
        }
    return rbf_ok();
}
