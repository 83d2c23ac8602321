/* Value ranges and peak opacity from sampled Phi (rbfvol_io.h: rbf_auto_range,
 * rbf_auto_peak): percentiles of the samples, so that a file's first image is
 * neither empty nor a saturated block. */
#include "io_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define Q_HI 0.995     /* the top of a range: the 99.5th percentile */
#define Q_LOG_LO 0.02  /* the bottom of a log range: the 2nd percentile */

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

/* The value at fraction q in [0, 1] of v[0..n) (n >= 1), nearest rank; v is sorted. */
static float quantile(float *v, size_t n, double q)
{
    qsort(v, n, sizeof *v, cmp_float);
    return v[(size_t)(q * (double)(n - 1) + 0.5)];
}

int rbf_particle_values_signed(const rbf_particle_data *p)
{
    size_t i, neg = 0, pos = 0;
    if (!p || !p->value)
        return 0;
    for (i = 0; i < p->n; ++i) {
        neg += p->value[i] < 0.0f;
        pos += p->value[i] > 0.0f;
    }
    return neg > 0 && pos > 0;
}

/* Whether sample i belongs to field (-1: any). */
static int of_field(const rbf_phi_samples *s, size_t i, int field)
{
    return field < 0 || (s->field ? s->field[i] : 0) == field;
}

/* The range from the positive values pos[0..npos) and the negated negative ones
 * neg[0..nneg) (both nonempty together); 0, or the message of what is missing. */
static const char *range_of(float *pos, size_t npos, float *neg, size_t nneg, int values_signed,
                            int log_scale, float range[2], int *is_signed)
{
    float phi_pos = npos ? quantile(pos, npos, Q_HI) : 0.0f;
    float phi_neg = nneg ? quantile(neg, nneg, Q_HI) : 0.0f;
    if (!log_scale && nneg > 0 &&
        (values_signed ||
         ((double)nneg >= 0.02 * (double)(npos + nneg) && phi_neg >= 0.01f * phi_pos))) {
        float m = phi_pos > phi_neg ? phi_pos : phi_neg;
        *is_signed = 1;
        range[0] = -m;
        range[1] = m;
    } else if (log_scale) {
        if (npos == 0)
            return "log scale: the field has no positive values where the camera looks";
        range[1] = phi_pos;
        range[0] = quantile(pos, npos, Q_LOG_LO);
        if (!(range[0] < range[1]))
            range[0] = range[1] * 1e-3f;
    } else if (npos > 0) {
        range[0] = 0.0f;
        range[1] = phi_pos;
    } else { /* only negative values: show them from their extent up to 0 */
        range[0] = -phi_neg;
        range[1] = 0.0f;
    }
    if (!(range[1] > range[0]) || !isfinite(range[0]) || !isfinite(range[1]))
        return "the field has no spread where the camera looks";
    return NULL;
}

rbf_status rbf_auto_range(const rbf_phi_samples *s, int field, int values_signed,
                          int log_scale, float range[2], int *is_signed, rbf_io_error *err)
{
    rbf_io_error local;
    size_t i, npos = 0, nneg = 0;
    float *pos, *neg;
    const char *why;
    if (!err)
        err = &local;
    io_error_reset(err, NULL);
    if (!s || !range || !is_signed)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "auto range: %s is NULL",
                       !s ? "samples" : !range ? "range" : "is_signed");
    if (field < -1 || field >= RBF_PHI_MAX_FIELDS)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "auto range: field = %d not in [-1, %d)",
                       field, RBF_PHI_MAX_FIELDS);
    *is_signed = 0;
    if (s->count == 0 || !s->phi)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0,
                       "auto range: the field is 0 wherever the camera looks");
    pos = (float *)malloc(s->count * sizeof *pos);
    neg = (float *)malloc(s->count * sizeof *neg);
    if (!pos || !neg) {
        free(pos);
        free(neg);
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "auto range: out of memory");
    }
    for (i = 0; i < s->count; ++i) {
        if (!of_field(s, i, field))
            continue;
        if (s->phi[i] > 0.0f)
            pos[npos++] = s->phi[i];
        else if (s->phi[i] < 0.0f)
            neg[nneg++] = -s->phi[i];
    }
    why = npos + nneg == 0 ? "" : range_of(pos, npos, neg, nneg, values_signed, log_scale, range,
                                           is_signed);
    free(pos);
    free(neg);
    if (why && !why[0])
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0,
                       "auto range: field %d is 0 wherever the camera looks", field);
    if (why)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "auto range: %s", why);
    return RBF_OK;
}

rbf_status rbf_auto_ranges(const rbf_phi_samples *s, int num_fields, int values_signed,
                           int log_scale, float range[2], float (*ranges)[2], int *is_signed,
                           rbf_io_error *err)
{
    rbf_io_error local;
    rbf_status st;
    int f;
    if (!err)
        err = &local;
    io_error_reset(err, NULL);
    if (num_fields < 1 || num_fields > RBF_PHI_MAX_FIELDS)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "auto ranges: num_fields = %d not in "
                       "[1, %d]", num_fields, RBF_PHI_MAX_FIELDS);
    if (!ranges)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "auto ranges: ranges is NULL");
    if ((st = rbf_auto_range(s, -1, values_signed, log_scale, range, is_signed, err)) != RBF_OK)
        return st;
    for (f = 0; f < num_fields; ++f) {
        int sgn = 0;
        float r[2] = {range[0], range[1]};
        ranges[f][0] = range[0];
        ranges[f][1] = range[1];
        if (num_fields > 1 &&
            rbf_auto_range(s, f, values_signed, log_scale, r, &sgn, NULL) == RBF_OK) {
            ranges[f][0] = r[0];
            ranges[f][1] = r[1];
        }
    }
    return RBF_OK;
}

float rbf_opacity_shape(float v, float lo, float hi, int log_scale)
{
    double t;
    if (lo < 0.0f && hi > 0.0f && !log_scale)
        t = fabs((double)v) / (-lo > hi ? -lo : hi);
    else if (log_scale)
        t = v > 0.0f ? log((double)v / lo) / log((double)hi / lo) : 0.0;
    else
        t = ((double)v - lo) / ((double)hi - lo);
    return (float)(t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t);
}

float rbf_auto_peak(const rbf_phi_samples *s, const float (*ranges)[2], int num_ranges,
                    int log_scale)
{
    float *tau = s && s->num_rays > 0 ? (float *)calloc((size_t)s->num_rays, sizeof *tau)
                                      : NULL;
    float fallback = s && s->step > 0.0f ? 1.0f / s->step : 1.0f, med;
    size_t i, m = 0;
    if (!tau)
        return fallback;
    if (!ranges || num_ranges < 1) {
        free(tau);
        return fallback;
    }
    for (i = 0; i < s->count; ++i) {
        int f = s->field ? s->field[i] : 0;
        const float *r = ranges[f < num_ranges ? f : num_ranges - 1];
        if (s->ray[i] < (uint32_t)s->num_rays) /* a caller's samples: stay inside tau */
            tau[s->ray[i]] += rbf_opacity_shape(s->phi[i], r[0], r[1], log_scale) * s->step;
    }
    for (i = 0; i < (size_t)s->num_rays; ++i)
        if (tau[i] > 0.0f)
            tau[m++] = tau[i];
    if (m == 0) {
        free(tau);
        return fallback;
    }
    qsort(tau, m, sizeof *tau, cmp_float);
    med = tau[m / 2];
    free(tau);
    return med > 0.0f ? RBF_AUTO_TAU / med : fallback;
}
