/* BVH construction: Embree's rtcBuildBVH makes the topology (its build
 * callbacks run on several threads, so they only allocate from Embree's
 * thread-local allocator and write their own node); we then flatten it into
 * our depth-first node array, computing per node the box of particle centres
 * and the maximum radius, and the leaf order of the particles.
 *
 * Quality: low is Embree's Morton builder over the particles, high its binned
 * SAH builder over the particles; medium sorts the particles by Morton code,
 * cuts the sorted run into Morton cells of at most a leaf's particles (the
 * leaves) and lets Embree's SAH builder build the tree above them, so it bins
 * a twentieth as many primitives. */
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

/* bits of v (< 1024) spread to every third bit */
static uint32_t spread3(uint32_t v)
{
    v = (v | v << 16) & 0x030000FFu;
    v = (v | v << 8) & 0x0300F00Fu;
    v = (v | v << 4) & 0x030C30C3u;
    v = (v | v << 2) & 0x09249249u;
    return v;
}

/* Morton clusters: the particles sorted by the 30-bit Morton codes of their
 * centres in the centres' box (stable LSD radix sort, 3 passes of 10 bits),
 * cut where the codes split (as a radix tree would) until each run has at most
 * `size` particles: a cluster is then a Morton cell, never a run that
 * straddles two distant ones. */
typedef struct clusters {
    uint32_t *sorted; /* particle indices, Morton order */
    float (*xyzr)[4]; /* their centres and radii, in that order (read in sequence) */
    uint32_t *start;  /* cluster c = sorted[start[c], start[c + 1]) */
    size_t count, size; /* clusters, and the most particles one holds */
} clusters;

/* Cuts keys[a, b) (sorted; their codes agree above `bit`) into clusters. */
static void cut(const uint64_t *keys, size_t a, size_t b, int bit, clusters *cl)
{
    while (b - a > cl->size && bit >= 0) {
        /* first key with the bit set: the codes are sorted and agree above it */
        size_t lo = a, hi = b;
        while (lo < hi) {
            const size_t mid = lo + (hi - lo) / 2;
            if (keys[mid] >> (32 + bit) & 1u)
                hi = mid;
            else
                lo = mid + 1;
        }
        if (lo > a && lo < b)
            cut(keys, a, lo, bit - 1, cl), a = lo;
        --bit;
    }
    for (; a < b; a += cl->size) /* at most C, or equal codes: chunks of C */
        cl->start[cl->count++] = (uint32_t)a;
}

static int morton_clusters(const float *x, const float *y, const float *z, const float *radius,
                           float radius_const, size_t n, size_t size, clusters *cl)
{
    memset(cl, 0, sizeof *cl);
    cl->size = size;
    float lo[3] = {x[0], y[0], z[0]}, hi[3] = {x[0], y[0], z[0]};
    const float *v[3] = {x, y, z};
    for (int a = 0; a < 3; ++a)
        for (size_t i = 1; i < n; ++i) {
            lo[a] = v[a][i] < lo[a] ? v[a][i] : lo[a];
            hi[a] = v[a][i] > hi[a] ? v[a][i] : hi[a];
        }
    float scale[3];
    for (int a = 0; a < 3; ++a) /* 1023.99 / extent, in double: the extent may be tiny */
        scale[a] = hi[a] > lo[a] ? (float)(1023.99 / ((double)hi[a] - lo[a])) : 0.0f;
    uint64_t *keys = malloc(n * sizeof *keys), *tmp = malloc(n * sizeof *tmp);
    cl->sorted = malloc(n * sizeof *cl->sorted);
    cl->start = malloc((n + 1) * sizeof *cl->start);
    cl->xyzr = malloc(n * sizeof *cl->xyzr);
    if (!keys || !tmp || !cl->sorted || !cl->start || !cl->xyzr) {
        free(keys); free(tmp); free(cl->sorted); free(cl->start); free(cl->xyzr);
        return 0;
    }
    /* the three digits' histograms in the pass that makes the codes */
    size_t (*count)[1024] = calloc(3, sizeof *count);
    if (!count) {
        free(keys); free(tmp); free(cl->sorted); free(cl->start); free(cl->xyzr);
        return 0;
    }
    for (size_t i = 0; i < n; ++i) {
        uint32_t q[3];
        for (int a = 0; a < 3; ++a) {
            const float f = (v[a][i] - lo[a]) * scale[a];
            q[a] = f <= 0.0f ? 0u : (f >= 1023.0f ? 1023u : (uint32_t)f);
        }
        const uint32_t code = spread3(q[0]) << 2 | spread3(q[1]) << 1 | spread3(q[2]);
        keys[i] = (uint64_t)code << 32 | (uint64_t)i;
        ++count[0][code & 1023u];
        ++count[1][code >> 10 & 1023u];
        ++count[2][code >> 20];
    }
    for (int pass = 0; pass < 3; ++pass) {
        const int shift = 32 + 10 * pass;
        size_t at = 0;
        for (int b = 0; b < 1024; ++b) {
            const size_t c = count[pass][b];
            count[pass][b] = at;
            at += c;
        }
        for (size_t i = 0; i < n; ++i)
            tmp[count[pass][keys[i] >> shift & 1023u]++] = keys[i];
        uint64_t *t = keys;
        keys = tmp;
        tmp = t;
    }
    free(count);
    for (size_t k = 0; k < n; ++k) {
        const uint32_t i = (uint32_t)keys[k];
        cl->sorted[k] = i;
        cl->xyzr[k][0] = x[i], cl->xyzr[k][1] = y[i], cl->xyzr[k][2] = z[i];
        cl->xyzr[k][3] = radius ? radius[i] : radius_const;
    }
    cut(keys, 0, n, 29, cl);
    cl->start[cl->count] = (uint32_t)n;
    free(keys);
    free(tmp);
    return 1;
}

typedef struct flatten_ctx {
    const float *x, *y, *z, *radius;
    float radius_const;
    rbf_bvh_node *nodes;
    size_t num_nodes, capacity, num_leaves, depth;
    uint32_t *order;
    size_t placed;
    int overflow;
    const clusters *cl; /* medium: leaves hold clusters */
} flatten_ctx;

/* Appends sorted particle k (medium) to leaf node n. */
static void place_sorted(flatten_ctx *c, rbf_bvh_node *n, size_t k)
{
    const float *v = c->cl->xyzr[k];
    for (int a = 0; a < 3; ++a) {
        n->lo[a] = v[a] < n->lo[a] ? v[a] : n->lo[a];
        n->hi[a] = v[a] > n->hi[a] ? v[a] : n->hi[a];
    }
    n->max_radius = v[3] > n->max_radius ? v[3] : n->max_radius;
    c->order[c->placed++] = c->cl->sorted[k];
}

/* Appends particle p to leaf node n. */
static void place(flatten_ctx *c, rbf_bvh_node *n, unsigned p)
{
    float v[3] = {c->x[p], c->y[p], c->z[p]};
    for (int a = 0; a < 3; ++a) {
        n->lo[a] = v[a] < n->lo[a] ? v[a] : n->lo[a];
        n->hi[a] = v[a] > n->hi[a] ? v[a] : n->hi[a];
    }
    float r = c->radius ? c->radius[p] : c->radius_const;
    n->max_radius = r > n->max_radius ? r : n->max_radius;
    c->order[c->placed++] = p;
}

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
        n->index = (uint32_t)c->placed;
        n->max_radius = 0.0f;
        for (int a = 0; a < 3; ++a) {
            n->lo[a] = 3.4e38f;
            n->hi[a] = -3.4e38f;
        }
        for (unsigned i = 0; i < b->count; ++i) {
            if (!c->cl) {
                place(c, n, b->prim[i]);
                continue;
            }
            const unsigned id = b->prim[i];
            for (size_t k = c->cl->start[id]; k < c->cl->start[id + 1]; ++k)
                place_sorted(c, n, k);
        }
        n->count = (uint32_t)(c->placed - n->index);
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
    /* medium: clusters of Morton neighbours are Embree's primitives */
    /* medium: Morton cells of at most a leaf's particles are Embree's primitives,
     * one a leaf (cells of 8 or 16, several a leaf, made more nodes and a tree
     * entered more often: clustered1m at 512^2 entered 1.72 M / 1.60 M nodes a
     * frame with 8 / 16, 1.48 M with whole leaves, 1.44 M for high's tree) */
    const size_t csize = (size_t)max_leaf_size;
    const int clustered = quality == RBF_BVH_MEDIUM;
    clusters cl;
    memset(&cl, 0, sizeof cl);
    if (clustered && !morton_clusters(x, y, z, radius, radius_const, n, csize, &cl)) {
        free(prims); free(order); free(nodes);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate the Morton order of %zu particles", n);
    }
    const size_t cluster = clustered ? csize : 1;
    const size_t num_prims = clustered ? cl.count : n;
    for (size_t c = 0; c < num_prims; ++c) {
        struct RTCBuildPrimitive *pr = &prims[c];
        pr->lower_x = pr->lower_y = pr->lower_z = 3.4e38f;
        pr->upper_x = pr->upper_y = pr->upper_z = -3.4e38f;
        const size_t first = clustered ? cl.start[c] : c, end = clustered ? cl.start[c + 1] : c + 1;
        for (size_t k = first; k < end; ++k) {
            float lx, ux, ly, uy, lz, uz;
            if (clustered) {
                const float *v = cl.xyzr[k];
                lx = v[0] - v[3], ux = v[0] + v[3], ly = v[1] - v[3], uy = v[1] + v[3];
                lz = v[2] - v[3], uz = v[2] + v[3];
            } else {
                const float r = radius ? radius[k] : radius_const;
                lx = x[k] - r, ux = x[k] + r, ly = y[k] - r, uy = y[k] + r;
                lz = z[k] - r, uz = z[k] + r;
            }
            pr->lower_x = lx < pr->lower_x ? lx : pr->lower_x;
            pr->upper_x = ux > pr->upper_x ? ux : pr->upper_x;
            pr->lower_y = ly < pr->lower_y ? ly : pr->lower_y;
            pr->upper_y = uy > pr->upper_y ? uy : pr->upper_y;
            pr->lower_z = lz < pr->lower_z ? lz : pr->lower_z;
            pr->upper_z = uz > pr->upper_z ? uz : pr->upper_z;
        }
        pr->geomID = 0;
        pr->primID = (unsigned)c;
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
    args.minLeafSize = (unsigned)((size_t)max_leaf_size / cluster);
    args.maxLeafSize = (unsigned)((size_t)max_leaf_size / cluster);
    args.bvh = bvh;
    args.primitives = prims;
    args.primitiveCount = num_prims;
    /* capacity == count and no splitPrimitive: spatial splits are impossible,
     * so no particle is referenced by two leaves (it would be summed twice). */
    args.primitiveArrayCapacity = num_prims;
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
    flatten_ctx c = {x, y, z, radius, radius_const, nodes, 0, 2 * n, 0, 0, order, 0, 0, clustered ? &cl : NULL};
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
    free(cl.sorted);
    free(cl.start);
    free(cl.xyzr);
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
