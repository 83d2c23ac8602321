/* The k-d tree of bricks against brute force: the built bricks tile the
 * bounds without overlap and balance the weight; locate is half-open;
 * from_boxes takes a built tree's boxes back and refuses overlapping,
 * gapped and pinwheel layouts saying why; the visibility order agrees, for
 * random rays of perspective (eye outside, inside, on a split plane) and
 * orthographic cameras, with the order in which each ray enters the bricks;
 * the over operator against its formula. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

static const rbf_box unit = {{-1.0, -1.5, -0.5}, {2.0, 1.5, 0.5}};

static double *random_points(size_t n, uint64_t seed, const rbf_box *b)
{
    double *x = malloc(3 * n * sizeof *x);
    for (size_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a)
            x[3 * i + a] = b->lo[a] + (b->hi[a] - b->lo[a]) * tu_rand(&seed);
    return x;
}

static double volume(const rbf_box *b)
{
    return (b->hi[0] - b->lo[0]) * (b->hi[1] - b->lo[1]) * (b->hi[2] - b->lo[2]);
}

static int holds(const rbf_box *b, const double x[3])
{
    for (int a = 0; a < 3; ++a)
        if (!(x[a] >= b->lo[a] && x[a] < b->hi[a]))
            return 0;
    return 1;
}

/* Bricks tile the bounds, locate finds the (half-open) brick of every
 * point, and the counts (or weights) are balanced. */
static void build_tiles_and_balances(void **state)
{
    (void)state;
    const size_t n = 2000;
    double *x = random_points(n, 3, &unit), *w = malloc(n * sizeof *w);
    for (size_t i = 0; i < n; ++i) /* clustered weights: heavy where x < 0 */
        w[i] = x[3 * i] < 0.0 ? 8.0 : 1.0;
    double total_w = 0.0;
    for (size_t i = 0; i < n; ++i)
        total_w += w[i];
    for (int weighted = 0; weighted < 2; ++weighted)
        for (int B = 1; B <= 9; ++B) {
            rbf_kdtree *t = NULL;
            TU_EXPECT(rbf_kdtree_build(x, weighted ? w : NULL, n, B, &unit, &t), RBF_OK);
            assert_int_equal(rbf_kdtree_num_bricks(t), B);
            rbf_box *bx = malloc((size_t)B * sizeof *bx);
            double vol = 0.0;
            for (int b = 0; b < B; ++b) {
                TU_EXPECT(rbf_kdtree_brick(t, b, &bx[b]), RBF_OK);
                vol += volume(&bx[b]);
                assert_int_equal(rbf_kdtree_locate(t, bx[b].lo), b); /* lo <= x: its own */
                for (int c = 0; c < b; ++c) {
                    int inside = 1;
                    for (int a = 0; a < 3; ++a)
                        inside &= bx[b].lo[a] < bx[c].hi[a] && bx[c].lo[a] < bx[b].hi[a];
                    assert_false(inside);
                }
            }
            assert_true(fabs(vol - volume(&unit)) <= 1e-12 * volume(&unit));
            double *load = calloc((size_t)B, sizeof *load), wmax = weighted ? 8.0 : 1.0;
            for (size_t i = 0; i < n; ++i) {
                const int b = rbf_kdtree_locate(t, x + 3 * i);
                assert_true(b >= 0 && b < B);
                assert_true(holds(&bx[b], x + 3 * i));
                load[b] += weighted ? w[i] : 1.0;
            }
            const double share = (weighted ? total_w : (double)n) / B;
            for (int b = 0; b < B; ++b) /* each cut is off by at most one particle per level */
                assert_true(fabs(load[b] - share) <= 4.0 * wmax);
            free(load);
            free(bx);
            rbf_kdtree_release(t);
        }
    free(x);
    free(w);
}

static void build_refusals(void **state)
{
    (void)state;
    double x[6] = {0, 0, 0, 0.5, 0.5, NAN};
    rbf_kdtree *t = NULL;
    TU_EXPECT(rbf_kdtree_build(x, NULL, 1, 0, &unit, &t), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "num_bricks"));
    TU_EXPECT(rbf_kdtree_build(x, NULL, 1, 2, NULL, &t), RBF_ERR_NULL_ARGUMENT);
    TU_EXPECT(rbf_kdtree_build(NULL, NULL, 1, 2, &unit, &t), RBF_ERR_NULL_ARGUMENT);
    TU_EXPECT(rbf_kdtree_build(x, NULL, 2, 2, &unit, &t), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "xyz[5]"));
    const double w = -1.0;
    TU_EXPECT(rbf_kdtree_build(x, &w, 1, 2, &unit, &t), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "weights[0]"));
    rbf_box flat = unit;
    flat.hi[2] = flat.lo[2];
    TU_EXPECT(rbf_kdtree_build(x, NULL, 1, 2, &flat, &t), RBF_ERR_BAD_PARAMETER);
    assert_null(t);
    /* no particles: cut by volume; all bricks exist */
    TU_EXPECT(rbf_kdtree_build(NULL, NULL, 0, 7, &unit, &t), RBF_OK);
    assert_int_equal(rbf_kdtree_num_bricks(t), 7);
    rbf_box b;
    TU_EXPECT(rbf_kdtree_brick(t, 7, &b), RBF_ERR_BAD_PARAMETER);
    rbf_kdtree_release(t);
    rbf_kdtree_release(NULL);
}

static void from_boxes_round_trip(void **state)
{
    (void)state;
    const size_t n = 500;
    double *x = random_points(n, 5, &unit);
    for (int B = 1; B <= 8; ++B) {
        rbf_kdtree *t = NULL, *u = NULL;
        TU_EXPECT(rbf_kdtree_build(x, NULL, n, B, &unit, &t), RBF_OK);
        rbf_box bx[8];
        for (int b = 0; b < B; ++b)
            TU_EXPECT(rbf_kdtree_brick(t, b, &bx[b]), RBF_OK);
        TU_EXPECT(rbf_kdtree_from_boxes(bx, B, &u), RBF_OK);
        for (size_t i = 0; i < n; ++i)
            assert_int_equal(rbf_kdtree_locate(u, x + 3 * i), rbf_kdtree_locate(t, x + 3 * i));
        rbf_kdtree_release(t);
        rbf_kdtree_release(u);
    }
    free(x);
}

static rbf_box box2(double x0, double x1, double y0, double y1)
{
    rbf_box b = {{x0, y0, 0.0}, {x1, y1, 1.0}};
    return b;
}

static void from_boxes_refusals(void **state)
{
    (void)state;
    rbf_kdtree *t = NULL;
    const rbf_box overlap[2] = {box2(0, 2, 0, 1), box2(1, 3, 0, 1)};
    TU_EXPECT(rbf_kdtree_from_boxes(overlap, 2, &t), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "overlap"));
    const rbf_box gap[3] = {box2(0, 1, 0, 1), box2(1, 2, 0, 1), box2(0, 1, 1, 2)};
    TU_EXPECT(rbf_kdtree_from_boxes(gap, 3, &t), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "gap"));
    /* a pinwheel tiles the square, but no straight cut separates it */
    const rbf_box pinwheel[5] = {box2(0, 2, 0, 1), box2(2, 3, 0, 2), box2(1, 3, 2, 3),
                                 box2(0, 1, 1, 3), box2(1, 2, 1, 2)};
    TU_EXPECT(rbf_kdtree_from_boxes(pinwheel, 5, &t), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "not a k-d partition"));
    const rbf_box bad[1] = {box2(0, 0, 0, 1)};
    TU_EXPECT(rbf_kdtree_from_boxes(bad, 1, &t), RBF_ERR_BAD_PARAMETER);
    assert_null(t);
    /* the same layout with the pinwheel's centre split off is k-d */
    const rbf_box kd[5] = {box2(0, 1, 0, 3), box2(1, 3, 0, 1), box2(1, 2, 1, 3),
                           box2(2, 3, 1, 2), box2(2, 3, 2, 3)};
    TU_EXPECT(rbf_kdtree_from_boxes(kd, 5, &t), RBF_OK);
    rbf_kdtree_release(t);
}

/* Brute force: the bricks ray o + t d (t >= 0) passes through (a stretch
 * longer than 1e-9), in the order it enters them, must appear in that order
 * in the visibility order. */
static int rays_agree(const rbf_kdtree *t, const int *order, const double o[3], const double d[3])
{
    const int B = rbf_kdtree_num_bricks(t);
    int rank[64];
    for (int k = 0; k < B; ++k)
        rank[order[k]] = k;
    double last_entry = -INFINITY;
    int last_rank = -1;
    for (int pass = 0; pass < B; ++pass) { /* bricks by entry t: selection */
        int next = -1;
        double best = INFINITY;
        for (int b = 0; b < B; ++b) {
            rbf_box bx;
            rbf_kdtree_brick(t, b, &bx);
            double tn = 0.0, tf = INFINITY;
            for (int a = 0; a < 3; ++a) {
                if (d[a] == 0.0) {
                    if (o[a] < bx.lo[a] || o[a] >= bx.hi[a])
                        tf = -1.0;
                    continue;
                }
                double t0 = (bx.lo[a] - o[a]) / d[a], t1 = (bx.hi[a] - o[a]) / d[a];
                if (t0 > t1) {
                    const double s = t0;
                    t0 = t1, t1 = s;
                }
                tn = fmax(tn, t0), tf = fmin(tf, t1);
            }
            if (tf - tn > 1e-9 && tn > last_entry && tn < best)
                best = tn, next = b;
        }
        if (next < 0)
            break;
        if (rank[next] < last_rank)
            return 0;
        last_rank = rank[next];
        last_entry = best;
    }
    return 1;
}

static void visibility_against_brute_force(void **state)
{
    (void)state;
    const size_t n = 800;
    double *x = random_points(n, 9, &unit);
    uint64_t seed = 17;
    int checked = 0;
    for (int B = 2; B <= 9; ++B) {
        rbf_kdtree *t = NULL;
        TU_EXPECT(rbf_kdtree_build(x, NULL, n, B, &unit, &t), RBF_OK);
        rbf_box b0;
        TU_EXPECT(rbf_kdtree_brick(t, 0, &b0), RBF_OK);
        for (int kind = 0; kind < 4; ++kind) { /* outside, inside, on a plane, orthographic */
            rbf_camera cam = rbf_camera_default();
            for (int a = 0; a < 3; ++a) {
                cam.eye[a] = kind == 0 ? 6.0 * (tu_rand(&seed) - 0.5)
                                       : unit.lo[a] + (unit.hi[a] - unit.lo[a]) * tu_rand(&seed);
                cam.look_at[a] = tu_rand(&seed) - 0.5;
            }
            if (kind == 0)
                cam.eye[2] += 4.0;
            if (kind == 2) { /* a face of brick 0 inside the bounds is a split plane */
                int a = 0;
                while (b0.hi[a] == unit.hi[a])
                    ++a;
                cam.eye[a] = b0.hi[a];
            }
            cam.projection = kind == 3 ? RBF_ORTHOGRAPHIC : RBF_PERSPECTIVE;
            int order[9];
            TU_EXPECT(rbf_kdtree_visibility_order(t, &cam, order), RBF_OK);
            int seen[9] = {0};
            for (int k = 0; k < B; ++k) /* a permutation */
                assert_int_equal(seen[order[k]]++, 0);
            double view[3];
            for (int a = 0; a < 3; ++a)
                view[a] = cam.look_at[a] - cam.eye[a];
            for (int r = 0; r < 300; ++r) {
                double o[3], d[3];
                for (int a = 0; a < 3; ++a) {
                    /* perspective: any direction from the eye (planar ones too);
                     * orthographic: the view direction from anywhere behind the data */
                    d[a] = kind == 3 ? view[a] : tu_rand(&seed) - 0.5;
                    o[a] = kind == 3 ? 3.0 * (tu_rand(&seed) - 0.5) - 4.0 * view[a] : cam.eye[a];
                }
                if (kind == 2 && r % 3 == 0) /* within the plane the eye is on */
                    for (int a = 0; a < 3; ++a)
                        if (b0.hi[a] == cam.eye[a])
                            d[a] = 0.0;
                assert_true(rays_agree(t, order, o, d));
                ++checked;
            }
        }
        rbf_kdtree_release(t);
    }
    printf("  %d rays agree with the visibility order\n", checked);
    free(x);
    rbf_camera cam = rbf_camera_default();
    int order[1];
    TU_EXPECT(rbf_kdtree_visibility_order(NULL, &cam, order), RBF_ERR_NULL_ARGUMENT);
}

static void over_operator(void **state)
{
    (void)state;
    const float front[8] = {0.2f, 0.1f, 0.0f, 0.25f, 0.0f, 0.0f, 0.0f, 0.0f};
    float back[8] = {0.4f, 0.4f, 0.8f, 0.8f, 0.3f, 0.2f, 0.1f, 0.5f};
    rbf_composite_over(front, back, 2);
    const float want[8] = {0.2f + 0.75f * 0.4f, 0.1f + 0.75f * 0.4f, 0.75f * 0.8f,
                           0.25f + 0.75f * 0.8f, 0.3f, 0.2f, 0.1f, 0.5f};
    for (int i = 0; i < 8; ++i)
        assert_float_equal(back[i], want[i], 1e-7);
    /* associative, not commutative: (a over b) over c == a over (b over c) */
    float a[4] = {0.1f, 0.2f, 0.3f, 0.5f}, b[4] = {0.3f, 0.0f, 0.1f, 0.4f}, c[4] = {0.2f, 0.2f, 0.2f, 0.9f};
    float ab[4], bc[4];
    memcpy(ab, b, sizeof ab);
    rbf_composite_over(a, ab, 1);
    float left[4];
    memcpy(left, c, sizeof left);
    rbf_composite_over(ab, left, 1);
    memcpy(bc, c, sizeof bc);
    rbf_composite_over(b, bc, 1);
    rbf_composite_over(a, bc, 1);
    for (int i = 0; i < 4; ++i)
        assert_float_equal(left[i], bc[i], 1e-6);
    float ba[4];
    memcpy(ba, a, sizeof ba);
    rbf_composite_over(b, ba, 1);
    assert_true(fabsf(ba[0] - ab[0]) > 0.05f);
}

static void ghost_rule(void **state)
{
    (void)state;
    const rbf_box b = {{0, 0, 0}, {1, 1, 1}};
    const double inside[3] = {0.5, 0.5, 0.5}, face[3] = {1.25, 0.5, 0.5}, corner[3] = {1.3, 1.4, 1.0};
    assert_true(rbf_brick_reaches(&b, inside, 1e-9));
    assert_true(rbf_brick_reaches(&b, face, 0.2500001));
    assert_false(rbf_brick_reaches(&b, face, 0.25)); /* distance below the support */
    assert_true(rbf_brick_reaches(&b, corner, 0.5000001));
    assert_false(rbf_brick_reaches(&b, corner, 0.4999999));
    assert_false(rbf_brick_reaches(&b, inside, 0.0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(build_tiles_and_balances),
        cmocka_unit_test(build_refusals),
        cmocka_unit_test(from_boxes_round_trip),
        cmocka_unit_test(from_boxes_refusals),
        cmocka_unit_test(visibility_against_brute_force),
        cmocka_unit_test(over_operator),
        cmocka_unit_test(ghost_rule),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
