/* Camera fit (rbfvol.h: rbf_camera_fit): a view that frames the supports of a
 * set of particles with the silhouettes' exact extent on the image. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/error.h"
#include "scene/particles.h"
#include "scene/scene.h"
#include "camera/fit_stages.h"
#include "camera/vec3.h"

#define PI_D 3.14159265358979323846
#define SAMPLE_MAX 65536 /* particles sampled for the outlier rule's medians */

/* Centre of sphere i in world coordinates; returns its radius (sigma r). */
static double sphere_at(const spheres *s, size_t i, double c[3])
{
    if (s->xyz) {
        for (int a = 0; a < 3; ++a)
            c[a] = s->xyz[3 * i + a];
        return s->sigma * (s->radii ? s->radii[i] : s->radius);
    }
    c[0] = s->p->center[0] + s->p->x[i];
    c[1] = s->p->center[1] + s->p->y[i];
    c[2] = s->p->center[2] + s->p->z[i];
    return s->sigma * (s->p->radius ? s->p->radius[i] : s->p->radius_const);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double quantile(double *v, size_t n, double q)
{
    qsort(v, n, sizeof *v, cmp_double);
    return v[(size_t)(q * (double)(n - 1))];
}

static double dist2(const double c[3], const double m[3])
{
    double d[3] = {c[0] - m[0], c[1] - m[1], c[2] - m[2]};
    return dot3(d, d);
}

size_t rbf_fit_sample_stride(size_t n_total)
{
    return n_total > SAMPLE_MAX ? n_total / SAMPLE_MAX : 1;
}

rbf_status fit_cut_of_sample(size_t n_total, size_t m, const double *centres, rbf_fit_cut *cut)
{
    size_t i;
    double *v;
    cut->center[0] = cut->center[1] = cut->center[2] = 0.0;
    cut->cut2 = INFINITY;
    if (n_total <= 3)
        return RBF_OK;
    v = (double *)malloc((m + 1) * sizeof *v);
    if (!v)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "camera fit: no memory for the outlier sample");
    for (int a = 0; a < 3; ++a) {
        for (i = 0; i < m; ++i)
            v[i] = centres[3 * i + a];
        cut->center[a] = quantile(v, m, 0.5);
    }
    for (i = 0; i < m; ++i)
        v[i] = dist2(centres + 3 * i, cut->center);
    double q95 = sqrt(quantile(v, m, 0.95));
    if (q95 > 0.0)
        cut->cut2 = 16.0 * q95 * q95; /* (4 q95)^2 */
    free(v);
    return RBF_OK;
}

/* The outlier rule of rbf_camera_fit_spec over s itself: its median centre
 * and squared cut distance, from at most SAMPLE_MAX spheres. */
static rbf_status outlier_cut(const spheres *s, rbf_fit_cut *cut)
{
    size_t stride = rbf_fit_sample_stride(s->n), m, i;
    double *c = (double *)malloc(3 * ((s->n + stride - 1) / stride + 1) * sizeof *c);
    rbf_status st;
    if (!c)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "camera fit: no memory for the outlier sample");
    for (m = 0, i = 0; i < s->n; i += stride)
        sphere_at(s, i, c + 3 * m++);
    st = fit_cut_of_sample(s->n, m, c, cut);
    free(c);
    return st;
}

static int finite3(const double v[3]) { return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]); }

static int unit3(const double v[3], double out[3])
{
    double l = sqrt(dot3(v, v));
    if (!(l > 0.0) || !isfinite(l))
        return 0;
    for (int a = 0; a < 3; ++a)
        out[a] = v[a] / l;
    return 1;
}

/* The view's orthonormal basis: right, up and back (towards the eye). */
static rbf_status view_basis(const char *what, const double direction[3], const double up[3],
                             double right[3], double u[3], double back[3])
{
    double fwd[3], r[3], un[3];
    if (!finite3(direction) || !unit3(direction, back))
        return rbf_fail(RBF_ERR_BAD_CAMERA, "%s: direction (%g, %g, %g) must be finite and "
                        "non-zero", what, direction[0], direction[1], direction[2]);
    if (!finite3(up) || !unit3(up, un))
        return rbf_fail(RBF_ERR_BAD_CAMERA, "%s: up (%g, %g, %g) must be finite and non-zero",
                        what, up[0], up[1], up[2]);
    for (int a = 0; a < 3; ++a)
        fwd[a] = -back[a];
    cross3(fwd, un, r);
    if (!(sqrt(dot3(r, r)) > 1e-9) || !unit3(r, right))
        return rbf_fail(RBF_ERR_BAD_CAMERA, "%s: up (%g, %g, %g) is parallel to the view "
                        "direction (%g, %g, %g)", what, up[0], up[1], up[2], direction[0],
                        direction[1], direction[2]);
    cross3(right, fwd, u);
    return RBF_OK;
}

static rbf_status check_spec(const rbf_camera_fit_spec *spec)
{
    if (spec->projection != RBF_PERSPECTIVE && spec->projection != RBF_ORTHOGRAPHIC)
        return rbf_fail(RBF_ERR_BAD_CAMERA, "camera fit: projection = %d is not an "
                        "rbf_projection", (int)spec->projection);
    if (spec->projection == RBF_PERSPECTIVE &&
        !(spec->fovy_degrees > 0.0 && spec->fovy_degrees < 180.0))
        return rbf_fail(RBF_ERR_BAD_CAMERA, "camera fit: fovy_degrees = %g must be in (0, 180)",
                        spec->fovy_degrees);
    if (!(spec->fill > 0.0 && spec->fill <= 1.0))
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "camera fit: fill = %g must be in (0, 1]",
                        spec->fill);
    if (!(spec->aspect > 0.0 && isfinite(spec->aspect)))
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "camera fit: aspect = %g must be finite and > 0",
                        spec->aspect);
    return RBF_OK;
}

/* Per image axis (e = right or up) of a perspective fit: the eye's offset along
 * the axis and its least coordinate along back for which every sphere lies
 * inside the wedge of half-angle theta (tan theta = fill * half-extent): with
 * A = max(w + (r + x cos)/sin), B = max(w + (r - x cos)/sin) over the spheres
 * (x, w their coordinates along the axis and back), the eye at offset s needs
 * back >= max(A - s cot, B + s cot), least at s = (A - B) / (2 cot). */
typedef struct axis_fit {
    double cos_t, sin_t, a, b;
} axis_fit;

static void axis_add(axis_fit *f, double x, double w, double r)
{
    double pa = w + (r + x * f->cos_t) / f->sin_t, pb = w + (r - x * f->cos_t) / f->sin_t;
    f->a = pa > f->a ? pa : f->a;
    f->b = pb > f->b ? pb : f->b;
}

/* The horizontal and vertical wedges of spec, holding e's maxima. */
static void wedges(const rbf_camera_fit_spec *spec, const rbf_fit_extent *e, axis_fit *fx,
                   axis_fit *fy)
{
    double t = tan(0.5 * spec->fovy_degrees * PI_D / 180.0) * spec->fill;
    double tx = atan(t * spec->aspect), ty = atan(t);
    axis_fit x = {cos(tx), sin(tx), e->wedge[0], e->wedge[1]};
    axis_fit y = {cos(ty), sin(ty), e->wedge[2], e->wedge[3]};
    *fx = x;
    *fy = y;
}

/* The radius that frames a lone point of radius 0 (0 for any other extent). */
static double floor_radius(const rbf_fit_extent *e)
{
    const double *lo = e->lo, *hi = e->hi;
    if (!(hi[0] - lo[0] > 0.0) && !(hi[1] - lo[1] > 0.0))
        return 1e-6 * fmax(1.0, fmax(fabs(lo[0]), fmax(fabs(lo[1]), fabs(lo[2]))));
    return 0.0;
}

rbf_fit_extent rbf_fit_extent_empty(void)
{
    rbf_fit_extent e;
    for (int a = 0; a < 3; ++a) {
        e.lo[a] = INFINITY;
        e.hi[a] = -INFINITY;
    }
    for (int k = 0; k < 4; ++k)
        e.wedge[k] = -INFINITY;
    e.left = 0;
    return e;
}

rbf_status fit_setup(const rbf_camera_fit_spec *spec, fit_basis *b)
{
    rbf_status st = check_spec(spec);
    return st ? st : view_basis("camera fit", spec->direction, spec->up, b->right, b->up, b->back);
}

void fit_extent(const spheres *s, const rbf_fit_cut *cut, const fit_basis *b, rbf_fit_extent *e)
{
    double c[3];
    for (size_t i = 0; i < s->n; ++i) {
        double r = sphere_at(s, i, c), q[3];
        if (cut->cut2 < INFINITY && dist2(c, cut->center) > cut->cut2) {
            ++e->left;
            continue;
        }
        if (b) {
            q[0] = dot3(c, b->right);
            q[1] = dot3(c, b->up);
            q[2] = dot3(c, b->back);
        } else {
            memcpy(q, c, sizeof q);
        }
        for (int a = 0; a < 3; ++a) {
            e->lo[a] = q[a] - r < e->lo[a] ? q[a] - r : e->lo[a];
            e->hi[a] = q[a] + r > e->hi[a] ? q[a] + r : e->hi[a];
        }
    }
}

void fit_wedge(const spheres *s, const rbf_fit_cut *cut, const fit_basis *b,
               const rbf_camera_fit_spec *spec, const rbf_fit_extent *all, rbf_fit_extent *e)
{
    double floor_r = floor_radius(all), c[3];
    axis_fit fx, fy;
    wedges(spec, e, &fx, &fy);
    for (size_t i = 0; i < s->n; ++i) {
        double r = fmax(sphere_at(s, i, c), floor_r);
        if (cut->cut2 < INFINITY && dist2(c, cut->center) > cut->cut2)
            continue;
        axis_add(&fx, dot3(c, b->right), dot3(c, b->back), r);
        axis_add(&fy, dot3(c, b->up), dot3(c, b->back), r);
    }
    e->wedge[0] = fx.a;
    e->wedge[1] = fx.b;
    e->wedge[2] = fy.a;
    e->wedge[3] = fy.b;
}

rbf_status fit_finish(const rbf_camera_fit_spec *spec, const fit_basis *b, const rbf_fit_extent *e,
                      rbf_camera *camera, size_t *outliers)
{
    double lo[3], hi[3], floor_r = floor_radius(e);
    if (!(e->hi[0] >= e->lo[0]))
        return rbf_fail(RBF_ERR_NO_PARTICLES, "camera fit: no sphere to frame");
    for (int a = 0; a < 3; ++a) { /* one point of radius 0: a small sphere around it */
        lo[a] = e->lo[a] - floor_r;
        hi[a] = e->hi[a] + floor_r;
    }
    double mid[3], depth = hi[2] - lo[2], ex, ey, eb;
    for (int a = 0; a < 3; ++a)
        mid[a] = 0.5 * (lo[a] + hi[a]);
    *camera = rbf_camera_default();
    camera->projection = spec->projection;
    camera->fovy_degrees = spec->projection == RBF_PERSPECTIVE ? spec->fovy_degrees : 40.0;
    if (spec->projection == RBF_ORTHOGRAPHIC) {
        double h = fmax(hi[1] - lo[1], (hi[0] - lo[0]) / spec->aspect) / spec->fill;
        camera->height = h;
        ex = mid[0];
        ey = mid[1];
        eb = hi[2] + fmax(0.5 * depth, 0.5 * h); /* rays start on the eye's plane */
    } else {
        axis_fit fx, fy;
        wedges(spec, e, &fx, &fy);
        ex = (fx.a - fx.b) / (2.0 * fx.cos_t / fx.sin_t);
        ey = (fy.a - fy.b) / (2.0 * fy.cos_t / fy.sin_t);
        eb = fmax(0.5 * (fx.a + fx.b), 0.5 * (fy.a + fy.b));
        if (!(eb > hi[2]))
            eb = hi[2] + 0.5 * depth + floor_r;
        camera->height = 2.0 * (eb - mid[2]) * tan(0.5 * spec->fovy_degrees * PI_D / 180.0);
    }
    for (int a = 0; a < 3; ++a) {
        camera->eye[a] = ex * b->right[a] + ey * b->up[a] + eb * b->back[a];
        camera->look_at[a] = ex * b->right[a] + ey * b->up[a] + mid[2] * b->back[a];
        camera->up[a] = b->up[a];
    }
    if (!finite3(camera->eye) || !(camera->height > 0.0) || !isfinite(camera->height))
        return rbf_fail(RBF_ERR_BAD_CAMERA, "camera fit: the spheres' extent overflows a camera "
                        "in double precision");
    if (outliers)
        *outliers = (size_t)e->left;
    return rbf_ok();
}

static rbf_status fit(const spheres *s, const rbf_camera_fit_spec *spec, rbf_camera *camera,
                      size_t *outliers)
{
    rbf_fit_cut cut = {{0.0, 0.0, 0.0}, INFINITY};
    rbf_fit_extent e = rbf_fit_extent_empty();
    fit_basis b;
    rbf_status st;
    if ((st = fit_setup(spec, &b)) || (!spec->keep_outliers && (st = outlier_cut(s, &cut))))
        return st;
    fit_extent(s, &cut, &b, &e); /* pass 1: the orthographic extent */
    if (spec->projection == RBF_PERSPECTIVE)
        fit_wedge(s, &cut, &b, spec, &e, &e); /* pass 2: the wedges */
    return fit_finish(spec, &b, &e, camera, outliers);
}

rbf_camera_fit_spec rbf_camera_fit_spec_default(void)
{
    rbf_camera_fit_spec s;
    memset(&s, 0, sizeof s);
    s.fovy_degrees = 40.0;
    s.fill = 0.85;
    s.aspect = 1.0;
    rbf_camera_fit_view("iso", NULL, &s);
    return s;
}

/* v turned by the least rotation that takes unit a to unit b (a = -b: half a
 * turn about x, or about z when a is along x). */
static void turn(const double a[3], const double b[3], double v[3])
{
    double k[3], kv[3], c = dot3(a, b), out[3];
    cross3(a, b, k);
    double s = sqrt(dot3(k, k));
    if (s < 1e-12) {
        if (c > 0.0)
            return;
        double axis[3] = {fabs(a[0]) < 0.9 ? 1.0 : 0.0, 0.0, fabs(a[0]) < 0.9 ? 0.0 : 1.0};
        double d = dot3(axis, v);
        for (int i = 0; i < 3; ++i)
            v[i] = 2.0 * d * axis[i] - v[i]; /* half a turn about axis */
        return;
    }
    for (int i = 0; i < 3; ++i)
        k[i] /= s;
    cross3(k, v, kv);
    double d = dot3(k, v);
    for (int i = 0; i < 3; ++i)
        out[i] = v[i] * c + kv[i] * s + k[i] * d * (1.0 - c);
    memcpy(v, out, sizeof out);
}

rbf_status rbf_camera_fit_view(const char *name, const double up[3], rbf_camera_fit_spec *spec)
{
    static const struct {
        const char *name;
        double dir[3], up[3];
    } views[] = {
        {"iso", {0.50, 0.38, 0.78}, {0, 1, 0}}, {"x", {1, 0, 0}, {0, 1, 0}},
        {"-x", {-1, 0, 0}, {0, 1, 0}},          {"y", {0, 1, 0}, {0, 0, -1}},
        {"-y", {0, -1, 0}, {0, 0, 1}},          {"z", {0, 0, 1}, {0, 1, 0}},
        {"-z", {0, 0, -1}, {0, 1, 0}},
    };
    size_t k;
    double r[3], u[3], b[3];
    if (!name || !spec)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s is NULL", name ? "spec" : "name");
    for (k = 0; k < sizeof views / sizeof views[0]; ++k)
        if (strcmp(views[k].name, name) == 0)
            break;
    if (k == sizeof views / sizeof views[0])
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "camera fit: unknown view '%s' (iso, x, -x, y, "
                        "-y, z, -z)", name);
    double dir[3], vup[3];
    memcpy(dir, views[k].dir, sizeof dir);
    memcpy(vup, views[k].up, sizeof vup);
    if (up) {
        double un[3];
        if (!finite3(up) || !unit3(up, un))
            return rbf_fail(RBF_ERR_BAD_CAMERA, "camera fit: up (%g, %g, %g) must be finite and "
                            "non-zero", up[0], up[1], up[2]);
        if (k == 0)
            turn(views[0].up, un, dir);
        memcpy(vup, un, sizeof vup);
    }
    char what[64];
    snprintf(what, sizeof what, "camera fit: view '%s'", views[k].name);
    rbf_status st = view_basis(what, dir, vup, r, u, b);
    if (st)
        return st;
    memcpy(spec->direction, dir, sizeof dir);
    memcpy(spec->up, vup, sizeof vup);
    spec->projection = k == 0 ? RBF_PERSPECTIVE : RBF_ORTHOGRAPHIC;
    return rbf_ok();
}

rbf_status fit_check_spheres(const char *what, size_t n, const float *xyz, const float *radii,
                                float radius, float sigma)
{
    if (n == 0)
        return rbf_fail(RBF_ERR_NO_PARTICLES, "%s: n = 0: no particles to frame", what);
    if (!(sigma > 0.0f) || !isfinite(sigma))
        return rbf_fail(RBF_ERR_BAD_SIGMA, "%s: sigma = %g must be finite and > 0", what,
                        (double)sigma);
    if (!radii && (!(radius >= 0.0f) || !isfinite(radius)))
        return rbf_fail(RBF_ERR_BAD_RADIUS, "%s: radius = %g must be finite and >= 0", what,
                        (double)radius);
    for (size_t i = 0; i < n; ++i) {
        if (!isfinite(xyz[3 * i]) || !isfinite(xyz[3 * i + 1]) || !isfinite(xyz[3 * i + 2]))
            return rbf_fail(RBF_ERR_NONFINITE_POSITION, "%s: xyz of particle %zu is not "
                            "finite", what, i);
        if (radii && (!(radii[i] >= 0.0f) || !isfinite(radii[i])))
            return rbf_fail(RBF_ERR_BAD_RADIUS, "%s: radii[%zu] = %g must be finite "
                            "and >= 0", what, i, (double)radii[i]);
    }
    return RBF_OK;
}

rbf_status rbf_support_box(size_t n, const float *xyz, const float *radii, float radius,
                           float sigma, int keep_outliers, double lo[3], double hi[3],
                           size_t *outliers)
{
    spheres s = {n, xyz, radii, radius, NULL, sigma};
    rbf_fit_cut cut = {{0.0, 0.0, 0.0}, INFINITY};
    rbf_fit_extent e = rbf_fit_extent_empty();
    rbf_status st;
    if (!xyz || !lo || !hi)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s is NULL", !xyz ? "xyz" : !lo ? "lo" : "hi");
    if ((st = fit_check_spheres("support box", n, xyz, radii, radius, sigma)))
        return st;
    if (!keep_outliers && (st = outlier_cut(&s, &cut)))
        return st;
    fit_extent(&s, &cut, NULL, &e);
    memcpy(lo, e.lo, sizeof e.lo);
    memcpy(hi, e.hi, sizeof e.hi);
    if (outliers)
        *outliers = (size_t)e.left;
    return rbf_ok();
}

rbf_status rbf_camera_fit(size_t n, const float *xyz, const float *radii, float radius,
                          float sigma, const rbf_camera_fit_spec *spec, rbf_camera *camera,
                          size_t *outliers)
{
    spheres s = {n, xyz, radii, radius, NULL, sigma};
    rbf_status st;
    if (!xyz || !spec || !camera)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s is NULL",
                        !xyz ? "xyz" : !spec ? "spec" : "camera");
    if ((st = fit_check_spheres("camera fit", n, xyz, radii, radius, sigma)))
        return st;
    return fit(&s, spec, camera, outliers);
}

rbf_status rbf_camera_fit_scene(const rbf_scene *scene, float sigma,
                                const rbf_camera_fit_spec *spec, rbf_camera *camera,
                                size_t *outliers)
{
    if (!scene || !spec || !camera)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s is NULL",
                        !scene ? "scene" : !spec ? "spec" : "camera");
    if (!scene->committed)
        return rbf_fail(RBF_ERR_NOT_COMMITTED, "camera fit: the scene is not committed (or "
                        "changed since its commit)");
    if (!(sigma > 0.0f) || !isfinite(sigma))
        return rbf_fail(RBF_ERR_BAD_SIGMA, "camera fit: sigma = %g must be finite and > 0",
                        (double)sigma);
    spheres s = {scene->p.n, NULL, NULL, 0.0f, &scene->p, sigma};
    if (s.n == 0)
        return rbf_fail(RBF_ERR_NO_PARTICLES, "camera fit: the scene has no particles");
    return fit(&s, spec, camera, outliers);
}
