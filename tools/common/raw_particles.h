/* rbftools: the writer of the raw particle file (".rbfp"), a minimal documented
 * binary layout (docs/formats.md); rbfvol_io reads it (RBF_FORMAT_RAW, through
 * rbf_read_particles and the tools' loader). All numbers little-endian.
 *
 *   offset size  field
 *   0      4     magic "RBFP"
 *   4      4     uint32 version (1)
 *   8      8     uint64 n (number of particles, >= 1)
 *   16     4     uint32 flags: bit 0 per-particle radius, bit 1 per-particle
 *                value, bit 2 per-particle field id (other bits must be 0)
 *   20     4     uint32 num_fields (>= 1)
 *   24     4     float32 radius (used when bit 0 is clear)
 *   28     4     float32 value  (used when bit 1 is clear)
 *   32           float32 xyz[3n], then if flagged: float32 radius[n],
 *                float32 value[n], uint32 field[n] (in that order)
 * The file ends exactly there: shorter is "truncated", longer is an error. */
#ifndef RBFT_RAW_PARTICLES_H
#define RBFT_RAW_PARTICLES_H

#include "scenes.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RBFT_RAW_VERSION 1u
#define RBFT_RAW_HEADER_BYTES 32u
#define RBFT_RAW_PER_PARTICLE_RADIUS 1u
#define RBFT_RAW_PER_PARTICLE_VALUE 2u
#define RBFT_RAW_PER_PARTICLE_FIELD 4u

/* Writes p to path, all or nothing (a failed or killed write keeps the old file). */
rbft_status rbft_raw_write(const char *path, const rbft_particles *p, rbft_error *err);

#ifdef __cplusplus
}
#endif
#endif
