/* The kernel against closed forms: the optical depth of a ray through one
 * particle's centre is kappa k r sqrt(2 pi) erf(sigma / sqrt 2) (the
 * truncated Gaussian's integral); sums over many particles do not depend on
 * the order in which the particles were given. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "test_util.h"

static void optical_depth_matches_erf(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    const float xyz[3] = {0.3f, -0.2f, 0.1f}, r = 0.5f, k = 1.5f;
    rbf_scene *s = NULL;
    TU_EXPECT(rbf_scene_create(&s), RBF_OK);
    TU_EXPECT(rbf_scene_set_positions(s, xyz, 1), RBF_OK);
    TU_EXPECT(rbf_scene_set_radius(s, r), RBF_OK);
    TU_EXPECT(rbf_scene_set_value(s, k), RBF_OK);
    TU_EXPECT(rbf_scene_commit(s), RBF_OK);
    /* tau = value exactly: linear ramp with A = x over a range holding the peak */
    rbf_tfn_point pts[2] = {{0.0f, {1, 1, 1, 0.0f}}, {4.0f, {1, 1, 1, 4.0f}}};
    rbf_tfn tf = {pts, 2};
    rbf_camera cam = rbf_camera_default(); /* a 1 x 1 image: its ray hits the centre */
    cam.eye[0] = xyz[0], cam.eye[1] = xyz[1], cam.eye[2] = 7.0;
    cam.look_at[0] = xyz[0], cam.look_at[1] = xyz[1], cam.look_at[2] = xyz[2];
    const float sigmas[3] = {2.0f, 3.0f, 4.0f}, kappas[3] = {0.8f, 1.0f, 0.4f};
    for (int si = 0; si < 3; ++si) {
        const double sigma = sigmas[si], kappa = kappas[si];
        const double exact = kappa * k * r * sqrt(2.0 * 3.14159265358979323846) * erf(sigma / sqrt(2.0));
        const float dts[3] = {0.05f, 0.01f, 0.002f};
        for (int di = 0; di < 3; ++di) {
            rbf_render_params p = rbf_render_params_default();
            p.width = p.height = 1;
            p.dt = dts[di];
            p.sigma = sigmas[si];
            p.kappa = kappas[si];
            p.alpha_ext = 1.0f;
            p.isa = isa;
            rbf_framebuffer *fb = tu_render(s, &cam, &tf, 1, &p, NULL);
            const double A = rbf_framebuffer_pixels(fb)[3], od = -log(1.0 - A);
            /* midpoint rule on a Gaussian cut at +-sigma r: the cut ends fall
             * between samples, at most dt * (value at the cut) each side in
             * total; plus O(dt^2) curvature and float blending rounding */
            const double bound = dts[di] * kappa * k * exp(-0.5 * sigma * sigma) +
                                 dts[di] * dts[di] * kappa * k / (r * r) + 2e-5 * exact;
            printf("  sigma %.0f dt %-6g optical depth %.6f, closed form %.6f, |diff| %.2e <= %.2e\n",
                   sigma, dts[di], od, exact, fabs(od - exact), bound);
            assert_true(fabs(od - exact) <= bound);
            rbf_framebuffer_release(fb);
        }
    }
    rbf_scene_release(s);
}

static void sums_are_order_independent(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    tu_cloud a = tu_cloud_random(6000, 77, 1.0, NULL, 0.03f, 0.1f, -0.5f, 1.5f, 1);
    tu_cloud b = tu_cloud_random(6000, 77, 1.0, NULL, 0.03f, 0.1f, -0.5f, 1.5f, 1);
    uint64_t seed = 5;
    for (size_t i = a.n - 1; i > 0; --i) { /* Fisher-Yates shuffle of b */
        size_t j = (size_t)(tu_rand(&seed) * (double)(i + 1));
        for (int c = 0; c < 3; ++c) {
            float t = b.xyz[3 * i + c];
            b.xyz[3 * i + c] = b.xyz[3 * j + c];
            b.xyz[3 * j + c] = t;
        }
        float t = b.radii[i]; b.radii[i] = b.radii[j]; b.radii[j] = t;
        t = b.values[i]; b.values[i] = b.values[j]; b.values[j] = t;
    }
    rbf_scene *sa = tu_scene(&a), *sb = tu_scene(&b);
    rbf_camera cam = rbf_camera_default();
    cam.eye[0] = 1.0, cam.eye[2] = 3.0;
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 3.0f, 5.0f);
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 40;
    p.dt = 0.01f;
    p.isa = isa;
    rbf_framebuffer *fa = tu_render(sa, &cam, &tf, 1, &p, NULL), *fb = tu_render(sb, &cam, &tf, 1, &p, NULL);
    tu_diff d = tu_compare(fa, fb);
    printf("  shuffled particles: max |diff| %.2e, mean %.4f\n", d.max_abs, d.mean_a);
    assert_true(d.mean_a > 0.01);
    assert_true(d.max_abs <= 1e-5);
    rbf_framebuffer_release(fa);
    rbf_framebuffer_release(fb);
    rbf_scene_release(sa);
    rbf_scene_release(sb);
    tu_cloud_free(&a);
    tu_cloud_free(&b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(optical_depth_matches_erf),
        cmocka_unit_test(sums_are_order_independent),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
