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
#include "render_internal.h"
#include "scene.h"
#include "truncation.h"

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

/* Phi_m at x, every field, in double; with grad (3 per field) its analytic
 * gradient, with asum (one per field) the sum of k_i g_i a_i (kappa
 * included: asum / phi is the kernel-weighted attribute). */
static void evaluate(const rbf_particles *p, const grid *g, const rbf_kernel_shape *shape,
                     double sigma, const double *support_s2, double kappa, const double x[3],
                     double *phi, double *grad, double *asum)
{
    memset(phi, 0, p->num_fields * sizeof *phi);
    if (grad)
        memset(grad, 0, 3 * p->num_fields * sizeof *grad);
    if (asum)
        memset(asum, 0, p->num_fields * sizeof *asum);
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
                    /* amplitude-aware truncation: the particle's own support */
                    const double s2 = support_s2 ? support_s2[i] : sigma * sigma;
                    if (d2 > s2 * r * r || s2 == 0.0)
                        continue;
                    double k_i = p->value ? p->value[i] : p->value_const;
                    const uint32_t m = p->field ? p->field[i] : 0;
                    const double w = kappa * k_i * rbf_kernel_eval(shape, d2, r, sigma);
                    phi[m] += w;
                    if (asum)
                        asum[m] += w * p->attribute[i];
                    if (grad) { /* d/dx of scale (exp(-d2 / 2r^2) - offset) */
                        const double q = -kappa * k_i * shape->scale * exp(-d2 / (2.0 * r * r)) /
                                         (r * r);
                        grad[3 * m] += q * ex;
                        grad[3 * m + 1] += q * ey;
                        grad[3 * m + 2] += q * ez;
                    }
                }
            }
}

/* The field and its gradient at x, in double: the truth of the gradient test. */
rbf_status rbf_reference_field_at(const rbf_scene *scene, float sigma, float kappa,
                                  const double x[3], double *phi, double *grad)
{
    const rbf_particles *p = &scene->p;
    grid g;
    rbf_status st = grid_build(p, (double)sigma * p->max_radius, &g);
    if (st)
        return st;
    const rbf_kernel_shape shape = rbf_kernel_shape_of(RBF_KERNEL_GAUSSIAN, sigma);
    evaluate(p, &g, &shape, sigma, NULL, kappa, x, phi, grad, NULL);
    free(g.start);
    free(g.items);
    return RBF_OK;
}

/* Blinn-Phong of colour c (DESIGN conventions, as simd/kernel/blend_tpl.h):
 * n = -grad / |grad|, unlit where |grad| <= RBF_UNLIT_RATIO |phi| / max radius. */
static void shade(const rbf_render_params *pr, const double l[3], const double h[3],
                  double unlit_ratio, double phi, const double grad[3], double c[3])
{
    const double g = sqrt(grad[0] * grad[0] + grad[1] * grad[1] + grad[2] * grad[2]);
    if (!(g > unlit_ratio * fabs(phi)) || g == 0.0)
        return;
    const double n[3] = {-grad[0] / g, -grad[1] / g, -grad[2] / g};
    const double ndl = n[0] * l[0] + n[1] * l[1] + n[2] * l[2];
    const double ndh = n[0] * h[0] + n[1] * h[1] + n[2] * h[2];
    const double k = pr->ambient + pr->diffuse * (ndl > 0.0 ? ndl : 0.0);
    const double spec = pr->specular * pow(ndh > 0.0 ? ndh : 0.0, pr->shininess);
    for (int ch = 0; ch < 3; ++ch)
        c[ch] = c[ch] * k + spec;
}

/* The first ball (radius sphere_scale r_i) that ray o + t d hits at t >= 0,
 * by brute force over every particle in double: its t (INFINITY: none), centre,
 * radius and field. The nearer root, or the farther from inside a ball. */
static double sphere_first_hit(const rbf_particles *p, const rbf_render_params *pr,
                               const double o[3], const double d[3], double c[3], double *R,
                               uint32_t *field)
{
    double best = INFINITY;
    for (size_t i = 0; i < p->n; ++i) {
        const uint32_t m = p->field ? p->field[i] : 0;
        if (!rbf_field_is_sphere(pr, m))
            continue;
        const double r = pr->sphere_scale * (p->radius ? p->radius[i] : p->radius_const);
        const double x[3] = {p->center[0] + p->x[i], p->center[1] + p->y[i],
                             p->center[2] + p->z[i]};
        const double q[3] = {x[0] - o[0], x[1] - o[1], x[2] - o[2]};
        const double b = q[0] * d[0] + q[1] * d[1] + q[2] * d[2];
        const double e[3] = {q[0] - b * d[0], q[1] - b * d[1], q[2] - b * d[2]};
        const double disc = r * r - (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
        if (disc < 0.0)
            continue;
        const double sq = sqrt(disc);
        const double t = b - sq >= 0.0 ? b - sq : b + sq;
        if (t < 0.0 || t >= best)
            continue;
        best = t;
        c[0] = x[0], c[1] = x[1], c[2] = x[2];
        *R = r;
        *field = m;
    }
    return best;
}

/* Blinn-Phong of a ball at its hit point x (conventions: the spheres). */
static void shade_sphere(const rbf_render_params *pr, const rbf_tfn *tfns, const double l[3],
                         const double h[3], const double x[3], const double c[3], double R,
                         uint32_t m, double out[3])
{
    float rgb[3];
    rbf_sphere_color(pr, tfns, m, rgb);
    const double n[3] = {(x[0] - c[0]) / R, (x[1] - c[1]) / R, (x[2] - c[2]) / R};
    const double ndl = n[0] * l[0] + n[1] * l[1] + n[2] * l[2];
    const double ndh = n[0] * h[0] + n[1] * h[1] + n[2] * h[2];
    const double k = pr->ambient + pr->diffuse * (ndl > 0.0 ? ndl : 0.0);
    const double spec = pr->specular * pow(ndh > 0.0 ? ndh : 0.0, pr->shininess);
    for (int ch = 0; ch < 3; ++ch)
        out[ch] = rgb[ch] * k + spec;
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
    rbf_steps steps;
    rbf_steps_setup(&view, params->width, params->height, dt, params->adaptive_steps,
                    params->kernel == RBF_KERNEL_SMOOTH ? 2 : 1, 0.0, &steps);
    grid g;
    if ((st = grid_build(p, grow, &g)))
        return st;
    const int lit = params->lighting, by_attribute = params->attribute_colormap != NULL;
    double *phi = malloc(5 * p->num_fields * sizeof *phi);
    double *grad = lit ? phi + p->num_fields : NULL;
    double *asum = by_attribute ? phi + 4 * p->num_fields : NULL;
    double light[3];
    rbf_light_direction(params, camera, light);
    const double unlit_ratio = RBF_UNLIT_RATIO / p->max_radius;
    double *support_s2 = params->amplitude_tolerance > 0.0f ? rbf_support_table_d(p, tfns, params)
                                                            : NULL;
    if (!phi || (params->amplitude_tolerance > 0.0f && !support_s2)) {
        free(phi);
        free(support_s2);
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
            double h[3] = {light[0] - d[0], light[1] - d[1], light[2] - d[2]};
            const double hn = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
            for (int a = 0; a < 3; ++a)
                h[a] = hn > 0.0 ? h[a] / hn : 0.0;
            double t_hit = INFINITY, sc[3] = {0, 0, 0}, sR = 1.0;
            uint32_t sm = 0;
            if (params->sphere_scale > 0.0f)
                t_hit = sphere_first_hit(p, params, o, d, sc, &sR, &sm);
            if (rbf_ray_box(o, d, lo, hi, &te, &tx)) {
                const double k0 = rbf_first_sample_at_or_after(te, dt);
                double k1 = rbf_first_sample_at_or_after(tx, dt);
                if (t_hit < INFINITY && steps.levels) /* the volume ends at the ball */
                    k1 = fmin(k1, fmax(k0, rbf_first_sample_at_or_after(t_hit, dt)));
                /* adaptive steps: sample k is the middle of [s, s + w) (lib/steps.h) */
                double s = k0, w = steps.levels ? rbf_steps_width(&steps, k0, k1, 1.0) : 1.0;
                for (double k = s + 0.5 * (w - 1.0); k < k1;
                     s += w, w = steps.levels ? rbf_steps_width(&steps, s, k1, 1.0 - A) : 1.0,
                     k = s + 0.5 * (w - 1.0)) {
                    const double t = (k + 0.5) * dt;
                    if (t >= t_hit) /* the volume ends at the ball */
                        break;
                    const double x[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
                    evaluate(p, &g, &shape, sigma, support_s2, params->kappa, x, phi, grad, asum);
                    double tau = 0.0, c[3] = {0, 0, 0};
                    for (int m = 0; m < num_tfns; ++m) {
                        if (!rbf_field_shown(params, (uint32_t)m))
                            continue;
                        double q[4];
                        rbf_tfn_eval(&tfns[m], phi[m], q);
                        if (by_attribute) { /* colour from the weighted attribute */
                            double a[4] = {0, 0, 0, 0};
                            if (phi[m] != 0.0)
                                rbf_tfn_eval(params->attribute_colormap, asum[m] / phi[m], a);
                            q[0] = a[0], q[1] = a[1], q[2] = a[2];
                        }
                        if (lit)
                            shade(params, light, h, unlit_ratio, phi[m], grad + 3 * m, q);
                        const double tau_m = rbf_tfn_extinction(q[3], params->opacity_scale);
                        tau += tau_m;
                        for (int ch = 0; ch < 3; ++ch)
                            c[ch] += tau_m * q[ch];
                    }
                    if (tau > 0.0)
                        for (int ch = 0; ch < 3; ++ch)
                            c[ch] /= tau;
                    const double alpha = 1.0 - exp(-tau * dt * w);
                    const double w = (1.0 - A) * alpha;
                    for (int ch = 0; ch < 3; ++ch)
                        C[ch] += w * c[ch];
                    A += w;
                    if (params->alpha_ext < 1.0f && A >= params->alpha_ext)
                        break;
                }
            }
            if (t_hit < INFINITY) { /* the ball behind the volume in front of it */
                const double x[3] = {o[0] + t_hit * d[0], o[1] + t_hit * d[1],
                                     o[2] + t_hit * d[2]};
                double c[3];
                shade_sphere(params, tfns, light, h, x, sc, sR, sm, c);
                for (int ch = 0; ch < 3; ++ch)
                    C[ch] += (1.0 - A) * c[ch];
                A = 1.0;
            }
            float *dst = fb->rgba + ((size_t)j * params->width + i) * 4;
            for (int ch = 0; ch < 3; ++ch)
                dst[ch] = (float)C[ch];
            dst[3] = (float)A;
        }
    free(phi);
    free(support_s2);
    free(g.start);
    free(g.items);
    return rbf_ok();
}
