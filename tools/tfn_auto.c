/* Ranges and peak opacity from sampled Phi (tfn_auto.h). */
#include "tfn_auto.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define Q_HI 0.995
#define Q_LOG_LO 0.02

int rbft_values_signed(const rbft_particles *p)
{
    size_t i, neg = 0, pos = 0;
    if (!p->values)
        return 0;
    for (i = 0; i < p->n; ++i) {
        neg += p->values[i] < 0.0f;
        pos += p->values[i] > 0.0f;
    }
    return neg > 0 && pos > 0;
}

rbft_status rbft_auto_range(const rbft_phi_samples *s, int values_signed, int log_scale,
                            float range[2], int *is_signed, rbft_error *err)
{
    return rbft_auto_range_field(s, -1, values_signed, log_scale, range, is_signed, err);
}

/* Whether sample i belongs to field (-1: any). */
static int of_field(const rbft_phi_samples *s, size_t i, int field)
{
    return field < 0 || (s->field ? s->field[i] : 0) == field;
}

rbft_status rbft_auto_range_field(const rbft_phi_samples *s, int field, int values_signed,
                                  int log_scale, float range[2], int *is_signed,
                                  rbft_error *err)
{
    size_t i, npos = 0, nneg = 0;
    float *pos, *neg, phi_pos, phi_neg;
    if (!s || !range || !is_signed)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "auto range: NULL argument");
    *is_signed = 0;
    if (s->count == 0)
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "auto range: the field is 0 wherever the camera looks (give --range "
                         "LO:HI, or check the camera)");
    pos = (float *)malloc(s->count * sizeof *pos);
    neg = (float *)malloc(s->count * sizeof *neg);
    if (!pos || !neg) {
        free(pos);
        free(neg);
        return rbft_fail(err, RBFT_ERR_MEMORY, "auto range: out of memory");
    }
    for (i = 0; i < s->count; ++i) {
        if (!of_field(s, i, field))
            continue;
        if (s->phi[i] > 0.0f)
            pos[npos++] = s->phi[i];
        else if (s->phi[i] < 0.0f)
            neg[nneg++] = -s->phi[i];
    }
    if (npos + nneg == 0) {
        free(pos);
        free(neg);
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "auto range: field %d is 0 wherever the "
                         "camera looks (give --range LO:HI, or check the camera)", field);
    }
    phi_pos = npos ? rbft_quantile(pos, npos, Q_HI) : 0.0f;
    phi_neg = nneg ? rbft_quantile(neg, nneg, Q_HI) : 0.0f;
    if (!log_scale && nneg > 0 &&
        (values_signed ||
         ((double)nneg >= 0.02 * (double)(npos + nneg) && phi_neg >= 0.01f * phi_pos))) {
        float m = phi_pos > phi_neg ? phi_pos : phi_neg;
        *is_signed = 1;
        range[0] = -m;
        range[1] = m;
    } else if (log_scale) {
        if (npos == 0) {
            free(pos);
            free(neg);
            return rbft_fail(err, RBFT_ERR_ARGUMENT,
                             "--log: the field has no positive values where the camera looks");
        }
        range[1] = phi_pos;
        range[0] = rbft_quantile(pos, npos, Q_LOG_LO);
        if (!(range[0] < range[1]))
            range[0] = range[1] * 1e-3f;
    } else if (npos > 0) {
        range[0] = 0.0f;
        range[1] = phi_pos;
    } else { /* only negative values: show them from their extent up to 0 */
        range[0] = -phi_neg;
        range[1] = 0.0f;
    }
    free(pos);
    free(neg);
    if (!(range[1] > range[0]) || !isfinite(range[0]) || !isfinite(range[1]))
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "auto range: the field has no spread where the camera looks (give "
                         "--range LO:HI)");
    return RBFT_OK;
}

float rbft_opacity_shape(float v, float lo, float hi, int log_scale)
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

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

float rbft_auto_peak(const rbft_phi_samples *s, float lo, float hi, int log_scale)
{
    const float r[1][2] = {{lo, hi}};
    return rbft_auto_peak_fields(s, r, 1, log_scale);
}

float rbft_auto_peak_fields(const rbft_phi_samples *s, const float (*ranges)[2], int num_ranges,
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
        tau[s->ray[i]] += rbft_opacity_shape(s->phi[i], r[0], r[1], log_scale) * s->step;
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
    return med > 0.0f ? RBFT_AUTO_TAU / med : fallback;
}

rbft_status rbft_auto_ranges(const rbft_phi_samples *s, int num_fields, int values_signed,
                             int log_scale, float range[2], float (*ranges)[2], int *is_signed,
                             rbft_error *err)
{
    int f;
    rbft_status st;
    if (num_fields < 1 || num_fields > RBFT_MAX_FIELDS)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "auto ranges: %d fields (1 .. %d)", num_fields,
                         RBFT_MAX_FIELDS);
    st = rbft_auto_range(s, values_signed, log_scale, range, is_signed, err);
    if (st != RBFT_OK)
        return st;
    for (f = 0; f < num_fields; ++f) {
        int sgn = 0;
        float r[2] = {range[0], range[1]};
        rbft_error ignored;
        ranges[f][0] = range[0];
        ranges[f][1] = range[1];
        if (num_fields > 1 &&
            rbft_auto_range_field(s, f, values_signed, log_scale, r, &sgn, &ignored) == RBFT_OK) {
            ranges[f][0] = r[0];
            ranges[f][1] = r[1];
        }
    }
    return RBFT_OK;
}
