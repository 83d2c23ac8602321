/* rbfview: mouse camera control around the look-at point. Orbit turns the eye
 * around look_at (yaw about the camera's up vector, pitch about its right
 * vector, stopping short of the poles); pan moves eye and look_at together in
 * the view plane; zoom scales the eye's distance (perspective) or the view
 * height (orthographic). The up vector never changes. */
#ifndef RBFVIEW_ORBIT_H
#define RBFVIEW_ORBIT_H

#include "rbfvol.h"

void rbfv_orbit(rbf_camera *cam, double yaw_degrees, double pitch_degrees);
/* dx, dy in view heights (1 = the height of the view at look_at); +y is up. */
void rbfv_pan(rbf_camera *cam, double dx, double dy);
/* factor > 1 moves away. */
void rbfv_zoom(rbf_camera *cam, double factor);

#endif
