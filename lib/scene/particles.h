/* The committed particle arrays, in BVH leaf order, positions relative to the
 * scene centre (so data far from the origin keeps float precision). Constant
 * attributes are not expanded into arrays: a scene with one radius, one value
 * and one field carries only positions. */
#ifndef RBF_PARTICLES_H
#define RBF_PARTICLES_H
#include <stddef.h>
#include <stdint.h>

/* Arrays are padded by this many zero elements past n (one widest vector). */
#define RBF_PARTICLE_PAD 16

typedef struct rbf_particles {
    size_t n;
    float *x, *y, *z;     /* relative to center */
    float *radius;        /* NULL: radius_const for all */
    float *value;         /* NULL: value_const for all */
    uint32_t *field;      /* NULL: field 0 for all */
    float *attribute;     /* NULL: none (rbf_scene_set_attribute) */
    float radius_const, value_const;
    uint32_t num_fields;
    float max_radius;
    double center[3];
    float lo[3], hi[3];   /* box of the relative centres */
} rbf_particles;

#endif
