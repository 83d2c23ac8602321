/* Orbit / pan / zoom of an rbf_camera, in double precision. */
#include "rbfview_orbit.h"

#include <math.h>

#define PI_D 3.14159265358979323846
#define POLE_MARGIN_DEG 2.0 /* keep the view direction this far from up */

static double dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static int normalize(double v[3])
{
    double len = sqrt(dot(v, v));
    int a;
    if (!(len > 0.0))
        return 0;
    for (a = 0; a < 3; ++a)
        v[a] /= len;
    return 1;
}

/* Rodrigues: v rotated by angle about the unit axis k. */
static void rotate(double v[3], const double k[3], double angle)
{
    double c = cos(angle), s = sin(angle), kv[3], kd = dot(k, v), out[3];
    int a;
    cross(k, v, kv);
    for (a = 0; a < 3; ++a)
        out[a] = v[a] * c + kv[a] * s + k[a] * kd * (1.0 - c);
    for (a = 0; a < 3; ++a)
        v[a] = out[a];
}

/* The camera's unit up and right vectors; 0 if the camera is degenerate. */
static int view_basis(const rbf_camera *cam, double up[3], double right[3])
{
    double fwd[3];
    int a;
    for (a = 0; a < 3; ++a) {
        fwd[a] = cam->look_at[a] - cam->eye[a];
        up[a] = cam->up[a];
    }
    if (!normalize(fwd) || !normalize(up))
        return 0;
    cross(fwd, up, right);
    return normalize(right);
}

void rbfv_orbit(rbf_camera *cam, double yaw_degrees, double pitch_degrees)
{
    double off[3], up[3], right[3], dist, angle, limit;
    int a;
    if (!view_basis(cam, up, right))
        return;
    for (a = 0; a < 3; ++a)
        off[a] = cam->eye[a] - cam->look_at[a];
    dist = sqrt(dot(off, off));
    rotate(off, up, -yaw_degrees * PI_D / 180.0);
    /* pitch: clamp the angle between off and up to the margin */
    angle = acos(fmax(-1.0, fmin(1.0, dot(off, up) / dist))) * 180.0 / PI_D;
    limit = angle - POLE_MARGIN_DEG; /* largest allowed pitch towards +up */
    if (pitch_degrees > limit)
        pitch_degrees = limit;
    limit = angle - (180.0 - POLE_MARGIN_DEG); /* most negative allowed */
    if (pitch_degrees < limit)
        pitch_degrees = limit;
    {
        double fwd[3]; /* the right vector after the yaw */
        for (a = 0; a < 3; ++a)
            fwd[a] = -off[a];
        cross(fwd, up, right);
        if (!normalize(right))
            return;
    }
    rotate(off, right, -pitch_degrees * PI_D / 180.0); /* + moves the eye towards up */
    for (a = 0; a < 3; ++a)
        cam->eye[a] = cam->look_at[a] + off[a];
}

void rbfv_pan(rbf_camera *cam, double dx, double dy)
{
    double up[3], right[3], fwd[3], vup[3], dist, height;
    int a;
    if (!view_basis(cam, up, right))
        return;
    for (a = 0; a < 3; ++a)
        fwd[a] = cam->look_at[a] - cam->eye[a];
    dist = sqrt(dot(fwd, fwd));
    normalize(fwd);
    cross(right, fwd, vup); /* the screen's up, orthogonal to the view */
    height = cam->projection == RBF_ORTHOGRAPHIC
                 ? cam->height
                 : 2.0 * dist * tan(0.5 * cam->fovy_degrees * PI_D / 180.0);
    for (a = 0; a < 3; ++a) {
        double m = -dx * height * right[a] - dy * height * vup[a];
        cam->eye[a] += m;
        cam->look_at[a] += m;
    }
}

void rbfv_zoom(rbf_camera *cam, double factor)
{
    int a;
    if (!(factor > 0.0))
        return;
    if (cam->projection == RBF_ORTHOGRAPHIC) {
        cam->height *= factor;
        return;
    }
    for (a = 0; a < 3; ++a)
        cam->eye[a] = cam->look_at[a] + (cam->eye[a] - cam->look_at[a]) * factor;
}
