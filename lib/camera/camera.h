/* Camera conventions (docs/conventions.md): pixel (i, j), row 0 at the top, shoots
 * through the image-plane point (i + 0.5, j + 0.5); directions are unit, so t
 * is a world distance; orthographic rays start on the plane through the eye. */
#ifndef RBF_CAMERA_H
#define RBF_CAMERA_H
#include "rbfvol.h"

/* Ray of pixel (i, j): o = o00 + (i+.5) ou + (j+.5) ov, d = normalize(d00 + (i+.5) du + (j+.5) dv).
 * Perspective: ou = ov = 0. Orthographic: du = dv = 0. */
typedef struct rbf_view {
    double o00[3], ou[3], ov[3], d00[3], du[3], dv[3];
} rbf_view;

rbf_status rbf_view_setup(const rbf_camera *cam, int width, int height, rbf_view *view);
/* rbf_view_setup's checks alone, saying what is wrong with the camera. */
rbf_status rbf_camera_check(const rbf_camera *cam, int width, int height);
void rbf_view_ray(const rbf_view *view, int i, int j, double o[3], double d[3]);
/* A lower bound of t at which any ray of the view meets the box [lo, hi]
 * (0 when the eye, or an orthographic ray's start, may be inside it). */
double rbf_view_near(const rbf_view *view, const double lo[3], const double hi[3]);

#endif
