/* The exit codes of every program in tools/ (rbfrender, rbfrender-mpi, rbfbench,
 * rbfview, rbfload), written once here; docs/tools.md lists them for users. */
#ifndef RBFT_EXIT_CODES_H
#define RBFT_EXIT_CODES_H

/* 0 is success. */
#define EXIT_LIB 1   /* a failure: the library (rbf_last_error()), a file, memory */
#define EXIT_USAGE 2 /* a bad option or argument, refused before any work */

#endif
