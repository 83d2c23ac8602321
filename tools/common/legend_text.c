/* Text labels for the legend (legend_text.h): DejaVu Sans through cairo when
 * the build has it, else a 3x5 pixel font; white over a black outline. */
#include "legend_text.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rbfvol_io.h"

#ifdef RBFT_HAVE_CAIRO
#include <cairo.h>
#endif

/* 3x5 glyphs, one row per entry, bit 2 = left column: digits and number signs,
 * then letters (element symbols, "type 2", "field 1" as legend labels). */
static const char glyph_chars[] = "0123456789.-+e "
                                  "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                  "abcdfghijklmnopqrstuvwxyz"
                                  ":/_[]";
static const unsigned char glyphs[][5] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 2, 2}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7},
    /* e: a closed bowl over an open foot (the old {0,2,7,4,3} read as t) */
    {0, 0, 0, 0, 2}, {0, 0, 7, 0, 0}, {0, 2, 7, 2, 0}, {2, 5, 7, 4, 3}, {0, 0, 0, 0, 0},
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
    /* : / _ [ ] */
    {0, 2, 0, 2, 0}, {1, 1, 2, 4, 4}, {0, 0, 0, 0, 7}, {6, 4, 4, 4, 6}, {3, 1, 1, 1, 3},
};

void rbft_put_pixel(float *rgba, int w, int h, int x, int y, const float rgb[3])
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

/* Paints every font pixel of text (its cell grown by `grow` font pixels on each
 * side) as a scale x scale block; returns the width of the text. */
static int paint_text(float *rgba, int width, int height, int x, int y, int scale,
                      const char *text, const float rgb[3], int grow)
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
                    for (j = -grow * scale; j < (1 + grow) * scale; ++j)
                        for (i = -grow * scale; i < (1 + grow) * scale; ++i)
                            rbft_put_pixel(rgba, width, height, x + col * scale + i, y + row * scale + j,
                                rgb);
        x += 4 * scale;
    }
    return x - x0;
}

int rbft_draw_text(float *rgba, int width, int height, int x, int y, int scale,
                   const char *text, const float rgb[3])
{
    return paint_text(rgba, width, height, x, y, scale, text, rgb, 0);
}

#ifndef RBFT_HAVE_CAIRO
static int bitmap_width(const char *s, int scale)
{
    int n = 0;
    for (; *s; ++s)
        n += strchr(glyph_chars, *s) != NULL;
    return n > 0 ? n * 4 * scale - scale : 0;
}
#endif

void rbft_composite_argb32(float *rgba, int width, int height, int x0, int y0,
                           const unsigned char *data, int stride, int sw, int sh)
{
    int i, j;
    if (!rgba || !data)
        return;
    for (j = 0; j < sh; ++j)
        for (i = 0; i < sw; ++i) {
            const int px = x0 + i, py = y0 + j;
            /* ARGB32: one native-endian 32-bit word, alpha in the top byte */
            const uint32_t v =
                *(const uint32_t *)(const void *)(data + (size_t)j * (size_t)stride + 4 * (size_t)i);
            const unsigned a8 = v >> 24;
            float a, *p;
            int c;
            if (!a8 || px < 0 || py < 0 || px >= width || py >= height)
                continue;
            a = (float)a8 / 255.0f;
            p = rgba + 4 * ((size_t)py * (size_t)width + (size_t)px);
            for (c = 0; c < 3; ++c) {
                const unsigned ch = (v >> (16 - 8 * c)) & 0xFFu;
                p[c] = rbf_srgb_to_linear((float)ch / (float)a8) * a + p[c] * (1.0f - a);
            }
            p[3] = a + p[3] * (1.0f - a);
        }
}

#ifdef RBFT_HAVE_CAIRO
/* Capitals 7 pixels per scale tall (9 at scale 1, where 7 would not read),
 * bold (thin strokes vanish under the outline at these sizes); the font's
 * pixel size from DejaVu Sans Bold's capital height, 0.729 em. */
#define CAP_EM 0.729
#define FONT "DejaVu Sans"

static int cap_px(int scale) { return scale <= 1 ? 9 : 7 * scale; }
static double font_px(int scale) { return cap_px(scale) / CAP_EM; }

static void set_font(cairo_t *cr, int scale)
{
    cairo_font_options_t *fo = cairo_font_options_create();
    cairo_select_font_face(cr, FONT, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    cairo_set_font_size(cr, font_px(scale));
    /* outlines as designed: no hinting, so a label's shape does not depend on
     * where it lands */
    cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
    cairo_set_font_options(cr, fo);
    cairo_font_options_destroy(fo);
}

static int cairo_width(const char *text, int scale)
{
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_A8, 1, 1);
    cairo_t *cr = cairo_create(s);
    cairo_text_extents_t ext;
    int ok;
    set_font(cr, scale);
    memset(&ext, 0, sizeof ext);
    cairo_text_extents(cr, text, &ext);
    ok = cairo_status(cr) == CAIRO_STATUS_SUCCESS;
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    return ok && ext.x_advance > 0.0 ? (int)ceil(ext.x_advance) : 0;
}

/* Draws the label on its own ARGB32 surface (black stroke of half-width
 * `scale`, white fill) and composites it over the image
 * (rbft_composite_argb32). */
static int cairo_label(float *rgba, int width, int height, int x, int y, int scale,
                       const char *text)
{
    const int tw = cairo_width(text, scale), pad = 2 * scale + 1;
    const int sw = tw + 2 * pad, shh = (int)ceil(font_px(scale) * 1.25) + 2 * pad;
    cairo_surface_t *s;
    cairo_t *cr;
    if (tw <= 0)
        return 0;
    s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, sw, shh);
    cr = cairo_create(s);
    if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
        cairo_destroy(cr);
        cairo_surface_destroy(s);
        return tw;
    }
    set_font(cr, scale);
    cairo_move_to(cr, pad, pad + cap_px(scale)); /* baseline under the capitals */
    cairo_text_path(cr, text);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_width(cr, 2.0 * scale);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_stroke_preserve(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_fill(cr);
    cairo_surface_flush(s);
    rbft_composite_argb32(rgba, width, height, x - pad, y - pad, cairo_image_surface_get_data(s),
                          cairo_image_surface_get_stride(s), sw, shh);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    return tw;
}
#endif

const char *rbft_label_backend(void)
{
#ifdef RBFT_HAVE_CAIRO
    return "cairo";
#else
    return "bitmap";
#endif
}

int rbft_label_height(int scale)
{
#ifdef RBFT_HAVE_CAIRO
    return cap_px(scale);
#else
    return 5 * scale;
#endif
}

int rbft_label_width(const char *text, int scale)
{
    if (!text)
        return 0;
#ifdef RBFT_HAVE_CAIRO
    return cairo_width(text, scale);
#else
    return bitmap_width(text, scale);
#endif
}

int rbft_draw_label(float *rgba, int width, int height, int x, int y, int scale,
                    const char *text)
{
    static const float black[3] = {0.0f, 0.0f, 0.0f}, white[3] = {1.0f, 1.0f, 1.0f};
    if (!rgba || !text)
        return 0;
#ifdef RBFT_HAVE_CAIRO
    (void)black;
    (void)white;
    return cairo_label(rgba, width, height, x, y, scale, text);
#else
    paint_text(rgba, width, height, x, y, scale, text, black, 1);
    return paint_text(rgba, width, height, x, y, scale, text, white, 0);
#endif
}
