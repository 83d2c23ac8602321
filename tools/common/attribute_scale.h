/* rbftools: the scale of colour by attribute (--color-scale linear | log |
 * symlog). The tools map each particle's attribute a_i through the scale before
 * the renderer's kernel-weighted mean, and the colour map over the scaled
 * range: an opaque region of one value v gets the map at
 * (T(v) - T(lo)) / (T(hi) - T(lo)), matplotlib's LogNorm and SymLogNorm
 * (linscale 1, base 10) for log and symlog. */
#ifndef RBFT_ATTRIBUTE_SCALE_H
#define RBFT_ATTRIBUTE_SCALE_H

typedef enum rbft_scale {
    RBFT_SCALE_LINEAR = 0, /* T(a) = a (default) */
    RBFT_SCALE_LOG = 1,    /* T(a) = log10 a, a > 0 */
    RBFT_SCALE_SYMLOG = 2  /* linear within +-linthresh, logarithmic outside */
} rbft_scale;

/* The scale named s ("linear", "log", "symlog"), or -1. */
int rbft_scale_from_name(const char *s);
/* "linear", "log" or "symlog". */
const char *rbft_scale_name(int scale);
/* T(a); linthresh > 0 is symlog's linear threshold (ignored otherwise). Under
 * log a must be > 0. */
double rbft_scale_forward(int scale, double linthresh, double a);
/* The a with T(a) = t. */
double rbft_scale_inverse(int scale, double linthresh, double t);

#endif
