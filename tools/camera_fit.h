/* rbftools: cameras for particle files: a fit that frames the supports
 * (centres grown by sigma * radius) and ignores a few far outliers, and an
 * orbit (azimuth, elevation, roll, zoom) around the look-at point. */
#ifndef RBFT_CAMERA_FIT_H
#define RBFT_CAMERA_FIT_H

#include "rbfvol.h"
#include "scenes.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The box of the supports [c - sigma r, c + sigma r] of the particles that are
 * not far outliers: a particle is an outlier when its distance from the median
 * centre exceeds 4 times the 95th percentile of those distances (so a few
 * stray atoms do not shrink the molecule to a dot; clouds with more than 5%
 * far points keep them all). Returns the number of particles left out. */
size_t rbft_support_box(const rbft_particles *p, float sigma, double lo[3], double hi[3]);

/* A perspective camera (fovy 40 degrees, the presets' oblique direction, y up)
 * whose view holds the bounding sphere of rbft_support_box with 5% margin.
 * *outliers (may be NULL) receives the count left out. */
rbf_camera rbft_camera_fit(const rbft_particles *p, float sigma, size_t *outliers);

/* Orbits cam around its look-at: azimuth degrees about the up axis, then
 * elevation degrees about the right axis (up turns with it), then roll degrees
 * about the view direction; zoom > 1 moves closer (perspective: distance / zoom,
 * orthographic: height / zoom). Returns 0 if the camera has no view direction
 * or zoom is not > 0. */
int rbft_camera_orbit(rbf_camera *cam, double azimuth, double elevation, double roll,
                      double zoom);

#ifdef __cplusplus
}
#endif
#endif
