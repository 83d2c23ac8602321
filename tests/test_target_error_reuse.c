/* Reusing a plan across frames (rbf_error_plan_still_valid, docs/accuracy.md
 * "Reusing a plan"): a trajectory whose particles jitter while the camera
 * orbits at the same distance plans once and keeps the settings, and its last
 * frame, rendered with them, is still within the target (max abs) of the
 * double reference at the converged settings (dt/8, sigma 6, no early
 * termination); a trajectory whose scene grows or shrinks plans again at
 * every frame (each frame changes it past the tolerance) and meets the target
 * on its last frame too;
 * each rule of the check refuses the change it names. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#define N 150
#define SIDE 32
#define FRAMES 6

/* The cloud of tests/test_target_error.c, frame f: every centre moved by
 * up to `jitter` (a deterministic wobble) and the whole scaled by `scale`
 * (positions and radii). */
static rbf_scene *frame_scene(int f, double jitter, double scale)
{
    const double offset[3] = {0, 0, 0};
    tu_cloud c = tu_cloud_random(N, 21, 1.0, offset, 0.08f, 0.25f, 0.3f, 1.0f, 1);
    for (size_t i = 0; i < c.n; ++i) {
        for (int a = 0; a < 3; ++a)
            c.xyz[3 * i + a] = (float)(scale * (c.xyz[3 * i + a] +
                                                jitter * sin(1.7 * (double)i + 2.3 * a + f)));
        c.radii[i] = (float)(scale * c.radii[i]);
    }
    rbf_scene *s = tu_scene(&c);
    tu_cloud_free(&c);
    return s;
}

/* The camera of tests/test_target_error.c turned by `degrees` about the y axis
 * through the origin (an orbit), at `distance` times its distance. */
static rbf_camera orbit_camera(double degrees, double distance)
{
    rbf_camera cam = rbf_camera_default();
    const double a = degrees * 3.14159265358979323846 / 180.0, x = 0.5, z = 3.5;
    cam.eye[0] = distance * (x * cos(a) + z * sin(a));
    cam.eye[1] = distance * 0.8;
    cam.eye[2] = distance * (-x * sin(a) + z * cos(a));
    cam.fovy_degrees = 40.0;
    return cam;
}

typedef struct planner_state {
    rbf_error_plan plan;
    rbf_render_params chosen;
    int has_plan, plans;
} planner_state;

/* What a trajectory renderer does: plan when there is no plan or it no longer holds. */
static void plan_if_needed(planner_state *ps, const rbf_scene *s, const rbf_camera *cam,
                           const rbf_tfn *tf, const rbf_render_params *want)
{
    int valid = 0;
    const char *why = NULL;
    if (ps->has_plan)
        TU_EXPECT(rbf_error_plan_still_valid(&ps->plan, s, cam, tf, 1, want, &valid, &why),
                  RBF_OK);
    assert_true(valid == (why == NULL) || !ps->has_plan);
    if (valid)
        return;
    TU_EXPECT(rbf_plan_target_error(s, cam, tf, 1, want, &ps->chosen, &ps->plan), RBF_OK);
    ps->has_plan = 1;
    ++ps->plans;
}

static double error_against_reference(const rbf_scene *s, const rbf_camera *cam,
                                      const rbf_tfn *tf, const rbf_render_params *chosen)
{
    rbf_framebuffer *img = tu_render(s, cam, tf, 1, chosen, NULL);
    rbf_render_params conv = rbf_render_params_default();
    conv.width = conv.height = SIDE;
    conv.dt = chosen->dt / 8.0f;
    conv.sigma = 6.0f;
    conv.alpha_ext = 1.0f;
    rbf_framebuffer *ref = tu_reference(s, cam, tf, 1, &conv);
    tu_diff d = tu_compare(img, ref);
    assert_true(d.mean_b > 0.02);
    rbf_framebuffer_release(img);
    rbf_framebuffer_release(ref);
    return d.max_abs;
}

/* FRAMES frames, frame f at jitter, scale growth^f and orbit f x degrees;
 * returns the number of plans and checks the last frame against the reference. */
static int run_trajectory(float target, double jitter, double growth, double degrees,
                          float *first_dt, float *last_dt)
{
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.2f, 6.0f);
    rbf_render_params want = rbf_render_params_default();
    want.width = want.height = SIDE;
    want.target_error = target;
    planner_state ps;
    memset(&ps, 0, sizeof ps);
    double err = 0.0;
    for (int f = 0; f < FRAMES; ++f) {
        const double scale = pow(growth, f);
        rbf_scene *s = frame_scene(f, jitter, scale);
        rbf_camera cam = orbit_camera(f * degrees, scale);
        plan_if_needed(&ps, s, &cam, &tf, &want);
        if (f == 0)
            *first_dt = ps.chosen.dt;
        if (f == FRAMES - 1) {
            *last_dt = ps.chosen.dt;
            err = error_against_reference(s, &cam, &tf, &ps.chosen);
        }
        rbf_scene_release(s);
    }
    print_message("target %g, jitter %g, growth %g, orbit %g deg/frame: %d plan(s) in %d "
                  "frames; dt %g then %g; last frame max abs %.3g (predicted %.3g)\n",
                  (double)target, jitter, growth, degrees, ps.plans, FRAMES,
                  (double)*first_dt, (double)*last_dt, err, ps.plan.predicted);
    assert_true(err <= target);
    return ps.plans;
}

static void reuse(float target)
{
    float dt0, dt1;
    /* centres wobble by 0.01 (4-12 % of a radius), the camera orbits 10 degrees a frame */
    assert_int_equal(run_trajectory(target, 0.01, 1.0, 10.0, &dt0, &dt1), 1);
    assert_true(dt0 == dt1);
}

static void replan(float target, double growth)
{
    float dt0, dt1;
    /* the scene (and the camera's distance with it) grows or shrinks by 20-25 % a frame */
    assert_int_equal(run_trajectory(target, 0.01, growth, 10.0, &dt0, &dt1), FRAMES);
    if (growth > 1.0) /* dt follows the radii */
        assert_true(dt1 > 1.5 * dt0);
    else
        assert_true(dt1 < dt0 / 1.5);
}

static void test_orbit_reuses_1e2(void **state) { (void)state; reuse(1e-2f); }
static void test_orbit_reuses_1e3(void **state) { (void)state; reuse(1e-3f); }
static void test_growth_replans_1e2(void **state) { (void)state; replan(1e-2f, 1.25); }
static void test_growth_replans_1e3(void **state) { (void)state; replan(1e-3f, 1.25); }
static void test_shrink_replans_1e2(void **state) { (void)state; replan(1e-2f, 0.8); }

/* Expects the check of (s, cam, tf, p) against plan to fail with a reason
 * containing `why`. */
static void expect_invalid(const rbf_error_plan *plan, const rbf_scene *s, const rbf_camera *cam,
                           const rbf_tfn *tf, const rbf_render_params *p, const char *why)
{
    int valid = 1;
    const char *reason = NULL;
    TU_EXPECT(rbf_error_plan_still_valid(plan, s, cam, tf, 1, p, &valid, &reason), RBF_OK);
    if (valid || !reason || !strstr(reason, why))
        fail_msg("expected invalid (%s), got valid %d (%s)", why, valid, reason ? reason : "");
}

static void test_each_rule(void **state)
{
    (void)state;
    rbf_tfn_point pts[4], pts2[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.2f, 6.0f), tf2 = tu_tfn_ramp(pts2, 1.2f, 6.5f);
    rbf_render_params want = rbf_render_params_default(), p;
    want.width = want.height = SIDE;
    want.target_error = 1e-2f;
    rbf_scene *s = frame_scene(0, 0.0, 1.0);
    rbf_camera cam = orbit_camera(0.0, 1.0);
    rbf_render_params chosen;
    rbf_error_plan plan;
    TU_EXPECT(rbf_plan_target_error(s, &cam, &tf, 1, &want, &chosen, &plan), RBF_OK);
    int valid = 0;
    TU_EXPECT(rbf_error_plan_still_valid(&plan, s, &cam, &tf, 1, &want, &valid, NULL), RBF_OK);
    assert_int_equal(valid, 1);
    p = want; p.width = SIDE + 1;
    expect_invalid(&plan, s, &cam, &tf, &p, "image size");
    expect_invalid(&plan, s, &cam, &tf2, &want, "transfer functions or parameters");
    p = want; p.kappa = 1.1f;
    expect_invalid(&plan, s, &cam, &tf, &p, "transfer functions or parameters");
    p = want; p.target_error = 1e-3f;
    expect_invalid(&plan, s, &cam, &tf, &p, "transfer functions or parameters");
    p = want; p.threads = 1; p.tile_size = 8; p.count_work = 1; /* same image */
    TU_EXPECT(rbf_error_plan_still_valid(&plan, s, &cam, &tf, 1, &p, &valid, NULL), RBF_OK);
    assert_int_equal(valid, 1);
    rbf_camera near = orbit_camera(0.0, 0.9); /* 10 % closer: past the 5 % */
    expect_invalid(&plan, s, &near, &tf, &want, "distance or zoom");
    rbf_camera zoom = cam;
    zoom.fovy_degrees = 36.0;
    expect_invalid(&plan, s, &zoom, &tf, &want, "distance or zoom");
    rbf_scene *big = frame_scene(0, 0.0, 1.1);
    expect_invalid(&plan, big, &cam, &tf, &want, "extent");
    rbf_scene_release(big);

    /* the same cloud with: one particle fewer; values 10 % up; one small
     * particle (half the smallest radius on screen) near the centre */
    const double offset[3] = {0, 0, 0};
    tu_cloud c = tu_cloud_random(N, 21, 1.0, offset, 0.08f, 0.25f, 0.3f, 1.0f, 1);
    --c.n;
    rbf_scene *fewer = tu_scene(&c);
    ++c.n;
    expect_invalid(&plan, fewer, &cam, &tf, &want, "number of particles");
    for (size_t i = 0; i < c.n; ++i)
        c.values[i] *= 1.1f;
    rbf_scene *brighter = tu_scene(&c);
    expect_invalid(&plan, brighter, &cam, &tf, &want, "values");
    for (size_t i = 0; i < c.n; ++i)
        c.values[i] /= 1.1f;
    size_t centre = 0;
    double best = INFINITY;
    for (size_t i = 0; i < c.n; ++i) {
        const double d = hypot(hypot(c.xyz[3 * i], c.xyz[3 * i + 1]), c.xyz[3 * i + 2]);
        if (d < best) {
            best = d;
            centre = i;
        }
    }
    c.radii[centre] = (float)(0.5 * plan.min_radius);
    rbf_scene *small = tu_scene(&c);
    expect_invalid(&plan, small, &cam, &tf, &want, "smaller than the planned smallest radius");
    rbf_scene_release(fewer);
    rbf_scene_release(brighter);
    rbf_scene_release(small);
    tu_cloud_free(&c);
    rbf_scene_release(s);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    rbf_scene *s = tu_one_particle();
    rbf_camera cam = rbf_camera_default();
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.0f, 1.0f);
    rbf_render_params p = rbf_render_params_default(), chosen;
    p.width = p.height = 8;
    p.target_error = 1e-2f;
    rbf_error_plan plan, blank;
    memset(&blank, 0, sizeof blank);
    TU_EXPECT(rbf_plan_target_error(s, &cam, &tf, 1, &p, &chosen, &plan), RBF_OK);
    int valid = 1;
    TU_EXPECT(rbf_error_plan_still_valid(NULL, s, &cam, &tf, 1, &p, &valid, NULL),
              RBF_ERR_NULL_ARGUMENT);
    TU_EXPECT(rbf_error_plan_still_valid(&plan, s, &cam, &tf, 1, &p, NULL, NULL),
              RBF_ERR_NULL_ARGUMENT);
    TU_EXPECT(rbf_error_plan_still_valid(&blank, s, &cam, &tf, 1, &p, &valid, NULL),
              RBF_ERR_BAD_PARAMETER);
    assert_int_equal(valid, 0);
    TU_EXPECT(rbf_error_plan_still_valid(&plan, s, NULL, &tf, 1, &p, &valid, NULL),
              RBF_ERR_NULL_ARGUMENT);
    TU_EXPECT(rbf_error_plan_still_valid(&plan, s, &cam, &tf, 2, &p, &valid, NULL),
              RBF_ERR_BAD_TRANSFER_FUNCTION);
    p.target_error = 0.0f; /* the params as planned for carry the target */
    TU_EXPECT(rbf_error_plan_still_valid(&plan, s, &cam, &tf, 1, &p, &valid, NULL),
              RBF_ERR_BAD_PARAMETER);
    rbf_scene_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_orbit_reuses_1e2),   cmocka_unit_test(test_orbit_reuses_1e3),
        cmocka_unit_test(test_growth_replans_1e2), cmocka_unit_test(test_growth_replans_1e3),
        cmocka_unit_test(test_shrink_replans_1e2),
        cmocka_unit_test(test_each_rule),          cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
