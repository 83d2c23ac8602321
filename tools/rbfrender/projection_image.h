/* rbfrender --mode projection: the column density of all fields (their
 * projections summed), mapped through a fixed dark-to-bright colour map over
 * the image's own range: [max / 10^4, max] on a log scale, or [0, max]. */
#ifndef RBFT_PROJECTION_IMAGE_H
#define RBFT_PROJECTION_IMAGE_H
#include "rbfvol.h"
#include "scenes.h"

/* Renders into fb (params' size); *lo, *hi receive the mapped range. */
rbf_status rbft_projection_image(const rbf_scene *scene, const rbf_camera *camera,
                                 const rbf_render_params *params, int num_fields, int log_scale,
                                 rbf_framebuffer *fb, rbf_render_stats *stats, double *lo,
                                 double *hi);

/* That colour map over the mapped range [lo, hi] (log_scale: 0 < lo) as one
 * transfer function of values, for the legend (rbft_draw_legend): the bar then
 * shows the colours the image uses, labelled with the printed range. */
void rbft_projection_legend(double lo, double hi, int log_scale, rbft_tfns *out);

#endif
