/* What the MPI tests share: a check that counts failures per rank (the exit
 * code is nonzero on a rank that saw one, so mpirun fails), deterministic
 * numbers, and a clustered cloud every rank generates the same way. */
#ifndef RBF_MPI_CHECK_H
#define RBF_MPI_CHECK_H
#include <math.h>
#include <mpi.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbfvol_mpi.h"

static int mc_failures = 0;
#define CHECK(cond, ...)                                                                         \
    do {                                                                                         \
        if (!(cond)) {                                                                           \
            int r_;                                                                              \
            MPI_Comm_rank(MPI_COMM_WORLD, &r_);                                                  \
            fprintf(stderr, "FAIL rank %d %s:%d: %s: ", r_, __FILE__, __LINE__, #cond);          \
            fprintf(stderr, __VA_ARGS__);                                                        \
            fprintf(stderr, "\n");                                                               \
            mc_failures++;                                                                       \
        }                                                                                        \
    } while (0)

/* splitmix64, as uniform doubles in [0, 1) */
static inline double mc_rand(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double)(z >> 11) * 0x1.0p-53;
}

typedef struct mc_cloud {
    size_t n;
    double *xyz;
    float *radii, *values, *attribute;
    uint32_t *fields;
} mc_cloud;

/* n particles in 12 Gaussian blobs plus a uniform background in [-1, 1]^3,
 * radii in [rmin, rmax] (per particle), values in [0.5, 1.5], two fields. */
static inline mc_cloud mc_cloud_clustered(size_t n, uint64_t seed, float rmin, float rmax)
{
    mc_cloud c;
    c.n = n;
    c.xyz = malloc(3 * n * sizeof *c.xyz);
    c.radii = malloc(n * sizeof *c.radii);
    c.values = malloc(n * sizeof *c.values);
    c.attribute = malloc(n * sizeof *c.attribute);
    c.fields = malloc(n * sizeof *c.fields);
    double centres[12][3];
    for (int b = 0; b < 12; b++)
        for (int a = 0; a < 3; a++)
            centres[b][a] = 1.4 * mc_rand(&seed) - 0.7;
    for (size_t i = 0; i < n; i++) {
        int blob = (int)(mc_rand(&seed) * 14); /* 12 and 13: background */
        for (int a = 0; a < 3; a++) {
            double x;
            if (blob < 12) { /* Box-Muller */
                double u = mc_rand(&seed) + 1e-12, v = mc_rand(&seed);
                x = centres[blob][a] + 0.08 * sqrt(-2 * log(u)) * cos(6.283185307179586 * v);
            } else {
                x = 2 * mc_rand(&seed) - 1;
            }
            c.xyz[3 * i + a] = x < -1 ? -1 : x > 1 ? 1 : x;
        }
        c.radii[i] = rmin + (rmax - rmin) * (float)mc_rand(&seed);
        c.values[i] = 0.5f + (float)mc_rand(&seed);
        c.attribute[i] = (float)c.xyz[3 * i];
        c.fields[i] = blob & 1;
    }
    return c;
}

static inline void mc_cloud_free(mc_cloud *c)
{
    free(c->xyz);
    free(c->radii);
    free(c->values);
    free(c->attribute);
    free(c->fields);
}

/* The whole cloud as one committed scene (num_fields 1 or 2, attribute or not). */
static inline rbf_scene *mc_scene(const mc_cloud *c, uint32_t num_fields, int attribute)
{
    rbf_scene *s = NULL;
    rbf_scene_create(&s);
    rbf_scene_set_positions_d(s, c->xyz, c->n);
    rbf_scene_set_radii(s, c->radii, c->n);
    rbf_scene_set_values(s, c->values, c->n);
    if (num_fields > 1)
        rbf_scene_set_fields(s, c->fields, c->n, num_fields);
    if (attribute)
        rbf_scene_set_attribute(s, c->attribute, c->n);
    if (rbf_scene_commit(s) != RBF_OK) {
        fprintf(stderr, "commit: %s\n", rbf_last_error());
        exit(1);
    }
    return s;
}

/* Rank r's share of the cloud for the decomposition: a scrambled stripe
 * (particle i goes to rank (i * 7 + 3) % P), packed into `out` arrays. */
static inline rbf_mpi_particles mc_stripe(const mc_cloud *c, int rank, int size, uint32_t num_fields,
                                   int attribute, mc_cloud *keep)
{
    size_t m = 0;
    for (size_t i = 0; i < c->n; i++)
        m += (int)((i * 7 + 3) % (size_t)size) == rank;
    keep->n = m;
    keep->xyz = malloc(3 * m * sizeof *keep->xyz + 1);
    keep->radii = malloc(m * sizeof(float) + 1);
    keep->values = malloc(m * sizeof(float) + 1);
    keep->attribute = malloc(m * sizeof(float) + 1);
    keep->fields = malloc(m * sizeof(uint32_t) + 1);
    size_t j = 0;
    for (size_t i = 0; i < c->n; i++) {
        if ((int)((i * 7 + 3) % (size_t)size) != rank)
            continue;
        memcpy(keep->xyz + 3 * j, c->xyz + 3 * i, 3 * sizeof(double));
        keep->radii[j] = c->radii[i];
        keep->values[j] = c->values[i];
        keep->attribute[j] = c->attribute[i];
        keep->fields[j] = c->fields[i];
        j++;
    }
    rbf_mpi_particles p = rbf_mpi_particles_default();
    p.n = m;
    p.xyz = keep->xyz;
    p.radii = keep->radii;
    p.values = keep->values;
    p.num_fields = num_fields;
    p.field_ids = num_fields > 1 ? keep->fields : NULL;
    p.attribute = attribute ? keep->attribute : NULL;
    return p;
}

/* The largest |a - b| over two framebuffers' floats. */
static inline double mc_max_abs(const float *a, const float *b, size_t floats)
{
    double m = 0;
    for (size_t i = 0; i < floats; i++)
        m = fmax(m, fabs((double)a[i] - (double)b[i]));
    return m;
}

static inline uint64_t mc_digest(const float *px, size_t floats) /* FNV-1a of the bytes */
{
    const unsigned char *p = (const unsigned char *)px;
    uint64_t h = 14695981039346656037ull;
    for (size_t i = 0; i < floats * sizeof(float); i++)
        h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

/* Every rank's failures summed: the verdict rank 0 prints and all return. */
static inline int mc_finish(const char *name)
{
    int all = 0, rank;
    MPI_Allreduce(&mc_failures, &all, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0)
        printf("%s: %s (%d failed checks over all ranks)\n", name, all ? "FAILED" : "ok", all);
    MPI_Finalize();
    return all ? 1 : 0;
}
#endif
