#include "runtime/parallel.h"

#include <pthread.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

typedef struct pool {
    int rows, next; /* next: atomic */
    void (*fn)(void *user, int row, int worker);
    void *user;
} pool;

typedef struct member {
    pool *p;
    int id;
    pthread_t thread;
} member;

static void *run(void *arg)
{
    member *m = arg;
    for (;;) {
        const int r = __atomic_fetch_add(&m->p->next, 1, __ATOMIC_RELAXED);
        if (r >= m->p->rows)
            break;
        m->p->fn(m->p->user, r, m->id);
    }
    return NULL;
}

int rbf_parallel_threads(int threads)
{
    if (threads > 0)
        return threads;
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (n > 256 ? 256 : (int)n);
}

int rbf_parallel_rows(int rows, int threads, void (*fn)(void *user, int row, int worker),
                      void *user)
{
    pool p = {rows, 0, fn, user};
    int n = rbf_parallel_threads(threads);
    if (n > rows)
        n = rows > 0 ? rows : 1;
    member local[8], *m = n <= 8 ? local : calloc((size_t)n, sizeof *m);
    if (!m) {
        m = local;
        n = 1;
    }
    int started = 1;
    for (int i = 0; i < n; ++i) {
        m[i].p = &p;
        m[i].id = i;
    }
    for (int i = 1; i < n; ++i, ++started)
        if (pthread_create(&m[i].thread, NULL, run, &m[i]))
            break;
    run(&m[0]); /* the caller works too; a thread that failed to start leaves its rows to others */
    for (int i = 1; i < started; ++i)
        pthread_join(m[i].thread, NULL);
    if (m != local)
        free(m);
    return started;
}

size_t rbf_parallel_chunks(size_t n, size_t grain)
{
    const size_t k = grain ? n / grain : n;
    return k < 1 ? 1 : (k > 256 ? 256 : k);
}

double rbf_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}
