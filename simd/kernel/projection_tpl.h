/* Projection mode on packets (lib/render/projection.c hands out the tiles): per
 * pixel and field the line integral of the field along the ray, t >= 0, in
 * closed form per particle (docs/accuracy.md "Projection mode"). A packet's
 * rays traverse the BVH together; in a leaf the particles are filtered L at a
 * time against the packet's bound (proj_filter), each survivor's impact
 * parameter b^2 is computed for every lane, and the lanes whose ray crosses
 * its support add their term to a compensated float sum (proj_add). Written
 * once against packet.h, so every backend has it. */
#ifndef RBF_KERNEL_PROJECTION_TPL_H
#define RBF_KERNEL_PROJECTION_TPL_H

/* erf(x), any finite x (odd; |x| >= 4 gives +-1, erf(4) = 1 - 1.5e-8):
 *   |x| < 1:  x p(x^2), p of degree 5 fitted to erf(x)/x on [0, 1] for
 *             minimum max relative error by linear programming (3.4e-8 in
 *             exact arithmetic), so the small arguments of grazing rays keep
 *             their relative accuracy;
 *   |x| >= 1: 1 - t (a1 + t (a2 + ... + t a5)) e^{-x^2}, t = 1 / (1 + p |x|)
 *             (Abramowitz and Stegun 7.1.26, absolute error <= 1.5e-7, which
 *             is <= 1.8e-7 relative there since erf(1) = 0.84).
 * In float against libm erf on every backend (tests/test_erf.c, dense over
 * [-6, 6] and tiny arguments): measured absolute error 1.9e-7 and relative
 * 2.3e-7 at most (just above 1, where A&S's own error peaks); the test holds
 * them to 2.5e-7 and 3e-7. e^{-x^2} is vf_exp2_accurate (6.3e-8 relative).
 * The branch no lane of a packet needs is skipped. */
static inline vfloat RBF_FN(vf_erf)(vfloat x)
{
    const vfloat zero = vf_set1(0.0f), one = vf_set1(1.0f);
    const vfloat ax = vf_min(vf_max(x, vf_sub(zero, x)), vf_set1(4.0f));
    const vfloat s = vf_mul(ax, ax);
    const vmask small = vf_lt(ax, one);
    vfloat r = zero;
    if (vm_any(small)) {
        vfloat p = vf_set1(-5.655316307e-04f);
        p = vf_fma(p, s, vf_set1(4.923729398e-03f));
        p = vf_fma(p, s, vf_set1(-2.671694745e-02f));
        p = vf_fma(p, s, vf_set1(1.128039363e-01f));
        p = vf_fma(p, s, vf_set1(-3.761235504e-01f));
        p = vf_fma(p, s, vf_set1(1.128379128e+00f));
        r = vf_mul(ax, p);
    }
    if (vm_any(vm_andnot(vf_ge(ax, zero), small))) {
        const vfloat t = vf_div(one, vf_fma(vf_set1(0.3275911f), ax, one));
        vfloat q = vf_set1(1.061405429f);
        q = vf_fma(q, t, vf_set1(-1.453152027f));
        q = vf_fma(q, t, vf_set1(1.421413741f));
        q = vf_fma(q, t, vf_set1(-0.284496736f));
        q = vf_fma(q, t, vf_set1(0.254829592f));
        q = vf_mul(q, t);
        const vfloat e = vf_exp2_accurate(vf_mul(s, vf_set1(-RBF_LOG2E)));
        r = vf_select(small, r, vf_fnma(q, e, one));
    }
    return vf_select(vf_lt(x, zero), vf_sub(zero, r), r);
}

/* out[i] = erf(in[i]) with this backend's vf_erf; for tests. */
static void RBF_FN(erf_array)(const float *in, float *out, size_t n)
{
    float tmp[L] __attribute__((aligned(64)));
    for (size_t i = 0; i < n; i += L) {
        const size_t m = n - i < L ? n - i : L;
        for (size_t l = 0; l < L; ++l)
            tmp[l] = l < m ? in[i + l] : 0.0f;
        vf_store(tmp, RBF_FN(vf_erf)(vf_load(tmp)));
        for (size_t l = 0; l < m; ++l)
            out[i + l] = tmp[l];
    }
}

/* A ray packet's lanes for the projection: pixel (i, j) = (gx + l % W,
 * gy + l / W); lanes beyond (x1, y1) repeat the last pixel's ray (they add no
 * node and are not stored). Origins moved by f->shift along the ray in double,
 * then rounded once, as the volume packets' are. */
typedef struct RBF_FN(proj_rays) {
    float ox[L], oy[L], oz[L], dx[L], dy[L], dz[L], ix[L], iy[L], iz[L];
    float reach[L]; /* max |origin component|: the slab test's rounding scale */
    /* the bound of the packet: every lane's ray l satisfies |o_l - co| <= r0
     * and |d_l - cd| <= r1 (cd unit; rounding margins included) */
    float co[3], cd[3], r0, r1, scale;
} __attribute__((aligned(64))) RBF_FN(proj_rays);

static inline float RBF_FN(proj_inverse)(float d)
{
    if (fabsf(d) < 1e-30f)
        return d < 0.0f ? -1e30f : 1e30f;
    return 1.0f / d;
}

RBF_INLINE void RBF_FN(proj_setup)(const rbf_proj_frame *f, int gx, int gy, int x1, int y1,
                                   RBF_FN(proj_rays) *r)
{
    for (int l = 0; l < L; ++l) {
        r->reach[l] = 0.0f;
        int i = gx + l % RBF_PACKET_W, j = gy + l / RBF_PACKET_W;
        i = i < x1 ? i : x1 - 1;
        j = j < y1 ? j : y1 - 1;
        double o[3], d[3];
        rbf_view_ray(&f->view, i, j, o, d);
        float *ro[3] = {r->ox, r->oy, r->oz}, *rd[3] = {r->dx, r->dy, r->dz};
        float *ri[3] = {r->ix, r->iy, r->iz};
        for (int a = 0; a < 3; ++a) {
            ro[a][l] = (float)(o[a] + f->shift * d[a]);
            rd[a][l] = (float)d[a];
            ri[a][l] = RBF_FN(proj_inverse)(rd[a][l]);
            r->reach[l] = fabsf(ro[a][l]) > r->reach[l] ? fabsf(ro[a][l]) : r->reach[l];
        }
    }
    double co[3] = {0, 0, 0}, cd[3] = {0, 0, 0}, r0 = 0.0, r1 = 0.0;
    const float *ro[3] = {r->ox, r->oy, r->oz}, *rd[3] = {r->dx, r->dy, r->dz};
    for (int l = 0; l < L; ++l)
        for (int a = 0; a < 3; ++a) {
            co[a] += ro[a][l] / (double)L;
            cd[a] += rd[a][l];
        }
    const double len = sqrt(cd[0] * cd[0] + cd[1] * cd[1] + cd[2] * cd[2]);
    for (int a = 0; a < 3; ++a) {
        r->co[a] = (float)co[a];
        r->cd[a] = (float)(cd[a] / len);
    }
    for (int l = 0; l < L; ++l) {
        double o2 = 0.0, d2 = 0.0;
        for (int a = 0; a < 3; ++a) {
            const double eo = ro[a][l] - (double)r->co[a], ed = rd[a][l] - (double)r->cd[a];
            o2 += eo * eo;
            d2 += ed * ed;
        }
        r0 = o2 > r0 ? o2 : r0;
        r1 = d2 > r1 ? d2 : r1;
    }
    r->scale = fabsf(r->co[0]) + fabsf(r->co[1]) + fabsf(r->co[2]);
    r->r0 = (float)(sqrt(r0) * 1.0001 + 1e-6 * r->scale);
    r->r1 = (float)(sqrt(r1) * 1.0001 + 1e-6);
}

/* Which of the L particles from q0 on (those before `end`) may reach some
 * lane: lane l's closest point to x is at t* with |t*| <= |x - o_l| <= |e| +
 * r0 (e = x - co), and the central ray's point at t* is within r0 + |t*| r1
 * of it, so the central ray passes x within b_l + r0 + (|e| + r0) r1. A
 * particle whose central distance exceeds sigma r plus that (and a margin for
 * float rounding, relative to |e| and the packet's distance from the origin)
 * reaches no lane. Returns a bit per particle. */
RBF_INLINE unsigned RBF_FN(proj_filter)(const rbf_particles *p, const RBF_FN(proj_rays) *r,
                                        uint32_t q0, uint32_t end, float sigma, const rbf_variant v)
{
    const vfloat ex = vf_sub(vf_loadu(p->x + q0), vf_set1(r->co[0]));
    const vfloat ey = vf_sub(vf_loadu(p->y + q0), vf_set1(r->co[1]));
    const vfloat ez = vf_sub(vf_loadu(p->z + q0), vf_set1(r->co[2]));
    const vfloat cdx = vf_set1(r->cd[0]), cdy = vf_set1(r->cd[1]), cdz = vf_set1(r->cd[2]);
    const vfloat tc = vf_fma(ex, cdx, vf_fma(ey, cdy, vf_mul(ez, cdz)));
    const vfloat cx = vf_fnma(tc, cdx, ex), cy = vf_fnma(tc, cdy, ey), cz = vf_fnma(tc, cdz, ez);
    const vfloat bc = vf_sqrt(vf_fma(cx, cx, vf_fma(cy, cy, vf_mul(cz, cz))));
    const vfloat el = vf_sqrt(vf_fma(ex, ex, vf_fma(ey, ey, vf_mul(ez, ez))));
    const vfloat rad = RBF_PER_RADIUS(v) ? vf_loadu(p->radius + q0) : vf_set1(p->radius_const);
    const vfloat r0 = vf_set1(r->r0), r1 = vf_set1(r->r1);
    vfloat lim = vf_fma(vf_add(el, r0), r1, vf_fma(rad, vf_set1(sigma * 1.0001f), r0));
    lim = vf_fma(vf_add(el, vf_set1(r->scale)), vf_set1(4e-6f), lim);
    const vmask in = vm_and(vf_le(bc, lim), vf_lt(vf_lane_index(), vf_set1((float)(end - q0))));
    return vm_bits(in);
}

/* The sums of one field: s - c is the compensated (Kahan) sum of the terms
 * added, per lane. A lane is updated only where its ray crosses the
 * particle's support, so its sum sees exactly its own non-zero terms in BVH
 * order, whichever other lanes (packet, tile) visited the same leaves. */
RBF_INLINE void RBF_FN(proj_add)(vmask m, vfloat term, vfloat *s, vfloat *c)
{
    const vfloat y = vf_sub(term, *c);
    const vfloat t = vf_add(*s, y);
    *c = vf_select(m, vf_sub(vf_sub(t, *s), y), *c);
    *s = vf_select(m, t, *s);
}

/* One packet from traversal to pixels. Per particle and lane (scene-relative
 * float, origin o moved near the data): e = x - o, t_c = e.d, b^2 = |e - t_c
 * d|^2, h = sqrt(sigma^2 r^2 - b^2), lo = min(t_c - tmin, h) (the chord is
 * [t_c - lo, t_c + h]); the term is scale k (r sqrt(pi/2) e^{-b^2/2r^2}
 * (erf(h/(sqrt2 r)) + erf(lo/(sqrt2 r))) - offset (h + lo)) where h > 0 and
 * h + lo > 0. */
RBF_INLINE uint64_t RBF_FN(proj_packet)(const rbf_proj_frame *f, int gx, int gy, int x1, int y1,
                                        uint32_t *stack, const rbf_variant v)
{
    const rbf_particles *p = f->p;
    const rbf_bvh_node *nodes = f->nodes;
    RBF_FN(proj_rays) r;
    RBF_FN(proj_setup)(f, gx, gy, x1, y1, &r);
    const vfloat ox = vf_load(r.ox), oy = vf_load(r.oy), oz = vf_load(r.oz);
    const vfloat dx = vf_load(r.dx), dy = vf_load(r.dy), dz = vf_load(r.dz);
    const vfloat ix = vf_load(r.ix), iy = vf_load(r.iy), iz = vf_load(r.iz);
    const vfloat zero = vf_set1(0.0f), tmin = vf_set1(f->tmin), big = vf_set1(RBF_BIG);
    const vfloat reach = vf_mul(vf_load(r.reach), vf_set1(4e-6f));
    const int M = RBF_MULTI_FIELD(v) ? f->num_fields : 1;
    /* one field: the sums in registers; several: a row per field */
    vfloat s0 = zero, c0 = zero;
    float rows[2 * RBF_FIELDS_MAX * L] __attribute__((aligned(64)));
    if (RBF_MULTI_FIELD(v))
        memset(rows, 0, (size_t)2 * (size_t)M * L * sizeof(float));
    const float sigma = f->sigma, sigma2 = sigma * sigma;
    uint64_t terms = 0;
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const uint32_t ni = stack[--top];
        const rbf_bvh_node *nd = &nodes[ni];
        /* the box grown by sigma times the node's largest radius, plus a
         * margin for the float rounding of this test (a ray that grazes a
         * support adds a term as large as the square root of the graze), per
         * lane so that whether a lane enters does not depend on the others */
        float ext = 0.0f;
        for (int a = 0; a < 3; ++a) {
            ext = fabsf(nd->lo[a]) > ext ? fabsf(nd->lo[a]) : ext;
            ext = fabsf(nd->hi[a]) > ext ? fabsf(nd->hi[a]) : ext;
        }
        const vfloat g = vf_add(vf_set1(sigma * nd->max_radius * 1.0001f + 4e-6f * ext), reach);
        const vfloat t0x = vf_mul(vf_sub(vf_sub(vf_set1(nd->lo[0]), g), ox), ix);
        const vfloat t1x = vf_mul(vf_sub(vf_add(vf_set1(nd->hi[0]), g), ox), ix);
        const vfloat t0y = vf_mul(vf_sub(vf_sub(vf_set1(nd->lo[1]), g), oy), iy);
        const vfloat t1y = vf_mul(vf_sub(vf_add(vf_set1(nd->hi[1]), g), oy), iy);
        const vfloat t0z = vf_mul(vf_sub(vf_sub(vf_set1(nd->lo[2]), g), oz), iz);
        const vfloat t1z = vf_mul(vf_sub(vf_add(vf_set1(nd->hi[2]), g), oz), iz);
        const vfloat tn = vf_max(vf_max(vf_min(t0x, t1x), vf_min(t0y, t1y)),
                                 vf_max(vf_min(t0z, t1z), tmin));
        const vfloat tf = vf_min(vf_min(vf_max(t0x, t1x), vf_max(t0y, t1y)),
                                 vf_min(vf_max(t0z, t1z), big));
        if (!vm_any(vf_le(tn, tf)))
            continue;
        if (nd->count == 0) { /* fixed order: every lane's terms in the same order */
            stack[top++] = nd->index;
            stack[top++] = ni + 1;
            continue;
        }
        const uint32_t end = nd->index + nd->count;
        for (uint32_t q0 = nd->index; q0 < end; q0 += L) {
            unsigned bits = RBF_FN(proj_filter)(p, &r, q0, end, sigma, v);
            for (; bits; bits &= bits - 1) {
                const uint32_t q = q0 + (uint32_t)__builtin_ctz(bits);
                const float rad = RBF_PER_RADIUS(v) ? p->radius[q] : p->radius_const;
                const vfloat ex = vf_sub(vf_set1(p->x[q]), ox), ey = vf_sub(vf_set1(p->y[q]), oy);
                const vfloat ez = vf_sub(vf_set1(p->z[q]), oz);
                const vfloat tc = vf_fma(ex, dx, vf_fma(ey, dy, vf_mul(ez, dz)));
                const vfloat cx = vf_fnma(tc, dx, ex), cy = vf_fnma(tc, dy, ey);
                const vfloat cz = vf_fnma(tc, dz, ez);
                const vfloat b2 = vf_fma(cx, cx, vf_fma(cy, cy, vf_mul(cz, cz)));
                const vfloat h2 = vf_sub(vf_set1(sigma2 * rad * rad), b2);
                vmask in = vf_gt(h2, zero);
                if (!vm_any(in))
                    continue;
                const vfloat h = vf_sqrt(vf_max(h2, zero));
                const vfloat lo = vf_min(vf_sub(tc, tmin), h);
                const vfloat len = vf_add(h, lo);
                in = vm_and(in, vf_gt(len, zero));
                if (!vm_any(in))
                    continue;
                terms += (uint64_t)vm_count(in);
                const float k = p->value ? p->value[q] : p->value_const;
                const float kr = 0.70710678118654752f / rad; /* 1 / (sqrt2 r) */
                const vfloat eu = RBF_FN(vf_erf)(vf_mul(h, vf_set1(kr)));
                /* the chord is whole (lo = h) unless the ray starts inside */
                const vfloat el =
                    vm_any(vf_lt(lo, h)) ? RBF_FN(vf_erf)(vf_mul(lo, vf_set1(kr))) : eu;
                const vfloat gauss =
                    vf_exp2_accurate(vf_mul(b2, vf_set1(-RBF_LOG2E * 0.5f / (rad * rad))));
                const float amp = f->scale * k;
                const vfloat term =
                    vf_fnma(vf_set1(amp * f->offset), len,
                            vf_mul(vf_set1(amp * rad * 1.2533141373155003f /* sqrt(pi/2) */),
                                   vf_mul(gauss, vf_add(eu, el))));
                if (RBF_MULTI_FIELD(v)) {
                    float *row = rows + (size_t)2 * L * (p->field ? p->field[q] : 0);
                    vfloat s = vf_load(row), c = vf_load(row + L);
                    RBF_FN(proj_add)(in, term, &s, &c);
                    vf_store(row, s);
                    vf_store(row + L, c);
                } else {
                    RBF_FN(proj_add)(in, term, &s0, &c0);
                }
            }
        }
    }
    float sum[L] __attribute__((aligned(64)));
    for (int m = 0; m < M; ++m) {
        const float *row = rows + (size_t)2 * L * (size_t)m;
        if (RBF_MULTI_FIELD(v))
            vf_store(sum, vf_sub(vf_load(row), vf_load(row + L)));
        else
            vf_store(sum, vf_sub(s0, c0));
        for (int l = 0; l < L; ++l) {
            const int i = gx + l % RBF_PACKET_W, j = gy + l / RBF_PACKET_W;
            const size_t px = (size_t)j * (size_t)f->width + (size_t)i;
            if (i < x1 && j < y1)
                f->out[px * (size_t)f->num_fields + (size_t)m] = sum[l];
        }
    }
    return terms;
}

/* One projection entry point per projection variant (multi_field,
 * per_radius); the tile's packets start at (x0, y0) in steps of the packet
 * shape. */
#define RBF_PROJECTION_VARIANT(v)                                                                \
    static uint64_t RBF_FN(project_##v)(const rbf_proj_frame *f, int x0, int y0, int x1, int y1, \
                                        uint32_t *stack)                                         \
    {                                                                                            \
        uint64_t terms = 0;                                                                      \
        for (int py = y0; py < y1; py += RBF_PACKET_H)                                           \
            for (int px = x0; px < x1; px += RBF_PACKET_W)                                       \
                terms += RBF_FN(proj_packet)(f, px, py, x1, y1, stack, v);                       \
        return terms;                                                                            \
    }
RBF_PROJECTION_VARIANTS(RBF_PROJECTION_VARIANT)

#endif
