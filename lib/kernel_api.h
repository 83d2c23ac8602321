/* The kernel<->core contract: what the ISA-independent renderer hands a
 * kernel, and what a backend (simd/kernel_<isa>.c) exports. Nothing here
 * depends on the ISA. It belongs to the core: simd/ finds it through the
 * include path and includes nothing else of lib/ directly. */
#ifndef RBF_KERNEL_API_H
#define RBF_KERNEL_API_H
#include <stddef.h>
#include <stdint.h>

#include "scene/bvh.h"
#include "camera/camera.h"
#include "scene/particles.h"
#include "frame/steps.h"
#include "frame/tfn.h"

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
 * rbf_backend.tiles. The core picks it per frame (lib/backend/dispatch.c,
 * rbf_frame_variant); every backend compiles each entry of RBF_VARIANTS. A
 * new feature takes the next bit: here, in rbf_frame_variant and
 * rbf_variant_name, and where simd/kernel/ tests it. */
typedef unsigned rbf_variant;
#define RBF_VARIANT_MULTI_FIELD 1u /* more than one field */
#define RBF_VARIANT_PER_RADIUS 2u  /* one radius per particle (else one for all) */
#define RBF_VARIANT_LIT 4u         /* shading: gradient sums, Blinn-Phong */
#define RBF_VARIANT_ATTRIBUTE 8u   /* colour by the kernel-weighted attribute */
#define RBF_VARIANT_COUNT 16
#define RBF_VARIANTS(X) X(0) X(1) X(2) X(3) X(4) X(5) X(6) X(7) X(8) X(9) X(10) X(11) \
    X(12) X(13) X(14) X(15)
/* The exp mode (rbf_frame.exp_mode) is not a variant: the kernel branches on
 * it once per batch of jobs (simd/kernel/eval_tpl.h). */

/* Scene fields beyond which the field table of a frame does not go (the
 * scene's own limit, rbf_scene_set_fields). */
#define RBF_FIELDS_MAX 64
#define RBF_FIELD_HIDDEN 0xFFFFFFFFu

/* rbf_render_brick's clip (lib/bricks/brick_render.c): every ray keeps only its
 * share of the brick, from the world-space ray of `view` so that the bricks
 * of a partition agree bit for bit on each shared plane (lib/frame/rays.c,
 * rbf_ray_brick_range). */
typedef struct rbf_brick_clip {
    rbf_view view;               /* the caller's camera, world coordinates */
    double lo[3], hi[3];         /* the brick, world */
    double ext_lo[3], ext_hi[3]; /* the global ray extent, world */
} rbf_brick_clip;

typedef struct rbf_frame {
    const rbf_particles *p;
    const rbf_bvh_node *nodes;
    int width, height;
    rbf_view view;               /* camera, scene-relative */
    double box_lo[3], box_hi[3]; /* sigma-expanded box, scene-relative */
    float dt, inv_dt, sigma, kappa, alpha_ext; /* kappa: times the kernel's peak scale */
    float kernel_offset;         /* subtracted from each exp term: e^(-sigma^2/2) for the smooth
                                    kernel, 0 for the Gaussian (lib/frame/kernel_shape.h) */
    float sigma2_eff;            /* sigma^2, capped where exp2 would underflow */
    float table_scale;           /* one radius: sqrt(log2(e) / 2 r^2), else 1 */
    int K;                       /* samples per ray per pass */
    int num_fields;              /* fields shown (buffered): the visible ones */
    const rbf_tfn_table *tfn;    /* one per shown field */
    int field_subset;            /* some scene field is hidden */
    uint32_t field_slot[RBF_FIELDS_MAX]; /* scene field -> shown field, or RBF_FIELD_HIDDEN */
    int channels;                /* sums per shown field: Phi, then grad (3, lit), attribute */
    int transparent_at_zero;     /* every shown field: A(0) == 0 */
    /* shading (rbf_render_params.lighting) */
    int lighting;
    float light[3];              /* unit, towards the light */
    float ambient, diffuse, specular;
    int shininess;
    float grad_scale;            /* grad Phi = -grad_scale * (the gradient sum) */
    float unlit_ratio;           /* unlit where |grad Phi| <= unlit_ratio |Phi| */
    const rbf_tfn_table *attribute_map; /* colour by attribute, or NULL */
    /* opaque spheres (rbf_render_params.sphere_scale > 0): the light above is
     * filled for them whether or not the volume is lit */
    int spheres;
    float sphere_scale;          /* sphere i has radius sphere_scale * r_i */
    float sphere_tmin;           /* ray t (from the ray's moved origin) of the eye */
    uint64_t sphere_fields;      /* bit m: scene field m's particles are spheres (m < 64) */
    float sphere_rgb[RBF_FIELDS_MAX][3]; /* per scene field, linear RGB */
    int exp_mode;                /* rbf_exp_mode */
    int count_work;              /* count evaluations, slots, particles (traced runs: always) */
    float *rgba;                 /* width * height * 4 */
    double sample_base;          /* rbf_frame_sample_base(), once per frame */
    rbf_steps steps;             /* adaptive steps (levels 0: fixed dt) */
    const float *support_s2;     /* amplitude-aware truncation: per particle s_i^2 (support
                                    s_i r_i, 0: none), capped at sigma2_eff; NULL: sigma */
    const rbf_brick_clip *brick; /* rbf_render_brick; NULL (rbf_render): whole rays */
} rbf_frame;

typedef struct rbf_counters {
    uint64_t samples, evaluations, slots, rows_reached, particles, nodes, passes;
} rbf_counters;

/* Projection mode (lib/render/projection.c): what the core hands a backend's
 * projection entry point. Pixel (i, j)'s ray is rbf_view_ray's, its float
 * origin moved `shift` along it (the sigma-grown box's near distance, so
 * float stays accurate with a far camera): the camera ray's t >= 0 is t >=
 * tmin = -shift from there. */
typedef struct rbf_proj_frame {
    const rbf_particles *p;
    const rbf_bvh_node *nodes;
    int width, height;
    rbf_view view;               /* camera, scene-relative */
    double shift;
    float tmin;
    float sigma;
    float scale;                 /* kappa times the kernel's peak scale */
    float offset;                /* the smooth kernel's e^(-sigma^2/2), else 0 */
    int num_fields;              /* sums per pixel (every scene field) */
    float *out;                  /* width * height * num_fields, pixel-major */
} rbf_proj_frame;

/* The projection variants: the rbf_variant bits that matter to it. */
#define RBF_PROJECTION_VARIANT_COUNT 4 /* RBF_VARIANT_MULTI_FIELD | RBF_VARIANT_PER_RADIUS */
#define RBF_PROJECTION_VARIANTS(X) X(0) X(1) X(2) X(3)

/* Projects pixels [x0, x1) x [y0, y1) into f->out; stack: traversal stack of
 * 2 * (BVH depth + 2) entries. Returns the (particle, ray) terms inside a
 * support. Every pixel's value depends only on its own ray (not on the
 * packet, tile or thread). */
typedef uint64_t (*rbf_projection_fn)(const rbf_proj_frame *f, int x0, int y0, int x1, int y1,
                                      uint32_t *stack);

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
    /* The spheres' first hits of the rays of the packet at pixel (gx, gy)
     * (lanes in the backend's packet order), t from the eye, or -1 where a ray
     * hits none; for tests (f->spheres must be set). */
    void (*sphere_hits)(const rbf_frame *f, int gx, int gy, float *t);
    /* The rays of the packet at pixel (gx, gy) as the kernel sets them up
     * (lanes in packet order; pixels at or beyond (x1, y1) get klo = khi = 0);
     * for tests, which hold them against rbf_ray_setup bit for bit. */
    void (*packet_rays)(const rbf_frame *f, int gx, int gy, int x1, int y1, rbf_ray *rays);
    /* out[i] = erf(in[i]) with this backend's erf (the projection's,
     * simd/kernel/projection_tpl.h); for tests */
    void (*erf_array)(const float *in, float *out, size_t n);
    rbf_projection_fn projection[RBF_PROJECTION_VARIANT_COUNT]; /* by projection variant */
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

/* num_slots: shown fields x channels per field */
static inline size_t rbf_kernel_scratch_floats(int K, int num_slots, int lanes)
{
    /* per packet of the group: the sample buffer (K rows per field and
     * channel) and the window's x, y, z positions; then 13 survivor arrays, 2
     * job arrays and 10 candidate arrays (simd/kernel/lists_tpl.h, lists_init) */
    return RBF_GROUP * ((size_t)K * (size_t)num_slots * (size_t)lanes + 3 * (size_t)K * (size_t)lanes) +
           13 * (RBF_SURVIVORS_MAX + 64) + 2 * (RBF_JOBS_MAX + RBF_JOB_CHUNK + 64) +
           10 * (RBF_CANDIDATES_MAX + 64) + 64;
}

/* Shared, ISA-independent ray set-up (lib/frame/rays.c). */
void rbf_ray_setup(const rbf_frame *f, int i, int j, rbf_ray *ray);
/* With f->brick: pixel (i, j)'s share of the brick as frame sample indices
 * [klo, khi) and t from the ray's moved origin [tin, tout) (all 0: none). */
void rbf_ray_brick_range(const rbf_frame *f, int i, int j, float *klo, float *khi, float *tin,
                         float *tout);

extern const rbf_backend rbf_backend_scalar;
extern const rbf_backend rbf_backend_sse;
extern const rbf_backend rbf_backend_avx2;
extern const rbf_backend rbf_backend_avx512;

#endif
