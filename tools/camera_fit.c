/* Camera fit to the supports and orbits (camera_fit.h). */
#include "camera_fit.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI_D 3.14159265358979323846
#define SAMPLE_MAX 65536 /* particles sampled for the medians and percentiles */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Value at fraction q of the sorted v[0..n). */
static double quantile(double *v, size_t n, double q)
{
    size_t k = (size_t)(q * (double)(n - 1));
    qsort(v, n, sizeof *v, cmp_double);
    return v[k];
}

static double dist2(const float *c, const double m[3])
{
    double dx = c[0] - m[0], dy = c[1] - m[1], dz = c[2] - m[2];
    return dx * dx + dy * dy + dz * dz;
}

size_t rbft_support_box(const rbft_particles *p, float sigma, double lo[3], double hi[3])
{
    size_t n = p->n, stride = n > SAMPLE_MAX ? n / SAMPLE_MAX : 1, m = 0, i, left = 0;
    double med[3] = {0.0, 0.0, 0.0}, cut2 = INFINITY;
    double *v = (double *)malloc(((n + stride - 1) / stride + 1) * sizeof *v);
    int a;
    if (v && n > 3) {
        for (a = 0; a < 3; ++a) {
            for (m = 0, i = 0; i < n; i += stride)
                v[m++] = p->xyz[3 * i + a];
            med[a] = quantile(v, m, 0.5);
        }
        for (m = 0, i = 0; i < n; i += stride)
            v[m++] = dist2(p->xyz + 3 * i, med);
        {
            double q95 = sqrt(quantile(v, m, 0.95));
            if (q95 > 0.0)
                cut2 = 16.0 * q95 * q95; /* (4 q95)^2 */
        }
    }
    free(v);
    for (a = 0; a < 3; ++a) {
        lo[a] = INFINITY;
        hi[a] = -INFINITY;
    }
    for (i = 0; i < n; ++i) {
        const float *c = p->xyz + 3 * i;
        double r = (double)sigma * (p->radii ? p->radii[i] : p->radius);
        if (dist2(c, med) > cut2) {
            ++left;
            continue;
        }
        for (a = 0; a < 3; ++a) {
            if (c[a] - r < lo[a])
                lo[a] = c[a] - r;
            if (c[a] + r > hi[a])
                hi[a] = c[a] + r;
        }
    }
    return left;
}

rbft_status rbft_camera_fit(const rbft_particles *p, float sigma, const rbf_camera_fit_spec *spec,
                            rbf_camera *cam, size_t *outliers, rbft_error *err)
{
    rbf_camera_fit_spec def = rbf_camera_fit_spec_default();
    if (rbf_camera_fit(p->n, p->xyz, p->radii, p->radius, sigma, spec ? spec : &def, cam,
                       outliers) != RBF_OK)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "%s", rbf_last_error());
    return RBFT_OK;
}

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
