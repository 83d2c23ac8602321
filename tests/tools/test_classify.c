/* Transfer functions built per field from colour-map lists (rbft_classify):
 * log / signed / per-element maps point by point against closed forms. (The
 * ranges from the data are rbfvol_io's: tests/io/test_io_auto_range.c.) */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "tfn_colormap.h"

static rbft_particles one_field(const char *name)
{
    rbft_particles p;
    memset(&p, 0, sizeof p);
    p.n = 1;
    p.num_fields = 1;
    strcpy(p.field_names[0], name);
    return p;
}

/* --log: geometric x from lo to hi, opacity linear in log(x). */
static void test_classify_log(void **state)
{
    rbft_particles p = one_field("");
    rbft_tfns t;
    rbft_error e;
    int k, n;
    (void)state;
    assert_int_equal(rbft_classify("grey", &p, 0.01f, 100.0f, 8.0f, 1, &t, &e), RBFT_OK);
    n = t.num_points[0];
    assert_int_equal(n, RBFT_MAX_TFN_POINTS);
    assert_float_equal(t.points[0][0].x, 0.01, 1e-8);
    assert_true(t.points[0][n - 1].x == 100.0f);
    for (k = 0; k < n; ++k) {
        const rbf_tfn_point *q = &t.points[0][k];
        double want = 8.0 * log(q->x / 0.01) / log(1e4);
        assert_float_equal(q->rgba[3], want, 1e-3);
        /* grey: sRGB colour t, as linear light: encoded again (the closed form)
         * within the built-in tables' half an 8-bit step */
        assert_float_equal(255.0 * (q->rgba[0] <= 0.0031308
                                        ? 12.92 * q->rgba[0]
                                        : 1.055 * pow(q->rgba[0], 1 / 2.4) - 0.055),
                           255.0 * want / 8.0, 0.55);
        if (k)
            assert_true(q->x > t.points[0][k - 1].x);
    }
    assert_int_equal(rbft_classify("grey", &p, -1.0f, 100.0f, 8.0f, 1, &t, &e), RBFT_ERR_ARGUMENT);
    assert_non_null(strstr(e.message, "--log needs a range above 0"));
}

/* Signed range: a point at 0 with opacity 0, full opacity at both ends,
 * diverging colours blue (negative) and red (positive). */
static void test_classify_signed(void **state)
{
    rbft_particles p = one_field("");
    rbft_tfns t;
    rbft_error e;
    int k, n, zero = -1;
    (void)state;
    assert_int_equal(rbft_classify("diverging", &p, -2.0f, 2.0f, 5.0f, 0, &t, &e), RBFT_OK);
    n = t.num_points[0];
    assert_true(n <= RBFT_MAX_TFN_POINTS);
    for (k = 0; k < n; ++k) {
        const rbf_tfn_point *q = &t.points[0][k];
        assert_float_equal(q->rgba[3], 5.0 * fabs(q->x) / 2.0, 1e-5);
        if (q->x == 0.0f)
            zero = k;
        if (k)
            assert_true(q->x > t.points[0][k - 1].x);
    }
    assert_true(zero > 0);
    assert_true(t.points[0][0].rgba[2] > t.points[0][0].rgba[0]);         /* blue end */
    assert_true(t.points[0][n - 1].rgba[0] > t.points[0][n - 1].rgba[2]); /* red end */
    assert_float_equal(t.points[0][n - 1].rgba[3], 5.0, 1e-6);
    assert_float_equal(t.points[0][0].rgba[3], 5.0, 1e-6);
}

/* cpk: the solid Jmol colour of each field's element. */
static void test_classify_cpk(void **state)
{
    rbft_particles p;
    rbft_tfns t;
    rbft_error e;
    float rgb[3];
    (void)state;
    memset(&p, 0, sizeof p);
    p.n = 1;
    p.num_fields = 3;
    strcpy(p.field_names[0], "C");
    strcpy(p.field_names[1], "O");
    strcpy(p.field_names[2], "Qq");
    assert_int_equal(rbft_classify("cpk", &p, 0.0f, 1.0f, 2.0f, 0, &t, &e), RBFT_OK);
    assert_int_equal(t.count, 3);
    /* Jmol's sRGB colours, as linear light (the closed-form decode) */
    assert_float_equal(t.points[0][1].rgba[0], pow((0x90 / 255.0 + 0.055) / 1.055, 2.4),
                       1e-6);                                      /* carbon grey 909090 */
    assert_float_equal(t.points[1][1].rgba[0], 1.0, 1e-6);          /* oxygen FF0D0D */
    assert_float_equal(t.points[1][1].rgba[1], pow((0x0D / 255.0 + 0.055) / 1.055, 2.4), 1e-6);
    assert_float_equal(t.points[1][0].rgba[3], 0.0, 0.0);
    assert_float_equal(t.points[1][1].rgba[3], 2.0, 0.0);
    assert_int_equal(rbft_element_rgb("Qq", rgb), 0); /* unknown: deep pink */
    assert_float_equal(t.points[2][1].rgba[0], rgb[0], 0.0);
    assert_float_equal(rgb[2], pow((0x93 / 255.0 + 0.055) / 1.055, 2.4), 1e-6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_classify_log),
        cmocka_unit_test(test_classify_signed),
        cmocka_unit_test(test_classify_cpk),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
