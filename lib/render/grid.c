/* The structured-grid baseline (docs/accuracy.md "Grid baseline"): the
 * fields resampled onto a regular grid of nodes (each particle scattered into
 * the nodes of its support, in double), then ray-cast with trilinear
 * interpolation at the renderer's own sample positions, classification and
 * blending, so that an image differs from rbf_render only by the grid. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/error.h"
#include "frame/frame.h"
#include "frame/framebuffer.h"
#include "frame/kernel_shape.h"
#include "runtime/clock.h"
#include "runtime/workers.h"
#include "render/projection.h"
#include "frame/rays.h"
#include "scene/scene.h"
#include "frame/tfn.h"

/* Nodes x fields held at most: 2^30 floats (4 GiB). */
#define GRID_MAX_FLOATS ((double)(1u << 30))

struct rbf_grid {
    const rbf_scene *scene;      /* borrowed: camera and extent are scene-relative */
    double origin[3];            /* node (0, 0, 0), scene-relative */
    double box_lo[3], box_hi[3]; /* the sigma-expanded box: the rays' extent */
    double h;
    int dims[3];
    uint32_t num_fields;
    float *values;               /* per field, x fastest */
    size_t nodes;
    double resample_ms;
    rbf_kernel kernel;           /* what the values were made with */
    float sigma;
};

typedef struct scatter_job {
    rbf_grid *g;
    const rbf_particles *p;
    rbf_kernel_shape shape;
    double sigma, kappa;
    int slabs; /* z ranges handed to workers */
} scatter_job;

/* Adds every particle's kernel to the nodes of z-slab `slab` (its own nodes:
 * no two workers write one node). */
static void scatter_slab(void *user, int slab, int worker)
{
    (void)worker;
    const scatter_job *jb = user;
    rbf_grid *g = jb->g;
    const rbf_particles *p = jb->p;
    const int z0 = (int)((long long)g->dims[2] * slab / jb->slabs);
    const int z1 = (int)((long long)g->dims[2] * (slab + 1) / jb->slabs) - 1;
    const size_t plane = (size_t)g->dims[0] * g->dims[1];
    for (size_t i = 0; i < p->n; ++i) {
        const double r = p->radius ? p->radius[i] : p->radius_const;
        const double R = jb->sigma * r, c[3] = {p->x[i], p->y[i], p->z[i]};
        int lo[3], hi[3];
        for (int a = 0; a < 3; ++a) {
            lo[a] = (int)ceil((c[a] - R - g->origin[a]) / g->h);
            hi[a] = (int)floor((c[a] + R - g->origin[a]) / g->h);
            lo[a] = lo[a] < 0 ? 0 : lo[a];
            hi[a] = hi[a] >= g->dims[a] ? g->dims[a] - 1 : hi[a];
        }
        lo[2] = lo[2] < z0 ? z0 : lo[2];
        hi[2] = hi[2] > z1 ? z1 : hi[2];
        if (lo[2] > hi[2])
            continue;
        const double w = jb->kappa * (p->value ? p->value[i] : p->value_const);
        float *f = g->values + (size_t)(p->field ? p->field[i] : 0) * g->nodes;
        for (int z = lo[2]; z <= hi[2]; ++z) {
            const double ez = g->origin[2] + z * g->h - c[2];
            for (int y = lo[1]; y <= hi[1]; ++y) {
                const double ey = g->origin[1] + y * g->h - c[1];
                float *row = f + z * plane + (size_t)y * g->dims[0];
                for (int x = lo[0]; x <= hi[0]; ++x) {
                    const double ex = g->origin[0] + x * g->h - c[0];
                    const double d2 = ex * ex + ey * ey + ez * ez;
                    if (d2 <= R * R)
                        row[x] += (float)(w * rbf_kernel_eval(&jb->shape, d2, r, jb->sigma));
                }
            }
        }
    }
}

rbf_status rbf_grid_create(const rbf_scene *scene, double spacing, const rbf_render_params *params,
                           rbf_grid **out)
{
    if (!out) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "out is NULL");
    *out = NULL;
    if (!scene) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (!params) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "params is NULL");
    const rbf_status st0 = rbf_check_committed(scene);
    if (st0)
        return st0;
    if (!(isfinite(spacing) && spacing > 0.0))
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "spacing = %g must be finite and > 0", spacing);
    /* the grid reads these four of the parameters: checked by their rows of
     * the library's table (lib/params/params.c), as rbf_render checks them */
    static const char *const used[] = {"sigma", "kappa", "kernel", "threads"};
    const double value[] = {params->sigma, params->kappa, (double)params->kernel,
                            (double)params->threads};
    for (size_t k = 0; k < sizeof used / sizeof used[0]; ++k) {
        const rbf_status st = rbf_param_check_value(rbf_param_find(used[k]), value[k], NULL);
        if (st)
            return st;
    }
    const double t0 = rbf_now_ms();
    const rbf_particles *p = &scene->p;
    const double grow = (double)params->sigma * p->max_radius;
    double count = (double)p->num_fields;
    rbf_grid g;
    memset(&g, 0, sizeof g);
    for (int a = 0; a < 3; ++a) {
        g.box_lo[a] = p->lo[a] - grow;
        g.box_hi[a] = p->hi[a] + grow;
        g.origin[a] = g.box_lo[a];
        const double cells = ceil((g.box_hi[a] - g.box_lo[a]) / spacing);
        count *= cells + 1.0;
        if (count > GRID_MAX_FLOATS)
            return rbf_fail(RBF_ERR_BAD_PARAMETER,
                            "spacing = %g is too small for this scene: the grid would exceed "
                            "2^30 values", spacing);
        g.dims[a] = (int)cells + 1;
    }
    g.scene = scene;
    g.kernel = params->kernel;
    g.sigma = params->sigma;
    g.h = spacing;
    g.num_fields = p->num_fields;
    g.nodes = (size_t)g.dims[0] * g.dims[1] * g.dims[2];
    g.values = calloc(g.nodes * g.num_fields, sizeof *g.values);
    rbf_grid *h = malloc(sizeof *h);
    if (!g.values || !h) {
        free(g.values);
        free(h);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate a grid of %d x %d x %d x %u values",
                        g.dims[0], g.dims[1], g.dims[2], g.num_fields);
    }
    *h = g;
    scatter_job jb = {h, p, rbf_kernel_shape_of(params->kernel, params->sigma),
                      params->sigma, params->kappa, 0};
    jb.slabs = 4 * rbf_workers_count(params->threads);
    jb.slabs = jb.slabs > h->dims[2] ? h->dims[2] : jb.slabs;
    rbf_workers_rows(jb.slabs, params->threads, RBF_CALLER_MXCSR, scatter_slab, &jb);
    h->resample_ms = rbf_now_ms() - t0;
    *out = h;
    return rbf_ok();
}

void rbf_grid_release(rbf_grid *g)
{
    if (!g)
        return;
    free(g->values);
    free(g);
}

rbf_status rbf_grid_get_info(const rbf_grid *g, rbf_grid_info *out)
{
    if (!g) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "grid is NULL");
    if (!out) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "out is NULL");
    memset(out, 0, sizeof *out);
    for (int a = 0; a < 3; ++a)
        out->dims[a] = g->dims[a];
    out->num_fields = g->num_fields;
    out->spacing = g->h;
    out->bytes = g->nodes * g->num_fields * sizeof(float) + sizeof *g;
    out->resample_ms = g->resample_ms;
    return rbf_ok();
}

/* The cell holding grid coordinates u (position / spacing from the origin)
 * and the weights within it; 0 outside the grid. */
static int cell_of(const rbf_grid *g, const float u[3], size_t *base, float w[3])
{
    size_t i[3];
    for (int a = 0; a < 3; ++a) {
        const float fl = floorf(u[a]);
        if (!(fl >= 0.0f && fl < (float)(g->dims[a] - 1)))
            return 0;
        i[a] = (size_t)fl;
        w[a] = u[a] - fl;
    }
    *base = (i[2] * (size_t)g->dims[1] + i[1]) * (size_t)g->dims[0] + i[0];
    return 1;
}

static float trilinear(const rbf_grid *g, const float *c, const float w[3])
{
    const size_t sy = (size_t)g->dims[0], sz = sy * g->dims[1];
    const float c00 = c[0] + w[0] * (c[1] - c[0]);
    const float c10 = c[sy] + w[0] * (c[sy + 1] - c[sy]);
    const float c01 = c[sz] + w[0] * (c[sz + 1] - c[sz]);
    const float c11 = c[sz + sy] + w[0] * (c[sz + sy + 1] - c[sz + sy]);
    const float c0 = c00 + w[1] * (c10 - c00), c1 = c01 + w[1] * (c11 - c01);
    return c0 + w[2] * (c1 - c0);
}

/* RGBA of the table at v (A already scaled by the opacity scale), by the
 * convention of lib/frame/tfn.h: segment j holds x_j < v <= x_{j+1}; c_0 below the
 * range, c_last above it. */
static void classify(const rbf_tfn_table *t, float v, float rgba[4])
{
    const int n = t->num_points;
    if (v <= t->x[0] || n == 1) {
        for (int ch = 0; ch < 4; ++ch)
            rgba[ch] = v <= t->x[0] ? t->c[ch][0] : t->c_last[ch];
        return;
    }
    if (v > t->x[n - 1]) {
        for (int ch = 0; ch < 4; ++ch)
            rgba[ch] = t->c_last[ch];
        return;
    }
    float cell = (v - t->x_first) * t->inv_cell;
    cell = cell < 0.0f ? 0.0f : (cell > t->last_cell ? t->last_cell : cell);
    int j = (int)t->cell_segment[(int)cell];
    while (j > 0 && v <= t->x[j])
        --j;
    while (j + 2 < n && v > t->x[j + 1])
        ++j;
    float s = (v - t->x[j]) * t->inv_w[j];
    s = s < 0.0f ? 0.0f : (s > 1.0f ? 1.0f : s);
    for (int ch = 0; ch < 4; ++ch)
        rgba[ch] = t->c[ch][j] + s * t->dc[ch][j];
}

typedef struct cast_job {
    const rbf_grid *g;
    const rbf_render_params *params;
    const rbf_tfn_table *tables;
    rbf_view view;
    float *rgba;
    uint64_t samples[256];
} cast_job;

static void cast_row(void *user, int j, int worker)
{
    cast_job *jb = user;
    const rbf_grid *g = jb->g;
    const rbf_render_params *p = jb->params;
    const double dt = p->dt, inv_h = 1.0 / g->h;
    uint64_t samples = 0;
    for (int i = 0; i < p->width; ++i) {
        double o[3], d[3], te, tx;
        float C[3] = {0, 0, 0}, A = 0.0f;
        rbf_view_ray(&jb->view, i, j, o, d);
        if (rbf_ray_box(o, d, g->box_lo, g->box_hi, &te, &tx)) {
            const double k1 = rbf_first_sample_at_or_after(tx, dt);
            /* grid coordinates of the ray, so that a sample costs a multiply-add */
            float u0[3], du[3];
            for (int a = 0; a < 3; ++a) {
                u0[a] = (float)((o[a] - g->origin[a]) * inv_h);
                du[a] = (float)(d[a] * inv_h);
            }
            for (double k = rbf_first_sample_at_or_after(te, dt); k < k1; k += 1.0) {
                const float t = (float)((k + 0.5) * dt);
                const float u[3] = {u0[0] + t * du[0], u0[1] + t * du[1], u0[2] + t * du[2]};
                float tau = 0.0f, c[3] = {0, 0, 0}, cw[3];
                size_t base = 0;
                const int inside = cell_of(g, u, &base, cw);
                for (uint32_t m = 0; m < g->num_fields; ++m) {
                    float q[4];
                    const float v = inside ? trilinear(g, g->values + m * g->nodes + base, cw) : 0.0f;
                    if (v == 0.0f && jb->tables[m].transparent_at_zero)
                        continue; /* A(0) = 0: adds nothing */
                    classify(&jb->tables[m], v, q);
                    tau += q[3];
                    for (int ch = 0; ch < 3; ++ch)
                        c[ch] += q[3] * q[ch];
                }
                ++samples;
                if (tau <= 0.0f)
                    continue;
                const float w = (1.0f - A) * (1.0f - expf(-tau * p->dt)) / tau;
                for (int ch = 0; ch < 3; ++ch)
                    C[ch] += w * c[ch];
                A += w * tau;
                if (p->alpha_ext < 1.0f && A >= p->alpha_ext)
                    break;
            }
        }
        float *dst = jb->rgba + ((size_t)j * p->width + i) * 4;
        dst[0] = C[0], dst[1] = C[1], dst[2] = C[2], dst[3] = A;
    }
    jb->samples[worker & 255] += samples;
}

rbf_status rbf_render_grid(const rbf_grid *grid, const rbf_camera *camera, const rbf_tfn *tfns,
                           int num_tfns, const rbf_render_params *params, rbf_framebuffer *fb,
                           rbf_render_stats *stats)
{
    const double t0 = rbf_now_ms();
    if (!grid) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "grid is NULL");
    rbf_frame_view fv;
    rbf_status st = rbf_check_render_args(grid->scene, camera, tfns, num_tfns, params, fb, &fv);
    if (st)
        return st;
    cast_job *jb = calloc(1, sizeof *jb);
    rbf_tfn_table *tables = calloc((size_t)num_tfns, sizeof *tables);
    if (!jb || !tables) {
        free(jb);
        free(tables);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate the grid renderer's tables");
    }
    int built = 0;
    for (; built < num_tfns; ++built)
        if ((st = rbf_tfn_table_build(&tfns[built], params->opacity_scale, &tables[built])))
            break;
    jb->view = fv.view; /* the camera relative to the scene centre */
    int threads = 0;
    if (!st) {
        jb->g = grid;
        jb->params = params;
        jb->tables = tables;
        jb->rgba = fb->rgba;
        threads = rbf_workers_rows(params->height, params->threads > 256 ? 256 : params->threads,
                                   RBF_CALLER_MXCSR,
                                    cast_row, jb);
    }
    if (!st && stats) {
        memset(stats, 0, sizeof *stats);
        for (int w = 0; w < 256; ++w)
            stats->samples += jb->samples[w];
        stats->ms = rbf_now_ms() - t0;
        stats->isa = RBF_ISA_SCALAR;
        stats->threads = threads;
        stats->kernel = grid->kernel;
        stats->sigma = grid->sigma;
        stats->dt = params->dt;
    }
    for (int m = 0; m < built; ++m)
        rbf_tfn_table_free(&tables[m]);
    free(tables);
    free(jb);
    return st ? st : rbf_ok();
}
