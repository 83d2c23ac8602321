/* BVH construction: Embree's rtcBuildBVH makes the topology (its build
 * callbacks run on several threads, so they only allocate from Embree's
 * thread-local allocator and write their own node); we then flatten it into
 * our depth-first node array, computing per node the box of particle centres
 * and the maximum radius, and the leaf order of the particles. */
#include "bvh.h"

#include <embree3/rtcore.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

typedef struct build_node {
    unsigned count;                 /* 0: inner */
    struct build_node *child[2];
    unsigned prim[];                /* leaf: particle indices */
} build_node;

static void *create_node(RTCThreadLocalAllocator alloc, unsigned child_count, void *user)
{
    (void)child_count;
    (void)user;
    build_node *node = rtcThreadLocalAlloc(alloc, sizeof(build_node), 16);
    if (node) {
        node->count = 0;
        node->child[0] = node->child[1] = NULL;
    }
    return node;
}

static void set_children(void *node_ptr, void **children, unsigned child_count, void *user)
{
    (void)user;
    build_node *node = node_ptr;
    for (unsigned i = 0; i < child_count && i < 2; ++i)
        node->child[i] = children[i];
}

static void set_bounds(void *node_ptr, const struct RTCBounds **bounds, unsigned child_count,
                       void *user)
{
    /* Our bounds are recomputed from the centres when flattening. */
    (void)node_ptr; (void)bounds; (void)child_count; (void)user;
}

static void *create_leaf(RTCThreadLocalAllocator alloc, const struct RTCBuildPrimitive *prims,
                         size_t count, void *user)
{
    (void)user;
    build_node *node = rtcThreadLocalAlloc(alloc, sizeof(build_node) + count * sizeof(unsigned), 16);
    if (!node)
        return NULL;
    node->count = (unsigned)count;
    node->child[0] = node->child[1] = NULL;
    for (size_t i = 0; i < count; ++i)
        node->prim[i] = prims[i].primID;
    return node;
}

typedef struct flatten_ctx {
    const float *x, *y, *z, *radius;
    float radius_const;
    rbf_bvh_node *nodes;
    size_t num_nodes, capacity, num_leaves, depth;
    uint32_t *order;
    size_t placed;
    int overflow;
} flatten_ctx;

static void flatten(flatten_ctx *c, const build_node *b, size_t depth)
{
    if (c->num_nodes == c->capacity) {
        c->overflow = 1;
        return;
    }
    size_t me = c->num_nodes++;
    rbf_bvh_node *n = &c->nodes[me];
    c->depth = depth > c->depth ? depth : c->depth;
    if (b->count) {
        n->count = b->count;
        n->index = (uint32_t)c->placed;
        n->max_radius = 0.0f;
        for (int a = 0; a < 3; ++a) {
            n->lo[a] = 3.4e38f;
            n->hi[a] = -3.4e38f;
        }
        for (unsigned i = 0; i < b->count; ++i) {
            unsigned p = b->prim[i];
            float v[3] = {c->x[p], c->y[p], c->z[p]};
            for (int a = 0; a < 3; ++a) {
                n->lo[a] = v[a] < n->lo[a] ? v[a] : n->lo[a];
                n->hi[a] = v[a] > n->hi[a] ? v[a] : n->hi[a];
            }
            float r = c->radius ? c->radius[p] : c->radius_const;
            n->max_radius = r > n->max_radius ? r : n->max_radius;
            c->order[c->placed++] = p;
        }
        c->num_leaves++;
        return;
    }
    flatten(c, b->child[0], depth + 1);
    if (c->overflow)
        return;
    n = &c->nodes[me]; /* unchanged array; refetch for clarity */
    n->index = (uint32_t)c->num_nodes;
    flatten(c, b->child[1], depth + 1);
    if (c->overflow)
        return;
    const rbf_bvh_node *l = &c->nodes[me + 1], *r = &c->nodes[n->index];
    for (int a = 0; a < 3; ++a) {
        n->lo[a] = l->lo[a] < r->lo[a] ? l->lo[a] : r->lo[a];
        n->hi[a] = l->hi[a] > r->hi[a] ? l->hi[a] : r->hi[a];
    }
    n->max_radius = l->max_radius > r->max_radius ? l->max_radius : r->max_radius;
    n->count = 0;
}

rbf_status rbf_bvh_build(const float *x, const float *y, const float *z, const float *radius,
                         float radius_const, size_t n, rbf_bvh_quality quality,
                         int max_leaf_size, rbf_bvh *out, uint32_t **order_out)
{
    memset(out, 0, sizeof *out);
    *order_out = NULL;
    /* RTCBuildPrimitive is declared 32-byte aligned: malloc gives 16 */
    void *mem = NULL;
    struct RTCBuildPrimitive *prims =
        posix_memalign(&mem, 32, n * sizeof *prims) == 0 ? mem : NULL;
    uint32_t *order = malloc(n * sizeof *order);
    /* A binary tree with leaves of >= 1 particle has at most 2n - 1 nodes. */
    rbf_bvh_node *nodes = malloc((2 * n) * sizeof *nodes);
    if (!prims || !order || !nodes) {
        free(prims); free(order); free(nodes);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate the BVH for %zu particles", n);
    }
    for (size_t i = 0; i < n; ++i) {
        float r = radius ? radius[i] : radius_const;
        prims[i].lower_x = x[i] - r; prims[i].upper_x = x[i] + r;
        prims[i].lower_y = y[i] - r; prims[i].upper_y = y[i] + r;
        prims[i].lower_z = z[i] - r; prims[i].upper_z = z[i] + r;
        prims[i].geomID = 0;
        prims[i].primID = (unsigned)i;
    }

    rbf_status st = RBF_OK;
    RTCDevice device = rtcNewDevice(NULL);
    RTCBVH bvh = device ? rtcNewBVH(device) : NULL;
    if (!bvh) {
        st = rbf_fail(RBF_ERR_BVH_BUILD, "Embree device/BVH creation failed (error %d)",
                      device ? (int)rtcGetDeviceError(device) : -1);
        goto done;
    }
    struct RTCBuildArguments args = rtcDefaultBuildArguments();
    static const enum RTCBuildQuality q[] = {RTC_BUILD_QUALITY_LOW, RTC_BUILD_QUALITY_MEDIUM,
                                             RTC_BUILD_QUALITY_HIGH};
    args.buildQuality = q[quality];
    args.maxBranchingFactor = 2;
    args.maxDepth = 48;
    /* SAH with unit costs splits down to single particles; a leaf of up to
     * max_leaf_size is cheap for the SIMD particle filter, so stop there. */
    args.minLeafSize = (unsigned)max_leaf_size;
    args.maxLeafSize = (unsigned)max_leaf_size;
    args.bvh = bvh;
    args.primitives = prims;
    args.primitiveCount = n;
    /* capacity == count and no splitPrimitive: spatial splits are impossible,
     * so no particle is referenced by two leaves (it would be summed twice). */
    args.primitiveArrayCapacity = n;
    args.createNode = create_node;
    args.setNodeChildren = set_children;
    args.setNodeBounds = set_bounds;
    args.createLeaf = create_leaf;
    args.splitPrimitive = NULL;
    const build_node *root = rtcBuildBVH(&args);
    if (!root) {
        st = rbf_fail(RBF_ERR_BVH_BUILD, "rtcBuildBVH failed (Embree error %d)",
                      (int)rtcGetDeviceError(device));
        goto done;
    }
    flatten_ctx c = {x, y, z, radius, radius_const, nodes, 0, 2 * n, 0, 0, order, 0, 0};
    flatten(&c, root, 1);
    if (c.overflow || c.placed != n) {
        st = rbf_fail(RBF_ERR_BVH_BUILD, "Embree returned a tree with %zu of %zu particles",
                      c.placed, n);
        goto done;
    }
    out->nodes = nodes;
    out->num_nodes = c.num_nodes;
    out->num_leaves = c.num_leaves;
    out->depth = c.depth;
    *order_out = order;
    nodes = NULL;
    order = NULL;
done:
    if (bvh)
        rtcReleaseBVH(bvh);
    if (device)
        rtcReleaseDevice(device);
    free(prims);
    free(order);
    free(nodes);
    return st;
}

void rbf_bvh_free(rbf_bvh *bvh)
{
    free(bvh->nodes);
    memset(bvh, 0, sizeof *bvh);
}
