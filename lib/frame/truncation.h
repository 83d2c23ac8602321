/* Amplitude-aware truncation (rbf_render_params.amplitude_tolerance; the
 * rule is docs/accuracy.md "Amplitude-aware truncation"): particle i's
 * support ends where its term kappa |k_i| g(d) falls below the tolerance
 * times its field's transfer-function range (x_last - x_first), so faint
 * particles have smaller supports (or none) and cost fewer evaluations. */
#ifndef RBF_TRUNCATION_H
#define RBF_TRUNCATION_H
#include <stddef.h>

#include "scene/particles.h"
#include "rbfvol.h"

/* The squared support factor s_i^2 (support radius s_i r_i) of a particle of
 * value k in a field of transfer-function range `range`: the largest s <=
 * sigma with kappa |k| (exp(-s^2/2) - offset) scale >= tol range (offset,
 * scale: the kernel shape, lib/frame/kernel_shape.h); 0 if even the peak is below. */
double rbf_support_factor2(double sigma, rbf_kernel kernel, double kappa, double k, double tol,
                           double range);

/* The transfer function's value range (x_last - x_first; 1 if it is a point). */
double rbf_tfn_range(const rbf_tfn *tf);

/* Every particle's s_i^2 for the params' kernel, sigma, kappa and tolerance,
 * as float capped at cap2 (the kernels' sigma2_eff), or in double (out_d);
 * returns NULL / 0 on allocation failure. */
float *rbf_support_table(const rbf_particles *p, const rbf_tfn *tfns,
                         const rbf_render_params *params, double cap2);
double *rbf_support_table_d(const rbf_particles *p, const rbf_tfn *tfns,
                            const rbf_render_params *params);

#endif
