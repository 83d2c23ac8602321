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
#include "scene/bvh.h"
#include "scene/bvh_build.h"

#include <embree3/rtcore.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/error.h"
#include "runtime/workers.h"

/* ThreadSanitizer cannot see the synchronisation inside Embree's threads
 * (its TBB is not instrumented), so it took every node a build callback wrote
 * on one of them and the flattening read after rtcBuildBVH returned for a
 * race. Embree orders them: a node's children are complete before its
 * setNodeChildren runs, and every callback before rtcBuildBVH returns. The
 * annotations state exactly that, a release after each callback's writes and
 * an acquire where they are read, on the build's own context, so that TSan's
 * remaining reports are real. They compile to nothing without TSan. */
#if defined(__SANITIZE_THREAD__)
#define RBF_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define RBF_TSAN 1
#endif
#endif
#ifdef RBF_TSAN
#include <sanitizer/tsan_interface.h>
#define BUILD_WROTE(ctx) __tsan_release((void *)(ctx))
#define BUILD_READS(ctx) __tsan_acquire((void *)(ctx))
#else
#define BUILD_WROTE(ctx) ((void)(ctx))
#define BUILD_READS(ctx) ((void)(ctx))
#endif

/* What the build callbacks share: the clusters (medium quality, else NULL). */
typedef struct build_ctx {
    const clusters *cl;
    int alloc_failed; /* set (atomically) when rtcThreadLocalAlloc returned NULL */
} build_ctx;

/* Embree's allocator returns NULL when memory runs out (or its memory monitor
 * refuses) and the build goes on: the node is missing, the build is failed. */
static void alloc_failed(void *user)
{
    __atomic_store_n(&((build_ctx *)user)->alloc_failed, 1, __ATOMIC_RELAXED);
}

static void *create_node(RTCThreadLocalAllocator alloc, unsigned child_count, void *user)
{
    (void)child_count;
    BUILD_READS(user);
    build_node *node = rtcThreadLocalAlloc(alloc, sizeof(build_node), 16);
    if (node) {
        node->count = 0;
        node->nodes = node->parts = 0;
        node->child[0] = node->child[1] = NULL;
    } else {
        alloc_failed(user);
    }
    BUILD_WROTE(user);
    return node;
}

/* Called once the children's subtrees are complete (Embree's builders set a
 * node's children on the way back up), so their sizes are known. */
static void set_children(void *node_ptr, void **children, unsigned child_count, void *user)
{
    BUILD_READS(user);
    build_node *node = node_ptr;
    if (!node) /* its allocation failed (alloc_failed): nothing to link */
        return;
    node->nodes = 1;
    node->parts = 0;
    for (unsigned i = 0; i < child_count && i < 2; ++i) {
        node->child[i] = children[i];
        if (!node->child[i])
            continue; /* the build has failed; the count shows it too */
        node->nodes += node->child[i]->nodes;
        node->parts += node->child[i]->parts;
    }
    BUILD_WROTE(user);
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
    BUILD_READS(user);
    const clusters *cl = ((const build_ctx *)user)->cl; /* medium: primitives are clusters */
    build_node *node = rtcThreadLocalAlloc(alloc, sizeof(build_node) + count * sizeof(unsigned), 16);
    if (!node) {
        alloc_failed(user);
        return NULL;
    }
    node->count = (unsigned)count;
    node->nodes = 1;
    node->parts = 0;
    node->child[0] = node->child[1] = NULL;
    /* in primitive order: Embree's parallel partitioning hands a leaf its
     * primitives in an order that depends on its thread count */
    for (size_t i = 0; i < count; ++i) {
        const unsigned id = prims[i].primID;
        size_t j = i;
        for (; j > 0 && node->prim[j - 1] > id; --j)
            node->prim[j] = node->prim[j - 1];
        node->prim[j] = id;
        node->parts += cl ? cl->start[id + 1] - cl->start[id] : 1u;
    }
    BUILD_WROTE(user);
    return node;
}


/* Embree's primitives: one box per particle, or per cluster (medium). */
typedef struct prim_job {
    const float *x, *y, *z, *radius;
    float radius_const;
    const clusters *cl;
    struct RTCBuildPrimitive *prims;
    size_t count, chunks;
} prim_job;

static void prim_chunk(void *user, int chunk, int worker)
{
    (void)worker;
    const prim_job *j = user;
    const size_t c0 = rbf_chunk_begin(j->count, j->chunks, (size_t)chunk),
                 c1 = rbf_chunk_begin(j->count, j->chunks, (size_t)chunk + 1);
    for (size_t c = c0; c < c1; ++c) {
        struct RTCBuildPrimitive *pr = &j->prims[c];
        float lx = 3.4e38f, ly = 3.4e38f, lz = 3.4e38f, ux = -3.4e38f, uy = -3.4e38f, uz = -3.4e38f;
        if (j->cl) {
            for (size_t k = j->cl->start[c]; k < j->cl->start[c + 1]; ++k) {
                const float *v = j->cl->xyzr[k];
                lx = v[0] - v[3] < lx ? v[0] - v[3] : lx;
                ux = v[0] + v[3] > ux ? v[0] + v[3] : ux;
                ly = v[1] - v[3] < ly ? v[1] - v[3] : ly;
                uy = v[1] + v[3] > uy ? v[1] + v[3] : uy;
                lz = v[2] - v[3] < lz ? v[2] - v[3] : lz;
                uz = v[2] + v[3] > uz ? v[2] + v[3] : uz;
            }
        } else {
            const float r = j->radius ? j->radius[c] : j->radius_const;
            lx = j->x[c] - r, ux = j->x[c] + r, ly = j->y[c] - r, uy = j->y[c] + r;
            lz = j->z[c] - r, uz = j->z[c] + r;
        }
        pr->lower_x = lx, pr->lower_y = ly, pr->lower_z = lz;
        pr->upper_x = ux, pr->upper_y = uy, pr->upper_z = uz;
        pr->geomID = 0;
        pr->primID = (unsigned)c;
    }
}

void rbf_bvh_device_release(rbf_bvh_device *dev)
{
    if (dev->device)
        rtcReleaseDevice((RTCDevice)dev->device);
    memset(dev, 0, sizeof *dev);
}

/* dev's device for `threads` (made when dev has none or one for another
 * count), or a new one the caller releases (dev NULL); NULL: Embree failed. */
static RTCDevice device_for(rbf_bvh_device *dev, int threads)
{
    if (dev && dev->device && dev->threads == threads)
        return (RTCDevice)dev->device;
    if (dev)
        rbf_bvh_device_release(dev);
    /* Embree on as many threads as the rest (0: its default, every core) */
    char config[32];
    snprintf(config, sizeof config, "threads=%d", threads);
    RTCDevice device = rtcNewDevice(threads > 0 ? config : NULL);
    if (dev && device) {
        dev->device = device;
        dev->threads = threads;
    }
    return device;
}

/* A failed Embree call's status: its out of memory (what a memory limit or
 * a refusing memory monitor gives) is ours, the rest a BVH build error. */
static rbf_status embree_failure(RTCDevice device, const char *what, size_t n)
{
    const enum RTCError e = rtcGetDeviceError(device); /* NULL: the creation's */
    if (e == RTC_ERROR_OUT_OF_MEMORY)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "%s: Embree ran out of memory (%zu particles)", what, n);
    return rbf_fail(RBF_ERR_BVH_BUILD, "%s failed (Embree error %d)", what, (int)e);
}

rbf_status rbf_bvh_build(const float *x, const float *y, const float *z, const float *radius,
                         float radius_const, size_t n, rbf_bvh_quality quality,
                         int max_leaf_size, int threads, rbf_bvh *out, uint32_t **order_out)
{
    return rbf_bvh_build_on(NULL, x, y, z, radius, radius_const, n, quality, max_leaf_size,
                            threads, out, order_out);
}

rbf_status rbf_bvh_build_on(rbf_bvh_device *dev, const float *x, const float *y,
                            const float *z, const float *radius, float radius_const, size_t n,
                            rbf_bvh_quality quality, int max_leaf_size, int threads,
                            rbf_bvh *out, uint32_t **order_out)
{
    memset(out, 0, sizeof *out);
    *order_out = NULL;
    /* medium: Morton cells of at most a leaf's particles are Embree's primitives,
     * one a leaf (cells of 8 or 16, several a leaf, made more nodes and a tree
     * entered more often: clustered1m at 512^2 entered 1.72 M / 1.60 M nodes a
     * frame with 8 / 16, 1.48 M with whole leaves, 1.44 M for high's tree) */
    const size_t csize = (size_t)max_leaf_size;
    const int clustered = quality == RBF_BVH_MEDIUM;
    clusters cl;
    memset(&cl, 0, sizeof cl);
    if (clustered && !rbf_bvh_morton_clusters(x, y, z, radius, radius_const, n, csize, threads, &cl))
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate the Morton order of %zu particles", n);
    const size_t cluster = clustered ? csize : 1;
    const size_t num_prims = clustered ? cl.count : n;
    /* RTCBuildPrimitive is declared 32-byte aligned: malloc gives 16 */
    void *mem = NULL;
    struct RTCBuildPrimitive *prims =
        posix_memalign(&mem, 32, num_prims * sizeof *prims) == 0 ? mem : NULL;
    uint32_t *order = malloc(n * sizeof *order);
    rbf_bvh_node *nodes = NULL;
    if (!prims || !order) {
        free(prims); free(order); rbf_bvh_free_clusters(&cl);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate the BVH for %zu particles", n);
    }
    prim_job pj = {x, y, z, radius, radius_const, clustered ? &cl : NULL, prims, num_prims,
                   rbf_chunk_count(num_prims, 4096)};
    rbf_workers_rows((int)pj.chunks, threads, RBF_CALLER_MXCSR, prim_chunk, &pj);

    rbf_status st = RBF_OK;
    RTCDevice device = device_for(dev, threads);
    RTCBVH bvh = device ? rtcNewBVH(device) : NULL;
    if (!bvh) {
        st = embree_failure(device, device ? "Embree BVH creation" : "Embree device creation", n);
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
    build_ctx ctx = {clustered ? &cl : NULL, 0};
    args.userPtr = &ctx;
    const build_node *root = rtcBuildBVH(&args);
    BUILD_READS(&ctx);
    if (__atomic_load_n(&ctx.alloc_failed, __ATOMIC_RELAXED)) {
        st = rbf_fail(RBF_ERR_OUT_OF_MEMORY,
                      "rtcBuildBVH: Embree ran out of memory for the nodes (%zu particles)", n);
        goto done;
    }
    if (!root) {
        st = embree_failure(device, "rtcBuildBVH", n);
        goto done;
    }
    free(prims); /* Embree has its tree; its primitives are no longer needed */
    prims = NULL;
    /* A binary tree with leaves of >= 1 particle has at most 2n - 1 nodes. */
    if (root->parts != n || root->nodes > 2 * n - 1) {
        st = rbf_fail(RBF_ERR_BVH_BUILD, "Embree returned a tree with %u of %zu particles",
                      (unsigned)root->parts, n);
        goto done;
    }
    nodes = malloc(root->nodes * sizeof *nodes);
    if (!nodes) {
        st = rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate the %u BVH nodes of %zu particles",
                      (unsigned)root->nodes, n);
        goto done;
    }
    flatten_ctx c = {x, y, z, radius, radius_const, nodes, 0, 0, 0, order, 0, clustered ? &cl : NULL};
    int bad = 0;
    if (!rbf_bvh_flatten(&c, root, n, threads, &bad)) {
        st = rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate the BVH's subtree list (%zu particles)", n);
        goto done;
    }
    if (bad || c.placed != n) {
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
    rbf_bvh_free_clusters(&cl);
    if (bvh)
        rtcReleaseBVH(bvh);
    if (device && !dev)
        rtcReleaseDevice(device);
    else if (dev && st)
        rbf_bvh_device_release(dev); /* the next commit starts from a fresh device */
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
