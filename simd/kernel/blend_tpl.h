/* Classification by the transfer functions, sample opacity and front-to-back
 * compositing of a window, with early ray termination. */
#ifndef RBF_KERNEL_BLEND_TPL_H
#define RBF_KERNEL_BLEND_TPL_H

/* Exact piecewise-linear classification of v by one table (lib/frame/tfn.h).
 * Small tables (the common case): c_0 + sum_j s_j (c_{j+1} - c_j), s_j = (v -
 * x_j) / (x_{j+1} - x_j) clamped to [0, 1]: every term is bounded by its
 * segment's rise, so steep segments neither cancel (as unclamped ramps did)
 * nor overflow. Others: the segment holding v by a cell search, then c_j +
 * s_j (c_{j+1} - c_j). tau is kept >= 0 against rounding. */
RBF_INLINE void RBF_FN(classify)(const rbf_tfn_table *t, vfloat v, vfloat rgba[4])
{
    const vfloat zero = vf_set1(0.0f), one = vf_set1(1.0f);
    if (t->num_points <= RBF_TFN_SELECT_MAX) {
        for (int ch = 0; ch < 4; ++ch)
            rgba[ch] = vf_set1(t->c[ch][0]);
        for (int j = 0; j + 1 < t->num_points; ++j) {
            const vfloat s = vf_min(vf_max(vf_mul(vf_sub(v, vf_set1(t->x[j])), vf_set1(t->inv_w[j])),
                                           zero), one);
            for (int ch = 0; ch < 4; ++ch)
                rgba[ch] = vf_fma(s, vf_set1(t->dc[ch][j]), rgba[ch]);
        }
        rgba[3] = vf_max(rgba[3], zero);
        return;
    }
    const vfloat x0 = vf_set1(t->x_first);
    const vfloat vc = vf_min(vf_max(v, x0), vf_set1(t->x_last));
    const vfloat cell = vf_min(vf_floor(vf_mul(vf_sub(vc, x0), vf_set1(t->inv_cell))),
                               vf_set1(t->last_cell));
    const vmask above = vf_gt(v, vf_set1(t->x_last)); /* a step at the top ends in c_last */
#ifdef RBF_HAVE_TABLE32
    if (t->num_points >= 31 && t->num_points <= 33) {
        /* the built-in 33-point maps: tables of 32 readable floats (num_points + 1
         * each, one block) looked up in registers (segments <= 31; x[seg + 1] from
         * x + 1), the cells too when there are at most 32 */
        vfloat seg = t->last_cell < 32.0f ? vf_table32(t->cell_segment, cell)
                                          : vf_gather(t->cell_segment, cell);
        for (;;) {
            const vmask advance = vf_gt(vc, vf_table32(t->x + 1, seg));
            if (!vm_any(advance))
                break;
            seg = vf_mask_add(advance, seg, one);
        }
        const vfloat s = vf_min(vf_max(vf_mul(vf_sub(v, vf_table32(t->x, seg)),
                                              vf_table32(t->inv_w, seg)), zero), one);
        for (int ch = 0; ch < 4; ++ch)
            rgba[ch] = vf_select(above, vf_set1(t->c_last[ch]),
                                 vf_fma(s, vf_table32(t->dc[ch], seg), vf_table32(t->c[ch], seg)));
        return;
    }
#endif
    vfloat seg = vf_gather(t->cell_segment, cell);
    for (;;) { /* a cell may hold several kinks: step to the segment holding vc */
        const vmask advance = vf_gt(vc, vf_gather(t->x, vf_add(seg, one)));
        if (!vm_any(advance))
            break;
        seg = vf_mask_add(advance, seg, one);
    }
    const vfloat s = vf_min(vf_max(vf_mul(vf_sub(v, vf_gather(t->x, seg)), vf_gather(t->inv_w, seg)),
                                   zero), one);
    for (int ch = 0; ch < 4; ++ch)
        rgba[ch] = vf_select(above, vf_set1(t->c_last[ch]),
                             vf_fma(s, vf_gather(t->dc[ch], seg), vf_gather(t->c[ch], seg)));
}

/* alpha = 1 - exp(-x), x = tau dt >= 0, accurate relative to alpha also for
 * small x (thin media over many samples), where 1 - exp(-x) would cancel and
 * exp's rounding near 1 would bias the product of thousands of factors:
 * Taylor series (to x^7, error < 4e-9 relative) below x = 1/4. */
RBF_INLINE vfloat RBF_FN(opacity)(vfloat x, vfloat neg_log2e)
{
    const vmask small = vf_lt(x, vf_set1(0.25f));
    vfloat series = vf_set1(0.0f);
    if (vm_any(small)) { /* thin samples: the usual case at small dt */
        vfloat p = vf_set1(1.0f / 5040.0f);
        p = vf_fma(p, x, vf_set1(-1.0f / 720.0f));
        p = vf_fma(p, x, vf_set1(1.0f / 120.0f));
        p = vf_fma(p, x, vf_set1(-1.0f / 24.0f));
        p = vf_fma(p, x, vf_set1(1.0f / 6.0f));
        p = vf_fma(p, x, vf_set1(-0.5f));
        p = vf_fma(p, x, vf_set1(1.0f));
        series = vf_mul(p, x);
        if (vm_count(small) == RBF_LANES)
            return series;
    }
    const vfloat direct = vf_sub(vf_set1(1.0f), vf_exp2_accurate_or_zero(vf_mul(x, neg_log2e)));
    return vf_select(small, series, direct);
}

/* x^n for a positive integer n known per frame (the Blinn-Phong exponent),
 * by binary powering: exact up to float rounding, no log or exp. */
RBF_INLINE vfloat RBF_FN(pow_int)(vfloat x, int n)
{
    vfloat r = vf_set1(1.0f);
    for (unsigned e = (unsigned)n; e; e >>= 1) {
        if (e & 1u)
            r = vf_mul(r, x);
        x = vf_mul(x, x);
    }
    return r;
}

/* Blinn-Phong of a field's colour q[0..2] (q[3]: its tau) at value phi with
 * gradient sums (sx, sy, sz) (grad Phi = -grad_scale s, so n = s / |s|): lit
 * colour c (ambient + diffuse max(0, n.l)) + specular max(0, n.h)^shininess;
 * lanes where |grad Phi| <= unlit_ratio |Phi| keep c. Only the lanes that can
 * show it are shaded: an inactive lane, or one where the field's tau is 0,
 * adds exactly nothing whatever its colour (weight 0 alone, or tau_m c_m = 0
 * in the mix of fields), so a vector of such lanes costs one test. */
RBF_INLINE void RBF_FN(shade)(const rbf_frame *f, vfloat q[4], vmask act, vfloat phi, vfloat sx,
                              vfloat sy, vfloat sz, vfloat hx, vfloat hy, vfloat hz)
{
    const vfloat zero = vf_set1(0.0f);
    const vmask shows = vm_and(act, vf_gt(q[3], zero));
    if (!vm_any(shows))
        return;
    const vfloat s2 = vf_fma(sx, sx, vf_fma(sy, sy, vf_mul(sz, sz)));
    /* |grad| > ratio |phi|  <=>  s2 > (ratio / grad_scale)^2 phi^2 */
    const vfloat lim = vf_mul(vf_set1(f->unlit_ratio / f->grad_scale), phi);
    const vmask lit = vm_and(shows, vm_and(vf_gt(s2, vf_mul(lim, lim)), vf_gt(s2, zero)));
    if (!vm_any(lit))
        return;
    const vfloat inv = vf_rsqrt(vf_select(lit, s2, vf_set1(1.0f)));
    const vfloat nx = vf_mul(sx, inv), ny = vf_mul(sy, inv), nz = vf_mul(sz, inv);
    const vfloat ndl = vf_fma(nx, vf_set1(f->light[0]),
                              vf_fma(ny, vf_set1(f->light[1]), vf_mul(nz, vf_set1(f->light[2]))));
    const vfloat k = vf_fma(vf_set1(f->diffuse), vf_max(ndl, zero), vf_set1(f->ambient));
    vfloat spec = zero;
    if (f->specular > 0.0f) {
        const vfloat ndh = vf_fma(nx, hx, vf_fma(ny, hy, vf_mul(nz, hz)));
        spec = vf_mul(vf_set1(f->specular), RBF_FN(pow_int)(vf_max(ndh, zero), f->shininess));
    }
    for (int ch = 0; ch < 3; ++ch)
        q[ch] = vf_select(lit, vf_fma(q[ch], k, spec), q[ch]);
}

/* Field m's RGB and tau at one row (b: its Phi row; the gradient and
 * attribute sums follow at multiples of stride): tau from Phi through the
 * transfer function; colour from it, or from the attribute map at
 * attribute sum / Phi (0 where Phi = 0); then shaded. */
RBF_INLINE void RBF_FN(field_colour)(const rbf_frame *f, const float *b, size_t stride, int m,
                                     vmask act, vfloat hx, vfloat hy, vfloat hz, vfloat q[4],
                                     const rbf_variant v)
{
    const vfloat phi = vf_load(b);
    RBF_FN(classify)(&f->tfn[m], phi, q);
    if (RBF_ATTRIBUTE(v)) {
        const vfloat zero = vf_set1(0.0f);
        const vfloat sum = vf_load(b + (RBF_LIT(v) ? 4 : 1) * stride);
        const vmask some = vm_or(vf_lt(phi, zero), vf_gt(phi, zero));
        const vfloat abar = vf_select(some, vf_div(sum, vf_select(some, phi, vf_set1(1.0f))), zero);
        vfloat a[4];
        RBF_FN(classify)(f->attribute_map, abar, a);
        for (int ch = 0; ch < 3; ++ch)
            q[ch] = vf_select(some, a[ch], zero);
    }
    if (RBF_LIT(v))
        RBF_FN(shade)(f, q, act, phi, vf_load(b + stride), vf_load(b + 2 * stride),
                      vf_load(b + 3 * stride), hx, hy, hz);
}

/* The fields whose classification of 0 has tau exactly 0 (bit m: field m),
 * as classify computes it: once per tile. */
static uint64_t RBF_FN(clear_fields)(const rbf_frame *f)
{
    const vfloat zero = vf_set1(0.0f);
    const vmask all = vf_le(zero, zero);
    uint64_t clear = 0;
    for (int m = 0; m < f->num_fields; ++m) {
        vfloat q[4];
        RBF_FN(classify)(&f->tfn[m], zero, q);
        clear |= (uint64_t)(vm_bits(vm_and(vf_le(q[3], zero), vf_ge(q[3], zero))) == vm_bits(all)) << m;
    }
    return clear;
}

/* Integrates the window front to back; returns the lanes still alive.
 * clear_at_zero: the fields whose classification of 0 has tau 0
 * (clear_fields).
 * Blending keeps the transmittance T = 1 - A and multiplies it by each
 * sample's exp(-tau dt): the same sums as DESIGN.md's C += (1 - A) alpha c,
 * A += (1 - A) alpha, but T stays accurate relative to itself as the ray
 * turns opaque, where 1 - A would cancel. */
RBF_INLINE vmask RBF_FN(integrate)(const rbf_frame *f, RBF_FN(packet) *pk,
                                   const RBF_FN(window) *win, int row_lo, int row_hi,
                                   const float *buf, vmask alive, vfloat C[3], vfloat *T,
                                   uint64_t clear_at_zero, rbf_counters *cnt, const rbf_variant v)
{
    const int multi_field = RBF_MULTI_FIELD(v);
    /* shading: per lane, h = normalize(l - d) (towards the light and the eye) */
    vfloat hx = vf_set1(0.0f), hy = hx, hz = hx;
    if (RBF_LIT(v)) {
        hx = vf_sub(vf_set1(f->light[0]), vf_load(pk->dx));
        hy = vf_sub(vf_set1(f->light[1]), vf_load(pk->dy));
        hz = vf_sub(vf_set1(f->light[2]), vf_load(pk->dz));
        const vfloat n2 = vf_fma(hx, hx, vf_fma(hy, hy, vf_mul(hz, hz)));
        /* l = d (light from behind the eye's view): no half vector, no highlight */
        const vmask some = vf_gt(n2, vf_set1(0.0f));
        const vfloat inv = vf_select(some, vf_rsqrt(vf_select(some, n2, vf_set1(1.0f))),
                                     vf_set1(0.0f));
        hx = vf_mul(hx, inv), hy = vf_mul(hy, inv), hz = vf_mul(hz, inv);
    }
    const vfloat plo = vf_load(pk->plo), phi = vf_load(pk->phi);
    const vfloat dt = vf_set1(f->dt), neg_log2e = vf_set1(-RBF_LOG2E), one = vf_set1(1.0f);
    /* A >= alpha_ext  <=>  T <= 1 - alpha_ext (alpha_ext = 1: never, T > 0) */
    const vfloat t_ext = vf_set1(1.0f - f->alpha_ext);
    const size_t stride = (size_t)f->K * L, field_stride = stride * (size_t)f->channels;
    for (int row = row_lo; row <= row_hi; ++row) {
        const vfloat kf = vf_set1((float)(win->kw + row));
        vmask act = vm_and(alive, vm_and(vf_ge(kf, plo), vf_lt(kf, phi)));
        if (!vm_any(act))
            continue;
        if (f->steps.levels) { /* adaptive: the lanes whose sample this row is */
            act = RBF_FN(steps_catch_up)(f, pk, kf, act, *T, cnt);
            if (!vm_any(act))
                continue;
        }
        uint64_t some_field = ~(uint64_t)0; /* multi-field: the fields not 0 on every active lane */
        if (f->transparent_at_zero || (multi_field && clear_at_zero)) {
            /* a row where every field holds 0 on every active lane changes
             * nothing (A(0) = 0: weight 0, C and T kept bit for bit); such rows
             * lie between the ones particles filled (a fifth of the blended
             * rows on clustered1m) */
            const vfloat zero = vf_set1(0.0f);
            vmask nonzero = vf_lt(zero, zero);
            some_field = 0;
            for (int m = 0; m < (multi_field ? f->num_fields : 1); ++m) {
                const vfloat v = vf_load(buf + m * field_stride + (size_t)row * L);
                const vmask nz = vm_andnot(act, vm_and(vf_le(v, zero), vf_ge(v, zero)));
                some_field |= (uint64_t)(vm_bits(nz) != 0) << m;
                nonzero = vm_or(nonzero, nz);
            }
            if (f->transparent_at_zero && !vm_any(nonzero)) {
                cnt->samples += (uint64_t)vm_count(act);
                if (f->steps.levels)
                    RBF_FN(steps_advance)(f, pk, act, *T);
                continue;
            }
        }
        vfloat c[3], tau;
        if (!multi_field) {
            vfloat q[4];
            RBF_FN(field_colour)(f, buf + (size_t)row * L, stride, 0, act, hx, hy, hz, q, v);
            c[0] = q[0], c[1] = q[1], c[2] = q[2], tau = q[3];
        } else {
            /* tau = sum tau_m, c = sum tau_m c_m / tau: independent of field order */
            tau = c[0] = c[1] = c[2] = vf_set1(0.0f);
            for (int m = 0; m < f->num_fields; ++m) {
                /* a field 0 on every active lane whose colour at 0 has tau 0
                 * adds exactly nothing (tau + 0, c + 0 c_m): most rows of a
                 * molecule hold one or two of its elements */
                if (!(some_field >> m & 1u) && (clear_at_zero >> m & 1u))
                    continue;
                vfloat q[4];
                RBF_FN(field_colour)(f, buf + m * field_stride + (size_t)row * L, stride, m, act,
                                     hx, hy, hz, q, v);
                tau = vf_add(tau, q[3]);
                for (int ch = 0; ch < 3; ++ch)
                    c[ch] = vf_fma(q[3], q[ch], c[ch]);
            }
            const vmask some = vf_gt(tau, vf_set1(0.0f));
            const vfloat inv = vf_select(some, vf_div(one, tau), vf_set1(0.0f));
            for (int ch = 0; ch < 3; ++ch)
                c[ch] = vf_mul(c[ch], inv);
        }
        const vfloat step = f->steps.levels ? vf_mul(dt, vf_load(pk->st_w)) : dt;
        const vfloat weight = vf_mul(*T, RBF_FN(opacity)(vf_mul(tau, step), neg_log2e)); /* (1 - A) alpha */
        const vfloat T_next = vf_sub(*T, weight);
        for (int ch = 0; ch < 3; ++ch)
            C[ch] = vf_mask_fma(act, weight, c[ch], C[ch]);
        *T = vf_select(act, T_next, *T);
        cnt->samples += (uint64_t)vm_count(act);
        if (f->steps.levels)
            RBF_FN(steps_advance)(f, pk, act, *T);
        alive = vm_andnot(alive, vm_and(act, vf_le(*T, t_ext)));
        if (!vm_any(alive))
            break;
    }
    return alive;
}

/* Lane-samples of the lanes in `lanes` with indices in [a, b) within their
 * pass ranges [plo, phi). */
RBF_INLINE uint64_t RBF_FN(lane_rows)(vmask lanes, vfloat plo, vfloat phi, int a, int b)
{
    const vfloat n = vf_sub(vf_min(phi, vf_set1((float)b)), vf_max(plo, vf_set1((float)a)));
    return (uint64_t)vf_hsum(vf_select(lanes, vf_max(n, vf_set1(0.0f)), vf_set1(0.0f)));
}

#endif
