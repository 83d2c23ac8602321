/* A minimal worker pool for the paths outside the packet renderer
 * (projection, grid baseline): rows handed out through an atomic counter. */
#ifndef RBF_PARALLEL_H
#define RBF_PARALLEL_H

/* Calls fn(user, row, worker) for every row in [0, rows) on up to `threads`
 * threads (0 = one per core), the caller included; worker in [0, threads)
 * identifies the thread (for per-thread scratch). Returns the number of
 * threads that ran (>= 1). */
int rbf_parallel_rows(int rows, int threads, void (*fn)(void *user, int row, int worker),
                      void *user);

/* Threads rbf_parallel_rows would use for `threads` (0 = one per core). */
int rbf_parallel_threads(int threads);

double rbf_now_ms(void);

#endif
