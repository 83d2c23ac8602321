/* The colour bar (tools/legend.h): opaque, the transfer function's colours
 * from the low end (bottom) to the high end (top), labels beside it, the rest
 * of the image untouched; the 3x5 font draws the glyphs it has. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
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
            bar_x = x;
    assert_true(bar_x > W * 3 / 4);
    for (y = 0; y < H; ++y)
        if (img[4 * (y * W + bar_x) + 3] == 1.0f) {
            float g = img[4 * (y * W + bar_x)];
            if (top < 0)
                top = y;
            bottom = y;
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
            if (x < bar_x - 8 && p[3] == 1.0f && p[0] == 1.0f)
                ++text; /* white label pixels left of the bar */
        }
    assert_true(text > 10);
    assert_true(touched < W * H / 10); /* the image itself is left alone */
    free(img);
}

static void test_font(void **state)
{
    float img[4 * 40 * 8];
    static const float red[3] = {1.0f, 0.0f, 0.0f};
    int n = 0, i;
    (void)state;
    memset(img, 0, sizeof img);
    assert_int_equal(rbft_draw_text(img, 40, 8, 0, 0, 1, "1.5e-3", red), 24);
    for (i = 0; i < 40 * 8; ++i)
        n += img[4 * i + 3] == 1.0f;
    /* 1: 8 pixels, '.': 1, 5: 11, e: 8, '-': 3, 3: 11 */
    assert_int_equal(n, 8 + 1 + 11 + 7 + 3 + 11);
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

/* Element fields: one swatch per field in the field's colour, each labelled
 * with its symbol at its left: the label's pixels are the glyphs' (H: 11,
 * O: 8, S then i: 7 + 4 font pixels, each scale x scale). Without names, no
 * labels. */
static void test_swatches_are_labelled(void **state)
{
    static const char names[3][16] = {"H", "O", "Si"};
    static const int glyph_pixels[3] = {11, 8, 11};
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
            bar_x = x;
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
        assert_int_equal(white_in_band(img, w, rows[f][0], rows[f][1], bar_x - 7),
                         glyph_pixels[f] * scale * scale);
    memset(img, 0, (size_t)w * h * 4 * sizeof(float));
    rbft_draw_legend_fields(img, w, h, &t, 0.0f, 1.0f, 0, NULL);
    for (f = 0; f < 3; ++f)
        assert_int_equal(white_in_band(img, w, rows[f][0], rows[f][1], bar_x - 7), 0);
    free(img);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bar_follows_the_map),
        cmocka_unit_test(test_font),
        cmocka_unit_test(test_swatches_are_labelled),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
