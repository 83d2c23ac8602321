/* rbfrender's scale bar and axes triad (tools/common/overlay_scale.h, overlay_axes.h),
 * checked through the PNG's pixels on a real protein excerpt
 * (tests/io/data/charmm_adk.pdb):
 *   - --scale-bar: the labelled length (rbfrender's "scale bar" line) is a
 *     1/2/5 x 10^k length covering 15-25 % of the image width at the focal
 *     plane, and the bar's white run, found as the pixels --scale-bar turns
 *     white, is length x (image height in pixels / view height in world units)
 *     long within 1 pixel: orthographic views of a wide and a square image, and
 *     a perspective view at the look-at distance (2 d tan(fovy / 2) tall);
 *   - --axes: the pixels --axes turns red, green, blue (x, y, z) lie where the
 *     world axes point on the image: --view z (looking down -z, up +y) x to the
 *     right of the triad's origin, y above it, z a dot on it; --view x (looking
 *     down -x, up +y) z to the left, y above, x the dot. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "image_internal.h"
#include "overlay_axes.h"

typedef struct image {
    int w, h, ch;
    float *px;
} image;

/* rbfrender on the protein at w x h with the extra options, the PNG read back;
 * the "scale bar" line of its output into bar_line (if not NULL). */
static image render(const char *tag, int w, int h, const char *extra, char *bar_line, size_t n)
{
    char cmd[2048], out[1024], line[512];
    image im = {0, 0, 0, NULL};
    FILE *f;
    snprintf(out, sizeof out, "%s/overlay_%s.png", WORK_DIR, tag);
    snprintf(cmd, sizeof cmd,
             "'%s' --file '%s/charmm_adk.pdb' --width %d --height %d --threads 2 -o '%s' %s",
             RBFRENDER, DATA_DIR, w, h, out, extra);
    f = popen(cmd, "r");
    assert_non_null(f);
    if (bar_line)
        bar_line[0] = '\0';
    while (fgets(line, sizeof line, f))
        if (bar_line && strncmp(line, "scale bar", 9) == 0)
            snprintf(bar_line, n, "%s", line);
    assert_int_equal(pclose(f), 0);
    assert_int_equal(rbf_image_read(out, &im.w, &im.h, &im.ch, &im.px), RBF_OK);
    assert_int_equal(im.w, w);
    assert_int_equal(im.h, h);
    assert_true(im.ch >= 3);
    return im;
}

static const float *pixel(const image *im, int i, int j)
{
    return im->px + ((size_t)j * im->w + i) * im->ch;
}

static int changed(const image *a, const image *b, int i, int j)
{
    const float *p = pixel(a, i, j), *q = pixel(b, i, j);
    return fabsf(p[0] - q[0]) + fabsf(p[1] - q[1]) + fabsf(p[2] - q[2]) > 3.0f / 255.0f;
}

/* One scale-bar case: view options giving world height view_h at w x h. */
static void check_bar(const char *tag, int w, int h, const char *view, double view_h)
{
    char extra[1024], line[512];
    image plain, with;
    double len = 0.0, mant, frac;
    int px = 0, x, y, longest = 0;
    snprintf(extra, sizeof extra, "%s --legend", view); /* the legend must not be taken for it */
    plain = render(tag, w, h, extra, NULL, 0);
    snprintf(extra, sizeof extra, "%s --legend --scale-bar", view);
    with = render(tag, w, h, extra, line, sizeof line);
    print_message("%s: %s", tag, line);
    assert_int_equal(sscanf(line, "scale bar %lf \xc3\x85 = %d px", &len, &px), 2);
    /* a round length: 1, 2 or 5 x 10^k */
    mant = len / pow(10.0, floor(log10(len) + 1e-9));
    assert_true(fabs(mant - 1.0) < 1e-6 || fabs(mant - 2.0) < 1e-6 || fabs(mant - 5.0) < 1e-6);
    frac = len / (view_h * w / h); /* of the width at the focal plane */
    assert_true(frac >= 0.15 && frac <= 0.25);
    /* the bar: the longest row of pixels --scale-bar turned white */
    for (y = 0; y < h; ++y) {
        int run = 0;
        for (x = 0; x < w; ++x) {
            const float *p = pixel(&with, x, y);
            run = changed(&plain, &with, x, y) && p[0] > 0.98f && p[1] > 0.98f && p[2] > 0.98f
                      ? run + 1 : 0;
            if (run > longest)
                longest = run;
        }
    }
    print_message("%s: %g world units drawn %d px, expected %.2f px\n", tag, len, longest,
                  len * h / view_h);
    assert_true(fabs(longest - len * h / view_h) <= 1.0);
    free(plain.px);
    free(with.px);
}

static void test_scale_bar_orthographic(void **state)
{
    (void)state;
    /* wide: 49.3 wide, 10 is 20 %; square: 3.3 wide, 0.5 is 15 % */
    check_bar("ortho_wide", 320, 240,
              "--projection orthographic --ortho-height 37 --eye 0,0,200 --look-at 0,0,0 "
              "--up 0,1,0", 37.0);
    check_bar("ortho_square", 200, 200,
              "--projection orthographic --ortho-height 3.3 --eye 0,0,200 --look-at 0,0,0 "
              "--up 0,1,0", 3.3);
}

static void test_scale_bar_perspective(void **state)
{
    const double d = 50.0, fovy = 30.0;
    (void)state;
    check_bar("persp", 300, 300,
              "--projection perspective --fovy 30 --eye 0,0,50 --look-at 0,0,0 --up 0,1,0",
              2.0 * d * tan(fovy * 3.14159265358979323846 / 360.0));
}

/* Mean image position of the pixels --axes made of axis a's colour, and their
 * farthest distance from the origin; returns their number. */
static int axis_pixels(const image *plain, const image *with, int a, int cx, int cy,
                       double *mx, double *my, double *far)
{
    int x, y, n = 0;
    *mx = *my = *far = 0.0;
    for (y = 0; y < with->h / 2; ++y)
        for (x = 0; x < with->w / 2; ++x) {
            const float *p = pixel(with, x, y);
            const float r = p[0] * 255.0f, g = p[1] * 255.0f, b = p[2] * 255.0f;
            const int is = a == 0   ? r > 200.0f && g < 110.0f && b < 110.0f
                           : a == 1 ? g > 160.0f && r < 110.0f && b < 110.0f
                                    : b > 200.0f && b > r + 80.0f && b > g + 50.0f;
            double dd;
            if (!is || !changed(plain, with, x, y))
                continue;
            ++n;
            *mx += x;
            *my += y;
            dd = hypot(x - cx, y - cy);
            if (dd > *far)
                *far = dd;
        }
    if (n) {
        *mx /= n;
        *my /= n;
    }
    return n;
}

/* view: the --view; right, up: the axes (0 x, 1 y, 2 z) expected to point
 * right (sign sr: +1 right, -1 left) and up; the third is the dot. */
static void check_axes(const char *view, int right, int sr, int up)
{
    const int w = 256, h = 256, dot = 3 - right - up;
    char extra[256], tag[64];
    image plain, with;
    rbf_camera cam = rbf_camera_default();
    rbft_axes t;
    double mx, my, far;
    int n;
    assert_int_equal(rbft_axes_layout(&cam, w, h, &t), 0); /* the origin's place */
    snprintf(tag, sizeof tag, "axes_%s", view);
    snprintf(extra, sizeof extra, "--view %s --quiet", view);
    plain = render(tag, w, h, extra, NULL, 0);
    snprintf(extra, sizeof extra, "--view %s --quiet --axes", view);
    with = render(tag, w, h, extra, NULL, 0);
    n = axis_pixels(&plain, &with, right, t.cx, t.cy, &mx, &my, &far);
    print_message("--view %s: axis %d (right): %d px, mean (%+.1f, %+.1f) from the origin\n",
                  view, right, n, mx - t.cx, my - t.cy);
    assert_true(n > 20);
    assert_true(sr * (mx - t.cx) > t.length / 3.0);
    assert_true(fabs(my - t.cy) < t.length / 8.0);
    n = axis_pixels(&plain, &with, up, t.cx, t.cy, &mx, &my, &far);
    print_message("--view %s: axis %d (up): %d px, mean (%+.1f, %+.1f)\n", view, up, n,
                  mx - t.cx, my - t.cy);
    assert_true(n > 20);
    assert_true(t.cy - my > t.length / 3.0); /* above: image rows grow downwards */
    assert_true(fabs(mx - t.cx) < t.length / 8.0);
    n = axis_pixels(&plain, &with, dot, t.cx, t.cy, &mx, &my, &far);
    print_message("--view %s: axis %d (along the view): %d px, within %.1f px of the origin\n",
                  view, dot, n, far);
    assert_true(n > 4);
    assert_true(far < t.length / 4.0);
    free(plain.px);
    free(with.px);
}

static void test_axes_view_z(void **state)
{
    (void)state;
    check_axes("z", 0, +1, 1); /* x right, y up, z at the viewer */
}

static void test_axes_view_x(void **state)
{
    (void)state;
    check_axes("x", 2, -1, 1); /* z left, y up, x at the viewer */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scale_bar_orthographic),
        cmocka_unit_test(test_scale_bar_perspective),
        cmocka_unit_test(test_axes_view_z),
        cmocka_unit_test(test_axes_view_x),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
