/* Adaptive steps (lib/frame/steps.h, docs/accuracy.md "Adaptive steps"): per lane,
 * the current interval [s, s + w) of grid samples and its sample row
 * n = s + (w - 1)/2, advanced from the lane's own transmittance; and the
 * window rows some lane may still sample, so that the kernel evaluates only
 * those. Off (f->steps.levels = 0) none of this runs. */
#ifndef RBF_KERNEL_STEPS_TPL_H
#define RBF_KERNEL_STEPS_TPL_H

static inline vmask RBF_FN(steps_eq)(vfloat a, vfloat b) { return vm_and(vf_le(a, b), vf_ge(a, b)); }

/* rbf_steps_width, per lane (s: relative interval starts, integers). */
RBF_INLINE vfloat RBF_FN(steps_width)(const rbf_frame *f, vfloat s, vfloat khi, vfloat T)
{
    const rbf_steps *st = &f->steps;
    const vfloat one = vf_set1(1.0f), zero = vf_set1(0.0f);
    vfloat foot = vf_max(one, vf_add(vf_set1(st->foot0), vf_mul(s, vf_set1(st->theta))));
    if (st->order == 2)
        foot = vf_mul(foot, foot);
    const vfloat u = vf_add(s, vf_set1(st->phase));
    vfloat w = one;
    float m = 1.0f;
    for (int j = 1; j <= st->levels; ++j) {
        m *= 3.0f;
        const vfloat vm = vf_set1(m), vp = vf_set1(st->order == 2 ? m * m : m);
        /* u mod m, exact for integers below 2^24 (the quotient corrected) */
        vfloat r = vf_sub(u, vf_mul(vf_floor(vf_div(u, vm)), vm));
        r = vf_mask_add(vf_lt(r, zero), r, vm);
        r = vf_mask_add(vf_ge(r, vm), r, vf_set1(-m));
        /* a lane fit for 3^j is fit for 3^(j-1): the first misfit ends it */
        const vmask ok = vm_and(RBF_FN(steps_eq)(r, zero),
                                vm_and(vf_le(vf_add(s, vm), khi), vf_le(vf_mul(vp, T), foot)));
        if (!vm_any(ok))
            break;
        w = vf_select(ok, vm, w);
    }
    return w;
}

/* Lanes m move to their next interval (transmittance T now). */
RBF_INLINE void RBF_FN(steps_advance)(const rbf_frame *f, RBF_FN(packet) *pk, vmask m, vfloat T)
{
    const vfloat s = vf_add(vf_load(pk->st_s), vf_load(pk->st_w));
    const vfloat w = RBF_FN(steps_width)(f, s, vf_load(pk->khi), T);
    const vfloat n = vf_add(s, vf_mul(vf_sub(w, vf_set1(1.0f)), vf_set1(0.5f)));
    vf_store(pk->st_s, vf_select(m, s, vf_load(pk->st_s)));
    vf_store(pk->st_w, vf_select(m, w, vf_load(pk->st_w)));
    vf_store(pk->st_n, vf_select(m, n, vf_load(pk->st_n)));
}

/* The first interval of every live lane, at klo with T = 1. */
RBF_INLINE void RBF_FN(steps_start)(const rbf_frame *f, RBF_FN(packet) *pk)
{
    const vfloat s = vf_load(pk->klo), one = vf_set1(1.0f);
    const vfloat w = RBF_FN(steps_width)(f, s, vf_load(pk->khi), one);
    vf_store(pk->st_s, s);
    vf_store(pk->st_w, w);
    vf_store(pk->st_n, vf_add(s, vf_mul(vf_sub(w, one), vf_set1(0.5f))));
}

/* Lanes `act` whose sample row lies before row index kf skip ahead (those
 * rows held no particle: T stays, as it would have); counts the samples so
 * passed. Returns the lanes whose sample is at kf. */
RBF_INLINE vmask RBF_FN(steps_catch_up)(const rbf_frame *f, RBF_FN(packet) *pk, vfloat kf,
                                        vmask act, vfloat T, rbf_counters *cnt)
{
    for (;;) {
        const vmask behind = vm_and(act, vf_lt(vf_load(pk->st_n), kf));
        if (!vm_any(behind))
            break;
        cnt->samples += (uint64_t)vm_count(behind);
        RBF_FN(steps_advance)(f, pk, behind, T);
    }
    return vm_and(act, RBF_FN(steps_eq)(vf_load(pk->st_n), kf));
}

/* Rows [a, b) of the window's need mask set, a word at a time. */
static inline void RBF_FN(steps_need_range)(uint64_t *need, int a, int b)
{
    while (a < b) {
        const int bit = a & 63, n = b - a < 64 - bit ? b - a : 64 - bit;
        need[a >> 6] |= (n == 64 ? ~(uint64_t)0 : (((uint64_t)1 << n) - 1)) << bit;
        a += n;
    }
}

/* At a window's start: lanes in the pass catch up to its first row, then
 * win->need marks the rows some lane may sample in its K rows. A lane of
 * width w keeps widths that are multiples of w (its starts stay multiples of
 * w, T and the footprint only grow the width) until its last interval of
 * width w would pass khi: so its samples lie at n + i w (one residue mod w
 * for every lane of that width, the middle of aligned intervals), or in its
 * last w rows. The mask takes the narrowest lane's residue over the lanes'
 * rows, and each lane's tail. */
RBF_INLINE void RBF_FN(steps_window)(const rbf_frame *f, RBF_FN(packet) *pk,
                                     RBF_FN(window) *win, vmask in_pass, vfloat T, int K,
                                     rbf_counters *cnt)
{
    RBF_FN(steps_catch_up)(f, pk, vf_set1((float)win->kw), in_pass, T, cnt);
    memset(win->need, 0, (size_t)((K + 63) / 64) * sizeof win->need[0]);
    const int kw = win->kw;
    int wmin = INT32_MAX, first = INT32_MAX, last = INT32_MIN, first_n = 0;
    for (unsigned bits = vm_bits(in_pass); bits; bits &= bits - 1) {
        const int l = __builtin_ctz(bits);
        const int n = (int)pk->st_n[l] - kw, w = (int)pk->st_w[l], khi = (int)pk->khi[l] - kw;
        const int end = khi < K ? khi : K; /* rows [.., end) */
        if (n >= end)
            continue;
        if (w < wmin)
            wmin = w, first_n = n;
        first = n < first ? n : first;
        last = end > last ? end : last;
        const int tail = khi - w + 1;
        if (tail < end)
            RBF_FN(steps_need_range)(win->need, tail > n ? tail : n, end);
    }
    if (wmin == INT32_MAX)
        return;
    if (wmin == 1) {
        RBF_FN(steps_need_range)(win->need, first, last);
        return;
    }
    /* rows = first_n (mod wmin), from the first lane's row on */
    int r = first_n - (first_n - first) / wmin * wmin;
    for (; r < last; r += wmin)
        win->need[r >> 6] |= (uint64_t)1 << (r & 63);
}

/* Rows of the group's next pass: the mask above is fixed for a pass while
 * the lanes' widths grow within it, so passes are kept to RBF_STEPS_PASS
 * samples of the narrowest live lane (at least that many rows, at most K). */
#define RBF_STEPS_PASS 32
static inline int RBF_FN(steps_pass_rows)(const rbf_frame *f, const RBF_FN(packet) *pk,
                                          const vmask *alive)
{
    float w = RBF_BIG;
    for (int q = 0; q < RBF_GROUP; ++q)
        w = fminf(w, vf_hmin(vf_select(alive[q], vf_load(pk[q].st_w), vf_set1(RBF_BIG))));
    const float rows = w < RBF_BIG ? w * RBF_STEPS_PASS : (float)f->K;
    return rows < (float)f->K ? (int)rows : f->K;
}

/* Adaptive flush: the jobs of survivor s over its rows [k0, k1] that some
 * lane may sample (win->need), from job_row/job_of; returns their number. */
RBF_INLINE int RBF_FN(steps_jobs)(const RBF_FN(window) *win, int *job_row, int *job_of, int s,
                                  int k0, int k1)
{
    int n = 0;
    for (int k = k0; k <= k1; ++k)
        if (win->need[k >> 6] >> (k & 63) & 1u) {
            job_row[n] = k;
            job_of[n] = s;
            ++n;
        }
    return n;
}

#endif
