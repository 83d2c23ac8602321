/* The scale bar (overlay_scale.h): a round length at the focal plane, a white
 * bar drawn by cairo (pixel-aligned, so its length is exact), labelled. */
#include "overlay_scale.h"

#include <math.h>
#include <stdio.h>

#include "legend_text.h"

#define PI_D 3.14159265358979323846

#ifdef RBFT_HAVE_CAIRO
#include <cairo.h>
#endif

int rbft_overlays_available(void)
{
#ifdef RBFT_HAVE_CAIRO
    return 1;
#else
    return 0;
#endif
}

double rbft_world_per_pixel(const rbf_camera *camera, int height)
{
    double d2 = 0.0, u;
    int i;
    if (!camera || height <= 0)
        return 0.0;
    if (camera->projection == RBF_ORTHOGRAPHIC)
        u = camera->height / height;
    else {
        for (i = 0; i < 3; ++i)
            d2 += (camera->look_at[i] - camera->eye[i]) * (camera->look_at[i] - camera->eye[i]);
        u = 2.0 * sqrt(d2) * tan(camera->fovy_degrees * PI_D / 360.0) / height;
    }
    return isfinite(u) && u > 0.0 ? u : 0.0;
}

double rbft_scale_bar_length(double world_width)
{
    static const double steps[3] = {1.0, 2.0, 5.0};
    const double target = 0.2 * world_width;
    double best = 0.0, best_err = HUGE_VAL, p;
    int k, i;
    if (!(world_width > 0.0) || !isfinite(world_width))
        return 0.0;
    k = (int)floor(log10(target));
    for (p = pow(10.0, k - 1); p <= pow(10.0, k + 1) * 1.5; p *= 10.0)
        for (i = 0; i < 3; ++i) {
            const double err = fabs(log(steps[i] * p / target));
            if (err < best_err) {
                best_err = err;
                best = steps[i] * p;
            }
        }
    return best;
}

int rbft_draw_scale_bar(float *rgba, int width, int height, const rbf_camera *camera,
                        const char *unit, rbft_scale_bar *out)
{
#ifdef RBFT_HAVE_CAIRO
    const int scale = height >= 768 ? 3 : height >= 256 ? 2 : 1; /* the legend's sizes */
    const double upp = rbft_world_per_pixel(camera, height);
    const int th = 3 * scale, margin = 8 * scale, pad = scale;
    double len;
    int len_px, x0, y0, sw, sh, stride;
    char label[64];
    cairo_surface_t *s;
    cairo_t *cr;
    if (!rgba || width < 48 || height < 48 || upp <= 0.0)
        return -1;
    len = rbft_scale_bar_length(upp * width);
    len_px = (int)lround(len / upp);
    if (len_px < 1 || len_px > width - 2 * margin)
        return -1;
    x0 = margin;
    y0 = height - margin - th;
    /* the bar, black outline `pad` wide, on its own surface */
    sw = len_px + 2 * pad;
    sh = th + 2 * pad;
    s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, sw, sh);
    cr = cairo_create(s);
    if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
        cairo_destroy(cr);
        cairo_surface_destroy(s);
        return -1;
    }
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_rectangle(cr, 0, 0, sw, sh);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_rectangle(cr, pad, pad, len_px, th);
    cairo_fill(cr);
    cairo_surface_flush(s);
    stride = cairo_image_surface_get_stride(s);
    rbft_composite_argb32(rgba, width, height, x0 - pad, y0 - pad, cairo_image_surface_get_data(s),
                          stride, sw, sh);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    snprintf(label, sizeof label, "%g %s", len, unit && *unit ? unit : "units");
    rbft_draw_label(rgba, width, height, x0, y0 - pad - 3 * scale - rbft_label_height(scale), scale,
                    label);
    if (out) {
        out->length = len;
        out->length_px = len_px;
        out->x0 = x0;
        out->y0 = y0;
        out->thickness = th;
    }
    return 0;
#else
    (void)rgba;
    (void)width;
    (void)height;
    (void)camera;
    (void)unit;
    (void)out;
    return -1;
#endif
}
