/* Adaptive steps (params.adaptive_steps, lib/frame/steps.h) in the packet renderer
 * (backend under test, RBFVOL_ISA) against the double reference taking the
 * same schedule; a homogeneous medium, whose opacity over the extent is the
 * same however the extent is cut into intervals (closed form); images bit
 * for bit the same whatever the threads, tiles and buffer length; factor < 3
 * is fixed dt bit for bit; bad factors are refused. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

typedef struct setup {
    tu_cloud cloud;
    rbf_scene *s;
    rbf_camera cam;
    rbf_tfn_point pts[3][4];
    rbf_tfn tf[3];
    rbf_render_params p;
    uint32_t fields;
} setup;

/* An opaque-ish cloud (transmittance falls well below 1/27 on many rays). */
static void make(setup *u, float rmin, float rmax, uint32_t fields, int ortho, float amax)
{
    u->p = tu_params_close(rmin); /* first: it skips when the CPU lacks the backend */
    const double offset[3] = {10, -4, 2};
    u->fields = fields;
    u->cloud = tu_cloud_random(600, 11 + fields, 1.0, offset, rmin, rmax, 0.2f, 1.0f, fields);
    u->s = tu_scene(&u->cloud);
    u->cam = tu_camera_close(offset, ortho);
    for (uint32_t m = 0; m < fields; ++m) {
        u->tf[m] = tu_tfn_ramp(u->pts[m], 1.5f, amax);
        u->pts[m][1].rgba[m % 3] = 0.2f;
    }
}

static void release(setup *u)
{
    rbf_scene_release(u->s);
    tu_cloud_free(&u->cloud);
}

static void check_reference(float rmin, float rmax, uint32_t fields, int ortho, int lit,
                            float alpha_ext, rbf_kernel kernel)
{
    setup u;
    make(&u, rmin, rmax, fields, ortho, 40.0f);
    u.p.lighting = lit;
    u.p.alpha_ext = alpha_ext;
    u.p.kernel = kernel;
    rbf_render_stats fixed_st, st;
    rbf_framebuffer *fixed = tu_render(u.s, &u.cam, u.tf, (int)fields, &u.p, &fixed_st);
    assert_int_equal(fixed_st.adaptive_steps, 1);
    u.p.adaptive_steps = 27.0f;
    rbf_framebuffer *fast = tu_render(u.s, &u.cam, u.tf, (int)fields, &u.p, &st);
    rbf_framebuffer *ref = tu_reference(u.s, &u.cam, u.tf, (int)fields, &u.p);
    assert_int_equal(st.adaptive_steps, 27);
    tu_diff d = tu_compare(fast, ref);
    tu_diff against_fixed = tu_compare(fast, fixed);
    print_message("adaptive vs reference: rmse %.3g max %.3g; vs fixed dt: rmse %.3g; "
                  "samples %.3f, evaluations %.3f of fixed\n",
                  d.rmse, d.max_abs, against_fixed.rmse,
                  (double)st.samples / (double)fixed_st.samples,
                  (double)st.evaluations / (double)fixed_st.evaluations);
    assert_true(d.mean_b > 0.05);
    /* the bounds of the fixed-step comparisons (tests/test_render.c) */
    assert_true(d.rmse <= 1e-5);
    assert_true(d.max_abs <= 2e-3);
    /* the option is not ignored: other samples, fewer of them, fewer evaluations */
    assert_true(against_fixed.rmse > 10 * d.rmse);
    assert_true(st.samples < fixed_st.samples * 0.8);
    assert_true(st.evaluations < fixed_st.evaluations * 0.9);
    rbf_framebuffer_release(fixed);
    rbf_framebuffer_release(fast);
    rbf_framebuffer_release(ref);
    release(&u);
}

static void test_one_radius(void **state)
{
    (void)state;
    check_reference(0.1f, 0.1f, 1, 0, 0, 1.0f, RBF_KERNEL_GAUSSIAN);
}
static void test_per_radius_ortho(void **state)
{
    (void)state;
    check_reference(0.05f, 0.15f, 1, 1, 0, 1.0f, RBF_KERNEL_SMOOTH);
}
static void test_three_fields_lit(void **state)
{
    (void)state;
    check_reference(0.06f, 0.12f, 3, 0, 1, 0.99f, RBF_KERNEL_GAUSSIAN);
}

/* A medium of constant extinction (A(v) = tau everywhere, one colour): the
 * opacity of a ray is 1 - exp(-tau L) for its extent L, whatever intervals
 * cut it, so adaptive and fixed steps agree (the intervals tile the extent
 * exactly), in the reference and in the packet renderer. */
static void test_homogeneous_medium(void **state)
{
    (void)state;
    setup u;
    make(&u, 0.1f, 0.1f, 1, 0, 1.0f);
    rbf_tfn_point flat[2] = {{0.0f, {0.3f, 0.6f, 0.9f, 2.0f}}, {1.5f, {0.3f, 0.6f, 0.9f, 2.0f}}};
    rbf_tfn tf = {flat, 2};
    rbf_render_stats fixed_st, st;
    rbf_framebuffer *fixed = tu_render(u.s, &u.cam, &tf, 1, &u.p, &fixed_st);
    u.p.adaptive_steps = 81.0f;
    rbf_framebuffer *fast = tu_render(u.s, &u.cam, &tf, 1, &u.p, &st);
    rbf_framebuffer *ref = tu_reference(u.s, &u.cam, &tf, 1, &u.p);
    const float *a = rbf_framebuffer_pixels(fixed), *b = rbf_framebuffer_pixels(fast);
    const float *c = rbf_framebuffer_pixels(ref);
    double worst = 0.0, mean_a = 0.0;
    for (int i = 0; i < u.p.width * u.p.height * 4; ++i) {
        worst = fmax(worst, fmax(fabs(a[i] - b[i]), fabs(a[i] - c[i])));
        mean_a += a[i];
    }
    print_message("homogeneous: max |adaptive - fixed| %.3g, samples %.3f of fixed\n", worst,
                  (double)st.samples / (double)fixed_st.samples);
    assert_true(mean_a > 0.1 * u.p.width * u.p.height);
    assert_true(worst <= 2e-5);
    assert_true(st.samples < fixed_st.samples / 2);
    rbf_framebuffer_release(fixed);
    rbf_framebuffer_release(fast);
    rbf_framebuffer_release(ref);
    release(&u);
}

static int same(const rbf_framebuffer *a, const rbf_framebuffer *b, int w, int h)
{
    return memcmp(rbf_framebuffer_pixels(a), rbf_framebuffer_pixels(b),
                  (size_t)w * (size_t)h * 4 * sizeof(float)) == 0;
}

static void test_independent_of_threads_tiles_buffer(void **state)
{
    (void)state;
    setup u;
    make(&u, 0.05f, 0.15f, 2, 0, 40.0f);
    u.p.adaptive_steps = 9.0f;
    u.p.alpha_ext = 0.99f;
    u.p.threads = 1;
    rbf_framebuffer *base = tu_render(u.s, &u.cam, u.tf, 2, &u.p, NULL);
    const int settings[3][3] = {{2, 8, 7}, {2, 32, 128}, {1, 5, 33}}; /* threads, tile, K */
    for (int i = 0; i < 3; ++i) {
        u.p.threads = settings[i][0];
        u.p.tile_size = settings[i][1];
        u.p.buffer_len = settings[i][2];
        rbf_framebuffer *o = tu_render(u.s, &u.cam, u.tf, 2, &u.p, NULL);
        assert_true(same(base, o, u.p.width, u.p.height));
        rbf_framebuffer_release(o);
    }
    rbf_framebuffer_release(base);
    release(&u);
}

static void test_factor_below_three_is_fixed(void **state)
{
    (void)state;
    setup u;
    make(&u, 0.1f, 0.1f, 1, 0, 40.0f);
    rbf_framebuffer *fixed = tu_render(u.s, &u.cam, u.tf, 1, &u.p, NULL);
    const float factors[2] = {1.0f, 2.9f};
    for (int i = 0; i < 2; ++i) {
        u.p.adaptive_steps = factors[i];
        rbf_render_stats st;
        rbf_framebuffer *o = tu_render(u.s, &u.cam, u.tf, 1, &u.p, &st);
        assert_int_equal(st.adaptive_steps, 1);
        assert_true(same(fixed, o, u.p.width, u.p.height));
        rbf_framebuffer_release(o);
    }
    rbf_framebuffer_release(fixed);
    release(&u);
}

static void test_bad_factor_refused(void **state)
{
    (void)state;
    setup u;
    make(&u, 0.1f, 0.1f, 1, 0, 40.0f);
    rbf_framebuffer *fb = NULL;
    assert_int_equal(rbf_framebuffer_create(u.p.width, u.p.height, &fb), RBF_OK);
    const float bad[4] = {-1.0f, 0.5f, 2e4f, NAN};
    for (int i = 0; i < 4; ++i) {
        u.p.adaptive_steps = bad[i];
        TU_EXPECT(rbf_render(u.s, &u.cam, u.tf, 1, &u.p, fb, NULL), RBF_ERR_BAD_PARAMETER);
        assert_non_null(strstr(rbf_last_error(), "adaptive_steps"));
        TU_EXPECT(rbf_render_reference(u.s, &u.cam, u.tf, 1, &u.p, fb), RBF_ERR_BAD_PARAMETER);
    }
    rbf_framebuffer_release(fb);
    release(&u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_radius),
        cmocka_unit_test(test_per_radius_ortho),
        cmocka_unit_test(test_three_fields_lit),
        cmocka_unit_test(test_homogeneous_medium),
        cmocka_unit_test(test_independent_of_threads_tiles_buffer),
        cmocka_unit_test(test_factor_below_three_is_fixed),
        cmocka_unit_test(test_bad_factor_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
