/* Frame driver: picks the backend, spreads tiles over worker threads through
 * an atomic counter (dynamic balance; every tile is rendered by exactly the
 * same code whatever thread takes it, so images are bit-identical for any
 * thread count), runs workers with FTZ/DAZ and restores the caller's MXCSR. */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <xmmintrin.h>

#include "error.h"
#include "frame.h"
#include "render_internal.h"
#include "scene.h"

const rbf_backend *rbf_backend_for(rbf_isa isa)
{
    switch (isa) {
    case RBF_ISA_SSE: return &rbf_backend_sse;
    case RBF_ISA_AVX2: return &rbf_backend_avx2;
    case RBF_ISA_AVX512: return &rbf_backend_avx512;
    default: return &rbf_backend_scalar;
    }
}

typedef struct job {
    const rbf_frame *frame;
    const rbf_backend *backend;
    const rbf_trace *trace;
    int tile, tiles_x, tiles_total;
    int next_tile;            /* atomic */
    size_t scratch_floats;
} job;

typedef struct worker {
    job *job;
    rbf_counters counters;
    int failed;
    pthread_t thread;
} worker;

static void *work(void *arg)
{
    worker *w = arg;
    job *jb = w->job;
    const unsigned saved = _mm_getcsr();
    _mm_setcsr(RBF_WORKER_MXCSR);
    float *scratch = NULL;
    if (posix_memalign((void **)&scratch, 64, jb->scratch_floats * sizeof(float))) {
        w->failed = 1;
        _mm_setcsr(saved);
        return NULL;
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
        jb->backend->render_tile(jb->frame, x0, y0, x1, y1, scratch, &w->counters, jb->trace);
    }
    free(scratch);
    _mm_setcsr(saved);
    return NULL;
}

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static int default_threads(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (n > 256 ? 256 : (int)n);
}

rbf_status rbf_render_traced(const rbf_scene *scene, const rbf_camera *camera, const rbf_tfn *tfns,
                             int num_tfns, const rbf_render_params *params, rbf_framebuffer *fb,
                             rbf_render_stats *stats, const rbf_trace *trace)
{
    const double t0 = now_ms();
    rbf_status st = rbf_check_render_args(scene, camera, tfns, num_tfns, params, fb);
    if (st)
        return st;
    if (params->kernel != RBF_KERNEL_GAUSSIAN) /* until the packet kernels have it */
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "kernel %s: only rbf_render_reference and "
                        "rbf_render_projection implement it so far", rbf_kernel_name(params->kernel));
    rbf_isa isa;
    if ((st = rbf_isa_resolve(params->isa, &isa)))
        return st;
    rbf_frame_storage fs;
    if ((st = rbf_frame_prepare(scene, camera, tfns, num_tfns, params, fb, &fs)))
        return st;

    job jb;
    memset(&jb, 0, sizeof jb);
    jb.frame = &fs.frame;
    jb.backend = rbf_backend_for(isa);
    jb.trace = trace;
    jb.tile = params->tile_size;
    jb.tiles_x = (params->width + jb.tile - 1) / jb.tile;
    jb.tiles_total = jb.tiles_x * ((params->height + jb.tile - 1) / jb.tile);
    jb.scratch_floats = rbf_kernel_scratch_floats(params->buffer_len, fs.frame.num_fields,
                                                  jb.backend->lanes);
    int nthreads = params->threads ? params->threads : default_threads();
    if (trace) {
        nthreads = 1;             /* observers are not thread-safe */
        fs.frame.count_work = 1;  /* traced particles are the counted ones */
    }
    if (nthreads > jb.tiles_total)
        nthreads = jb.tiles_total;
    worker *workers = calloc((size_t)nthreads, sizeof *workers);
    if (!workers) {
        rbf_frame_release(&fs);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate %d workers", nthreads);
    }
    int started = 1;
    for (int i = 0; i < nthreads; ++i)
        workers[i].job = &jb;
    for (int i = 1; i < nthreads; ++i, ++started)
        if (pthread_create(&workers[i].thread, NULL, work, &workers[i]))
            break;
    work(&workers[0]); /* the caller works too */
    rbf_counters total;
    memset(&total, 0, sizeof total);
    int failed = 0;
    for (int i = 0; i < started; ++i) {
        if (i > 0)
            pthread_join(workers[i].thread, NULL);
        failed |= workers[i].failed;
        total.samples += workers[i].counters.samples;
        total.evaluations += workers[i].counters.evaluations;
        total.slots += workers[i].counters.slots;
        total.rows_reached += workers[i].counters.rows_reached;
        total.particles += workers[i].counters.particles;
        total.nodes += workers[i].counters.nodes;
        total.passes += workers[i].counters.passes;
    }
    free(workers);
    rbf_frame_release(&fs);
    if (failed || jb.next_tile < jb.tiles_total)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "a worker could not allocate its sample buffer");
    if (stats) {
        stats->ms = now_ms() - t0;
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
    }
    return rbf_ok();
}

rbf_status rbf_render(const rbf_scene *scene, const rbf_camera *camera, const rbf_tfn *tfns,
                      int num_tfns, const rbf_render_params *params, rbf_framebuffer *fb,
                      rbf_render_stats *stats)
{
    return rbf_render_traced(scene, camera, tfns, num_tfns, params, fb, stats, NULL);
}
