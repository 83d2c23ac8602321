/* The kernel shapes (rbf_kernel) in the double reference, against this
 * file's own arithmetic: with a transfer function whose extinction is linear
 * in the value and whose colour is white, a ray's opacity is exactly
 * 1 - exp(-eps dt sum_k Phi(t_k)), the sum over the convention's sample
 * positions, computed here from the kernel's definition. */
#include <math.h>
#include <string.h>

#include "test_util.h"

static double kernel_def(rbf_kernel k, double d2, double sigma)
{
    if (d2 > sigma * sigma)
        return 0.0;
    const double g = exp(-0.5 * d2);
    if (k == RBF_KERNEL_GAUSSIAN)
        return g;
    const double edge = exp(-0.5 * sigma * sigma);
    return (g - edge) / (1.0 - edge);
}

static void check_reference(rbf_kernel kernel, float sigma)
{
    rbf_scene *s = tu_one_particle(); /* origin, r 1, value 1 */
    rbf_camera cam = rbf_camera_default();
    cam.projection = RBF_ORTHOGRAPHIC;
    cam.eye[0] = 0; cam.eye[1] = 0; cam.eye[2] = 10;
    cam.look_at[0] = cam.look_at[1] = cam.look_at[2] = 0;
    cam.height = 7.0;
    const double eps = 0.8;
    rbf_tfn_point pts[2] = {{0.0f, {1, 1, 1, 0}}, {2.0f, {1, 1, 1, (float)(2 * eps)}}};
    rbf_tfn tf = {pts, 2};
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 7; /* pixel (3 + q, 3) at impact parameter q */
    p.dt = 0.37f;
    p.sigma = sigma;
    p.alpha_ext = 1.0f;
    p.kernel = kernel;
    rbf_framebuffer *fb = tu_reference(s, &cam, &tf, 1, &p);
    const float *px = rbf_framebuffer_pixels(fb);
    for (int q = 0; q <= 3; ++q) {
        double sum = 0.0;
        for (int k = 0; (k + 0.5) * p.dt < 20.0; ++k) {
            const double z = 10.0 - (k + 0.5) * (double)p.dt;
            sum += kernel_def(kernel, q * q + z * z, sigma);
        }
        const double want = 1.0 - exp(-eps * p.dt * sum);
        const float *c = px + (3 * 7 + 3 + q) * 4;
        assert_true(fabs(c[3] - want) < 1e-6);
        assert_true(fabs(c[0] - want) < 1e-6);
        if (q >= sigma)
            assert_true(c[3] == 0.0f);
    }
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
}

static void test_reference_gaussian(void **state)
{
    (void)state;
    check_reference(RBF_KERNEL_GAUSSIAN, 2.0f);
    check_reference(RBF_KERNEL_GAUSSIAN, 2.5f);
}

static void test_reference_smooth(void **state)
{
    (void)state;
    check_reference(RBF_KERNEL_SMOOTH, 2.0f);
    check_reference(RBF_KERNEL_SMOOTH, 3.0f);
}

static void test_names(void **state)
{
    (void)state;
    rbf_kernel k;
    TU_EXPECT(rbf_kernel_from_name("smooth", &k), RBF_OK);
    assert_int_equal(k, RBF_KERNEL_SMOOTH);
    TU_EXPECT(rbf_kernel_from_name("gaussian", &k), RBF_OK);
    assert_int_equal(k, RBF_KERNEL_GAUSSIAN);
    assert_string_equal(rbf_kernel_name(RBF_KERNEL_SMOOTH), "smooth");
    assert_string_equal(rbf_kernel_name((rbf_kernel)9), "unknown");
    TU_EXPECT(rbf_kernel_from_name("wendland", &k), RBF_ERR_BAD_PARAMETER);
    TU_EXPECT(rbf_kernel_from_name(NULL, &k), RBF_ERR_NULL_ARGUMENT);
    /* an out-of-range kernel is refused by every renderer */
    rbf_scene *s = tu_one_particle();
    rbf_camera cam = rbf_camera_default();
    cam.eye[2] = 5;
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.0f, 1.0f);
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 4;
    p.kernel = (rbf_kernel)-1;
    rbf_framebuffer *fb;
    TU_EXPECT(rbf_framebuffer_create(4, 4, &fb), RBF_OK);
    TU_EXPECT(rbf_render_reference(s, &cam, &tf, 1, &p, fb), RBF_ERR_BAD_PARAMETER);
    TU_EXPECT(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_PARAMETER);
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_gaussian),
        cmocka_unit_test(test_reference_smooth),
        cmocka_unit_test(test_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
