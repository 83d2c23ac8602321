/* rbftools: what particle_file.c and particle_trajectory.c share of reading
 * through rbfvol_io (not for the programs). */
#ifndef RBFT_PARTICLE_IO_H
#define RBFT_PARTICLE_IO_H

#include "rbfvol_io.h"
#include "rbft_error.h"
#include "scenes.h"

/* The tools' status for a reader's. */
rbft_status rbft_status_from_io(rbf_status st);
/* Hands d's arrays over to out (rbft_particles_free releases them with free()). */
rbft_status rbft_take_data(const char *path, rbf_particle_data *dp, rbft_particles *out,
                           rbft_error *err);
/* The component reads of a magnitude agree on the particles (n of the first, m of
 * the one reading column), or a message naming the column. */
rbft_status rbft_same_particles(const char *path, const char *column, size_t n, size_t m,
                                rbft_error *err);

#endif
