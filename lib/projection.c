/* Projection mode, fast path: per ray, the scene's BVH (node boxes of the
 * centres grown by sigma times the node's largest radius) finds the particles
 * whose support the ray crosses, and each adds its closed-form line integral
 * (lib/projection.h) in double. Rows are spread over threads; every pixel is
 * computed by the same code whichever thread takes it. */
#include "projection.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "bvh.h"
#include "error.h"
#include "framebuffer.h"
#include "scene.h"
#include "tfn.h"

rbf_status rbf_check_projection_args(const rbf_scene *scene, const rbf_camera *camera,
                                     const rbf_render_params *p, const void *out)
{
    if (!scene) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (!camera) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "camera is NULL");
    if (!p) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "params is NULL");
    if (!out) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "out is NULL");
    if (!scene->committed)
        return rbf_fail(RBF_ERR_NOT_COMMITTED, "scene has %s: call rbf_scene_commit first",
                        scene->builds ? "changed since its last commit" : "never been committed");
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

rbf_status rbf_projection_view(const rbf_scene *scene, const rbf_camera *camera, int width,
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
    int next_row; /* atomic */
    uint64_t evaluations;
} proj_job;

static uint64_t project_ray(const proj_job *jb, int i, int j, uint32_t *stack)
{
    const rbf_particles *p = &jb->scene->p;
    const rbf_bvh_node *nodes = jb->scene->bvh.nodes;
    const double sigma = jb->params->sigma, kappa = jb->params->kappa;
    const size_t M = p->num_fields;
    double o[3], d[3], inv[3], acc[64];
    double *sum = M <= 64 ? acc : calloc(M, sizeof *sum);
    if (!sum)
        return 0;
    memset(sum, 0, (M <= 64 ? M : 0) * sizeof *sum);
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
    if (sum != acc)
        free(sum);
    return terms;
}

static void *project_rows(void *arg)
{
    proj_job *jb = arg;
    uint32_t *stack = malloc((jb->scene->bvh.depth + 2) * 2 * sizeof *stack);
    uint64_t terms = 0;
    if (stack)
        for (;;) {
            const int j = __atomic_fetch_add(&jb->next_row, 1, __ATOMIC_RELAXED);
            if (j >= jb->params->height)
                break;
            for (int i = 0; i < jb->params->width; ++i)
                terms += project_ray(jb, i, j, stack);
        }
    free(stack);
    __atomic_fetch_add(&jb->evaluations, terms, __ATOMIC_RELAXED);
    return NULL;
}

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

rbf_status rbf_render_projection(const rbf_scene *scene, const rbf_camera *camera,
                                 const rbf_render_params *params, float *out,
                                 rbf_render_stats *stats)
{
    const double t0 = now_ms();
    rbf_status st = rbf_check_projection_args(scene, camera, params, out);
    if (st)
        return st;
    proj_job jb;
    memset(&jb, 0, sizeof jb);
    if ((st = rbf_projection_view(scene, camera, params->width, params->height, &jb.view)))
        return st;
    jb.scene = scene;
    jb.params = params;
    jb.shape = rbf_kernel_shape_of(params->kernel, params->sigma);
    jb.out = out;
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    int nthreads = params->threads ? params->threads : (cores < 1 ? 1 : (int)cores);
    if (nthreads > params->height)
        nthreads = params->height;
    pthread_t *th = calloc((size_t)nthreads, sizeof *th);
    if (!th)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate %d projection workers", nthreads);
    int started = 1;
    for (int k = 1; k < nthreads; ++k, ++started)
        if (pthread_create(&th[k], NULL, project_rows, &jb))
            break;
    project_rows(&jb);
    for (int k = 1; k < started; ++k)
        pthread_join(th[k], NULL);
    free(th);
    if (jb.next_row < params->height)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "projection: a worker could not allocate its stack");
    if (stats) {
        memset(stats, 0, sizeof *stats);
        stats->ms = now_ms() - t0;
        stats->isa = RBF_ISA_SCALAR;
        stats->threads = started;
        stats->evaluations = jb.evaluations;
        stats->kernel = params->kernel;
        stats->sigma = params->sigma;
        stats->dt = 0.0f; /* exact: no samples */
    }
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
