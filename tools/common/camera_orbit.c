/* Orbits of a camera around its look-at (camera_orbit.h). */
#include "camera_orbit.h"

#include <math.h>

#define PI_D 3.14159265358979323846

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static double norm(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* Rotates v by angle (radians) about the unit axis k (Rodrigues). */
static void rotate(double v[3], const double k[3], double angle)
{
    double c = cos(angle), s = sin(angle), kv[3], d = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    int a;
    cross(k, v, kv);
    for (a = 0; a < 3; ++a)
        v[a] = v[a] * c + kv[a] * s + k[a] * d * (1.0 - c);
}

static int unit(double v[3])
{
    double l = norm(v);
    int a;
    if (!(l > 0.0) || !isfinite(l))
        return 0;
    for (a = 0; a < 3; ++a)
        v[a] /= l;
    return 1;
}

int rbft_camera_orbit(rbf_camera *cam, double azimuth, double elevation, double roll,
                      double zoom)
{
    double off[3], up[3], fwd[3], right[3], k = PI_D / 180.0;
    int a;
    if (!(zoom > 0.0) || !isfinite(zoom))
        return 0;
    for (a = 0; a < 3; ++a) {
        off[a] = cam->eye[a] - cam->look_at[a];
        up[a] = cam->up[a];
    }
    if (!unit(up) || !(norm(off) > 0.0))
        return 0;
    rotate(off, up, azimuth * k);
    for (a = 0; a < 3; ++a)
        fwd[a] = -off[a];
    cross(fwd, up, right);
    if (!unit(right))
        return 0;
    rotate(off, right, -elevation * k); /* positive elevation looks from above */
    rotate(up, right, -elevation * k);
    for (a = 0; a < 3; ++a)
        fwd[a] = -off[a];
    if (!unit(fwd))
        return 0;
    rotate(up, fwd, roll * k);
    for (a = 0; a < 3; ++a) {
        cam->eye[a] = cam->look_at[a] + off[a] / zoom;
        cam->up[a] = up[a];
    }
    cam->height /= zoom;
    return 1;
}
