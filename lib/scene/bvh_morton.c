/* Medium quality's clusters: the particles sorted by the Morton codes of
 * their centres (a stable radix sort over a fixed split of the particles, so
 * the order is the same on any number of threads) and cut into Morton cells
 * of at most a leaf's particles. */
#include <stdlib.h>
#include <string.h>

#include "runtime/workers.h"
#include "scene/bvh_build.h"

/* bits of v (< 1024) spread to every third bit */
static uint32_t spread3(uint32_t v)
{
    v = (v | v << 16) & 0x030000FFu;
    v = (v | v << 8) & 0x0300F00Fu;
    v = (v | v << 4) & 0x030C30C3u;
    v = (v | v << 2) & 0x09249249u;
    return v;
}

/* Cuts keys[a, b) (sorted; their codes agree above `bit`) into clusters. */
static void cut(const uint64_t *keys, size_t a, size_t b, int bit, clusters *cl)
{
    while (b - a > cl->size && bit >= 0) {
        /* first key with the bit set: the codes are sorted and agree above it */
        size_t lo = a, hi = b;
        while (lo < hi) {
            const size_t mid = lo + (hi - lo) / 2;
            if (keys[mid] >> (32 + bit) & 1u)
                hi = mid;
            else
                lo = mid + 1;
        }
        if (lo > a && lo < b)
            cut(keys, a, lo, bit - 1, cl), a = lo;
        --bit;
    }
    for (; a < b; a += cl->size) /* at most C, or equal codes: chunks of C */
        cl->start[cl->count++] = (uint32_t)a;
}

/* The parallel passes of the Morton sort, over a fixed split of the particles
 * into chunks (rbf_chunk_count): every chunk's result lands where the
 * one-thread loop would put it, so the order is the same on any thread count. */
enum { DIGITS = 1024, SORT_GRAIN = 16384 };
typedef struct sort_job {
    const float *v[3], *radius;
    float radius_const;
    size_t n, chunks;
    float (*box)[6];            /* per chunk: lo, hi of the centres */
    float lo[3], scale[3];
    uint64_t *keys, *tmp;       /* code << 32 | particle */
    uint32_t (*hist)[DIGITS];   /* per chunk: digit counts, then scatter offsets */
    int shift;                  /* the pass's digit */
    clusters *cl;
} sort_job;

static void box_chunk(void *user, int c, int worker)
{
    (void)worker;
    sort_job *j = user;
    const size_t a = rbf_chunk_begin(j->n, j->chunks, (size_t)c),
                 b = rbf_chunk_begin(j->n, j->chunks, (size_t)c + 1);
    float *box = j->box[c];
    for (int d = 0; d < 3; ++d) {
        const float *v = j->v[d];
        float lo = v[a], hi = v[a];
        for (size_t i = a + 1; i < b; ++i) {
            lo = v[i] < lo ? v[i] : lo;
            hi = v[i] > hi ? v[i] : hi;
        }
        box[d] = lo;
        box[3 + d] = hi;
    }
}

/* Codes of the chunk's particles, and the chunk's counts of the first digit. */
static void code_chunk(void *user, int c, int worker)
{
    (void)worker;
    sort_job *j = user;
    const size_t a = rbf_chunk_begin(j->n, j->chunks, (size_t)c),
                 b = rbf_chunk_begin(j->n, j->chunks, (size_t)c + 1);
    uint32_t *count = j->hist[c];
    memset(count, 0, DIGITS * sizeof *count);
    for (size_t i = a; i < b; ++i) {
        uint32_t q[3];
        for (int d = 0; d < 3; ++d) {
            const float f = (j->v[d][i] - j->lo[d]) * j->scale[d];
            q[d] = f <= 0.0f ? 0u : (f >= 1023.0f ? 1023u : (uint32_t)f);
        }
        const uint32_t code = spread3(q[0]) << 2 | spread3(q[1]) << 1 | spread3(q[2]);
        j->keys[i] = (uint64_t)code << 32 | (uint64_t)i;
        ++count[code & (DIGITS - 1)];
    }
}

static void count_chunk(void *user, int c, int worker)
{
    (void)worker;
    sort_job *j = user;
    const size_t a = rbf_chunk_begin(j->n, j->chunks, (size_t)c),
                 b = rbf_chunk_begin(j->n, j->chunks, (size_t)c + 1);
    uint32_t *count = j->hist[c];
    memset(count, 0, DIGITS * sizeof *count);
    for (size_t i = a; i < b; ++i)
        ++count[j->keys[i] >> j->shift & (DIGITS - 1)];
}

/* Stable: chunk c's keys of digit d go after those of the chunks before it. */
static void scatter_chunk(void *user, int c, int worker)
{
    (void)worker;
    sort_job *j = user;
    const size_t a = rbf_chunk_begin(j->n, j->chunks, (size_t)c),
                 b = rbf_chunk_begin(j->n, j->chunks, (size_t)c + 1);
    uint32_t *at = j->hist[c];
    for (size_t i = a; i < b; ++i)
        j->tmp[at[j->keys[i] >> j->shift & (DIGITS - 1)]++] = j->keys[i];
}

static void gather_chunk(void *user, int c, int worker)
{
    (void)worker;
    sort_job *j = user;
    const size_t a = rbf_chunk_begin(j->n, j->chunks, (size_t)c),
                 b = rbf_chunk_begin(j->n, j->chunks, (size_t)c + 1);
    for (size_t k = a; k < b; ++k) {
        const uint32_t i = (uint32_t)j->keys[k];
        j->cl->sorted[k] = i;
        j->cl->xyzr[k][0] = j->v[0][i], j->cl->xyzr[k][1] = j->v[1][i];
        j->cl->xyzr[k][2] = j->v[2][i];
        j->cl->xyzr[k][3] = j->radius ? j->radius[i] : j->radius_const;
    }
}

/* Counts per (chunk, digit) -> where each chunk's first key of each digit goes. */
static void offsets(sort_job *j)
{
    uint32_t at = 0;
    for (int d = 0; d < DIGITS; ++d)
        for (size_t c = 0; c < j->chunks; ++c) {
            const uint32_t k = j->hist[c][d];
            j->hist[c][d] = at;
            at += k;
        }
}

void rbf_bvh_free_clusters(clusters *cl)
{
    free(cl->sorted);
    free(cl->start);
    free(cl->xyzr);
    memset(cl, 0, sizeof *cl);
}

int rbf_bvh_morton_clusters(const float *x, const float *y, const float *z, const float *radius,
                            float radius_const, size_t n, size_t size, int threads, clusters *cl)
{
    memset(cl, 0, sizeof *cl);
    cl->size = size;
    sort_job j = {{x, y, z}, radius, radius_const, n, rbf_chunk_count(n, SORT_GRAIN),
                  NULL, {0}, {0}, NULL, NULL, NULL, 0, cl};
    j.box = malloc(j.chunks * sizeof *j.box);
    j.hist = malloc(j.chunks * sizeof *j.hist);
    j.keys = malloc(n * sizeof *j.keys);
    j.tmp = malloc(n * sizeof *j.tmp);
    cl->sorted = malloc(n * sizeof *cl->sorted);
    cl->start = malloc((n + 1) * sizeof *cl->start);
    cl->xyzr = malloc(n * sizeof *cl->xyzr);
    int ok = j.box && j.hist && j.keys && j.tmp && cl->sorted && cl->start && cl->xyzr;
    if (ok) {
        const int rows = (int)j.chunks;
        rbf_workers_rows(rows, threads, RBF_CALLER_MXCSR, box_chunk, &j);
        float lo[3], hi[3];
        for (int d = 0; d < 3; ++d) {
            lo[d] = j.box[0][d], hi[d] = j.box[0][3 + d];
            for (size_t c = 1; c < j.chunks; ++c) {
                lo[d] = j.box[c][d] < lo[d] ? j.box[c][d] : lo[d];
                hi[d] = j.box[c][3 + d] > hi[d] ? j.box[c][3 + d] : hi[d];
            }
            j.lo[d] = lo[d];
            /* 1023.99 / extent, in double: the extent may be tiny */
            j.scale[d] = hi[d] > lo[d] ? (float)(1023.99 / ((double)hi[d] - lo[d])) : 0.0f;
        }
        rbf_workers_rows(rows, threads, RBF_CALLER_MXCSR, code_chunk, &j);
        for (int pass = 0; pass < 3; ++pass) {
            j.shift = 32 + 10 * pass;
            if (pass > 0)
                rbf_workers_rows(rows, threads, RBF_CALLER_MXCSR, count_chunk, &j);
            offsets(&j);
            rbf_workers_rows(rows, threads, RBF_CALLER_MXCSR, scatter_chunk, &j);
            uint64_t *t = j.keys;
            j.keys = j.tmp;
            j.tmp = t;
        }
        free(j.tmp); /* before the gather's arrays are touched: a lower peak */
        j.tmp = NULL;
        rbf_workers_rows(rows, threads, RBF_CALLER_MXCSR, gather_chunk, &j);
        cut(j.keys, 0, n, 29, cl);
        cl->start[cl->count] = (uint32_t)n;
    }
    free(j.box);
    free(j.hist);
    free(j.keys);
    free(j.tmp);
    if (!ok)
        rbf_bvh_free_clusters(cl);
    return ok;
}
