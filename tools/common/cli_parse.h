/* Strict parsing of command-line values, shared by the tools' CLIs: the whole
 * string must be the number, and out-of-range or non-finite values fail. */
#ifndef RBFT_CLI_PARSE_H
#define RBFT_CLI_PARSE_H
#include <stdint.h>

int rbft_parse_double(const char *s, double *out);            /* finite */
int rbft_parse_float(const char *s, float *out);              /* finite as a float */
int rbft_parse_int(const char *s, long lo, long hi, int *out); /* decimal in [lo, hi] */
int rbft_parse_count(const char *s, uint64_t *out);           /* decimal, optional k or M */
int rbft_parse_vec(const char *s, int n, double *out);        /* n comma-separated finite */

#endif
