/* The one thread pool of the library (lib/runtime/workers.c): rendering,
 * projection, the references, the grid baseline, the scene's commit and the
 * kernel-rate measurement all run their work through it.
 *
 * The one MXCSR rule: every worker, the caller's thread (worker 0) included,
 * runs the work under the MXCSR the call names and gets its own back after.
 * The renderers' kernels name RBF_WORKER_MXCSR; work that must compute what
 * the caller's own arithmetic would (the references, the scene's build) names
 * RBF_CALLER_MXCSR. */
#ifndef RBF_WORKERS_H
#define RBF_WORKERS_H
#include <stddef.h>

/* Round to nearest (whatever the caller set, so results do not depend on it),
 * all exceptions masked, flush-to-zero and denormals-are-zero (exp underflow
 * and tiny weights would otherwise take the ~100-cycle denormal path). */
#define RBF_WORKER_MXCSR 0x9FC0u
/* The caller's MXCSR, read when the call starts (not a register value: its
 * reserved bits are set). */
#define RBF_CALLER_MXCSR 0xFFFFFFFFu

/* Threads for a `threads` setting: itself when > 0, else one per online core
 * (1..256). */
int rbf_workers_count(int threads);

/* Runs fn(ctx, w) for w in [0, started) on `started` threads, the caller
 * being worker 0; returns `started`: n, or fewer (at least 1) when threads
 * could not be created. The work must not depend on how many workers share it. */
int rbf_workers_run(int n, unsigned mxcsr, void (*fn)(void *ctx, int worker), void *ctx);

/* Calls fn(user, row, worker) for every row in [0, rows), rows handed out
 * one at a time through an atomic counter, on rbf_workers_count(threads)
 * workers (no more than rows); worker identifies the thread (for per-thread
 * scratch). Returns the number of workers that ran (>= 1). */
int rbf_workers_rows(int rows, int threads, unsigned mxcsr,
                     void (*fn)(void *user, int row, int worker), void *user);

/* A fixed split of [0, n) into chunks of at least `grain` elements (at most
 * 256 chunks): a function of n and grain alone, never of the thread count, so
 * per-chunk results combined in chunk order are the same on any number of
 * threads. Chunk c is [rbf_chunk_begin(n, k, c), rbf_chunk_begin(n, k, c + 1)). */
size_t rbf_chunk_count(size_t n, size_t grain);
static inline size_t rbf_chunk_begin(size_t n, size_t chunks, size_t c)
{
    return c >= chunks ? n : n / chunks * c + n % chunks * c / chunks; /* no overflow */
}

#endif
