/* Adaptive steps along a ray (rbf_render_params.adaptive_steps; the rule is
 * docs/accuracy.md "Adaptive steps"): samples stay on the fixed grid
 * t_k = (k + 1/2) dt, and a ray takes one sample per interval of w = 3^j
 * grid samples, at the interval's middle sample (w odd keeps it the exact
 * midpoint), blended with step w dt. The width of the interval starting at
 * absolute sample index s is the largest w = 3^j, j <= levels, with
 *   s a multiple of w,  s + w <= k_end,  w^p T <= max(1, footprint(s))^p,
 * T the ray's transmittance before the interval, footprint(s) the pixel
 * footprint at t = s dt in units of dt and p the order of the step error
 * (1: truncated Gaussian, 2: smooth kernel), so that T (w / footprint)^p,
 * the weight of an interval's error, stays <= 1. Every term is the ray's own, so the
 * positions do not depend on packet, width, tile or thread. */
#ifndef RBF_STEPS_H
#define RBF_STEPS_H
#include "camera/camera.h"

#define RBF_STEPS_LEVELS_MAX 8 /* 3^8 = 6561 */

typedef struct rbf_steps {
    int levels;       /* 0: fixed steps */
    int max_width;    /* 3^levels */
    int order;        /* p: 1 or 2 */
    float phase;      /* kbase mod 3^levels: relative index k' is aligned iff k' + phase is */
    float foot0;      /* footprint in steps at the frame's first sample (index kbase) */
    float theta;      /* its growth per step (perspective: the pixel's angle; 0: orthographic) */
    double foot_abs0; /* footprint at t = 0 in steps (orthographic), for absolute indices */
} rbf_steps;

/* levels = floor(log3(max_factor)) (0 for max_factor < 3); kbase: the frame's
 * first sample index (lib/frame/rays.c), 0 for absolute indices; order: p. */
void rbf_steps_setup(const rbf_view *view, int width, int height, double dt, float max_factor,
                     int order, double kbase, rbf_steps *out);

/* The interval width at absolute sample index s (an integer, >= 0) of a ray
 * whose samples end before k_end, transmittance T: the reference's form of
 * the kernels' steps_width (simd/kernel/steps_tpl.h). */
int rbf_steps_width(const rbf_steps *st, double s, double k_end, double T);

#endif
