/* rbftools: a colour bar with its value range, drawn into the image (--legend).
 *
 * A vertical bar at the right edge shows field 0's transfer-function colours
 * from the range's low end (bottom) to its high end (top) — logarithmically
 * spaced with log_scale — opaque, labelled with the two ends (and 0 for a
 * signed range) in a tiny built-in 3x5 pixel font, scaled with the image.
 * Several fields (e.g. one per element) add one swatch per field above it,
 * labelled with the field's name (the element symbol). */
#ifndef RBFT_LEGEND_H
#define RBFT_LEGEND_H

#include "scenes.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Draws into rgba (premultiplied float RGBA, width x height, row 0 at the top).
 * Images smaller than 48 x 48 get no legend. */
void rbft_draw_legend(float *rgba, int width, int height, const rbft_tfns *tfns, float lo,
                      float hi, int log_scale);
/* The same, with each field's swatch labelled by names[f] (its element, "type 2";
 * the field number where the name is empty); names NULL: no labels. */
void rbft_draw_legend_fields(float *rgba, int width, int height, const rbft_tfns *tfns,
                             float lo, float hi, int log_scale, const char (*names)[16]);

/* Draws text (digits, '.', '-', '+', ' ', letters A-Z a-z) with its top-left corner at (x, y),
 * each font pixel a scale x scale block of colour rgb (opaque). Returns the
 * width drawn. Characters outside the font are skipped. */
int rbft_draw_text(float *rgba, int width, int height, int x, int y, int scale,
                   const char *text, const float rgb[3]);

#ifdef __cplusplus
}
#endif
#endif
