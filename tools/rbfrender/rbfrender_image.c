/* rbfrender's image files (rbfrender.h): the framebuffer written by
 * rbfvol_image, with the scale bar, axes and colour bar drawn into a copy
 * when the description asks for them. */
#include "rbfrender.h"

#include "legend.h"
#include "overlay_axes.h"
#include "overlay_cell.h"
#include "overlay_scale.h"
#include "rbfvol_image.h"
#include "scene_layers.h"

#include <stdlib.h>
#include <string.h>

/* rbfvol_image reports through rbf_last_error(); the tools through rbft_error. */
static rbft_status image_status(rbf_status s, rbft_error *e)
{
    return s == RBF_OK ? RBFT_OK : rbft_fail(e, RBFT_ERR_IO, "%s", rbf_last_error());
}

rbft_status write_image(const rbft_desc *d, const rbft_particles *p, const rbf_framebuffer *fb,
                        const char *path, rbft_error *e)
{
    const int w = d->params.width, h = d->params.height;
    const float *px = rbf_framebuffer_pixels(fb);
    float *copy;
    rbft_status st;
    rbf_image_options io = rbf_image_options_default();
    memcpy(io.background, d->params.background, sizeof io.background);
    if (!d->legend && !d->scale_bar && !d->axes && !d->cell)
        return image_status(rbf_image_write(path, px, w, h, &io), e);
    copy = (float *)malloc((size_t)w * (size_t)h * 4 * sizeof *copy);
    if (!copy)
        return rbft_fail(e, RBFT_ERR_MEMORY, "image '%s': out of memory for the overlays", path);
    memcpy(copy, px, (size_t)w * (size_t)h * 4 * sizeof *copy);
    if (d->scale_bar) { /* molecular files are in angstrom */
        const char *unit = rbft_desc_molecular(d) ? "\xc3\x85" : "units";
        rbft_scale_bar bar;
        if (rbft_draw_scale_bar(copy, w, h, &d->camera, unit, &bar) == 0)
            say("scale bar   %g %s = %d px%s\n", bar.length, unit, bar.length_px,
                d->camera.projection == RBF_ORTHOGRAPHIC ? "" : " at the look-at distance");
        else
            say("scale bar   none: the image is too small for one\n");
    }
    if (d->cell && p->has_cell) /* under the axes, the bar and the legend */
        rbft_draw_cell(copy, w, h, &d->camera, p->cell, p->cell_origin);
    if (d->axes)
        rbft_draw_axes(copy, w, h, &d->camera, NULL);
    if (d->legend) { /* what the image shows: the attribute's map and range, or the shown fields' */
        rbft_legend legend;
        rbft_legend_of_desc(d, (int)p->num_fields, (const char (*)[16])p->field_names, &legend);
        rbft_draw_legend_spec(copy, w, h, &legend);
    }
    st = image_status(rbf_image_write(path, copy, w, h, &io), e);
    free(copy);
    return st;
}
