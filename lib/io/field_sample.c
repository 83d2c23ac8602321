/* Low-resolution sampling of Phi along camera rays (rbfvol_io.h: rbf_phi_sample),
 * for transfer-function ranges chosen from the data. A uniform grid of its own
 * finds the particles near a sample: the scene's BVH and the reference's grid
 * need a committed scene, and this runs on a container before any scene. */
#include "io_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI_D 3.14159265358979323846
#define GRID_MAX 64               /* cells per axis at most */
#define INSERT_MAX (32u << 20)    /* particle-in-cell entries at most */

/* The particles as the sampler reads them: float centres (the container's, or
 * a copy of its doubles), radii, values, field ids. */
typedef struct cloud {
    size_t n;
    const float *xyz;
    const float *radii;
    float radius;
    const float *values;
    float value;
    const uint32_t *fields;
    uint32_t num_fields;
} cloud;

typedef struct grid {
    double lo[3], cell;
    int dim[3];
    uint32_t *start; /* dim^3 + 1 offsets into ids */
    uint32_t *ids;
} grid;

static float radius_of(const cloud *p, size_t i)
{
    return p->radii ? p->radii[i] : p->radius;
}

static int cell_range(const grid *g, double c, double r, int a, int *c0, int *c1)
{
    double u0 = (c - r - g->lo[a]) / g->cell, u1 = (c + r - g->lo[a]) / g->cell;
    *c0 = u0 < 0 ? 0 : (int)u0;
    *c1 = u1 >= g->dim[a] ? g->dim[a] - 1 : (int)u1;
    return *c0 <= *c1;
}

/* Counting sort of particles into every cell their support touches. */
static int grid_build(grid *g, const cloud *p, float sigma, const double lo[3],
                      const double hi[3])
{
    double ext = 0.0, rsum = 0.0;
    size_t i, total, cells;
    uint32_t *fill;
    int a, pass;
    for (a = 0; a < 3; ++a)
        ext = hi[a] - lo[a] > ext ? hi[a] - lo[a] : ext;
    total = 0;
    for (i = 0; i < p->n; i += 1 + p->n / 4096) {
        rsum += sigma * radius_of(p, i);
        ++total;
    }
    g->cell = rsum / (double)total; /* about one support radius per cell */
    if (g->cell < ext / GRID_MAX)
        g->cell = ext / GRID_MAX;
    if (!(g->cell > 0.0))
        g->cell = 1.0;
    for (;;) {
        cells = 1;
        for (a = 0; a < 3; ++a) {
            g->lo[a] = lo[a];
            g->dim[a] = (int)((hi[a] - lo[a]) / g->cell) + 1;
            if (g->dim[a] > GRID_MAX)
                g->dim[a] = GRID_MAX;
            cells *= (size_t)g->dim[a];
        }
        g->start = (uint32_t *)calloc(cells + 1, sizeof *g->start);
        if (!g->start)
            return 0;
        total = 0;
        for (i = 0; i < p->n && total <= INSERT_MAX; ++i) {
            const float *c = p->xyz + 3 * i;
            double r = sigma * radius_of(p, i);
            int c0[3], c1[3];
            if (cell_range(g, c[0], r, 0, &c0[0], &c1[0]) &&
                cell_range(g, c[1], r, 1, &c0[1], &c1[1]) &&
                cell_range(g, c[2], r, 2, &c0[2], &c1[2]))
                total += (size_t)(c1[0] - c0[0] + 1) * (size_t)(c1[1] - c0[1] + 1) *
                         (size_t)(c1[2] - c0[2] + 1);
        }
        if (total <= INSERT_MAX)
            break;
        free(g->start); /* big supports: coarser cells */
        g->start = NULL;
        g->cell *= 2.0;
    }
    g->ids = (uint32_t *)malloc((total ? total : 1) * sizeof *g->ids);
    fill = (uint32_t *)malloc(cells * sizeof *fill);
    if (!g->ids || !fill) {
        free(fill);
        return 0;
    }
    for (pass = 0; pass < 2; ++pass) {
        if (pass == 1) { /* counts to offsets: cell k holds ids[start[k] .. start[k+1]) */
            size_t k;
            for (k = 1; k <= cells; ++k)
                g->start[k] += g->start[k - 1];
            memcpy(fill, g->start, cells * sizeof *fill);
        }
        for (i = 0; i < p->n; ++i) {
            const float *c = p->xyz + 3 * i;
            double r = sigma * radius_of(p, i);
            int c0[3], c1[3], x, y, z;
            if (!cell_range(g, c[0], r, 0, &c0[0], &c1[0]) ||
                !cell_range(g, c[1], r, 1, &c0[1], &c1[1]) ||
                !cell_range(g, c[2], r, 2, &c0[2], &c1[2]))
                continue;
            for (z = c0[2]; z <= c1[2]; ++z)
                for (y = c0[1]; y <= c1[1]; ++y)
                    for (x = c0[0]; x <= c1[0]; ++x) {
                        size_t k = ((size_t)z * g->dim[1] + y) * g->dim[0] + x;
                        if (pass == 0)
                            g->start[k + 1]++;
                        else
                            g->ids[fill[k]++] = (uint32_t)i;
                    }
        }
    }
    free(fill);
    return 1;
}

/* Phi_m at x for every field into phi[0..num_fields). */
static void eval(const grid *g, const cloud *p, float sigma, float kappa, const double x[3],
                 double *phi)
{
    int c[3], a;
    uint32_t k, j;
    size_t cell;
    for (a = 0; a < (int)p->num_fields; ++a)
        phi[a] = 0.0;
    for (a = 0; a < 3; ++a) {
        double u = (x[a] - g->lo[a]) / g->cell;
        if (u < 0 || u >= g->dim[a])
            return;
        c[a] = (int)u;
    }
    cell = ((size_t)c[2] * g->dim[1] + c[1]) * g->dim[0] + c[0];
    for (k = g->start[cell], j = g->start[cell + 1]; k < j; ++k) {
        uint32_t i = g->ids[k];
        const float *q = p->xyz + 3 * i;
        double r = radius_of(p, i), dx = x[0] - q[0], dy = x[1] - q[1], dz = x[2] - q[2];
        double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 <= (double)sigma * sigma * r * r)
            phi[p->fields ? p->fields[i] : 0] +=
                (double)kappa * (p->values ? p->values[i] : p->value) * exp(-d2 / (2.0 * r * r));
    }
}

/* Entry and exit of the ray o + t d through the box, t >= 0. */
static int clip(const double o[3], const double d[3], const double lo[3], const double hi[3],
                double *t0, double *t1)
{
    int a;
    *t0 = 0.0;
    *t1 = INFINITY;
    for (a = 0; a < 3; ++a) {
        double inv = 1.0 / d[a], u = (lo[a] - o[a]) * inv, v = (hi[a] - o[a]) * inv;
        if (u > v) {
            double w = u;
            u = v;
            v = w;
        }
        if (d[a] == 0.0) {
            if (o[a] < lo[a] || o[a] > hi[a])
                return 0;
            continue;
        }
        if (u > *t0) *t0 = u;
        if (v < *t1) *t1 = v;
    }
    return *t1 > *t0;
}

int io_phi_push(rbf_phi_samples *s, size_t *cap, float v, uint32_t ray, uint32_t field)
{
    if (s->count == *cap) {
        size_t nc = *cap ? 2 * *cap : 4096;
        float *np = (float *)realloc(s->phi, nc * sizeof *np);
        uint32_t *nr;
        uint8_t *nf;
        if (!np)
            return 0;
        s->phi = np;
        nr = (uint32_t *)realloc(s->ray, nc * sizeof *nr);
        if (!nr)
            return 0;
        s->ray = nr;
        nf = (uint8_t *)realloc(s->field, nc * sizeof *nf);
        if (!nf)
            return 0;
        s->field = nf;
        *cap = nc;
    }
    s->phi[s->count] = v;
    s->field[s->count] = (uint8_t)field;
    s->ray[s->count++] = ray;
    return 1;
}

/* 1 if cam gives rays: finite, a view direction, up not along it, a field of view. */
static int camera_usable(const rbf_camera *cam)
{
    double f[3], c[3], ff = 0.0, cc;
    int a;
    for (a = 0; a < 3; ++a) {
        if (!isfinite(cam->eye[a]) || !isfinite(cam->look_at[a]) || !isfinite(cam->up[a]))
            return 0;
        f[a] = cam->look_at[a] - cam->eye[a];
        ff += f[a] * f[a];
    }
    c[0] = f[1] * cam->up[2] - f[2] * cam->up[1];
    c[1] = f[2] * cam->up[0] - f[0] * cam->up[2];
    c[2] = f[0] * cam->up[1] - f[1] * cam->up[0];
    cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    if (!(ff > 0.0) || !(cc > 1e-24 * ff) || !isfinite(ff))
        return 0;
    return cam->projection == RBF_ORTHOGRAPHIC
               ? isfinite(cam->height) && cam->height > 0.0
               : cam->projection == RBF_PERSPECTIVE && isfinite(cam->fovy_degrees) &&
                     cam->fovy_degrees > 0.0 && cam->fovy_degrees < 180.0;
}

/* Checks the arguments and fills *p from data (*tmp: a float copy of xyz64). */
static rbf_status check_args(const rbf_particle_data *data, const rbf_camera *cam, int width,
                             int height, float sigma, float kappa, int res, int max_steps,
                             cloud *p, float **tmp, rbf_io_error *err)
{
    size_t k;
    if (!data || !cam)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "field sample: %s is NULL",
                       !data ? "data" : "camera");
    if (!data->xyz && !data->xyz64)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "field sample: data has no positions "
                       "(xyz and xyz64 are NULL)");
    if (data->n == 0)
        return io_fail(err, RBF_ERR_NO_PARTICLES, 0, "field sample: data.n = 0: no particles");
    if (res < 1 || res > 1024)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "field sample: res = %d not in [1, 1024]",
                       res);
    if (max_steps < 1)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "field sample: max_steps = %d must be "
                       ">= 1", max_steps);
    if (width < 1 || height < 1)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "field sample: %s = %d must be >= 1",
                       width < 1 ? "width" : "height", width < 1 ? width : height);
    if (!(sigma > 0.0f) || !isfinite(sigma))
        return io_fail(err, RBF_ERR_BAD_SIGMA, 0, "field sample: sigma = %g must be finite "
                       "and > 0", (double)sigma);
    if (!isfinite(kappa))
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "field sample: kappa = %g must be finite",
                       (double)kappa);
    /* eval() sums into phi[RBF_PHI_MAX_FIELDS] indexed by the field id: an id
     * outside [0, num_fields) would write past it (a caller's array changed
     * after it was checked, say), so every id is checked here, where it is read. */
    if (data->num_fields < 1 || data->num_fields > RBF_PHI_MAX_FIELDS)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "field sample: num_fields %u not in "
                       "[1, %d]", (unsigned)data->num_fields, RBF_PHI_MAX_FIELDS);
    if (data->field)
        for (k = 0; k < data->n; ++k)
            if (data->field[k] >= data->num_fields)
                return io_fail(err, RBF_ERR_BAD_FIELD_ID, 0, "field sample: fields[%zu] = %u "
                               "is not below num_fields %u", k, (unsigned)data->field[k],
                               (unsigned)data->num_fields);
    if (!camera_usable(cam))
        return io_fail(err, RBF_ERR_BAD_CAMERA, 0, "field sample: the camera gives no rays "
                       "(eye at look_at, up along the view, a field of view or height not "
                       "> 0, or not finite)");
    p->n = data->n;
    p->xyz = data->xyz;
    if (!p->xyz) { /* positions read in double: the sampler's float copy */
        float *f = (float *)malloc(3 * data->n * sizeof *f);
        if (!f)
            return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "field sample: out of memory");
        for (k = 0; k < 3 * data->n; ++k)
            f[k] = (float)data->xyz64[k];
        *tmp = f;
        p->xyz = f;
    }
    p->radii = data->radius;
    p->radius = data->const_radius;
    p->values = data->value;
    p->value = data->const_value;
    p->fields = data->field;
    p->num_fields = data->num_fields;
    return RBF_OK;
}

/* The camera's unit forward, right and up. */
static void camera_basis(const rbf_camera *cam, double fwd[3], double right[3], double up[3])
{
    double l, m;
    int a;
    for (a = 0; a < 3; ++a)
        fwd[a] = cam->look_at[a] - cam->eye[a];
    l = sqrt(fwd[0] * fwd[0] + fwd[1] * fwd[1] + fwd[2] * fwd[2]);
    for (a = 0; a < 3; ++a)
        fwd[a] /= l;
    right[0] = fwd[1] * cam->up[2] - fwd[2] * cam->up[1];
    right[1] = fwd[2] * cam->up[0] - fwd[0] * cam->up[2];
    right[2] = fwd[0] * cam->up[1] - fwd[1] * cam->up[0];
    m = sqrt(right[0] * right[0] + right[1] * right[1] + right[2] * right[2]);
    for (a = 0; a < 3; ++a)
        right[a] /= m;
    up[0] = right[1] * fwd[2] - right[2] * fwd[1];
    up[1] = right[2] * fwd[0] - right[0] * fwd[2];
    up[2] = right[0] * fwd[1] - right[1] * fwd[0];
}

/* Marches every ray of the res x res grid and keeps the nonzero Phi_m; or, with
 * dense set, writes every sample's Phi_m (zero or not) into sample slot k of its
 * ray: dense[((ray * slots) + k) * num_fields + m] (field_sample_shared.c). */
static int march(const grid *g, const cloud *p, const rbf_camera *cam, double aspect,
                 float sigma, float kappa, int res, const double lo[3], const double hi[3],
                 rbf_phi_samples *out, double *dense, size_t slots)
{
    double fwd[3], right[3], up[3], phi[RBF_PHI_MAX_FIELDS];
    double tanh_ = tan(0.5 * cam->fovy_degrees * PI_D / 180.0);
    size_t cap = 0;
    int a, i, j;
    camera_basis(cam, fwd, right, up);
    for (j = 0; j < res; ++j)
        for (i = 0; i < res; ++i) {
            double sx = (2.0 * (i + 0.5) / res - 1.0) * aspect, sy = 1.0 - 2.0 * (j + 0.5) / res;
            double o[3], d[3], t0, t1, t, l;
            for (a = 0; a < 3; ++a) {
                if (cam->projection == RBF_ORTHOGRAPHIC) {
                    o[a] = cam->eye[a] + 0.5 * cam->height * (sx * right[a] + sy * up[a]);
                    d[a] = fwd[a];
                } else {
                    o[a] = cam->eye[a];
                    d[a] = fwd[a] + tanh_ * (sx * right[a] + sy * up[a]);
                }
            }
            l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            for (a = 0; a < 3; ++a)
                d[a] /= l;
            if (!clip(o, d, lo, hi, &t0, &t1))
                continue;
            size_t k = 0, ray = (size_t)j * (size_t)res + (size_t)i;
            for (t = t0 + 0.5 * out->step; t < t1; t += out->step, ++k) {
                double x[3];
                uint32_t f;
                for (a = 0; a < 3; ++a)
                    x[a] = o[a] + t * d[a];
                eval(g, p, sigma, kappa, x, phi);
                if (dense) {
                    if (k < slots)
                        memcpy(dense + (ray * slots + k) * p->num_fields, phi,
                               p->num_fields * sizeof *phi);
                    continue;
                }
                for (f = 0; f < p->num_fields; ++f)
                    if (phi[f] != 0.0 &&
                        !io_phi_push(out, &cap, (float)phi[f], (uint32_t)(j * res + i), f))
                        return 0;
            }
        }
    return 1;
}

float io_phi_step(double lo[3], double hi[3], int max_steps)
{
    double diag = 0.0;
    int a;
    for (a = 0; a < 3; ++a) { /* a margin, so samples on the box's faces are inside */
        lo[a] -= 1e-6 * (fabs(lo[a]) + 1e-30);
        hi[a] += 1e-6 * (fabs(hi[a]) + 1e-30);
        diag += (hi[a] - lo[a]) * (hi[a] - lo[a]);
    }
    return (float)(sqrt(diag) / max_steps);
}

rbf_status io_phi_run(const rbf_particle_data *data, const rbf_camera *camera, int width,
                      int height, float sigma, float kappa, int res, int max_steps,
                      const double box_lo[3], const double box_hi[3], rbf_phi_samples *out,
                      double *dense, rbf_io_error *err)
{
    double lo[3], hi[3];
    cloud p;
    grid g;
    float *tmp = NULL;
    rbf_status st;
    memset(out, 0, sizeof *out);
    memset(&p, 0, sizeof p);
    if ((st = check_args(data, camera, width, height, sigma, kappa, res, max_steps, &p, &tmp,
                         err)) != RBF_OK)
        return st;
    if (box_lo) { /* the box of every holder's particles (field_sample_shared.c) */
        memcpy(lo, box_lo, sizeof lo);
        memcpy(hi, box_hi, sizeof hi);
    } else if ((st = rbf_support_box(p.n, p.xyz, p.radii, p.radius, sigma, 0, lo, hi, NULL)) !=
               RBF_OK) {
        free(tmp);
        return io_fail(err, st, 0, "field sample: %s", rbf_last_error());
    }
    out->step = io_phi_step(lo, hi, max_steps);
    memset(&g, 0, sizeof g);
    out->num_rays = res * res;
    if (!grid_build(&g, &p, sigma, lo, hi) ||
        !march(&g, &p, camera, (double)width / (double)height, sigma, kappa, res, lo, hi, out,
               dense, (size_t)max_steps + 2)) {
        free(g.start);
        free(g.ids);
        free(tmp);
        rbf_phi_samples_free(out);
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "field sample: out of memory");
    }
    free(g.start);
    free(g.ids);
    free(tmp);
    return RBF_OK;
}

rbf_status rbf_phi_sample(const rbf_particle_data *data, const rbf_camera *camera, int width,
                          int height, float sigma, float kappa, int res, int max_steps,
                          rbf_phi_samples *out, rbf_io_error *err)
{
    rbf_io_error local;
    if (!err)
        err = &local;
    io_error_reset(err, NULL);
    if (!out)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "field sample: out is NULL");
    return io_phi_run(data, camera, width, height, sigma, kappa, res, max_steps, NULL, NULL, out,
                      NULL, err);
}

void rbf_phi_samples_free(rbf_phi_samples *s)
{
    if (!s)
        return;
    free(s->phi);
    free(s->ray);
    free(s->field);
    memset(s, 0, sizeof *s);
}
