/* rbftools: cameras for particle files: the library's fit of the supports
 * (centres grown by sigma * radius) on rbft_particles, the support box, and an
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

/* The library's fit (rbf_camera_fit) of the supports sigma r_i of p, its far
 * outliers left out (counted in *outliers, may be NULL). The view is spec's,
 * or rbf_camera_fit_spec_default() when spec is NULL. RBFT_ERR_ARGUMENT with
 * the library's message on a bad spec. */
rbft_status rbft_camera_fit(const rbft_particles *p, float sigma, const rbf_camera_fit_spec *spec,
                            rbf_camera *cam, size_t *outliers, rbft_error *err);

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
