/* rbftools: rbfbench --subset, a seeded random subset of a scene's particles.
 *
 * The subset is the first `keep` picks of a partial Fisher-Yates shuffle of
 * the indices 0..n-1 driven by rbft_rng (scenes.h) from `seed`, so with one
 * seed and one data set the subsets are nested: the 10K subset lies inside the
 * 100K subset, which lies inside the 1M subset, and so on. The kept particles
 * stay in their original order (the locality the data set had), and every
 * per-particle array (positions, radii, values, fields, attribute) is
 * compacted alike, in place; the arrays are then shrunk to `keep` entries.
 * Constants (radius, value when the array is NULL), num_fields and the field
 * names are left as they are. */
#ifndef RBFT_BENCH_SUBSET_H
#define RBFT_BENCH_SUBSET_H

#include <stddef.h>
#include <stdint.h>

#include "rbft_error.h"
#include "scenes.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Keeps `keep` of the p->n particles (keep in [1, p->n]; keep == p->n keeps
 * all, in their order). RBFT_ERR_ARGUMENT for a NULL p or keep out of range,
 * RBFT_ERR_MEMORY if the shuffle's index array (4 bytes per particle, freed
 * before returning) cannot be allocated; on error p is unchanged. */
rbft_status rbft_particles_subset(rbft_particles *p, size_t keep, uint64_t seed,
                                  rbft_error *err);

#ifdef __cplusplus
}
#endif
#endif
