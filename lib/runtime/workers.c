/* The library's thread pool: n workers (the caller is one of them), each run
 * under the MXCSR the call names and its own restored. Threads live for one
 * call: a frame's or a build step's work is long next to starting them. */
#include "runtime/workers.h"

#include <pthread.h>
#include <stdlib.h>
#include <unistd.h>
#include <xmmintrin.h>

typedef struct worker {
    void (*fn)(void *ctx, int worker);
    void *ctx;
    int index;
    unsigned mxcsr;
    pthread_t thread;
} worker;

static void *run(void *arg)
{
    const worker *w = arg;
    const unsigned saved = _mm_getcsr();
    _mm_setcsr(w->mxcsr);
    w->fn(w->ctx, w->index);
    _mm_setcsr(saved);
    return NULL;
}

int rbf_workers_count(int threads)
{
    if (threads > 0)
        return threads;
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (n > 256 ? 256 : (int)n);
}

int rbf_workers_run(int n, unsigned mxcsr, void (*fn)(void *ctx, int worker), void *ctx)
{
    if (n < 1)
        n = 1;
    if (mxcsr == RBF_CALLER_MXCSR)
        mxcsr = _mm_getcsr();
    worker local[8], *ws = n <= 8 ? local : calloc((size_t)n, sizeof *ws);
    if (!ws) { /* no memory for the others: the caller does it all */
        ws = local;
        n = 1;
    }
    for (int i = 0; i < n; ++i)
        ws[i] = (worker){fn, ctx, i, mxcsr, 0};
    int started = 1;
    for (int i = 1; i < n; ++i, ++started)
        if (pthread_create(&ws[i].thread, NULL, run, &ws[i]))
            break;
    run(&ws[0]); /* a thread that failed to start leaves its share to the others */
    for (int i = 1; i < started; ++i)
        pthread_join(ws[i].thread, NULL);
    if (ws != local)
        free(ws);
    return started;
}

typedef struct rows_job {
    int rows, next; /* next: atomic; pthread_join publishes the rows' results */
    void (*fn)(void *user, int row, int worker);
    void *user;
} rows_job;

static void take_rows(void *ctx, int worker)
{
    rows_job *j = ctx;
    for (;;) {
        const int r = __atomic_fetch_add(&j->next, 1, __ATOMIC_RELAXED);
        if (r >= j->rows)
            break;
        j->fn(j->user, r, worker);
    }
}

int rbf_workers_rows(int rows, int threads, unsigned mxcsr,
                     void (*fn)(void *user, int row, int worker), void *user)
{
    rows_job j = {rows, 0, fn, user};
    int n = rbf_workers_count(threads);
    if (n > rows)
        n = rows > 0 ? rows : 1;
    return rbf_workers_run(n, mxcsr, take_rows, &j);
}

size_t rbf_chunk_count(size_t n, size_t grain)
{
    const size_t k = grain ? n / grain : n;
    return k < 1 ? 1 : (k > 256 ? 256 : k);
}
