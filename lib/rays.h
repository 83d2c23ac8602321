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
/* The box's projection: every ray of the view that meets the box [lo, hi]
 * has its pixel centre (i + 1/2, j + 1/2) in [rect[0], rect[1]] x [rect[2],
 * rect[3]] (exact arithmetic; add a margin for rounding). Returns 0 when there
 * is no finite bound (part of the box at or behind a perspective eye). */
int rbf_view_box_pixels(const struct rbf_view *view, const double lo[3], const double hi[3],
                        double rect[4]);

struct rbf_frame;
/* Sample index the rays' float origins are moved to (rays.c): sample k' of a
 * kernel ray is sample kbase + k' of the camera ray. */
double rbf_frame_sample_base(const struct rbf_frame *f);

#endif
