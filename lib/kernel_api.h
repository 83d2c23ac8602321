/* The kernel<->core contract: what the ISA-independent renderer hands a
 * kernel, and what a backend (simd/kernel_<isa>.c) exports. Nothing here
 * depends on the ISA. It belongs to the core: simd/ finds it through the
 * include path and includes nothing else of lib/ directly. */
#ifndef RBF_KERNEL_API_H
#define RBF_KERNEL_API_H
#include <stddef.h>
#include <stdint.h>

#include "bvh.h"
#include "camera.h"
#include "particles.h"
#include "tfn.h"

/* One ray, set up in double and rounded, identical for every backend. klo and
 * khi bound its sample indices: sample k (t = (k + 0.5) dt) is taken iff
 * klo <= k < khi; klo = khi = 0 for a ray that misses the volume. */
typedef struct rbf_ray {
    float o[3], d[3], inv_d[3];
    float klo, khi;
    /* sample k's position times table_scale, (base_hi + base_lo) + k (step_hi +
     * step_lo): split from double, so that it is exact to about one float ulp
     * of the position itself, whatever o, d and t */
    float base_hi[3], base_lo[3], step_hi[3], step_lo[3];
} rbf_ray;

/* The variant descriptor: which compile-time specialisation of the kernel a
 * frame runs, one bit per feature it may need; its value indexes
 * rbf_backend.tiles. The core picks it per frame (lib/dispatch.c,
 * rbf_frame_variant); every backend compiles each entry of RBF_VARIANTS. A
 * new feature takes the next bit: here, in rbf_frame_variant and
 * rbf_variant_name, and where simd/kernel/ tests it. */
typedef unsigned rbf_variant;
#define RBF_VARIANT_EXP_FAST 1u    /* exp2 by the degree-3 polynomial */
#define RBF_VARIANT_MULTI_FIELD 2u /* more than one field */
#define RBF_VARIANT_PER_RADIUS 4u  /* one radius per particle (else one for all) */
#define RBF_VARIANT_COUNT 8
#define RBF_VARIANTS(X) X(0) X(1) X(2) X(3) X(4) X(5) X(6) X(7)

typedef struct rbf_frame {
    const rbf_particles *p;
    const rbf_bvh_node *nodes;
    int width, height;
    rbf_view view;               /* camera, scene-relative */
    double box_lo[3], box_hi[3]; /* sigma-expanded box, scene-relative */
    float dt, inv_dt, sigma, kappa, alpha_ext; /* kappa: times the kernel's peak scale */
    float kernel_offset;         /* subtracted from each exp term: e^(-sigma^2/2) for the smooth
                                    kernel, 0 for the Gaussian (lib/kernel_shape.h) */
    float sigma2_eff;            /* sigma^2, capped where exp2 would underflow */
    float table_scale;           /* one radius: sqrt(log2(e) / 2 r^2), else 1 */
    int K;                       /* samples per ray per pass */
    int num_fields;
    const rbf_tfn_table *tfn;    /* one per field */
    int transparent_at_zero;     /* every field: A(0) == 0 */
    int exp_mode;                /* rbf_exp_mode */
    int count_work;              /* count evaluations, slots, particles (traced runs: always) */
    float *rgba;                 /* width * height * 4 */
} rbf_frame;

typedef struct rbf_counters {
    uint64_t samples, evaluations, slots, rows_reached, particles, nodes, passes;
} rbf_counters;

/* Optional observer of one packet's traversal, for the tests. */
typedef struct rbf_trace {
    void *user;
    /* a pass starts: window [kw, kw + K); lanes' rays (NULL-free arrays) */
    void (*pass)(void *user, int kw, int K, int lanes, const rbf_ray *rays, const int *active);
    void (*node)(void *user, uint32_t node);
    void (*particle)(void *user, uint32_t particle);
} rbf_trace;

/* Renders pixels [x0, x1) x [y0, y1) (packet-aligned by the caller or not).
 * scratch: rbf_kernel_scratch_floats() floats, 64-byte aligned. */
typedef void (*rbf_tile_fn)(const rbf_frame *f, int x0, int y0, int x1, int y1, float *scratch,
                            rbf_counters *counters, const rbf_trace *trace);

typedef struct rbf_backend {
    int isa;                 /* rbf_isa */
    int lanes, packet_w, packet_h;
    rbf_tile_fn tiles[RBF_VARIANT_COUNT]; /* indexed by rbf_variant */
    /* out[i] = 2^in[i] with this backend's exp2 (underflow -> 0); for tests */
    void (*exp2_array)(const float *in, float *out, size_t n, int fast);
    /* The bare kernel, no traversal: adds `particles` Gaussians one at a time
     * into a block of `rows` x lanes samples (L1-resident, 64-byte aligned),
     * with the inner loop of the renderer (exp_mode: rbf_exp_mode). Returns
     * lane-sample slots computed. */
    uint64_t (*kernel_block)(float *block, int rows, int particles, int exp_mode);
} rbf_backend;

/* Packets per group (2 x 2) that share one traversal and leaf filter;
 * candidates of the group's filter and survivors of a packet's filter held
 * per flush; (row, particle) jobs per kernel run (>= the largest K), written
 * in chunks of RBF_JOB_CHUNK. */
#define RBF_GROUP 4
#define RBF_CANDIDATES_MAX 2048
#define RBF_SURVIVORS_MAX 512
#define RBF_JOBS_MAX 4096
#define RBF_JOB_CHUNK 16

static inline size_t rbf_kernel_scratch_floats(int K, int num_fields, int lanes)
{
    /* per packet of the group: the sample buffer (K rows per field) and the
     * window's x, y, z positions; then 11 survivor arrays, 2 job arrays and 8
     * candidate arrays (simd/kernel/lists_tpl.h, lists_init) */
    return RBF_GROUP * ((size_t)K * (size_t)num_fields * (size_t)lanes + 3 * (size_t)K * (size_t)lanes) +
           11 * (RBF_SURVIVORS_MAX + 64) + 2 * (RBF_JOBS_MAX + RBF_JOB_CHUNK + 64) +
           8 * (RBF_CANDIDATES_MAX + 64) + 64;
}

/* Shared, ISA-independent ray set-up (lib/rays.c). */
void rbf_ray_setup(const rbf_frame *f, int i, int j, rbf_ray *ray);

extern const rbf_backend rbf_backend_scalar;
extern const rbf_backend rbf_backend_sse;
extern const rbf_backend rbf_backend_avx2;
extern const rbf_backend rbf_backend_avx512;

#endif
