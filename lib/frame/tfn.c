#include "frame/tfn.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/error.h"

#define MAX_CELLS 4096
/* colours are mixed as sum tau_m c_m over up to 64 fields: with tau <=
 * RBF_TAU_MAX this keeps the sum finite */
#define COLOUR_MAX 1e6

rbf_status rbf_tfn_validate(const rbf_tfn *t, int index)
{
    if (!t->points)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "tfns[%d].points is NULL", index);
    if (t->num_points < 1 || t->num_points > 65536)
        return rbf_fail(RBF_ERR_BAD_TRANSFER_FUNCTION,
                        "tfns[%d].num_points = %d must be in [1, 65536]", index, t->num_points);
    for (int i = 0; i < t->num_points; ++i) {
        const rbf_tfn_point *p = &t->points[i];
        if (!isfinite(p->x))
            return rbf_fail(RBF_ERR_BAD_TRANSFER_FUNCTION, "tfns[%d].points[%d].x = %g is not finite",
                            index, i, (double)p->x);
        for (int c = 0; c < 4; ++c) {
            const float v = p->rgba[c];
            if (!isfinite(v) || (c == 3 && v < 0.0f))
                return rbf_fail(RBF_ERR_BAD_TRANSFER_FUNCTION,
                                "tfns[%d].points[%d].rgba[%d] = %g must be finite%s", index, i, c,
                                (double)v, c == 3 ? " and >= 0" : "");
            if (c < 3 && fabs(v) > COLOUR_MAX)
                return rbf_fail(RBF_ERR_BAD_TRANSFER_FUNCTION,
                                "tfns[%d].points[%d].rgba[%d] = %g is outside the representable "
                                "range |colour| <= %g",
                                index, i, c, (double)v, COLOUR_MAX);
        }
        if (i > 0 && p->x < t->points[i - 1].x)
            return rbf_fail(RBF_ERR_BAD_TRANSFER_FUNCTION,
                            "tfns[%d]: control points must not decrease in x, but x[%d] = %g "
                            "follows x[%d] = %g",
                            index, i, (double)p->x, i - 1, (double)t->points[i - 1].x);
    }
    return RBF_OK;
}

double rbf_tfn_extinction(double a, double opacity_scale)
{
    const double tau = a * opacity_scale;
    return tau < RBF_TAU_MAX ? tau : RBF_TAU_MAX;
}

void rbf_tfn_eval(const rbf_tfn *t, double v, double rgba[4])
{
    const rbf_tfn_point *p = t->points;
    const int n = t->num_points;
    if (!(v > p[0].x) || v > p[n - 1].x) { /* also NaN: the first colour */
        const rbf_tfn_point *end = v > p[n - 1].x ? &p[n - 1] : &p[0];
        for (int c = 0; c < 4; ++c)
            rgba[c] = end->rgba[c];
        return;
    }
    int lo = 0, hi = n - 1; /* p[lo].x < v <= p[hi].x: bisect */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (p[mid].x < v)
            lo = mid;
        else
            hi = mid;
    }
    double s = (v - p[lo].x) / ((double)p[hi].x - p[lo].x);
    for (int c = 0; c < 4; ++c)
        rgba[c] = p[lo].rgba[c] + s * ((double)p[hi].rgba[c] - p[lo].rgba[c]);
}

rbf_status rbf_tfn_table_build(const rbf_tfn *t, float opacity_scale, rbf_tfn_table *out)
{
    memset(out, 0, sizeof *out);
    const int n = t->num_points;
    const double x0 = t->points[0].x, x1 = t->points[n - 1].x;
    double min_seg = x1 - x0; /* the shortest segment of non-zero width */
    for (int i = 1; i < n; ++i) {
        double seg = (double)t->points[i].x - t->points[i - 1].x;
        min_seg = seg > 0.0 && seg < min_seg ? seg : min_seg;
    }
    /* Cells no longer than the shortest segment hold at most one kink, so the
     * kernel's segment search takes one step; capped for memory. */
    double want = min_seg > 0.0 ? ceil((x1 - x0) / min_seg) : 1.0;
    int cells = want > MAX_CELLS ? MAX_CELLS : (want < 1 ? 1 : (int)want);
    const size_t per = (size_t)n + 1; /* each per-point array, with a pad */
    float *block = calloc((size_t)cells + 10 * per, sizeof(float));
    if (!block)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate a transfer function table");
    out->block = block;
    out->cell_segment = block;
    out->x = block + cells;
    out->inv_w = out->x + per;
    for (int c = 0; c < 4; ++c) {
        out->c[c] = out->inv_w + per + (size_t)c * per;
        out->dc[c] = out->inv_w + per + (size_t)(4 + c) * per;
    }
    out->num_points = n;
    out->x_first = (float)x0;
    out->x_last = (float)x1;
    out->inv_cell = x1 > x0 ? (float)(cells / (x1 - x0)) : 0.0f;
    out->last_cell = (float)(cells - 1);
    for (int i = 0; i < n; ++i) {
        out->x[i] = t->points[i].x;
        for (int c = 0; c < 4; ++c) {
            const double v = t->points[i].rgba[c];
            out->c[c][i] = (float)(c == 3 ? rbf_tfn_extinction(v, opacity_scale) : v);
        }
    }
    out->x[n] = out->x[n - 1];
    for (int c = 0; c < 4; ++c)
        out->c_last[c] = out->c[c][n - 1];
    for (int i = 0; i + 1 < n; ++i) {
        const double w = (double)t->points[i + 1].x - t->points[i].x, inv = 1.0 / w;
        out->inv_w[i] = w > 0.0 && inv < FLT_MAX ? (float)inv : FLT_MAX;
        for (int c = 0; c < 4; ++c)
            out->dc[c][i] = (float)((double)out->c[c][i + 1] - out->c[c][i]);
    }
    /* The kernel computes its cell in float, which may put a value a hair
     * below a cell's start into it: start each cell at the segment holding a
     * point slightly (1e-5 of the range, >> float rounding) before the cell. */
    int seg = 0;
    for (int k = 0; k < cells; ++k) {
        double probe = x0 + (x1 - x0) * ((double)k / cells - 1e-5);
        while (seg + 1 < n - 1 && t->points[seg + 1].x < probe)
            ++seg;
        out->cell_segment[k] = (float)seg;
    }
    double zero[4];
    rbf_tfn_eval(t, 0.0, zero);
    out->transparent_at_zero = rbf_tfn_extinction(zero[3], opacity_scale) == 0.0;
    return RBF_OK;
}

void rbf_tfn_table_free(rbf_tfn_table *t)
{
    free(t->block);
    memset(t, 0, sizeof *t);
}
