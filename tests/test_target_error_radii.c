/* Error-targeted settings on a scene whose radii span four decades (1e-4 to
 * 1, log-uniform): the planner takes its first dt from the smallest radius
 * on screen (of a particle some pixel's ray passes through), not from the
 * smallest radius, so most of the tiny particles, which fall between the
 * rays, cost nothing. The tiny particles a ray does pass through are bright
 * enough to matter (their column of opacity is up to ~2e-2), so a rule that
 * ignored them would miss the target in their pixels. The planned image
 * stays within the target (max abs) against the double reference at the
 * converged settings (dt/8, sigma 6, no early termination); the frame time
 * at the old rule's first step (half the smallest radius) is printed beside
 * the chosen one. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "camera/camera.h"
#include "test_util.h"

#define N_PARTICLES 800
#define SIDE 16 /* pixels: the converged reference resolves the reached radii */

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/* N_PARTICLES centres uniform in [-1.5, 1.5]^3, radii log-uniform in
 * [1e-4, 1], values uniform in [0.5, 2]. */
static tu_cloud four_decades(void)
{
    tu_cloud c;
    uint64_t st = 0x5eed4dec;
    memset(&c, 0, sizeof c);
    c.n = N_PARTICLES;
    c.xyz = malloc(c.n * 3 * sizeof *c.xyz);
    c.radii = malloc(c.n * sizeof *c.radii);
    c.values = malloc(c.n * sizeof *c.values);
    assert_true(c.xyz && c.radii && c.values);
    for (size_t i = 0; i < c.n; ++i) {
        for (int a = 0; a < 3; ++a)
            c.xyz[3 * i + a] = (float)(3.0 * tu_rand(&st) - 1.5);
        c.radii[i] = (float)pow(10.0, -4.0 * tu_rand(&st));
        c.values[i] = (float)(0.5 + 1.5 * tu_rand(&st));
    }
    return c;
}

static rbf_camera camera(void)
{
    rbf_camera cam = rbf_camera_default();
    cam.eye[0] = 1.0; cam.eye[1] = 1.5; cam.eye[2] = 6.0;
    cam.look_at[0] = cam.look_at[1] = cam.look_at[2] = 0.0;
    cam.fovy_degrees = 40.0;
    return cam;
}

/* Brute force: the smallest radius of a particle that some pixel's ray (t >= 0)
 * passes within sigma radii of. */
static double reached_min_radius(const tu_cloud *c, const rbf_camera *cam, double sigma)
{
    rbf_view v;
    double best = INFINITY;
    TU_EXPECT(rbf_view_setup(cam, SIDE, SIDE, &v), RBF_OK);
    for (size_t k = 0; k < c->n; ++k) {
        const double reach = sigma * c->radii[k];
        int hit = 0;
        for (int j = 0; j < SIDE && !hit; ++j)
            for (int i = 0; i < SIDE && !hit; ++i) {
                double o[3], d[3], t = 0.0, b2 = 0.0;
                rbf_view_ray(&v, i, j, o, d);
                for (int a = 0; a < 3; ++a)
                    t += (c->xyz[3 * k + a] - o[a]) * d[a];
                for (int a = 0; a < 3; ++a) {
                    const double e = c->xyz[3 * k + a] - o[a] - t * d[a];
                    b2 += e * e;
                }
                hit = b2 < reach * reach && t + sqrt(reach * reach - b2) > 0.0;
            }
        if (hit)
            best = fmin(best, c->radii[k]);
    }
    return best;
}

static double frame_ms(const rbf_scene *s, const rbf_camera *cam, const rbf_tfn *tf,
                       const rbf_render_params *p)
{
    const double t0 = now_ms();
    rbf_framebuffer *fb = tu_render(s, cam, tf, 1, p, NULL);
    const double t = now_ms() - t0;
    rbf_framebuffer_release(fb);
    return t;
}

static void check(float target)
{
    tu_cloud c = four_decades();
    rbf_scene *s = tu_scene(&c);
    rbf_camera cam = camera();
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 2.0f, 8.0f);
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = SIDE;
    p.target_error = target;
    rbf_render_params chosen;
    rbf_error_plan plan;
    double rmin = INFINITY;
    for (size_t i = 0; i < c.n; ++i)
        rmin = fmin(rmin, c.radii[i]);
    const double t0 = now_ms();
    TU_EXPECT(rbf_plan_target_error(s, &cam, &tf, 1, &p, &chosen, &plan), RBF_OK);
    const double plan_ms = now_ms() - t0;
    /* the first dt comes from the smallest reached particle (brute force over
     * every pixel's ray at the chosen sigma), well above the smallest radius */
    const double reached = reached_min_radius(&c, &cam, chosen.sigma);
    if (fabs(plan.min_radius - reached) > 1e-6 * reached)
        fail_msg("smallest radius on screen %.9g, brute force %.9g", plan.min_radius, reached);
    assert_true(plan.min_radius > 10.0 * rmin);
    assert_true(chosen.dt <= 0.5 * plan.min_radius);

    rbf_framebuffer *img = tu_render(s, &cam, &tf, 1, &chosen, NULL);
    rbf_render_params conv = rbf_render_params_default();
    conv.width = conv.height = SIDE;
    conv.dt = chosen.dt / 8.0f;
    conv.sigma = 6.0f;
    conv.alpha_ext = 1.0f;
    rbf_framebuffer *ref = tu_reference(s, &cam, &tf, 1, &conv);
    tu_diff d = tu_compare(img, ref);

    /* cost: the chosen frame and a frame at the old rule's first step */
    rbf_render_params old = chosen;
    old.dt = (float)(0.5 * rmin);
    const double ms_new = frame_ms(s, &cam, &tf, &chosen), ms_old = frame_ms(s, &cam, &tf, &old);
    print_message("target %g: r_min %.3g, r_min on screen %.3g; sigma %g, dt %.3g (old rule "
                  "starts at %.3g); predicted %.3g, measured max abs %.3g (RMSE %.3g); plan "
                  "%.0f ms (%d pilots), frame %.1f ms vs %.1f ms at the old first step\n",
                  (double)target, rmin, plan.min_radius, (double)chosen.sigma,
                  (double)chosen.dt, 0.5 * rmin, plan.predicted, d.max_abs, d.rmse, plan_ms,
                  plan.pilot_renders, ms_new, ms_old);
    assert_true(d.mean_b > 0.02);
    assert_true(d.max_abs <= target);
    rbf_framebuffer_release(img);
    rbf_framebuffer_release(ref);
    rbf_scene_release(s);
    tu_cloud_free(&c);
}

static void test_four_decades_1e2(void **state) { (void)state; check(1e-2f); }
static void test_four_decades_1e3(void **state) { (void)state; check(1e-3f); }

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_four_decades_1e2),
        cmocka_unit_test(test_four_decades_1e3),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
