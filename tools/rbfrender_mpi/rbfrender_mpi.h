/* rbfrender-mpi's internals shared by its files:
 *   rbfrender_mpi.c          main: rank 0 reads and decides, the ranks render
 *   rbfrender_mpi_parallel.c every rank reads its slice, decisions collective
 *   rbfrender_mpi_agree.c    the exit code agreed over the ranks
 *   rbfrender_mpi_options.c  the command line (rbfrender's options that carry
 *                            over; the others refused by name) */
#ifndef RBFRENDER_MPI_H
#define RBFRENDER_MPI_H

#include "exit_codes.h"
#include "particle_file.h"
#include "scene_file.h"

typedef struct rbfrm_options {
    rbft_desc d;       /* items given on the command line (set bits) */
    double orbit[4];   /* --azimuth --elevation --roll, --zoom */
    const char *view;  /* --view */
    int range_auto, quiet, verbose, no_light, no_spheres;
} rbfrm_options;

#define RBFRM_DEFAULT_SIZE 1024 /* rbfrender's default image side */

/* The worst exit code over the ranks (MPI_Allreduce): every rank stops together. */
int rbfrm_agree(int rc);
/* Prints msg with this rank's number on stderr; returns rc. */
int rbfrm_fail(const char *msg, int rc);

/* 1 when every rank reads its own slice of d's file (rbfrender_mpi_parallel.c):
 * a format read by range and no read option that needs the whole file. The
 * same on every rank (it looks at the options only). */
int rbfrm_reads_in_parallel(const rbft_desc *d);
/* Every rank: reads its slice into l, and makes rank 0's d the description
 * rbfrender would make of all particles (camera, transfer functions), computed
 * collectively. *n_total: the file's count; 0 (and 0 returned) when the file
 * has fewer particles than ranks: the caller takes the rank 0 path. 0 or the
 * agreed exit code. */
int rbfrm_prepare_parallel(const rbfrm_options *o, rbft_desc *d, rbft_particles *l, int rank,
                           int size, size_t *n_total);

/* Parses argv (the same on every rank) into o (zeroed, descriptions initialised,
 * zoom 1 first). Returns 0, EXIT_USAGE, or -1 after --help. Messages come from
 * rank 0 only (every rank would print the same one). */
int rbfrm_parse_args(int argc, char **argv, int rank, rbfrm_options *o);

#endif
