/* The direct-method reference (docs/conventions.md "Reference"): every sample is
 * evaluated in double precision by summing all particles whose support holds
 * it, found through uniform grids, one per octave of support radius (never
 * through the BVH or the packet code). Slow by design. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "camera/camera.h"
#include "runtime/error.h"
#include "frame/frame.h"
#include "frame/framebuffer.h"
#include "frame/kernel_shape.h"
#include "runtime/workers.h"
#include "frame/rays.h"
#include "render/render_internal.h"
#include "scene/scene.h"
#include "frame/truncation.h"

/* Particles are sorted by support radius into levels: level L holds supports
 * in (c0 2^(L-1), c0 2^L] on a uniform grid of cells c0 2^L, so that a sample
 * visits 27 cells per level and each cell holds particles of its own size (one
 * grid sized by the largest support would put a dense SPH halo's thousands of
 * small particles in every cell). c0: the smallest support, but at least
 * 1/128 of the extent, so that a level has at most ~2^21 cells. */
#define REF_MAX_LEVELS 64

typedef struct grid_level {
    double cell;
    int dims[3];
    size_t *start;   /* per cell, CSR offsets (cells + 1); NULL: empty level */
    uint32_t *items; /* particle indices */
} grid_level;

typedef struct grid {
    double lo[3];
    int num_levels;
    grid_level level[REF_MAX_LEVELS];
} grid;

static size_t cell_of(const grid_level *g, const int c[3])
{
    return ((size_t)c[2] * g->dims[1] + c[1]) * g->dims[0] + c[0];
}

static int clampi(int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); }

static void grid_coords(const grid *g, const grid_level *l, const double x[3], int c[3])
{
    for (int a = 0; a < 3; ++a)
        c[a] = clampi((int)floor((x[a] - g->lo[a]) / l->cell), 0, l->dims[a] - 1);
}

static void grid_free(grid *g)
{
    for (int L = 0; L < g->num_levels; ++L) {
        free(g->level[L].start);
        free(g->level[L].items);
    }
    g->num_levels = 0;
}

static double particle_radius(const rbf_particles *p, size_t i)
{
    return p->radius ? p->radius[i] : p->radius_const;
}

/* Level L's grid over the particles whose level is L (count of them). */
static rbf_status level_build(const rbf_particles *p, const uint8_t *level_of, int L,
                              size_t count, grid *g)
{
    grid_level *l = &g->level[L];
    size_t cells = 1;
    for (int a = 0; a < 3; ++a) {
        double e = (double)p->hi[a] - p->lo[a];
        l->dims[a] = (int)(e / l->cell) + 1;
        cells *= (size_t)l->dims[a];
    }
    l->start = calloc(cells + 1, sizeof *l->start);
    l->items = malloc((count ? count : 1) * sizeof *l->items);
    size_t *fill = calloc(cells, sizeof *fill);
    if (!l->start || !l->items || !fill) {
        free(fill);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "reference: cannot allocate its particle grid");
    }
    for (size_t i = 0; i < p->n; ++i) {
        if (level_of[i] != L)
            continue;
        double x[3] = {p->center[0] + p->x[i], p->center[1] + p->y[i], p->center[2] + p->z[i]};
        int c[3];
        grid_coords(g, l, x, c);
        l->start[cell_of(l, c) + 1]++;
    }
    for (size_t c = 0; c < cells; ++c)
        l->start[c + 1] += l->start[c];
    for (size_t i = 0; i < p->n; ++i) {
        if (level_of[i] != L)
            continue;
        double x[3] = {p->center[0] + p->x[i], p->center[1] + p->y[i], p->center[2] + p->z[i]};
        int c[3];
        grid_coords(g, l, x, c);
        size_t k = cell_of(l, c);
        l->items[l->start[k] + fill[k]++] = (uint32_t)i;
    }
    free(fill);
    return RBF_OK;
}

static rbf_status grid_build(const rbf_particles *p, double sigma, grid *g)
{
    memset(g, 0, sizeof *g);
    double ext = 0.0, rmin = INFINITY;
    for (int a = 0; a < 3; ++a) {
        g->lo[a] = p->center[a] + p->lo[a];
        double e = (double)p->hi[a] - p->lo[a];
        ext = e > ext ? e : ext;
    }
    for (size_t i = 0; i < p->n; ++i)
        rmin = fmin(rmin, particle_radius(p, i));
    double c0 = fmax(sigma * rmin, ext / 128.0);
    uint8_t *level_of = malloc(p->n ? p->n : 1);
    size_t count[REF_MAX_LEVELS] = {0};
    if (!level_of)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "reference: cannot allocate its particle grid");
    for (size_t i = 0; i < p->n; ++i) {
        const double s = sigma * particle_radius(p, i);
        int L = s <= c0 ? 0 : (int)ceil(log2(s / c0));
        while (L > 0 && s <= c0 * ldexp(1.0, L - 1)) /* log2's rounding, either way */
            --L;
        while (s > c0 * ldexp(1.0, L))
            ++L;
        L = L < REF_MAX_LEVELS ? L : REF_MAX_LEVELS - 1;
        level_of[i] = (uint8_t)L;
        count[L]++;
        g->num_levels = L + 1 > g->num_levels ? L + 1 : g->num_levels;
    }
    for (int L = 0; L < g->num_levels; ++L) {
        /* the last level also takes every larger support (radii span 1e36) */
        g->level[L].cell = L < REF_MAX_LEVELS - 1 ? c0 * ldexp(1.0, L)
                                                   : fmax(c0 * ldexp(1.0, L), sigma * p->max_radius);
        if (count[L]) {
            rbf_status st = level_build(p, level_of, L, count[L], g);
            if (st) {
                free(level_of);
                grid_free(g);
                return st;
            }
        }
    }
    free(level_of);
    return RBF_OK;
}

/* Adds level l's particles whose support holds x to phi, grad and asum. */
static void accumulate_level(const rbf_particles *p, const grid *g, const grid_level *l,
                             const rbf_kernel_shape *shape, double sigma,
                             const double *support_s2, double kappa, const double x[3],
                             double *phi, double *grad, double *asum)
{
    int c[3];
    grid_coords(g, l, x, c);
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                int n[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
                if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] >= l->dims[0] ||
                    n[1] >= l->dims[1] || n[2] >= l->dims[2])
                    continue;
                size_t k = cell_of(l, n);
                for (size_t s = l->start[k]; s < l->start[k + 1]; ++s) {
                    uint32_t i = l->items[s];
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
    for (int L = 0; L < g->num_levels; ++L)
        if (g->level[L].start)
            accumulate_level(p, g, &g->level[L], shape, sigma, support_s2, kappa, x, phi, grad,
                             asum);
}

/* The field and its gradient at x, in double: the truth of the gradient test. */
rbf_status rbf_reference_field_at(const rbf_scene *scene, float sigma, float kappa,
                                  const double x[3], double *phi, double *grad)
{
    const rbf_particles *p = &scene->p;
    grid g;
    rbf_status st = grid_build(p, sigma, &g);
    if (st)
        return st;
    const rbf_kernel_shape shape = rbf_kernel_shape_of(RBF_KERNEL_GAUSSIAN, sigma);
    evaluate(p, &g, &shape, sigma, NULL, kappa, x, phi, grad, NULL);
    grid_free(&g);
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

/* What every row of a reference frame reads (the scratch is per worker). */
typedef struct reference_frame {
    const rbf_particles *p;
    const rbf_render_params *params;
    const rbf_tfn *tfns;
    int num_tfns, lit, by_attribute;
    rbf_view view;
    rbf_steps steps;
    rbf_kernel_shape shape;
    grid g;
    double sigma, dt, light[3], unlit_ratio, lo[3], hi[3];
    double *support_s2; /* amplitude-aware truncation, or NULL */
    double *scratch;    /* 5 num_fields doubles per worker: phi, grad, asum */
    rbf_framebuffer *fb;
} reference_frame;

/* Row j of the frame; pixels are independent, so any thread count gives the
 * same image. */
static void reference_row(void *user, int j, int worker)
{
    const reference_frame *rf = user;
    const rbf_particles *p = rf->p;
    const rbf_render_params *params = rf->params;
    const rbf_tfn *tfns = rf->tfns;
    const int num_tfns = rf->num_tfns, lit = rf->lit, by_attribute = rf->by_attribute;
    const double sigma = rf->sigma, dt = rf->dt, unlit_ratio = rf->unlit_ratio;
    const double *light = rf->light, *lo = rf->lo, *hi = rf->hi, *support_s2 = rf->support_s2;
    const rbf_steps *steps = &rf->steps;
    const grid *g = &rf->g;
    const rbf_kernel_shape *shape = &rf->shape;
    rbf_framebuffer *fb = rf->fb;
    double *phi = rf->scratch + (size_t)worker * 5 * p->num_fields;
    double *grad = lit ? phi + p->num_fields : NULL;
    double *asum = by_attribute ? phi + 4 * p->num_fields : NULL;
    for (int i = 0; i < params->width; ++i) {
        double o[3], d[3], te, tx, C[3] = {0, 0, 0}, A = 0.0;
        rbf_view_ray(&rf->view, i, j, o, d);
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
            if (t_hit < INFINITY && steps->levels) /* the volume ends at the ball */
                k1 = fmin(k1, fmax(k0, rbf_first_sample_at_or_after(t_hit, dt)));
            /* adaptive steps: sample k is the middle of [s, s + w) (lib/frame/steps.h) */
            double s = k0, w = steps->levels ? rbf_steps_width(steps, k0, k1, 1.0) : 1.0;
            for (double k = s + 0.5 * (w - 1.0); k < k1;
                 s += w, w = steps->levels ? rbf_steps_width(steps, s, k1, 1.0 - A) : 1.0,
                 k = s + 0.5 * (w - 1.0)) {
                const double t = (k + 0.5) * dt;
                if (t >= t_hit) /* the volume ends at the ball */
                    break;
                const double x[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
                evaluate(p, g, shape, sigma, support_s2, params->kappa, x, phi, grad, asum);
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
                const double gain = (1.0 - A) * alpha; /* not w: that is the step width */
                for (int ch = 0; ch < 3; ++ch)
                    C[ch] += gain * c[ch];
                A += gain;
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
}

rbf_status rbf_render_reference(const rbf_scene *scene, const rbf_camera *camera,
                                const rbf_tfn *tfns, int num_tfns,
                                const rbf_render_params *params, rbf_framebuffer *fb)
{
    rbf_status st = rbf_check_render_args(scene, camera, tfns, num_tfns, params, fb, NULL);
    if (st)
        return st;
    reference_frame rf;
    memset(&rf, 0, sizeof rf);
    rf.p = &scene->p;
    rf.params = params;
    rf.tfns = tfns;
    rf.num_tfns = num_tfns;
    rf.fb = fb;
    if ((st = rbf_view_setup(camera, params->width, params->height, &rf.view)))
        return st;
    rf.sigma = params->sigma;
    rf.dt = params->dt;
    rf.shape = rbf_kernel_shape_of(params->kernel, params->sigma);
    rbf_steps_setup(&rf.view, params->width, params->height, rf.dt, params->adaptive_steps,
                    params->kernel == RBF_KERNEL_SMOOTH ? 2 : 1, 0.0, &rf.steps);
    if ((st = grid_build(rf.p, rf.sigma, &rf.g)))
        return st;
    rf.lit = params->lighting;
    rf.by_attribute = params->attribute_colormap != NULL;
    rbf_light_direction(params, camera, rf.light);
    rf.unlit_ratio = RBF_UNLIT_RATIO / rf.p->max_radius;
    const int threads = rbf_workers_count(params->threads);
    rf.scratch = malloc((size_t)threads * 5 * rf.p->num_fields * sizeof *rf.scratch);
    rf.support_s2 = params->amplitude_tolerance > 0.0f ? rbf_support_table_d(rf.p, tfns, params)
                                                       : NULL;
    if (!rf.scratch || (params->amplitude_tolerance > 0.0f && !rf.support_s2)) {
        free(rf.scratch);
        free(rf.support_s2);
        grid_free(&rf.g);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "reference: cannot allocate field values");
    }
    const double grow = rf.sigma * rf.p->max_radius;
    for (int a = 0; a < 3; ++a) {
        rf.lo[a] = rf.p->center[a] + (rf.p->lo[a] - grow);
        rf.hi[a] = rf.p->center[a] + (rf.p->hi[a] + grow);
    }
    rbf_workers_rows(params->height, threads, RBF_CALLER_MXCSR, reference_row, &rf);
    free(rf.scratch);
    free(rf.support_s2);
    grid_free(&rf.g);
    return rbf_ok();
}
