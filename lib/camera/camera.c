#include "camera/camera.h"

#include <math.h>

#include "runtime/error.h"
#include "camera/vec3.h"

rbf_camera rbf_camera_default(void)
{
    rbf_camera c = {RBF_PERSPECTIVE, {0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 45.0, 2.0};
    return c;
}

static int finite3(const double v[3]) { return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]); }

/* The camera's axes (unit forward f, right r, up u) and the image plane's
 * half extent (hw, hh), after every check of the camera's values. */
static rbf_status camera_axes(const rbf_camera *cam, int width, int height, double f[3],
                              double r[3], double u[3], double *hw_out, double *hh_out)
{
    if (!cam)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "camera is NULL");
    if (!finite3(cam->eye) || !finite3(cam->look_at) || !finite3(cam->up))
        return rbf_fail(RBF_ERR_BAD_CAMERA, "camera eye, look_at and up must be finite");
    for (int a = 0; a < 6; ++a) {
        const double v = a < 3 ? cam->eye[a] : cam->look_at[a - 3];
        if (fabs(v) > RBF_COORD_MAX)
            return rbf_fail(RBF_ERR_BAD_CAMERA,
                            "camera %s[%d] = %g is outside the representable range "
                            "|coordinate| <= %g",
                            a < 3 ? "eye" : "look_at", a % 3, v, RBF_COORD_MAX);
    }
    for (int a = 0; a < 3; ++a)
        f[a] = cam->look_at[a] - cam->eye[a];
    double flen = sqrt(dot3(f, f));
    /* relative to the coordinates' size only: a scene (and camera) of size
     * 1e-13 is as valid as one of size 1 */
    double scale = sqrt(dot3(cam->eye, cam->eye)) + sqrt(dot3(cam->look_at, cam->look_at));
    if (flen == 0.0)
        return rbf_fail(RBF_ERR_BAD_CAMERA, "camera eye equals look_at: no view direction");
    if (!(flen > 1e-12 * scale))
        return rbf_fail(RBF_ERR_BAD_CAMERA,
                        "camera eye and look_at are %g apart at coordinates of size %g: too "
                        "close for a view direction in double precision",
                        flen, scale);
    for (int a = 0; a < 3; ++a)
        f[a] /= flen;
    /* up is a direction: scaled to its largest component first, so any finite
     * length works */
    double umax = fmax(fabs(cam->up[0]), fmax(fabs(cam->up[1]), fabs(cam->up[2])));
    double up[3] = {0, 0, 0};
    for (int a = 0; a < 3 && umax > 0.0; ++a)
        up[a] = cam->up[a] / umax;
    double ulen = sqrt(dot3(up, up));
    cross3(f, up, r);
    double rlen = sqrt(dot3(r, r));
    if (!(ulen > 0.0) || !(rlen > 1e-9 * ulen))
        return rbf_fail(RBF_ERR_BAD_CAMERA, "camera up is zero or parallel to the view direction");
    for (int a = 0; a < 3; ++a)
        r[a] /= rlen;
    cross3(r, f, u);
    double aspect = (double)width / (double)height, hh;
    if (cam->projection == RBF_PERSPECTIVE) {
        if (!(cam->fovy_degrees > 0.0 && cam->fovy_degrees < 180.0))
            return rbf_fail(RBF_ERR_BAD_CAMERA, "fovy_degrees = %g must be in (0, 180)",
                            cam->fovy_degrees);
        hh = tan(0.5 * cam->fovy_degrees * 3.14159265358979323846 / 180.0);
    } else if (cam->projection == RBF_ORTHOGRAPHIC) {
        if (!(cam->height > 0.0 && isfinite(cam->height)))
            return rbf_fail(RBF_ERR_BAD_CAMERA, "orthographic height = %g must be > 0", cam->height);
        hh = 0.5 * cam->height;
    } else {
        return rbf_fail(RBF_ERR_BAD_CAMERA, "projection = %d is not an rbf_projection",
                        (int)cam->projection);
    }
    *hw_out = aspect * hh;
    *hh_out = hh;
    return RBF_OK;
}

rbf_status rbf_camera_check(const rbf_camera *cam, int width, int height)
{
    double f[3], r[3], u[3], hw, hh;
    return camera_axes(cam, width, height, f, r, u, &hw, &hh);
}

rbf_status rbf_view_setup(const rbf_camera *cam, int width, int height, rbf_view *v)
{
    double f[3], r[3], u[3], hw, hh;
    rbf_status st = camera_axes(cam, width, height, f, r, u, &hw, &hh);
    if (st)
        return st;
    for (int a = 0; a < 3; ++a) {
        /* image-plane point of pixel corner (0, 0), and steps per pixel */
        double corner = -hw * r[a] + hh * u[a];
        double step_i = 2.0 * hw / width * r[a];
        double step_j = -2.0 * hh / height * u[a];
        if (cam->projection == RBF_PERSPECTIVE) {
            v->o00[a] = cam->eye[a];
            v->ou[a] = v->ov[a] = 0.0;
            v->d00[a] = f[a] + corner;
            v->du[a] = step_i;
            v->dv[a] = step_j;
        } else {
            v->o00[a] = cam->eye[a] + corner;
            v->ou[a] = step_i;
            v->ov[a] = step_j;
            v->d00[a] = f[a];
            v->du[a] = v->dv[a] = 0.0;
        }
    }
    return RBF_OK;
}

void rbf_view_ray(const rbf_view *v, int i, int j, double o[3], double d[3])
{
    const double si = i + 0.5, sj = j + 0.5;
    for (int a = 0; a < 3; ++a) {
        o[a] = v->o00[a] + si * v->ou[a] + sj * v->ov[a];
        d[a] = v->d00[a] + si * v->du[a] + sj * v->dv[a];
    }
    double len = sqrt(dot3(d, d));
    for (int a = 0; a < 3; ++a)
        d[a] /= len;
}

double rbf_view_near(const rbf_view *v, const double lo[3], const double hi[3])
{
    const int ortho = v->du[0] == 0.0 && v->du[1] == 0.0 && v->du[2] == 0.0 &&
                      v->dv[0] == 0.0 && v->dv[1] == 0.0 && v->dv[2] == 0.0;
    if (!ortho) { /* rays leave the eye with unit directions: its distance to the box */
        double d2 = 0.0;
        for (int a = 0; a < 3; ++a) {
            const double e = v->o00[a];
            const double gap = e < lo[a] ? lo[a] - e : (e > hi[a] ? e - hi[a] : 0.0);
            d2 += gap * gap;
        }
        return sqrt(d2);
    }
    /* rays start on the plane through o00 normal to the (unit) direction d00:
     * the box's nearest corner along d00 */
    double near = INFINITY;
    for (int c = 0; c < 8; ++c) {
        double t = 0.0;
        for (int a = 0; a < 3; ++a)
            t += (((c >> a) & 1 ? hi[a] : lo[a]) - v->o00[a]) * v->d00[a];
        near = t < near ? t : near;
    }
    return near > 0.0 ? near : 0.0;
}
