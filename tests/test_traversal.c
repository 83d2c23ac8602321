/* Traversal against brute force (double precision, every particle, every
 * lane), pass by pass: the particles a packet adds are exactly those whose
 * sigma-support holds a sample of some active lane's window (up to a 1e-5
 * relative band at the support boundary where float rounding may decide),
 * each added once; and no entered node's grown box misses every lane. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render/render_internal.h"
#include "scene/scene.h"
#include "test_util.h"

#define BAND 1e-5

typedef struct observer {
    const rbf_scene *scene;
    float sigma, dt;
    /* current pass */
    int in_pass, kw, K, lanes;
    rbf_ray rays[64];
    int active[64];
    unsigned char *added;   /* per particle, times added this pass */
    unsigned char *entered; /* per node, times entered this pass */
    /* totals */
    long passes, checked_in, checked_out, particles, nodes;
    /* brute-force kernel counts of the added particles, with the support
     * shrunk (lo) and grown (hi) by the rounding band */
    long evals_lo, evals_hi, rows_lo, rows_hi;
} observer;

/* Lane l's sample range in this pass; 0 if the lane is not active. */
static int lane_range(const observer *o, int l, double *lo, double *hi)
{
    if (!o->active[l])
        return 0;
    *lo = fmax(o->kw, o->rays[l].klo);
    *hi = fmin(o->kw + o->K, o->rays[l].khi);
    return *lo < *hi;
}

/* The samples [k0, k1] of lane l inside particle i's support scaled by
 * (1 + slack) in this pass (none: k0 > k1). */
static void lane_samples(const observer *o, int l, size_t i, double slack, double *k0, double *k1)
{
    const rbf_particles *p = &o->scene->p;
    const double r = p->radius ? p->radius[i] : p->radius_const;
    const double R2 = (double)o->sigma * o->sigma * r * r * (1.0 + slack);
    double lo, hi;
    *k0 = 1, *k1 = 0;
    if (!lane_range(o, l, &lo, &hi))
        return;
    const rbf_ray *ray = &o->rays[l];
    const double v[3] = {p->x[i] - (double)ray->o[0], p->y[i] - (double)ray->o[1],
                         p->z[i] - (double)ray->o[2]};
    const double d[3] = {ray->d[0], ray->d[1], ray->d[2]};
    const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const double tc = (v[0] * d[0] + v[1] * d[1] + v[2] * d[2]) / dd;
    const double h2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2] - tc * tc * dd;
    if (h2 > R2)
        return;
    const double half = sqrt((R2 - h2) / dd);
    *k0 = fmax(ceil((tc - half) / o->dt - 0.5), lo);
    *k1 = fmin(floor((tc + half) / o->dt - 0.5), hi - 1);
}

/* Adds particle i's lane-samples inside its support scaled by (1 + slack) to
 * *evals, and the (packet, sample row) pairs where some lane of the packet
 * has one to *rows: what the kernel's evaluation and reached-row counters
 * must find. The trace's lanes are the group's packets one after another. */
static void count_inside(const observer *o, size_t i, double slack, long *evals, long *rows)
{
    enum { PACKETS = 4 };
    const int L = o->lanes / PACKETS;
    assert_true(o->K <= 1024);
    for (int q = 0; q < PACKETS; ++q) {
        unsigned char hit[1024] = {0};
        for (int l = q * L; l < (q + 1) * L; ++l) {
            double k0, k1;
            lane_samples(o, l, i, slack, &k0, &k1);
            for (double k = k0; k <= k1; ++k) {
                ++*evals;
                hit[(int)k - o->kw] = 1;
            }
        }
        for (int k = 0; k < o->K; ++k)
            *rows += hit[k];
    }
}

/* Does particle i's support, scaled by (1 + slack), hold a sample of some lane? */
static int overlaps(const observer *o, size_t i, double slack)
{
    for (int l = 0; l < o->lanes; ++l) {
        double k0, k1;
        lane_samples(o, l, i, slack, &k0, &k1);
        if (k0 <= k1)
            return 1;
    }
    return 0;
}

/* Does node n's grown box, expanded by `slack` of its size, meet some lane's window? */
static int node_meets(const observer *o, const rbf_bvh_node *n, double slack)
{
    const double g = (double)o->sigma * n->max_radius;
    for (int l = 0; l < o->lanes; ++l) {
        double lo, hi;
        if (!lane_range(o, l, &lo, &hi))
            continue;
        double bl[3], bh[3], tn = (lo + 0.5) * o->dt, tf = (hi - 0.5) * o->dt;
        for (int a = 0; a < 3; ++a) {
            double e = slack * (n->hi[a] - n->lo[a] + 2 * g) + 1e-6;
            bl[a] = n->lo[a] - g - e;
            bh[a] = n->hi[a] + g + e;
        }
        const rbf_ray *ray = &o->rays[l];
        int miss = 0;
        for (int a = 0; a < 3 && !miss; ++a) {
            if (ray->d[a] == 0.0f) {
                miss = ray->o[a] < bl[a] || ray->o[a] > bh[a];
                continue;
            }
            double t0 = (bl[a] - ray->o[a]) / ray->d[a], t1 = (bh[a] - ray->o[a]) / ray->d[a];
            tn = fmax(tn, fmin(t0, t1));
            tf = fmin(tf, fmax(t0, t1));
            miss = tn > tf;
        }
        if (!miss)
            return 1;
    }
    return 0;
}

static void finish_pass(observer *o)
{
    if (!o->in_pass)
        return;
    const rbf_particles *p = &o->scene->p;
    for (size_t i = 0; i < p->n; ++i) {
        if (o->added[i] > 1)
            fail_msg("particle %zu added %d times in one pass", i, o->added[i]);
        if (o->added[i]) {
            if (!overlaps(o, i, BAND))
                fail_msg("particle %zu was added but its support misses every lane's window", i);
            o->checked_out++;
            count_inside(o, i, -BAND, &o->evals_lo, &o->rows_lo);
            count_inside(o, i, BAND, &o->evals_hi, &o->rows_hi);
        } else if (overlaps(o, i, -BAND)) {
            fail_msg("particle %zu overlaps a lane's window (kw %d) but was not added", i, o->kw);
        } else {
            o->checked_in++;
        }
    }
    for (size_t n = 0; n < o->scene->bvh.num_nodes; ++n) {
        if (o->entered[n] > 1)
            fail_msg("node %zu entered %d times in one pass", n, o->entered[n]);
        if (o->entered[n] && !node_meets(o, &o->scene->bvh.nodes[n], BAND))
            fail_msg("node %zu was entered but its grown box misses every lane", n);
    }
    memset(o->added, 0, p->n);
    memset(o->entered, 0, o->scene->bvh.num_nodes);
    o->in_pass = 0;
}

static void on_pass(void *user, int kw, int K, int lanes, const rbf_ray *rays, const int *active)
{
    observer *o = user;
    finish_pass(o);
    o->in_pass = 1;
    o->kw = kw;
    o->K = K;
    o->lanes = lanes;
    memcpy(o->rays, rays, (size_t)lanes * sizeof *rays);
    memcpy(o->active, active, (size_t)lanes * sizeof *active);
    o->passes++;
}

static void on_node(void *user, uint32_t node)
{
    observer *o = user;
    o->entered[node]++;
    o->nodes++;
}

static void on_particle(void *user, uint32_t particle)
{
    observer *o = user;
    o->added[particle]++;
    o->particles++;
}

static void run(size_t n, float rmin, float rmax, float sigma, int K, rbf_projection proj, int leaf)
{
    const rbf_isa isa = tu_backend_or_skip();
    tu_cloud cloud = tu_cloud_random(n, 99 + n, 1.0, NULL, rmin, rmax, 1.0f, 1.0f, 1);
    rbf_scene *s = NULL;
    TU_EXPECT(rbf_scene_create(&s), RBF_OK);
    TU_EXPECT(rbf_scene_set_positions(s, cloud.xyz, n), RBF_OK);
    TU_EXPECT(rbf_scene_set_radii(s, cloud.radii, n), RBF_OK);
    TU_EXPECT(rbf_scene_set_bvh_options(s, RBF_BVH_MEDIUM, leaf), RBF_OK);
    TU_EXPECT(rbf_scene_commit(s), RBF_OK);
    rbf_camera cam = rbf_camera_default();
    cam.projection = proj;
    cam.eye[0] = 0.4, cam.eye[1] = -0.6, cam.eye[2] = 3.0;
    cam.fovy_degrees = 35.0;
    cam.height = 2.4;
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 2.0f, 0.5f); /* thin: alpha_ext = 1 anyway */
    rbf_render_params p = rbf_render_params_default();
    p.width = 20;
    p.height = 18;
    p.dt = 0.02f;
    p.sigma = sigma;
    p.alpha_ext = 1.0f;
    p.buffer_len = K;
    p.isa = isa;
    observer o;
    memset(&o, 0, sizeof o);
    o.scene = s;
    o.sigma = sigma;
    o.dt = p.dt;
    o.added = calloc(n, 1);
    o.entered = calloc(s->bvh.num_nodes, 1);
    rbf_trace tr = {&o, on_pass, on_node, on_particle};
    rbf_framebuffer *fb = NULL;
    TU_EXPECT(rbf_framebuffer_create(p.width, p.height, &fb), RBF_OK);
    rbf_render_stats st;
    TU_EXPECT(rbf_render_traced(s, &cam, &tf, 1, &p, fb, &st, &tr), RBF_OK);
    finish_pass(&o);
    printf("  %s n=%zu sigma=%.1f K=%d leaf=%d: %ld passes, %ld particle adds, %ld nodes; "
           "%ld adds and %ld non-adds checked\n",
           rbf_isa_name(isa), n, sigma, K, leaf, o.passes, o.particles, o.nodes, o.checked_out,
           o.checked_in);
    assert_true(o.passes > 0 && o.particles > 0);
    assert_int_equal((long)st.particles_visited, o.particles);
    assert_int_equal((long)st.nodes_visited, o.nodes);
    /* the kernel's counters against the brute-force counts (traced runs count) */
    printf("    evaluations %llu in [%ld, %ld]; reached rows %llu in [%ld, %ld]\n",
           (unsigned long long)st.evaluations, o.evals_lo, o.evals_hi,
           (unsigned long long)st.kernel_rows_reached, o.rows_lo, o.rows_hi);
    assert_true(o.evals_lo > 0);
    assert_true((long)st.evaluations >= o.evals_lo && (long)st.evaluations <= o.evals_hi);
    assert_true((long)st.kernel_rows_reached >= o.rows_lo &&
                (long)st.kernel_rows_reached <= o.rows_hi);
    free(o.added);
    free(o.entered);
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

static void varied_radii_perspective(void **state)
{
    (void)state;
    run(3000, 0.01f, 0.12f, 2.0f, 32, RBF_PERSPECTIVE, 8);
}

static void short_windows_orthographic(void **state)
{
    (void)state;
    run(2000, 0.02f, 0.08f, 3.0f, 5, RBF_ORTHOGRAPHIC, 4);
}

static void big_leaves_wide_radii(void **state)
{
    (void)state;
    run(1500, 0.001f, 0.3f, 1.5f, 64, RBF_PERSPECTIVE, 32);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(varied_radii_perspective),
        cmocka_unit_test(short_windows_orthographic),
        cmocka_unit_test(big_leaves_wide_radii),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
