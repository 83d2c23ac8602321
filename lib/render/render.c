/* rbf_render: checks the arguments once (lib/frame/frame.c: the view and the
 * sigma-grown box it builds are passed on), asks the planner
 * (lib/planner/target_error.c) for the settings when params set a
 * target_error, and renders the frame's tiles (lib/render/frame_render.c).
 * The planner's pilots call the frame renderer too, never rbf_render. */
#include <string.h>

#include "frame/frame.h"
#include "render/frame_render.h"
#include "render/render_internal.h"
#include "runtime/clock.h"

rbf_status rbf_render_traced(const rbf_scene *scene, const rbf_camera *camera, const rbf_tfn *tfns,
                             int num_tfns, const rbf_render_params *params, rbf_framebuffer *fb,
                             rbf_render_stats *stats, const rbf_trace *trace)
{
    const double t0 = rbf_now_ms();
    rbf_frame_view fv;
    rbf_status st = rbf_check_render_args(scene, camera, tfns, num_tfns, params, fb, &fv);
    if (st)
        return st;
    rbf_render_params planned;
    rbf_error_plan plan;
    memset(&plan, 0, sizeof plan);
    if (params->target_error > 0.0f) { /* choose the settings, then render with them */
        if ((st = rbf_plan_target_error(scene, camera, tfns, num_tfns, params, &planned, &plan)))
            return st;
        params = &planned;
        rbf_frame_box(scene, params->sigma, fv.box_lo, fv.box_hi); /* the planned sigma's */
    }
    if ((st = rbf_frame_render(scene, camera, tfns, num_tfns, params, &fv, fb, stats, trace, NULL)))
        return st;
    if (stats) {
        stats->ms = rbf_now_ms() - t0; /* the checks and the planning included */
        stats->predicted_error = plan.predicted;
    }
    return st;
}

rbf_status rbf_render(const rbf_scene *scene, const rbf_camera *camera, const rbf_tfn *tfns,
                      int num_tfns, const rbf_render_params *params, rbf_framebuffer *fb,
                      rbf_render_stats *stats)
{
    return rbf_render_traced(scene, camera, tfns, num_tfns, params, fb, stats, NULL);
}
