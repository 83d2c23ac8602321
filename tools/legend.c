/* Colour bar and a 3x5 pixel font (legend.h). */
#include "legend.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "tfn_colormap.h"

/* 3x5 glyphs, one row per entry, bit 2 = left column: digits and number signs,
 * then letters (element symbols, "type 2", "field 1" as legend labels). */
static const char glyph_chars[] = "0123456789.-+e "
                                  "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                  "abcdfghijklmnopqrstuvwxyz";
static const unsigned char glyphs[][5] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 2, 2}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7},
    {0, 0, 0, 0, 2}, {0, 0, 7, 0, 0}, {0, 2, 7, 2, 0}, {0, 2, 7, 4, 3}, {0, 0, 0, 0, 0},
    /* A-Z */
    {2, 5, 7, 5, 5}, {6, 5, 6, 5, 6}, {3, 4, 4, 4, 3}, {6, 5, 5, 5, 6}, {7, 4, 6, 4, 7},
    {7, 4, 6, 4, 4}, {3, 4, 5, 5, 3}, {5, 5, 7, 5, 5}, {7, 2, 2, 2, 7}, {1, 1, 1, 5, 2},
    {5, 5, 6, 5, 5}, {4, 4, 4, 4, 7}, {5, 7, 7, 5, 5}, {6, 5, 5, 5, 5}, {2, 5, 5, 5, 2},
    {6, 5, 6, 4, 4}, {2, 5, 5, 6, 3}, {6, 5, 6, 5, 5}, {3, 4, 2, 1, 6}, {7, 2, 2, 2, 2},
    {5, 5, 5, 5, 7}, {5, 5, 5, 5, 2}, {5, 5, 7, 7, 5}, {5, 5, 2, 5, 5}, {5, 5, 2, 2, 2},
    {7, 1, 2, 4, 7},
    /* a-z without e (above) */
    {0, 3, 5, 5, 3}, {4, 6, 5, 5, 6}, {0, 3, 4, 4, 3}, {1, 3, 5, 5, 3}, {1, 2, 7, 2, 2},
    {0, 3, 5, 3, 6}, {4, 6, 5, 5, 5}, {2, 0, 2, 2, 2}, {1, 0, 1, 5, 2}, {4, 5, 6, 6, 5},
    {2, 2, 2, 2, 3}, {0, 6, 7, 7, 5}, {0, 6, 5, 5, 5}, {0, 2, 5, 5, 2}, {0, 6, 5, 6, 4},
    {0, 3, 5, 3, 1}, {0, 6, 5, 4, 4}, {0, 3, 6, 1, 6}, {2, 7, 2, 2, 1}, {0, 5, 5, 5, 3},
    {0, 5, 5, 5, 2}, {0, 5, 7, 7, 2}, {0, 5, 2, 2, 5}, {0, 5, 5, 3, 6}, {0, 7, 2, 4, 7},
};

static void put(float *rgba, int w, int h, int x, int y, const float rgb[3])
{
    float *p;
    if (x < 0 || y < 0 || x >= w || y >= h)
        return;
    p = rgba + 4 * ((size_t)y * (size_t)w + (size_t)x);
    p[0] = rgb[0];
    p[1] = rgb[1];
    p[2] = rgb[2];
    p[3] = 1.0f;
}

int rbft_draw_text(float *rgba, int width, int height, int x, int y, int scale,
                   const char *text, const float rgb[3])
{
    int x0 = x;
    for (; *text; ++text) {
        const char *g = strchr(glyph_chars, *text);
        int row, col, i, j;
        if (!g || !*text)
            continue;
        for (row = 0; row < 5; ++row)
            for (col = 0; col < 3; ++col)
                if (glyphs[g - glyph_chars][row] & (4 >> col))
                    for (j = 0; j < scale; ++j)
                        for (i = 0; i < scale; ++i)
                            put(rgba, width, height, x + col * scale + i, y + row * scale + j,
                                rgb);
        x += 4 * scale;
    }
    return x - x0;
}

static int text_width(const char *s, int scale) { return (int)strlen(s) * 4 * scale - scale; }

static void label(float *rgba, int w, int h, int right, int cy, int scale, float v)
{
    static const float white[3] = {1.0f, 1.0f, 1.0f};
    char buf[32];
    snprintf(buf, sizeof buf, "%.3g", (double)v);
    rbft_draw_text(rgba, w, h, right - text_width(buf, scale), cy - 5 * scale / 2, scale, buf,
                   white);
}

void rbft_draw_legend(float *rgba, int width, int height, const rbft_tfns *tfns, float lo,
                      float hi, int log_scale)
{
    rbft_draw_legend_fields(rgba, width, height, tfns, lo, hi, log_scale, NULL);
}

void rbft_draw_legend_fields(float *rgba, int width, int height, const rbft_tfns *tfns,
                             float lo, float hi, int log_scale, const char (*names)[16])
{
    int scale = height >= 768 ? 3 : height >= 256 ? 2 : 1;
    int bw = width / 40 > 6 ? width / 40 : 6, margin = bw;
    int x1 = width - margin, x0 = x1 - bw, y0 = height / 5, y1 = height - height / 5, x, y, f;
    const int sh = bw > 5 * scale + 2 ? bw : 5 * scale + 2; /* swatch: fits a label */
    float rgba_v[4];
    if (!rgba || !tfns || tfns->count < 1 || width < 48 || height < 48 || !(hi > lo))
        return;
    if (tfns->count > 1) { /* room for the swatches above the bar: shorten it */
        int need = 3 * scale + tfns->count * (sh + 2) + scale;
        y0 = need > y0 ? need : y0;
        if (y1 - y0 < height / 8)
            y0 = y1 - height / 8;
    }
    for (y = y0; y < y1; ++y) {
        double t = 1.0 - (double)(y - y0) / (double)(y1 - y0 - 1 > 0 ? y1 - y0 - 1 : 1);
        float v = log_scale && lo > 0.0f ? (float)(lo * pow((double)hi / lo, t))
                                         : (float)(lo + t * (hi - lo));
        rbft_tfn_eval(tfns->points[0], tfns->num_points[0], v, rgba_v);
        for (x = x0; x < x1; ++x)
            put(rgba, width, height, x, y, rgba_v);
    }
    label(rgba, width, height, x0 - scale * 2, y0, scale, hi);
    label(rgba, width, height, x0 - scale * 2, y1 - 1, scale, lo);
    if (lo < 0.0f && hi > 0.0f && !log_scale)
        label(rgba, width, height, x0 - scale * 2,
              y0 + (int)((double)hi / (hi - lo) * (y1 - y0 - 1)), scale, 0.0f);
    /* with several fields (e.g. one per element), one swatch per field above
     * the bar, field 0 lowest, each labelled with its name at its left */
    for (f = 0; tfns->count > 1 && f < tfns->count; ++f) {
        static const float white[3] = {1.0f, 1.0f, 1.0f};
        int sy = y0 - 3 * scale - (f + 1) * (sh + 2);
        const rbf_tfn_point *top = &tfns->points[f][tfns->num_points[f] - 1];
        char name[20];
        for (y = sy; y < sy + sh; ++y)
            for (x = x0; x < x1; ++x)
                put(rgba, width, height, x, y, top->rgba);
        if (!names)
            continue;
        if (names[f][0])
            snprintf(name, sizeof name, "%.15s", names[f]);
        else
            snprintf(name, sizeof name, "%d", f);
        rbft_draw_text(rgba, width, height, x0 - scale * 2 - text_width(name, scale),
                       sy + sh / 2 - 5 * scale / 2, scale, name, white);
    }
}
