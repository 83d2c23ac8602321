/* rbftools: built-in particle scenes, deterministic from a seed, at any N.
 *
 *   uniform     N points uniform in the unit cube [0,1]^3, one radius
 *               0.5 * N^(-1/3), value 1, one field (the scene rbfvol is compared
 *               with other renderers on: rbfbench --preset peer).
 *   clustered   24 Gaussian blobs (fewer when N < 1536) with blob centres in
 *               [0.12,0.88]^3; per-particle radii (scaled to each blob's particle
 *               spacing, log-normal spread) and values (normalised so a blob's
 *               field peaks near its blob value in [0.25,1]); one field. All
 *               positions lie in [0,1]^3.
 *   nanosphere  a rock-salt (NaCl-like) crystal cut to a sphere of radius 0.45
 *               centred at (0.5,0.5,0.5): the N lattice sites nearest the centre,
 *               with a small seeded thermal jitter. Two species = two fields
 *               (0: cation, radius 0.30 h; 1: anion, radius 0.45 h, h = nearest
 *               neighbour distance), value 1. All positions lie in [0,1]^3.
 *
 * The same (kind, n, seed) gives bit-identical arrays on every run (a private
 * splitmix64 + xoshiro256** generator, never rand(); the uniform scene uses
 * integer arithmetic only, the others also libm's log/sqrt/cos/exp). */
#ifndef RBFT_SCENES_H
#define RBFT_SCENES_H

#include <stddef.h>
#include <stdint.h>

#include "rbfvol.h"
#include "rbft_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest N the generators and the raw reader accept (2^28, about 2.7e8). */
#define RBFT_MAX_PARTICLES ((uint64_t)1 << 28)
/* Fixed capacities of transfer-function sets used by the tools. */
#define RBFT_MAX_FIELDS 64
#define RBFT_MAX_TFN_POINTS 64

typedef enum rbft_scene_kind {
    RBFT_SCENE_UNIFORM = 0,
    RBFT_SCENE_CLUSTERED,
    RBFT_SCENE_NANOSPHERE,
    RBFT_SCENE_COUNT
} rbft_scene_kind;

/* "uniform", "clustered", "nanosphere". */
const char *rbft_scene_name(rbft_scene_kind kind);
rbft_status rbft_scene_from_name(const char *name, rbft_scene_kind *out, rbft_error *err);

/* Particles in caller-visible arrays (owned by the struct; rbft_particles_free
 * releases them). An array that is NULL means "the constant beside it". */
typedef struct rbft_particles {
    size_t n;
    float *xyz;          /* 3n floats, interleaved */
    float *radii;        /* n floats, or NULL: every radius is `radius` */
    float radius;
    float *values;       /* n floats, or NULL: every value is `value` */
    float value;
    uint32_t *fields;    /* n ids in [0, num_fields), or NULL: all in field 0 */
    uint32_t num_fields; /* >= 1 */
    char field_names[RBFT_MAX_FIELDS][16]; /* "Si", "type 2" from files; "" otherwise */
    float *attribute;    /* n floats of the file's attribute column (rbf_read_options'
                            attribute_column), or NULL: none was read */
    int has_cell;        /* 1: the file's frame has a periodic cell (rbf_particle_data's) */
    double cell[3][3], cell_origin[3]; /* its edge vectors as rows, and its corner */
} rbft_particles;

/* Allocates arrays for n particles: xyz always, the others when asked.
 * Constants default to radius 1, value 1, one field. out is zeroed first. */
rbft_status rbft_particles_alloc(rbft_particles *out, size_t n, int with_radii,
                                 int with_values, int with_fields, rbft_error *err);
/* Frees the arrays and zeroes the struct. NULL is a no-op. */
void rbft_particles_free(rbft_particles *p);

/* Generates a built-in scene. n in [1, RBFT_MAX_PARTICLES]; otherwise
 * RBFT_ERR_ARGUMENT. On error *out is left zeroed. */
rbft_status rbft_scene_generate(rbft_scene_kind kind, uint64_t n, uint64_t seed,
                                rbft_particles *out, rbft_error *err);

/* Sets positions, radii, values and fields of an rbf_scene from p (the library
 * copies them) through rbfvol_io's rbf_particle_data_apply, the one apply
 * function (particle_file.c; without field ids p is one field). Does not
 * commit. Returns the library status (message in rbf_last_error()). */
rbf_status rbft_particles_apply(const rbft_particles *p, rbf_scene *scene);

/* A set of transfer functions, one per field, stored by value. */
typedef struct rbft_tfns {
    int count;                                         /* number of fields covered */
    int num_points[RBFT_MAX_FIELDS];
    rbf_tfn_point points[RBFT_MAX_FIELDS][RBFT_MAX_TFN_POINTS];
} rbft_tfns;

/* Fills views[0..count) with borrowed rbf_tfn views of set; returns count. */
int rbft_tfns_view(const rbft_tfns *set, rbf_tfn views[RBFT_MAX_FIELDS]);

/* A colour map by name over [x0, x1], opacity rising linearly from 0 at x0 to
 * a_max at x1: rbfvol_io's built-ins (rbf_colormap_builtin: "viridis",
 * "inferno", "heat" (alias "hot"), "grey" (alias "gray"), "cool", "rainbow",
 * "diverging" (alias "coolwarm")). Implemented in tfn_colormap.c, which also
 * reads ParaView JSON maps. */
rbft_status rbft_tfn_ramp(const char *name, float x0, float x1, float a_max,
                          rbf_tfn_point points[RBFT_MAX_TFN_POINTS], int *num_points,
                          rbft_error *err);
/* Space-separated list of the names, for --help. */
const char *rbft_tfn_ramp_names(void);

/* What the demo should look like for a scene: camera, one transfer function
 * per field, dt matched to the radii, background. */
typedef struct rbft_preset {
    rbf_camera camera;
    rbft_tfns tfns;
    float dt;
    float background[4]; /* premultiplied RGBA */
    float tf_x0, tf_x1, tf_amax; /* value range and peak opacity used by tfns */
} rbft_preset;

/* Preset for a generated scene of the given kind (p gives the size-dependent
 * parts: dt and the camera distance). */
rbft_status rbft_scene_preset(rbft_scene_kind kind, const rbft_particles *p,
                              rbft_preset *out, rbft_error *err);
/* Preset for arbitrary particles (e.g. from a file): camera framing the box of
 * the centres, a "viridis" ramp over a value range estimated from the data,
 * dt = the median radius (sampled). */
rbft_status rbft_particles_preset(const rbft_particles *p, rbft_preset *out,
                                  rbft_error *err);

/* The private PRNG, exposed for tests and other tools. */
typedef struct rbft_rng {
    uint64_t s[4];
} rbft_rng;
void rbft_rng_seed(rbft_rng *rng, uint64_t seed); /* splitmix64 expansion */
uint64_t rbft_rng_next(rbft_rng *rng);            /* xoshiro256** */
double rbft_rng_uniform(rbft_rng *rng);           /* [0, 1), 53 bits */

#ifdef __cplusplus
}
#endif
#endif
