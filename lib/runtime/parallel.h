/* A minimal worker pool for the paths outside the packet renderer
 * (projection, grid baseline): rows handed out through an atomic counter. */
#ifndef RBF_PARALLEL_H
#define RBF_PARALLEL_H
#include <stddef.h>

/* Calls fn(user, row, worker) for every row in [0, rows) on up to `threads`
 * threads (0 = one per core), the caller included; worker in [0, threads)
 * identifies the thread (for per-thread scratch). Returns the number of
 * threads that ran (>= 1). */
int rbf_parallel_rows(int rows, int threads, void (*fn)(void *user, int row, int worker),
                      void *user);

/* Threads rbf_parallel_rows would use for `threads` (0 = one per core). */
int rbf_parallel_threads(int threads);

double rbf_now_ms(void);

/* A fixed split of [0, n) into chunks of at least `grain` elements (at most
 * 256 chunks): a function of n and grain alone, never of the thread count, so
 * per-chunk results combined in chunk order are the same on any number of
 * threads. Chunk c is [rbf_chunk_begin(n, k, c), rbf_chunk_begin(n, k, c + 1)). */
size_t rbf_parallel_chunks(size_t n, size_t grain);
static inline size_t rbf_chunk_begin(size_t n, size_t chunks, size_t c)
{
    return c >= chunks ? n : n / chunks * c + n % chunks * c / chunks; /* no overflow */
}

#endif
