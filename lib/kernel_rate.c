/* rbf_measure_kernel_rate: the bare-kernel ceiling for rbfbench's efficiency
 * figure, run on the same worker set-up as rendering (FTZ/DAZ threads). */
#include <pthread.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>
#include <xmmintrin.h>

#include "error.h"
#include "render_internal.h"

typedef struct rate_job {
    const rbf_backend *backend;
    int exp_mode;
    double seconds;
    uint64_t slots;
    double ms;
    pthread_t thread;
} rate_job;

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static void *run(void *arg)
{
    rate_job *j = arg;
    const unsigned saved = _mm_getcsr();
    _mm_setcsr(RBF_WORKER_MXCSR);
    enum { ROWS = 32 };
    float *block = NULL;
    if (posix_memalign((void **)&block, 64, (size_t)ROWS * j->backend->lanes * sizeof(float)) == 0) {
        for (int i = 0; i < ROWS * j->backend->lanes; ++i)
            block[i] = 0.0f;
        const double t0 = now_ms();
        do {
            j->slots += j->backend->kernel_block(block, ROWS, 4096, j->exp_mode);
            j->ms = now_ms() - t0;
        } while (j->ms < j->seconds * 1e3);
        free(block);
    }
    _mm_setcsr(saved);
    return NULL;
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
    if (threads == 0) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        threads = n < 1 ? 1 : (n > 256 ? 256 : (int)n);
    }
    rate_job *jobs = calloc((size_t)threads, sizeof *jobs);
    if (!jobs)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate %d benchmark threads", threads);
    int started = 1;
    for (int i = 0; i < threads; ++i) {
        jobs[i].backend = rbf_backend_for(isa);
        jobs[i].exp_mode = (int)exp_mode;
        jobs[i].seconds = seconds;
    }
    for (int i = 1; i < threads; ++i, ++started)
        if (pthread_create(&jobs[i].thread, NULL, run, &jobs[i]))
            break;
    run(&jobs[0]);
    double total = 0.0;
    for (int i = 0; i < started; ++i) {
        if (i > 0)
            pthread_join(jobs[i].thread, NULL);
        if (jobs[i].ms > 0.0)
            total += jobs[i].slots / (jobs[i].ms * 1e-3);
    }
    free(jobs);
    *rate = total;
    return rbf_ok();
}
