/* The BVH builder: the tree and the particle order are the same bit for bit
 * on any thread count (1, 2, 3 and one per core), for every quality, and
 * every tree keeps its invariants, checked against the particles themselves:
 * the leaves hold every particle exactly once and tile the leaf order
 * depth-first; a leaf's box and radius are exactly its particles' extremes;
 * an inner node's box and radius are its children's union, so its box grown
 * by sigma times its radius contains theirs grown the same way. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <embree3/rtcore.h>

#include "scene/bvh.h"
#include "scene/scene.h"
#include "test_util.h"

typedef struct cloud {
    size_t n;
    float *x, *y, *z, *r; /* r NULL: rc */
    float rc;
} cloud;

static void cloud_free(cloud *c)
{
    free(c->x);
    free(c->y);
    free(c->z);
    free(c->r);
}

/* n particles in [-1, 1]^3; `dup` of them copies of one of 97 others (equal
 * centres: equal Morton codes, cells cut by count, boxes Embree cannot split);
 * radii in [0.01, 0.05] when varied. */
static cloud make_cloud(size_t n, uint64_t seed, size_t dup, int varied)
{
    cloud c = {n, malloc(n * sizeof(float)), malloc(n * sizeof(float)), malloc(n * sizeof(float)),
               varied ? malloc(n * sizeof(float)) : NULL, 0.02f};
    assert_non_null(c.x);
    assert_non_null(c.z);
    for (size_t i = 0; i < n; ++i) {
        c.x[i] = (float)(2.0 * tu_rand(&seed) - 1.0);
        c.y[i] = (float)(2.0 * tu_rand(&seed) - 1.0);
        c.z[i] = (float)(2.0 * tu_rand(&seed) - 1.0);
        if (c.r)
            c.r[i] = (float)(0.01 + 0.04 * tu_rand(&seed));
    }
    for (size_t k = 0; k < dup && n > 97; ++k) {
        const size_t i = 97 + (size_t)(tu_rand(&seed) * (double)(n - 97)), j = k % 97;
        c.x[i] = c.x[j], c.y[i] = c.y[j], c.z[i] = c.z[j];
    }
    return c;
}

typedef struct walk {
    const rbf_bvh *b;
    const uint32_t *order;
    const cloud *c;
    int leaf;
    size_t slot, leaves, depth;
    double sigma;
} walk;

/* Checks the subtree at node i; returns the node after it. */
static size_t check(walk *w, size_t i, size_t depth)
{
    assert_true(i < w->b->num_nodes);
    const rbf_bvh_node *n = &w->b->nodes[i];
    w->depth = depth > w->depth ? depth : w->depth;
    if (n->count) {
        assert_true(n->count <= (uint32_t)w->leaf);
        assert_int_equal(n->index, w->slot); /* leaves tile the order depth-first */
        float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        float rmax = 0.0f;
        for (uint32_t k = n->index; k < n->index + n->count; ++k) {
            const uint32_t p = w->order[k];
            const float v[3] = {w->c->x[p], w->c->y[p], w->c->z[p]};
            for (int a = 0; a < 3; ++a) {
                lo[a] = fminf(lo[a], v[a]);
                hi[a] = fmaxf(hi[a], v[a]);
            }
            rmax = fmaxf(rmax, w->c->r ? w->c->r[p] : w->c->rc);
        }
        for (int a = 0; a < 3; ++a) {
            assert_true(n->lo[a] == lo[a]);
            assert_true(n->hi[a] == hi[a]);
        }
        assert_true(n->max_radius == rmax);
        w->slot += n->count;
        w->leaves++;
        return i + 1;
    }
    const size_t right = check(w, i + 1, depth + 1);
    assert_int_equal(n->index, right); /* the second child follows the first's subtree */
    const size_t next = check(w, right, depth + 1);
    const rbf_bvh_node *kid[2] = {&w->b->nodes[i + 1], &w->b->nodes[right]};
    for (int a = 0; a < 3; ++a) {
        assert_true(n->lo[a] == fminf(kid[0]->lo[a], kid[1]->lo[a]));
        assert_true(n->hi[a] == fmaxf(kid[0]->hi[a], kid[1]->hi[a]));
    }
    assert_true(n->max_radius == fmaxf(kid[0]->max_radius, kid[1]->max_radius));
    for (int k = 0; k < 2; ++k) /* what traversal relies on: grown boxes nest */
        for (int a = 0; a < 3; ++a) {
            const double g = w->sigma * n->max_radius, gk = w->sigma * kid[k]->max_radius;
            assert_true(n->lo[a] - g <= kid[k]->lo[a] - gk);
            assert_true(n->hi[a] + g >= kid[k]->hi[a] + gk);
        }
    return next;
}

static void check_tree(const rbf_bvh *b, const uint32_t *order, const cloud *c, int leaf)
{
    unsigned char *seen = calloc(c->n, 1);
    assert_non_null(seen);
    for (size_t k = 0; k < c->n; ++k) { /* every particle in exactly one leaf slot */
        assert_true(order[k] < c->n);
        assert_int_equal(seen[order[k]], 0);
        seen[order[k]] = 1;
    }
    free(seen);
    walk w = {b, order, c, leaf, 0, 0, 0, 3.0};
    assert_int_equal(check(&w, 0, 1), b->num_nodes);
    assert_int_equal(w.slot, c->n);
    assert_int_equal(w.leaves, b->num_leaves);
    assert_int_equal(w.depth, b->depth);
}

static const char *qname[] = {"low", "medium", "high"};

/* Builds on 1 thread, checks the tree, then on 2, 3 and 0 (one per core)
 * threads and compares nodes and order bit for bit. */
static void same_on_any_threads(const cloud *c, int leaf)
{
    for (int q = RBF_BVH_LOW; q <= RBF_BVH_HIGH; ++q) {
        rbf_bvh one;
        uint32_t *order1 = NULL;
        TU_EXPECT(rbf_bvh_build(c->x, c->y, c->z, c->r, c->rc, c->n, (rbf_bvh_quality)q, leaf, 1,
                                &one, &order1),
                  RBF_OK);
        check_tree(&one, order1, c, leaf);
        static const int threads[] = {2, 3, 0};
        for (int t = 0; t < 3; ++t) {
            rbf_bvh other;
            uint32_t *order = NULL;
            TU_EXPECT(rbf_bvh_build(c->x, c->y, c->z, c->r, c->rc, c->n, (rbf_bvh_quality)q, leaf,
                                    threads[t], &other, &order),
                      RBF_OK);
            assert_int_equal(other.num_nodes, one.num_nodes);
            assert_int_equal(other.num_leaves, one.num_leaves);
            assert_int_equal(other.depth, one.depth);
            assert_memory_equal(other.nodes, one.nodes, one.num_nodes * sizeof *one.nodes);
            assert_memory_equal(order, order1, c->n * sizeof *order);
            rbf_bvh_free(&other);
            free(order);
        }
        printf("  %s n=%zu leaf=%d: %zu nodes, %zu leaves, depth %zu; same on 1, 2, 3, all threads\n",
               qname[q], c->n, leaf, one.num_nodes, one.num_leaves, one.depth);
        rbf_bvh_free(&one);
        free(order1);
    }
}

static void uniform_varied_radii(void **state)
{
    (void)state;
    cloud c = make_cloud(60000, 14, 0, 1);
    same_on_any_threads(&c, 32);
    same_on_any_threads(&c, 5);
    cloud_free(&c);
}

static void duplicated_centres(void **state)
{
    (void)state;
    cloud c = make_cloud(40000, 15, 12000, 0);
    same_on_any_threads(&c, 32);
    cloud_free(&c);
}

static void few_particles(void **state)
{
    (void)state;
    static const size_t ns[] = {1, 2, 33, 1000};
    for (int i = 0; i < 4; ++i) {
        cloud c = make_cloud(ns[i], 16 + ns[i], ns[i] / 3, 1);
        same_on_any_threads(&c, 32);
        same_on_any_threads(&c, 1);
        cloud_free(&c);
    }
}

/* The whole commit: centring, build and the leaf-order arrays. */
static rbf_scene *commit(const tu_cloud *tc, const float *attr, int threads)
{
    rbf_scene *s = NULL;
    TU_EXPECT(rbf_scene_create(&s), RBF_OK);
    TU_EXPECT(rbf_scene_set_positions(s, tc->xyz, tc->n), RBF_OK);
    TU_EXPECT(rbf_scene_set_radii(s, tc->radii, tc->n), RBF_OK);
    TU_EXPECT(rbf_scene_set_values(s, tc->values, tc->n), RBF_OK);
    TU_EXPECT(rbf_scene_set_fields(s, tc->fields, tc->n, tc->num_fields), RBF_OK);
    TU_EXPECT(rbf_scene_set_attribute(s, attr, tc->n), RBF_OK);
    TU_EXPECT(rbf_scene_set_build_threads(s, threads), RBF_OK);
    TU_EXPECT(rbf_scene_commit(s), RBF_OK);
    return s;
}

static void commit_same_on_any_threads(void **state)
{
    (void)state;
    const double offset[3] = {1e4, -3.0, 7.5};
    tu_cloud tc = tu_cloud_random(150000, 17, 2.0, offset, 0.005f, 0.03f, -1.0f, 2.0f, 3);
    float *attr = malloc(tc.n * sizeof *attr);
    assert_non_null(attr);
    for (size_t i = 0; i < tc.n; ++i)
        attr[i] = (float)i;
    rbf_scene *one = commit(&tc, attr, 1);
    const rbf_particles *p = &one->p;
    const size_t n = tc.n, pad = n + RBF_PARTICLE_PAD;
    /* the committed particles are the staged ones, in leaf order */
    for (size_t k = 0; k < n; ++k) {
        const size_t i = (size_t)p->attribute[k];
        assert_true(p->x[k] == (float)((double)tc.xyz[3 * i] - p->center[0]));
        assert_true(p->z[k] == (float)((double)tc.xyz[3 * i + 2] - p->center[2]));
        assert_true(p->radius[k] == tc.radii[i]);
        assert_true(p->value[k] == tc.values[i]);
        assert_true(p->field[k] == tc.fields[i]);
    }
    static const int threads[] = {2, 3, 0};
    for (int t = 0; t < 3; ++t) {
        rbf_scene *s = commit(&tc, attr, threads[t]);
        const rbf_particles *q = &s->p;
        assert_memory_equal(q->center, p->center, sizeof p->center);
        assert_memory_equal(q->lo, p->lo, sizeof p->lo);
        assert_memory_equal(q->hi, p->hi, sizeof p->hi);
        assert_true(q->max_radius == p->max_radius);
        assert_true(s->abs_value_sum == one->abs_value_sum);
        assert_memory_equal(q->x, p->x, pad * sizeof(float));
        assert_memory_equal(q->y, p->y, pad * sizeof(float));
        assert_memory_equal(q->z, p->z, pad * sizeof(float));
        assert_memory_equal(q->radius, p->radius, pad * sizeof(float));
        assert_memory_equal(q->value, p->value, pad * sizeof(float));
        assert_memory_equal(q->field, p->field, pad * sizeof(uint32_t));
        assert_memory_equal(q->attribute, p->attribute, pad * sizeof(float));
        assert_int_equal(s->bvh.num_nodes, one->bvh.num_nodes);
        assert_memory_equal(s->bvh.nodes, one->bvh.nodes, one->bvh.num_nodes * sizeof(rbf_bvh_node));
        rbf_scene_release(s);
    }
    rbf_scene_release(one);
    free(attr);
    tu_cloud_free(&tc);
}

static void build_threads_argument(void **state)
{
    (void)state;
    rbf_scene *s = NULL;
    TU_EXPECT(rbf_scene_create(&s), RBF_OK);
    TU_EXPECT(rbf_scene_set_build_threads(NULL, 1), RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(rbf_last_error(), "scene"));
    TU_EXPECT(rbf_scene_set_build_threads(s, -1), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "threads"));
    TU_EXPECT(rbf_scene_set_build_threads(s, 1025), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "threads"));
    rbf_scene_release(s);
}

/* An Embree device whose memory monitor refuses every allocation: what
 * Embree reports then (RTC_ERROR_OUT_OF_MEMORY, as under ulimit -v) is the
 * library's out of memory, not a BVH build error. */
static bool refuse_memory(void *user, ssize_t bytes, bool post)
{
    (void)post;
    int *asked = user;
    *asked += bytes > 0;
    return bytes <= 0; /* frees are always allowed */
}

static void embree_out_of_memory(void **state)
{
    (void)state;
    cloud c = make_cloud(20000, 16, 0, 1);
    for (int q = RBF_BVH_LOW; q <= RBF_BVH_HIGH; ++q) {
        int asked = 0;
        rbf_bvh_device dev = {rtcNewDevice("threads=1"), 1};
        assert_non_null(dev.device);
        rtcSetDeviceMemoryMonitorFunction((RTCDevice)dev.device, refuse_memory, &asked);
        rbf_bvh b;
        uint32_t *order = NULL;
        TU_EXPECT(rbf_bvh_build_on(&dev, c.x, c.y, c.z, c.r, c.rc, c.n, (rbf_bvh_quality)q, 32, 1,
                                   &b, &order),
                  RBF_ERR_OUT_OF_MEMORY);
        assert_true(asked > 0); /* the refusal is what failed the build */
        assert_non_null(strstr(rbf_last_error(), "Embree ran out of memory"));
        assert_null(order);
        rbf_bvh_device_release(&dev);
    }
    cloud_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(uniform_varied_radii),
        cmocka_unit_test(duplicated_centres),
        cmocka_unit_test(few_particles),
        cmocka_unit_test(commit_same_on_any_threads),
        cmocka_unit_test(build_threads_argument),
        cmocka_unit_test(embree_out_of_memory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
