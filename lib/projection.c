/* Projection mode, fast path: per ray, the scene's BVH (node boxes of the
 * centres grown by sigma times the node's largest radius) finds the particles
 * whose support the ray crosses, and each adds its closed-form line integral
 * (lib/projection.h) in double. Rows are spread over threads (lib/parallel.h);
 * every pixel is computed by the same code whichever thread takes it. */
#include "projection.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bvh.h"
#include "error.h"
#include "frame.h"
#include "framebuffer.h"
#include "parallel.h"
#include "scene.h"
#include "tfn.h"

rbf_status rbf_check_projection_args(const rbf_scene *scene, const rbf_camera *camera,
                                     const rbf_render_params *p, const void *out)
{
    if (!scene) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (!camera) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "camera is NULL");
    if (!p) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "params is NULL");
    if (!out) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "out is NULL");
    rbf_status st0 = rbf_check_committed(scene);
    if (st0)
        return st0;
    rbf_status st = rbf_check_image_size(p->width, p->height);
    if (st)
        return st;
    if (!(isfinite(p->sigma) && p->sigma > 0.0f && p->sigma <= 1e3f))
        return rbf_fail(RBF_ERR_BAD_SIGMA, "sigma = %g must be finite, > 0 and <= 1000", (double)p->sigma);
    if (!(isfinite(p->kappa) && p->kappa > 0.0f))
        return rbf_fail(RBF_ERR_BAD_KAPPA, "kappa = %g must be finite and > 0", (double)p->kappa);
    if ((int)p->kernel < RBF_KERNEL_GAUSSIAN || p->kernel > RBF_KERNEL_SMOOTH)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "kernel = %d is not an rbf_kernel", (int)p->kernel);
    if (p->threads < 0 || p->threads > 1024)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "threads = %d must be in [0, 1024]", p->threads);
    rbf_view view;
    return rbf_view_setup(camera, p->width, p->height, &view);
}

rbf_status rbf_scene_relative_view(const rbf_scene *scene, const rbf_camera *camera, int width,
                               int height, rbf_view *view)
{
    rbf_camera rel = *camera;
    for (int a = 0; a < 3; ++a) {
        rel.eye[a] -= scene->p.center[a];
        rel.look_at[a] -= scene->p.center[a];
    }
    return rbf_view_setup(&rel, width, height, view);
}

/* Does the ray o + t d, t >= 0, meet the node's box grown by g? */
static int ray_meets(const rbf_bvh_node *nd, double g, const double o[3], const double inv[3])
{
    double tn = 0.0, tf = INFINITY;
    for (int a = 0; a < 3; ++a) {
        double t0 = (nd->lo[a] - g - o[a]) * inv[a], t1 = (nd->hi[a] + g - o[a]) * inv[a];
        if (t0 > t1) {
            double s = t0;
            t0 = t1;
            t1 = s;
        }
        tn = t0 > tn ? t0 : tn;
        tf = t1 < tf ? t1 : tf;
    }
    return tn <= tf;
}

typedef struct proj_job {
    const rbf_scene *scene;
    const rbf_render_params *params;
    rbf_view view;
    rbf_kernel_shape shape;
    float *out;
    uint32_t *stacks; /* per worker, stack_len each */
    size_t stack_len;
    uint64_t terms[256]; /* per worker */
} proj_job;

/* Projects pixel (i, j); returns the particle terms that were non-zero. */
static uint64_t project_ray(const proj_job *jb, int i, int j, uint32_t *stack, double *sum)
{
    const rbf_particles *p = &jb->scene->p;
    const rbf_bvh_node *nodes = jb->scene->bvh.nodes;
    const double sigma = jb->params->sigma, kappa = jb->params->kappa;
    const size_t M = p->num_fields;
    double o[3], d[3], inv[3];
    memset(sum, 0, M * sizeof *sum);
    rbf_view_ray(&jb->view, i, j, o, d);
    for (int a = 0; a < 3; ++a)
        inv[a] = d[a] == 0.0 ? (signbit(d[a]) ? -1e300 : 1e300) : 1.0 / d[a];
    uint64_t terms = 0;
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const uint32_t n = stack[--top];
        const rbf_bvh_node *nd = &nodes[n];
        if (!ray_meets(nd, sigma * nd->max_radius, o, inv))
            continue;
        if (nd->count == 0) {
            stack[top++] = nd->index;
            stack[top++] = n + 1;
            continue;
        }
        for (uint32_t q = nd->index; q < nd->index + nd->count; ++q) {
            const double t = rbf_projection_term(p, q, &jb->shape, sigma, kappa, o, d);
            terms += t != 0.0;
            sum[p->field ? p->field[q] : 0] += t;
        }
    }
    float *px = jb->out + ((size_t)j * jb->params->width + i) * M;
    for (size_t m = 0; m < M; ++m)
        px[m] = (float)sum[m];
    return terms;
}

static void project_row(void *user, int j, int worker)
{
    proj_job *jb = user;
    uint32_t *stack = jb->stacks + (size_t)worker * jb->stack_len;
    double *sum = (double *)(stack + jb->stack_len - 2 * jb->scene->p.num_fields);
    uint64_t terms = 0;
    for (int i = 0; i < jb->params->width; ++i)
        terms += project_ray(jb, i, j, stack, sum);
    jb->terms[worker] += terms;
}

rbf_status rbf_render_projection(const rbf_scene *scene, const rbf_camera *camera,
                                 const rbf_render_params *params, float *out,
                                 rbf_render_stats *stats)
{
    const double t0 = rbf_now_ms();
    rbf_status st = rbf_check_projection_args(scene, camera, params, out);
    if (st)
        return st;
    proj_job *jb = calloc(1, sizeof *jb);
    if (!jb)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "projection: cannot allocate its job");
    if ((st = rbf_scene_relative_view(scene, camera, params->width, params->height, &jb->view))) {
        free(jb);
        return st;
    }
    const int threads = rbf_parallel_threads(params->threads > 256 ? 256 : params->threads);
    /* per worker: the traversal stack (depth + 2 pairs), then the field sums
     * (2 uint32 per double, 8-byte aligned since stack_len is even) */
    jb->stack_len = 2 * (scene->bvh.depth + 2) + 2 * (size_t)scene->p.num_fields;
    jb->stacks = malloc((size_t)threads * jb->stack_len * sizeof *jb->stacks);
    if (!jb->stacks) {
        free(jb);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "projection: cannot allocate traversal stacks");
    }
    jb->scene = scene;
    jb->params = params;
    jb->shape = rbf_kernel_shape_of(params->kernel, params->sigma);
    jb->out = out;
    const int ran = rbf_parallel_rows(params->height, threads, project_row, jb);
    if (stats) {
        memset(stats, 0, sizeof *stats);
        for (int w = 0; w < 256; ++w)
            stats->evaluations += jb->terms[w];
        stats->ms = rbf_now_ms() - t0;
        stats->isa = RBF_ISA_SCALAR;
        stats->threads = ran;
        stats->kernel = params->kernel;
        stats->sigma = params->sigma;
        stats->dt = 0.0f; /* exact: no samples */
    }
    free(jb->stacks);
    free(jb);
    return rbf_ok();
}

rbf_status rbf_projection_colorize(const float *values, int num_fields, int field,
                                   const rbf_tfn *colormap, int log_scale, rbf_framebuffer *fb)
{
    if (!values) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "values is NULL");
    if (!colormap) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "colormap is NULL");
    if (!fb) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "framebuffer is NULL");
    if (num_fields < 1 || field < 0 || field >= num_fields)
        return rbf_fail(RBF_ERR_BAD_FIELD_ID, "field = %d must be in [0, num_fields = %d)", field,
                        num_fields);
    if (log_scale != 0 && log_scale != 1)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "log_scale = %d must be 0 or 1", log_scale);
    rbf_status st = rbf_tfn_validate(colormap, 0);
    if (st)
        return st;
    const size_t n = (size_t)fb->width * fb->height;
    for (size_t q = 0; q < n; ++q) {
        double v = values[q * num_fields + field], rgba[4];
        if (log_scale)
            v = v > 0.0 ? log10(v) : -INFINITY; /* clamped to the map's low end */
        rbf_tfn_eval(colormap, isfinite(v) ? v : (double)colormap->points[0].x, rgba);
        const double a = rgba[3] < 0.0 ? 0.0 : (rgba[3] > 1.0 ? 1.0 : rgba[3]);
        for (int ch = 0; ch < 3; ++ch)
            fb->rgba[q * 4 + ch] = (float)(rgba[ch] * a);
        fb->rgba[q * 4 + 3] = (float)a;
    }
    return rbf_ok();
}
