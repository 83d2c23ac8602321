/* rbftools: an axes triad, drawn into the image (--axes).
 *
 * In the top-left corner, three arrows from one origin show the world x, y and
 * z directions as the camera sees them (projected on the image plane along the
 * view direction; perspective cameras: as seen at the look-at point), red,
 * green and blue over a black outline, the farthest drawn first, each labelled
 * x, y, z at its tip (white over black, legend_text.h's font). An axis along
 * the view shows as a dot at the origin with its label beside it. Needs cairo
 * in the build (overlay_scale.h: rbft_overlays_available). */
#ifndef RBFT_OVERLAY_AXES_H
#define RBFT_OVERLAY_AXES_H

#include "rbfvol.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The triad's geometry: origin (cx, cy) in pixels, arrow length `length` for
 * an axis in the image plane; dir[a] = world axis a's image direction (x right,
 * y down, length <= 1). */
typedef struct rbft_axes {
    int cx, cy, length;
    double dir[3][2];
} rbft_axes;

/* Unit forward (eye to look_at), right and up of the image, as rbf_render's
 * camera: 1, or 0 for a camera with no basis. */
int rbft_camera_basis(const rbf_camera *c, double f[3], double r[3], double u[3]);

/* The triad of camera for a width x height image. 0, or -1 for a camera with
 * no basis (eye at look_at, up along the view). */
int rbft_axes_layout(const rbf_camera *camera, int width, int height, rbft_axes *out);

/* Draws it into rgba (premultiplied linear RGBA, row 0 at the top). Returns 0
 * and fills *out (if not NULL), or -1 (no cairo, an image under 48 x 48, a
 * camera with no basis) and draws nothing. */
int rbft_draw_axes(float *rgba, int width, int height, const rbf_camera *camera, rbft_axes *out);

#ifdef __cplusplus
}
#endif
#endif
