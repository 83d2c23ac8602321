/* The scene handle: what the caller set (staged, caller's order) and what the
 * last commit made of it (particles in leaf order + BVH). */
#ifndef RBF_SCENE_H
#define RBF_SCENE_H
#include "bvh.h"
#include "particles.h"
#include "rbfvol.h"

struct rbf_scene {
    /* staged by the setters, in the caller's order (copies) */
    size_t n;
    float *xyz;
    float *radii;            /* NULL: radius_const */
    float *values;           /* NULL: value_const */
    uint32_t *fields;        /* NULL: one field */
    size_t radii_n, values_n, fields_n;
    float radius_const, value_const;
    uint32_t num_fields;
    rbf_bvh_quality quality;
    int max_leaf_size;
    /* made by commit */
    int committed;           /* 1 while nothing changed since the last commit */
    rbf_particles p;
    rbf_bvh bvh;
    double build_ms;
    unsigned builds;
};

#endif
