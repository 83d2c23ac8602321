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
    float *buf;             /* the sample buffer: K rows x L lanes per field */
    int table_lo, table_hi; /* rows tabulated and cleared (table_lo > table_hi: none) */
    int kw;                 /* first sample index of the window */
    int lo, hi;             /* rows [lo, hi] hold some active lane-sample */
    int filled_lo, filled_hi; /* rows some particle added to (filled_lo > filled_hi: none) */
} RBF_FN(window);

#define RBF_FAR 1.0e18f

/* Zeroes rows [a, b] of the window's sample buffer, every field. */
static void RBF_FN(clear_rows)(const RBF_FN(window) *win, int K, int num_fields, int a, int b)
{
    if (a > b)
        return;
    for (int m = 0; m < num_fields; ++m)
        memset(win->buf + ((size_t)m * K + (size_t)a) * L, 0, (size_t)(b - a + 1) * L * sizeof(float));
}

/* Tabulates the sample positions of rows [a, b] and clears them in the
 * sample buffer. */
static void RBF_FN(fill_rows)(const rbf_frame *f, const RBF_FN(packet) *pk, RBF_FN(window) *win,
                              int a, int b)
{
    const float dt = f->dt;
    const vfloat s = vf_set1(f->table_scale);
    RBF_FN(clear_rows)(win, f->K, f->num_fields, a, b);
    const vfloat plo = vf_load(pk->plo), phi = vf_load(pk->phi), far = vf_set1(RBF_FAR);
    const vfloat ox = vf_load(pk->ox), oy = vf_load(pk->oy), oz = vf_load(pk->oz);
    const vfloat dx = vf_load(pk->dx), dy = vf_load(pk->dy), dz = vf_load(pk->dz);
    for (int row = a; row <= b; ++row) {
        const int k = win->kw + row;
        const vfloat kf = vf_set1((float)k), t = vf_set1(((float)k + 0.5f) * dt);
        const vmask act = vm_and(vf_ge(kf, plo), vf_lt(kf, phi)); /* plo = BIG off-pass */
        vf_store(win->x + (size_t)row * L, vf_select(act, vf_mul(vf_fma(t, dx, ox), s), far));
        vf_store(win->y + (size_t)row * L, vf_select(act, vf_mul(vf_fma(t, dy, oy), s), far));
        vf_store(win->z + (size_t)row * L, vf_select(act, vf_mul(vf_fma(t, dz, oz), s), far));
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
