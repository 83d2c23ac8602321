/* Transfer functions: validation, exact double evaluation (for the reference)
 * and the table the kernels classify with. The table is exact piecewise-linear
 * interpolation, not a resampling: a uniform grid of cells only finds the
 * segment (its first candidate), then the value is c_j + (v - x_j) * slope_j. */
#ifndef RBF_TFN_H
#define RBF_TFN_H
#include "rbfvol.h"

#define RBF_TFN_RAMPS_MAX 8

typedef struct rbf_tfn_table {
    float x_first, x_last;   /* value range: values are clamped to it */
    float inv_cell;          /* cells per value unit */
    float last_cell;         /* number of cells - 1 */
    float *cell_segment;     /* per cell: first segment that may contain it */
    float *x;                /* control point values (num_points) */
    float *c[4];             /* RGBA at each control point; A times opacity scale */
    float *slope[4];         /* per segment (num_points - 1), then a 0 pad */
    int num_points;
    /* Ramp form for small functions (num_points <= RBF_TFN_RAMPS_MAX): on the
     * clamped range, f(v) = c[.][0] + slope[.][0] (v - x0)
     *                      + sum_j kink[.][j] max(v - x_j, 0), j = 1..n-2,
     * the same piecewise-linear function without a segment search or gathers. */
    float kink[4][RBF_TFN_RAMPS_MAX];
    int transparent_at_zero; /* A(0) == 0: an empty window changes nothing */
    void *block;             /* the one allocation behind the arrays */
} rbf_tfn_table;

/* Checks points: >= 2, finite, x strictly increasing, colours finite, A >= 0. */
rbf_status rbf_tfn_validate(const rbf_tfn *tfn, int index);
rbf_status rbf_tfn_table_build(const rbf_tfn *tfn, float opacity_scale, rbf_tfn_table *out);
void rbf_tfn_table_free(rbf_tfn_table *t);
/* Exact piecewise-linear RGBA at v in double (A not scaled). */
void rbf_tfn_eval(const rbf_tfn *tfn, double v, double rgba[4]);

#endif
