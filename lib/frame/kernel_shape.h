/* The kernel shapes (rbf_kernel, docs/accuracy.md) in one place, so that the
 * reference, the projection and the grid baseline add the same term:
 * g(d) = scale * (exp(-d^2 / 2r^2) - offset) for d <= sigma r, else 0.
 * Truncated Gaussian: scale 1, offset 0. Smooth: offset e^(-sigma^2/2) (the
 * Gaussian's value at the edge), scale 1 / (1 - offset) (the peak stays 1). */
#ifndef RBF_KERNEL_SHAPE_H
#define RBF_KERNEL_SHAPE_H
#include <math.h>

#include "rbfvol.h"

typedef struct rbf_kernel_shape {
    double offset, scale;
} rbf_kernel_shape;

static inline rbf_kernel_shape rbf_kernel_shape_of(rbf_kernel kernel, double sigma)
{
    rbf_kernel_shape s = {0.0, 1.0};
    if (kernel == RBF_KERNEL_SMOOTH) {
        s.offset = exp(-0.5 * sigma * sigma);
        s.scale = 1.0 / (1.0 - s.offset);
    }
    return s;
}

/* g at squared distance d2 from a particle of radius r, in double. */
static inline double rbf_kernel_eval(const rbf_kernel_shape *s, double d2, double r, double sigma)
{
    if (d2 > sigma * sigma * r * r)
        return 0.0;
    return s->scale * (exp(-d2 / (2.0 * r * r)) - s->offset);
}

/* Integral of g along a line over t in [t0, t1] (clipped to the support),
 * for a particle at impact parameter b (squared: b2) whose closest point is at
 * t = tc: the closed form with erf (the projection mode). */
static inline double rbf_kernel_line_integral(const rbf_kernel_shape *s, double b2, double tc,
                                              double t0, double t1, double r, double sigma)
{
    const double h2 = sigma * sigma * r * r - b2;
    if (h2 <= 0.0)
        return 0.0;
    const double h = sqrt(h2);
    const double a = fmax(t0, tc - h), e = fmin(t1, tc + h);
    if (!(e > a))
        return 0.0;
    const double k = 1.0 / (sqrt(2.0) * r);
    const double gauss = exp(-b2 / (2.0 * r * r)) * r * 1.2533141373155003 /* sqrt(pi / 2) */ *
                         (erf((e - tc) * k) - erf((a - tc) * k));
    return s->scale * (gauss - s->offset * (e - a));
}

#endif
