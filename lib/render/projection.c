/* Projection mode, fast path: the frame for the backend's packet kernel
 * (simd/kernel/projection_tpl.h: ray packets through the scene's BVH, the
 * closed-form line integral per particle and lane, compensated float sums),
 * tiles spread over the pool's workers (lib/runtime/workers.h); every pixel is computed from
 * its own ray alone, whichever packet, tile or thread takes it. Also the
 * argument checks shared with the reference, and the colour mapping. */
#include "render/projection.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scene/bvh.h"
#include "backend/dispatch.h"
#include "runtime/error.h"
#include "frame/frame.h"
#include "frame/framebuffer.h"
#include "scene/scene.h"
#include "frame/tfn.h"
#include "runtime/clock.h"
#include "runtime/workers.h"

rbf_status rbf_check_projection_args(const rbf_scene *scene, const rbf_camera *camera,
                                     const rbf_render_params *p, const void *out)
{
    if (!scene) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (!camera) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "camera is NULL");
    if (!p) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "params is NULL");
    if (!out) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "out is NULL");
    rbf_status st = rbf_check_committed_size(scene, p->width, p->height);
    if (st)
        return st;
    if ((st = rbf_params_check(p, RBF_PARAM_PROJECTION))) /* lib/params/params.c */
        return st;
    if ((st = rbf_scene_check_column(scene, p->kappa,
                                     rbf_kernel_shape_of(p->kernel, p->sigma).scale)))
        return st;
    rbf_view view;
    return rbf_view_setup(camera, p->width, p->height, &view);
}

typedef struct proj_job {
    rbf_proj_frame frame;
    rbf_projection_fn fn;
    int tile, tiles_x, tiles;
    uint32_t *stacks; /* per worker, stack_len each */
    size_t stack_len;
    uint64_t terms[256]; /* per worker */
} proj_job;

/* One tile, on the backend's packets (the pool runs it under the workers'
 * MXCSR: round to nearest whatever the caller set, FTZ/DAZ). */
static void project_tile(void *user, int t, int worker)
{
    proj_job *jb = user;
    const int x0 = (t % jb->tiles_x) * jb->tile, y0 = (t / jb->tiles_x) * jb->tile;
    const int x1 = x0 + jb->tile < jb->frame.width ? x0 + jb->tile : jb->frame.width;
    const int y1 = y0 + jb->tile < jb->frame.height ? y0 + jb->tile : jb->frame.height;
    jb->terms[worker] += jb->fn(&jb->frame, x0, y0, x1, y1, jb->stacks + (size_t)worker * jb->stack_len);
}

rbf_status rbf_render_projection(const rbf_scene *scene, const rbf_camera *camera,
                                 const rbf_render_params *params, float *out,
                                 rbf_render_stats *stats)
{
    const double t0 = rbf_now_ms();
    rbf_status st = rbf_check_projection_args(scene, camera, params, out);
    if (st)
        return st;
    if (params->tile_size < 1 || params->tile_size > 4096)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "tile_size = %d must be in [1, 4096]", params->tile_size);
    rbf_isa isa;
    if ((st = rbf_isa_resolve(params->isa, &isa)))
        return st;
    proj_job *jb = calloc(1, sizeof *jb);
    if (!jb)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "projection: cannot allocate its job");
    rbf_proj_frame *f = &jb->frame;
    if ((st = rbf_scene_relative_view(scene, camera, params->width, params->height, &f->view))) {
        free(jb);
        return st;
    }
    const rbf_particles *p = &scene->p;
    const rbf_kernel_shape shape = rbf_kernel_shape_of(params->kernel, params->sigma);
    f->p = p;
    f->nodes = scene->bvh.nodes;
    f->width = params->width;
    f->height = params->height;
    f->sigma = params->sigma;
    f->scale = (float)(params->kappa * shape.scale);
    f->offset = (float)shape.offset;
    f->num_fields = (int)p->num_fields;
    f->out = out;
    /* the float origins moved to the sigma-grown box's near distance (the
     * same for every ray: pixels stay independent of packets and tiles) */
    double lo[3], hi[3];
    rbf_frame_box(scene, params->sigma, lo, hi);
    f->shift = rbf_view_near(&f->view, lo, hi);
    f->tmin = (float)-f->shift;
    const rbf_backend *b = rbf_backend_for(isa);
    jb->fn = rbf_projection_for(b, p);
    jb->tile = params->tile_size;
    jb->tiles_x = (params->width + jb->tile - 1) / jb->tile;
    jb->tiles = jb->tiles_x * ((params->height + jb->tile - 1) / jb->tile);
    const int threads = rbf_workers_count(params->threads > 256 ? 256 : params->threads);
    jb->stack_len = 2 * ((size_t)scene->bvh.depth + 2);
    jb->stacks = malloc((size_t)threads * jb->stack_len * sizeof *jb->stacks);
    if (!jb->stacks) {
        free(jb);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "projection: cannot allocate traversal stacks");
    }
    const int ran = rbf_workers_rows(jb->tiles, threads, RBF_WORKER_MXCSR, project_tile, jb);
    if (stats) {
        memset(stats, 0, sizeof *stats);
        for (int w = 0; w < 256; ++w)
            stats->evaluations += jb->terms[w];
        stats->ms = rbf_now_ms() - t0;
        stats->isa = isa;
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
