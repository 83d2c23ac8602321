/* Our compact BVH: a depth-first array of binary nodes built by Embree's
 * rtcBuildBVH. Each node keeps the box of the particle CENTRES below it and
 * their maximum radius, so sigma is applied at traversal time (box grown by
 * sigma * max_radius) and changing sigma never rebuilds. */
#ifndef RBF_BVH_H
#define RBF_BVH_H
#include <stddef.h>
#include <stdint.h>

#include "rbfvol.h"

typedef struct rbf_bvh_node {
    float lo[3];
    float max_radius;
    float hi[3];
    uint32_t count;   /* 0: inner node; else number of particles in the leaf */
    uint32_t index;   /* inner: index of the second child (first is this + 1);
                         leaf: first particle (particles are in leaf order) */
} rbf_bvh_node;

typedef struct rbf_bvh {
    rbf_bvh_node *nodes;
    size_t num_nodes, num_leaves, depth;
} rbf_bvh;

/* Builds the BVH over n particle centres with radii (radius NULL: radius_const)
 * on `threads` threads (0 = one per core; Embree's builder included). On
 * success *order holds, for each leaf slot, the index of the particle placed
 * there (the caller permutes its arrays with it). The nodes and the order are
 * the same whatever the thread count. */
rbf_status rbf_bvh_build(const float *x, const float *y, const float *z,
                         const float *radius, float radius_const, size_t n,
                         rbf_bvh_quality quality, int max_leaf_size, int threads,
                         rbf_bvh *out, uint32_t **order);
/* An Embree device kept from one build to the next (a scene keeps one from
 * its first commit to its release: lib/scene/scene.c), so that a commit does not
 * create a device and set up its tasking each time. Zeroed: no device yet.
 * A device belongs to one scene, and a scene is committed by one thread at a
 * time, so no lock is needed. */
typedef struct rbf_bvh_device {
    void *device; /* RTCDevice, NULL: none */
    int threads;  /* the thread count it was created for */
} rbf_bvh_device;

/* rbf_bvh_build on dev's device, made (or remade, for another thread count)
 * when it lacks one; dev NULL: a device for this build alone. */
rbf_status rbf_bvh_build_on(rbf_bvh_device *dev, const float *x, const float *y,
                            const float *z, const float *radius, float radius_const, size_t n,
                            rbf_bvh_quality quality, int max_leaf_size, int threads,
                            rbf_bvh *out, uint32_t **order);

/* Releases dev's device (if any) and zeroes dev. */
void rbf_bvh_device_release(rbf_bvh_device *dev);

void rbf_bvh_free(rbf_bvh *bvh);

#endif
