/* One frame's tiles on the workers (lib/render/frame_render.c), below the
 * planner: rbf_render, the planner's pilots and rbf_render_brick call it. */
#ifndef RBF_FRAME_RENDER_H
#define RBF_FRAME_RENDER_H
#include "frame/frame.h"
#include "kernel_api.h"
#include "rbfvol.h"

/* Renders a frame whose arguments rbf_check_render_args accepted, fv being
 * what it derived for these params; params->target_error is not looked at.
 * trace: an observer of every packet (one thread); brick: rbf_render_brick's
 * share of each ray (NULL: whole rays). Fills stats, predicted_error 0. */
rbf_status rbf_frame_render(const rbf_scene *scene, const rbf_camera *camera, const rbf_tfn *tfns,
                            int num_tfns, const rbf_render_params *params,
                            const rbf_frame_view *fv, rbf_framebuffer *fb,
                            rbf_render_stats *stats, const rbf_trace *trace,
                            const rbf_brick_clip *brick);

#endif
