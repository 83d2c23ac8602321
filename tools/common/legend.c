/* Colour bar: layout, bar and swatches (legend.h); the labels are legend_text.c's. */
#include "legend.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "attribute_scale.h"
#include "legend_text.h"
#include "tfn_colormap.h"

/* A black rectangle [x0 - fw, x1 + fw) x [y0 - fw, y1 + fw): the frame the bar
 * or a swatch is then painted into, so that one of the background's colour
 * (a white swatch on white) still shows. */
static void frame(float *rgba, int w, int h, int x0, int y0, int x1, int y1, int fw)
{
    static const float black[3] = {0.0f, 0.0f, 0.0f};
    int x, y;
    for (y = y0 - fw; y < y1 + fw; ++y)
        for (x = x0 - fw; x < x1 + fw; ++x)
            rbft_put_pixel(rgba, w, h, x, y, black);
}

static void label(float *rgba, int w, int h, int right, int cy, int scale, float v)
{
    char buf[32];
    snprintf(buf, sizeof buf, "%.3g", (double)v);
    rbft_draw_label(rgba, w, h, right - rbft_label_width(buf, scale),
                    cy - rbft_label_height(scale) / 2, scale, buf);
}

void rbft_draw_legend_spec(float *rgba, int width, int height, const rbft_legend *L)
{
    int scale = height >= 768 ? 3 : height >= 256 ? 2 : 1;
    int bw = width / 40 > 6 ? width / 40 : 6, margin = bw;
    int x1 = width - margin, x0 = x1 - bw, y0 = height / 5, y1 = height - height / 5, x, y, f;
    const int th = rbft_label_height(scale);
    const int sh = bw > th + 2 * scale ? bw : th + 2 * scale; /* swatch: fits a label */
    const int gap = th / 2 + 2 * scale; /* above the bar: clear of its top label */
    const int has_title = L && L->title && L->title[0];
    float rgba_v[4];
    const int num = L && L->num_swatches < RBFT_MAX_FIELDS ? L->num_swatches : RBFT_MAX_FIELDS;
    const int title_h = has_title ? th + 4 * scale : 0;
    int rows = num, col_w = 0; /* swatches per column; columns step leftwards by col_w */
    if (!rgba || !L || !L->bar || L->bar_points < 1 || width < 48 || height < 48 ||
        !(L->hi > L->lo))
        return;
    if (num > 0 || has_title) { /* room above the bar: shorten it */
        int need = gap + num * (sh + 2) + scale + title_h;
        y0 = need > y0 ? need : y0;
        if (y1 - y0 < height / 8) {
            /* the bar keeps an eighth of the image; the swatches that do not fit
             * above it in one column go on in further columns to its left */
            y0 = y1 - height / 8;
            rows = (y0 - gap - scale - title_h) / (sh + 2);
            rows = rows < 1 ? 1 : rows;
        }
    }
    for (f = 0; f < num; ++f) { /* a column: its widest label, the swatch, a gap */
        int w = rbft_label_width(L->swatch_name[f], scale) + 3 * scale + bw + bw;
        col_w = w > col_w ? w : col_w;
    }
    frame(rgba, width, height, x0, y0, x1, y1, scale);
    for (f = 0; f < num; ++f) {
        int sy = y0 - gap - (f % rows + 1) * (sh + 2), dx = (f / rows) * col_w;
        frame(rgba, width, height, x0 - dx, sy, x1 - dx, sy + sh, scale);
    }
    for (y = y0; y < y1; ++y) {
        double t = 1.0 - (double)(y - y0) / (double)(y1 - y0 - 1 > 0 ? y1 - y0 - 1 : 1);
        float v = L->log_scale && L->lo > 0.0f
                      ? (float)(L->lo * pow((double)L->hi / L->lo, t))
                      : (float)(L->lo + t * (L->hi - L->lo));
        if (L->bar_scale) { /* evenly spaced in the attribute's scale, as the image maps it */
            const double t0 = rbft_scale_forward(L->bar_scale, L->bar_linthresh, L->lo),
                         t1 = rbft_scale_forward(L->bar_scale, L->bar_linthresh, L->hi);
            v = (float)(t0 + t * (t1 - t0));
        }
        rbft_tfn_eval(L->bar, L->bar_points, v, rgba_v);
        for (x = x0; x < x1; ++x)
            rbft_put_pixel(rgba, width, height, x, y, rgba_v);
    }
    label(rgba, width, height, x0 - scale * 3, y0, scale, L->hi);
    label(rgba, width, height, x0 - scale * 3, y1 - 1, scale, L->lo);
    if (L->lo < 0.0f && L->hi > 0.0f && !L->log_scale) { /* 0 where the scale puts it */
        const double t0 = rbft_scale_forward(L->bar_scale, L->bar_linthresh, L->lo),
                     t1 = rbft_scale_forward(L->bar_scale, L->bar_linthresh, L->hi);
        const double at = L->bar_scale ? t1 / (t1 - t0) : (double)L->hi / (L->hi - L->lo);
        label(rgba, width, height, x0 - scale * 3, y0 + (int)(at * (y1 - y0 - 1)), scale, 0.0f);
    }
    /* one swatch per field above the bar, the first lowest, each labelled with
     * its name at its left; column by column leftwards when they do not fit */
    for (f = 0; f < num; ++f) {
        int sy = y0 - gap - (f % rows + 1) * (sh + 2), dx = (f / rows) * col_w;
        for (y = sy; y < sy + sh; ++y)
            for (x = x0 - dx; x < x1 - dx; ++x)
                rbft_put_pixel(rgba, width, height, x, y, L->swatch_rgb[f]);
        if (L->swatch_name[f][0])
            rbft_draw_label(rgba, width, height,
                            x0 - dx - scale * 3 - rbft_label_width(L->swatch_name[f], scale),
                            sy + sh / 2 - th / 2, scale, L->swatch_name[f]);
    }
    if (has_title) { /* right-aligned with the bar, above everything else */
        int top = y0 - gap - (num < rows ? num : rows) * (sh + 2) - th - 2 * scale;
        char t[48];
        snprintf(t, sizeof t, "%.47s", L->title);
        rbft_draw_label(rgba, width, height, x1 - rbft_label_width(t, scale), top, scale, t);
    }
}

/* A legend of field 0's transfer function, swatches for fields [0, count) of
 * tfns when there are several, shown = bit mask of fields (0: all). */
static void fields_legend(const rbft_tfns *tfns, int count, float lo, float hi, int log_scale,
                          const char (*names)[16], uint64_t shown, rbft_legend *L)
{
    int f, first = -1;
    memset(L, 0, sizeof *L);
    for (f = 0; f < count && first < 0; ++f)
        if (!shown || (f < 64 && (shown >> f & 1u)))
            first = f;
    if (first < 0)
        return;
    L->bar = tfns->points[first];
    L->bar_points = tfns->num_points[first];
    L->lo = lo;
    L->hi = hi;
    L->log_scale = log_scale;
    for (f = 0; count > 1 && f < count; ++f) {
        const rbf_tfn_point *top = &tfns->points[f][tfns->num_points[f] - 1];
        if (shown && !(f < 64 && (shown >> f & 1u)))
            continue; /* hidden: not in the image, not in the legend */
        memcpy(L->swatch_rgb[L->num_swatches], top->rgba, 3 * sizeof(float));
        if (names && names[f][0])
            snprintf(L->swatch_name[L->num_swatches], 16, "%.15s", names[f]);
        else if (names)
            snprintf(L->swatch_name[L->num_swatches], 16, "%d", f);
        L->num_swatches++;
    }
}

void rbft_draw_legend(float *rgba, int width, int height, const rbft_tfns *tfns, float lo,
                      float hi, int log_scale)
{
    rbft_draw_legend_fields(rgba, width, height, tfns, lo, hi, log_scale, NULL);
}

void rbft_draw_legend_fields(float *rgba, int width, int height, const rbft_tfns *tfns,
                             float lo, float hi, int log_scale, const char (*names)[16])
{
    rbft_legend L;
    if (!tfns || tfns->count < 1)
        return;
    fields_legend(tfns, tfns->count, lo, hi, log_scale, names, 0, &L);
    rbft_draw_legend_spec(rgba, width, height, &L);
}

void rbft_legend_of_desc(const rbft_desc *d, int num_fields, const char (*names)[16],
                         rbft_legend *out)
{
    const rbf_tfn *amap = d->params.attribute_colormap;
    /* projection mode: one map for the fields' sum, whichever are shown */
    uint64_t shown = d->projection_mode ? 0 : d->params.visible_fields;
    int f, first = 0;
    memset(out, 0, sizeof *out);
    if (!d->projection_mode && d->color_by[0] && amap && amap->num_points >= 2) {
        out->bar = amap->points;
        out->bar_points = amap->num_points;
        /* the map spans the scaled range: the labels are the attribute's own values */
        out->bar_scale = d->color_scale;
        out->bar_linthresh = d->color_linthresh;
        out->lo = (float)rbft_scale_inverse(d->color_scale, d->color_linthresh,
                                            amap->points[0].x);
        out->hi = (float)rbft_scale_inverse(d->color_scale, d->color_linthresh,
                                            amap->points[amap->num_points - 1].x);
        out->title = d->color_by;
        return;
    }
    for (f = 0; f < num_fields && f < RBFT_MAX_FIELDS; ++f)
        if (!shown || (f < 64 && (shown >> f & 1u))) {
            first = f;
            break;
        }
    fields_legend(&d->tfns, d->tfns.count < num_fields ? d->tfns.count : num_fields,
                  d->num_field_ranges ? d->field_ranges[first][0] : d->range[0],
                  d->num_field_ranges ? d->field_ranges[first][1] : d->range[1], d->log_scale,
                  names, shown, out);
}
