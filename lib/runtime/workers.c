/* The library's thread pool: n workers (the caller is one of them), each run
 * with the worker MXCSR and the caller's restored. Threads live for one call:
 * a frame's or a measurement's work is long next to starting them. */
#include "runtime/workers.h"

#include <pthread.h>
#include <stdlib.h>
#include <unistd.h>
#include <xmmintrin.h>

typedef struct worker {
    void (*fn)(void *ctx, int worker);
    void *ctx;
    int index;
    pthread_t thread;
} worker;

static void *run(void *arg)
{
    const worker *w = arg;
    const unsigned saved = _mm_getcsr();
    _mm_setcsr(RBF_WORKER_MXCSR);
    w->fn(w->ctx, w->index);
    _mm_setcsr(saved);
    return NULL;
}

int rbf_workers_default(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (n > 256 ? 256 : (int)n);
}

int rbf_workers_run(int n, void (*fn)(void *ctx, int worker), void *ctx)
{
    if (n < 1)
        n = 1;
    worker one, *ws = n > 1 ? calloc((size_t)n, sizeof *ws) : &one;
    if (!ws) { /* no memory for the others: the caller does it all */
        ws = &one;
        n = 1;
    }
    for (int i = 0; i < n; ++i)
        ws[i] = (worker){fn, ctx, i, 0};
    int started = 1;
    for (int i = 1; i < n; ++i, ++started)
        if (pthread_create(&ws[i].thread, NULL, run, &ws[i]))
            break;
    run(&ws[0]);
    for (int i = 1; i < started; ++i)
        pthread_join(ws[i].thread, NULL);
    if (ws != &one)
        free(ws);
    return started;
}
