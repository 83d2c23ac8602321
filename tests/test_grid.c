/* The grid baseline: its nodes hold the field's exact values (this file's
 * own kernel arithmetic), its images converge to the double reference as the
 * spacing shrinks (trilinear: second order), and bad input is refused. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

static rbf_camera side_camera(void)
{
    rbf_camera cam = rbf_camera_default();
    cam.eye[0] = 0.4; cam.eye[1] = 0.7; cam.eye[2] = 6.0;
    cam.look_at[0] = cam.look_at[1] = cam.look_at[2] = 0.0;
    cam.fovy_degrees = 40.0;
    return cam;
}

/* One particle at the origin (r 1, value 1), sigma 2: the grid spans
 * [-2, 2]^3 with 9 nodes per axis at spacing 0.5. An orthographic ray along z
 * through the node column (x, y) = (0.5, 0), with extinction linear in the
 * value, sees only the interpolation along z between the nodes' values. */
static void test_nodes_hold_the_field(void **state)
{
    (void)state;
    rbf_scene *s = tu_one_particle();
    rbf_render_params p = rbf_render_params_default();
    p.kernel = RBF_KERNEL_SMOOTH;
    rbf_grid *g;
    TU_EXPECT(rbf_grid_create(s, 0.5, &p, &g), RBF_OK);
    rbf_grid_info info;
    TU_EXPECT(rbf_grid_get_info(g, &info), RBF_OK);
    assert_int_equal(info.dims[0], 9);
    assert_int_equal(info.dims[1], 9);
    assert_int_equal(info.dims[2], 9);
    assert_true(info.bytes >= 729 * sizeof(float) && info.spacing == 0.5);
    /* a 1 x 1 orthographic image whose only ray runs down z through the
     * node column x = 0.5, y = 0 */
    rbf_camera cam = rbf_camera_default();
    cam.projection = RBF_ORTHOGRAPHIC;
    cam.eye[0] = 0.5; cam.eye[1] = 0; cam.eye[2] = 10;
    cam.look_at[0] = 0.5; cam.look_at[1] = 0; cam.look_at[2] = 0;
    cam.height = 0.1;
    const double eps = 0.5;
    rbf_tfn_point pts[2] = {{0.0f, {1, 1, 1, 0}}, {2.0f, {1, 1, 1, (float)(2 * eps)}}};
    rbf_tfn tf = {pts, 2};
    p.width = p.height = 1;
    p.dt = 0.1f;
    p.alpha_ext = 1.0f;
    rbf_framebuffer *fb;
    TU_EXPECT(rbf_framebuffer_create(1, 1, &fb), RBF_OK);
    rbf_render_stats st;
    TU_EXPECT(rbf_render_grid(g, &cam, &tf, 1, &p, fb, &st), RBF_OK);
    assert_int_equal(st.kernel, RBF_KERNEL_SMOOTH);
    /* expected: sum over samples t_k in the box [8, 12) of the z-linear
     * interpolation between the nodes' exact values */
    const double edge = exp(-2.0);
    double sum = 0.0;
    int samples = 0;
    for (int k = 0; (k + 0.5) * 0.1 < 12.0; ++k) {
        const double t = (k + 0.5) * (double)p.dt;
        if (t < 8.0)
            continue;
        ++samples;
        const double z = 10.0 - t, u = (z + 2.0) / 0.5;
        const int iz = (int)floor(u);
        const double f = u - iz;
        double v[2];
        for (int q = 0; q < 2; ++q) {
            const double zn = -2.0 + 0.5 * (iz + q), d2 = 0.25 + zn * zn;
            v[q] = d2 <= 4.0 ? (exp(-0.5 * d2) - edge) / (1.0 - edge) : 0.0;
        }
        sum += v[0] + f * (v[1] - v[0]);
    }
    assert_int_equal((int)st.samples, samples);
    const double want = 1.0 - exp(-eps * p.dt * sum);
    assert_true(want > 0.1);
    assert_true(fabs(rbf_framebuffer_pixels(fb)[3] - want) < 2e-5);
    rbf_framebuffer_release(fb);
    rbf_grid_release(g);
    rbf_scene_release(s);
}

/* A random cloud: the grid's image against the reference at the same dt for
 * spacings r/2, r/4, r/8: the error falls by about 4x per halving. */
static void test_converges_to_reference(void **state)
{
    (void)state;
    const double offset[3] = {3, -2, 1};
    tu_cloud cloud = tu_cloud_random(40, 5, 1.0, offset, 0.3f, 0.3f, 0.5f, 1.0f, 2);
    rbf_scene *s = tu_scene(&cloud);
    rbf_camera cam = side_camera();
    for (int a = 0; a < 3; ++a) {
        cam.eye[a] += offset[a];
        cam.look_at[a] += offset[a];
    }
    rbf_tfn_point pts[2][4];
    rbf_tfn tf[2] = {tu_tfn_ramp(pts[0], 1.5f, 4.0f), tu_tfn_ramp(pts[1], 1.5f, 4.0f)};
    pts[1][1].rgba[2] = 0.9f;
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 24;
    p.dt = 0.05f;
    p.alpha_ext = 1.0f;
    p.kernel = RBF_KERNEL_SMOOTH;
    rbf_framebuffer *ref = tu_reference(s, &cam, tf, 2, &p);
    double err[3];
    for (int q = 0; q < 3; ++q) {
        rbf_grid *g;
        TU_EXPECT(rbf_grid_create(s, 0.3 / (2 << q), &p, &g), RBF_OK);
        rbf_framebuffer *fb;
        TU_EXPECT(rbf_framebuffer_create(p.width, p.height, &fb), RBF_OK);
        TU_EXPECT(rbf_render_grid(g, &cam, tf, 2, &p, fb, NULL), RBF_OK);
        tu_diff d = tu_compare(fb, ref);
        err[q] = d.rmse;
        print_message("spacing r/%d: RMSE %.3g\n", 2 << q, d.rmse);
        assert_true(d.mean_b > 0.05);
        rbf_framebuffer_release(fb);
        rbf_grid_release(g);
    }
    assert_true(err[2] < 2e-3);
    assert_true(err[1] < err[0] / 2.5 && err[2] < err[1] / 2.5);
    rbf_framebuffer_release(ref);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    rbf_scene *s = tu_one_particle();
    rbf_render_params p = rbf_render_params_default();
    rbf_grid *g = (rbf_grid *)1;
    TU_EXPECT(rbf_grid_create(s, 0.0, &p, &g), RBF_ERR_BAD_PARAMETER);
    assert_null(g);
    TU_EXPECT(rbf_grid_create(s, NAN, &p, &g), RBF_ERR_BAD_PARAMETER);
    TU_EXPECT(rbf_grid_create(s, 1e-4, &p, &g), RBF_ERR_BAD_PARAMETER); /* 4e4^3 nodes */
    TU_EXPECT(rbf_grid_create(NULL, 0.5, &p, &g), RBF_ERR_NULL_ARGUMENT);
    TU_EXPECT(rbf_grid_create(s, 0.5, NULL, &g), RBF_ERR_NULL_ARGUMENT);
    /* the parameters the grid reads are checked by the library's table rows,
     * each refusal naming its key and giving the row's range */
    p.sigma = 0.0f;
    TU_EXPECT(rbf_grid_create(s, 0.5, &p, &g), RBF_ERR_BAD_SIGMA);
    p.sigma = 1001.0f;
    TU_EXPECT(rbf_grid_create(s, 0.5, &p, &g), RBF_ERR_BAD_SIGMA);
    assert_non_null(strstr(rbf_last_error(), "sigma = 1001"));
    p.sigma = 2.0f;
    p.kappa = -1.0f;
    TU_EXPECT(rbf_grid_create(s, 0.5, &p, &g), RBF_ERR_BAD_KAPPA);
    assert_non_null(strstr(rbf_last_error(), "kappa"));
    p.kappa = 1.0f;
    p.kernel = (rbf_kernel)7;
    TU_EXPECT(rbf_grid_create(s, 0.5, &p, &g), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "kernel"));
    p.kernel = RBF_KERNEL_GAUSSIAN;
    p.threads = 1025;
    TU_EXPECT(rbf_grid_create(s, 0.5, &p, &g), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "threads"));
    p.threads = 0;
    assert_null(g);
    TU_EXPECT(rbf_grid_create(s, 0.5, &p, &g), RBF_OK);
    rbf_camera cam = side_camera();
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.0f, 1.0f);
    rbf_framebuffer *fb;
    TU_EXPECT(rbf_framebuffer_create(8, 8, &fb), RBF_OK);
    p.width = p.height = 8;
    TU_EXPECT(rbf_render_grid(NULL, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_NULL_ARGUMENT);
    p.dt = -1.0f;
    TU_EXPECT(rbf_render_grid(g, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_DT);
    p.dt = 0.5f;
    TU_EXPECT(rbf_render_grid(g, &cam, &tf, 2, &p, fb, NULL), RBF_ERR_BAD_TRANSFER_FUNCTION);
    TU_EXPECT(rbf_grid_get_info(g, NULL), RBF_ERR_NULL_ARGUMENT);
    rbf_framebuffer_release(fb);
    rbf_grid_release(g);
    rbf_grid_release(NULL);
    rbf_scene_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nodes_hold_the_field),
        cmocka_unit_test(test_converges_to_reference),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
