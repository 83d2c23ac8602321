/* Transfer functions: validation, exact double evaluation (for the reference)
 * and the table the kernels classify with. Convention (include/rbfvol.h): on
 * segment j, which holds the values x_j < v <= x_{j+1}, the colour is
 * c_j + s (c_{j+1} - c_j) with s = (v - x_j) / (x_{j+1} - x_j); below x_0 it is
 * c_0, above x_{n-1} it is c_{n-1}; a segment of zero width is a step, taken
 * by the values above it. The kernels evaluate exactly this form (never a sum
 * of ramps, which cancels on steep segments): small functions select their
 * segment by comparisons, larger ones find it through a uniform grid of cells
 * (its first candidate) and gather. s is clamped to [0, 1] and 1 / width to
 * FLT_MAX, so no width (not even 1e-44) overflows. */
#ifndef RBF_TFN_H
#define RBF_TFN_H
#include "rbfvol.h"

/* Functions with at most this many points select their segment by compares. */
#define RBF_TFN_SELECT_MAX 8

typedef struct rbf_tfn_table {
    float x_first, x_last;   /* value range */
    float inv_cell;          /* cells per value unit (0 for a zero-width range) */
    float last_cell;         /* number of cells - 1 */
    float *cell_segment;     /* per cell: first segment that may contain it */
    float *x;                /* control point values (num_points, then a pad) */
    float *inv_w;            /* per segment: 1 / (x_{j+1} - x_j), at most FLT_MAX */
    float *c[4];             /* RGBA at each control point; A times opacity scale */
    float *dc[4];            /* per segment: c_{j+1} - c_j (num_points - 1, then 0 pads) */
    float c_last[4];         /* RGBA above the range */
    int num_points;
    int transparent_at_zero; /* A(0) == 0: an empty window changes nothing */
    void *block;             /* the one allocation behind the arrays */
} rbf_tfn_table;

/* Checks points: >= 1, finite, x not decreasing, colours finite, A >= 0. */
rbf_status rbf_tfn_validate(const rbf_tfn *tfn, int index);
rbf_status rbf_tfn_table_build(const rbf_tfn *tfn, float opacity_scale, rbf_tfn_table *out);
void rbf_tfn_table_free(rbf_tfn_table *t);
/* Exact piecewise-linear RGBA at v in double (A not scaled). */
void rbf_tfn_eval(const rbf_tfn *tfn, double v, double rgba[4]);
/* A times the opacity scale, as the kernels and the reference take it:
 * capped at RBF_TAU_MAX. */
double rbf_tfn_extinction(double a, double opacity_scale);

#endif
