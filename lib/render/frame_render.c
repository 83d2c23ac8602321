/* One frame's tiles, below any planning: takes the entry point
 * lib/backend/dispatch.c picks for the frame and spreads tiles over the
 * workers (lib/runtime/workers.c: FTZ/DAZ, the caller's MXCSR restored)
 * through an atomic counter (dynamic balance; every tile is rendered by
 * exactly the same code whatever thread takes it, so images are
 * bit-identical for any thread count). rbf_render (lib/render/render.c),
 * the planner's pilots (lib/planner/) and rbf_render_brick call it. */
#include <stdlib.h>
#include <string.h>

#include "backend/dispatch.h"
#include "runtime/error.h"
#include "frame/frame.h"
#include "frame/rays.h"
#include "render/frame_render.h"
#include "scene/scene.h"
#include "runtime/clock.h"
#include "runtime/workers.h"

/* What one worker reports, a cache line of its own (the kernel bumps the
 * counters often). */
typedef struct slot {
    rbf_counters counters;
    int failed;
} __attribute__((aligned(64))) slot;

typedef struct job {
    const rbf_frame *frame;
    rbf_tile_fn tile_fn;
    const rbf_trace *trace;
    int tile, tiles_x, tiles_total;
    int next_tile;            /* atomic */
    size_t scratch_floats;
    struct slot *slots;       /* one per worker */
    int cull;                 /* tiles outside `pixels` see no volume */
    double pixels[4];         /* the box's pixel-centre bound, with a margin (empty: +inf..-inf) */
} job;

/* A tile whose pixel centres all lie outside the volume box's projection (or
 * any tile, when the box lies behind the eye and the bound is empty): no
 * ray meets the box (so none meets a sphere in it either), and the kernel
 * would write what this writes, transparent black, to every pixel. Half the
 * tiles of a centred object are such; they cost the per-ray set-up alone. */
static int tile_outside(const job *jb, int x0, int y0, int x1, int y1)
{
    const double *r = jb->pixels;
    return jb->cull && (x1 - 0.5 < r[0] || x0 + 0.5 > r[1] || y1 - 0.5 < r[2] || y0 + 0.5 > r[3]);
}

static void work(void *arg, int w)
{
    job *jb = arg;
    float *scratch = NULL;
    if (posix_memalign((void **)&scratch, 64, jb->scratch_floats * sizeof(float))) {
        jb->slots[w].failed = 1;
        return;
    }
    for (;;) {
        const int t = __atomic_fetch_add(&jb->next_tile, 1, __ATOMIC_RELAXED);
        if (t >= jb->tiles_total)
            break;
        const int tx = t % jb->tiles_x, ty = t / jb->tiles_x;
        const int x0 = tx * jb->tile, y0 = ty * jb->tile;
        int x1 = x0 + jb->tile, y1 = y0 + jb->tile;
        x1 = x1 < jb->frame->width ? x1 : jb->frame->width;
        y1 = y1 < jb->frame->height ? y1 : jb->frame->height;
        if (tile_outside(jb, x0, y0, x1, y1)) {
            for (int j = y0; j < y1; ++j)
                memset(jb->frame->rgba + ((size_t)j * (size_t)jb->frame->width + (size_t)x0) * 4,
                       0, (size_t)(x1 - x0) * 4 * sizeof(float));
            continue;
        }
        jb->tile_fn(jb->frame, x0, y0, x1, y1, scratch, &jb->slots[w].counters, jb->trace);
    }
    free(scratch);
}

rbf_status rbf_frame_render(const rbf_scene *scene, const rbf_camera *camera, const rbf_tfn *tfns,
                            int num_tfns, const rbf_render_params *params,
                            const rbf_frame_view *fv, rbf_framebuffer *fb,
                            rbf_render_stats *stats, const rbf_trace *trace,
                            const rbf_brick_clip *brick)
{
    const double t0 = rbf_now_ms();
    rbf_status st;
    rbf_isa isa;
    if ((st = rbf_isa_resolve(params->isa, &isa)))
        return st;
    rbf_frame_storage fs;
    if ((st = rbf_frame_prepare(scene, camera, tfns, num_tfns, params, fv, fb, &fs)))
        return st;
    if (brick && (st = rbf_frame_clip_to_brick(&fs.frame, brick, camera, scene->p.center))) {
        rbf_frame_release(&fs);
        return st;
    }

    job jb;
    memset(&jb, 0, sizeof jb);
    const rbf_backend *backend = rbf_backend_for(isa);
    jb.frame = &fs.frame;
    jb.trace = trace;
    jb.tile = params->tile_size;
    jb.tiles_x = (params->width + jb.tile - 1) / jb.tile;
    jb.tiles_total = jb.tiles_x * ((params->height + jb.tile - 1) / jb.tile);
    jb.scratch_floats = rbf_kernel_scratch_floats(params->buffer_len, fs.frame.num_fields * fs.frame.channels,
                                                  backend->lanes);
    int nthreads = rbf_workers_count(params->threads);
    if (trace) {
        nthreads = 1;             /* observers are not thread-safe */
        fs.frame.count_work = 1;  /* traced particles are the counted ones */
    }
    jb.tile_fn = rbf_tile_for(backend, &fs.frame);
    /* a margin of 2 pixels: the bound is computed in double, the rays too. A
     * box no ray can see (behind the eye) has an empty rect: every tile is
     * outside it. */
    jb.cull = !trace && rbf_view_box_pixels(&fs.frame.view, fs.frame.width, fs.frame.height,
                                            fs.frame.box_lo, fs.frame.box_hi,
                                            jb.pixels) != RBF_BOX_UNBOUNDED;
    jb.pixels[0] -= 2.0, jb.pixels[1] += 2.0, jb.pixels[2] -= 2.0, jb.pixels[3] += 2.0;
    if (nthreads > jb.tiles_total)
        nthreads = jb.tiles_total;
    if (posix_memalign((void **)&jb.slots, 64, (size_t)nthreads * sizeof *jb.slots)) {
        rbf_frame_release(&fs);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate %d workers", nthreads);
    }
    memset(jb.slots, 0, (size_t)nthreads * sizeof *jb.slots);
    const int started = rbf_workers_run(nthreads, RBF_WORKER_MXCSR, work, &jb);
    rbf_counters total;
    memset(&total, 0, sizeof total);
    int failed = 0;
    for (int i = 0; i < started; ++i) {
        const rbf_counters *c = &jb.slots[i].counters;
        failed |= jb.slots[i].failed;
        total.samples += c->samples;
        total.evaluations += c->evaluations;
        total.slots += c->slots;
        total.rows_reached += c->rows_reached;
        total.particles += c->particles;
        total.nodes += c->nodes;
        total.passes += c->passes;
    }
    free(jb.slots);
    const int step_factor = fs.frame.steps.max_width;
    rbf_frame_release(&fs);
    if (failed || jb.next_tile < jb.tiles_total)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "a worker could not allocate its sample buffer");
    if (stats) {
        stats->ms = rbf_now_ms() - t0;
        stats->isa = isa;
        stats->threads = started;
        stats->samples = total.samples;
        stats->evaluations = total.evaluations;
        stats->kernel_slots = total.slots;
        stats->kernel_rows_reached = total.rows_reached;
        stats->particles_visited = total.particles;
        stats->nodes_visited = total.nodes;
        stats->passes = total.passes;
        stats->kernel = params->kernel;
        stats->sigma = params->sigma;
        stats->dt = params->dt;
        stats->alpha_ext = params->alpha_ext;
        stats->exp_mode = params->exp_mode;
        stats->predicted_error = 0.0; /* the caller's, when it planned */
        stats->adaptive_steps = step_factor;
    }
    return rbf_ok();
}
