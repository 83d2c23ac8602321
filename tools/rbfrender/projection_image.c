#include "projection_image.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tfn_colormap.h"

/* The projection's colour map: inferno (linear RGB, as every loaded map),
 * opaque, over [x0, x1]. */
static void opaque_inferno(float x0, float x1, rbf_tfn_point pts[RBFT_MAX_TFN_POINTS], int *n)
{
    rbft_error err;
    memset(&err, 0, sizeof err);
    if (rbft_tfn_ramp("inferno", x0, x1, 1.0f, pts, n, &err) != RBFT_OK) { /* cannot fail */
        *n = 1;
        memset(pts, 0, sizeof *pts);
    }
    for (int k = 0; k < *n; ++k)
        pts[k].rgba[3] = 1.0f;
}

void rbft_projection_legend(double lo, double hi, int log_scale, rbft_tfns *out)
{
    const int n = RBFT_MAX_TFN_POINTS;
    rbf_tfn_point unit[RBFT_MAX_TFN_POINTS];
    int nu;
    memset(out, 0, sizeof *out);
    opaque_inferno(0.0f, 1.0f, unit, &nu);
    /* n points at the values whose colour the image shows: geometric for log */
    for (int k = 0; k < n; ++k) {
        const double t = (double)k / (n - 1);
        out->points[0][k].x = (float)(log_scale ? lo * pow(hi / lo, t) : lo + t * (hi - lo));
        rbft_tfn_eval(unit, nu, (float)t, out->points[0][k].rgba);
    }
    for (int k = 1; k < n; ++k) /* float rounding must keep x increasing */
        if (!(out->points[0][k].x > out->points[0][k - 1].x))
            out->points[0][k].x = nextafterf(out->points[0][k - 1].x, INFINITY);
    out->num_points[0] = n;
    out->count = 1;
}

rbf_status rbft_projection_image(const rbf_scene *scene, const rbf_camera *camera,
                                 const rbf_render_params *params, int num_fields, int log_scale,
                                 rbf_framebuffer *fb, rbf_render_stats *stats, double *lo,
                                 double *hi)
{
    const size_t n = (size_t)params->width * (size_t)params->height;
    float *v = malloc(n * (size_t)num_fields * sizeof *v);
    if (!v)
        return RBF_ERR_OUT_OF_MEMORY;
    rbf_status st = rbf_render_projection(scene, camera, params, v, stats);
    double top = 0.0;
    for (size_t i = 0; st == RBF_OK && i < n; ++i) {
        double sum = 0.0;
        for (int m = 0; m < num_fields; ++m)
            sum += v[i * num_fields + m];
        v[i] = (float)sum; /* in place: pixel i's sum overwrites entry i <= i * M */
        top = sum > top ? sum : top;
    }
    if (st == RBF_OK) {
        if (!(top > 0.0))
            top = 1.0;
        *hi = top;
        *lo = log_scale ? top * 1e-4 : 0.0;
        const double x0 = log_scale ? log10(*lo) : 0.0, x1 = log_scale ? log10(*hi) : top;
        rbf_tfn_point pts[RBFT_MAX_TFN_POINTS];
        int np;
        opaque_inferno((float)x0, (float)x1, pts, &np);
        const rbf_tfn map = {pts, np};
        st = rbf_projection_colorize(v, 1, 0, &map, log_scale, fb);
    }
    free(v);
    return st;
}
