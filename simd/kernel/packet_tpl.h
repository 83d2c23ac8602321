/* Packets: one ray per lane (set up by the shared scalar code so that every
 * backend samples the same points) and the bounding cylinder of a set of
 * packets' active lanes over one pass, which the filters test against. */
#ifndef RBF_KERNEL_PACKET_TPL_H
#define RBF_KERNEL_PACKET_TPL_H

/* A bound of a set of rays over one pass: every active ray over [ta, tb]
 * lies within `spread` of the central ray co + t cd (plus rounding margin);
 * r0 (there: a0 + r0 r1), r1, slack as in cylinder_rows. */
typedef struct rbf_cylinder {
    float co[3], cd[3], ta, tb, spread, r0, r1, slack;
} rbf_cylinder;

typedef struct RBF_FN(packet) {
    /* lane rays */
    float ox[L], oy[L], oz[L], dx[L], dy[L], dz[L], ix[L], iy[L], iz[L];
    float klo[L], khi[L];
    /* sample positions (rbf_ray): base_hi, base_lo, step_hi, step_lo, each x y z */
    float pos[4][3][L];
    /* this pass: sample indices [plo, phi) and their t extent [tlo, thi] */
    float plo[L], phi[L], tlo[L], thi[L];
    /* the first sphere hit (sphere_tpl.h): t (RBF_BIG: none), centre, radius, colour */
    float sph_t[L], sph_x[L], sph_y[L], sph_z[L], sph_r[L], sph_c[3][L];
    /* rbf_render_brick: the lane's t interval in the brick (rays_tpl.h, clip_to_brick) */
    float brick_tin[L], brick_tout[L];
    float out[5][L];
    float st_s[L], st_w[L], st_n[L]; /* adaptive steps: interval start, width, sample row */
    rbf_ray rays[L];
    int active[L];
    rbf_cylinder cyl; /* last, so every array above stays vector-aligned */
} __attribute__((aligned(64))) RBF_FN(packet);

/* Pixel (i, j) of lane l of packet q of the group at (gx, gy). */
#define RBF_GROUP_PX(gx, q, l) ((gx) + ((q) & 1) * RBF_PACKET_W + (l) % RBF_PACKET_W)
#define RBF_GROUP_PY(gy, q, l) ((gy) + ((q) >> 1) * RBF_PACKET_H + (l) / RBF_PACKET_W)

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
    vfloat r0v = zero, r1v = zero, cminv = vf_set1(1.0f), axv = zero;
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
        const vfloat ax = vf_fma(ex, cdx, vf_fma(ey, cdy, vf_mul(ez, cdz)));
        axv = vf_max(axv, vf_select(m, vf_max(ax, vf_sub(zero, ax)), zero));
        r0v = vf_max(r0v, vf_select(m, o2, zero));
        r1v = vf_max(r1v, vf_select(m, d2, zero));
        cminv = vf_min(cminv, vf_select(m, c, vf_set1(1.0f)));
    }
    const double r0 = sqrt((double)vf_hmax(r0v)), r1 = sqrt((double)vf_hmax(r1v));
    const double cmin = vf_hmin(cminv), axial = vf_hmax(axv);
    cyl->ta = ta;
    cyl->tb = tb;
    /* margins: relative on the geometric terms, absolute for float rounding of
     * this bound's and the filter's arithmetic at distances up to |co| + tb */
    cyl->r0 = (float)((axial + r0 * r1) * 1.0001 + 2e-6 * (scale + fabs(tb)));
    cyl->r1 = (float)(r1 * 1.0001 + 1e-6);
    cyl->slack = (float)((1.0 - cmin) * 1.0001 + 1e-6);
    cyl->spread = (float)((r0 + r1 * tb) * 1.0001 + 2e-6 * (scale + fabs(tb)));
}

#endif
