/* Ray extent and sample range (docs/conventions.md "Ray extent", "Samples"): the ray is
 * clipped to the sigma-expanded box and t >= 0; sample k at (k + 0.5) dt is
 * taken iff t_enter <= t_k < t_exit. Shared by the packet kernels (through
 * rbf_ray_setup) and by the reference, so both take the same samples. */
#ifndef RBF_RAYS_H
#define RBF_RAYS_H

/* Returns 0 when the ray misses the box; else [t_enter, t_exit]. */
int rbf_ray_box(const double o[3], const double d[3], const double lo[3], const double hi[3],
                double *t_enter, double *t_exit);
/* First sample index >= t (k with (k + 0.5) dt >= t), t >= 0. */
double rbf_first_sample_at_or_after(double t, double dt);

struct rbf_view;
/* What rbf_view_box_pixels knows of the box's pixels. */
typedef enum rbf_box_view {
    RBF_BOX_UNBOUNDED = 0, /* no finite bound: any pixel's ray may meet the box */
    RBF_BOX_IN_RECT = 1,   /* only pixels with centres in rect meet it */
    RBF_BOX_UNSEEN = 2     /* no ray of the image meets it (rect is empty) */
} rbf_box_view;
/* Which pixels of the width x height image of view may see the box [lo, hi]:
 * - RBF_BOX_IN_RECT: every ray that meets the box has its pixel centre
 *   (i + 1/2, j + 1/2) in [rect[0], rect[1]] x [rect[2], rect[3]] (exact
 *   arithmetic; add a margin for rounding). The box is in front of a
 *   perspective eye, or the camera is orthographic.
 * - RBF_BOX_UNSEEN: the box lies wholly behind a perspective eye's plane, or
 *   beyond one side of the view (moved out by 1% of the image), by a margin
 *   (1e-2 of the box's size seen from the eye) that covers the rounding of
 *   the rays (double and float) and of the float sphere test; no ray
 *   (t >= 0) meets it, nor any sphere in it. rect = {+inf, -inf, +inf, -inf},
 *   which holds no pixel.
 * - RBF_BOX_UNBOUNDED: neither could be shown (the box reaches across the
 *   eye's plane into the view, the eye is in it, a field of view within 0.006
 *   degrees of 180, a degenerate view); rect is unspecified. */
rbf_box_view rbf_view_box_pixels(const struct rbf_view *view, int width, int height,
                                 const double lo[3], const double hi[3], double rect[4]);

struct rbf_frame;
/* Sample index the rays' float origins are moved to (rays.c): sample k' of a
 * kernel ray is sample kbase + k' of the camera ray. */
double rbf_frame_sample_base(const struct rbf_frame *f);

#endif
