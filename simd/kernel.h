/* The packet kernel, written once against packet.h and compiled once per ISA
 * by kernel_<isa>.c (which includes its isa_<name>.h first).
 *
 * Per group of 2 x 2 packets of rays (DESIGN.md section 2; the group shares
 * what neighbouring packets would each have done alike):
 *   1. rays are set up (shared scalar code, so every backend samples the same
 *      points) with their sample index range [klo, khi);
 *   2. window: the next K sample indices, each packet's bounding cylinder over
 *      them, and the group's;
 *   3. the BVH is traversed once by the group: a node is entered when its
 *      centre box grown by sigma * max radius meets some active lane's part
 *      of the window (slab test per lane, packet by packet);
 *   4. in a leaf, particles are filtered RBF_LANES at a time against the
 *      group's cylinder into candidates; each packet filters the candidates
 *      against its own cylinder, which also bounds each survivor's rows;
 *   5. the kernel runs over (row, survivor) jobs and adds w exp2(a |x_k - p|^2)
 *      to the rows where |x_k - p| <= sigma r, x_k the lanes' tabulated
 *      sample positions;
 *   6. per packet, the rows some particle reached are classified and
 *      composited front to back; lanes that reach alpha_ext stop;
 *   7. next window until every lane has stopped or left the volume.
 *
 * Specialised at compile time (constant flags of always-inline functions):
 * per-particle radius or one radius; one field or many; how exp is computed. */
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

/* A bound of a set of rays over one pass: every active ray over [ta, tb]
 * lies within `spread` of the central ray co + t cd (plus rounding margin);
 * r0, r1, slack as in cylinder_rows. */
typedef struct rbf_cylinder {
    float co[3], cd[3], ta, tb, spread, r0, r1, slack;
} rbf_cylinder;

typedef struct RBF_FN(packet) {
    /* lane rays */
    float ox[L], oy[L], oz[L], dx[L], dy[L], dz[L], ix[L], iy[L], iz[L];
    float klo[L], khi[L];
    /* this pass: sample indices [plo, phi) and their t extent [tlo, thi] */
    float plo[L], phi[L], tlo[L], thi[L];
    float out[5][L];
    rbf_ray rays[L];
    int active[L];
    rbf_cylinder cyl; /* last, so every array above stays vector-aligned */
} __attribute__((aligned(64))) RBF_FN(packet);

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
                                    const int exp_mode, const int scaled)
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
    const vfloat g = exp_mode == RBF_EXP_FAST ? vf_exp2_fast(e) : vf_exp2_accurate(e);
    vf_store(b, vf_mask_fma(m, vw, g, vf_load(b)));
    return (unsigned)vm_count(m); /* a scalar popcount keeps the vector ports free */
}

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

/* The particles that passed one packet's filter in this pass, in traversal
 * order, waiting for the kernel (structure of arrays, RBF_SURVIVORS_MAX + L
 * entries each: a compressed vector store may write L past the end). The
 * kernel then runs one flat loop over (row, survivor) jobs, so a particle's
 * row count is never a branch of its own: a packet adds ~400 particles of
 * 1-8 rows per pass, and a loop per particle mispredicted at each one's end. */
typedef struct RBF_FN(survivors) {
    float *x, *y, *z, *w;     /* position, kappa * value */
    float *a, *r2;            /* -log2(e) / 2r^2 and the support (per-particle radii only) */
    float *first, *last;      /* window rows the support may reach */
    float *cand;              /* candidate number (exact: < 2^24) */
    uint32_t *field;          /* multi-field scenes only */
    uint32_t *touched;        /* lane-samples the particle reached */
    int *job_row, *job_of;    /* RBF_JOBS_MAX + RBF_JOB_CHUNK entries each */
    int n;
} RBF_FN(survivors);

/* The leaf particles that passed the group's cylinder (all its packets), in
 * traversal order: each packet filters these instead of the leaves. */
typedef struct RBF_FN(candidates) {
    float *x, *y, *z, *w, *r;           /* r: per-particle radii only */
    uint32_t *field, *index;  /* multi-field or traced runs only */
    uint32_t *reached;        /* some packet's sample got the particle */
    int n;
} RBF_FN(candidates);

/* RBF_JOB_CHUNK job entries, stored as one (unaligned) vector. */
typedef int rbf_job_chunk __attribute__((vector_size(RBF_JOB_CHUNK * sizeof(int)), aligned(4)));

/* Lays out the survivor, job and candidate lists in scratch memory from `at`
 * (rbf_kernel_scratch_floats counts them), once per tile: the candidates'
 * `reached` flags start at 0 and every processing leaves them so. */
static void RBF_FN(lists_init)(RBF_FN(survivors) *sv, RBF_FN(candidates) *cd, float *at)
{
    const size_t n = RBF_SURVIVORS_MAX + 64, nj = RBF_JOBS_MAX + RBF_JOB_CHUNK + 64;
    const size_t nc = RBF_CANDIDATES_MAX + 64;
    float **fl[9] = {&sv->x,  &sv->y,     &sv->z,    &sv->w,   &sv->a,
                     &sv->r2, &sv->first, &sv->last, &sv->cand};
    for (int i = 0; i < 9; ++i, at += n)
        *fl[i] = at;
    uint32_t **u[2] = {&sv->field, &sv->touched};
    for (int i = 0; i < 2; ++i, at += n)
        *u[i] = (uint32_t *)(void *)at;
    sv->job_row = (int *)(void *)at;
    sv->job_of = (int *)(void *)(at + nj);
    at += 2 * nj;
    sv->n = 0;
    float **fc[5] = {&cd->x, &cd->y, &cd->z, &cd->w, &cd->r};
    for (int i = 0; i < 5; ++i, at += nc)
        *fc[i] = at;
    uint32_t **uc[3] = {&cd->field, &cd->index, &cd->reached};
    for (int i = 0; i < 3; ++i, at += nc)
        *uc[i] = (uint32_t *)(void *)at;
    memset(cd->reached, 0, RBF_CANDIDATES_MAX * sizeof *cd->reached);
    cd->n = 0;
}

/* Floats of scratch the group's windows take before the lists. */
static inline size_t RBF_FN(windows_floats)(const rbf_frame *f)
{
    return RBF_GROUP * (size_t)f->K * L * ((size_t)f->num_fields + 3);
}

/* Runs the kernel over jobs [0, nj): job j adds survivor job_of[j] to window
 * row job_row[j]. Within a lane-sample the particles still add in traversal
 * order, so images do not depend on how the work was batched. */
RBF_INLINE void RBF_FN(run_jobs)(const rbf_frame *f, const RBF_FN(window) *win,
                                 RBF_FN(survivors) *sv, int nj, rbf_counters *cnt,
                                 const int per_radius, const int multi_field, const int exp_mode)
{
    const float rc = f->p->radius_const;
    const float scale = f->table_scale;
    const vfloat a_const = vf_set1(-RBF_LOG2E / (2.0f * rc * rc));
    /* one radius: the bound of the scaled exponent (add_row) */
    const vfloat r2_const = vf_set1(-(scale * scale) * (f->sigma2_eff * rc * rc));
    const size_t field_stride = (size_t)f->K * L;
    /* local copies: the stores below could alias the structs' fields as far
     * as the compiler knows, which reloaded every pointer on every job */
    const RBF_FN(window) w = *win;
    float *const buf = win->buf;
    const int *const job_row = sv->job_row, *const job_of = sv->job_of;
    const float *const x = sv->x, *const y = sv->y, *const z = sv->z, *const wt = sv->w;
    const float *const a = sv->a, *const r2 = sv->r2;
    const uint32_t *const field = sv->field;
    uint32_t *const touched = sv->touched;
    const int count = f->count_work; /* the loop is unswitched on it */
    uint64_t evaluations = 0, rows_reached = 0;
    for (int j = 0; j < nj; ++j) {
        const int k = job_row[j], s = job_of[j];
        float *b = buf + (multi_field ? field[s] * field_stride : 0) + (size_t)k * L;
        const unsigned t = RBF_FN(add_row)(
            &w, b, k, vf_set1(x[s]), vf_set1(y[s]), vf_set1(z[s]),
            per_radius ? vf_set1(a[s]) : a_const, per_radius ? vf_set1(r2[s]) : r2_const,
            vf_set1(wt[s]), exp_mode, !per_radius);
        if (count) {
            touched[s] += t;
            evaluations += t;
            rows_reached += t != 0;
        }
    }
    cnt->evaluations += evaluations;
    cnt->rows_reached += rows_reached;
}

/* Adds every survivor to the packet's window buffer and empties the list. */
RBF_INLINE void RBF_FN(flush)(const rbf_frame *f, const RBF_FN(packet) *pk, RBF_FN(window) *win,
                              RBF_FN(survivors) *sv, RBF_FN(candidates) *cd, rbf_counters *cnt,
                              const int per_radius, const int multi_field, const int exp_mode)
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
    rbf_job_chunk ramp;
    for (int i = 0; i < RBF_JOB_CHUNK; ++i)
        ramp[i] = i;
    int nj = 0;
    uint64_t slots = 0;
    for (int s = 0; s < n; ++s) {
        const int k0 = (int)sv->first[s], k1 = (int)sv->last[s], c = k1 - k0 + 1;
        if (nj + c > RBF_JOBS_MAX) { /* rare: c <= K <= RBF_JOBS_MAX */
            RBF_FN(run_jobs)(f, win, sv, nj, cnt, per_radius, multi_field, exp_mode);
            nj = 0;
        }
        /* whole chunks (one vector store each) instead of exactly c entries */
        for (int q = 0; q < c; q += RBF_JOB_CHUNK) {
            *(rbf_job_chunk *)(void *)(sv->job_row + nj + q) = ramp + (k0 + q);
            *(rbf_job_chunk *)(void *)(sv->job_of + nj + q) = (rbf_job_chunk){0} + s;
        }
        nj += c;
        sv->touched[s] = 0;
        slots += (uint64_t)c * L;
    }
    RBF_FN(run_jobs)(f, win, sv, nj, cnt, per_radius, multi_field, exp_mode);
    win->filled_lo = lo;
    win->filled_hi = hi;
    if (f->count_work) {
        cnt->slots += slots;
        for (int s = 0; s < n; ++s)
            cd->reached[(int)sv->cand[s]] |= sv->touched[s] != 0;
    }
    sv->n = 0;
}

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
 * cmin = min d_l . cd over the lanes, a lane l has
 *   h_l >= hc - (r0 + (tb + R) r1)          (distance of p to the lane ray)
 *   |t_l - tc| <= r0 + |tc| (1 - cmin) + hc r1 = eps  (its closest approach)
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

/* A group of RBF_GROUP packets (2 x 2) that traverse the BVH and filter the
 * leaves together: a particle's support is some 15 pixels wide, so one 4x4
 * packet's traversal and leaf filter found nearly the same particles as its
 * neighbours'. Each packet then filters only the group's candidates. */
typedef struct RBF_FN(group) {
    RBF_FN(packet) pk[RBF_GROUP];
    RBF_FN(window) win[RBF_GROUP];
    vmask in_pass[RBF_GROUP];
    int any[RBF_GROUP];   /* the packet has lanes in this pass */
    rbf_cylinder cyl;     /* bounds every packet's active lanes */
    RBF_FN(survivors) sv;
    RBF_FN(candidates) cd;
} RBF_FN(group);

/* Each packet of the group filters the candidates against its own cylinder
 * (which also bounds each survivor's rows) and adds its survivors; then the
 * list is emptied (traced runs report the particles some packet reached). */
RBF_INLINE void RBF_FN(process_candidates)(const rbf_frame *f, RBF_FN(group) *grp,
                                           rbf_counters *cnt, const rbf_trace *trace,
                                           const int per_radius, const int multi_field,
                                           const int exp_mode)
{
    RBF_FN(candidates) *cd = &grp->cd;
    RBF_FN(survivors) *sv = &grp->sv;
    const int n = cd->n;
    const vfloat sigma_v = vf_set1(f->sigma * 1.0001f), rc = vf_set1(f->p->radius_const);
    const vfloat scale = vf_set1(f->table_scale); /* add_row's positions */
    for (int q = 0; q < RBF_GROUP; ++q) {
        if (!grp->any[q])
            continue;
        const rbf_cylinder cyl = grp->pk[q].cyl;
        RBF_FN(window) *win = &grp->win[q];
        for (int base = 0; base < n; base += L) {
            const vfloat x = vf_loadu(cd->x + base), y = vf_loadu(cd->y + base);
            const vfloat z = vf_loadu(cd->z + base);
            const vfloat r = per_radius ? vf_loadu(cd->r + base) : rc;
            const vfloat R = vf_mul(sigma_v, r);
            vfloat tc, h2, k0, k1;
            vmask keep = vm_and(vf_lt(vf_lane_index(), vf_set1((float)(n - base))),
                                RBF_FN(cylinder_test)(&cyl, x, y, z, R, &tc, &h2));
            if (!vm_any(keep))
                continue;
            keep = vm_and(keep, RBF_FN(cylinder_rows)(f, &cyl, win, tc, h2, R, &k0, &k1));
            if (!vm_any(keep))
                continue;
            if (sv->n + L > RBF_SURVIVORS_MAX)
                RBF_FN(flush)(f, &grp->pk[q], win, sv, cd, cnt, per_radius, multi_field, exp_mode);
            const int i = sv->n;
            vf_storeu(sv->x + i, vf_compress(keep, vf_mul(x, scale)));
            vf_storeu(sv->y + i, vf_compress(keep, vf_mul(y, scale)));
            vf_storeu(sv->z + i, vf_compress(keep, vf_mul(z, scale)));
            vf_storeu(sv->w + i, vf_compress(keep, vf_loadu(cd->w + base)));
            vf_storeu(sv->first + i, vf_compress(keep, k0));
            vf_storeu(sv->last + i, vf_compress(keep, k1));
            vf_storeu(sv->cand + i,
                      vf_compress(keep, vf_add(vf_set1((float)base), vf_lane_index())));
            if (per_radius) {
                /* the same expressions as run_jobs' constants for one radius */
                const vfloat a = vf_div(vf_set1(-RBF_LOG2E), vf_mul(vf_mul(vf_set1(2.0f), r), r));
                vf_storeu(sv->a + i, vf_compress(keep, a));
                vf_storeu(sv->r2 + i,
                          vf_compress(keep, vf_mul(vf_mul(vf_set1(f->sigma2_eff), r), r)));
            }
            if (multi_field) {
                int t = i;
                for (unsigned bits = vm_bits(keep); bits; bits &= bits - 1, ++t)
                    sv->field[t] = cd->field[base + __builtin_ctz(bits)];
            }
            sv->n = i + vm_count(keep);
        }
        RBF_FN(flush)(f, &grp->pk[q], win, sv, cd, cnt, per_radius, multi_field, exp_mode);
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

/* The compile-time variants (per-particle radius, several fields, exp mode),
 * in the order of their index per_radius * 4 + multi_field * 2 + exp_mode. */
#define RBF_VARIANTS(X) X(0, 0, 0) X(0, 0, 1) X(0, 1, 0) X(0, 1, 1) \
                        X(1, 0, 0) X(1, 0, 1) X(1, 1, 0) X(1, 1, 1)

/* Once or a few times per pass, so not inlined into the traversal loop
 * (whose registers it would share and spill): one function per variant. */
typedef void (*RBF_FN(process_fn))(const rbf_frame *, RBF_FN(group) *, rbf_counters *,
                                   const rbf_trace *);
#define RBF_PROCESS_VARIANT(pr, mf, em)                                                           \
    static __attribute__((noinline)) void RBF_FN(process_##pr##mf##em)(                          \
        const rbf_frame *f, RBF_FN(group) *grp, rbf_counters *cnt, const rbf_trace *trace)       \
    {                                                                                             \
        RBF_FN(process_candidates)(f, grp, cnt, trace, pr, mf, em);                               \
    }
RBF_VARIANTS(RBF_PROCESS_VARIANT)
#define RBF_PROCESS_NAME(pr, mf, em) RBF_FN(process_##pr##mf##em),
static const RBF_FN(process_fn) RBF_FN(process_variants)[8] = {RBF_VARIANTS(RBF_PROCESS_NAME)};

RBF_INLINE void RBF_FN(process)(const rbf_frame *f, RBF_FN(group) *grp, rbf_counters *cnt,
                                const rbf_trace *trace, const int per_radius,
                                const int multi_field, const int exp_mode)
{
    /* a constant index into a constant table: folds to a direct call */
    RBF_FN(process_variants)[per_radius * 4 + multi_field * 2 + exp_mode](f, grp, cnt, trace);
}

/* Filters the particles of one leaf, RBF_LANES at a time (SIMD across
 * particles), against the group's cylinder; those that may reach some ray
 * of the group join the candidates (processed when the list is full). */
RBF_INLINE void RBF_FN(collect_leaf)(const rbf_frame *f, const rbf_bvh_node *leaf,
                                     RBF_FN(group) *grp, rbf_counters *cnt,
                                     const rbf_trace *trace, const int per_radius,
                                     const int multi_field, const int exp_mode)
{
    const rbf_particles *p = f->p;
    RBF_FN(candidates) *cd = &grp->cd;
    const rbf_cylinder cyl = grp->cyl;
    const vfloat sigma_v = vf_set1(f->sigma * 1.0001f), rc = vf_set1(p->radius_const);
    const vfloat kappa = vf_set1(f->kappa), value_c = vf_set1(p->value_const), zero = vf_set1(0.0f);
    const uint32_t end = leaf->index + leaf->count;
    for (uint32_t base = leaf->index; base < end; base += L) {
        const vfloat x = vf_loadu(p->x + base), y = vf_loadu(p->y + base), z = vf_loadu(p->z + base);
        const vfloat r = per_radius ? vf_loadu(p->radius + base) : rc;
        vfloat tc, h2;
        /* most particles of a leaf miss the cylinder */
        vmask m = vm_and(vf_lt(vf_lane_index(), vf_set1((float)(end - base))),
                         RBF_FN(cylinder_test)(&cyl, x, y, z, vf_mul(sigma_v, r), &tc, &h2));
        if (!vm_any(m))
            continue;
        const vfloat w = vf_mul(kappa, p->value ? vf_loadu(p->value + base) : value_c);
        m = vm_and(m, vm_or(vf_lt(w, zero), vf_gt(w, zero))); /* w = 0 adds exactly nothing */
        if (!vm_any(m))
            continue;
        if (cd->n + L > RBF_CANDIDATES_MAX)
            RBF_FN(process)(f, grp, cnt, trace, per_radius, multi_field, exp_mode);
        const int i = cd->n;
        vf_storeu(cd->x + i, vf_compress(m, x));
        vf_storeu(cd->y + i, vf_compress(m, y));
        vf_storeu(cd->z + i, vf_compress(m, z));
        vf_storeu(cd->w + i, vf_compress(m, w));
        if (per_radius)
            vf_storeu(cd->r + i, vf_compress(m, r));
        if (multi_field || trace) {
            int t = i;
            for (unsigned bits = vm_bits(m); bits; bits &= bits - 1, ++t) {
                const uint32_t j = base + (uint32_t)__builtin_ctz(bits);
                cd->field[t] = multi_field && p->field ? p->field[j] : 0;
                cd->index[t] = j;
            }
        }
        cd->n = i + vm_count(m);
    }
}

/* One traversal of the BVH by the group for the current window: a node is
 * entered when its grown box meets some active lane of some packet. */
RBF_INLINE void RBF_FN(traverse)(const rbf_frame *f, RBF_FN(group) *grp, rbf_counters *cnt,
                                 const rbf_trace *trace, const int per_radius,
                                 const int multi_field, const int exp_mode)
{
    const float sigma = f->sigma;
    const rbf_bvh_node *nodes = f->nodes;
    uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const uint32_t ni = stack[--top];
        const rbf_bvh_node *nd = &nodes[ni];
        const float g = sigma * nd->max_radius;
        const vfloat lx = vf_set1(nd->lo[0] - g), hx = vf_set1(nd->hi[0] + g);
        const vfloat ly = vf_set1(nd->lo[1] - g), hy = vf_set1(nd->hi[1] + g);
        const vfloat lz = vf_set1(nd->lo[2] - g), hz = vf_set1(nd->hi[2] + g);
        int hit = 0;
        for (int q = 0; q < RBF_GROUP && !hit; ++q) {
            if (!grp->any[q])
                continue;
            const RBF_FN(packet) *pk = &grp->pk[q];
            const vfloat ox = vf_load(pk->ox), oy = vf_load(pk->oy), oz = vf_load(pk->oz);
            const vfloat ix = vf_load(pk->ix), iy = vf_load(pk->iy), iz = vf_load(pk->iz);
            const vfloat t0x = vf_mul(vf_sub(lx, ox), ix), t1x = vf_mul(vf_sub(hx, ox), ix);
            const vfloat t0y = vf_mul(vf_sub(ly, oy), iy), t1y = vf_mul(vf_sub(hy, oy), iy);
            const vfloat t0z = vf_mul(vf_sub(lz, oz), iz), t1z = vf_mul(vf_sub(hz, oz), iz);
            const vfloat tn = vf_max(vf_max(vf_min(t0x, t1x), vf_min(t0y, t1y)),
                                     vf_max(vf_min(t0z, t1z), vf_load(pk->tlo)));
            const vfloat tf = vf_min(vf_min(vf_max(t0x, t1x), vf_max(t0y, t1y)),
                                     vf_min(vf_max(t0z, t1z), vf_load(pk->thi)));
            hit = vm_any(vf_le(tn, tf));
        }
        if (!hit)
            continue;
        ++cnt->nodes;
        if (trace && trace->node)
            trace->node(trace->user, ni);
        if (nd->count) {
            RBF_FN(collect_leaf)(f, nd, grp, cnt, trace, per_radius, multi_field, exp_mode);
        } else {
            /* Fixed order (first child first) keeps every lane's sum in the same
             * order whatever the packet, tile or thread. */
            stack[top++] = nd->index;
            stack[top++] = ni + 1;
        }
    }
    RBF_FN(process)(f, grp, cnt, trace, per_radius, multi_field, exp_mode);
}

/* Exact piecewise-linear classification of v by one table: small tables
 * (the common case) as a sum of ramps, others by a segment search and gathers. */
RBF_INLINE void RBF_FN(classify)(const rbf_tfn_table *t, vfloat v, vfloat rgba[4])
{
    const vfloat x0 = vf_set1(t->x_first);
    const vfloat vc = vf_min(vf_max(v, x0), vf_set1(t->x_last));
    if (t->num_points <= RBF_TFN_RAMPS_MAX) {
        const vfloat from = vf_sub(vc, x0);
        for (int ch = 0; ch < 4; ++ch)
            rgba[ch] = vf_fma(from, vf_set1(t->slope[ch][0]), vf_set1(t->c[ch][0]));
        for (int j = 1; j + 1 < t->num_points; ++j) {
            const vfloat ramp = vf_max(vf_sub(vc, vf_set1(t->x[j])), vf_set1(0.0f));
            for (int ch = 0; ch < 4; ++ch)
                rgba[ch] = vf_fma(ramp, vf_set1(t->kink[ch][j]), rgba[ch]);
        }
        return;
    }
    const vfloat cell = vf_min(vf_floor(vf_mul(vf_sub(vc, x0), vf_set1(t->inv_cell))),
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

/* Integrates the window front to back; returns the lanes still alive.
 * Blending keeps the transmittance T = 1 - A and multiplies it by each
 * sample's exp(-tau dt): the same sums as DESIGN.md's C += (1 - A) alpha c,
 * A += (1 - A) alpha, but T stays accurate relative to itself as the ray
 * turns opaque, where 1 - A would cancel. */
RBF_INLINE vmask RBF_FN(integrate)(const rbf_frame *f, const RBF_FN(packet) *pk,
                                   const RBF_FN(window) *win, int row_lo, int row_hi,
                                   const float *buf, vmask alive, vfloat C[3], vfloat *T,
                                   rbf_counters *cnt, const int multi_field)
{
    const vfloat plo = vf_load(pk->plo), phi = vf_load(pk->phi);
    const vfloat dt = vf_set1(f->dt), neg_log2e = vf_set1(-RBF_LOG2E), one = vf_set1(1.0f);
    /* A >= alpha_ext  <=>  T <= 1 - alpha_ext (alpha_ext = 1: never, T > 0) */
    const vfloat t_ext = vf_set1(1.0f - f->alpha_ext);
    const size_t field_stride = (size_t)f->K * L;
    for (int row = row_lo; row <= row_hi; ++row) {
        const vfloat kf = vf_set1((float)(win->kw + row));
        const vmask act = vm_and(alive, vm_and(vf_ge(kf, plo), vf_lt(kf, phi)));
        if (!vm_any(act))
            continue;
        if (f->transparent_at_zero) {
            /* a row where every field holds 0 on every active lane changes
             * nothing (A(0) = 0: weight 0, C and T kept bit for bit); such rows
             * lie between the ones particles filled (a fifth of the blended
             * rows on clustered1m) */
            const vfloat zero = vf_set1(0.0f);
            vmask nonzero = vf_lt(zero, zero);
            for (int m = 0; m < (multi_field ? f->num_fields : 1); ++m) {
                const vfloat v = vf_load(buf + m * field_stride + (size_t)row * L);
                nonzero = vm_or(nonzero, vm_andnot(act, vm_and(vf_le(v, zero), vf_ge(v, zero))));
            }
            if (!vm_any(nonzero)) {
                cnt->samples += (uint64_t)vm_count(act);
                continue;
            }
        }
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

/* Lane-samples of the lanes in `lanes` with indices in [a, b) within their
 * pass ranges [plo, phi). */
RBF_INLINE uint64_t RBF_FN(lane_rows)(vmask lanes, vfloat plo, vfloat phi, int a, int b)
{
    const vfloat n = vf_sub(vf_min(phi, vf_set1((float)b)), vf_max(plo, vf_set1((float)a)));
    return (uint64_t)vf_hsum(vf_select(lanes, vf_max(n, vf_set1(0.0f)), vf_set1(0.0f)));
}

/* The bounding cylinder of the active lanes (in_pass[q]) of packets
 * pk[0..n) for this pass (scalar: once per pass): central ray = mean of the
 * lanes' rays; every one stays within R0 + t R1 of it, R0 = max |o_l - co|,
 * R1 = max |d_l - cd|, for t <= tb. */
static void RBF_FN(bound_pass)(const RBF_FN(packet) *pk, const vmask *in_pass, int n,
                               rbf_cylinder *cyl)
{
    /* in float SIMD (it runs once per packet and pass: in scalar double it
     * took 5% of a frame); the rounding is inside the margins below */
    const vfloat zero = vf_set1(0.0f), big = vf_set1(RBF_BIG);
    vfloat so[3] = {zero, zero, zero}, sd[3] = {zero, zero, zero};
    float ta = RBF_BIG, tb = -RBF_BIG;
    int count = 0;
    for (int q = 0; q < n; ++q) {
        const vmask m = in_pass[q];
        const RBF_FN(packet) *p = &pk[q];
        so[0] = vf_add(so[0], vf_select(m, vf_load(p->ox), zero));
        so[1] = vf_add(so[1], vf_select(m, vf_load(p->oy), zero));
        so[2] = vf_add(so[2], vf_select(m, vf_load(p->oz), zero));
        sd[0] = vf_add(sd[0], vf_select(m, vf_load(p->dx), zero));
        sd[1] = vf_add(sd[1], vf_select(m, vf_load(p->dy), zero));
        sd[2] = vf_add(sd[2], vf_select(m, vf_load(p->dz), zero));
        const float lo = vf_hmin(vf_select(m, vf_load(p->tlo), big));
        const float hi = vf_hmax(vf_select(m, vf_load(p->thi), vf_sub(zero, big)));
        ta = lo < ta ? lo : ta;
        tb = hi > tb ? hi : tb;
        count += vm_count(m);
    }
    float d[3];
    double scale = 1.0;
    for (int a = 0; a < 3; ++a) {
        cyl->co[a] = vf_hsum(so[a]) / (float)count;
        d[a] = vf_hsum(sd[a]);
        scale += fabs(cyl->co[a]);
    }
    const float dl = sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int a = 0; a < 3; ++a)
        cyl->cd[a] = d[a] / dl;
    const vfloat cox = vf_set1(cyl->co[0]), coy = vf_set1(cyl->co[1]), coz = vf_set1(cyl->co[2]);
    const vfloat cdx = vf_set1(cyl->cd[0]), cdy = vf_set1(cyl->cd[1]), cdz = vf_set1(cyl->cd[2]);
    vfloat r0v = zero, r1v = zero, cminv = vf_set1(1.0f);
    for (int q = 0; q < n; ++q) {
        const vmask m = in_pass[q];
        const RBF_FN(packet) *p = &pk[q];
        const vfloat dx = vf_load(p->dx), dy = vf_load(p->dy), dz = vf_load(p->dz);
        const vfloat ex = vf_sub(vf_load(p->ox), cox), ey = vf_sub(vf_load(p->oy), coy);
        const vfloat ez = vf_sub(vf_load(p->oz), coz);
        const vfloat fx = vf_sub(dx, cdx), fy = vf_sub(dy, cdy), fz = vf_sub(dz, cdz);
        const vfloat o2 = vf_fma(ex, ex, vf_fma(ey, ey, vf_mul(ez, ez)));
        const vfloat d2 = vf_fma(fx, fx, vf_fma(fy, fy, vf_mul(fz, fz)));
        const vfloat c = vf_fma(dx, cdx, vf_fma(dy, cdy, vf_mul(dz, cdz)));
        r0v = vf_max(r0v, vf_select(m, o2, zero));
        r1v = vf_max(r1v, vf_select(m, d2, zero));
        cminv = vf_min(cminv, vf_select(m, c, vf_set1(1.0f)));
    }
    const double r0 = sqrt((double)vf_hmax(r0v)), r1 = sqrt((double)vf_hmax(r1v));
    const double cmin = vf_hmin(cminv);
    cyl->ta = ta;
    cyl->tb = tb;
    /* margins: relative on the geometric terms, absolute for float rounding of
     * this bound's and the filter's arithmetic at distances up to |co| + tb */
    cyl->r0 = (float)(r0 * 1.0001 + 2e-6 * (scale + fabs(tb)));
    cyl->r1 = (float)(r1 * 1.0001 + 1e-6);
    cyl->slack = (float)((1.0 - cmin) * 1.0001 + 1e-6);
    cyl->spread = (float)((r0 + r1 * tb) * 1.0001 + 2e-6 * (scale + fabs(tb)));
}

/* Pixel (i, j) of lane l of packet q of the group at (gx, gy). */
#define RBF_GROUP_PX(gx, q, l) ((gx) + ((q) & 1) * RBF_PACKET_W + (l) % RBF_PACKET_W)
#define RBF_GROUP_PY(gy, q, l) ((gy) + ((q) >> 1) * RBF_PACKET_H + (l) / RBF_PACKET_W)

/* Sets up packet q's rays (live lanes: klo < khi). It returns nothing and
 * takes no vector: the compiler then clears the upper vector state before
 * calling it, and the shared scalar (SSE-encoded) ray set-up it calls does not
 * run with dirty upper registers: transition stalls there cost AVX2 a seventh
 * of a clustered1m frame when this returned a vmask. */
static void RBF_FN(setup_packet)(const rbf_frame *f, RBF_FN(packet) *pk, int gx, int gy, int q,
                                  int x1, int y1)
{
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
    }
}

/* Renders the group of 2 x 2 packets at pixel (gx, gy), pixels beyond
 * (x1, y1) excluded; its windows in scratch (windows_floats), the lists as
 * lists_init laid them out after them. */
RBF_INLINE void RBF_FN(render_group)(const rbf_frame *f, int gx, int gy, int x1, int y1,
                                     float *scratch, const RBF_FN(survivors) *sv,
                                     const RBF_FN(candidates) *cd, rbf_counters *cnt,
                                     const rbf_trace *trace, const int per_radius,
                                     const int multi_field, const int exp_mode)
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
        alive[q] = vf_lt(vf_load(pk->klo), vf_load(pk->khi));
        C[q][0] = C[q][1] = C[q][2] = vf_set1(0.0f);
        T[q] = vf_set1(1.0f);
        grp.win[q].buf = at;
        grp.win[q].x = at + KL * (size_t)f->num_fields;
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
    for (int kw = kstart; kw < kend; kw += f->K) {
        int any = 0;
        for (int q = 0; q < RBF_GROUP; ++q) {
            RBF_FN(packet) *pk = &grp.pk[q];
            const vfloat plo = vf_max(vf_load(pk->klo), vf_set1((float)kw));
            const vfloat phi = vf_min(vf_load(pk->khi), vf_set1((float)(kw + f->K)));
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
            trace->pass(trace->user, kw, f->K, RBF_GROUP * L, rays, active);
        }
        RBF_FN(bound_pass)(grp.pk, grp.in_pass, RBF_GROUP, &grp.cyl);
        RBF_FN(traverse)(f, &grp, cnt, trace, per_radius, multi_field, exp_mode);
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
                cnt->samples += RBF_FN(lane_rows)(alive[q], plo, phi, kw + win->lo,
                                                  kw + win->filled_lo);
                alive[q] = RBF_FN(integrate)(f, pk, win, win->filled_lo, win->filled_hi, win->buf,
                                             alive[q], C[q], &T[q], cnt, multi_field);
                cnt->samples += RBF_FN(lane_rows)(alive[q], plo, phi, kw + win->filled_hi + 1,
                                                  kw + win->hi + 1);
            } else {
                /* rows no particle came to hold zeros */
                if (win->table_lo > win->table_hi) {
                    RBF_FN(clear_rows)(win, f->K, f->num_fields, win->lo, win->hi);
                } else {
                    RBF_FN(clear_rows)(win, f->K, f->num_fields, win->lo, win->table_lo - 1);
                    RBF_FN(clear_rows)(win, f->K, f->num_fields, win->table_hi + 1, win->hi);
                }
                alive[q] = RBF_FN(integrate)(f, pk, win, win->lo, win->hi, win->buf, alive[q],
                                             C[q], &T[q], cnt, multi_field);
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

#define RBF_TILE_VARIANT(per_radius, multi_field, exp_mode)                                       \
    static void RBF_FN(tile_##per_radius##multi_field##exp_mode)(                                 \
        const rbf_frame *f, int x0, int y0, int x1, int y1, float *buf, rbf_counters *cnt,        \
        const rbf_trace *trace)                                                                   \
    {                                                                                             \
        RBF_FN(survivors) sv;                                                                     \
        RBF_FN(candidates) cd;                                                                    \
        RBF_FN(lists_init)(&sv, &cd, buf + RBF_FN(windows_floats)(f));                            \
        for (int py = y0; py < y1; py += 2 * RBF_PACKET_H)                                        \
            for (int px = x0; px < x1; px += 2 * RBF_PACKET_W)                                    \
                RBF_FN(render_group)(f, px, py, x1, y1, buf, &sv, &cd, cnt, trace, per_radius,    \
                                     multi_field, exp_mode);                                      \
    }
/* exp_mode: 0 accurate, 1 fast (the values of rbf_exp_mode) */
RBF_VARIANTS(RBF_TILE_VARIANT)
#define RBF_TILE_NAME(pr, mf, em) RBF_FN(tile_##pr##mf##em),

/* Entry point: picks the leanest variant the scene allows, then renders. */
static void RBF_FN(render_tile)(const rbf_frame *f, int x0, int y0, int x1, int y1, float *buf,
                                rbf_counters *cnt, const rbf_trace *trace)
{
    static const rbf_tile_fn variants[8] = {RBF_VARIANTS(RBF_TILE_NAME)};
    const int idx = (f->p->radius != NULL) * 4 + (f->num_fields > 1) * 2 + f->exp_mode;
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

/* The renderer's inner loop (add_row) on synthetic particles, one at a time,
 * into an L1-resident block: lanes are parallel rays 0.05 apart along z,
 * each particle's support covers every row of some lanes. */
static uint64_t RBF_FN(kernel_block)(float *block, int rows, int particles, int exp_mode)
{
    enum { MAX_ROWS = 64 };
    static __thread float wx[MAX_ROWS * L] __attribute__((aligned(64))),
        wy[MAX_ROWS * L] __attribute__((aligned(64))), wz[MAX_ROWS * L] __attribute__((aligned(64)));
    const float dt = 0.5f;
    rows = rows > MAX_ROWS ? MAX_ROWS : rows;
    for (int l = 0; l < L; ++l)
        for (int k = 0; k < rows; ++k) {
            wx[k * L + l] = 0.05f * (float)(l % 4);
            wy[k * L + l] = 0.05f * (float)(l / 4);
            wz[k * L + l] = ((float)k + 0.5f) * dt;
        }
    const RBF_FN(window) win = {.x = wx, .y = wy, .z = wz, .buf = block, .table_lo = 0,
                                .table_hi = rows - 1, .kw = 0, .lo = 0, .hi = rows - 1,
                                .filled_lo = 0, .filled_hi = rows - 1};
    unsigned touched = 0;
    for (int i = 0; i < particles; ++i) {
        const float r = 0.5f * rows * dt / 4.0f * (1.0f + 0.001f * (float)(i & 15));
        const vfloat px = vf_set1(0.1f), py = vf_set1(0.05f);
        const vfloat pz = vf_set1(0.5f * rows * dt + 0.01f * (float)(i & 31));
        const vfloat va = vf_set1(-RBF_LOG2E / (2.0f * r * r)), R2 = vf_set1(4.0f * r * r);
        const vfloat vw = vf_set1(1.0f + (float)(i & 7));
        for (int k = 0; k < rows; ++k)
            touched += RBF_FN(add_row)(&win, block + (size_t)k * L, k, px, py, pz, va, R2, vw,
                                       exp_mode, 0);
    }
    return (uint64_t)rows * (uint64_t)particles * L + (touched == 0); /* keep the count live */
}

const rbf_backend RBF_CAT(rbf_backend, RBF_ISA_SUFFIX) = {
    RBF_ISA_ENUM, RBF_LANES, RBF_PACKET_W, RBF_PACKET_H, RBF_FN(render_tile),
    RBF_FN(exp2_array), RBF_FN(kernel_block),
};

#undef L
