/* The direct-method reference (docs/conventions.md "Reference"): every sample is
 * evaluated in double precision by summing all particles whose support holds
 * it, found through a uniform grid of cells no smaller than the largest
 * support radius (never through the BVH or the packet code). Slow by design. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "camera.h"
#include "error.h"
#include "frame.h"
#include "framebuffer.h"
#include "kernel_shape.h"
#include "rays.h"
#include "scene.h"

typedef struct grid {
    double lo[3], cell;
    int dims[3];
    size_t *start;   /* per cell, CSR offsets (cells + 1) */
    uint32_t *items; /* particle indices */
} grid;

static size_t cell_of(const grid *g, const int c[3])
{
    return ((size_t)c[2] * g->dims[1] + c[1]) * g->dims[0] + c[0];
}

static int clampi(int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); }

static void grid_coords(const grid *g, const double x[3], int c[3])
{
    for (int a = 0; a < 3; ++a)
        c[a] = clampi((int)floor((x[a] - g->lo[a]) / g->cell), 0, g->dims[a] - 1);
}

static rbf_status grid_build(const rbf_particles *p, double support, grid *g)
{
    memset(g, 0, sizeof *g);
    double ext = 0.0;
    for (int a = 0; a < 3; ++a) {
        g->lo[a] = p->center[a] + p->lo[a];
        double e = (double)p->hi[a] - p->lo[a];
        ext = e > ext ? e : ext;
    }
    /* cells >= support radius, and at most ~2^21 of them */
    g->cell = support;
    if (ext / g->cell > 128.0)
        g->cell = ext / 128.0;
    size_t cells = 1;
    for (int a = 0; a < 3; ++a) {
        double e = (double)p->hi[a] - p->lo[a];
        g->dims[a] = (int)(e / g->cell) + 1;
        cells *= (size_t)g->dims[a];
    }
    g->start = calloc(cells + 1, sizeof *g->start);
    g->items = malloc(p->n * sizeof *g->items);
    size_t *fill = calloc(cells, sizeof *fill);
    if (!g->start || !g->items || !fill) {
        free(g->start); free(g->items); free(fill);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "reference: cannot allocate its particle grid");
    }
    for (size_t i = 0; i < p->n; ++i) {
        double x[3] = {p->center[0] + p->x[i], p->center[1] + p->y[i], p->center[2] + p->z[i]};
        int c[3];
        grid_coords(g, x, c);
        g->start[cell_of(g, c) + 1]++;
    }
    for (size_t c = 0; c < cells; ++c)
        g->start[c + 1] += g->start[c];
    for (size_t i = 0; i < p->n; ++i) {
        double x[3] = {p->center[0] + p->x[i], p->center[1] + p->y[i], p->center[2] + p->z[i]};
        int c[3];
        grid_coords(g, x, c);
        size_t k = cell_of(g, c);
        g->items[g->start[k] + fill[k]++] = (uint32_t)i;
    }
    free(fill);
    return RBF_OK;
}

/* Phi_m at x, every field, in double. */
static void evaluate(const rbf_particles *p, const grid *g, const rbf_kernel_shape *shape,
                     double sigma, double kappa, const double x[3], double *phi)
{
    memset(phi, 0, p->num_fields * sizeof *phi);
    int c[3];
    grid_coords(g, x, c);
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                int n[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
                if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] >= g->dims[0] ||
                    n[1] >= g->dims[1] || n[2] >= g->dims[2])
                    continue;
                size_t k = cell_of(g, n);
                for (size_t s = g->start[k]; s < g->start[k + 1]; ++s) {
                    uint32_t i = g->items[s];
                    double ex = x[0] - (p->center[0] + p->x[i]);
                    double ey = x[1] - (p->center[1] + p->y[i]);
                    double ez = x[2] - (p->center[2] + p->z[i]);
                    double d2 = ex * ex + ey * ey + ez * ez;
                    double r = p->radius ? p->radius[i] : p->radius_const;
                    if (d2 > sigma * sigma * r * r)
                        continue;
                    double k_i = p->value ? p->value[i] : p->value_const;
                    phi[p->field ? p->field[i] : 0] +=
                        kappa * k_i * rbf_kernel_eval(shape, d2, r, sigma);
                }
            }
}

rbf_status rbf_render_reference(const rbf_scene *scene, const rbf_camera *camera,
                                const rbf_tfn *tfns, int num_tfns,
                                const rbf_render_params *params, rbf_framebuffer *fb)
{
    rbf_status st = rbf_check_render_args(scene, camera, tfns, num_tfns, params, fb);
    if (st)
        return st;
    const rbf_particles *p = &scene->p;
    rbf_view view;
    if ((st = rbf_view_setup(camera, params->width, params->height, &view)))
        return st;
    const double sigma = params->sigma, dt = params->dt, grow = sigma * p->max_radius;
    const rbf_kernel_shape shape = rbf_kernel_shape_of(params->kernel, sigma);
    grid g;
    if ((st = grid_build(p, grow, &g)))
        return st;
    double *phi = malloc(p->num_fields * sizeof *phi);
    if (!phi) {
        free(g.start);
        free(g.items);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "reference: cannot allocate field values");
    }
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        lo[a] = p->center[a] + (p->lo[a] - grow);
        hi[a] = p->center[a] + (p->hi[a] + grow);
    }
    for (int j = 0; j < params->height; ++j)
        for (int i = 0; i < params->width; ++i) {
            double o[3], d[3], te, tx, C[3] = {0, 0, 0}, A = 0.0;
            rbf_view_ray(&view, i, j, o, d);
            if (rbf_ray_box(o, d, lo, hi, &te, &tx)) {
                const double k0 = rbf_first_sample_at_or_after(te, dt);
                const double k1 = rbf_first_sample_at_or_after(tx, dt);
                for (double k = k0; k < k1; k += 1.0) {
                    const double t = (k + 0.5) * dt;
                    const double x[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
                    evaluate(p, &g, &shape, sigma, params->kappa, x, phi);
                    double tau = 0.0, c[3] = {0, 0, 0};
                    for (int m = 0; m < num_tfns; ++m) {
                        double q[4];
                        rbf_tfn_eval(&tfns[m], phi[m], q);
                        const double tau_m = q[3] * params->opacity_scale;
                        tau += tau_m;
                        for (int ch = 0; ch < 3; ++ch)
                            c[ch] += tau_m * q[ch];
                    }
                    if (tau > 0.0)
                        for (int ch = 0; ch < 3; ++ch)
                            c[ch] /= tau;
                    const double alpha = 1.0 - exp(-tau * dt);
                    const double w = (1.0 - A) * alpha;
                    for (int ch = 0; ch < 3; ++ch)
                        C[ch] += w * c[ch];
                    A += w;
                    if (params->alpha_ext < 1.0f && A >= params->alpha_ext)
                        break;
                }
            }
            float *dst = fb->rgba + ((size_t)j * params->width + i) * 4;
            for (int ch = 0; ch < 3; ++ch)
                dst[ch] = (float)C[ch];
            dst[3] = (float)A;
        }
    free(phi);
    free(g.start);
    free(g.items);
    return rbf_ok();
}
