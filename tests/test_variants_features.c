/* The analysis features against independent truth, on the backend under test
 * (RBFVOL_ISA): the reference's analytic gradient against central
 * differences of its own double field; colour by attribute against a
 * constant attribute (one colour) and against a two-particle ray summed here
 * in double from the conventions; a field subset against the scene without
 * the hidden particles (same evaluations, no rebuild) and the reference.
 * Lit renders against the lit reference: test_variants, every variant. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render/render_internal.h"
#include "test_util.h"

/* grad Phi of the reference vs central differences of Phi, rel. error <= 1e-3
 * wherever |grad Phi| is not tiny (> 1e-3 |Phi| / r_max, the unlit limit). */
static void gradient_vs_differences(void **state)
{
    (void)state;
    tu_cloud cloud = tu_cloud_random(400, 5, 1.0, NULL, 0.08f, 0.2f, -0.5f, 1.5f, 2);
    rbf_scene *s = tu_scene(&cloud);
    uint64_t seed = 99;
    int checked = 0;
    double worst = 0.0;
    for (int k = 0; k < 400; ++k) {
        double x[3], phi[2], grad[6];
        for (int a = 0; a < 3; ++a)
            x[a] = 2.0 * tu_rand(&seed) - 1.0;
        TU_EXPECT(rbf_reference_field_at(s, 3.0f, 1.3f, x, phi, grad), RBF_OK);
        double num[6];
        const double h = 1e-5;
        for (int a = 0; a < 3; ++a) {
            double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]}, pp[2], pm[2], g[6];
            xp[a] += h, xm[a] -= h;
            TU_EXPECT(rbf_reference_field_at(s, 3.0f, 1.3f, xp, pp, g), RBF_OK);
            TU_EXPECT(rbf_reference_field_at(s, 3.0f, 1.3f, xm, pm, g), RBF_OK);
            for (int m = 0; m < 2; ++m)
                num[3 * m + a] = (pp[m] - pm[m]) / (2.0 * h);
        }
        for (int m = 0; m < 2; ++m) {
            const double *g = grad + 3 * m, *n = num + 3 * m;
            const double len = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
            if (!(len > 1e-3 * fabs(phi[m]) / 0.2) || len < 1e-6)
                continue; /* tiny: unlit there; or outside every support */
            const double e = sqrt((g[0] - n[0]) * (g[0] - n[0]) + (g[1] - n[1]) * (g[1] - n[1]) +
                                  (g[2] - n[2]) * (g[2] - n[2])) / len;
            worst = e > worst ? e : worst;
            ++checked;
        }
    }
    printf("  %d gradients vs central differences: worst relative error %.2e\n", checked, worst);
    assert_true(checked > 100);
    assert_true(worst <= 1e-3);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

static const rbf_tfn_point map_pts[2] = {{0.0f, {0.0f, 0.0f, 1.0f, 1.0f}},
                                         {1.0f, {1.0f, 0.5f, 0.0f, 1.0f}}};

/* A constant attribute: every pixel is A times the map's colour there. */
static void constant_attribute(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    tu_cloud cloud = tu_cloud_random(2000, 3, 1.0, NULL, 0.04f, 0.1f, 0.5f, 1.5f, 2);
    rbf_scene *s = tu_scene(&cloud);
    float *attr = malloc(cloud.n * sizeof *attr);
    assert_non_null(attr);
    for (size_t i = 0; i < cloud.n; ++i)
        attr[i] = 0.3f;
    TU_EXPECT(rbf_scene_set_attribute(s, attr, cloud.n), RBF_OK);
    TU_EXPECT(rbf_scene_commit(s), RBF_OK);
    const rbf_tfn map = {map_pts, 2};
    const double want[3] = {0.3, 0.15, 0.7}; /* the map at 0.3 */
    rbf_tfn_point pts[2][4];
    rbf_tfn tf[2] = {tu_tfn_ramp(pts[0], 2.5f, 5.0f), tu_tfn_ramp(pts[1], 2.5f, 5.0f)};
    rbf_camera cam = rbf_camera_default();
    cam.eye[2] = 3.5;
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 32;
    p.dt = 0.01f;
    p.isa = isa;
    p.attribute_colormap = &map;
    for (int lit = 0; lit <= 1; ++lit) {
        p.lighting = lit;
        p.specular = 0.0f, p.ambient = 1.0f, p.diffuse = 0.0f; /* lit: the same colour */
        rbf_framebuffer *fb = tu_render(s, &cam, tf, 2, &p, NULL);
        const float *px = rbf_framebuffer_pixels(fb);
        double worst = 0.0, sum_a = 0.0;
        for (int i = 0; i < p.width * p.height; ++i) {
            sum_a += px[4 * i + 3];
            for (int ch = 0; ch < 3; ++ch) {
                const double e = fabs(px[4 * i + ch] - px[4 * i + 3] * want[ch]);
                worst = e > worst ? e : worst;
            }
        }
        printf("  constant attribute, lighting %d: worst |C - A c(0.3)| %.2e, mean A %.3f\n", lit,
               worst, sum_a / (p.width * p.height));
        assert_true(sum_a / (p.width * p.height) > 0.05);
        assert_true(worst <= 2e-6);
        rbf_framebuffer_release(fb);
    }
    free(attr);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

/* Two particles on one orthographic ray with attributes 0 and 1: the pixel
 * against the conventions summed here in double (samples, field, weighted
 * attribute, linear map, tau, front-to-back blending). */
static void two_particle_blend(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    const float xyz[6] = {0.0f, 0.0f, -0.3f, 0.0f, 0.0f, 0.3f}, values[2] = {1.0f, 0.6f};
    const float attr[2] = {0.0f, 1.0f};
    rbf_scene *s = NULL;
    TU_EXPECT(rbf_scene_create(&s), RBF_OK);
    TU_EXPECT(rbf_scene_set_positions(s, xyz, 2), RBF_OK);
    TU_EXPECT(rbf_scene_set_radius(s, 0.5f), RBF_OK);
    TU_EXPECT(rbf_scene_set_values(s, values, 2), RBF_OK);
    TU_EXPECT(rbf_scene_set_attribute(s, attr, 2), RBF_OK);
    TU_EXPECT(rbf_scene_commit(s), RBF_OK);
    const rbf_tfn map = {map_pts, 2};
    const rbf_tfn_point tpts[2] = {{0.0f, {1, 1, 1, 0.0f}}, {1.0f, {1, 1, 1, 3.0f}}};
    const rbf_tfn tf = {tpts, 2};
    rbf_camera cam = rbf_camera_default();
    cam.projection = RBF_ORTHOGRAPHIC;
    cam.eye[0] = cam.eye[1] = 0.0, cam.eye[2] = 5.0;
    cam.look_at[0] = cam.look_at[1] = cam.look_at[2] = 0.0;
    cam.height = 0.01;
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 1;
    p.dt = 0.02f;
    p.alpha_ext = 1.0f;
    p.isa = isa;
    p.attribute_colormap = &map;
    rbf_framebuffer *fb = tu_render(s, &cam, &tf, 1, &p, NULL);
    const float *px = rbf_framebuffer_pixels(fb);
    /* the ray: z = 5 - t; box z in [-0.3 - 1, 0.3 + 1] (sigma 2, r 0.5) */
    double C[3] = {0, 0, 0}, A = 0.0;
    const double dt = p.dt, r = 0.5, z0 = 5.0 - 1.3, z1 = 5.0 + 1.3;
    for (int k = 0; (k + 0.5) * dt < z1; ++k) {
        const double t = (k + 0.5) * dt;
        if (t < z0)
            continue;
        const double z = 5.0 - t, d1 = z + 0.3, d2 = z - 0.3;
        const double g1 = fabs(d1) <= 2 * r ? exp(-d1 * d1 / (2 * r * r)) : 0.0;
        const double g2 = fabs(d2) <= 2 * r ? exp(-d2 * d2 / (2 * r * r)) : 0.0;
        const double phi = 1.0 * g1 + 0.6 * g2;
        if (phi == 0.0)
            continue;
        const double abar = (0.6 * g2 * 1.0) / phi; /* attributes 0 and 1 */
        const double c[3] = {abar, 0.5 * abar, 1.0 - abar};
        const double tau = 3.0 * (phi < 1.0 ? phi : 1.0);
        const double alpha = 1.0 - exp(-tau * dt), w = (1.0 - A) * alpha;
        for (int ch = 0; ch < 3; ++ch)
            C[ch] += w * c[ch];
        A += w;
    }
    printf("  two particles: rendered (%.6f %.6f %.6f %.6f), closed form (%.6f %.6f %.6f %.6f)\n",
           px[0], px[1], px[2], px[3], C[0], C[1], C[2], A);
    assert_true(A > 0.3 && C[0] > 0.05 && C[2] > 0.05); /* both particles show */
    for (int ch = 0; ch < 3; ++ch)
        assert_true(fabs(px[ch] - C[ch]) <= 2e-5);
    assert_true(fabs(px[3] - A) <= 2e-5);
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
}

/* Fields 0 and 2 of 3 shown: the same evaluations and the same image, bit for
 * bit, as the scene whose field-1 particles hold 0; no rebuild; and the
 * reference with the same subset. */
static void field_subset(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    tu_cloud cloud = tu_cloud_random(3000, 21, 1.0, NULL, 0.04f, 0.1f, 0.5f, 1.5f, 3);
    rbf_scene *s = tu_scene(&cloud);
    /* the same positions (so the same centre and BVH) with field 1's values 0:
     * particles of value 0 are dropped before any evaluation */
    tu_cloud kept = cloud;
    kept.values = malloc(cloud.n * sizeof(float));
    assert_non_null(kept.values);
    for (size_t i = 0; i < cloud.n; ++i)
        kept.values[i] = cloud.fields[i] == 1 ? 0.0f : cloud.values[i];
    rbf_scene *s2 = tu_scene(&kept);
    rbf_tfn_point pts[3][4];
    rbf_tfn tf[3];
    for (int m = 0; m < 3; ++m) {
        tf[m] = tu_tfn_ramp(pts[m], 2.5f, 5.0f);
        pts[m][1].rgba[m] = 0.2f;
    }
    rbf_camera cam = rbf_camera_default();
    cam.eye[2] = 3.5;
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 40;
    p.dt = 0.01f;
    p.sigma = 3.0f;
    p.alpha_ext = 1.0f;
    p.isa = isa;
    p.count_work = 1;
    rbf_render_stats all, subset, without;
    rbf_scene_info before, after;
    TU_EXPECT(rbf_scene_get_info(s, &before), RBF_OK);
    rbf_framebuffer *fa = tu_render(s, &cam, tf, 3, &p, &all);
    p.visible_fields = 0x5; /* fields 0 and 2 */
    rbf_framebuffer *fs = tu_render(s, &cam, tf, 3, &p, &subset);
    rbf_framebuffer *ref = tu_reference(s, &cam, tf, 3, &p);
    p.visible_fields = 0;
    rbf_framebuffer *fw = tu_render(s2, &cam, tf, 3, &p, &without);
    TU_EXPECT(rbf_scene_get_info(s, &after), RBF_OK);
    tu_diff dw = tu_compare(fs, fw), dr = tu_compare(fs, ref), da = tu_compare(fs, fa);
    printf("  subset {0, 2}: %llu evaluations (all fields %llu, field 1 zeroed %llu); vs "
           "that scene max %.2e, vs reference rmse %.2e max %.2e, vs all fields max %.2e\n",
           (unsigned long long)subset.evaluations, (unsigned long long)all.evaluations,
           (unsigned long long)without.evaluations, dw.max_abs, dr.rmse, dr.max_abs, da.max_abs);
    assert_true(subset.evaluations == without.evaluations);
    assert_true(subset.evaluations < all.evaluations);
    assert_true(after.builds == before.builds);
    assert_memory_equal(rbf_framebuffer_pixels(fs), rbf_framebuffer_pixels(fw),
                        (size_t)p.width * (size_t)p.height * 4 * sizeof(float));
    assert_true(dr.rmse <= 1e-5 && dr.max_abs <= 2e-3);
    assert_true(da.max_abs > 1e-2); /* field 1 did show before */
    p.visible_fields = 0x8; /* field 3 does not exist */
    rbf_framebuffer *bad = NULL;
    TU_EXPECT(rbf_framebuffer_create(p.width, p.height, &bad), RBF_OK);
    TU_EXPECT(rbf_render(s, &cam, tf, 3, &p, bad, NULL), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "visible_fields"));
    rbf_framebuffer_release(bad);
    rbf_framebuffer_release(fa);
    rbf_framebuffer_release(fs);
    rbf_framebuffer_release(fw);
    rbf_framebuffer_release(ref);
    rbf_scene_release(s);
    rbf_scene_release(s2);
    free(kept.values);
    tu_cloud_free(&cloud);
}

/* Bad analysis parameters fail with a message naming them. */
static void bad_parameters(void **state)
{
    (void)state;
    rbf_scene *s = tu_one_particle();
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.0f, 2.0f);
    rbf_camera cam = rbf_camera_default();
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 4;
    rbf_framebuffer *fb = NULL;
    TU_EXPECT(rbf_framebuffer_create(4, 4, &fb), RBF_OK);
    const rbf_tfn map = {map_pts, 2};
    p.attribute_colormap = &map; /* the scene has no attribute */
    TU_EXPECT(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "attribute"));
    p = rbf_render_params_default();
    p.width = p.height = 4;
    p.lighting = 1;
    p.shininess = 0;
    TU_EXPECT(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "shininess"));
    p.shininess = 8;
    p.ambient = -1.0f;
    TU_EXPECT(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "ambient"));
    const float nan_attr = NAN;
    TU_EXPECT(rbf_scene_set_attribute(s, &nan_attr, 1), RBF_ERR_NONFINITE_VALUE);
    TU_EXPECT(rbf_scene_set_attribute(s, NULL, 1), RBF_ERR_NULL_ARGUMENT);
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(gradient_vs_differences), cmocka_unit_test(constant_attribute),
        cmocka_unit_test(two_particle_blend),      cmocka_unit_test(field_subset),
        cmocka_unit_test(bad_parameters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
