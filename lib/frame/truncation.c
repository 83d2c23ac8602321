#include "frame/truncation.h"

#include <math.h>
#include <stdlib.h>

#include "frame/kernel_shape.h"

double rbf_support_factor2(double sigma, rbf_kernel kernel, double kappa, double k, double tol,
                           double range)
{
    const rbf_kernel_shape sh = rbf_kernel_shape_of(kernel, sigma);
    const double amp = kappa * fabs(k) * sh.scale; /* the term is amp (g - offset) */
    if (!(amp > 0.0))
        return 0.0;
    const double g = sh.offset + tol * range / amp; /* the smallest g kept */
    if (g >= 1.0)
        return 0.0;
    const double s2 = -2.0 * log(g);
    return s2 < sigma * sigma ? s2 : sigma * sigma;
}

double rbf_tfn_range(const rbf_tfn *tf)
{
    const double r = (double)tf->points[tf->num_points - 1].x - (double)tf->points[0].x;
    return r > 0.0 ? r : 1.0;
}

double *rbf_support_table_d(const rbf_particles *p, const rbf_tfn *tfns,
                            const rbf_render_params *params)
{
    double *s2 = malloc((p->n ? p->n : 1) * sizeof *s2);
    if (!s2)
        return NULL;
    for (size_t i = 0; i < p->n; ++i) {
        const uint32_t m = p->field ? p->field[i] : 0;
        const double k = p->value ? p->value[i] : p->value_const;
        s2[i] = rbf_support_factor2(params->sigma, params->kernel, params->kappa, k,
                                    params->amplitude_tolerance, rbf_tfn_range(&tfns[m]));
    }
    return s2;
}

float *rbf_support_table(const rbf_particles *p, const rbf_tfn *tfns,
                         const rbf_render_params *params, double cap2)
{
    double *d = rbf_support_table_d(p, tfns, params);
    float *s2 = d ? malloc((p->n ? p->n : 1) * sizeof *s2 + 64) : NULL; /* + a vector's read */
    if (s2)
        for (size_t i = 0; i < p->n; ++i)
            s2[i] = (float)(d[i] < cap2 ? d[i] : cap2);
    free(d);
    return s2;
}
