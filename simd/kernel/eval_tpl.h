/* The kernel proper: w exp2(a |x_k - p|^2) (smooth kernel: minus the edge
 * value, lib/frame/kernel_shape.h) added to the sample buffer,
 * one flat loop over (row, survivor) jobs per flush. */
#ifndef RBF_KERNEL_EVAL_TPL_H
#define RBF_KERNEL_EVAL_TPL_H

/* The kernel, one row: adds w exp2(a d^2) to row k of the buffer b (which
 * points at that row) for particle (px, py, pz) wherever d^2 = |x_k - p|^2 <=
 * R2, and returns how many lanes that was. The test d^2 <= R2 alone decides:
 * a lane's samples never depend on which other rays share its packet.
 * `scaled` (one radius for all): the tables and p are pre-multiplied by
 * sqrt(-a), so the exponent is -|x_k - p|^2 itself (one multiply less per
 * row) and the test is e >= R2, R2 passed as -(-a sigma^2 r^2).
 * (A Gaussian recurrence g_{k+1} = g_k q_k, re-seeded by exact exps, was
 * measured slower than exp2 per row on every backend here: README.md.) */
RBF_INLINE unsigned RBF_FN(add_row)(const RBF_FN(window) *win, float *b, int k, vfloat px,
                                    vfloat py, vfloat pz, vfloat va, vfloat R2, vfloat vw,
                                    vfloat vgw, vfloat vwa, size_t stride, vfloat off,
                                    const int smooth, const int exp_mode, const int scaled,
                                    const int lit, const int attribute)
{
    const size_t o = (size_t)k * L;
    const vfloat rx = vf_sub(vf_load(win->x + o), px), ry = vf_sub(vf_load(win->y + o), py),
                 rz = vf_sub(vf_load(win->z + o), pz);
    vmask m;
    vfloat e;
    if (scaled) {
        e = vf_fnma(rx, rx, vf_fnma(ry, ry, vf_fnma(rz, rz, vf_set1(0.0f))));
        m = vf_ge(e, R2);
    } else {
        const vfloat d2 = vf_fma(rx, rx, vf_fma(ry, ry, vf_mul(rz, rz)));
        m = vf_le(d2, R2);
        e = vf_mul(va, d2);
    }
    /* m keeps only lanes with e in [-125, 0]: the others' values are discarded */
    const vfloat g = exp_mode == RBF_EXP_FAST ? vf_exp2_fast_kept(e) : vf_exp2_accurate_kept(e);
    /* smooth: minus the kernel's edge value off (the caller's loop is
     * unswitched on it, so the Gaussian pays nothing); the gradient of the
     * smooth kernel is the Gaussian's (the offset is a constant) */
    const vfloat gk = smooth ? vf_sub(g, off) : g;
    vf_store(b, vf_mask_fma(m, vw, gk, vf_load(b)));
    float *c = b + stride; /* the next channels of this field */
    if (lit) { /* gradient sums: vgw g (x_k - p), in add_row's (maybe scaled) positions */
        /* masked once: 0 outside the support adds exactly nothing (rx is finite) */
        const vfloat gg = vf_select(m, vf_mul(vgw, g), vf_set1(0.0f));
        vf_store(c, vf_fma(gg, rx, vf_load(c)));
        vf_store(c + stride, vf_fma(gg, ry, vf_load(c + stride)));
        vf_store(c + 2 * stride, vf_fma(gg, rz, vf_load(c + 2 * stride)));
        c += 3 * stride;
    }
    if (attribute)
        vf_store(c, vf_mask_fma(m, vwa, gk, vf_load(c)));
    return (unsigned)vm_count(m); /* a scalar popcount keeps the vector ports free */
}

/* Runs the kernel over jobs [0, nj): job j adds survivor job_of[j] to window
 * row job_row[j]. Within a lane-sample the particles still add in traversal
 * order, so images do not depend on how the work was batched. exp_mode and
 * plain (no smooth-kernel offset, no work counting) are constants in each of
 * run_jobs' calls. */
RBF_INLINE void RBF_FN(run_jobs_loop)(const rbf_frame *f, const RBF_FN(window) *win,
                                      RBF_FN(survivors) *sv, int nj, rbf_counters *cnt,
                                      const rbf_variant v, const int exp_mode, const int plain)
{
    const float rc = f->p->radius_const;
    const float scale = f->table_scale;
    const vfloat a_const = vf_set1(-RBF_LOG2E / (2.0f * rc * rc));
    /* one radius: the bound of the scaled exponent (add_row) */
    const vfloat r2_const = vf_set1(-(scale * scale) * (f->sigma2_eff * rc * rc));
    const size_t stride = (size_t)f->K * L, field_stride = stride * (size_t)f->channels;
    /* local copies: the stores below could alias the structs' fields as far
     * as the compiler knows, which reloaded every pointer on every job */
    const RBF_FN(window) w = *win;
    float *const buf = win->buf;
    const int *const job_row = sv->job_row, *const job_of = sv->job_of;
    const float *const x = sv->x, *const y = sv->y, *const z = sv->z, *const wt = sv->w;
    const float *const a = sv->a, *const r2 = sv->r2, *const gw = sv->gw, *const wa = sv->wa;
    const uint32_t *const field = sv->field;
    uint32_t *const touched = sv->touched;
    const int count = !plain && f->count_work;
    const vfloat off = vf_set1(f->kernel_offset);
    const int smooth = !plain && f->kernel_offset != 0.0f;
    const int truncated = f->support_s2 != NULL; /* amplitude-aware: per-particle bounds */
    uint64_t evaluations = 0, rows_reached = 0;
    for (int j = 0; j < nj; ++j) {
        const int k = job_row[j], s = job_of[j];
        float *b = buf + (RBF_MULTI_FIELD(v) ? field[s] * field_stride : 0) + (size_t)k * L;
        const unsigned t = RBF_FN(add_row)(
            &w, b, k, vf_set1(x[s]), vf_set1(y[s]), vf_set1(z[s]),
            RBF_PER_RADIUS(v) ? vf_set1(a[s]) : a_const,
            RBF_PER_RADIUS(v) || truncated ? vf_set1(r2[s]) : r2_const,
            vf_set1(wt[s]), RBF_PER_RADIUS(v) && RBF_LIT(v) ? vf_set1(gw[s]) : vf_set1(wt[s]),
            RBF_ATTRIBUTE(v) ? vf_set1(wa[s]) : vf_set1(0.0f), stride, off, smooth, exp_mode,
            !RBF_PER_RADIUS(v), RBF_LIT(v), RBF_ATTRIBUTE(v));
        if (count) {
            touched[s] += t;
            evaluations += t;
            rows_reached += t != 0;
        }
    }
    cnt->evaluations += evaluations;
    cnt->rows_reached += rows_reached;
}

/* The exp mode is a per-frame choice, not a variant: branching on it once
 * per flush (a few hundred jobs) measured the same as compiling it into the
 * entry points (docs/analysis.md), and only this loop is duplicated. The
 * common frame (Gaussian, no counting) gets a loop without those tests: the
 * compiler left them in the loop (a compare and two branches per job). */
RBF_INLINE void RBF_FN(run_jobs)(const rbf_frame *f, const RBF_FN(window) *win,
                                 RBF_FN(survivors) *sv, int nj, rbf_counters *cnt,
                                 const rbf_variant v)
{
    const int fast = f->exp_mode == RBF_EXP_FAST;
    if (f->kernel_offset == 0.0f && !f->count_work) {
        if (fast)
            RBF_FN(run_jobs_loop)(f, win, sv, nj, cnt, v, RBF_EXP_FAST, 1);
        else
            RBF_FN(run_jobs_loop)(f, win, sv, nj, cnt, v, RBF_EXP_ACCURATE, 1);
    } else if (fast) {
        RBF_FN(run_jobs_loop)(f, win, sv, nj, cnt, v, RBF_EXP_FAST, 0);
    } else {
        RBF_FN(run_jobs_loop)(f, win, sv, nj, cnt, v, RBF_EXP_ACCURATE, 0);
    }
}

/* L job entries, stored as one (unaligned) register. */
typedef int RBF_FN(vint) __attribute__((vector_size(L * sizeof(int)), aligned(4)));

/* Adds every survivor to the packet's window buffer and empties the list. */
RBF_INLINE void RBF_FN(flush)(const rbf_frame *f, const RBF_FN(packet) *pk, RBF_FN(window) *win,
                              RBF_FN(survivors) *sv, RBF_FN(candidates) *cd, rbf_counters *cnt,
                              const rbf_variant v)
{
    const int n = sv->n;
    if (n == 0)
        return;
    int lo = win->filled_lo, hi = win->filled_hi;
    for (int s = 0; s < n; ++s) { /* the rows the jobs will touch */
        const int k0 = (int)sv->first[s], k1 = (int)sv->last[s];
        lo = k0 < lo ? k0 : lo;
        hi = k1 > hi ? k1 : hi;
    }
    RBF_FN(ready_rows)(f, pk, win, lo, hi);
    RBF_FN(vint) ramp;
    for (int i = 0; i < L; ++i)
        ramp[i] = i;
    int nj = 0;
    uint64_t slots = 0;
    for (int s = 0; s < n; ++s) {
        const int k0 = (int)sv->first[s], k1 = (int)sv->last[s], c = k1 - k0 + 1;
        if (nj + c > RBF_JOBS_MAX) { /* rare: c <= K <= RBF_JOBS_MAX */
            RBF_FN(run_jobs)(f, win, sv, nj, cnt, v);
            nj = 0;
        }
        if (f->steps.levels) { /* adaptive: only rows some lane samples */
            nj += RBF_FN(steps_jobs)(win, sv->job_row + nj, sv->job_of + nj, s, k0, k1);
        } else {
            /* whole chunks instead of exactly c entries (one pass for most
             * particles), stored a register of L ints at a time: a chunk-wide
             * vector, wider than an SSE or AVX2 register, went through the
             * stack and stalled on every chunk */
            const RBF_FN(vint) row0 = ramp + k0, of = (RBF_FN(vint)){0} + s;
            for (int q = 0; q < c; q += RBF_JOB_CHUNK)
                for (int i = q; i < q + RBF_JOB_CHUNK; i += L) {
                    *(RBF_FN(vint) *)(void *)(sv->job_row + nj + i) = row0 + i;
                    *(RBF_FN(vint) *)(void *)(sv->job_of + nj + i) = of;
                }
            nj += c;
        }
        sv->touched[s] = 0;
        slots += (uint64_t)c * L;
    }
    RBF_FN(run_jobs)(f, win, sv, nj, cnt, v);
    win->filled_lo = lo;
    win->filled_hi = hi;
    if (f->count_work) {
        cnt->slots += slots;
        for (int s = 0; s < n; ++s)
            cd->reached[(int)sv->cand[s]] |= sv->touched[s] != 0;
    }
    sv->n = 0;
}

#endif
