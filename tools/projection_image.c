#include "projection_image.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tfn_colormap.h"

/* black - purple - orange - pale yellow, opaque; x in [0, 1] */
static const float map_rgb[5][3] = {
    {0.0f, 0.0f, 0.02f}, {0.33f, 0.06f, 0.43f}, {0.73f, 0.21f, 0.33f},
    {0.98f, 0.55f, 0.04f}, {0.99f, 1.0f, 0.64f}};

void rbft_projection_legend(double lo, double hi, int log_scale, rbft_tfns *out)
{
    const int n = RBFT_MAX_TFN_POINTS;
    rbf_tfn_point unit[5];
    memset(out, 0, sizeof *out);
    for (int k = 0; k < 5; ++k) {
        unit[k].x = (float)k / 4.0f;
        for (int c = 0; c < 3; ++c)
            unit[k].rgba[c] = map_rgb[k][c];
        unit[k].rgba[3] = 1.0f;
    }
    /* n points at the values whose colour the image shows: geometric for log */
    for (int k = 0; k < n; ++k) {
        const double t = (double)k / (n - 1);
        out->points[0][k].x = (float)(log_scale ? lo * pow(hi / lo, t) : lo + t * (hi - lo));
        rbft_tfn_eval(unit, 5, (float)t, out->points[0][k].rgba);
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
        rbf_tfn_point pts[5];
        for (int k = 0; k < 5; ++k) {
            pts[k].x = (float)(x0 + (x1 - x0) * k / 4.0);
            for (int c = 0; c < 3; ++c)
                pts[k].rgba[c] = map_rgb[k][c];
            pts[k].rgba[3] = 1.0f;
        }
        const rbf_tfn map = {pts, 5};
        st = rbf_projection_colorize(v, 1, 0, &map, log_scale, fb);
    }
    free(v);
    return st;
}
