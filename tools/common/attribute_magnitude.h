/* rbftools: colour by a vector's magnitude (--color-by '|v|', '|A,B,C|').
 * The reader keeps one attribute column per read; particle_file.c reads the
 * file once per component and keeps sqrt(sum of squares) as the attribute. */
#ifndef RBFT_ATTRIBUTE_MAGNITUDE_H
#define RBFT_ATTRIBUTE_MAGNITUDE_H

#include <stddef.h>

#define RBFT_MAGNITUDE_MAX 4 /* components */
#define RBFT_MAGNITUDE_NAME 64

/* Whether column is a magnitude: '|A,B,...|' (2 to 4 column names) or the
 * shorthand '|NAME|'. With comps (may be NULL) and *count: the components of
 * spelling alt: alt 0, the listed names, or for '|NAME|' NAMEx, NAMEy, NAMEz
 * (LAMMPS vx vy vz); alt 1, for '|NAME|' only, NAME[0], NAME[1], NAME[2] (an
 * HDF5 dataset or extended-XYZ vector column). Returns 0 for a column that
 * is no magnitude, a malformed one, or an alt it has no spelling for. */
int rbft_magnitude_components(const char *column, int alt,
                              char comps[RBFT_MAGNITUDE_MAX][RBFT_MAGNITUDE_NAME], int *count);

/* The same, alt 0, for checking an option: 1 if column is a well-formed magnitude. */
int rbft_magnitude_parse(const char *column, char comps[RBFT_MAGNITUDE_MAX][RBFT_MAGNITUDE_NAME],
                         int *count);

/* acc[i] += c[i]^2 for i < n (in double: no overflow of a large component's square). */
void rbft_magnitude_accumulate(double *acc, const float *c, size_t n);
/* out[i] = sqrt(acc[i]) for i < n. */
void rbft_magnitude_finish(float *out, const double *acc, size_t n);

#endif
