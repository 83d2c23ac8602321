/* rbf_measure_kernel_rate: the bare-kernel ceiling for rbfbench's efficiency
 * figure, run on the same workers as rendering (lib/runtime/workers.c: FTZ/DAZ). */
#include <stdlib.h>

#include "backend/dispatch.h"
#include "runtime/error.h"
#include "runtime/clock.h"
#include "runtime/workers.h"

/* One worker's measurement, a cache line of its own. */
typedef struct rate_slot {
    uint64_t slots;
    double ms;
} __attribute__((aligned(64))) rate_slot;

typedef struct rate_job {
    const rbf_backend *backend;
    int exp_mode;
    double seconds;
    rate_slot *per_worker;
} rate_job;

static void run(void *arg, int w)
{
    const rate_job *j = arg;
    rate_slot *out = &j->per_worker[w];
    enum { ROWS = 32 };
    float *block = NULL;
    if (posix_memalign((void **)&block, 64, (size_t)ROWS * j->backend->lanes * sizeof(float)))
        return;
    for (int i = 0; i < ROWS * j->backend->lanes; ++i)
        block[i] = 0.0f;
    const double t0 = rbf_now_ms();
    do {
        out->slots += j->backend->kernel_block(block, ROWS, 4096, j->exp_mode);
        out->ms = rbf_now_ms() - t0;
    } while (out->ms < j->seconds * 1e3);
    free(block);
}

rbf_status rbf_measure_kernel_rate(rbf_isa isa, rbf_exp_mode exp_mode, int threads,
                                   double seconds, double *rate)
{
    if (!rate)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "evaluations_per_second is NULL");
    if ((int)exp_mode < RBF_EXP_ACCURATE || exp_mode > RBF_EXP_FAST)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "exp_mode = %d is not an rbf_exp_mode", (int)exp_mode);
    if (threads < 0 || threads > 1024 || !(seconds > 0.0 && seconds < 3600.0))
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "threads = %d or seconds = %g out of range", threads,
                        seconds);
    rbf_status st = rbf_isa_resolve(isa, &isa);
    if (st)
        return st;
    if (threads == 0)
        threads = rbf_workers_count(0);
    rate_job job = {rbf_backend_for(isa), (int)exp_mode, seconds, NULL};
    if (posix_memalign((void **)&job.per_worker, 64, (size_t)threads * sizeof *job.per_worker))
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate %d benchmark threads", threads);
    for (int i = 0; i < threads; ++i)
        job.per_worker[i] = (rate_slot){0, 0.0};
    const int started = rbf_workers_run(threads, RBF_WORKER_MXCSR, run, &job);
    double total = 0.0;
    for (int i = 0; i < started; ++i)
        if (job.per_worker[i].ms > 0.0)
            total += job.per_worker[i].slots / (job.per_worker[i].ms * 1e-3);
    free(job.per_worker);
    *rate = total;
    return rbf_ok();
}
