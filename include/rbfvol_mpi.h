/* rbfvol_mpi: data-parallel rendering of one scene spread over the ranks of an
 * MPI job (C99, MPI-3). docs/distributed.md, "Running under MPI", documents it.
 *
 * Space is cut into one convex brick per rank (a k-d partition); each rank
 * holds the particles of its brick plus ghosts (every particle whose support
 * sigma * r_i reaches the brick), renders its brick's share of every ray with
 * rbf_render_brick, and the shares are composited front to back by MPI's own
 * collectives with a non-commutative "over" operator on a communicator put in
 * the view's visibility order. The image on the root rank equals rbf_render of
 * the whole scene to float rounding (alpha_ext = 1, continuous transfer
 * functions; within 1 - alpha_ext with early termination).
 *
 * Every function here is collective over the communicator: every rank calls it
 * with the same communicator. A rank that fails (bad input, out of memory, a
 * render error) makes every rank return the same status and the message
 * "rank R: ..." of the lowest failing rank; none waits for the others forever.
 * Call MPI from one thread (MPI_THREAD_FUNNELED is enough); rbfvol's own render
 * threads (params.threads) run inside each rank. MPI errors themselves follow
 * the communicator's error handler (by default they abort the job). */
#ifndef RBFVOL_MPI_H
#define RBFVOL_MPI_H

#include <mpi.h>

#include "rbfvol.h"

#if defined(__GNUC__) /* exported from the shared library, as in rbfvol.h */
#pragma GCC visibility push(default)
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* One rank's particles as the application holds them (any initial
 * distribution: a file slice, a simulation's block, nothing). Borrowed for the
 * duration of the call. Arrays of length n; NULL takes the constant. */
typedef struct rbf_mpi_particles {
    size_t n;                   /* may be 0 on any rank (not on all) */
    const double *xyz;          /* 3n, world coordinates */
    const float *radii;         /* NULL: `radius` for all */
    float radius;               /* default 1 */
    const float *values;        /* NULL: `value` for all */
    float value;                /* default 1 */
    const uint32_t *field_ids;  /* NULL: field 0 for all */
    uint32_t num_fields;        /* default 1; the same on every rank */
    const float *attribute;     /* NULL: none; given on every rank or on none */
} rbf_mpi_particles;

/* An empty set (n = 0) with the defaults above. */
rbf_mpi_particles rbf_mpi_particles_default(void);

/* How the bricks are balanced. */
typedef enum rbf_mpi_weighting {
    RBF_MPI_WEIGHT_COST = 0, /* r_i^3: proportional to the kernel evaluations (default) */
    RBF_MPI_WEIGHT_COUNT     /* 1 per particle */
} rbf_mpi_weighting;

typedef struct rbf_mpi_decompose_options {
    rbf_mpi_weighting weighting;
    float sigma;          /* ghost width in radii: the largest params.sigma any render of
                             this decomposition will use (default 2; rbf_mpi_render refuses
                             a larger one) */
    size_t sample_size;   /* particles the splitter sees, gathered on rank 0 (default
                             2^20, >= 1: 32 bytes each); all of them when there are fewer */
    int build_threads;    /* rbf_scene_set_build_threads of the local scene (0: all cores) */
    rbf_bvh_quality bvh_quality; /* rbf_scene_set_bvh_options (default RBF_BVH_MEDIUM) */
    int max_leaf_size;    /* 1..32 (default 32) */
    int ghosts;           /* 1 (default): copy ghosts; 0: owned particles only, for
                             rbf_mpi_render_projection (rbf_mpi_render refuses such a domain) */
} rbf_mpi_decompose_options;

rbf_mpi_decompose_options rbf_mpi_decompose_options_default(void);

/* The bricks, this rank's brick and the caches of rbf_mpi_render (the ordered
 * communicator, the image buffers). Brick b belongs to rank b of comm. */
typedef struct rbf_mpi_domain rbf_mpi_domain;

typedef struct rbf_mpi_domain_info {
    int num_bricks;          /* = ranks */
    int brick;               /* this rank's = its rank */
    rbf_box box;             /* this rank's brick (outer faces at the data's bounds) */
    rbf_box bounds;          /* the box of every particle centre, all ranks */
    size_t owned, ghosts;    /* this rank's particles (0 for a domain from boxes) */
    unsigned long long total;/* owned particles over all ranks */
    float sigma;             /* ghost width in radii (+inf for a domain from boxes) */
} rbf_mpi_domain_info;

/* Collective. Redistributes the ranks' particles into one brick per rank:
 * allreduces the bounds, cuts them by the core's weighted bisection
 * (rbf_kdtree_build) on a sample gathered on rank 0 and broadcasts the bricks,
 * moves every particle to the rank of its brick and copies it as a ghost to
 * every other brick its support opt->sigma * r_i reaches (one MPI_Alltoallv),
 * and commits the local scene: the owned particles first, then the ghosts.
 * *local_scene is NULL on a rank whose brick received no particle at all
 * (rbf_mpi_render accepts that). opt may be NULL (defaults). Deterministic: the
 * same inputs on the same number of ranks give the same bricks and scenes. */
rbf_status rbf_mpi_decompose(MPI_Comm comm, const rbf_mpi_particles *local,
                             const rbf_mpi_decompose_options *opt, rbf_scene **local_scene,
                             rbf_mpi_domain **domain);

/* Collective. For an application that already holds a k-d decomposition: each
 * rank passes its own brick, and its local scene (for rbf_mpi_render) must hold
 * its brick's particles plus every particle whose support reaches the brick,
 * and should be centred on one point common to all ranks (rbf_scene_set_center,
 * e.g. the middle of rbf_mpi_domain_info.bounds) so that the ranks round as one
 * process. The boxes must cover every particle centre; faces on the outside of
 * their union are pushed out to the ray extent when rendering. Boxes that are
 * not a k-d partition (overlap, gap, no axis-aligned cut) are
 * refused on every rank with the core's message (rbf_kdtree_from_boxes). */
rbf_status rbf_mpi_domain_from_boxes(MPI_Comm comm, const rbf_box *my_brick,
                                     rbf_mpi_domain **domain);

void rbf_mpi_domain_release(rbf_mpi_domain *domain); /* NULL is a no-op; not collective */
rbf_status rbf_mpi_domain_get_info(const rbf_mpi_domain *domain, rbf_mpi_domain_info *info);

/* How the ranks' images are composited (docs/distributed.md says which
 * algorithm Open MPI and MPICH run for each and how to choose). */
typedef enum rbf_compositor {
    RBF_COMPOSITE_REDUCE = 0,     /* MPI_Reduce with the over operator (default) */
    RBF_COMPOSITE_REDUCE_SCATTER  /* MPI_Reduce_scatter_block of bands, MPI_Gather to root */
} rbf_compositor;

/* Per-frame figures: this rank's, and the max and mean over the ranks. */
typedef struct rbf_mpi_stats {
    rbf_render_stats local;           /* this rank's rbf_render_brick */
    double render_ms, render_ms_max, render_ms_mean;       /* wall time of the brick */
    double render_cpu_ms, render_cpu_ms_max, render_cpu_ms_mean; /* its CPU time (the
                                         rank's process: every render thread) */
    double composite_ms;              /* wall time of the composite on this rank */
    unsigned long long evaluations_max, evaluations_sum; /* with params.count_work */
    int order_changed;                /* 1: the visibility order changed, the ordered
                                         communicator was rebuilt */
} rbf_mpi_stats;

/* Collective. Renders the scene spread over the domain's ranks; the image
 * lands in fb on `root` (fb is ignored elsewhere and may be NULL there), as
 * rbf_render would give it for the whole scene (background not blended).
 * camera, tfns, params, compositor and root must be the same on every rank:
 * checked by hashing them (one allreduce), and a difference fails on every
 * rank with a message naming what differs ("camera", "transfer functions",
 * "render parameters", "root or compositor"). local_scene may be NULL on a rank
 * whose brick holds no particle. Refused: params.target_error (its pilot
 * renders would plan per rank: plan once with rbf_plan_target_error on a
 * representative scene and pass the result), params.sigma above the
 * decomposition's sigma (ghosts would be missing). stats may be NULL. */
rbf_status rbf_mpi_render(MPI_Comm comm, rbf_mpi_domain *domain, const rbf_scene *local_scene,
                          const rbf_camera *camera, const rbf_tfn *tfns, int num_tfns,
                          const rbf_render_params *params, rbf_compositor compositor, int root,
                          rbf_framebuffer *fb, rbf_mpi_stats *stats);

/* Collective. Projection mode (rbf_render_projection) over the ranks: each rank
 * projects its owned particles (a decomposition with options.ghosts = 0: a
 * particle counted twice would add twice) and MPI_Reduce with MPI_SUM adds the
 * column densities on `root` into out (width * height * num_fields floats, as
 * rbf_render_projection; ignored elsewhere). Equal to rbf_render_projection of
 * the whole scene to float rounding. camera, params, num_fields and root must
 * agree on every rank (checked as in rbf_mpi_render). */
rbf_status rbf_mpi_render_projection(MPI_Comm comm, rbf_mpi_domain *domain,
                                     const rbf_scene *local_scene, const rbf_camera *camera,
                                     uint32_t num_fields, const rbf_render_params *params,
                                     int root, float *out);

/* Collective: every rank returns the lowest failing rank's status, and its
 * message prefixed "rank R: " (RBF_OK on all if none failed). For callers'
 * own steps between the calls above (reading a file slice, say). */
rbf_status rbf_mpi_agree(MPI_Comm comm, rbf_status local);

/* The premultiplied over operator as an MPI reduction on 4-float pixels
 * (MPI_Op_create(..., commute = 0, ...)): in rank order, lower ranks in front.
 * Created on first use, freed at MPI_Finalize; for applications that composite
 * their own buffers the way rbf_mpi_render does. */
rbf_status rbf_mpi_over_op(MPI_Op *op, MPI_Datatype *pixel);

#ifdef __cplusplus
}
#endif

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif

#endif
