/* rbfrender's first picture of a molecular file, with no options, checked
 * through the PNG's pixels (issue 22, item 3), on a real protein excerpt
 * (tests/io/data/charmm_adk.pdb: adenylate kinase atoms from MDAnalysisTests):
 *   - the covered pixels span 85 % of the limiting image side, centred, for a
 *     square and a wide image (the camera fit's measure, rbfvol.h);
 *   - element colours, balls and lighting are on: oxygen's red and nitrogen's
 *     blue are in the image, the default equals --spheres 0.5 --light, and
 *     --no-spheres, --no-light and --field-mode one each change it (no red
 *     without element colours);
 *   - --up is honoured: the x view with up z is the x view with up y turned a
 *     quarter (pixel for pixel); a view the fit cannot take exits 2. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sys/wait.h>

#include <cmocka.h>

#include "image_internal.h"

typedef struct image {
    int w, h, ch;
    float *px;
} image;

/* rbfrender on the protein at w x h with the extra options; the PNG read back. */
static image render(const char *tag, int w, int h, const char *extra)
{
    char cmd[2048], out[1024];
    image im = {0, 0, 0, NULL};
    snprintf(out, sizeof out, "%s/first_%s.png", WORK_DIR, tag);
    snprintf(cmd, sizeof cmd,
             "'%s' --file '%s/charmm_adk.pdb' --width %d --height %d --threads 2 --quiet "
             "-o '%s' %s",
             RBFRENDER, DATA_DIR, w, h, out, extra);
    assert_int_equal(system(cmd), 0);
    assert_int_equal(rbf_image_read(out, &im.w, &im.h, &im.ch, &im.px), RBF_OK);
    assert_int_equal(im.w, w);
    assert_int_equal(im.h, h);
    assert_true(im.ch >= 3);
    return im;
}

static const float *pixel(const image *im, int i, int j) { return im->px + ((size_t)j * im->w + i) * im->ch; }

/* A pixel is covered when a channel differs from the corner's (background) by
 * more than 2/255. */
static int covered(const image *im, int i, int j)
{
    const float *p = pixel(im, i, j), *bg = pixel(im, 0, 0);
    for (int c = 0; c < 3; ++c)
        if (fabsf(p[c] - bg[c]) > 2.5f / 255.0f)
            return 1;
    return 0;
}

static void check_fill(const image *im)
{
    int x0 = im->w, x1 = -1, y0 = im->h, y1 = -1;
    for (int j = 0; j < im->h; ++j)
        for (int i = 0; i < im->w; ++i)
            if (covered(im, i, j)) {
                x0 = i < x0 ? i : x0, x1 = i > x1 ? i : x1;
                y0 = j < y0 ? j : y0, y1 = j > y1 ? j : y1;
            }
    double fx = (double)(x1 - x0 + 1) / im->w, fy = (double)(y1 - y0 + 1) / im->h;
    double fill = fx > fy ? fx : fy;
    print_message("covered %d..%d x %d..%d of %d x %d: fill %.3f\n", x0, x1, y0, y1, im->w,
                  im->h, fill);
    /* the supports' glow fades to the background near its edge: a little less
     * than the fit's 0.85 is covered */
    assert_true(fill > 0.80 && fill <= 0.86);
    /* centred on the limiting axis: equal margins within 2 % of the side */
    if (fx > fy)
        assert_true(abs(x0 - (im->w - 1 - x1)) <= im->w / 50 + 1);
    else
        assert_true(abs(y0 - (im->h - 1 - y1)) <= im->h / 50 + 1);
}

static void test_fills_85_percent(void **state)
{
    image sq = render("square", 200, 200, ""), wide = render("wide", 300, 150, "");
    (void)state;
    check_fill(&sq);
    check_fill(&wide);
    free(sq.px);
    free(wide.px);
}

/* Pixels of a CPK colour family: red (oxygen) or blue (nitrogen). */
static int count_hue(const image *im, int channel)
{
    int n = 0;
    for (int j = 0; j < im->h; ++j)
        for (int i = 0; i < im->w; ++i) {
            const float *p = pixel(im, i, j);
            int others = 1;
            for (int c = 0; c < 3; ++c)
                if (c != channel && !(p[channel] > 1.8f * p[c]))
                    others = 0;
            n += others && p[channel] > 0.45f;
        }
    return n;
}

static double mean_diff(const image *a, const image *b)
{
    double s = 0.0;
    size_t n = (size_t)a->w * a->h * a->ch;
    for (size_t k = 0; k < n; ++k)
        s += fabs(a->px[k] - b->px[k]);
    return s / (double)n;
}

static void test_element_colours_balls_light_by_default(void **state)
{
    image def = render("default", 160, 160, ""),
          expl = render("explicit", 160, 160, "--spheres 0.5 --light"),
          nob = render("no_spheres", 160, 160, "--no-spheres"),
          nol = render("no_light", 160, 160, "--no-light"),
          one = render("one_field", 160, 160, "--field-mode one");
    (void)state;
    int red = count_hue(&def, 0), blue = count_hue(&def, 2);
    print_message("default: %d red, %d blue pixels; one field: %d red\n", red, blue,
                  count_hue(&one, 0));
    assert_true(red > 20);
    assert_true(blue > 5);
    assert_int_equal(count_hue(&one, 0), 0);
    assert_float_equal(mean_diff(&def, &expl), 0.0, 0.0);
    assert_true(mean_diff(&def, &nob) > 2e-3);
    assert_true(mean_diff(&def, &nol) > 2e-3);
    free(def.px), free(expl.px), free(nob.px), free(nol.px), free(one.px);
}

/* View x with up y: right is -z, up y. With up z: right y, up z. So world
 * point (u, v) of the first lands at (v, -u) of the second: pixel (i, j) of
 * the first at (W - 1 - j, i) of the second. */
static void test_up_turns_the_view(void **state)
{
    enum { S = 128 };
    image a = render("up_y", S, S, "--view x --up 0,1,0"), b = render("up_z", S, S, "--view x --up 0,0,1");
    double turned = 0.0, same = 0.0;
    (void)state;
    for (int j = 0; j < S; ++j)
        for (int i = 0; i < S; ++i)
            for (int c = 0; c < 3; ++c) {
                turned += fabs(pixel(&a, i, j)[c] - pixel(&b, S - 1 - j, i)[c]);
                same += fabs(pixel(&a, i, j)[c] - pixel(&b, i, j)[c]);
            }
    turned /= 3.0 * S * S;
    same /= 3.0 * S * S;
    print_message("up z against up y: %.2e turned a quarter, %.2e as is\n", turned, same);
    assert_true(turned < 2.0 / 255.0);
    assert_true(same > 10.0 * turned + 1e-3);
    free(a.px);
    free(b.px);
}

/* A view the fit cannot take is a usage error (exit 2) naming the view. */
static void test_bad_views_refused(void **state)
{
    static const char *const bad[] = {"--view top", "--view z --up 0,0,1", "--up 0,0,0"};
    (void)state;
    for (size_t k = 0; k < sizeof bad / sizeof *bad; ++k) {
        char cmd[2048];
        snprintf(cmd, sizeof cmd,
                 "'%s' --file '%s/charmm_adk.pdb' --width 16 --height 16 --quiet -o '%s/bad.png' "
                 "%s 2>/dev/null",
                 RBFRENDER, DATA_DIR, WORK_DIR, bad[k]);
        int rc = system(cmd);
        assert_true(WIFEXITED(rc));
        assert_int_equal(WEXITSTATUS(rc), 2);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fills_85_percent),
        cmocka_unit_test(test_element_colours_balls_light_by_default),
        cmocka_unit_test(test_up_turns_the_view),
        cmocka_unit_test(test_bad_views_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
