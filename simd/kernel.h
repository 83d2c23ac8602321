/* The packet kernel, written once against packet.h and compiled once per ISA
 * by kernel_<isa>.c (which includes its isa_<name>.h first).
 *
 * Per packet of rays (DESIGN.md section 2):
 *   1. rays are set up (shared scalar code, so every backend samples the same
 *      points) with their sample index range [klo, khi);
 *   2. window: the next K sample indices of the packet;
 *   3. the BVH is traversed once by the whole packet; a node is entered when its
 *      centre box grown by sigma * max radius overlaps some active lane's part
 *      of the window; each leaf particle finds the lanes and sample rows its
 *      support covers and adds its kernel to those buffer rows;
 *   4. the buffer is classified and integrated front to back; lanes that reach
 *      alpha_ext stop;
 *   5. next window until every lane has stopped or left the volume.
 *
 * Specialised at compile time (constant flags of always-inline functions):
 * per-particle radius or one radius; one field or many; fast or accurate exp. */
#include <math.h>
#include <string.h>

#include "kernel_api.h"
#include "packet.h"

#ifdef RBF_PROFILE /* keep the stages apart in profiles */
#define RBF_INLINE static __attribute__((noinline))
#else
#define RBF_INLINE static inline __attribute__((always_inline))
#endif
#define RBF_LOG2E 1.4426950408889634f
#define RBF_BIG 1.0e30f
#define L RBF_LANES

typedef struct RBF_FN(packet) {
    /* lane rays */
    float ox[L], oy[L], oz[L], dx[L], dy[L], dz[L], ix[L], iy[L], iz[L];
    float klo[L], khi[L];
    /* this pass: sample indices [plo, phi) and their t extent [tlo, thi] */
    float plo[L], phi[L], tlo[L], thi[L];
    float out[5][L];
    rbf_ray rays[L];
    int active[L];
    /* this pass: every active lane's ray over [ta, tb] lies within `spread`
     * of the central ray co + t cd (plus rounding margin). Scalars last, so
     * every array above stays vector-aligned. */
    float co[3], cd[3], ta, tb, spread;
} __attribute__((aligned(64))) RBF_FN(packet);

/* Adds particle j to the window buffer; returns 1 if it touched a sample of
 * an active lane. */
RBF_INLINE unsigned RBF_FN(add_particle)(const rbf_frame *f, const RBF_FN(packet) *pk, uint32_t j,
                                         int kw, float *buf, const float *tk, rbf_counters *cnt,
                                         const rbf_trace *trace, const int per_radius,
                                         const int multi_field, const int fast)
{
    const rbf_particles *p = f->p;
    const float w = f->kappa * (p->value ? p->value[j] : p->value_const);
    if (w == 0.0f)
        return 0; /* contributes exactly nothing */
    const float r = per_radius ? p->radius[j] : p->radius_const;
    const float R2 = f->sigma * f->sigma * r * r, a = -RBF_LOG2E / (2.0f * r * r);
    const vfloat px = vf_sub(vf_set1(p->x[j]), vf_load(pk->ox));
    const vfloat py = vf_sub(vf_set1(p->y[j]), vf_load(pk->oy));
    const vfloat pz = vf_sub(vf_set1(p->z[j]), vf_load(pk->oz));
    const vfloat dx = vf_load(pk->dx), dy = vf_load(pk->dy), dz = vf_load(pk->dz);
    /* t of closest approach, and squared distance of the centre to the ray
     * by a cross product (not |p|^2 - tc^2, which cancels catastrophically
     * when the eye is far from a small particle). */
    const vfloat tc = vf_fma(px, dx, vf_fma(py, dy, vf_mul(pz, dz)));
    const vfloat cx = vf_sub(vf_mul(py, dz), vf_mul(pz, dy));
    const vfloat cy = vf_sub(vf_mul(pz, dx), vf_mul(px, dz));
    const vfloat cz = vf_sub(vf_mul(px, dy), vf_mul(py, dx));
    const vfloat h2 = vf_fma(cx, cx, vf_fma(cy, cy, vf_mul(cz, cz)));
    const vfloat L2 = vf_sub(vf_set1(R2), h2);
    const vmask hit = vf_ge(L2, vf_set1(0.0f));
    if (!vm_any(hit))
        return 0;
    const vfloat half = vf_set1(0.5f), one = vf_set1(1.0f), ecut = vf_set1(f->cut_exponent);
    const vfloat half_chord = vf_sqrt(vf_max(L2, vf_set1(0.0f)));
    /* In a lane, sample k is inside the support iff its exponent e_k >= the
     * cut; that test alone decides, so a lane's samples never depend on
     * which other rays share its packet. The chord gives the range; the
     * sqrt's rounding may miss one boundary sample on either side, so each
     * end is extended by one when the exact test says so. (t_k is computed
     * exactly as in the tk table: ((float)k + 0.5f) * dt.) */
    const vfloat va = vf_set1(a), vw = vf_set1(w), dtv = vf_set1(f->dt), inv_dt = vf_set1(f->inv_dt);
    const vfloat c = vf_select(hit, vf_mul(va, h2), vf_set1(-RBF_BIG));
    vfloat k0 = vf_ceil(vf_sub(vf_mul(vf_sub(tc, half_chord), inv_dt), half));
    vfloat k1 = vf_floor(vf_sub(vf_mul(vf_add(tc, half_chord), inv_dt), half));
    const vfloat u0 = vf_sub(vf_mul(vf_add(vf_sub(k0, one), half), dtv), tc);
    const vfloat u1 = vf_sub(vf_mul(vf_add(vf_add(k1, one), half), dtv), tc);
    k0 = vf_select(vf_ge(vf_fma(vf_mul(va, u0), u0, c), ecut), vf_sub(k0, one), k0);
    k1 = vf_select(vf_ge(vf_fma(vf_mul(va, u1), u1, c), ecut), vf_add(k1, one), k1);
    k0 = vf_max(k0, vf_load(pk->plo));
    k1 = vf_min(k1, vf_sub(vf_load(pk->phi), one));
    const vmask valid = vm_and(hit, vf_le(k0, k1));
    if (!vm_any(valid))
        return 0;
    if (trace && trace->particle)
        trace->particle(trace->user, j);
    ++cnt->particles;
    const int kmin = (int)vf_hmin(vf_select(valid, k0, vf_set1(RBF_BIG)));
    const int kmax = (int)vf_hmax(vf_select(valid, k1, vf_set1(-RBF_BIG)));
    cnt->evaluations += (uint64_t)vf_hsum(vf_select(valid, vf_add(vf_sub(k1, k0), one), vf_set1(0.0f)));

    /* exponent e = a (h^2 + u^2), u = t_k - tc, in base 2 with the Gaussian
     * scale folded in; e >= a (sigma r)^2 is the support test, and the cut
     * is clamped above exp2's underflow so masked lanes stay normal. */
    float *b = buf + (multi_field ? p->field[j] * (size_t)f->K * L : 0) + (size_t)(kmin - kw) * L;
    for (int k = kmin - kw; k <= kmax - kw; ++k, b += L) {
        const vfloat u = vf_sub(vf_set1(tk[k]), tc);
        const vfloat e = vf_fma(vf_mul(va, u), u, c);
        const vmask m = vf_ge(e, ecut);
        const vfloat g = fast ? vf_exp2_fast(e) : vf_exp2_accurate(e);
        vf_store(b, vf_mask_fma(m, vw, g, vf_load(b)));
    }
    return 1;
}

/* Adds the particles of one leaf to the window buffer; returns how many
 * touched at least one sample of an active lane. Particles are first
 * filtered RBF_LANES at a time (SIMD across particles) against the packet's
 * bounding cylinder; only survivors pay for the per-lane set-up. */
RBF_INLINE unsigned RBF_FN(add_leaf)(const rbf_frame *f, const rbf_bvh_node *leaf,
                                     const RBF_FN(packet) *pk, int kw, float *buf, const float *tk,
                                     rbf_counters *cnt, const rbf_trace *trace,
                                     const int per_radius, const int multi_field, const int fast)
{
    const rbf_particles *p = f->p;
    const vfloat cox = vf_set1(pk->co[0]), coy = vf_set1(pk->co[1]), coz = vf_set1(pk->co[2]);
    const vfloat cdx = vf_set1(pk->cd[0]), cdy = vf_set1(pk->cd[1]), cdz = vf_set1(pk->cd[2]);
    const vfloat ta = vf_set1(pk->ta), tb = vf_set1(pk->tb), spread = vf_set1(pk->spread);
    const vfloat sigma_v = vf_set1(f->sigma * 1.0001f), rc = vf_set1(p->radius_const);
    unsigned added = 0;
    const uint32_t end = leaf->index + leaf->count;
    for (uint32_t base = leaf->index; base < end; base += L) {
        const vfloat px = vf_sub(vf_loadu(p->x + base), cox);
        const vfloat py = vf_sub(vf_loadu(p->y + base), coy);
        const vfloat pz = vf_sub(vf_loadu(p->z + base), coz);
        const vfloat tc = vf_fma(px, cdx, vf_fma(py, cdy, vf_mul(pz, cdz)));
        const vfloat cx = vf_sub(vf_mul(py, cdz), vf_mul(pz, cdy));
        const vfloat cy = vf_sub(vf_mul(pz, cdx), vf_mul(px, cdz));
        const vfloat cz = vf_sub(vf_mul(px, cdy), vf_mul(py, cdx));
        const vfloat h2 = vf_fma(cx, cx, vf_fma(cy, cy, vf_mul(cz, cz)));
        const vfloat R = vf_mul(sigma_v, per_radius ? vf_loadu(p->radius + base) : rc);
        const vfloat rho = vf_add(R, spread);
        vmask m = vf_lt(vf_lane_index(), vf_set1((float)(end - base)));
        m = vm_and(m, vm_and(vf_ge(tc, vf_sub(ta, rho)), vf_le(tc, vf_add(tb, rho))));
        m = vm_and(m, vf_le(h2, vf_mul(rho, rho)));
        for (unsigned bits = vm_bits(m); bits; bits &= bits - 1)
            added += RBF_FN(add_particle)(f, pk, base + (uint32_t)__builtin_ctz(bits), kw, buf, tk,
                                          cnt, trace, per_radius, multi_field, fast);
    }
    return added;
}

/* One traversal of the BVH by the packet for the current window. */
RBF_INLINE unsigned RBF_FN(traverse)(const rbf_frame *f, const RBF_FN(packet) *pk, int kw,
                                     float *buf, const float *tk, rbf_counters *cnt,
                                     const rbf_trace *trace,
                                     const int per_radius, const int multi_field, const int fast)
{
    const vfloat ox = vf_load(pk->ox), oy = vf_load(pk->oy), oz = vf_load(pk->oz);
    const vfloat ix = vf_load(pk->ix), iy = vf_load(pk->iy), iz = vf_load(pk->iz);
    const vfloat tlo = vf_load(pk->tlo), thi = vf_load(pk->thi);
    const float sigma = f->sigma;
    const rbf_bvh_node *nodes = f->nodes;
    uint32_t stack[128];
    int top = 0;
    unsigned added = 0;
    stack[top++] = 0;
    while (top > 0) {
        const uint32_t ni = stack[--top];
        const rbf_bvh_node *nd = &nodes[ni];
        const float g = sigma * nd->max_radius;
        const vfloat t0x = vf_mul(vf_sub(vf_set1(nd->lo[0] - g), ox), ix);
        const vfloat t1x = vf_mul(vf_sub(vf_set1(nd->hi[0] + g), ox), ix);
        const vfloat t0y = vf_mul(vf_sub(vf_set1(nd->lo[1] - g), oy), iy);
        const vfloat t1y = vf_mul(vf_sub(vf_set1(nd->hi[1] + g), oy), iy);
        const vfloat t0z = vf_mul(vf_sub(vf_set1(nd->lo[2] - g), oz), iz);
        const vfloat t1z = vf_mul(vf_sub(vf_set1(nd->hi[2] + g), oz), iz);
        const vfloat tn = vf_max(vf_max(vf_min(t0x, t1x), vf_min(t0y, t1y)),
                                 vf_max(vf_min(t0z, t1z), tlo));
        const vfloat tf = vf_min(vf_min(vf_max(t0x, t1x), vf_max(t0y, t1y)),
                                 vf_min(vf_max(t0z, t1z), thi));
        if (!vm_any(vf_le(tn, tf)))
            continue;
        ++cnt->nodes;
        if (trace && trace->node)
            trace->node(trace->user, ni);
        if (nd->count) {
            added += RBF_FN(add_leaf)(f, nd, pk, kw, buf, tk, cnt, trace, per_radius, multi_field,
                                      fast);
        } else {
            /* Fixed order (first child first) keeps every lane's sum in the same
             * order whatever the packet, tile or thread. */
            stack[top++] = nd->index;
            stack[top++] = ni + 1;
        }
    }
    return added;
}

/* Exact piecewise-linear classification of v by one table. */
RBF_INLINE void RBF_FN(classify)(const rbf_tfn_table *t, vfloat v, vfloat rgba[4])
{
    const vfloat vc = vf_min(vf_max(v, vf_set1(t->x_first)), vf_set1(t->x_last));
    const vfloat cell = vf_min(vf_floor(vf_mul(vf_sub(vc, vf_set1(t->x_first)), vf_set1(t->inv_cell))),
                               vf_set1(t->last_cell));
    vfloat seg = vf_gather(t->cell_segment, cell);
    for (;;) { /* a cell may hold several kinks: step to the segment holding vc */
        const vmask advance = vf_gt(vc, vf_gather(t->x, vf_add(seg, vf_set1(1.0f))));
        if (!vm_any(advance))
            break;
        seg = vf_mask_add(advance, seg, vf_set1(1.0f));
    }
    const vfloat from = vf_sub(vc, vf_gather(t->x, seg));
    for (int ch = 0; ch < 4; ++ch)
        rgba[ch] = vf_fma(from, vf_gather(t->slope[ch], seg), vf_gather(t->c[ch], seg));
}

/* alpha = 1 - exp(-x), x = tau dt >= 0, accurate relative to alpha also for
 * small x (thin media over many samples), where 1 - exp(-x) would cancel and
 * exp's rounding near 1 would bias the product of thousands of factors:
 * Taylor series (to x^7, error < 4e-9 relative) below x = 1/4. */
RBF_INLINE vfloat RBF_FN(opacity)(vfloat x, vfloat neg_log2e)
{
    vfloat p = vf_set1(1.0f / 5040.0f);
    p = vf_fma(p, x, vf_set1(-1.0f / 720.0f));
    p = vf_fma(p, x, vf_set1(1.0f / 120.0f));
    p = vf_fma(p, x, vf_set1(-1.0f / 24.0f));
    p = vf_fma(p, x, vf_set1(1.0f / 6.0f));
    p = vf_fma(p, x, vf_set1(-0.5f));
    p = vf_fma(p, x, vf_set1(1.0f));
    const vfloat series = vf_mul(p, x);
    const vfloat direct = vf_sub(vf_set1(1.0f), vf_exp2_accurate_or_zero(vf_mul(x, neg_log2e)));
    return vf_select(vf_lt(x, vf_set1(0.25f)), series, direct);
}

/* Integrates the window front to back; returns the lanes still alive.
 * Blending keeps the transmittance T = 1 - A and multiplies it by each
 * sample's exp(-tau dt): the same sums as DESIGN.md's C += (1 - A) alpha c,
 * A += (1 - A) alpha, but T stays accurate relative to itself as the ray
 * turns opaque, where 1 - A would cancel. */
RBF_INLINE vmask RBF_FN(integrate)(const rbf_frame *f, const RBF_FN(packet) *pk, int kw,
                                   const float *buf, vmask alive, vfloat C[3], vfloat *T,
                                   rbf_counters *cnt, const int multi_field)
{
    const vfloat plo = vf_load(pk->plo), phi = vf_load(pk->phi);
    const vfloat dt = vf_set1(f->dt), neg_log2e = vf_set1(-RBF_LOG2E), one = vf_set1(1.0f);
    /* A >= alpha_ext  <=>  T <= 1 - alpha_ext (alpha_ext = 1: never, T > 0) */
    const vfloat t_ext = vf_set1(1.0f - f->alpha_ext);
    const size_t field_stride = (size_t)f->K * L;
    for (int row = 0; row < f->K; ++row) {
        const vfloat kf = vf_set1((float)(kw + row));
        const vmask act = vm_and(alive, vm_and(vf_ge(kf, plo), vf_lt(kf, phi)));
        if (!vm_any(act))
            continue;
        vfloat c[3], tau;
        if (!multi_field) {
            vfloat q[4];
            RBF_FN(classify)(&f->tfn[0], vf_load(buf + (size_t)row * L), q);
            c[0] = q[0], c[1] = q[1], c[2] = q[2], tau = q[3];
        } else {
            /* tau = sum tau_m, c = sum tau_m c_m / tau: independent of field order */
            tau = c[0] = c[1] = c[2] = vf_set1(0.0f);
            for (int m = 0; m < f->num_fields; ++m) {
                vfloat q[4];
                RBF_FN(classify)(&f->tfn[m], vf_load(buf + m * field_stride + (size_t)row * L), q);
                tau = vf_add(tau, q[3]);
                for (int ch = 0; ch < 3; ++ch)
                    c[ch] = vf_fma(q[3], q[ch], c[ch]);
            }
            const vmask some = vf_gt(tau, vf_set1(0.0f));
            const vfloat inv = vf_select(some, vf_div(one, tau), vf_set1(0.0f));
            for (int ch = 0; ch < 3; ++ch)
                c[ch] = vf_mul(c[ch], inv);
        }
        const vfloat weight = vf_mul(*T, RBF_FN(opacity)(vf_mul(tau, dt), neg_log2e)); /* (1 - A) alpha */
        const vfloat T_next = vf_sub(*T, weight);
        for (int ch = 0; ch < 3; ++ch)
            C[ch] = vf_mask_fma(act, weight, c[ch], C[ch]);
        *T = vf_select(act, T_next, *T);
        cnt->samples += (uint64_t)vm_count(act);
        alive = vm_andnot(alive, vm_and(act, vf_le(*T, t_ext)));
        if (!vm_any(alive))
            break;
    }
    return alive;
}

/* The packet's bounding cylinder for this pass (scalar: once per pass):
 * central ray = mean of the active lanes' rays; every active ray stays within
 * R0 + t R1 of it, R0 = max |o_l - co|, R1 = max |d_l - cd|, for t <= tb. */
static void RBF_FN(bound_pass)(const rbf_frame *f, RBF_FN(packet) *pk, vmask in_pass)
{
    (void)f;
    const unsigned bits = vm_bits(in_pass);
    double o[3] = {0, 0, 0}, d[3] = {0, 0, 0};
    int n = 0;
    float ta = RBF_BIG, tb = -RBF_BIG;
    for (int l = 0; l < L; ++l)
        if (bits >> l & 1u) {
            o[0] += pk->ox[l], o[1] += pk->oy[l], o[2] += pk->oz[l];
            d[0] += pk->dx[l], d[1] += pk->dy[l], d[2] += pk->dz[l];
            ta = pk->tlo[l] < ta ? pk->tlo[l] : ta;
            tb = pk->thi[l] > tb ? pk->thi[l] : tb;
            ++n;
        }
    const double dl = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double r0 = 0.0, r1 = 0.0, scale = 1.0;
    for (int a = 0; a < 3; ++a) {
        o[a] /= n;
        d[a] /= dl;
        pk->co[a] = (float)o[a];
        pk->cd[a] = (float)d[a];
        scale += fabs(o[a]);
    }
    for (int l = 0; l < L; ++l)
        if (bits >> l & 1u) {
            const double eo[3] = {pk->ox[l] - o[0], pk->oy[l] - o[1], pk->oz[l] - o[2]};
            const double ed[3] = {pk->dx[l] - d[0], pk->dy[l] - d[1], pk->dz[l] - d[2]};
            const double so = sqrt(eo[0] * eo[0] + eo[1] * eo[1] + eo[2] * eo[2]);
            const double sd = sqrt(ed[0] * ed[0] + ed[1] * ed[1] + ed[2] * ed[2]);
            r0 = so > r0 ? so : r0;
            r1 = sd > r1 ? sd : r1;
        }
    pk->ta = ta;
    pk->tb = tb;
    /* margins: relative for the spread, absolute for float rounding of the
     * filter's own arithmetic at distances up to tb + |co| */
    pk->spread = (float)((r0 + r1 * tb) * 1.0001 + 1e-6 * (scale + fabs(tb)));
}

RBF_INLINE void RBF_FN(render_packet)(const rbf_frame *f, int px, int py, int x1, int y1,
                                      float *buf, rbf_counters *cnt, const rbf_trace *trace,
                                      const int per_radius, const int multi_field, const int fast)
{
    RBF_FN(packet) pk;
    for (int l = 0; l < L; ++l) {
        const int i = px + l % RBF_PACKET_W, j = py + l / RBF_PACKET_W;
        rbf_ray *r = &pk.rays[l];
        rbf_ray_setup(f, i, j, r);
        if (i >= x1 || j >= y1)
            r->klo = r->khi = 0.0f; /* outside the tile: another packet owns it */
        pk.ox[l] = r->o[0], pk.oy[l] = r->o[1], pk.oz[l] = r->o[2];
        pk.dx[l] = r->d[0], pk.dy[l] = r->d[1], pk.dz[l] = r->d[2];
        pk.ix[l] = r->inv_d[0], pk.iy[l] = r->inv_d[1], pk.iz[l] = r->inv_d[2];
        pk.klo[l] = r->klo, pk.khi[l] = r->khi;
    }
    const vfloat klo = vf_load(pk.klo), khi = vf_load(pk.khi);
    vmask alive = vf_lt(klo, khi);
    vfloat C[3] = {vf_set1(0.0f), vf_set1(0.0f), vf_set1(0.0f)}, T = vf_set1(1.0f);
    if (vm_any(alive)) {
        const int kstart = (int)vf_hmin(vf_select(alive, klo, vf_set1(RBF_BIG)));
        const int kend = (int)vf_hmax(vf_select(alive, khi, vf_set1(-RBF_BIG)));
        const size_t buf_floats = (size_t)f->K * (size_t)f->num_fields * L;
        float *tk = buf + buf_floats; /* t of each window row */
        const vfloat dt = vf_set1(f->dt), half = vf_set1(0.5f);
        for (int kw = kstart; kw < kend; kw += f->K) {
            const vfloat plo = vf_max(klo, vf_set1((float)kw));
            const vfloat phi = vf_min(khi, vf_set1((float)(kw + f->K)));
            const vmask in_pass = vm_and(alive, vf_lt(plo, phi));
            if (!vm_any(in_pass))
                continue;
            vf_store(pk.plo, vf_select(in_pass, plo, vf_set1(RBF_BIG)));
            vf_store(pk.phi, vf_select(in_pass, phi, vf_set1(-RBF_BIG)));
            vf_store(pk.tlo, vf_select(in_pass, vf_mul(vf_add(plo, half), dt), vf_set1(RBF_BIG)));
            vf_store(pk.thi, vf_select(in_pass, vf_mul(vf_sub(phi, half), dt), vf_set1(-RBF_BIG)));
            if (trace && trace->pass) {
                vf_store(pk.out[4], vf_select(in_pass, vf_set1(1.0f), vf_set1(0.0f)));
                for (int l = 0; l < L; ++l)
                    pk.active[l] = pk.out[4][l] != 0.0f;
                trace->pass(trace->user, kw, f->K, L, pk.rays, pk.active);
            }
            memset(buf, 0, buf_floats * sizeof(float));
            ++cnt->passes;
            RBF_FN(bound_pass)(f, &pk, in_pass);
            for (int row = 0; row < f->K; ++row)
                tk[row] = ((float)(kw + row) + 0.5f) * f->dt;
            const unsigned added = RBF_FN(traverse)(f, &pk, kw, buf, tk, cnt, trace, per_radius,
                                                    multi_field, fast);
            if (added == 0 && f->transparent_at_zero) {
                /* empty window, transparent at 0: nothing to blend */
                cnt->samples += (uint64_t)vf_hsum(
                    vf_select(in_pass, vf_sub(phi, plo), vf_set1(0.0f)));
                continue;
            }
            alive = RBF_FN(integrate)(f, &pk, kw, buf, alive, C, &T, cnt, multi_field);
            if (!vm_any(alive))
                break;
        }
    }
    for (int ch = 0; ch < 3; ++ch)
        vf_store(pk.out[ch], C[ch]);
    vf_store(pk.out[3], vf_sub(vf_set1(1.0f), T));
    for (int l = 0; l < L; ++l) {
        const int i = px + l % RBF_PACKET_W, j = py + l / RBF_PACKET_W;
        if (i >= x1 || j >= y1)
            continue;
        float *dst = f->rgba + ((size_t)j * (size_t)f->width + (size_t)i) * 4;
        for (int ch = 0; ch < 4; ++ch)
            dst[ch] = pk.out[ch][l];
    }
}

#define RBF_TILE_VARIANT(per_radius, multi_field, fast)                                           \
    static void RBF_FN(tile_##per_radius##multi_field##fast)(                                     \
        const rbf_frame *f, int x0, int y0, int x1, int y1, float *buf, rbf_counters *cnt,        \
        const rbf_trace *trace)                                                                   \
    {                                                                                             \
        for (int py = y0; py < y1; py += RBF_PACKET_H)                                            \
            for (int px = x0; px < x1; px += RBF_PACKET_W)                                        \
                RBF_FN(render_packet)(f, px, py, x1, y1, buf, cnt, trace, per_radius,             \
                                      multi_field, fast);                                         \
    }
RBF_TILE_VARIANT(0, 0, 0)
RBF_TILE_VARIANT(0, 0, 1)
RBF_TILE_VARIANT(0, 1, 0)
RBF_TILE_VARIANT(0, 1, 1)
RBF_TILE_VARIANT(1, 0, 0)
RBF_TILE_VARIANT(1, 0, 1)
RBF_TILE_VARIANT(1, 1, 0)
RBF_TILE_VARIANT(1, 1, 1)

/* Entry point: picks the leanest variant the scene allows, then renders. */
static void RBF_FN(render_tile)(const rbf_frame *f, int x0, int y0, int x1, int y1, float *buf,
                                rbf_counters *cnt, const rbf_trace *trace)
{
    static const rbf_tile_fn variants[8] = {
        RBF_FN(tile_000), RBF_FN(tile_001), RBF_FN(tile_010), RBF_FN(tile_011),
        RBF_FN(tile_100), RBF_FN(tile_101), RBF_FN(tile_110), RBF_FN(tile_111),
    };
    const int idx = (f->p->radius != NULL) * 4 + (f->num_fields > 1) * 2 + (f->fast_exp != 0);
    variants[idx](f, x0, y0, x1, y1, buf, cnt, trace);
}

static void RBF_FN(exp2_array)(const float *in, float *out, size_t n, int fast)
{
    float tmp[L] __attribute__((aligned(64)));
    for (size_t i = 0; i < n; i += L) {
        const size_t m = n - i < L ? n - i : L;
        for (size_t l = 0; l < L; ++l)
            tmp[l] = l < m ? in[i + l] : 0.0f;
        const vfloat x = vf_load(tmp);
        vf_store(tmp, fast ? vf_exp2_fast_or_zero(x) : vf_exp2_accurate_or_zero(x));
        for (size_t l = 0; l < m; ++l)
            out[i + l] = tmp[l];
    }
}

/* Same body as add_leaf's inner loop, on synthetic particles whose lanes pass
 * through the support at varied distances. */
static uint64_t RBF_FN(kernel_block)(float *block, int rows, int particles, int fast)
{
    float lane_h2[L] __attribute__((aligned(64)));
    for (int l = 0; l < L; ++l)
        lane_h2[l] = 0.1f * (float)l / L;
    const vfloat h2 = vf_load(lane_h2), ecut = vf_set1(-0.5f * 4.0f * RBF_LOG2E);
    const float dt = 0.5f;
    for (int i = 0; i < particles; ++i) {
        const float r = 0.5f * rows * dt / 4.0f * (1.0f + 0.001f * (float)(i & 15));
        const vfloat va = vf_set1(-RBF_LOG2E / (2.0f * r * r)), vw = vf_set1(1.0f + (float)(i & 7));
        const vfloat tc = vf_set1(0.5f * rows * dt + 0.01f * (float)(i & 31));
        const vfloat c = vf_mul(va, h2);
        float *b = block;
        for (int k = 0; k < rows; ++k, b += L) {
            const vfloat u = vf_sub(vf_set1(((float)k + 0.5f) * dt), tc);
            const vfloat e = vf_fma(vf_mul(va, u), u, c);
            const vmask m = vf_ge(e, ecut);
            const vfloat g = fast ? vf_exp2_fast(e) : vf_exp2_accurate(e);
            vf_store(b, vf_mask_fma(m, vw, g, vf_load(b)));
        }
    }
    return (uint64_t)rows * (uint64_t)particles * L;
}

const rbf_backend RBF_CAT(rbf_backend, RBF_ISA_SUFFIX) = {
    RBF_ISA_ENUM, RBF_LANES, RBF_PACKET_W, RBF_PACKET_H, RBF_FN(render_tile),
    RBF_FN(exp2_array), RBF_FN(kernel_block),
};

#undef L
