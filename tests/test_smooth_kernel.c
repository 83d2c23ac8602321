/* The smooth kernel in the packet renderer (backend under test, RBFVOL_ISA)
 * against the double reference, which evaluates the kernel's definition
 * directly (tests/test_kernel_shape.c checks the reference against this
 * file's arithmetic): one and per-particle radii, one and three fields, two
 * sigmas. Bounds as for the Gaussian (tests/test_render.c): RMSE <= 1e-5,
 * max abs <= 2e-3. The smooth image must differ from the Gaussian one (the
 * option is not ignored), and the stats name the kernel. */
#include <math.h>
#include <stdlib.h>

#include "test_util.h"

static void check(float rmin, float rmax, uint32_t fields, float sigma, int ortho)
{
    rbf_render_params p = tu_params_close(rmin); /* first: it skips when the CPU lacks the backend */
    const double offset[3] = {10, -4, 2};
    tu_cloud cloud = tu_cloud_random(400, 3 + fields, 1.0, offset, rmin, rmax, 0.2f, 1.0f, fields);
    rbf_scene *s = tu_scene(&cloud);
    rbf_camera cam = tu_camera_close(offset, ortho);
    rbf_tfn_point pts[3][4];
    rbf_tfn tf[3];
    for (uint32_t m = 0; m < fields; ++m) {
        tf[m] = tu_tfn_ramp(pts[m], 1.5f, 5.0f);
        pts[m][1].rgba[m % 3] = 0.2f;
    }
    p.sigma = sigma;
    p.kernel = RBF_KERNEL_SMOOTH;
    rbf_render_stats st;
    rbf_framebuffer *fast = tu_render(s, &cam, tf, (int)fields, &p, &st);
    rbf_framebuffer *ref = tu_reference(s, &cam, tf, (int)fields, &p);
    assert_int_equal(st.kernel, RBF_KERNEL_SMOOTH);
    tu_diff d = tu_compare(fast, ref);
    assert_true(d.mean_b > 0.02);
    assert_true(d.rmse <= 1e-5);
    assert_true(d.max_abs <= 2e-3);
    p.kernel = RBF_KERNEL_GAUSSIAN;
    rbf_framebuffer *gauss = tu_render(s, &cam, tf, (int)fields, &p, NULL);
    assert_true(tu_compare(gauss, ref).rmse > 100 * d.rmse + 1e-4);
    rbf_framebuffer_release(fast);
    rbf_framebuffer_release(ref);
    rbf_framebuffer_release(gauss);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

static void test_one_radius(void **state) { (void)state; check(0.1f, 0.1f, 1, 2.0f, 0); }
static void test_per_radius(void **state) { (void)state; check(0.05f, 0.15f, 1, 2.0f, 1); }
static void test_three_fields(void **state) { (void)state; check(0.06f, 0.12f, 3, 3.0f, 0); }
static void test_sigma_1_5(void **state) { (void)state; check(0.1f, 0.1f, 1, 1.5f, 1); }

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_radius),
        cmocka_unit_test(test_per_radius),
        cmocka_unit_test(test_three_fields),
        cmocka_unit_test(test_sigma_1_5),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
