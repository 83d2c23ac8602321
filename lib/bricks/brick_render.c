/* rbf_render_brick (docs/distributed.md "A brick's share of a ray"): the
 * frame of rbf_render, each ray narrowed to its interval in the brick, so
 * that the bricks' images composited front to back are rbf_render's. */
#include <math.h>

#include "camera/camera.h"
#include "runtime/error.h"
#include "frame/frame.h"
#include "render/frame_render.h"

static rbf_status check_box(const rbf_box *b, const char *name, int solid)
{
    if (!b)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s is NULL", name);
    for (int a = 0; a < 3; ++a)
        if (!isfinite(b->lo[a]) || !isfinite(b->hi[a]) ||
            !(solid ? b->lo[a] < b->hi[a] : b->lo[a] <= b->hi[a]))
            return rbf_fail(RBF_ERR_BAD_PARAMETER,
                            "%s must be finite with lo %s hi on every axis (axis %d: [%g, %g])",
                            name, solid ? "<" : "<=", a, b->lo[a], b->hi[a]);
    return RBF_OK;
}

rbf_status rbf_render_brick(const rbf_scene *scene, const rbf_box *brick, const rbf_box *extent,
                            const rbf_camera *camera, const rbf_tfn *tfns, int num_tfns,
                            const rbf_render_params *params, rbf_framebuffer *fb,
                            rbf_render_stats *stats)
{
    rbf_status st;
    if ((st = check_box(brick, "brick", 1)) || (st = check_box(extent, "extent", 0)))
        return st;
    rbf_frame_view fv;
    if ((st = rbf_check_render_args(scene, camera, tfns, num_tfns, params, fb, &fv)))
        return st;
    if (params->target_error > 0.0f)
        return rbf_fail(RBF_ERR_BAD_PARAMETER,
                        "target_error = %g cannot be planned per brick: each brick would choose "
                        "its own sigma, dt and alpha_ext and the seams would show; plan once on "
                        "the whole scene (rbf_plan_target_error) and render every brick with the "
                        "settings it returns (target_error = 0)",
                        (double)params->target_error);
    if (params->adaptive_steps > 1.0f)
        return rbf_fail(RBF_ERR_BAD_PARAMETER,
                        "adaptive_steps = %g is not available per brick: a ray's steps depend on "
                        "the opacity in front of it, which a brick does not see; use 0",
                        (double)params->adaptive_steps);
    rbf_brick_clip clip;
    if ((st = rbf_view_setup(camera, params->width, params->height, &clip.view)))
        return st;
    for (int a = 0; a < 3; ++a) {
        clip.lo[a] = brick->lo[a];
        clip.hi[a] = brick->hi[a];
        clip.ext_lo[a] = extent->lo[a];
        clip.ext_hi[a] = extent->hi[a];
    }
    return rbf_frame_render(scene, camera, tfns, num_tfns, params, &fv, fb, stats, NULL, &clip);
}
