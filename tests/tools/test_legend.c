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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bar_follows_the_map),
        cmocka_unit_test(test_font),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
