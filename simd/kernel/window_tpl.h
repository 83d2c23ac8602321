/* The window of one packet: the next K sample indices of its rays, their
 * tabulated positions and the sample buffer (K rows per field), made ready
 * only over the rows particles reach. */
#ifndef RBF_KERNEL_WINDOW_TPL_H
#define RBF_KERNEL_WINDOW_TPL_H

/* The window's sample positions, per pass: row k, lane l holds
 * o_l + t_k d_l, or RBF_FAR for a lane whose active range misses row k (so
 * that no particle can reach it: inactive lane-rows need no mask). */
typedef struct RBF_FN(window) {
    float *x, *y, *z;       /* K rows x L lanes each, rows filled as particles need them */
    float *buf;             /* the sample buffer: K rows x L lanes per field and channel
                               (Phi; lit: the 3 gradient sums; attribute: its sum) */
    int table_lo, table_hi; /* rows tabulated and cleared (table_lo > table_hi: none) */
    int kw;                 /* first sample index of the window */
    int lo, hi;             /* rows [lo, hi] hold some active lane-sample */
    int filled_lo, filled_hi; /* rows some particle added to (filled_lo > filled_hi: none) */
    uint64_t need[64];      /* adaptive steps: rows some lane may sample (K <= 4096) */
} RBF_FN(window);

#define RBF_FAR 1.0e18f

/* Zeroes rows [a, b] of the window's sample buffer, every field and
 * channel (slabs = fields x channels, K rows each). */
static void RBF_FN(clear_rows)(const RBF_FN(window) *win, int K, int slabs, int a, int b)
{
    if (a > b)
        return;
    for (int m = 0; m < slabs; ++m)
        memset(win->buf + ((size_t)m * K + (size_t)a) * L, 0, (size_t)(b - a + 1) * L * sizeof(float));
}

/* Tabulates the sample positions of rows [a, b] (exact to about one float
 * ulp of each position: rbf_ray) and clears them in the sample buffer. */
static void RBF_FN(fill_rows)(const rbf_frame *f, const RBF_FN(packet) *pk, RBF_FN(window) *win,
                              int a, int b)
{
    RBF_FN(clear_rows)(win, f->K, f->num_fields * f->channels, a, b);
    const vfloat plo = vf_load(pk->plo), phi = vf_load(pk->phi), far = vf_set1(RBF_FAR);
    float *const out[3] = {win->x, win->y, win->z};
    for (int c = 0; c < 3; ++c) {
        const vfloat bh = vf_load(pk->pos[0][c]), bl = vf_load(pk->pos[1][c]);
        const vfloat sh = vf_load(pk->pos[2][c]), sl = vf_load(pk->pos[3][c]);
        for (int row = a; row <= b; ++row) {
            const vfloat kf = vf_set1((float)(win->kw + row));
            const vmask act = vm_and(vf_ge(kf, plo), vf_lt(kf, phi)); /* plo = BIG off-pass */
            /* the split position, rounded about once (rbf_ray) */
            const vfloat x = vf_add(vf_fma(kf, sh, bh), vf_fma(kf, sl, bl));
            vf_store(out[c] + (size_t)row * L, vf_select(act, x, far));
        }
    }
}

/* Makes rows [a, b] ready for particles, tabulating only what the window
 * lacks: the rows particles reach, not the whole window (a third fewer on
 * clustered1m, whose particles fill part of a window), and nothing for a
 * window no particle reaches. The ready rows stay one interval. */
static void RBF_FN(ready_rows)(const rbf_frame *f, const RBF_FN(packet) *pk, RBF_FN(window) *win,
                               int a, int b)
{
    if (win->table_lo > win->table_hi) {
        RBF_FN(fill_rows)(f, pk, win, a, b);
        win->table_lo = a, win->table_hi = b;
        return;
    }
    if (a < win->table_lo) {
        RBF_FN(fill_rows)(f, pk, win, a, win->table_lo - 1);
        win->table_lo = a;
    }
    if (b > win->table_hi) {
        RBF_FN(fill_rows)(f, pk, win, win->table_hi + 1, b);
        win->table_hi = b;
    }
}

#endif
