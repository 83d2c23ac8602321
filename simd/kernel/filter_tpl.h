/* Filters: leaf particles against the group's cylinder (candidates), then
 * candidates against each packet's cylinder with the rows they may reach
 * (survivors); one noinline function per variant processes the candidates. */
#ifndef RBF_KERNEL_FILTER_TPL_H
#define RBF_KERNEL_FILTER_TPL_H

/* Which particles (x, y, z; support radius R) may reach a ray of the
 * cylinder: within R + spread of the central ray, inside the pass's t range.
 * Also returns, relative to the central ray, tc = w . cd and h2 = |w x cd|^2
 * (w = p - co). */
RBF_INLINE vmask RBF_FN(cylinder_test)(const rbf_cylinder *c, vfloat x, vfloat y, vfloat z,
                                       vfloat R, vfloat *tc_out, vfloat *h2_out)
{
    const vfloat cdx = vf_set1(c->cd[0]), cdy = vf_set1(c->cd[1]), cdz = vf_set1(c->cd[2]);
    const vfloat px = vf_sub(x, vf_set1(c->co[0])), py = vf_sub(y, vf_set1(c->co[1]));
    const vfloat pz = vf_sub(z, vf_set1(c->co[2]));
    const vfloat tc = vf_fma(px, cdx, vf_fma(py, cdy, vf_mul(pz, cdz)));
    const vfloat cx = vf_sub(vf_mul(py, cdz), vf_mul(pz, cdy));
    const vfloat cy = vf_sub(vf_mul(pz, cdx), vf_mul(px, cdz));
    const vfloat cz = vf_sub(vf_mul(px, cdy), vf_mul(py, cdx));
    const vfloat h2 = vf_fma(cx, cx, vf_fma(cy, cy, vf_mul(cz, cz)));
    const vfloat rho = vf_add(R, vf_set1(c->spread));
    *tc_out = tc;
    *h2_out = h2;
    return vm_and(vf_le(h2, vf_mul(rho, rho)), vm_and(vf_ge(tc, vf_sub(vf_set1(c->ta), rho)),
                                                      vf_le(tc, vf_add(vf_set1(c->tb), rho))));
}

/* The window rows [k0, k1] a particle's support may reach on the rays of the
 * cylinder (none: k0 > k1). With r0 = max |o_l - co|, r1 = max |d_l - cd|,
 * a0 = max |(o_l - co) . cd| (origins moved along their rays, lib/frame/rays.c,
 * spread across the axis: a0 << r0),
 * cmin = min d_l . cd over the lanes, a lane l has
 *   h_l >= hc - (r0 + (tb + R) r1)          (distance of p to the lane ray)
 *   |t_l - tc| <= a0 + r0 r1 + |tc| (1 - cmin) + hc r1 = eps  (its closest approach)
 * so its samples inside the support lie within tc +- (eps + chord), chord =
 * sqrt(R^2 - h_min^2): rows are per-particle exact up to the packet's spread,
 * and a particle grazing the packet costs a row or two, not a diameter. */
RBF_INLINE vmask RBF_FN(cylinder_rows)(const rbf_frame *f, const rbf_cylinder *c,
                                       const RBF_FN(window) *win, vfloat tc, vfloat h2, vfloat R,
                                       vfloat *k0_out, vfloat *k1_out)
{
    const vfloat zero = vf_set1(0.0f), half = vf_set1(0.5f), inv_dt = vf_set1(f->inv_dt);
    const vfloat r1 = vf_set1(c->r1), kw = vf_set1((float)win->kw);
    const vfloat hc = vf_sqrt(h2);
    const vfloat hmin = vf_max(vf_sub(hc, vf_fma(R, r1, vf_set1(c->spread))), zero);
    const vfloat chord = vf_sqrt(vf_max(vf_sub(vf_mul(R, R), vf_mul(hmin, hmin)), zero));
    const vfloat eps = vf_fma(vf_max(tc, vf_sub(zero, tc)), vf_set1(c->slack),
                              vf_fma(hc, r1, vf_set1(c->r0)));
    const vfloat reach = vf_add(chord, eps);
    const vfloat k0 = vf_max(vf_sub(vf_ceil(vf_sub(vf_mul(vf_sub(tc, reach), inv_dt), half)), kw),
                             vf_set1((float)win->lo));
    const vfloat k1 = vf_min(vf_sub(vf_floor(vf_sub(vf_mul(vf_add(tc, reach), inv_dt), half)), kw),
                             vf_set1((float)win->hi));
    *k0_out = k0;
    *k1_out = k1;
    return vf_le(k0, k1);
}

/* Each packet of the group filters the candidates against its own cylinder
 * (which also bounds each survivor's rows) and adds its survivors; then the
 * list is emptied (traced runs report the particles some packet reached). */
RBF_INLINE void RBF_FN(process_candidates)(const rbf_frame *f, RBF_FN(group) *grp,
                                           rbf_counters *cnt, const rbf_trace *trace,
                                           const rbf_variant v)
{
    RBF_FN(candidates) *cd = &grp->cd;
    RBF_FN(survivors) *sv = &grp->sv;
    const int n = cd->n;
    const vfloat sigma_v = vf_set1(f->sigma * 1.0001f), rc = vf_set1(f->p->radius_const);
    const float rc_f = f->p->radius_const;
    const vfloat scale = vf_set1(f->table_scale); /* add_row's positions */
    for (int q = 0; q < RBF_GROUP; ++q) {
        if (!grp->any[q])
            continue;
        const rbf_cylinder cyl = grp->pk[q].cyl;
        RBF_FN(window) *win = &grp->win[q];
        for (int base = 0; base < n; base += L) {
            const vfloat x = vf_loadu(cd->x + base), y = vf_loadu(cd->y + base);
            const vfloat z = vf_loadu(cd->z + base);
            const vfloat r = RBF_PER_RADIUS(v) ? vf_loadu(cd->r + base) : rc;
            const vfloat s2 = f->support_s2 ? vf_loadu(cd->s2 + base) : vf_set1(f->sigma2_eff);
            const vfloat R = f->support_s2 ? vf_mul(vf_mul(vf_sqrt(s2), vf_set1(1.0001f)), r)
                                           : vf_mul(sigma_v, r);
            vfloat tc, h2, k0, k1;
            vmask keep = vm_and(vf_lt(vf_lane_index(), vf_set1((float)(n - base))),
                                RBF_FN(cylinder_test)(&cyl, x, y, z, R, &tc, &h2));
            if (!vm_any(keep))
                continue;
            keep = vm_and(keep, RBF_FN(cylinder_rows)(f, &cyl, win, tc, h2, R, &k0, &k1));
            if (!vm_any(keep))
                continue;
            if (sv->n + L > RBF_SURVIVORS_MAX)
                RBF_FN(flush)(f, &grp->pk[q], win, sv, cd, cnt, v);
            const int i = sv->n;
            vf_storeu(sv->x + i, vf_compress(keep, vf_mul(x, scale)));
            vf_storeu(sv->y + i, vf_compress(keep, vf_mul(y, scale)));
            vf_storeu(sv->z + i, vf_compress(keep, vf_mul(z, scale)));
            vf_storeu(sv->w + i, vf_compress(keep, vf_loadu(cd->w + base)));
            vf_storeu(sv->first + i, vf_compress(keep, k0));
            vf_storeu(sv->last + i, vf_compress(keep, k1));
            vf_storeu(sv->cand + i,
                      vf_compress(keep, vf_add(vf_set1((float)base), vf_lane_index())));
            if (RBF_PER_RADIUS(v)) {
                /* the same expressions as run_jobs' constants for one radius */
                const vfloat a = vf_div(vf_set1(-RBF_LOG2E), vf_mul(vf_mul(vf_set1(2.0f), r), r));
                vf_storeu(sv->a + i, vf_compress(keep, a));
                vf_storeu(sv->r2 + i, vf_compress(keep, vf_mul(vf_mul(s2, r), r)));
                if (RBF_LIT(v)) /* the gradient's weight w / r^2 */
                    vf_storeu(sv->gw + i, vf_compress(keep, vf_div(vf_loadu(cd->w + base),
                                                                   vf_mul(r, r))));
            }
            else if (f->support_s2) /* one radius: run_jobs' scaled bound, per particle */
                vf_storeu(sv->r2 + i, vf_compress(keep, vf_mul(vf_set1(-(f->table_scale * f->table_scale) *
                                                                       rc_f * rc_f), s2)));
            if (RBF_ATTRIBUTE(v))
                vf_storeu(sv->wa + i, vf_compress(keep, vf_loadu(cd->wa + base)));
            if (RBF_MULTI_FIELD(v)) {
                int t = i;
                for (unsigned bits = vm_bits(keep); bits; bits &= bits - 1, ++t)
                    sv->field[t] = cd->field[base + __builtin_ctz(bits)];
            }
            sv->n = i + vm_count(keep);
        }
        RBF_FN(flush)(f, &grp->pk[q], win, sv, cd, cnt, v);
    }
    /* counted once per group and pass, as the traced runs report them */
    uint64_t reached = 0;
    for (int c = 0; c < n; ++c) {
        reached += cd->reached[c];
        if (trace && trace->particle && cd->reached[c])
            trace->particle(trace->user, cd->index[c]);
        cd->reached[c] = 0;
    }
    cnt->particles += reached;
    cd->n = 0;
}

/* Once or a few times per pass, so not inlined into the traversal loop
 * (whose registers it would share and spill): one function per variant. */
typedef void (*RBF_FN(process_fn))(const rbf_frame *, RBF_FN(group) *, rbf_counters *,
                                   const rbf_trace *);
#define RBF_PROCESS_VARIANT(v)                                                                    \
    static __attribute__((noinline)) void RBF_FN(process_##v)(                                   \
        const rbf_frame *f, RBF_FN(group) *grp, rbf_counters *cnt, const rbf_trace *trace)       \
    {                                                                                             \
        RBF_FN(process_candidates)(f, grp, cnt, trace, v);                                        \
    }
RBF_VARIANTS(RBF_PROCESS_VARIANT)
#define RBF_PROCESS_NAME(v) RBF_FN(process_##v),
static const RBF_FN(process_fn) RBF_FN(process_variants)[RBF_VARIANT_COUNT] = {
    RBF_VARIANTS(RBF_PROCESS_NAME)};

RBF_INLINE void RBF_FN(process)(const rbf_frame *f, RBF_FN(group) *grp, rbf_counters *cnt,
                                const rbf_trace *trace, const rbf_variant v)
{
    /* a constant index into a constant table: folds to a direct call */
    RBF_FN(process_variants)[v](f, grp, cnt, trace);
}

/* Filters the particles of one leaf, RBF_LANES at a time (SIMD across
 * particles), against the group's cylinder; those that may reach some ray
 * of the group join the candidates (processed when the list is full). */
RBF_INLINE void RBF_FN(collect_leaf)(const rbf_frame *f, const rbf_bvh_node *leaf,
                                     RBF_FN(group) *grp, rbf_counters *cnt,
                                     const rbf_trace *trace, const rbf_variant v)
{
    const rbf_particles *p = f->p;
    RBF_FN(candidates) *cd = &grp->cd;
    const rbf_cylinder cyl = grp->cyl;
    const vfloat sigma_v = vf_set1(f->sigma * 1.0001f), rc = vf_set1(p->radius_const);
    const vfloat kappa = vf_set1(f->kappa), value_c = vf_set1(p->value_const), zero = vf_set1(0.0f);
    const uint32_t end = leaf->index + leaf->count;
    for (uint32_t base = leaf->index; base < end; base += L) {
        const vfloat x = vf_loadu(p->x + base), y = vf_loadu(p->y + base), z = vf_loadu(p->z + base);
        const vfloat r = RBF_PER_RADIUS(v) ? vf_loadu(p->radius + base) : rc;
        vfloat tc, h2, s2 = vf_set1(0.0f), sg = sigma_v;
        if (f->support_s2) { /* amplitude-aware truncation: the particle's own support */
            s2 = vf_loadu(f->support_s2 + base);
            sg = vf_mul(vf_sqrt(s2), vf_set1(1.0001f));
        }
        /* most particles of a leaf miss the cylinder */
        vmask m = vm_and(vf_lt(vf_lane_index(), vf_set1((float)(end - base))),
                         RBF_FN(cylinder_test)(&cyl, x, y, z, vf_mul(sg, r), &tc, &h2));
        if (f->support_s2)
            m = vm_and(m, vf_gt(s2, vf_set1(0.0f))); /* no support: no term */
        if (!vm_any(m))
            continue;
        const vfloat w = vf_mul(kappa, p->value ? vf_loadu(p->value + base) : value_c);
        m = vm_and(m, vm_or(vf_lt(w, zero), vf_gt(w, zero))); /* w = 0 adds exactly nothing */
        if (RBF_MULTI_FIELD(v) && f->field_subset && vm_any(m)) {
            /* particles of hidden fields go no further: no evaluations */
            float shown[L] __attribute__((aligned(64)));
            for (int l = 0; l < L; ++l)
                shown[l] = 0.0f;
            for (unsigned bits = vm_bits(m); bits; bits &= bits - 1) {
                const int l = __builtin_ctz(bits);
                shown[l] = f->field_slot[p->field[base + (uint32_t)l]] != RBF_FIELD_HIDDEN;
            }
            m = vm_and(m, vf_gt(vf_load(shown), zero));
        }
        if (!vm_any(m))
            continue;
        if (cd->n + L > RBF_CANDIDATES_MAX)
            RBF_FN(process)(f, grp, cnt, trace, v);
        const int i = cd->n;
        vf_storeu(cd->x + i, vf_compress(m, x));
        vf_storeu(cd->y + i, vf_compress(m, y));
        vf_storeu(cd->z + i, vf_compress(m, z));
        vf_storeu(cd->w + i, vf_compress(m, w));
        if (RBF_PER_RADIUS(v))
            vf_storeu(cd->r + i, vf_compress(m, r));
        if (f->support_s2)
            vf_storeu(cd->s2 + i, vf_compress(m, s2));
        if (RBF_ATTRIBUTE(v))
            vf_storeu(cd->wa + i, vf_compress(m, vf_mul(w, vf_loadu(p->attribute + base))));
        if (RBF_MULTI_FIELD(v) || trace) {
            int t = i;
            for (unsigned bits = vm_bits(m); bits; bits &= bits - 1, ++t) {
                const uint32_t j = base + (uint32_t)__builtin_ctz(bits);
                cd->field[t] = RBF_MULTI_FIELD(v) && p->field ? f->field_slot[p->field[j]] : 0;
                cd->index[t] = j;
            }
        }
        cd->n = i + vm_count(m);
    }
}

#endif
