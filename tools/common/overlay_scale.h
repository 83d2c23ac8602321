/* rbftools: a scale bar in the data's units, drawn into the image (--scale-bar).
 *
 * A white bar over a black outline at the bottom-left corner, its length a
 * round number (1, 2 or 5 x 10^k world units, the one nearest in ratio to a
 * fifth of the image's width at the focal plane), labelled above it with the
 * length and unit ("10 Å") in legend_text.h's font. Orthographic cameras: exact
 * everywhere. Perspective cameras: true at the look-at distance only (nearer
 * things look larger). Needs cairo in the build (rbft_overlays_available). */
#ifndef RBFT_OVERLAY_SCALE_H
#define RBFT_OVERLAY_SCALE_H

#include "rbfvol.h"

#ifdef __cplusplus
extern "C" {
#endif

/* 1 when the build draws overlays (cairo), else 0. */
int rbft_overlays_available(void);

/* World units per pixel at the focal plane of an image `height` pixels tall:
 * orthographic camera->height / height; perspective 2 d tan(fovy / 2) / height
 * with d the eye-to-look-at distance. 0 for a camera that has none. */
double rbft_world_per_pixel(const rbf_camera *camera, int height);

/* The 1/2/5 x 10^k length nearest (in ratio) to 20 % of world_width (> 0). */
double rbft_scale_bar_length(double world_width);

/* Where the bar went: its white fill spans x0 .. x0 + length_px - 1 and
 * y0 .. y0 + thickness - 1; length in world units. */
typedef struct rbft_scale_bar {
    double length;
    int length_px, x0, y0, thickness;
} rbft_scale_bar;

/* Draws the bar for camera into rgba (premultiplied linear RGBA, width x height,
 * row 0 at the top), the label "<length> <unit>". Returns 0 and fills *out (if
 * not NULL), or -1 (no cairo, an image under 48 x 48, a camera without a
 * scale, a bar that would not fit) and draws nothing. */
int rbft_draw_scale_bar(float *rgba, int width, int height, const rbf_camera *camera,
                        const char *unit, rbft_scale_bar *out);

#ifdef __cplusplus
}
#endif
#endif
