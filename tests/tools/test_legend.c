/* The colour bar (tools/common/legend.h): opaque, the transfer function's colours
 * from the low end (bottom) to the high end (top), labels beside it, the rest
 * of the image untouched; the 3x5 font draws the glyphs it has. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "legend.h"
#include "tfn_colormap.h"

#define W 200
#define H 160

static void test_bar_follows_the_map(void **state)
{
    float *img = (float *)calloc((size_t)W * H * 4, sizeof(float));
    rbft_tfns t;
    rbft_error e;
    int x, y, bar_x = -1, top = -1, bottom = -1, text = 0, touched = 0;
    float prev = -1.0f;
    (void)state;
    assert_non_null(img);
    memset(&t, 0, sizeof t);
    t.count = 1;
    assert_int_equal(rbft_tfn_ramp("grey", 2.0f, 4.0f, 1.0f, t.points[0], &t.num_points[0], &e),
                     RBFT_OK);
    rbft_draw_legend(img, W, H, &t, 2.0f, 4.0f, 0);
    for (x = W - 1; x >= 0 && bar_x < 0; --x) /* the bar: an opaque column at the right */
        if (img[4 * ((H / 2) * W + x) + 3] == 1.0f)
            bar_x = x - 1; /* inside its black frame, 1 pixel at scale 1 */
    assert_true(bar_x > W * 3 / 4);
    for (y = 0; y < H; ++y)
        if (img[4 * (y * W + bar_x) + 3] == 1.0f) {
            if (top < 0)
                top = y;
            bottom = y;
        }
    assert_float_equal(img[4 * (top * W + bar_x)], 0.0, 0.0); /* the frame, */
    assert_float_equal(img[4 * (top * W + bar_x + 1)], 0.0, 0.0);
    ++top; /* then the bar */
    --bottom;
    for (y = top; y <= bottom; ++y) {
        const float g = img[4 * (y * W + bar_x)];
        assert_float_equal(img[4 * (y * W + bar_x + 1)], 0.0, 0.0); /* its right side */
        if (prev >= 0.0f)
            assert_true(g <= prev + 1e-6f); /* grey: bright at the top, dark below */
        prev = g;
    }
    assert_true(bottom - top > H / 2);
    assert_float_equal(img[4 * (top * W + bar_x)], 1.0, 1e-6);    /* hi: white */
    assert_float_equal(img[4 * (bottom * W + bar_x)], 0.0, 1e-6); /* lo: black */
    for (y = 0; y < H; ++y)
        for (x = 0; x < W; ++x) {
            const float *p = img + 4 * (y * W + x);
            touched += p[3] != 0.0f;
            if (x < bar_x - 8 && p[3] == 1.0f && p[0] > 0.8f)
                ++text; /* (near) white label pixels left of the bar */
        }
    assert_true(text > 10);
    assert_true(touched < W * H / 10); /* the image itself is left alone */
    free(img);
}

/* "4.02e-09" as the 3x5 font must draw it, written out by hand: the e has a
 * closed bowl (row 2 ticks both sides), so it no longer reads as t. */
static const char *const expect_text[5] = {
    "X.X.....XXX.XXX..X......XXX.XXX",
    "X.X.....X.X...X.X.X.....X.X.X.X",
    "XXX.....X.X.XXX.XXX.XXX.X.X.XXX",
    "..X.....X.X.X...X.......X.X...X",
    "..X..X..XXX.XXX..XX.....XXX.XXX",
};

static void test_font(void **state)
{
    enum { TW = 40, TH = 5 };
    float img[4 * TW * TH];
    static const float red[3] = {1.0f, 0.0f, 0.0f};
    int x, y;
    (void)state;
    memset(img, 0, sizeof img);
    assert_int_equal(rbft_draw_text(img, TW, TH, 0, 0, 1, "4.02e-09", red), 32);
    for (y = 0; y < TH; ++y)
        for (x = 0; x < 31; ++x) {
            const int want = expect_text[y][x] == 'X', got = img[4 * (y * TW + x) + 3] == 1.0f;
            if (want != got)
                fail_msg("\"4.02e-09\" at column %d, row %d: %s, expected %s", x, y,
                         got ? "ink" : "blank", want ? "ink" : "blank");
        }
    /* e and t side by side differ in at least 4 of their 15 pixels */
    memset(img, 0, sizeof img);
    rbft_draw_text(img, TW, TH, 0, 0, 1, "et", red);
    {
        int differ = 0;
        for (y = 0; y < TH; ++y)
            for (x = 0; x < 3; ++x)
                differ += (img[4 * (y * TW + x) + 3] == 1.0f) != (img[4 * (y * TW + x + 4) + 3] == 1.0f);
        assert_true(differ >= 4);
    }
}

/* White pixels in rows [y0, y1) left of column xmax. */
static int white_in_band(const float *img, int w, int y0, int y1, int xmax)
{
    int n = 0, x, y;
    for (y = y0 < 0 ? 0 : y0; y < y1; ++y)
        for (x = 0; x < xmax; ++x) {
            const float *p = img + 4 * (y * w + x);
            n += p[3] == 1.0f && p[0] == 1.0f && p[1] == 1.0f && p[2] == 1.0f;
        }
    return n;
}

/* White pixels of text drawn alone as a label (the same wherever it lands:
 * labels are drawn at whole pixels). */
static int label_white(const char *text, int scale)
{
    const int w = 120, h = 60;
    float *img = (float *)calloc((size_t)w * h * 4, sizeof(float));
    int n;
    assert_non_null(img);
    rbft_draw_label(img, w, h, 10, 10, scale, text);
    n = white_in_band(img, w, 0, h, w);
    free(img);
    return n;
}

/* Element fields: one swatch per field in the field's colour, each labelled
 * with its symbol at its left: the label's white pixels are those of the name
 * drawn alone (the 3x5 font: H 11, O 8, Si 7 + 4 font pixels, each scale x
 * scale). Without names, no labels. */
static void test_swatches_are_labelled(void **state)
{
    static const char names[3][16] = {"H", "O", "Si"};
    const int w = 300, h = 300, scale = 2; /* scale 2 for 256 <= h < 768 */
    float *img = (float *)calloc((size_t)w * h * 4, sizeof(float));
    rbft_tfns t;
    rbft_error e;
    int f, x, y, bar_x = -1, rows[3][2], found = 0;
    (void)state;
    assert_non_null(img);
    memset(&t, 0, sizeof t);
    t.count = 3;
    for (f = 0; f < 3; ++f)
        assert_int_equal(rbft_tfn_ramp(f == 0 ? "grey" : f == 1 ? "heat" : "viridis", 0.0f, 1.0f,
                                       1.0f, t.points[f], &t.num_points[f], &e),
                         RBFT_OK);
    t.points[0][t.num_points[0] - 1].rgba[0] = 0.5f; /* no white swatch: labels are white */
    rbft_draw_legend_fields(img, w, h, &t, 0.0f, 1.0f, 0, names);
    for (x = w - 1; x >= 0 && bar_x < 0; --x)
        if (img[4 * ((h / 2) * w + x) + 3] == 1.0f)
            bar_x = x - scale; /* inside the black frame */
    assert_true(bar_x > 0);
    /* find each field's swatch: rows of bar_x whose colour is the field's top colour */
    for (f = 0; f < 3; ++f) {
        const float *c = t.points[f][t.num_points[f] - 1].rgba;
        rows[f][0] = rows[f][1] = -1;
        for (y = 0; y < h; ++y) {
            const float *p = img + 4 * (y * w + bar_x);
            if (p[3] == 1.0f && p[0] == c[0] && p[1] == c[1] && p[2] == c[2]) {
                if (rows[f][0] < 0)
                    rows[f][0] = y;
                rows[f][1] = y + 1;
            } else if (rows[f][0] >= 0) {
                break; /* the first run of that colour from the top: the swatch */
            }
        }
        assert_true(rows[f][0] >= 0);
        found++;
    }
    assert_int_equal(found, 3);
    assert_true(rows[1][1] <= rows[0][0] && rows[2][1] <= rows[1][0]); /* field 0 lowest */
    for (f = 0; f < 3; ++f)
        assert_int_equal(white_in_band(img, w, rows[f][0] - 1, rows[f][1] + 1, bar_x - 7),
                         label_white(names[f], scale));
    if (strcmp(rbft_label_backend(), "bitmap") == 0) /* the glyphs' own counts */
        for (f = 0; f < 3; ++f)
            assert_int_equal(label_white(names[f], scale), (f == 1 ? 8 : 11) * scale * scale);
    memset(img, 0, (size_t)w * h * 4 * sizeof(float));
    rbft_draw_legend_fields(img, w, h, &t, 0.0f, 1.0f, 0, NULL);
    for (f = 0; f < 3; ++f)
        assert_int_equal(white_in_band(img, w, rows[f][0], rows[f][1], bar_x - 7), 0);
    free(img);
}


/* Whether a pixel is the legend's, not the image's: opaque and not the
 * light grey (0.9) some tests fill the image with. */
static int inked(const float *p)
{
    return p[3] == 1.0f && !(p[0] == 0.9f && p[1] == 0.9f && p[2] == 0.9f);
}

/* The bar: the rightmost inked column at mid-height, its run of inked rows. */
static void find_bar(const float *img, int w, int h, int fw, int *bar_x, int *top, int *bottom)
{
    int x, y;
    *bar_x = *top = *bottom = -1;
    for (x = w - 1; x >= 0 && *bar_x < 0; --x)
        if (inked(img + 4 * ((h / 2) * w + x)))
            *bar_x = x - fw; /* inside the black frame fw pixels wide */
    assert_true(*bar_x > 0);
    for (y = h / 2; y >= 0 && inked(img + 4 * (y * w + *bar_x)); --y)
        *top = y;
    for (y = h / 2; y < h && inked(img + 4 * (y * w + *bar_x)); ++y)
        *bottom = y;
    for (y = 0; y < fw; ++y) /* the frame above and below */
        assert_true(img[4 * ((*top + y) * w + *bar_x)] == 0.0f &&
                    img[4 * ((*bottom - y) * w + *bar_x)] == 0.0f);
    *top += fw;
    *bottom -= fw;
}

/* The label text as the legend must place it: right-aligned 3 font pixels left
 * of the bar's left edge, centred on row cy; drawn alone into an empty image. */
static float *expected_label(int w, int h, int bar_left, int cy, int scale, const char *text)
{
    float *img = (float *)calloc((size_t)w * h * 4, sizeof(float));
    const int width = rbft_label_width(text, scale);
    assert_non_null(img);
    rbft_draw_label(img, w, h, bar_left - 3 * scale - width, cy - rbft_label_height(scale) / 2,
                    scale, text);
    return img;
}

/* Pixels of rows [y0, y1), columns [0, xmax) whose white ink differs between a and b. */
static int white_differs(const float *a, const float *b, int w, int y0, int y1, int xmax)
{
    int n = 0, x, y;
    for (y = y0 < 0 ? 0 : y0; y < y1; ++y)
        for (x = 0; x < xmax; ++x) {
            const float *p = a + 4 * (y * w + x), *q = b + 4 * (y * w + x);
            n += (p[3] == 1.0f && p[0] == 1.0f && p[1] == 1.0f && p[2] == 1.0f) !=
                 (q[3] == 1.0f && q[0] == 1.0f && q[1] == 1.0f && q[2] == 1.0f);
        }
    return n;
}

/* A scene coloured by attribute (4E43's B-factors span 7.85..67.92) whose
 * density range is 0..1.32: the legend is the attribute's. Its bar holds the
 * attribute map's colours (top = the map at 67.92, bottom at 7.85, the middle
 * at the middle), labelled "67.9" and "7.85" (not "1.32", "0"), titled with
 * the quantity, with no field swatches (the fields set only opacity). Over a
 * light grey image (0.9) the white labels keep a black outline, so they stay
 * legible. */
static void test_color_by_legend_shows_the_attribute(void **state)
{
    const int w = 300, h = 300, scale = 2;
    static rbft_desc d; /* large */
    rbf_tfn_point map[RBFT_MAX_TFN_POINTS];
    rbf_tfn amap;
    rbft_legend L;
    rbft_error e;
    float *img = (float *)malloc((size_t)w * h * 4 * sizeof(float)), rgba[4], *want;
    int n = 0, bar_x, top, bottom, i, outlined = 0, glyph = 0;
    static const char names[2][16] = {"C", "O"};
    (void)state;
    assert_non_null(img);
    for (i = 0; i < w * h * 4; ++i)
        img[i] = i % 4 == 3 ? 1.0f : 0.9f; /* opaque light grey */
    rbft_desc_init(&d);
    d.tfns.count = 2;
    for (i = 0; i < 2; ++i)
        assert_int_equal(rbft_tfn_ramp("grey", 0.0f, 1.32f, 1.0f, d.tfns.points[i],
                                       &d.tfns.num_points[i], &e), RBFT_OK);
    d.range[0] = 0.0f;
    d.range[1] = 1.32f;
    assert_int_equal(rbft_colormap_entry("viridis", 7.85f, 67.92f, 1.0f, map, &n, &e), RBFT_OK);
    amap.points = map;
    amap.num_points = n;
    d.params.attribute_colormap = &amap;
    snprintf(d.color_by, sizeof d.color_by, "bfactor");
    rbft_legend_of_desc(&d, 2, names, &L);
    assert_int_equal(L.num_swatches, 0);
    assert_string_equal(L.title, "bfactor");
    rbft_draw_legend_spec(img, w, h, &L);
    find_bar(img, w, h, scale, &bar_x, &top, &bottom);
    rbft_tfn_eval(map, n, 67.92f, rgba);
    assert_memory_equal(img + 4 * (top * w + bar_x), rgba, 3 * sizeof(float));
    rbft_tfn_eval(map, n, 7.85f, rgba);
    assert_memory_equal(img + 4 * (bottom * w + bar_x), rgba, 3 * sizeof(float));
    rbft_tfn_eval(map, n, (float)(7.85 + (67.92 - 7.85) * (1.0 - 0.5)), rgba);
    {
        const float *mid = img + 4 * (((top + bottom) / 2) * w + bar_x);
        for (i = 0; i < 3; ++i) /* one row of the bar spans 1/150 of the range */
            assert_float_equal(mid[i], rgba[i], 0.01);
    }
    /* the labels: exactly the ink of "67.9" at the top end, "7.85" at the bottom */
    {
        int left = bar_x;
        while (img[4 * ((h / 2) * w + left - 1)] != 0.9f ||
               img[4 * ((h / 2) * w + left - 1) + 1] != 0.9f)
            --left; /* the frame's left edge (the image around it is grey) */
        left += scale; /* the bar's */
        want = expected_label(w, h, left, top, scale, "67.9");
        assert_int_equal(white_differs(img, want, w, top - 4 * scale, top + 4 * scale, left), 0);
        /* and the ink is outlined: every glyph pixel of it touches black */
        for (int y = top - 3 * scale; y < top + 3 * scale; ++y)
            for (int x = 1; x < left - 1; ++x) {
                const float *q = want + 4 * (y * w + x);
                int touches = 0;
                if (!(q[3] == 1.0f && q[0] == 1.0f))
                    continue;
                ++glyph;
                for (int k = -1; k <= 1; k += 2) { /* dark (antialiased: near black) */
                    touches |= img[4 * (y * w + x + k * scale)] < 0.05f;
                    touches |= img[4 * ((y + k * scale) * w + x)] < 0.05f;
                }
                outlined += touches;
            }
        assert_true(glyph > 20);
        assert_true(outlined > glyph / 2);
        free(want);
        want = expected_label(w, h, left, top, scale, "1.32"); /* the density's: not there */
        assert_true(white_differs(img, want, w, top - 4 * scale, top + 4 * scale, left) > 10);
        free(want);
        want = expected_label(w, h, left, bottom, scale, "7.85");
        assert_int_equal(white_differs(img, want, w, bottom - 4 * scale, bottom + 4 * scale, left),
                         0);
        free(want);
    }
    free(img);
}

/* Hidden fields are not listed: three element fields, field 1 (O) hidden,
 * two swatches (C, then Si above it), none in O's colour, and the bar is the
 * first shown field's. */
static void test_hidden_fields_are_not_listed(void **state)
{
    const int w = 300, h = 300;
    static rbft_desc d;
    static const char names[3][16] = {"C", "O", "Si"};
    static const char *const maps[3] = {"viridis", "inferno", "cool"}; /* none ends white */
    rbft_legend L;
    rbft_error e;
    float *img = (float *)calloc((size_t)w * h * 4, sizeof(float));
    int f, x, y, o_pixels = 0;
    (void)state;
    assert_non_null(img);
    rbft_desc_init(&d);
    d.tfns.count = 3;
    for (f = 0; f < 3; ++f)
        assert_int_equal(rbft_tfn_ramp(maps[f], 0.0f, 1.0f, 1.0f, d.tfns.points[f],
                                       &d.tfns.num_points[f], &e), RBFT_OK);
    d.range[1] = 1.0f;
    d.params.visible_fields = 1u | 4u;
    rbft_legend_of_desc(&d, 3, names, &L);
    assert_int_equal(L.num_swatches, 2);
    assert_string_equal(L.swatch_name[0], "C");
    assert_string_equal(L.swatch_name[1], "Si");
    assert_ptr_equal(L.bar, d.tfns.points[0]);
    rbft_draw_legend_spec(img, w, h, &L);
    {
        const float *o = d.tfns.points[1][d.tfns.num_points[1] - 1].rgba;
        for (y = 0; y < h; ++y)
            for (x = 0; x < w; ++x) {
                const float *p = img + 4 * (y * w + x);
                o_pixels += p[3] == 1.0f && p[0] == o[0] && p[1] == o[1] && p[2] == o[2];
            }
    }
    assert_int_equal(o_pixels, 0);
    d.params.visible_fields = 2u; /* only O: its map is the bar, no swatch for the others */
    rbft_legend_of_desc(&d, 3, names, &L);
    assert_int_equal(L.num_swatches, 1);
    assert_string_equal(L.swatch_name[0], "O");
    assert_ptr_equal(L.bar, d.tfns.points[1]);
    free(img);
}

/* A label reads on any background: "4.02e-09" over white, mid grey (sRGB 0.5)
 * and black keeps white ink and a dark outline in its box on each, and the
 * white ink is the same set on all three. With cairo (the build found it) the
 * glyphs are antialiased: the ink has grey edges, which the 3x5 font has not. */
/* 32 fields (a CHARMM system's atom types): every swatch is drawn inside the
 * image, in columns to the left of the bar when one column does not fit, and
 * the category colours of all 64 fields a scene can hold differ. */
static void test_many_swatches_fit_in_columns(void **state)
{
    const int w = 640, h = 480, n = 32;
    float *img = (float *)calloc((size_t)w * h * 4, sizeof(float));
    static char names[64][16];
    static rbft_tfns t;
    int f, g, k, x, y;
    (void)state;
    assert_non_null(img);
    memset(&t, 0, sizeof t);
    t.count = n;
    for (f = 0; f < n; ++f) { /* each field a solid category colour, as rbfrender gives it */
        snprintf(names[f], sizeof names[f], "type %d", f + 1);
        t.num_points[f] = 2;
        for (k = 0; k < 2; ++k) {
            t.points[f][k].x = (float)k;
            rbft_category_rgb(f, t.points[f][k].rgba);
            t.points[f][k].rgba[3] = 1.0f;
        }
    }
    rbft_draw_legend_fields(img, w, h, &t, 0.0f, 1.0f, 0, (const char(*)[16])names);
    for (f = 0; f < n; ++f) { /* each swatch: a block of its colour somewhere in the image */
        const float *c = t.points[f][t.num_points[f] - 1].rgba;
        int count = 0;
        for (y = 0; y < h; ++y)
            for (x = 0; x < w; ++x) {
                const float *p = img + 4 * ((size_t)y * w + x);
                count += p[3] == 1.0f && p[0] == c[0] && p[1] == c[1] && p[2] == c[2];
            }
        assert_true(count >= 16 * 16); /* a whole swatch, not a clipped sliver */
    }
    for (f = 0; f < 64; ++f)
        for (g = 0; g < f; ++g) {
            float a[3], b[3], d = 0.0f;
            rbft_category_rgb(f, a);
            rbft_category_rgb(g, b);
            for (k = 0; k < 3; ++k)
                d += (a[k] - b[k]) * (a[k] - b[k]);
            assert_true(d > 1e-4f);
        }
    free(img);
}

static void test_label_reads_on_any_background(void **state)
{
    enum { LW = 160, LH = 40 };
    static const float backgrounds[3] = {1.0f, 0.214041f, 0.0f};
    float *img[3];
    int b, i, white[3] = {0, 0, 0}, dark[3] = {0, 0, 0}, grey_edges = 0, same = 1;
    (void)state;
    for (b = 0; b < 3; ++b) {
        img[b] = (float *)malloc((size_t)LW * LH * 4 * sizeof(float));
        assert_non_null(img[b]);
        for (i = 0; i < LW * LH * 4; ++i)
            img[b][i] = i % 4 == 3 ? 1.0f : backgrounds[b];
        assert_true(rbft_draw_label(img[b], LW, LH, 8, 8, 2, "4.02e-09") > 40);
        for (i = 0; i < LW * LH; ++i) {
            const float *p = img[b] + 4 * i;
            white[b] += p[0] > 0.9f && p[1] > 0.9f && p[2] > 0.9f && b != 0;
            dark[b] += p[0] < 0.02f && b != 2;
            if (b == 2)
                grey_edges += p[0] > 0.1f && p[0] < 0.9f;
        }
    }
    for (i = 0; i < LW * LH; ++i) /* the white ink does not depend on the background */
        same &= (img[1][4 * i] > 0.99f) == (img[2][4 * i] > 0.99f);
    assert_true(same);
    assert_true(white[1] > 40 && white[2] > 40); /* white ink on grey, on black */
    assert_true(dark[0] > 40 && dark[1] > 40);   /* a dark outline on white, on grey */
#ifdef RBFT_EXPECT_CAIRO
    assert_string_equal(rbft_label_backend(), "cairo");
    assert_true(grey_edges > 20);
#else
    assert_string_equal(rbft_label_backend(), "bitmap");
    assert_int_equal(grey_edges, 0);
#endif
    for (b = 0; b < 3; ++b)
        free(img[b]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bar_follows_the_map),
        cmocka_unit_test(test_font),
        cmocka_unit_test(test_swatches_are_labelled),
        cmocka_unit_test(test_color_by_legend_shows_the_attribute),
        cmocka_unit_test(test_hidden_fields_are_not_listed),
        cmocka_unit_test(test_label_reads_on_any_background),
        cmocka_unit_test(test_many_swatches_fit_in_columns),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
