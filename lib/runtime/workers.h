/* The one thread pool of the library (lib/runtime/workers.c): rendering and the
 * kernel-rate measurement both run their work through it. */
#ifndef RBF_WORKERS_H
#define RBF_WORKERS_H

/* MXCSR of worker threads: round to nearest (whatever the caller set, so
 * results do not depend on it), all exceptions masked, flush-to-zero and
 * denormals-are-zero (exp underflow and tiny weights would otherwise take the
 * ~100-cycle denormal path). The caller's MXCSR is restored afterwards. */
#define RBF_WORKER_MXCSR 0x9FC0u

/* One thread per online core (1..256). */
int rbf_workers_default(void);

/* Runs fn(ctx, w) for w in [0, started) on `started` threads, the caller being
 * worker 0, every one with RBF_WORKER_MXCSR; returns `started`: n, or fewer
 * (at least 1) when threads could not be created. The work must not depend on
 * how many workers share it. */
int rbf_workers_run(int n, void (*fn)(void *ctx, int worker), void *ctx);

#endif
