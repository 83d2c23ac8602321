/* What the BVH build's three files share (lib/scene/bvh.c drives Embree,
 * bvh_morton.c makes medium quality's clusters, bvh_flatten.c turns
 * Embree's tree into our node array). */
#ifndef RBF_BVH_BUILD_H
#define RBF_BVH_BUILD_H
#include <stddef.h>
#include <stdint.h>

#include "scene/bvh.h"

/* A node of the tree Embree's callbacks build. */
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

/* Sorts the n particles into Morton clusters of at most `size` (threads as
 * rbf_bvh_build's): 0 when out of memory. */
int rbf_bvh_morton_clusters(const float *x, const float *y, const float *z, const float *radius,
                            float radius_const, size_t n, size_t size, int threads, clusters *cl);
void rbf_bvh_free_clusters(clusters *cl);

/* The flattening's state: the particles, the node array it fills, the leaf
 * order. */
typedef struct flatten_ctx {
    const float *x, *y, *z, *radius;
    float radius_const;
    rbf_bvh_node *nodes;
    size_t num_nodes, num_leaves, depth;
    uint32_t *order;
    size_t placed;
    const clusters *cl; /* medium: leaves hold clusters */
} flatten_ctx;

/* Flattens Embree's tree from root (n particles) into c on `threads`: 0 when
 * out of memory; else the tree is in c (nodes, leaves, depth) with c->placed
 * particles placed, or *bad set when Embree's sizes did not add up. */
int rbf_bvh_flatten(flatten_ctx *c, const build_node *root, size_t n, int threads, int *bad);

#endif
