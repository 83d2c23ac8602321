/* One group of 2 x 2 packets from set-up to pixels (the window loop), and
 * the tile entry points, one per compiled variant. */
#ifndef RBF_KERNEL_GROUP_TPL_H
#define RBF_KERNEL_GROUP_TPL_H

/* Renders the group of 2 x 2 packets at pixel (gx, gy), pixels beyond
 * (x1, y1) excluded; its windows in scratch (windows_floats), the lists as
 * lists_init laid them out after them. */
RBF_INLINE void RBF_FN(render_group)(const rbf_frame *f, int gx, int gy, int x1, int y1,
                                     float *scratch, const RBF_FN(survivors) *sv,
                                     const RBF_FN(candidates) *cd, uint64_t clear_at_zero,
                                     rbf_counters *cnt, const rbf_trace *trace,
                                     const rbf_variant v)
{
    RBF_FN(group) grp;
    grp.sv = *sv;
    grp.cd = *cd;
    vmask alive[RBF_GROUP];
    vfloat C[RBF_GROUP][3], T[RBF_GROUP];
    const size_t KL = (size_t)f->K * L;
    float *at = scratch;
    int kstart = INT32_MAX, kend = INT32_MIN;
    for (int q = 0; q < RBF_GROUP; ++q) {
        RBF_FN(packet) *pk = &grp.pk[q];
        RBF_FN(setup_packet)(f, pk, gx, gy, q, x1, y1);
        if (f->spheres)
            RBF_FN(clip_at_spheres)(f, pk);
        alive[q] = vf_lt(vf_load(pk->klo), vf_load(pk->khi));
        if (f->steps.levels)
            RBF_FN(steps_start)(f, pk);
        C[q][0] = C[q][1] = C[q][2] = vf_set1(0.0f);
        T[q] = vf_set1(1.0f);
        grp.win[q].buf = at;
        grp.win[q].x = at + KL * (size_t)f->num_fields * (size_t)f->channels;
        grp.win[q].y = grp.win[q].x + KL;
        grp.win[q].z = grp.win[q].y + KL;
        at = grp.win[q].z + KL;
        if (vm_any(alive[q])) {
            const int k0 = (int)vf_hmin(vf_select(alive[q], vf_load(pk->klo), vf_set1(RBF_BIG)));
            const int k1 = (int)vf_hmax(vf_select(alive[q], vf_load(pk->khi), vf_set1(-RBF_BIG)));
            kstart = k0 < kstart ? k0 : kstart;
            kend = k1 > kend ? k1 : kend;
        }
    }
    const vfloat dt = vf_set1(f->dt), half = vf_set1(0.5f);
    for (int kw = kstart, kn = f->K; kw < kend; kw += kn) {
        int any = 0;
        if (f->steps.levels) /* adaptive: shorter passes while the steps are short */
            kn = RBF_FN(steps_pass_rows)(f, grp.pk, alive);
        for (int q = 0; q < RBF_GROUP; ++q) {
            RBF_FN(packet) *pk = &grp.pk[q];
            const vfloat plo = vf_max(vf_load(pk->klo), vf_set1((float)kw));
            const vfloat phi = vf_min(vf_load(pk->khi), vf_set1((float)(kw + kn)));
            const vmask in_pass = vm_and(alive[q], vf_lt(plo, phi));
            grp.in_pass[q] = in_pass;
            grp.any[q] = vm_any(in_pass);
            vf_store(pk->plo, vf_select(in_pass, plo, vf_set1(RBF_BIG)));
            vf_store(pk->phi, vf_select(in_pass, phi, vf_set1(-RBF_BIG)));
            vf_store(pk->tlo, vf_select(in_pass, vf_mul(vf_add(plo, half), dt), vf_set1(RBF_BIG)));
            vf_store(pk->thi, vf_select(in_pass, vf_mul(vf_sub(phi, half), dt), vf_set1(-RBF_BIG)));
            if (!grp.any[q])
                continue;
            any = 1;
            ++cnt->passes;
            RBF_FN(bound_pass)(pk, &in_pass, 1, &pk->cyl);
            RBF_FN(window) *win = &grp.win[q];
            win->table_lo = f->K;
            win->table_hi = -1;
            win->kw = kw;
            win->lo = (int)vf_hmin(vf_select(in_pass, plo, vf_set1(RBF_BIG))) - kw;
            win->hi = (int)vf_hmax(vf_select(in_pass, phi, vf_set1(-RBF_BIG))) - 1 - kw;
            win->filled_lo = f->K;
            win->filled_hi = -1;
            if (f->steps.levels)
                RBF_FN(steps_window)(f, pk, win, in_pass, T[q], kn, cnt);
        }
        if (!any)
            continue;
        if (trace && trace->pass) {
            rbf_ray rays[RBF_GROUP * L];
            int active[RBF_GROUP * L];
            for (int q = 0; q < RBF_GROUP; ++q) {
                const unsigned bits = vm_bits(grp.in_pass[q]);
                for (int l = 0; l < L; ++l) {
                    rays[q * L + l] = grp.pk[q].rays[l];
                    active[q * L + l] = (int)(bits >> l & 1u);
                }
            }
            trace->pass(trace->user, kw, kn, RBF_GROUP * L, rays, active);
        }
        RBF_FN(bound_pass)(grp.pk, grp.in_pass, RBF_GROUP, &grp.cyl);
        RBF_FN(traverse)(f, &grp, cnt, trace, v);
        for (int q = 0; q < RBF_GROUP; ++q) {
            if (!grp.any[q])
                continue;
            RBF_FN(packet) *pk = &grp.pk[q];
            RBF_FN(window) *win = &grp.win[q];
            const vfloat plo = vf_load(pk->plo), phi = vf_load(pk->phi); /* empty off-pass */
            if (f->transparent_at_zero) {
                /* rows no particle reached hold 0, which changes nothing: blend
                 * only the filled rows, count the others as taken */
                if (win->filled_lo > win->filled_hi)
                    win->filled_lo = win->hi + 1, win->filled_hi = win->hi;
                if (!f->steps.levels) /* adaptive steps count their own */
                    cnt->samples += RBF_FN(lane_rows)(alive[q], plo, phi, kw + win->lo,
                                                      kw + win->filled_lo);
                alive[q] = RBF_FN(integrate)(f, pk, win, win->filled_lo, win->filled_hi, win->buf,
                                             alive[q], C[q], &T[q], clear_at_zero, cnt, v);
                if (!f->steps.levels)
                    cnt->samples += RBF_FN(lane_rows)(alive[q], plo, phi, kw + win->filled_hi + 1,
                                                      kw + win->hi + 1);
            } else {
                /* rows no particle came to hold zeros */
                if (win->table_lo > win->table_hi) {
                    RBF_FN(clear_rows)(win, f->K, f->num_fields * f->channels, win->lo, win->hi);
                } else {
                    RBF_FN(clear_rows)(win, f->K, f->num_fields * f->channels, win->lo, win->table_lo - 1);
                    RBF_FN(clear_rows)(win, f->K, f->num_fields * f->channels, win->table_hi + 1, win->hi);
                }
                alive[q] = RBF_FN(integrate)(f, pk, win, win->lo, win->hi, win->buf, alive[q],
                                             C[q], &T[q], clear_at_zero, cnt, v);
            }
        }
        int left = 0; /* packets without lanes in this pass may still live */
        for (int q = 0; q < RBF_GROUP; ++q)
            left |= vm_any(alive[q]);
        if (!left)
            break;
    }
    for (int q = 0; q < RBF_GROUP; ++q) {
        RBF_FN(packet) *pk = &grp.pk[q];
        if (f->spheres)
            RBF_FN(composite_spheres)(f, pk, C[q], &T[q]);
        for (int ch = 0; ch < 3; ++ch)
            vf_store(pk->out[ch], C[q][ch]);
        vf_store(pk->out[3], vf_sub(vf_set1(1.0f), T[q]));
        for (int l = 0; l < L; ++l) {
            const int i = RBF_GROUP_PX(gx, q, l), j = RBF_GROUP_PY(gy, q, l);
            if (i >= x1 || j >= y1)
                continue;
            float *dst = f->rgba + ((size_t)j * (size_t)f->width + (size_t)i) * 4;
            for (int ch = 0; ch < 4; ++ch)
                dst[ch] = pk->out[ch][l];
        }
    }
}

/* One tile entry point per compiled variant (the core picks one per frame:
 * lib/backend/dispatch.c); v is a constant in each, so every feature test folds. */
#define RBF_TILE_VARIANT(v)                                                                       \
    static void RBF_FN(tile_##v)(const rbf_frame *f, int x0, int y0, int x1, int y1, float *buf, \
                                 rbf_counters *cnt, const rbf_trace *trace)                       \
    {                                                                                             \
        RBF_FN(survivors) sv;                                                                     \
        RBF_FN(candidates) cd;                                                                    \
        RBF_FN(lists_init)(&sv, &cd, buf + RBF_FN(windows_floats)(f));                            \
        const uint64_t clear = RBF_MULTI_FIELD(v) ? RBF_FN(clear_fields)(f) : 0;                  \
        for (int py = y0; py < y1; py += 2 * RBF_PACKET_H)                                        \
            for (int px = x0; px < x1; px += 2 * RBF_PACKET_W)                                    \
                RBF_FN(render_group)(f, px, py, x1, y1, buf, &sv, &cd, clear, cnt, trace, v);     \
    }
RBF_VARIANTS(RBF_TILE_VARIANT)

#endif
