/* Amplitude-aware truncation (params.amplitude_tolerance, lib/frame/truncation.h)
 * in the packet renderer (backend under test, RBFVOL_ISA) against the double
 * reference with the same supports; against the untruncated image (the
 * reference at the same sigma) the error falls with the tolerance while the
 * evaluations saved grow; the support factor against its closed form; bad
 * tolerances refused. Values span four decades, so many particles are faint. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"
#include "frame/truncation.h"

typedef struct setup {
    tu_cloud cloud;
    rbf_scene *s;
    rbf_camera cam;
    rbf_tfn_point pts[2][4];
    rbf_tfn tf[2];
    rbf_render_params p;
} setup;

static void make(setup *u, float rmin, float rmax, uint32_t fields)
{
    u->p = tu_params_close(rmin); /* first: it skips when the CPU lacks the backend */
    const double offset[3] = {10, -4, 2};
    u->cloud = tu_cloud_random(600, 5 + fields, 1.0, offset, rmin, rmax, 0.0f, 1.0f, fields);
    for (size_t i = 0; i < u->cloud.n; ++i) /* values 1e-4 .. 1, log-uniform */
        u->cloud.values[i] = powf(10.0f, -4.0f * u->cloud.values[i]);
    u->s = tu_scene(&u->cloud);
    u->cam = tu_camera_close(offset, 0);
    for (uint32_t m = 0; m < fields; ++m) {
        u->tf[m] = tu_tfn_ramp(u->pts[m], 0.5f, 8.0f);
        u->pts[m][1].rgba[m % 3] = 0.2f;
    }
}

static void release(setup *u)
{
    rbf_scene_release(u->s);
    tu_cloud_free(&u->cloud);
}

static void check(float rmin, float rmax, uint32_t fields, rbf_kernel kernel)
{
    setup u;
    make(&u, rmin, rmax, fields);
    u.p.kernel = kernel;
    rbf_render_stats full_st;
    rbf_framebuffer *full_ref = tu_reference(u.s, &u.cam, u.tf, (int)fields, &u.p);
    rbf_framebuffer *full = tu_render(u.s, &u.cam, u.tf, (int)fields, &u.p, &full_st);
    const float tols[3] = {1e-2f, 1e-3f, 1e-4f};
    double last_err = INFINITY;
    for (int t = 0; t < 3; ++t) {
        u.p.amplitude_tolerance = tols[t];
        rbf_render_stats st;
        rbf_framebuffer *fast = tu_render(u.s, &u.cam, u.tf, (int)fields, &u.p, &st);
        rbf_framebuffer *ref = tu_reference(u.s, &u.cam, u.tf, (int)fields, &u.p);
        const tu_diff d = tu_compare(fast, ref), e = tu_compare(ref, full_ref);
        print_message("tolerance %g: vs reference rmse %.3g max %.3g; vs untruncated max %.3g; "
                      "evaluations %.3f of untruncated\n", (double)tols[t], d.rmse, d.max_abs,
                      e.max_abs, (double)st.evaluations / (double)full_st.evaluations);
        assert_true(d.mean_b > 0.02);
        assert_true(d.rmse <= 1e-5);
        assert_true(d.max_abs <= 2e-3);
        assert_true(st.evaluations < full_st.evaluations);
        assert_true(e.max_abs <= last_err); /* a smaller tolerance errs less */
        last_err = e.max_abs;
        if (t == 0) /* the largest tolerance changes the image and saves much */
            assert_true(e.max_abs > 1e-5 && st.evaluations < 0.8 * full_st.evaluations);
        rbf_framebuffer_release(fast);
        rbf_framebuffer_release(ref);
    }
    assert_true(last_err <= 1e-3);
    rbf_framebuffer_release(full);
    rbf_framebuffer_release(full_ref);
    release(&u);
}

static void test_one_radius(void **state) { (void)state; check(0.1f, 0.1f, 1, RBF_KERNEL_GAUSSIAN); }
static void test_per_radius(void **state) { (void)state; check(0.05f, 0.15f, 1, RBF_KERNEL_GAUSSIAN); }
static void test_two_fields_smooth(void **state) { (void)state; check(0.06f, 0.12f, 2, RBF_KERNEL_SMOOTH); }

/* s^2 = -2 ln(tol range / (kappa |k|)) for the Gaussian, capped at sigma^2;
 * the smooth kernel's term (g - e)/(1 - e) meets tol range there too. */
static void test_support_factor(void **state)
{
    (void)state;
    assert_true(fabs(rbf_support_factor2(6.0, RBF_KERNEL_GAUSSIAN, 2.0, -0.5, 1e-3, 1.0) -
                     -2.0 * log(1e-3)) < 1e-12);
    assert_true(rbf_support_factor2(2.0, RBF_KERNEL_GAUSSIAN, 1.0, 1.0, 1e-6, 1.0) == 4.0);
    assert_true(rbf_support_factor2(2.0, RBF_KERNEL_GAUSSIAN, 1.0, 1e-4, 1e-3, 1.0) == 0.0);
    assert_true(rbf_support_factor2(2.0, RBF_KERNEL_GAUSSIAN, 1.0, 0.0, 1e-3, 1.0) == 0.0);
    const double s2 = rbf_support_factor2(3.0, RBF_KERNEL_SMOOTH, 1.0, 0.3, 1e-2, 2.0);
    const double e = exp(-4.5), term = 0.3 * (exp(-0.5 * s2) - e) / (1.0 - e);
    assert_true(s2 > 0.0 && s2 < 9.0 && fabs(term - 1e-2 * 2.0) < 1e-12);
}

static void test_bad_tolerance_refused(void **state)
{
    (void)state;
    setup u;
    make(&u, 0.1f, 0.1f, 1);
    rbf_framebuffer *fb = NULL;
    assert_int_equal(rbf_framebuffer_create(u.p.width, u.p.height, &fb), RBF_OK);
    const float bad[3] = {-1e-3f, 1.0f, NAN};
    for (int i = 0; i < 3; ++i) {
        u.p.amplitude_tolerance = bad[i];
        TU_EXPECT(rbf_render(u.s, &u.cam, u.tf, 1, &u.p, fb, NULL), RBF_ERR_BAD_PARAMETER);
        assert_non_null(strstr(rbf_last_error(), "amplitude_tolerance"));
        TU_EXPECT(rbf_render_reference(u.s, &u.cam, u.tf, 1, &u.p, fb), RBF_ERR_BAD_PARAMETER);
    }
    rbf_framebuffer_release(fb);
    release(&u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_support_factor),
        cmocka_unit_test(test_one_radius),
        cmocka_unit_test(test_per_radius),
        cmocka_unit_test(test_two_fields_smooth),
        cmocka_unit_test(test_bad_tolerance_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
