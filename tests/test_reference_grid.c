/* The reference's particle search (lib/reference/reference.c: one uniform grid per
 * octave of support radius) against a brute-force sum over every particle,
 * in double, on clouds whose radii span one value, one octave and four
 * decades; and the reference's rows on 1 and 2 threads: the same image bit
 * for bit (pixels are independent). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render/render_internal.h"
#include "scene/scene.h"
#include "test_util.h"

/* kappa sum of k_i exp(-d^2 / 2 r_i^2) over every committed particle with
 * d <= sigma r_i, at the positions the scene stores (centre + float offset),
 * so that only the search differs from the reference, not the input. */
static double brute_force_phi(const rbf_particles *p, double sigma, double kappa,
                              const double x[3])
{
    double phi = 0.0;
    for (size_t i = 0; i < p->n; ++i) {
        const double r = p->radius ? p->radius[i] : p->radius_const;
        const double k = p->value ? p->value[i] : p->value_const;
        const double e[3] = {x[0] - (p->center[0] + p->x[i]), x[1] - (p->center[1] + p->y[i]),
                             x[2] - (p->center[2] + p->z[i])};
        const double d2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
        if (d2 <= sigma * sigma * r * r)
            phi += kappa * k * exp(-d2 / (2.0 * r * r));
    }
    return phi;
}

/* Phi at points near particles of every size (so that small supports are
 * hit), against the brute-force sum. */
static void check_cloud(tu_cloud *c, const char *what)
{
    const double sigma = 3.0, kappa = 1.25; /* exact in float, as the API takes them */
    rbf_scene *s = tu_scene(c);
    uint64_t seed = 7;
    double worst = 0.0;
    int inside = 0;
    for (int k = 0; k < 3000; ++k) {
        const size_t i = (size_t)(tu_rand(&seed) * c->n) % c->n;
        const double r = c->radii ? c->radii[i] : c->radius_const;
        double x[3], phi, grad[3];
        for (int a = 0; a < 3; ++a)
            x[a] = c->xyz[3 * i + a] + 2.0 * r * (2.0 * tu_rand(&seed) - 1.0);
        TU_EXPECT(rbf_reference_field_at(s, (float)sigma, (float)kappa, x, &phi, grad), RBF_OK);
        const double want = brute_force_phi(&s->p, sigma, kappa, x);
        const double err = fabs(phi - want) / fmax(fabs(want), 1e-300);
        worst = fmax(worst, want != 0.0 ? err : fabs(phi));
        inside += want != 0.0;
    }
    printf("%s: %d of 3000 points inside a support, worst relative error %.2e\n", what, inside,
           worst);
    assert_true(inside > 2000);
    /* the same particles summed in another order */
    assert_true(worst <= 1e-12);
    rbf_scene_release(s);
}

static void one_radius(void **state)
{
    (void)state;
    tu_cloud c = tu_cloud_random(3000, 11, 1.0, NULL, 0.05f, 0.05f, 0.5f, 1.5f, 1);
    check_cloud(&c, "one radius");
    tu_cloud_free(&c);
}

static void one_octave(void **state)
{
    (void)state;
    tu_cloud c = tu_cloud_random(3000, 12, 1.0, NULL, 0.03f, 0.06f, 0.5f, 1.5f, 1);
    check_cloud(&c, "radii 0.03-0.06");
    tu_cloud_free(&c);
}

/* Radii log-uniform over 1e-4 .. 1 in a box of size 2: 15 levels, most
 * particles tiny, a few spanning the box. */
static void four_decades(void **state)
{
    (void)state;
    tu_cloud c = tu_cloud_random(3000, 13, 1.0, NULL, 0.01f, 0.02f, 0.5f, 1.5f, 1);
    uint64_t seed = 5;
    for (size_t i = 0; i < c.n; ++i)
        c.radii[i] = (float)pow(10.0, -4.0 + 4.0 * tu_rand(&seed));
    check_cloud(&c, "radii 1e-4-1");
    tu_cloud_free(&c);
}

static void rows_on_two_threads(void **state)
{
    (void)state;
    tu_cloud c = tu_cloud_random(500, 14, 1.0, NULL, 0.05f, 0.2f, 0.5f, 1.5f, 2);
    rbf_scene *s = tu_scene(&c);
    rbf_camera cam = rbf_camera_default();
    cam.eye[2] = 3.5;
    rbf_tfn_point pts[4];
    rbf_tfn tfns[2] = {tu_tfn_ramp(pts, 2.0f, 8.0f), tu_tfn_ramp(pts, 2.0f, 8.0f)};
    rbf_render_params p = rbf_render_params_default();
    p.width = 37, p.height = 29, p.dt = 0.03f, p.lighting = 1;
    p.threads = 1;
    rbf_framebuffer *one = tu_reference(s, &cam, tfns, 2, &p);
    p.threads = 2;
    rbf_framebuffer *two = tu_reference(s, &cam, tfns, 2, &p);
    const tu_diff d = tu_compare(one, two);
    assert_true(d.mean_a > 0.01);
    assert_memory_equal(rbf_framebuffer_pixels(one), rbf_framebuffer_pixels(two),
                        4 * sizeof(float) * 37 * 29);
    rbf_framebuffer_release(one);
    rbf_framebuffer_release(two);
    rbf_scene_release(s);
    tu_cloud_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(one_radius),
        cmocka_unit_test(one_octave),
        cmocka_unit_test(four_decades),
        cmocka_unit_test(rows_on_two_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
