/* The flattening of Embree's tree into our depth-first node array: per node
 * the box of particle centres and the maximum radius, and the particles'
 * leaf order; subtrees below the top are flattened in parallel, each into
 * the slots its size reserves, so the array is the same on any number of
 * threads. */
#include <stdlib.h>
#include <string.h>

#include "runtime/workers.h"
#include "scene/bvh_build.h"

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

int rbf_bvh_flatten(flatten_ctx *c, const build_node *root, size_t n, int threads, int *bad)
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
