/* rbftools: a colour bar with its value range, drawn into the image (--legend).
 *
 * A vertical bar at the right edge shows the colours the image uses for values
 * from the range's low end (bottom) to its high end (top) — logarithmically
 * spaced with log_scale — opaque, in a black frame `scale` pixels wide (as each
 * swatch), labelled with the two ends (and 0 for a
 * signed range) and an optional title above it (legend_text.h: DejaVu Sans
 * through cairo when the build has it, else a 3x5 pixel font), scaled with the
 * image. Fields with colours of their own (e.g. one per
 * element) add one swatch per shown field above it, labelled with the field's
 * name (the element symbol). Every label is white on a black outline, legible
 * on any background. */
#ifndef RBFT_LEGEND_H
#define RBFT_LEGEND_H

#include "legend_text.h"
#include "scene_file.h"
#include "scenes.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a legend shows. */
typedef struct rbft_legend {
    const rbf_tfn_point *bar; /* the bar's colours (RGB at x; A unused) */
    int bar_points;
    float lo, hi;             /* the labelled range, lo < hi */
    int log_scale;
    /* colour by attribute: bar's x are the attribute scaled by bar_scale (rbft_scale,
     * attribute_scale.h; 0 linear) with symlog's bar_linthresh; lo, hi unscaled */
    int bar_scale;
    float bar_linthresh;
    const char *title;        /* above the bar (the quantity); NULL or "": none */
    int num_swatches;         /* 0 (one field, or colour by attribute): none */
    float swatch_rgb[RBFT_MAX_FIELDS][3];
    char swatch_name[RBFT_MAX_FIELDS][16];
} rbft_legend;

/* Draws into rgba (premultiplied float RGBA, width x height, row 0 at the top).
 * Images smaller than 48 x 48 get no legend. */
void rbft_draw_legend_spec(float *rgba, int width, int height, const rbft_legend *legend);

/* The legend of what rbfrender renders from d: with colour by attribute
 * (d->color_by and params.attribute_colormap, not in projection mode), the
 * attribute's colour map over its own range, titled with the quantity, and no
 * field swatches (fields then set only opacity); otherwise the first shown
 * field's transfer function over its range and, with several fields, a swatch
 * for each shown field (params.visible_fields) labelled names[f] (the field
 * number where empty; names NULL: no labels). */
void rbft_legend_of_desc(const rbft_desc *d, int num_fields, const char (*names)[16],
                         rbft_legend *out);

/* Field 0's bar over [lo, hi], a swatch per field when tfns->count > 1. */
void rbft_draw_legend(float *rgba, int width, int height, const rbft_tfns *tfns, float lo,
                      float hi, int log_scale);
/* The same, with each field's swatch labelled by names[f] (its element, "type 2";
 * the field number where the name is empty); names NULL: no labels. */
void rbft_draw_legend_fields(float *rgba, int width, int height, const rbft_tfns *tfns,
                             float lo, float hi, int log_scale, const char (*names)[16]);

#ifdef __cplusplus
}
#endif
#endif
