/* A packet's rays set up several at a time in double vectors: the same IEEE
 * operations in the same order as the shared scalar set-up (lib/frame/rays.c,
 * rbf_ray_setup, which the reference and the scalar backend use), so every
 * lane gets bit for bit the same ray and sample range. The scalar set-up was
 * about a fifth of a small scene's frame (a divide-bound ~300 cycles a ray);
 * this does VD rays per instruction. The library is built in ISO C mode, so
 * a * b + c is never contracted into an FMA here either. */
#ifndef RBF_KERNEL_RAYS_TPL_H
#define RBF_KERNEL_RAYS_TPL_H

#if RBF_LANES >= 4
#define VD (RBF_LANES >= 8 ? RBF_LANES / 2 : 2) /* doubles a vector: one register */
typedef double rv_d __attribute__((vector_size(8 * VD)));
typedef long long rv_i __attribute__((vector_size(8 * VD)));
typedef float rv_f __attribute__((vector_size(4 * VD)));
typedef int rv_fi __attribute__((vector_size(4 * VD)));

static inline rv_d rv_set1(double s) /* not {0} + s: that turns -0 into +0 */
{
    rv_d v;
    for (int e = 0; e < VD; ++e)
        v[e] = s;
    return v;
}
static inline rv_d rv_sel(rv_i m, rv_d a, rv_d b) { return (rv_d)((m & (rv_i)a) | (~m & (rv_i)b)); }
static inline int rv_any(rv_i m)
{
    rv_i z = {0};
    return memcmp(&m, &z, sizeof m) != 0;
}
static inline rv_d rv_sqrt(rv_d x)
{
#if VD == 8
    return (rv_d)_mm512_sqrt_pd((__m512d)x);
#elif VD == 4
    return (rv_d)_mm256_sqrt_pd((__m256d)x);
#else
    return (rv_d)_mm_sqrt_pd((__m128d)x);
#endif
}

/* ceil(x) for -0.5 <= x < 2^52, as libm's (-0 for x in [-0.5, 0)): rounding
 * by 2^52 is exact in that range, then one step up where it rounded down. */
static inline rv_d rv_ceil(rv_d x)
{
    const rv_d big = rv_set1(4503599627370496.0);
    rv_d r = (x + big) - big;
    r = rv_sel(r < x, r + 1.0, r);
    return rv_sel(x < 0.0, rv_set1(-0.0), r);
}

/* rbf_first_sample_at_or_after(t, dt) on the lanes of `on` (t >= 0 finite
 * there; other lanes give 0). */
static inline rv_d rv_first_sample(rv_d t, double dt, rv_i on)
{
    t = rv_sel(on, t, rv_set1(0.0));
    rv_d k = rv_ceil(t / dt - 0.5);
    k = rv_sel(k < 0.0, rv_set1(0.0), k);
    for (;;) {
        const rv_i up = on & ((k + 0.5) * dt < t);
        if (!rv_any(up))
            break;
        k = rv_sel(up, k + 1.0, k);
    }
    for (;;) {
        const rv_i down = on & (k > 0.0) & ((k - 0.5) * dt >= t);
        if (!rv_any(down))
            break;
        k = rv_sel(down, k - 1.0, k);
    }
    return k;
}

/* lib/frame/rays.c safe_inverse on float lanes */
static inline rv_f rv_safe_inverse(rv_f d)
{
    const rv_fi tiny = (rv_fi)(d < 1e-30f) & (rv_fi)(d > -1e-30f);
    const rv_fi neg = (rv_fi)(d < 0.0f);
    const rv_f inv = 1.0f / d;
    const rv_f sub = (rv_f)((neg & (rv_fi)((rv_f){0} - 1e30f)) | (~neg & (rv_fi)((rv_f){0} + 1e30f)));
    return (rv_f)((tiny & (rv_fi)sub) | (~tiny & (rv_fi)inv));
}

static inline void rv_store_f(float *dst, rv_d x)
{
    const rv_f f = __builtin_convertvector(x, rv_f);
    memcpy(dst, &f, sizeof f);
}

/* Lanes [c VD, c VD + VD) of packet q of the group at (gx, gy): the SoA
 * fields of the packet (ox .. khi, pos); pixels at or beyond (x1, y1) or the
 * image's edge get klo = khi = 0, as rays missing the volume. */
static void RBF_FN(setup_lanes)(const rbf_frame *f, RBF_FN(packet) *pk, int gx, int gy, int q,
                                int x1, int y1, int c)
{
    const rbf_view *v = &f->view;
    rv_d si, sj;
    rv_i inside;
    for (int e = 0; e < VD; ++e) {
        const int l = c * VD + e;
        const int i = RBF_GROUP_PX(gx, q, l), j = RBF_GROUP_PY(gy, q, l);
        si[e] = i + 0.5;
        sj[e] = j + 0.5;
        inside[e] = (i < x1 && j < y1 && i < f->width && j < f->height) ? -1 : 0;
    }
    rv_d o[3], d[3];
    for (int a = 0; a < 3; ++a) {
        o[a] = v->o00[a] + si * v->ou[a] + sj * v->ov[a];
        d[a] = v->d00[a] + si * v->du[a] + sj * v->dv[a];
    }
    const rv_d len = rv_sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int a = 0; a < 3; ++a)
        d[a] = d[a] / len;
    const double kbase = f->sample_base, dt = f->dt, ts = f->table_scale, shift = kbase * dt;
    const double kb = (kbase + 0.5) * dt;
    float *const of[3] = {pk->ox, pk->oy, pk->oz}, *const df[3] = {pk->dx, pk->dy, pk->dz};
    float *const inv[3] = {pk->ix, pk->iy, pk->iz};
    for (int a = 0; a < 3; ++a) {
        rv_store_f(of[a] + c * VD, o[a] + shift * d[a]);
        const rv_f fd = __builtin_convertvector(d[a], rv_f);
        memcpy(df[a] + c * VD, &fd, sizeof fd);
        const rv_f fi = rv_safe_inverse(fd);
        memcpy(inv[a] + c * VD, &fi, sizeof fi);
        const rv_d base = (o[a] + kb * d[a]) * ts, step = (dt * d[a]) * ts;
        const rv_f bh = __builtin_convertvector(base, rv_f);
        const rv_f sh = __builtin_convertvector(step, rv_f);
        memcpy(pk->pos[0][a] + c * VD, &bh, sizeof bh);
        rv_store_f(pk->pos[1][a] + c * VD, base - __builtin_convertvector(bh, rv_d));
        memcpy(pk->pos[2][a] + c * VD, &sh, sizeof sh);
        rv_store_f(pk->pos[3][a] + c * VD, step - __builtin_convertvector(sh, rv_d));
    }
    /* rbf_ray_box against the sigma-expanded box */
    rv_d tn = rv_set1(0.0), tf = rv_set1(INFINITY);
    rv_i miss = {0};
    for (int a = 0; a < 3; ++a) {
        const double lo = f->box_lo[a], hi = f->box_hi[a];
        const rv_i flat = d[a] == 0.0;
        miss |= flat & ((o[a] < lo) | (o[a] > hi));
        rv_d t0 = (lo - o[a]) / d[a], t1 = (hi - o[a]) / d[a];
        const rv_i swap = t0 > t1;
        const rv_d s0 = rv_sel(swap, t1, t0), s1 = rv_sel(swap, t0, t1);
        tn = rv_sel(flat, tn, rv_sel(s0 > tn, s0, tn));
        tf = rv_sel(flat, tf, rv_sel(s1 < tf, s1, tf));
    }
    const rv_i hit = inside & ~miss & (tn < tf);
    const rv_d klo = rv_first_sample(tn, dt, hit) - kbase;
    const rv_d khi = rv_first_sample(tf, dt, hit) - kbase;
    rv_store_f(pk->klo + c * VD, rv_sel(hit, klo, rv_set1(0.0)));
    rv_store_f(pk->khi + c * VD, rv_sel(hit, khi, rv_set1(0.0)));
}
#undef VD
#endif

/* The rays' records (pk->rays) from the SoA fields: what the trace
 * observers see. */
static void RBF_FN(record_rays)(RBF_FN(packet) *pk)
{
    for (int l = 0; l < L; ++l) {
        rbf_ray *r = &pk->rays[l];
        r->o[0] = pk->ox[l], r->o[1] = pk->oy[l], r->o[2] = pk->oz[l];
        r->d[0] = pk->dx[l], r->d[1] = pk->dy[l], r->d[2] = pk->dz[l];
        r->inv_d[0] = pk->ix[l], r->inv_d[1] = pk->iy[l], r->inv_d[2] = pk->iz[l];
        r->klo = pk->klo[l], r->khi = pk->khi[l];
        for (int a = 0; a < 3; ++a) {
            r->base_hi[a] = pk->pos[0][a][l], r->base_lo[a] = pk->pos[1][a][l];
            r->step_hi[a] = pk->pos[2][a][l], r->step_lo[a] = pk->pos[3][a][l];
        }
    }
}

/* rbf_render_brick: each lane keeps its share of the brick (lib/frame/rays.c,
 * rbf_ray_brick_range, in place of the range against the frame's box), so
 * that adjacent bricks split every ray at the same sample. Once per lane at
 * set-up, outside the window loop; rbf_render never comes here. */
static void RBF_FN(clip_to_brick)(const rbf_frame *f, RBF_FN(packet) *pk, int gx, int gy, int q,
                                  int x1, int y1)
{
    for (int l = 0; l < L; ++l) {
        const int i = RBF_GROUP_PX(gx, q, l), j = RBF_GROUP_PY(gy, q, l);
        pk->klo[l] = pk->khi[l] = pk->brick_tin[l] = pk->brick_tout[l] = 0.0f;
        if (i < x1 && j < y1 && i < f->width && j < f->height)
            rbf_ray_brick_range(f, i, j, &pk->klo[l], &pk->khi[l], &pk->brick_tin[l],
                                &pk->brick_tout[l]);
        pk->rays[l].klo = pk->klo[l];
        pk->rays[l].khi = pk->khi[l];
    }
}

/* Sets up packet q's rays (live lanes: klo < khi): the SoA fields, and the
 * rays' records when the frame is counted (traced frames always are). */
static void RBF_FN(setup_packet)(const rbf_frame *f, RBF_FN(packet) *pk, int gx, int gy, int q,
                                 int x1, int y1)
{
#if RBF_LANES >= 4
    for (int c = 0; c < L / (RBF_LANES >= 8 ? RBF_LANES / 2 : 2); ++c)
        RBF_FN(setup_lanes)(f, pk, gx, gy, q, x1, y1, c);
    if (f->count_work)
        RBF_FN(record_rays)(pk);
    if (f->brick)
        RBF_FN(clip_to_brick)(f, pk, gx, gy, q, x1, y1);
#else
    for (int l = 0; l < L; ++l) {
        const int i = RBF_GROUP_PX(gx, q, l), j = RBF_GROUP_PY(gy, q, l);
        rbf_ray *r = &pk->rays[l];
        rbf_ray_setup(f, i, j, r);
        if (i >= x1 || j >= y1)
            r->klo = r->khi = 0.0f; /* outside the tile: another group owns it */
        pk->ox[l] = r->o[0], pk->oy[l] = r->o[1], pk->oz[l] = r->o[2];
        pk->dx[l] = r->d[0], pk->dy[l] = r->d[1], pk->dz[l] = r->d[2];
        pk->ix[l] = r->inv_d[0], pk->iy[l] = r->inv_d[1], pk->iz[l] = r->inv_d[2];
        pk->klo[l] = r->klo, pk->khi[l] = r->khi;
        for (int c = 0; c < 3; ++c) {
            pk->pos[0][c][l] = r->base_hi[c], pk->pos[1][c][l] = r->base_lo[c];
            pk->pos[2][c][l] = r->step_hi[c], pk->pos[3][c][l] = r->step_lo[c];
        }
    }
    if (f->brick)
        RBF_FN(clip_to_brick)(f, pk, gx, gy, q, x1, y1);
#endif
}

#endif
