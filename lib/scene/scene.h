/* The scene handle: what the caller set (staged, caller's order) and what the
 * last commit made of it (particles in leaf order + BVH). */
#ifndef RBF_SCENE_H
#define RBF_SCENE_H
#include "scene/bvh.h"
#include "scene/particles.h"
#include "rbfvol.h"

struct rbf_scene {
    /* staged by the setters, in the caller's order (copies) */
    size_t n;
    float *xyz;              /* positions as floats, or */
    double *xyz_d;           /* as doubles (exactly one of the two is set) */
    float *radii;            /* NULL: radius_const */
    float *values;           /* NULL: value_const */
    uint32_t *fields;        /* NULL: one field */
    float *attribute;        /* NULL: none */
    size_t radii_n, values_n, fields_n, attribute_n;
    float radius_const, value_const;
    uint32_t num_fields;
    rbf_bvh_quality quality;
    int max_leaf_size;
    int build_threads;       /* commit's threads, 0 = one per core */
    int keep_staged;         /* 0: commit frees the staged copies */
    int fixed_center;        /* 1: commit centres on `center` (rbf_scene_set_center) */
    double center[3];
    unsigned dropped;        /* DROPPED_* bits: staged arrays freed by a commit and
                                not set again since (commit refuses until they are) */
    /* made by commit */
    int committed;           /* 1 while nothing changed since the last commit */
    rbf_particles p;
    rbf_bvh bvh;
    rbf_bvh_device device;   /* Embree's, from the first commit to rbf_scene_release */
    double abs_value_sum;    /* sum_i |k_i| of the committed particles */
    double abs_column_sum;   /* sum_i |k_i| r_i of the committed particles */
    double build_ms;
    unsigned builds;
};

enum { DROPPED_POSITIONS = 1, DROPPED_RADII = 2, DROPPED_VALUES = 4, DROPPED_FIELDS = 8 };

/* Refuses (NULL) sizes whose byte count would overflow size_t, and 0. */
void *rbf_scene_alloc_array(size_t n, size_t elem);
/* Frees what the last commit made; the scene is then not committed. */
void rbf_scene_free_committed(rbf_scene *s);

/* kappa * sum |k_i| <= RBF_FIELD_MAX (after commit), or why not. */
rbf_status rbf_scene_check_kappa(const rbf_scene *scene, float kappa);
/* The projection's range (after commit): kappa * kernel_scale * sum |k_i| <=
 * RBF_FIELD_MAX and kappa * kernel_scale * sqrt(2 pi) * sum |k_i| r_i <=
 * RBF_COLUMN_MAX, or why not (kernel_scale: rbf_kernel_shape's scale). */
rbf_status rbf_scene_check_column(const rbf_scene *scene, float kappa, double kernel_scale);

#endif
