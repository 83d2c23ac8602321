/* Error-targeted settings at the extremes (issue: "the trade holds there"):
 * the same cloud as tests/test_target_error.c seen by a camera 1e5 mean radii
 * away (field of view narrowed to frame it), and placed 1e7 from the origin
 * (positions in double, camera with it). The planned image stays within the
 * target (max abs) against the double reference at the converged settings
 * (dt/8, sigma 6, no early termination), and the far cloud's image equals
 * the same cloud's at the origin within the target too. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

typedef struct cloud_scene {
    tu_cloud cloud;
    rbf_scene *s;
} cloud_scene;

/* The cloud of tests/test_target_error.c, its centres moved by `at` (double). */
static cloud_scene make_cloud(double at)
{
    cloud_scene c;
    const double offset[3] = {0, 0, 0};
    c.cloud = tu_cloud_random(150, 21, 1.0, offset, 0.08f, 0.25f, 0.3f, 1.0f, 1);
    double *xyz = malloc(c.cloud.n * 3 * sizeof *xyz);
    assert_non_null(xyz);
    for (size_t i = 0; i < c.cloud.n * 3; ++i)
        xyz[i] = (double)c.cloud.xyz[i] + at;
    TU_EXPECT(rbf_scene_create(&c.s), RBF_OK);
    TU_EXPECT(rbf_scene_set_positions_d(c.s, xyz, c.cloud.n), RBF_OK);
    TU_EXPECT(rbf_scene_set_radii(c.s, c.cloud.radii, c.cloud.n), RBF_OK);
    TU_EXPECT(rbf_scene_set_values(c.s, c.cloud.values, c.cloud.n), RBF_OK);
    TU_EXPECT(rbf_scene_commit(c.s), RBF_OK);
    free(xyz);
    return c;
}

static void release(cloud_scene *c)
{
    rbf_scene_release(c->s);
    tu_cloud_free(&c->cloud);
}

/* Plans for `target`, renders, and returns the image (caller releases);
 * asserts it is within the target of the converged reference. */
static rbf_framebuffer *check(const rbf_scene *s, const rbf_camera *cam, float target)
{
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.2f, 6.0f);
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 32;
    p.target_error = target;
    rbf_render_params chosen;
    rbf_error_plan plan;
    TU_EXPECT(rbf_plan_target_error(s, cam, &tf, 1, &p, &chosen, &plan), RBF_OK);
    rbf_framebuffer *img = tu_render(s, cam, &tf, 1, &chosen, NULL);
    rbf_render_params conv = rbf_render_params_default();
    conv.width = conv.height = p.width;
    conv.dt = chosen.dt / 8.0f;
    conv.sigma = 6.0f;
    conv.alpha_ext = 1.0f;
    rbf_framebuffer *ref = tu_reference(s, cam, &tf, 1, &conv);
    tu_diff d = tu_compare(img, ref);
    print_message("target %g: sigma %g, dt %g, predicted %.3g; measured max abs %.3g, RMSE %.3g\n",
                  (double)target, (double)chosen.sigma, (double)chosen.dt, plan.predicted,
                  d.max_abs, d.rmse);
    assert_true(d.mean_b > 0.02);
    assert_true(d.max_abs <= target);
    rbf_framebuffer_release(ref);
    return img;
}

static rbf_camera near_camera(double at)
{
    rbf_camera cam = rbf_camera_default();
    cam.eye[0] = 0.5 + at; cam.eye[1] = 0.8 + at; cam.eye[2] = 3.5 + at;
    for (int a = 0; a < 3; ++a)
        cam.look_at[a] = at;
    cam.fovy_degrees = 40.0;
    return cam;
}

/* 1e5 mean radii (about 1.65e4) away, along the same line of sight, with the
 * field of view that keeps the cloud's size on screen. */
static void far_camera(float target)
{
    cloud_scene c = make_cloud(0.0);
    rbf_camera cam = near_camera(0.0);
    const double near = sqrt(0.5 * 0.5 + 0.8 * 0.8 + 3.5 * 3.5), far = 1e5 * 0.165;
    for (int a = 0; a < 3; ++a)
        cam.eye[a] *= far / near;
    cam.fovy_degrees = 2.0 * atan(tan(20.0 * 3.14159265358979323846 / 180.0) * near / far) * 180.0 / 3.14159265358979323846;
    rbf_framebuffer_release(check(c.s, &cam, target));
    release(&c);
}

/* The cloud and camera moved by 1e7 on every axis: within the target of the
 * reference, and of the cloud at the origin. */
static void far_data(float target)
{
    cloud_scene near = make_cloud(0.0), far = make_cloud(1e7);
    rbf_camera cn = near_camera(0.0), cf = near_camera(1e7);
    rbf_framebuffer *a = check(near.s, &cn, target), *b = check(far.s, &cf, target);
    tu_diff d = tu_compare(a, b);
    print_message("  at 1e7 vs at the origin: max abs %.3g\n", d.max_abs);
    assert_true(d.max_abs <= target);
    rbf_framebuffer_release(a);
    rbf_framebuffer_release(b);
    release(&near);
    release(&far);
}

static void test_far_camera_1e2(void **state) { (void)state; far_camera(1e-2f); }
static void test_far_camera_1e3(void **state) { (void)state; far_camera(1e-3f); }
static void test_far_data_1e2(void **state) { (void)state; far_data(1e-2f); }

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_far_camera_1e2),
        cmocka_unit_test(test_far_camera_1e3),
        cmocka_unit_test(test_far_data_1e2),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
