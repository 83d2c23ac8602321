/* What a brick holds (docs/distributed.md "Ghosts"): the global ray extent
 * every brick clips to, and the ghost rule, a particle's support reaching
 * the brick. */
#include <math.h>

#include "runtime/error.h"
#include "frame/frame.h"
#include "scene/scene.h"

rbf_status rbf_scene_extent(const rbf_scene *scene, float sigma, rbf_box *out)
{
    if (!scene)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (!out)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "out is NULL");
    if (!(sigma > 0.0f) || !isfinite(sigma))
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "sigma = %g must be finite and > 0", (double)sigma);
    rbf_status st = rbf_check_committed(scene);
    if (st)
        return st;
    /* the frame's box (lib/frame/frame.c), in world coordinates */
    double lo[3], hi[3];
    rbf_frame_box(scene, sigma, lo, hi);
    for (int a = 0; a < 3; ++a) {
        out->lo[a] = scene->p.center[a] + lo[a];
        out->hi[a] = scene->p.center[a] + hi[a];
    }
    return rbf_ok();
}

int rbf_brick_reaches(const rbf_box *brick, const double xyz[3], double support)
{
    if (!brick || !xyz || !(support > 0.0))
        return 0;
    double d2 = 0.0;
    for (int a = 0; a < 3; ++a) {
        const double below = brick->lo[a] - xyz[a], above = xyz[a] - brick->hi[a];
        const double d = below > 0.0 ? below : above > 0.0 ? above : 0.0;
        d2 += d * d;
    }
    return d2 < support * support;
}
