/* rbfrender-mpi's internals shared by its files:
 *   rbfrender_mpi.c          main: rank 0 reads and decides, the ranks render
 *   rbfrender_mpi_options.c  the command line (rbfrender's options that carry
 *                            over; the others refused by name) */
#ifndef RBFRENDER_MPI_H
#define RBFRENDER_MPI_H

#include "exit_codes.h"
#include "scene_file.h"

typedef struct rbfrm_options {
    rbft_desc d;       /* items given on the command line (set bits) */
    double orbit[4];   /* --azimuth --elevation --roll, --zoom */
    const char *view;  /* --view */
    int range_auto, quiet, no_light, no_spheres;
} rbfrm_options;

/* Parses argv (the same on every rank) into o (zeroed, descriptions initialised,
 * zoom 1 first). Returns 0, EXIT_USAGE, or -1 after --help. Messages come from
 * rank 0 only (every rank would print the same one). */
int rbfrm_parse_args(int argc, char **argv, int rank, rbfrm_options *o);

#endif
