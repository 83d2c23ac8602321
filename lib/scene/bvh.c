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

typedef struct build_node {
    unsigned count;                 /* 0: inner; leaf: primitives */
    uint32_t nodes, parts;          /* of the subtree: our nodes and particles (set
                                       bottom-up, so the flattening can place
                                       subtrees before it has visited them) */
    struct build_node *child[2];
    unsigned prim[];                /* leaf: primitive ids */
} build_node;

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

/* bits of v (< 1024) spread to every third bit */
static uint32_t spread3(uint32_t v)
{
    v = (v | v << 16) & 0x030000FFu;
    v = (v | v << 8) & 0x0300F00Fu;
    v = (v | v << 4) & 0x030C30C3u;
    v = (v | v << 2) & 0x09249249u;
    return v;
}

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

/* The parallel passes of the Morton sort, over a fixed split of the particles
 * into chunks (rbf_chunk_count): every chunk's result lands where the
 * one-thread loop would put it, so the order is the same on any thread count. */
enum { DIGITS = 1024, SORT_GRAIN = 16384 };
typedef struct sort_job {
    const float *v[3], *radius;
    float radius_const;
    size_t n, chunks;
    float (*box)[6];            /* per chunk: lo, hi of the centres */
    float lo[3], scale[3];
    uint64_t *keys, *tmp;       /* code << 32 | particle */
    uint32_t (*hist)[DIGITS];   /* per chunk: digit counts, then scatter offsets */
    int shift;                  /* the pass's digit */
    clusters *cl;
} sort_job;

static void box_chunk(void *user, int c, int worker)
{
    (void)worker;
    sort_job *j = user;
    const size_t a = rbf_chunk_begin(j->n, j->chunks, (size_t)c),
                 b = rbf_chunk_begin(j->n, j->chunks, (size_t)c + 1);
    float *box = j->box[c];
    for (int d = 0; d < 3; ++d) {
        const float *v = j->v[d];
        float lo = v[a], hi = v[a];
        for (size_t i = a + 1; i < b; ++i) {
            lo = v[i] < lo ? v[i] : lo;
            hi = v[i] > hi ? v[i] : hi;
        }
        box[d] = lo;
        box[3 + d] = hi;
    }
}

/* Codes of the chunk's particles, and the chunk's counts of the first digit. */
static void code_chunk(void *user, int c, int worker)
{
    (void)worker;
    sort_job *j = user;
    const size_t a = rbf_chunk_begin(j->n, j->chunks, (size_t)c),
                 b = rbf_chunk_begin(j->n, j->chunks, (size_t)c + 1);
    uint32_t *count = j->hist[c];
    memset(count, 0, DIGITS * sizeof *count);
    for (size_t i = a; i < b; ++i) {
        uint32_t q[3];
        for (int d = 0; d < 3; ++d) {
            const float f = (j->v[d][i] - j->lo[d]) * j->scale[d];
            q[d] = f <= 0.0f ? 0u : (f >= 1023.0f ? 1023u : (uint32_t)f);
        }
        const uint32_t code = spread3(q[0]) << 2 | spread3(q[1]) << 1 | spread3(q[2]);
        j->keys[i] = (uint64_t)code << 32 | (uint64_t)i;
        ++count[code & (DIGITS - 1)];
    }
}

static void count_chunk(void *user, int c, int worker)
{
    (void)worker;
    sort_job *j = user;
    const size_t a = rbf_chunk_begin(j->n, j->chunks, (size_t)c),
                 b = rbf_chunk_begin(j->n, j->chunks, (size_t)c + 1);
    uint32_t *count = j->hist[c];
    memset(count, 0, DIGITS * sizeof *count);
    for (size_t i = a; i < b; ++i)
        ++count[j->keys[i] >> j->shift & (DIGITS - 1)];
}

/* Stable: chunk c's keys of digit d go after those of the chunks before it. */
static void scatter_chunk(void *user, int c, int worker)
{
    (void)worker;
    sort_job *j = user;
    const size_t a = rbf_chunk_begin(j->n, j->chunks, (size_t)c),
                 b = rbf_chunk_begin(j->n, j->chunks, (size_t)c + 1);
    uint32_t *at = j->hist[c];
    for (size_t i = a; i < b; ++i)
        j->tmp[at[j->keys[i] >> j->shift & (DIGITS - 1)]++] = j->keys[i];
}

static void gather_chunk(void *user, int c, int worker)
{
    (void)worker;
    sort_job *j = user;
    const size_t a = rbf_chunk_begin(j->n, j->chunks, (size_t)c),
                 b = rbf_chunk_begin(j->n, j->chunks, (size_t)c + 1);
    for (size_t k = a; k < b; ++k) {
        const uint32_t i = (uint32_t)j->keys[k];
        j->cl->sorted[k] = i;
        j->cl->xyzr[k][0] = j->v[0][i], j->cl->xyzr[k][1] = j->v[1][i];
        j->cl->xyzr[k][2] = j->v[2][i];
        j->cl->xyzr[k][3] = j->radius ? j->radius[i] : j->radius_const;
    }
}

/* Counts per (chunk, digit) -> where each chunk's first key of each digit goes. */
static void offsets(sort_job *j)
{
    uint32_t at = 0;
    for (int d = 0; d < DIGITS; ++d)
        for (size_t c = 0; c < j->chunks; ++c) {
            const uint32_t k = j->hist[c][d];
            j->hist[c][d] = at;
            at += k;
        }
}

static void free_clusters(clusters *cl)
{
    free(cl->sorted);
    free(cl->start);
    free(cl->xyzr);
    memset(cl, 0, sizeof *cl);
}

static int morton_clusters(const float *x, const float *y, const float *z, const float *radius,
                           float radius_const, size_t n, size_t size, int threads, clusters *cl)
{
    memset(cl, 0, sizeof *cl);
    cl->size = size;
    sort_job j = {{x, y, z}, radius, radius_const, n, rbf_chunk_count(n, SORT_GRAIN),
                  NULL, {0}, {0}, NULL, NULL, NULL, 0, cl};
    j.box = malloc(j.chunks * sizeof *j.box);
    j.hist = malloc(j.chunks * sizeof *j.hist);
    j.keys = malloc(n * sizeof *j.keys);
    j.tmp = malloc(n * sizeof *j.tmp);
    cl->sorted = malloc(n * sizeof *cl->sorted);
    cl->start = malloc((n + 1) * sizeof *cl->start);
    cl->xyzr = malloc(n * sizeof *cl->xyzr);
    int ok = j.box && j.hist && j.keys && j.tmp && cl->sorted && cl->start && cl->xyzr;
    if (ok) {
        const int rows = (int)j.chunks;
        rbf_workers_rows(rows, threads, RBF_CALLER_MXCSR, box_chunk, &j);
        float lo[3], hi[3];
        for (int d = 0; d < 3; ++d) {
            lo[d] = j.box[0][d], hi[d] = j.box[0][3 + d];
            for (size_t c = 1; c < j.chunks; ++c) {
                lo[d] = j.box[c][d] < lo[d] ? j.box[c][d] : lo[d];
                hi[d] = j.box[c][3 + d] > hi[d] ? j.box[c][3 + d] : hi[d];
            }
            j.lo[d] = lo[d];
            /* 1023.99 / extent, in double: the extent may be tiny */
            j.scale[d] = hi[d] > lo[d] ? (float)(1023.99 / ((double)hi[d] - lo[d])) : 0.0f;
        }
        rbf_workers_rows(rows, threads, RBF_CALLER_MXCSR, code_chunk, &j);
        for (int pass = 0; pass < 3; ++pass) {
            j.shift = 32 + 10 * pass;
            if (pass > 0)
                rbf_workers_rows(rows, threads, RBF_CALLER_MXCSR, count_chunk, &j);
            offsets(&j);
            rbf_workers_rows(rows, threads, RBF_CALLER_MXCSR, scatter_chunk, &j);
            uint64_t *t = j.keys;
            j.keys = j.tmp;
            j.tmp = t;
        }
        free(j.tmp); /* before the gather's arrays are touched: a lower peak */
        j.tmp = NULL;
        rbf_workers_rows(rows, threads, RBF_CALLER_MXCSR, gather_chunk, &j);
        cut(j.keys, 0, n, 29, cl);
        cl->start[cl->count] = (uint32_t)n;
    }
    free(j.box);
    free(j.hist);
    free(j.keys);
    free(j.tmp);
    if (!ok)
        free_clusters(cl);
    return ok;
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

typedef struct flatten_ctx {
    const float *x, *y, *z, *radius;
    float radius_const;
    rbf_bvh_node *nodes;
    size_t num_nodes, num_leaves, depth;
    uint32_t *order;
    size_t placed;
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

/* An inner node's box and radius from its two children (done). */
static void join(rbf_bvh_node *nodes, size_t me)
{
    rbf_bvh_node *n = &nodes[me];
    const rbf_bvh_node *l = &nodes[me + 1], *r = &nodes[n->index];
    for (int a = 0; a < 3; ++a) {
        n->lo[a] = l->lo[a] < r->lo[a] ? l->lo[a] : r->lo[a];
        n->hi[a] = l->hi[a] > r->hi[a] ? l->hi[a] : r->hi[a];
    }
    n->max_radius = l->max_radius > r->max_radius ? l->max_radius : r->max_radius;
    n->count = 0;
}

/* Depth-first: node b at c->num_nodes, its particles from c->placed. */
static void flatten(flatten_ctx *c, const build_node *b, size_t depth)
{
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
    n->index = (uint32_t)c->num_nodes;
    flatten(c, b->child[1], depth + 1);
    join(c->nodes, me);
}

/* Parallel flattening: the nodes above subtrees of at most `grain` particles
 * are laid out first (a subtree's place follows from the sizes of those
 * before it), then the subtrees are flattened in parallel, then the boxes of
 * the nodes above them are joined bottom-up. The array is what the one-thread
 * depth-first walk writes. */
typedef struct flat_task {
    const build_node *b;
    size_t node, placed, depth;
} flat_task;

typedef struct flat_job {
    flatten_ctx base;
    size_t grain;
    flat_task *tasks, *top; /* subtrees; nodes above them (depth-first order) */
    size_t num_tasks, num_top, cap_tasks, cap_top;
    size_t *leaves, *depth; /* per task */
    int bad, nomem;
} flat_job;

static void push(flat_task **a, size_t *len, size_t *cap, flat_task t, int *nomem)
{
    if (*len == *cap) {
        const size_t c = *cap ? 2 * *cap : 64;
        flat_task *g = realloc(*a, c * sizeof *g);
        if (!g) {
            *nomem = 1;
            return;
        }
        *a = g;
        *cap = c;
    }
    (*a)[(*len)++] = t;
}

static void split_top(flat_job *j, const build_node *b, size_t node, size_t placed, size_t depth)
{
    const flat_task t = {b, node, placed, depth};
    if (j->nomem)
        return;
    if (b->count || b->parts <= j->grain) {
        push(&j->tasks, &j->num_tasks, &j->cap_tasks, t, &j->nomem);
        return;
    }
    push(&j->top, &j->num_top, &j->cap_top, t, &j->nomem);
    const build_node *l = b->child[0];
    j->base.nodes[node].index = (uint32_t)(node + 1 + l->nodes);
    split_top(j, l, node + 1, placed, depth + 1);
    split_top(j, b->child[1], node + 1 + l->nodes, placed + l->parts, depth + 1);
}

static void flatten_task(void *user, int i, int worker)
{
    (void)worker;
    flat_job *j = user;
    const flat_task *t = &j->tasks[i];
    flatten_ctx c = j->base;
    c.num_nodes = t->node;
    c.placed = t->placed;
    c.num_leaves = 0;
    c.depth = 0;
    flatten(&c, t->b, t->depth);
    j->leaves[i] = c.num_leaves;
    j->depth[i] = c.depth;
    if (c.num_nodes != t->node + t->b->nodes || c.placed != t->placed + t->b->parts)
        __atomic_store_n(&j->bad, 1, __ATOMIC_RELAXED);
}

/* 0: out of memory; the tree is in c (nodes, leaves, depth) with c->placed
 * particles placed, or *bad set when Embree's sizes did not add up. */
static int flatten_parallel(flatten_ctx *c, const build_node *root, size_t n, int threads,
                            int *bad)
{
    flat_job j;
    memset(&j, 0, sizeof j);
    j.base = *c;
    j.grain = n / 64 > 4096 ? n / 64 : 4096;
    split_top(&j, root, 0, 0, 1);
    j.leaves = malloc((j.num_tasks + 1) * sizeof *j.leaves);
    j.depth = malloc((j.num_tasks + 1) * sizeof *j.depth);
    const int ok = !j.nomem && j.leaves && j.depth;
    if (ok) {
        rbf_workers_rows((int)j.num_tasks, threads, RBF_CALLER_MXCSR, flatten_task, &j);
        for (size_t i = j.num_top; i-- > 0;)
            join(c->nodes, j.top[i].node);
        c->num_nodes = root->nodes;
        c->placed = root->parts;
        c->num_leaves = 0;
        c->depth = 0;
        for (size_t i = 0; i < j.num_tasks; ++i) {
            c->num_leaves += j.leaves[i];
            c->depth = j.depth[i] > c->depth ? j.depth[i] : c->depth;
        }
        for (size_t i = 0; i < j.num_top; ++i)
            c->depth = j.top[i].depth > c->depth ? j.top[i].depth : c->depth;
        *bad = j.bad;
    }
    free(j.tasks);
    free(j.top);
    free(j.leaves);
    free(j.depth);
    return ok;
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
    if (clustered && !morton_clusters(x, y, z, radius, radius_const, n, csize, threads, &cl))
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
        free(prims); free(order); free_clusters(&cl);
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
    if (!flatten_parallel(&c, root, n, threads, &bad)) {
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
    free_clusters(&cl);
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
