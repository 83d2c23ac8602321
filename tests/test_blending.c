/* Front-to-back blending against closed forms: a constant extinction over a
 * slab gives 1 - exp(-tau L) as dt -> 0; the order of unlike samples matters;
 * early termination changes colour by at most 1 - alpha_ext per channel. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "test_util.h"

/* One particle at the origin, r = 1, sigma = 2: the ray extent is the box
 * [-2, 2]^3, so an axis-aligned ray crosses a slab of length L = 4. A flat
 * transfer function makes tau constant inside the extent. */
static void slab_converges_to_beer_lambert(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    rbf_scene *s = tu_one_particle();
    const float tau = 0.35f, colour[3] = {0.2f, 0.5f, 0.9f};
    rbf_tfn_point pts[2] = {{0.0f, {colour[0], colour[1], colour[2], tau}},
                            {1.0f, {colour[0], colour[1], colour[2], tau}}};
    rbf_tfn tf = {pts, 2};
    rbf_camera cam = rbf_camera_default();
    cam.projection = RBF_ORTHOGRAPHIC;
    cam.eye[0] = 0.1, cam.eye[1] = -0.2, cam.eye[2] = 10.0;
    cam.look_at[0] = 0.1, cam.look_at[1] = -0.2;
    cam.height = 1.0;
    const double expected = 1.0 - exp(-tau * 4.0);
    const float dts[4] = {0.3f, 0.07f, 0.013f, 0.0031f};
    for (int k = 0; k < 4; ++k) {
        rbf_render_params p = rbf_render_params_default();
        p.width = p.height = 4;
        p.dt = dts[k];
        p.alpha_ext = 1.0f;
        p.isa = isa;
        rbf_framebuffer *fb = tu_render(s, &cam, &tf, 1, &p, NULL);
        const float *px = rbf_framebuffer_pixels(fb);
        /* the discrete truth: n samples with (k + .5) dt in [8, 12), each
         * alpha = 1 - exp(-tau dt); and the limit 1 - exp(-tau L) as dt -> 0 */
        int n = 0;
        for (int kk = 0; (kk + 0.5) * dts[k] < 12.0; ++kk)
            n += (kk + 0.5) * dts[k] >= 8.0;
        const double sampled = 1.0 - exp(-tau * n * (double)dts[k]);
        for (int i = 0; i < 16; ++i) {
            const double A = px[4 * i + 3];
            if (fabs(A - sampled) > 5e-6)
                fail_msg("dt %g: A = %.7f but %d samples give %.7f", dts[k], A, n, sampled);
            for (int c = 0; c < 3; ++c)
                assert_true(fabs(px[4 * i + c] - colour[c] * A) <= 5e-6);
        }
        assert_true(fabs(sampled - expected) <= tau * dts[k] * 0.5 + 1e-12);
        printf("  dt %-7g A %.7f (%d samples: %.7f)  |A - (1 - exp(-tau L))| = %.2e\n", dts[k],
               px[3], n, sampled, fabs(px[3] - expected));
        rbf_framebuffer_release(fb);
    }
    rbf_scene_release(s);
}

/* Two particles on the view axis in two fields: red (field 0) at z = +1,
 * blue (field 1) at z = -1, each with opacity A0 alone. Seen from +z:
 * C = (A0, 0, (1 - A0) A0); from -z the other way round. */
static void order_of_samples_matters(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    const float xyz[6] = {0, 0, 1, 0, 0, -1};
    const uint32_t fields[2] = {0, 1};
    rbf_scene *s = NULL;
    TU_EXPECT(rbf_scene_create(&s), RBF_OK);
    TU_EXPECT(rbf_scene_set_positions(s, xyz, 2), RBF_OK);
    TU_EXPECT(rbf_scene_set_fields(s, fields, 2, 2), RBF_OK);
    TU_EXPECT(rbf_scene_set_radius(s, 0.25f), RBF_OK);
    TU_EXPECT(rbf_scene_commit(s), RBF_OK);
    rbf_tfn_point red[2] = {{0.0f, {1, 0, 0, 0}}, {1.0f, {1, 0, 0, 4}}};
    rbf_tfn_point blue[2] = {{0.0f, {0, 0, 1, 0}}, {1.0f, {0, 0, 1, 4}}};
    rbf_tfn tf[2] = {{red, 2}, {blue, 2}};
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 1;
    p.dt = 0.005f;
    p.alpha_ext = 1.0f;
    p.isa = isa;
    float rgba[2][4];
    for (int side = 0; side < 2; ++side) {
        rbf_camera cam = rbf_camera_default();
        cam.projection = RBF_ORTHOGRAPHIC;
        cam.eye[2] = side ? -6.0 : 6.0;
        cam.height = 0.01;
        rbf_framebuffer *fb = tu_render(s, &cam, tf, 2, &p, NULL);
        rbf_framebuffer *ref = tu_reference(s, &cam, tf, 2, &p);
        tu_diff d = tu_compare(fb, ref);
        assert_true(d.max_abs <= 1e-5);
        for (int c = 0; c < 4; ++c)
            rgba[side][c] = rbf_framebuffer_pixels(fb)[c];
        rbf_framebuffer_release(fb);
        rbf_framebuffer_release(ref);
    }
    /* A0 from the total: 1 - A = (1 - A0)^2 */
    const double A0 = 1.0 - sqrt(1.0 - rgba[0][3]);
    printf("  A0 %.4f; from +z: %.4f %.4f %.4f %.4f   from -z: %.4f %.4f %.4f %.4f\n", A0,
           rgba[0][0], rgba[0][1], rgba[0][2], rgba[0][3], rgba[1][0], rgba[1][1], rgba[1][2],
           rgba[1][3]);
    assert_true(A0 > 0.3 && A0 < 0.95);
    assert_true(fabsf(rgba[0][3] - rgba[1][3]) < 1e-6f); /* opacity commutes */
    assert_true(fabs(rgba[0][0] - A0) < 1e-5 && fabs(rgba[0][2] - (1 - A0) * A0) < 1e-5);
    assert_true(fabs(rgba[1][2] - A0) < 1e-5 && fabs(rgba[1][0] - (1 - A0) * A0) < 1e-5);
    rbf_scene_release(s);
}

static void early_termination_bound(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    tu_cloud cloud = tu_cloud_random(4000, 21, 1.0, NULL, 0.05f, 0.15f, 0.5f, 1.5f, 1);
    rbf_scene *s = tu_scene(&cloud);
    rbf_camera cam = rbf_camera_default();
    cam.eye[2] = 3.5;
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 3.0f, 30.0f); /* dense: most rays become opaque */
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 32;
    p.dt = 0.01f;
    p.isa = isa;
    p.alpha_ext = 1.0f;
    rbf_render_stats full_stats, st;
    rbf_framebuffer *full = tu_render(s, &cam, &tf, 1, &p, &full_stats);
    const float exts[3] = {0.5f, 0.9f, 0.99f};
    for (int k = 0; k < 3; ++k) {
        p.alpha_ext = exts[k];
        rbf_framebuffer *term = tu_render(s, &cam, &tf, 1, &p, &st);
        const float *a = rbf_framebuffer_pixels(term), *b = rbf_framebuffer_pixels(full);
        double worst = 0.0;
        int opaque = 0;
        for (int i = 0; i < p.width * p.height; ++i) {
            for (int c = 0; c < 4; ++c) {
                double e = fabs((double)a[4 * i + c] - b[4 * i + c]);
                worst = e > worst ? e : worst;
            }
            if (b[4 * i + 3] >= exts[k]) {
                assert_true(a[4 * i + 3] >= exts[k]); /* it stopped only once opaque enough */
                ++opaque;
            }
        }
        printf("  alpha_ext %.2f: max |C_term - C_full| = %.9f <= %.9f; %d opaque rays; samples %llu "
               "vs %llu\n",
               exts[k], worst, 1.0 - exts[k], opaque, (unsigned long long)st.samples,
               (unsigned long long)full_stats.samples);
        assert_true(opaque > 100);
        assert_true(worst <= 1.0 - exts[k] + 1e-6);
        assert_true(st.samples < full_stats.samples);
        rbf_framebuffer_release(term);
    }
    rbf_framebuffer_release(full);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(slab_converges_to_beer_lambert),
        cmocka_unit_test(order_of_samples_matters),
        cmocka_unit_test(early_termination_bound),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
