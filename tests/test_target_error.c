/* Error-targeted settings: for each target the planned settings, rendered at
 * full size by the widest backend (the planner does not depend on it; the
 * backends are compared with the reference elsewhere), stay within the target (max abs)
 * against the double reference at the converged settings (dt/8, sigma 6,
 * no early termination) - an independent renderer and independent settings;
 * rendering with params.target_error gives the planned image itself. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

static void check_target(float target, rbf_kernel kernel)
{
        const double offset[3] = {0, 0, 0};
    tu_cloud cloud = tu_cloud_random(150, 21, 1.0, offset, 0.08f, 0.25f, 0.3f, 1.0f, 1);
    rbf_scene *s = tu_scene(&cloud);
    rbf_camera cam = rbf_camera_default();
    cam.eye[0] = 0.5; cam.eye[1] = 0.8; cam.eye[2] = 3.5;
    cam.fovy_degrees = 40.0;
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.2f, 6.0f);
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 32;
    p.kernel = kernel;
    p.target_error = target;
    rbf_render_params chosen;
    rbf_error_plan plan;
    TU_EXPECT(rbf_plan_target_error(s, &cam, &tf, 1, &p, &chosen, &plan), RBF_OK);
    print_message("target %g (%s): sigma %g, dt %g, alpha_ext %g, exp %s; predicted %.3g "
                  "(truncation %.2g, step %.2g, termination %.2g), %d pilots\n",
                  (double)target, rbf_kernel_name(kernel), (double)chosen.sigma,
                  (double)chosen.dt, (double)chosen.alpha_ext, rbf_exp_mode_name(chosen.exp_mode),
                  plan.predicted, plan.truncation, plan.step, plan.termination,
                  plan.pilot_renders);
    assert_true(plan.predicted <= target);
    assert_true(plan.pilot_evaluations == 0 && plan.pilot_kernel_slots == 0);
    /* counting the pilots' work (for rbfbench's plan / frame ratio) changes no choice */
    rbf_render_params counted = p, chosen_counted;
    rbf_error_plan plan_counted;
    counted.count_work = 1;
    TU_EXPECT(rbf_plan_target_error(s, &cam, &tf, 1, &counted, &chosen_counted, &plan_counted),
              RBF_OK);
    assert_true(plan_counted.dt == plan.dt && plan_counted.sigma == plan.sigma &&
                plan_counted.predicted == plan.predicted);
    assert_true(plan_counted.pilot_evaluations > 0 && plan_counted.pilot_samples > 0 &&
                plan_counted.pilot_evaluations <= plan_counted.pilot_kernel_slots);
    assert_true(chosen.target_error == 0.0f && chosen.width == p.width);
    assert_true(plan.dt == chosen.dt && plan.sigma == chosen.sigma);
    rbf_render_stats st;
    rbf_framebuffer *img = tu_render(s, &cam, &tf, 1, &chosen, NULL);
    rbf_framebuffer *auto_img = tu_render(s, &cam, &tf, 1, &p, &st);
    assert_memory_equal(rbf_framebuffer_pixels(img), rbf_framebuffer_pixels(auto_img),
                        (size_t)p.width * p.height * 4 * sizeof(float));
    assert_true(st.dt == chosen.dt && st.sigma == chosen.sigma &&
                st.alpha_ext == chosen.alpha_ext && st.exp_mode == chosen.exp_mode);
    assert_true(st.predicted_error == plan.predicted);
    rbf_render_params conv = rbf_render_params_default();
    conv.width = conv.height = p.width;
    conv.dt = chosen.dt / 8.0f;
    conv.sigma = 6.0f;
    conv.alpha_ext = 1.0f;
    rbf_framebuffer *ref = tu_reference(s, &cam, &tf, 1, &conv);
    tu_diff d = tu_compare(img, ref);
    print_message("  measured max abs %.3g, RMSE %.3g\n", d.max_abs, d.rmse);
    assert_true(d.mean_b > 0.02);
    assert_true(d.max_abs <= target);
    rbf_framebuffer_release(img);
    rbf_framebuffer_release(auto_img);
    rbf_framebuffer_release(ref);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

static void test_target_1e2(void **state) { (void)state; check_target(1e-2f, RBF_KERNEL_GAUSSIAN); }
static void test_target_1e3(void **state) { (void)state; check_target(1e-3f, RBF_KERNEL_GAUSSIAN); }

static void test_bad_targets(void **state)
{
    (void)state;
    rbf_scene *s = tu_one_particle();
    rbf_camera cam = rbf_camera_default();
    cam.eye[2] = 5;
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.0f, 1.0f);
    rbf_render_params p = rbf_render_params_default(), out;
    rbf_error_plan plan;
    p.width = p.height = 8;
    rbf_framebuffer *fb;
    TU_EXPECT(rbf_framebuffer_create(8, 8, &fb), RBF_OK);
    const float bad[] = {-1e-3f, 2.0f, 1e-8f, NAN, INFINITY, nextafterf(1e-6f, 0.0f)};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; ++i) {
        p.target_error = bad[i];
        TU_EXPECT(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_PARAMETER);
        TU_EXPECT(rbf_plan_target_error(s, &cam, &tf, 1, &p, &out, &plan), RBF_ERR_BAD_PARAMETER);
    }
    /* the float below the lower bound, printed so that it differs from 1e-6 */
    if (!strstr(rbf_last_error(), "target_error = 9.99999884e-07 must be in [1e-6, 1]"))
        fail_msg("message \"%s\" does not give the float below 1e-6", rbf_last_error());
    /* the documented lower bound itself, 1e-6 as the float field holds it */
    p.target_error = 1e-6f;
    TU_EXPECT(rbf_plan_target_error(s, &cam, &tf, 1, &p, &out, &plan), RBF_OK);
    assert_true(plan.target == (double)1e-6f);
    TU_EXPECT(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_OK);
    p.target_error = 1e-2f;
    TU_EXPECT(rbf_plan_target_error(s, &cam, &tf, 1, &p, NULL, &plan), RBF_ERR_NULL_ARGUMENT);
    TU_EXPECT(rbf_plan_target_error(s, NULL, &tf, 1, &p, &out, &plan), RBF_ERR_NULL_ARGUMENT);
    TU_EXPECT(rbf_plan_target_error(s, &cam, &tf, 2, &p, &out, &plan),
              RBF_ERR_BAD_TRANSFER_FUNCTION);
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_target_1e2),
        cmocka_unit_test(test_target_1e3),
        cmocka_unit_test(test_bad_targets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
