/* The packet renderer against the double-precision direct-method reference
 * (independent: grid search, double arithmetic, no BVH, no packets), and the
 * backend under test (RBFVOL_ISA) against the scalar backend. Bounds from the
 * core issue at alpha_ext = 1: RMSE <= 1e-5, per-pixel max abs <= 2e-3 (a
 * sample within float rounding of a support boundary may flip). */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#define RMSE_BOUND 1e-5
#define MAX_BOUND 2e-3

typedef struct scene_case {
    const char *name;
    size_t n;
    double extent;
    double offset[3];
    float rmin, rmax, vmin, vmax;
    uint32_t fields;
    rbf_projection projection;
    int size;
    float dt, sigma;
    float vmax_tf, amax_tf;
    float a0_tf; /* extinction at value 0: > 0 blends every sample, reached or not */
} scene_case;

static rbf_camera camera_for(const scene_case *c)
{
    rbf_camera cam = rbf_camera_default();
    cam.projection = c->projection;
    for (int a = 0; a < 3; ++a) {
        cam.look_at[a] = c->offset[a];
        cam.eye[a] = c->offset[a];
    }
    cam.eye[0] += 0.7 * c->extent;
    cam.eye[1] += 0.9 * c->extent;
    cam.eye[2] += 3.2 * c->extent;
    cam.fovy_degrees = 40.0;
    cam.height = 2.6 * c->extent;
    return cam;
}

/* A backend's image against the double reference and the scalar backend, at
 * the core bounds (and not empty, so the comparison means something); releases
 * the three images. */
static void assert_near_reference_and_scalar(const char *label, rbf_isa isa,
                                             rbf_framebuffer *fast, rbf_framebuffer *ref,
                                             rbf_framebuffer *scalar)
{
    const tu_diff dr = tu_compare(fast, ref), ds = tu_compare(fast, scalar);
    printf("  %-28s %-6s vs reference: rmse %.2e max %.2e (mean A-ish %.4f); vs scalar: rmse %.2e "
           "max %.2e\n",
           label, rbf_isa_name(isa), dr.rmse, dr.max_abs, dr.mean_b, ds.rmse, ds.max_abs);
    assert_true(dr.mean_b > 0.01);
    assert_true(dr.rmse <= RMSE_BOUND);
    assert_true(dr.max_abs <= MAX_BOUND);
    assert_true(ds.rmse <= RMSE_BOUND);
    assert_true(ds.max_abs <= MAX_BOUND);
    rbf_framebuffer_release(ref);
    rbf_framebuffer_release(fast);
    rbf_framebuffer_release(scalar);
}

static void check_case(const scene_case *c)
{
    const rbf_isa isa = tu_backend_or_skip();
    tu_cloud cloud = tu_cloud_random(c->n, 7 + c->n, c->extent, c->offset, c->rmin, c->rmax,
                                     c->vmin, c->vmax, c->fields);
    rbf_scene *s = tu_scene(&cloud);
    rbf_camera cam = camera_for(c);
    rbf_tfn_point pts[8][4];
    rbf_tfn tf[8];
    for (uint32_t m = 0; m < c->fields; ++m) {
        tf[m] = tu_tfn_ramp(pts[m], c->vmax_tf, c->amax_tf);
        pts[m][1].rgba[m % 3] = 0.2f; /* fields differ in colour */
        pts[m][0].rgba[3] = c->a0_tf;
    }
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = c->size;
    p.dt = c->dt;
    p.sigma = c->sigma;
    p.alpha_ext = 1.0f;
    p.isa = isa;
    rbf_framebuffer *ref = tu_reference(s, &cam, tf, (int)c->fields, &p);
    rbf_render_stats stats, uncounted;
    p.count_work = 1;
    rbf_framebuffer *fast = tu_render(s, &cam, tf, (int)c->fields, &p, &stats);
    /* counting is instrumentation only: the same image, the counts left 0 */
    p.count_work = 0;
    rbf_framebuffer *plain = tu_render(s, &cam, tf, (int)c->fields, &p, &uncounted);
    assert_memory_equal(rbf_framebuffer_pixels(fast), rbf_framebuffer_pixels(plain),
                        (size_t)p.width * (size_t)p.height * 4 * sizeof(float));
    assert_true(uncounted.evaluations == 0 && uncounted.kernel_slots == 0 &&
                uncounted.kernel_rows_reached == 0 && uncounted.particles_visited == 0);
    /* each reached row holds 1..lanes evaluations and is among the computed slots */
    int lanes, pw, ph;
    rbf_isa_packet_shape(isa, &lanes, &pw, &ph);
    assert_true(stats.kernel_rows_reached <= stats.evaluations);
    assert_true(stats.evaluations <= stats.kernel_rows_reached * (uint64_t)lanes);
    assert_true(stats.kernel_rows_reached * (uint64_t)lanes <= stats.kernel_slots);
    assert_true(uncounted.samples == stats.samples && uncounted.nodes_visited == stats.nodes_visited);
    rbf_framebuffer_release(plain);
    p.isa = RBF_ISA_SCALAR;
    rbf_framebuffer *scalar = tu_render(s, &cam, tf, (int)c->fields, &p, NULL);
    printf("  %-28s %-6s %llu evaluations\n", c->name, rbf_isa_name(isa),
           (unsigned long long)stats.evaluations);
    assert_true(stats.evaluations > 0);
    assert_near_reference_and_scalar(c->name, isa, fast, ref, scalar);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

/* The reference cases: each runs as its own CMocka test (state = the case). */
static const scene_case reference_cases[] = {
    {"300 varied radii, persp", 300, 1.0, {0, 0, 0}, 0.05f, 0.2f, 0.3f, 1.5f, 1,
     RBF_PERSPECTIVE, 48, 0.01f, 2.0f, 3.0f, 6.0f, 0.0f},
    /* sigma 3: with 10^4 small particles (r ~ 0.04) seen from 3.5 units away, sigma 2's
     * 13.5% jump at the cut makes the few float-rounding flips at support
     * boundaries (legitimate, see the file comment) alone exceed RMSE 1e-5. */
    {"10^4 varied radii, ortho", 10000, 1.0, {0, 0, 0}, 0.02f, 0.06f, 0.5f, 1.0f, 1,
     RBF_ORTHOGRAPHIC, 40, 0.01f, 3.0f, 3.0f, 4.0f, 0.0f},
    {"10^5 constant radius, persp", 100000, 1.0, {0, 0, 0}, 0.012f, 0.012f, 1.0f, 1.0f, 1,
     RBF_PERSPECTIVE, 40, 0.006f, 2.5f, 4.0f, 3.0f, 0.0f},
    {"2000 signed values, sigma 3", 2000, 1.0, {0, 0, 0}, 0.04f, 0.1f, -1.0f, 2.0f, 1,
     RBF_PERSPECTIVE, 40, 0.01f, 3.0f, 3.0f, 5.0f, 0.0f},
    {"3000 in 3 fields", 3000, 1.0, {0, 0, 0}, 0.04f, 0.1f, 0.5f, 1.5f, 3, RBF_PERSPECTIVE, 40,
     0.01f, 2.0f, 2.0f, 5.0f, 0.0f},
    /* unit radii at offsets of 1e6: positions are held relative to the centre */
    {"500 unit radii at 1e6", 500, 10.0, {1e6, -1e6, 1e6}, 1.0f, 1.0f, 0.5f, 1.0f, 1,
     RBF_PERSPECTIVE, 40, 0.1f, 2.0f, 2.0f, 0.6f, 0.0f},
    /* fog: A(0) > 0, so the samples no particle reached are blended too */
    {"300 in fog, A(0) > 0", 300, 1.0, {0, 0, 0}, 0.02f, 0.1f, 0.3f, 1.5f, 1, RBF_PERSPECTIVE,
     48, 0.01f, 2.0f, 3.0f, 6.0f, 0.4f},
    {"3000 in 3 fields, fog", 3000, 1.0, {0, 0, 0}, 0.02f, 0.06f, 0.5f, 1.5f, 3, RBF_PERSPECTIVE,
     40, 0.01f, 2.0f, 2.0f, 5.0f, 0.2f},
};

static void against_reference(void **state)
{
    check_case(*state);
}

/* The camera of a unit-extent case at the origin. */
static rbf_camera unit_camera(void)
{
    const scene_case c = {"", 0, 1.0, {0, 0, 0}, 0, 0, 0, 0, 1, RBF_PERSPECTIVE, 0, 0, 0, 0, 0, 0};
    return camera_for(&c);
}

/* Maps of many points (the built-in colour maps have 33: classified through
 * tables, not compares) in four fields, most samples holding few of them:
 * every backend against the reference and the scalar backend; with A(0) = 0,
 * and with a fourth field of A(0) > 0 that blends every sample. */
static void many_point_maps(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    tu_cloud cloud = tu_cloud_random(3000, 11, 1.0, NULL, 0.02f, 0.08f, 0.5f, 1.5f, 4);
    rbf_scene *s = tu_scene(&cloud);
    const rbf_camera cam = unit_camera();
    static const int points[4] = {33, 31, 12, 33};
    for (int fog = 0; fog < 2; ++fog) {
        rbf_tfn_point pts[4][33];
        rbf_tfn tf[4];
        for (int m = 0; m < 4; ++m) {
            const int n = points[m];
            for (int i = 0; i < n; ++i) {
                const float u = (float)i / (float)(n - 1);
                pts[m][i].x = 2.0f * u;
                pts[m][i].rgba[0] = u;
                pts[m][i].rgba[1] = (float)((i * 7 + m) % 5) / 4.0f; /* a kink at every point */
                pts[m][i].rgba[2] = 1.0f - u;
                pts[m][i].rgba[3] = 5.0f * u * u + (m == 3 && fog ? 0.3f : 0.0f);
            }
            tf[m] = (rbf_tfn){pts[m], n};
        }
        rbf_render_params p = rbf_render_params_default();
        p.width = p.height = 40;
        p.dt = 0.01f;
        p.alpha_ext = 1.0f;
        p.isa = isa;
        rbf_framebuffer *ref = tu_reference(s, &cam, tf, 4, &p);
        rbf_framebuffer *fast = tu_render(s, &cam, tf, 4, &p, NULL);
        p.isa = RBF_ISA_SCALAR;
        rbf_framebuffer *scalar = tu_render(s, &cam, tf, 4, &p, NULL);
        assert_near_reference_and_scalar(fog ? "many-point maps, fog" : "many-point maps", isa,
                                         fast, ref, scalar);
    }
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

/* The same cloud at the origin and at 2^20 renders the same image (floats
 * near 2^20 are spaced 1/8 apart, so the cloud is built on that grid and both
 * copies hold exactly the same relative positions). */
static void offset_invariance(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    tu_cloud a = tu_cloud_random(400, 3, 8.0, NULL, 1.0f, 1.0f, 1.0f, 1.0f, 1);
    tu_cloud b = tu_cloud_random(400, 3, 8.0, NULL, 1.0f, 1.0f, 1.0f, 1.0f, 1);
    for (size_t i = 0; i < 3 * a.n; ++i) {
        a.xyz[i] = roundf(a.xyz[i] * 8.0f) / 8.0f;
        b.xyz[i] = a.xyz[i] + 1048576.0f; /* exactly representable */
    }
    rbf_scene *sa = tu_scene(&a), *sb = tu_scene(&b);
    rbf_camera ca = rbf_camera_default(), cb;
    ca.eye[0] = 3, ca.eye[1] = 4, ca.eye[2] = 30;
    cb = ca;
    for (int k = 0; k < 3; ++k)
        cb.eye[k] += 1048576.0, cb.look_at[k] += 1048576.0;
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 2.0f, 0.8f);
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 40;
    p.dt = 0.1f;
    p.alpha_ext = 1.0f;
    p.isa = isa;
    rbf_framebuffer *fa = tu_render(sa, &ca, &tf, 1, &p, NULL), *fb = tu_render(sb, &cb, &tf, 1, &p, NULL);
    tu_diff d = tu_compare(fa, fb);
    printf("  origin vs 2^20 offset: rmse %.2e max %.2e mean %.4f\n", d.rmse, d.max_abs, d.mean_a);
    assert_true(d.mean_a > 0.01);
    assert_true(d.rmse <= RMSE_BOUND && d.max_abs <= MAX_BOUND);
    rbf_framebuffer_release(fa);
    rbf_framebuffer_release(fb);
    rbf_scene_release(sa);
    rbf_scene_release(sb);
    tu_cloud_free(&a);
    tu_cloud_free(&b);
}

/* sigma and kappa are render parameters: no rebuild, and the new image is
 * right (a stale sigma in the node growth would miss contributions). */
static void sigma_kappa_without_rebuild(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    tu_cloud cloud = tu_cloud_random(1500, 11, 1.0, NULL, 0.03f, 0.09f, 0.5f, 1.0f, 1);
    rbf_scene *s = tu_scene(&cloud);
    rbf_scene_info info;
    TU_EXPECT(rbf_scene_get_info(s, &info), RBF_OK);
    assert_int_equal(info.builds, 1);
    rbf_camera cam = unit_camera();
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 3.0f, 5.0f);
    /* (sigma 1 cuts at 61% of the peak: one legitimate float flip at a support
     * boundary would alone break the max bound; 1.5 cuts at 32%) */
    const float sigmas[3] = {2.0f, 3.5f, 1.5f}, kappas[3] = {1.0f, 0.5f, 2.5f};
    for (int k = 0; k < 3; ++k) {
        rbf_render_params p = rbf_render_params_default();
        p.width = p.height = 36;
        p.dt = 0.01f;
        p.alpha_ext = 1.0f;
        p.sigma = sigmas[k];
        p.kappa = kappas[k];
        p.isa = isa;
        rbf_framebuffer *ref = tu_reference(s, &cam, &tf, 1, &p), *fast = tu_render(s, &cam, &tf, 1, &p, NULL);
        tu_diff d = tu_compare(fast, ref);
        printf("  sigma %.1f kappa %.1f: rmse %.2e max %.2e\n", sigmas[k], kappas[k], d.rmse, d.max_abs);
        assert_true(d.mean_b > 0.01);
        assert_true(d.rmse <= RMSE_BOUND && d.max_abs <= MAX_BOUND);
        rbf_framebuffer_release(ref);
        rbf_framebuffer_release(fast);
    }
    TU_EXPECT(rbf_scene_get_info(s, &info), RBF_OK);
    assert_int_equal(info.builds, 1);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

/* A random unit-extent cloud of n particles seen by unit_camera, with a
 * ramp transfer function and the backend under test: the set-up of the tests
 * that compare renders of one scene with each other. Not to be copied (tf
 * points into pts). */
typedef struct unit_fixture {
    tu_cloud cloud;
    rbf_scene *s;
    rbf_camera cam;
    rbf_tfn_point pts[4];
    rbf_tfn tf;
    rbf_render_params p;
} unit_fixture;

static void unit_fixture_init(unit_fixture *u, size_t n, uint64_t seed, int width, int height)
{
    const rbf_isa isa = tu_backend_or_skip();
    u->cloud = tu_cloud_random(n, seed, 1.0, NULL, 0.02f, 0.08f, 0.5f, 1.0f, 1);
    u->s = tu_scene(&u->cloud);
    u->cam = unit_camera();
    u->tf = tu_tfn_ramp(u->pts, 3.0f, 4.0f);
    u->p = rbf_render_params_default();
    u->p.width = width;
    u->p.height = height;
    u->p.dt = 0.01f;
    u->p.isa = isa;
}

static void unit_fixture_free(unit_fixture *u)
{
    rbf_scene_release(u->s);
    tu_cloud_free(&u->cloud);
}

static void threads_and_tiles(void **state)
{
    (void)state;
    unit_fixture u;
    unit_fixture_init(&u, 5000, 5, 70, 50);
    u.p.threads = 1;
    u.p.tile_size = 16;
    rbf_framebuffer *one = tu_render(u.s, &u.cam, &u.tf, 1, &u.p, NULL);
    const size_t bytes = (size_t)u.p.width * u.p.height * 4 * sizeof(float);
    for (int t = 2; t <= 5; t += 3) {
        u.p.threads = t;
        rbf_framebuffer *many = tu_render(u.s, &u.cam, &u.tf, 1, &u.p, NULL);
        assert_memory_equal(rbf_framebuffer_pixels(one), rbf_framebuffer_pixels(many), bytes);
        rbf_framebuffer_release(many);
    }
    const int tiles[3] = {1, 13, 64};
    for (int k = 0; k < 3; ++k) {
        u.p.threads = 2;
        u.p.tile_size = tiles[k];
        rbf_framebuffer *other = tu_render(u.s, &u.cam, &u.tf, 1, &u.p, NULL);
        tu_diff d = tu_compare(one, other);
        printf("  tile %d vs 16: max %.2e\n", tiles[k], d.max_abs);
        assert_true(d.max_abs <= 1e-6);
        rbf_framebuffer_release(other);
    }
    rbf_framebuffer_release(one);
    unit_fixture_free(&u);
}

/* Every exp mode against the reference: accurate within the core bounds;
 * fast (1.02e-4 relative per term) within 20x of them. */
static void exp_modes(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    tu_cloud cloud = tu_cloud_random(3000, 17, 1.0, NULL, 0.03f, 0.12f, 0.5f, 1.5f, 1);
    rbf_scene *s = tu_scene(&cloud);
    rbf_camera cam = unit_camera();
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 3.0f, 5.0f);
    const float dts[2] = {0.004f, 0.03f}; /* many rows per particle, and few */
    for (int di = 0; di < 2; ++di) {
        rbf_render_params p = rbf_render_params_default();
        p.width = p.height = 40;
        p.dt = dts[di];
        p.alpha_ext = 1.0f;
        p.isa = isa;
        rbf_framebuffer *ref = tu_reference(s, &cam, &tf, 1, &p);
        for (int m = RBF_EXP_ACCURATE; m <= RBF_EXP_FAST; ++m) {
            p.exp_mode = (rbf_exp_mode)m;
            rbf_framebuffer *fb = tu_render(s, &cam, &tf, 1, &p, NULL);
            tu_diff d = tu_compare(fb, ref);
            const double scale = m == RBF_EXP_FAST ? 20.0 : 1.0;
            printf("  dt %.3f %-10s rmse %.2e max %.2e\n", dts[di], rbf_exp_mode_name(p.exp_mode),
                   d.rmse, d.max_abs);
            assert_true(d.mean_b > 0.01);
            assert_true(d.rmse <= RMSE_BOUND * scale && d.max_abs <= MAX_BOUND * scale);
            rbf_framebuffer_release(fb);
        }
        rbf_framebuffer_release(ref);
    }
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

/* Numerical stability at the extremes, each against the reference: a huge
 * truncation (sigma 20: terms below 2^-125 are dropped, the reference keeps
 * them), radii spanning four orders of magnitude, values of 1e-20 (transfer
 * function scaled alike), and the camera inside the cloud. */
static void extremes(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    for (int c = 0; c < 4; ++c) {
        const float rmin = c == 1 ? 1e-4f : 0.04f, rmax = c == 1 ? 0.5f : 0.1f;
        const float vscale = c == 2 ? 1e-20f : 1.0f;
        tu_cloud cloud = tu_cloud_random(c == 0 ? 200 : 1500, 31 + c, 1.0, NULL, rmin, rmax,
                                         0.5f * vscale, 1.5f * vscale, 1);
        rbf_scene *s = tu_scene(&cloud);
        rbf_camera cam = rbf_camera_default();
        cam.eye[0] = 0.3, cam.eye[1] = 0.2, cam.eye[2] = c == 3 ? 0.1 : 3.5;
        if (c == 3)
            cam.look_at[2] = -1.0, cam.fovy_degrees = 90.0;
        rbf_tfn_point pts[4];
        rbf_tfn tf = tu_tfn_ramp(pts, (c == 0 ? 12.0f : 3.0f) * vscale, 5.0f);
        rbf_render_params p = rbf_render_params_default();
        /* camera inside: a sample within float rounding of a support edge may
         * flip (7e-4 here): on 32 x 32 one flip alone is RMSE 1.7e-5 */
        p.width = p.height = c == 3 ? 64 : 32;
        p.dt = c == 1 ? 0.004f : 0.01f;
        p.sigma = c == 0 ? 20.0f : 2.5f;
        p.alpha_ext = 1.0f;
        p.isa = isa;
        rbf_framebuffer *ref = tu_reference(s, &cam, &tf, 1, &p), *fb = tu_render(s, &cam, &tf, 1, &p, NULL);
        tu_diff d = tu_compare(fb, ref);
        const float *px = rbf_framebuffer_pixels(fb);
        for (int i = 0; i < p.width * p.height * 4; ++i)
            assert_true(isfinite(px[i]) && px[i] >= 0.0f && px[i] <= 1.0f + 1e-6f);
        static const char *const names[4] = {"sigma 20", "radii 1e-4..0.5", "values 1e-20",
                                             "camera inside"};
        printf("  %-16s rmse %.2e max %.2e mean %.4f\n", names[c], d.rmse, d.max_abs, d.mean_b);
        assert_true(d.mean_b > 0.005);
        assert_true(d.rmse <= RMSE_BOUND && d.max_abs <= MAX_BOUND);
        rbf_framebuffer_release(ref);
        rbf_framebuffer_release(fb);
        rbf_scene_release(s);
        tu_cloud_free(&cloud);
    }
}

/* Two threads rendering one committed scene at once get the image a single
 * render gets: rbf_render keeps its state per call. */
typedef struct concurrent_job {
    const rbf_scene *scene;
    const rbf_camera *cam;
    const rbf_tfn *tf;
    rbf_render_params p;
    rbf_framebuffer *fb;
    rbf_status st;
} concurrent_job;

static void *concurrent_render(void *arg)
{
    concurrent_job *j = arg;
    j->st = rbf_render(j->scene, j->cam, j->tf, 1, &j->p, j->fb, NULL);
    return NULL;
}

static void concurrent_renders(void **state)
{
    (void)state;
    unit_fixture u;
    unit_fixture_init(&u, 4000, 41, 48, 48);
    u.p.threads = 2;
    rbf_framebuffer *single = tu_render(u.s, &u.cam, &u.tf, 1, &u.p, NULL);
    concurrent_job jobs[2];
    pthread_t threads[2];
    for (int i = 0; i < 2; ++i) {
        jobs[i] = (concurrent_job){u.s, &u.cam, &u.tf, u.p, NULL, RBF_ERR_THREAD};
        TU_EXPECT(rbf_framebuffer_create(u.p.width, u.p.height, &jobs[i].fb), RBF_OK);
        assert_int_equal(pthread_create(&threads[i], NULL, concurrent_render, &jobs[i]), 0);
    }
    const size_t bytes = (size_t)u.p.width * u.p.height * 4 * sizeof(float);
    for (int i = 0; i < 2; ++i) {
        pthread_join(threads[i], NULL);
        assert_int_equal(jobs[i].st, RBF_OK);
        assert_memory_equal(rbf_framebuffer_pixels(single), rbf_framebuffer_pixels(jobs[i].fb), bytes);
        rbf_framebuffer_release(jobs[i].fb);
    }
    rbf_framebuffer_release(single);
    unit_fixture_free(&u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_prestate(against_reference, (void *)&reference_cases[0]),
        cmocka_unit_test_prestate(against_reference, (void *)&reference_cases[1]),
        cmocka_unit_test_prestate(against_reference, (void *)&reference_cases[2]),
        cmocka_unit_test_prestate(against_reference, (void *)&reference_cases[3]),
        cmocka_unit_test_prestate(against_reference, (void *)&reference_cases[4]),
        cmocka_unit_test_prestate(against_reference, (void *)&reference_cases[5]),
        cmocka_unit_test_prestate(against_reference, (void *)&reference_cases[6]),
        cmocka_unit_test_prestate(against_reference, (void *)&reference_cases[7]),
        cmocka_unit_test(many_point_maps),
        cmocka_unit_test(offset_invariance),
        cmocka_unit_test(sigma_kappa_without_rebuild),
        cmocka_unit_test(threads_and_tiles),
        cmocka_unit_test(exp_modes),
        cmocka_unit_test(extremes),
        cmocka_unit_test(concurrent_renders),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
