/* Image output: a tiny premultiplied framebuffer written to PNG, EXR and PFM
 * and read back with OpenImageIO must equal C + (1 - A) * bg on every pixel
 * (PNG: clamped, sRGB-encoded or linear, 8-bit); row 0 stays at the top. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "image_io.h"
#include "test_util.h"

#define W 3
#define H 2

/* Premultiplied RGBA, row 0 at the top; each pixel distinct. */
static const float fb[H][W][4] = {
    {{0.0f, 0.0f, 0.0f, 0.0f}, {0.5f, 0.25f, 0.0f, 0.5f}, {1.0f, 1.0f, 1.0f, 1.0f}},
    {{0.2f, 0.4f, 0.6f, 1.0f}, {2.0f, -1.0f, 0.5f, 0.8f}, {0.01f, 0.002f, 0.3f, 0.3f}},
};
static const float bg[4] = {0.1f, 0.2f, 0.3f, 1.0f};

static float composite(int y, int x, int c)
{
    return fb[y][x][c] + (1.0f - fb[y][x][3]) * bg[c];
}

typedef struct fixture {
    char dir[512];
    char path[4][600];
} fixture;

static int setup(void **state)
{
    fixture *f = (fixture *)calloc(1, sizeof *f);
    if (!f || !make_temp_dir(f->dir, sizeof f->dir))
        return -1;
    join_path(f->path[0], sizeof f->path[0], f->dir, "img.png");
    join_path(f->path[1], sizeof f->path[1], f->dir, "img.exr");
    join_path(f->path[2], sizeof f->path[2], f->dir, "img.pfm");
    join_path(f->path[3], sizeof f->path[3], f->dir, "IMG_LINEAR.PNG");
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = (fixture *)*state;
    int i;
    for (i = 0; i < 4; ++i)
        remove(f->path[i]);
    rmdir(f->dir);
    free(f);
    return 0;
}

static float *write_and_read(const char *path, int flags, int expect_channels)
{
    rbft_error err;
    float *px = NULL;
    int w = 0, h = 0, ch = 0;
    if (rbft_image_write(path, W, H, &fb[0][0][0], bg, flags, &err) != RBFT_OK)
        fail_msg("write %s: %s", path, err.message);
    if (rbft_image_read(path, &w, &h, &ch, &px, &err) != RBFT_OK)
        fail_msg("read %s: %s", path, err.message);
    assert_int_equal(w, W);
    assert_int_equal(h, H);
    assert_int_equal(ch, expect_channels);
    return px;
}

static void test_exr_float_rgba(void **state)
{
    fixture *f = (fixture *)*state;
    float *px = write_and_read(f->path[1], 0, 4);
    int x, y, c;
    for (y = 0; y < H; ++y)
        for (x = 0; x < W; ++x)
            for (c = 0; c < 4; ++c) /* float, unclamped: exact */
                assert_float_equal(px[(y * W + x) * 4 + c], composite(y, x, c), 1e-7);
    /* Spot checks of the formula by hand. */
    assert_float_equal(px[0], 0.1f, 1e-7);                 /* empty pixel = bg */
    assert_float_equal(px[4 + 1], 0.25f + 0.5f * 0.2f, 1e-7);
    assert_float_equal(px[4 + 3], 1.0f, 1e-7);             /* A + (1-A) * 1 */
    assert_float_equal(px[(1 * W + 1) * 4 + 0], 2.02f, 1e-6); /* unclamped */
    rbft_image_free(px);
}

static void test_pfm_float_rgb(void **state)
{
    fixture *f = (fixture *)*state;
    float *px = write_and_read(f->path[2], 0, 3);
    int x, y, c;
    for (y = 0; y < H; ++y)
        for (x = 0; x < W; ++x)
            for (c = 0; c < 3; ++c)
                assert_float_equal(px[(y * W + x) * 3 + c], composite(y, x, c), 1e-7);
    rbft_image_free(px);
}

static void check_png(const float *px, int srgb)
{
    int x, y, c;
    for (y = 0; y < H; ++y)
        for (x = 0; x < W; ++x)
            for (c = 0; c < 4; ++c) {
                float v = composite(y, x, c);
                float lin = v < 0.0f ? 0.0f : (v > 1.0f ? 1.0f : v);
                float enc = (c < 3 && srgb)
                                ? (lin <= 0.0031308f ? 12.92f * lin
                                                     : 1.055f * powf(lin, 1.0f / 2.4f) - 0.055f)
                                : lin;
                float want = roundf(255.0f * enc) / 255.0f;
                assert_float_equal(px[(y * W + x) * 4 + c], want, 1e-6);
                assert_float_equal(rbft_png_encode(v, c < 3 && srgb), enc, 1e-6);
            }
}

static void test_png_srgb_8bit(void **state)
{
    fixture *f = (fixture *)*state;
    float *px = write_and_read(f->path[0], 0, 4);
    check_png(px, 1);
    /* bg 0.1 sRGB-encodes to 0.349 -> 89 */
    assert_float_equal(px[0], 89.0f / 255.0f, 1e-6);
    rbft_image_free(px);
}

static void test_png_linear_8bit(void **state)
{
    fixture *f = (fixture *)*state;
    float *px = write_and_read(f->path[3], RBFT_IMAGE_PNG_LINEAR, 4);
    check_png(px, 0);
    assert_float_equal(px[0], 26.0f / 255.0f, 1e-6); /* round(25.5) */
    rbft_image_free(px);
}

static void test_transparent_background_default(void **state)
{
    fixture *f = (fixture *)*state;
    rbft_error err;
    float *px = NULL;
    int w, h, ch, i;
    assert_int_equal(rbft_image_write(f->path[1], W, H, &fb[0][0][0], NULL, 0, &err), RBFT_OK);
    assert_int_equal(rbft_image_read(f->path[1], &w, &h, &ch, &px, &err), RBFT_OK);
    for (i = 0; i < 4; ++i) /* NULL bg = transparent black: the framebuffer as is */
        assert_float_equal(px[4 + i], fb[0][1][i], 1e-7);
    rbft_image_free(px);
}

static void test_errors(void **state)
{
    fixture *f = (fixture *)*state;
    rbft_error err;
    char path[700];
    float *px = NULL;
    int w, h, ch;
    join_path(path, sizeof path, f->dir, "img.tiff2");
    assert_int_equal(rbft_image_write(path, W, H, &fb[0][0][0], bg, 0, &err), RBFT_ERR_ARGUMENT);
    assert_non_null(strstr(err.message, "extension"));
    join_path(path, sizeof path, f->dir, "noext");
    assert_int_equal(rbft_image_write(path, W, H, &fb[0][0][0], bg, 0, &err), RBFT_ERR_ARGUMENT);
    join_path(path, sizeof path, f->dir, "no/such/dir/a.png");
    assert_int_equal(rbft_image_write(path, W, H, &fb[0][0][0], bg, 0, &err), RBFT_ERR_IO);
    assert_int_equal(rbft_image_write(NULL, W, H, &fb[0][0][0], bg, 0, &err), RBFT_ERR_ARGUMENT);
    assert_int_equal(rbft_image_write(f->path[0], 0, H, &fb[0][0][0], bg, 0, &err),
                     RBFT_ERR_ARGUMENT);
    assert_int_equal(rbft_image_write(f->path[0], W, H, NULL, bg, 0, &err), RBFT_ERR_ARGUMENT);
    join_path(path, sizeof path, f->dir, "missing.exr");
    assert_int_equal(rbft_image_read(path, &w, &h, &ch, &px, &err), RBFT_ERR_IO);
    assert_null(px);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_exr_float_rgba, setup, teardown),
        cmocka_unit_test_setup_teardown(test_pfm_float_rgb, setup, teardown),
        cmocka_unit_test_setup_teardown(test_png_srgb_8bit, setup, teardown),
        cmocka_unit_test_setup_teardown(test_png_linear_8bit, setup, teardown),
        cmocka_unit_test_setup_teardown(test_transparent_background_default, setup, teardown),
        cmocka_unit_test_setup_teardown(test_errors, setup, teardown),
    };
    return cmocka_run_group_tests_name("tools_image_io", tests, NULL, NULL);
}
