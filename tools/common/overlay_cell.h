/* rbftools: a file's periodic cell, drawn into the image (--cell).
 *
 * The cell's 12 edges (from origin o, edge vectors a, b, c: the parallelepiped
 * o + s a + t b + u c, s, t, u in [0, 1]) projected through the camera as
 * rbf_render takes its rays (docs/conventions.md, "Camera and pixels"), drawn
 * by cairo as white lines over a black outline on top of the rendered image
 * (no depth: an edge behind the volume shows too). Parts of an edge behind a
 * perspective camera's eye are cut off. Needs cairo (rbft_overlays_available). */
#ifndef RBFT_OVERLAY_CELL_H
#define RBFT_OVERLAY_CELL_H

#include "rbfvol.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Where world point p lands in a width x height image: *px, *py in pixels (x
 * right, y down; pixel (i, j) spans [i, i+1) x [j, j+1)) and *depth its
 * distance along the view from the eye (perspective: <= 0 behind the eye). 0,
 * or -1 for a camera with no basis or p behind a perspective eye. */
int rbft_cell_project(const rbf_camera *camera, int width, int height, const double p[3],
                      double *px, double *py, double *depth);

/* The 12 edges as (corner, corner) pairs of the corners o + i a + j b + k c,
 * corner number i + 2 j + 4 k. */
extern const int rbft_cell_edges[12][2];

/* Line width of the white core in pixels for an image `height` tall (the
 * black outline adds 1 pixel each side). */
double rbft_cell_line_width(int height);

/* Draws the cell into rgba (premultiplied linear RGBA, row 0 at the top).
 * Returns 0, or -1 (no cairo, an image under 16 x 16, a camera with no basis)
 * and draws nothing. */
int rbft_draw_cell(float *rgba, int width, int height, const rbf_camera *camera,
                   const double cell[3][3], const double origin[3]);

#ifdef __cplusplus
}
#endif
#endif
