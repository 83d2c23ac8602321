/* rbftools: an orbit (azimuth, elevation, roll, zoom) of a camera around its
 * look-at point, for rbfrender's --orbit. The first view of a file is the
 * library's fit (rbfvol.h: rbf_camera_fit), used directly. */
#ifndef RBFT_CAMERA_ORBIT_H
#define RBFT_CAMERA_ORBIT_H

#include "rbfvol.h"

#ifdef __cplusplus
extern "C" {
#endif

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
