/* Image output: a tiny premultiplied framebuffer written to PNG, EXR, PFM and
 * raw float and read back (OpenImageIO for PNG/EXR/PFM, plain bytes for raw)
 * must equal C + (1 - A) * bg on every pixel (PNG: clamped, sRGB-encoded or
 * linear, 8-bit; values computed here from the sRGB formula, not by the
 * writer's encoder); row 0 stays at the top; formats by extension; argument
 * errors. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "image_internal.h"
#include "image_test.h"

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

static int setup(void **state)
{
    char *dir = (char *)calloc(1, 512);
    if (!dir || !make_temp_dir(dir, 512))
        return -1;
    *state = dir;
    return 0;
}

static int teardown(void **state)
{
    remove_dir((char *)*state);
    free(*state);
    return 0;
}

static rbf_image_options with_bg(int png_linear)
{
    rbf_image_options o = rbf_image_options_default();
    memcpy(o.background, bg, sizeof bg);
    o.png_linear = png_linear;
    return o;
}

static float *write_and_read(const char *dir, const char *name, int png_linear, int channels)
{
    char path[700];
    join_path(path, sizeof path, dir, name);
    rbf_image_options o = with_bg(png_linear);
    float *px = NULL;
    int w = 0, h = 0, ch = 0;
    if (rbf_image_write(path, &fb[0][0][0], W, H, &o) != RBF_OK)
        fail_msg("write %s: %s", path, rbf_last_error());
    if (rbf_image_read(path, &w, &h, &ch, &px) != RBF_OK)
        fail_msg("read %s: %s", path, rbf_last_error());
    assert_int_equal(w, W);
    assert_int_equal(h, H);
    assert_int_equal(ch, channels);
    assert_int_equal(count_entries(dir), 1); /* the image, no temporary file */
    return px;
}

static void test_exr_float_rgba(void **state)
{
    float *px = write_and_read((char *)*state, "img.exr", 0, 4);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            for (int c = 0; c < 4; ++c) /* float, unclamped: exact */
                assert_float_equal(px[(y * W + x) * 4 + c], composite(y, x, c), 1e-7);
    /* Spot checks of the formula by hand. */
    assert_float_equal(px[0], 0.1f, 1e-7);                 /* empty pixel = bg */
    assert_float_equal(px[4 + 1], 0.25f + 0.5f * 0.2f, 1e-7);
    assert_float_equal(px[4 + 3], 1.0f, 1e-7);             /* A + (1-A) * 1 */
    assert_float_equal(px[(1 * W + 1) * 4 + 0], 2.02f, 1e-6); /* unclamped */
    free(px);
}

static void test_pfm_float_rgb(void **state)
{
    float *px = write_and_read((char *)*state, "img.pfm", 0, 3);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            for (int c = 0; c < 3; ++c)
                assert_float_equal(px[(y * W + x) * 3 + c], composite(y, x, c), 1e-7);
    free(px);
}

/* Raw: exactly W*H*4 floats, row 0 first, no header. */
static void test_raw_float_rgba(void **state)
{
    const char *dir = (char *)*state;
    char path[700];
    join_path(path, sizeof path, dir, "img.RAW");
    rbf_image_options o = with_bg(0);
    assert_int_equal(rbf_image_write(path, &fb[0][0][0], W, H, &o), RBF_OK);
    size_t n = 0;
    unsigned char *bytes = read_whole(path, &n);
    assert_non_null(bytes);
    assert_int_equal(n, sizeof(float) * W * H * 4);
    float px[W * H * 4];
    memcpy(px, bytes, n);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            for (int c = 0; c < 4; ++c)
                assert_float_equal(px[(y * W + x) * 4 + c], composite(y, x, c), 1e-7);
    free(bytes);
}

static void check_png(const float *px, int srgb)
{
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            for (int c = 0; c < 4; ++c) {
                float v = composite(y, x, c);
                float lin = v < 0.0f ? 0.0f : (v > 1.0f ? 1.0f : v);
                float enc = (c < 3 && srgb)
                                ? (lin <= 0.0031308f ? 12.92f * lin
                                                     : 1.055f * powf(lin, 1.0f / 2.4f) - 0.055f)
                                : lin;
                float want = roundf(255.0f * enc) / 255.0f;
                assert_float_equal(px[(y * W + x) * 4 + c], want, 1e-6);
                assert_float_equal(rbf_image_png_encode(v, c < 3 && srgb), enc, 1e-6);
            }
}

static void test_png_srgb_8bit(void **state)
{
    float *px = write_and_read((char *)*state, "img.png", 0, 4);
    check_png(px, 1);
    assert_float_equal(px[0], 89.0f / 255.0f, 1e-6); /* bg 0.1 sRGB-encodes to 0.349 -> 89 */
    free(px);
}

static void test_png_linear_8bit(void **state)
{
    float *px = write_and_read((char *)*state, "IMG_LINEAR.PNG", 1, 4);
    check_png(px, 0);
    assert_float_equal(px[0], 26.0f / 255.0f, 1e-6); /* round(25.5) */
    free(px);
}

static void test_transparent_background_default(void **state)
{
    char path[700];
    join_path(path, sizeof path, (char *)*state, "img.exr");
    rbf_framebuffer *f;
    assert_int_equal(rbf_framebuffer_create(W, H, &f), RBF_OK);
    assert_int_equal(rbf_image_write_framebuffer(path, f, NULL), RBF_OK); /* a new one is 0 */
    rbf_framebuffer_release(f);
    assert_int_equal(rbf_image_write(path, &fb[0][0][0], W, H, NULL), RBF_OK); /* replaces it */
    float *px = NULL;
    int w, h, ch;
    assert_int_equal(rbf_image_read(path, &w, &h, &ch, &px), RBF_OK);
    for (int i = 0; i < 4; ++i) /* NULL options = transparent black: the framebuffer as is */
        assert_float_equal(px[4 + i], fb[0][1][i], 1e-7);
    free(px);
}

/* An explicit format wins over the extension. */
static void test_explicit_format(void **state)
{
    char path[700];
    join_path(path, sizeof path, (char *)*state, "image.data");
    rbf_image_options o = rbf_image_options_default();
    o.format = RBF_IMAGE_FORMAT_PFM;
    assert_int_equal(rbf_image_write(path, &fb[0][0][0], W, H, &o), RBF_OK);
    size_t n = 0;
    unsigned char *bytes = read_whole(path, &n);
    assert_non_null(bytes);
    assert_true(n > 3 && memcmp(bytes, "PF\n", 3) == 0);
    free(bytes);
}

static void test_format_names(void **state)
{
    (void)state;
    rbf_image_format f;
    const char *paths[] = {"a.png", "dir.x/B.EXR", "c.Pfm", "d.raw"};
    const rbf_image_format want[] = {RBF_IMAGE_FORMAT_PNG, RBF_IMAGE_FORMAT_EXR,
                                     RBF_IMAGE_FORMAT_PFM, RBF_IMAGE_FORMAT_RAW};
    for (int i = 0; i < 4; ++i) {
        assert_int_equal(rbf_image_format_from_path(paths[i], &f), RBF_OK);
        assert_int_equal(f, want[i]);
    }
    assert_string_equal(rbf_image_format_name(RBF_IMAGE_FORMAT_EXR), "exr");
    assert_int_equal(rbf_image_format_from_path("img.tiff2", &f), RBF_IMAGE_ERR_FORMAT);
    assert_non_null(strstr(rbf_last_error(), "extension"));
    assert_int_equal(rbf_image_format_from_path("dir.png/noext", &f), RBF_IMAGE_ERR_FORMAT);
}

static void test_argument_errors(void **state)
{
    const char *dir = (char *)*state;
    char path[700];
    join_path(path, sizeof path, dir, "img.png");
    const float *p = &fb[0][0][0];
    assert_int_equal(rbf_image_write(NULL, p, W, H, NULL), RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(rbf_last_error(), "path"));
    assert_int_equal(rbf_image_write(path, NULL, W, H, NULL), RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(rbf_last_error(), "rgba"));
    assert_int_equal(rbf_image_write(path, p, 0, H, NULL), RBF_ERR_BAD_IMAGE_SIZE);
    assert_int_equal(rbf_image_write(path, p, W, 1 << 17, NULL), RBF_ERR_BAD_IMAGE_SIZE);
    assert_int_equal(rbf_image_write_framebuffer(path, NULL, NULL), RBF_ERR_NULL_ARGUMENT);
    rbf_image_options o = rbf_image_options_default();
    o.format = (rbf_image_format)99;
    assert_int_equal(rbf_image_write(path, p, W, H, &o), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "format"));
    o = rbf_image_options_default();
    o.background[2] = NAN;
    assert_int_equal(rbf_image_write(path, p, W, H, &o), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "background[2]"));
    join_path(path, sizeof path, dir, "img.tiff2");
    assert_int_equal(rbf_image_write(path, p, W, H, NULL), RBF_IMAGE_ERR_FORMAT);
    assert_int_equal(count_entries(dir), 0); /* nothing was created */
}

/* rbf_image_check_path: what a program asks before it spends time rendering. */
static void test_check_path(void **state)
{
    const char *dir = (char *)*state;
    char path[700];
    join_path(path, sizeof path, dir, "ok.png");
    assert_int_equal(rbf_image_check_path(path, NULL), RBF_OK);
    assert_int_equal(rbf_image_check_path("/dev/null", &(rbf_image_options){RBF_IMAGE_FORMAT_RAW, {0}, 0}),
                     RBF_OK);
    join_path(path, sizeof path, dir, "ok.gif");
    assert_int_equal(rbf_image_check_path(path, NULL), RBF_IMAGE_ERR_FORMAT);
    join_path(path, sizeof path, dir, "no/such/dir/a.png");
    assert_int_equal(rbf_image_check_path(path, NULL), RBF_IMAGE_ERR_WRITE);
    assert_non_null(strstr(rbf_last_error(), "does not exist"));
    join_path(path, sizeof path, dir, "sub.png");
    assert_int_equal(mkdir(path, 0700), 0);
    assert_int_equal(rbf_image_check_path(path, NULL), RBF_IMAGE_ERR_WRITE);
    assert_non_null(strstr(rbf_last_error(), "directory"));
    rmdir(path);
    assert_int_equal(rbf_image_check_path(NULL, NULL), RBF_ERR_NULL_ARGUMENT);
    assert_int_equal(count_entries(dir), 0); /* checks create nothing */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_exr_float_rgba, setup, teardown),
        cmocka_unit_test_setup_teardown(test_pfm_float_rgb, setup, teardown),
        cmocka_unit_test_setup_teardown(test_raw_float_rgba, setup, teardown),
        cmocka_unit_test_setup_teardown(test_png_srgb_8bit, setup, teardown),
        cmocka_unit_test_setup_teardown(test_png_linear_8bit, setup, teardown),
        cmocka_unit_test_setup_teardown(test_transparent_background_default, setup, teardown),
        cmocka_unit_test_setup_teardown(test_explicit_format, setup, teardown),
        cmocka_unit_test(test_format_names),
        cmocka_unit_test_setup_teardown(test_argument_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(test_check_path, setup, teardown),
    };
    return cmocka_run_group_tests_name("image_write", tests, NULL, NULL);
}
