/* What the files of librbfvol_mpi share: the domain's fields and the helpers
 * one file defines for the others. Not installed. */
#ifndef RBF_MPI_INTERNAL_H
#define RBF_MPI_INTERNAL_H
#include "rbfvol_mpi.h"

struct rbf_mpi_domain {
    MPI_Comm comm;          /* a duplicate of the caller's: our traffic never meets theirs */
    int rank, size;
    rbf_kdtree *tree;       /* the bricks; brick b is rank b's */
    rbf_box box, bounds;
    size_t owned, ghosts;
    unsigned long long total;
    float sigma;
    /* rbf_mpi_render's caches */
    int *order;             /* the visibility order the ordered communicator was made for */
    MPI_Comm ordered;       /* ranks front to back; MPI_COMM_NULL until the first frame */
    rbf_framebuffer *image; /* this rank's brick image off the root */
    float *bands;           /* REDUCE_SCATTER's padded image and band */
    size_t bands_pixels;
};

/* One particle on its way to a brick (MPI_Alltoallv moves these as bytes:
 * the ranks are assumed to share one binary layout). */
typedef struct rbf_mpi_record {
    double xyz[3];
    float radius, value, attribute;
    uint32_t field;
    uint32_t ghost; /* 1: a copy for a brick its support reaches, 0: the owner's */
} rbf_mpi_record;

/* What rbf_mpi_decompose found the same on every rank. */
typedef struct rbf_mpi_global {
    unsigned long long total;  /* particles */
    uint32_t num_fields;
    int has_attribute;
    int per_particle_radius, per_particle_value; /* else one value on every rank: */
    float radius, value;
    rbf_box bounds;            /* of the particle centres */
} rbf_mpi_global;

/* The bricks for these particles, identical on every rank: a sample gathered on
 * rank 0, rbf_kdtree_build there, the boxes broadcast, rbf_kdtree_from_boxes on
 * every rank. Collective. */
rbf_status rbf_mpi_split_bricks(MPI_Comm comm, const rbf_mpi_particles *local,
                                const rbf_mpi_decompose_options *opt, const rbf_mpi_global *g,
                                rbf_kdtree **tree);

/* Sends every particle to its brick's rank and copies it to every brick its
 * support opt->sigma * r reaches; *recv (owned and ghosts, by source rank) and
 * *count are what this rank received. Collective. */
rbf_status rbf_mpi_exchange(MPI_Comm comm, const rbf_mpi_particles *local, const rbf_mpi_global *g,
                            const rbf_kdtree *tree, float sigma, rbf_mpi_record **recv,
                            size_t *count);

/* The committed scene of received particles, owned ones first; NULL (and RBF_OK)
 * when count is 0. Local. */
rbf_status rbf_mpi_local_scene(rbf_mpi_record *recv, size_t count, const rbf_mpi_global *g,
                               const rbf_mpi_decompose_options *opt, rbf_scene **out,
                               size_t *owned);

/* A domain for tree on a duplicate of comm, or NULL (out of memory, with the message set). */
rbf_mpi_domain *rbf_mpi_domain_new(MPI_Comm comm, rbf_kdtree *tree);

/* The ordered communicator for this order (cached in d while it is unchanged);
 * *changed = 1 when it was rebuilt. Collective. */
rbf_status rbf_mpi_ordered_comm(rbf_mpi_domain *d, const int *order, int *changed);

#define RBF_MPI_PARAM_PARTS 64
/* 0 when every rank's hashes are equal, else 1 + the index of the first one
 * that differs (at most RBF_MPI_PARAM_PARTS hashes). Collective. */
int rbf_mpi_hashes_differ(MPI_Comm comm, const unsigned long long *hashes, int count);

/* Hashes of what must agree on every rank: the camera, the transfer functions,
 * and the render parameters part by part (names[i] names part i; returns the
 * number of parts). */
unsigned long long rbf_mpi_hash_camera(const rbf_camera *camera);
unsigned long long rbf_mpi_hash_tfns(const rbf_tfn *tfns, int num_tfns);
int rbf_mpi_hash_param_parts(const rbf_render_params *params, uint32_t num_fields,
                             unsigned long long *parts, const char **names);

/* Composites this rank's image (pixels 4 floats each, `image` may be
 * overwritten) on the ordered communicator into `out` on its rank
 * `ordered_root`. Collective. */
rbf_status rbf_mpi_composite(rbf_mpi_domain *d, rbf_compositor how, int ordered_root,
                             float *image, size_t pixels, float *out);
#endif
