/* rbfbench --subset: nested seeded random subsets of a scene (bench_subset.h). */
#include "bench_subset.h"

#include <stdlib.h>
#include <string.h>

/* Separates the subset's stream from the scene generators' for the same seed. */
#define SUBSET_STREAM 0x5DEECE66DA3C9B17ull

/* Uniform in [0, range), range >= 1, without modulo bias: draws below
 * (2^64 - range) mod range are rejected, so every residue has as many draws. */
static uint64_t bounded(rbft_rng *rng, uint64_t range)
{
    const uint64_t reject_below = (0u - range) % range;
    uint64_t r;
    do
        r = rbft_rng_next(rng);
    while (r < reject_below);
    return r % range;
}

#define MARKED(m, i) (((m)[(i) >> 3] >> ((i) & 7u)) & 1u)

/* Moves the marked elements of a (n elements of `size` bytes) to its front,
 * in order, and shrinks it to `keep` elements (if realloc fails the larger
 * block stays: its front is right either way). */
static void *compact(void *a, size_t size, size_t n, size_t keep, const unsigned char *mark)
{
    unsigned char *b = (unsigned char *)a, *shrunk;
    size_t i, j = 0;
    if (!a)
        return NULL;
    for (i = 0; i < n; ++i)
        if (MARKED(mark, i)) {
            if (j != i)
                memcpy(b + j * size, b + i * size, size);
            ++j;
        }
    shrunk = (unsigned char *)realloc(b, keep * size);
    return shrunk ? shrunk : b;
}

rbft_status rbft_particles_subset(rbft_particles *p, size_t keep, uint64_t seed,
                                  rbft_error *err)
{
    uint32_t *perm;
    unsigned char *mark;
    rbft_rng rng;
    size_t i, n;
    if (!p)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "subset: NULL particles");
    n = p->n;
    if (keep < 1 || keep > n)
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "subset: keep = %zu is out of range [1, %zu] (the particles there are)",
                         keep, n);
    if (keep == n)
        return RBFT_OK;
    if ((uint64_t)n > RBFT_MAX_PARTICLES)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "subset: %zu particles is more than %llu", n,
                         (unsigned long long)RBFT_MAX_PARTICLES);
    perm = (uint32_t *)malloc(n * sizeof *perm);
    mark = (unsigned char *)calloc(n / 8 + 1, 1);
    if (!perm || !mark) {
        free(perm);
        free(mark);
        return rbft_fail(err, RBFT_ERR_MEMORY, "subset: out of memory for %zu indices", n);
    }
    for (i = 0; i < n; ++i)
        perm[i] = (uint32_t)i;
    rbft_rng_seed(&rng, seed ^ SUBSET_STREAM);
    /* Step i draws from the same state and range whatever keep is: the picks
     * of a smaller subset are the first picks of a larger one. */
    for (i = 0; i < keep; ++i) {
        const size_t j = i + (size_t)bounded(&rng, (uint64_t)(n - i));
        const uint32_t t = perm[j];
        perm[j] = perm[i];
        perm[i] = t;
        mark[t >> 3] |= (unsigned char)(1u << (t & 7u));
    }
    free(perm);
    p->xyz = (float *)compact(p->xyz, 3 * sizeof(float), n, keep, mark);
    p->radii = (float *)compact(p->radii, sizeof(float), n, keep, mark);
    p->values = (float *)compact(p->values, sizeof(float), n, keep, mark);
    p->fields = (uint32_t *)compact(p->fields, sizeof(uint32_t), n, keep, mark);
    p->attribute = (float *)compact(p->attribute, sizeof(float), n, keep, mark);
    p->n = keep;
    free(mark);
    return RBFT_OK;
}
