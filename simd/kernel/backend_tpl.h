/* What the backend exports besides its tiles: exp2 over arrays and the bare
 * kernel block (tests, rbfbench's ceiling), and the rbf_backend record. */
#ifndef RBF_KERNEL_BACKEND_TPL_H
#define RBF_KERNEL_BACKEND_TPL_H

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
    /* on the stack (12 KB at 16 lanes): thread-local tables made the PIC
     * library call __tls_get_addr, with a vzeroupper, on every row, which
     * the renderer's rows never pay (the ceiling came out 15-20% low) */
    float wx[MAX_ROWS * L] __attribute__((aligned(64))), wy[MAX_ROWS * L] __attribute__((aligned(64))),
        wz[MAX_ROWS * L] __attribute__((aligned(64)));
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
                                       vw, vw, 0, vf_set1(0.0f), 0, exp_mode, 0, 0, 0);
    }
    return (uint64_t)rows * (uint64_t)particles * L + (touched == 0); /* keep the count live */
}

static void RBF_FN(packet_rays)(const rbf_frame *f, int gx, int gy, int x1, int y1, rbf_ray *rays)
{
    RBF_FN(packet) pk;
    RBF_FN(setup_packet)(f, &pk, gx, gy, 0, x1, y1);
    RBF_FN(record_rays)(&pk);
    memcpy(rays, pk.rays, sizeof pk.rays);
}

#define RBF_TILE_NAME(v) RBF_FN(tile_##v),
#define RBF_PROJECTION_NAME(v) RBF_FN(project_##v),
const rbf_backend RBF_CAT(rbf_backend, RBF_ISA_SUFFIX) = {
    RBF_ISA_ENUM, RBF_LANES, RBF_PACKET_W, RBF_PACKET_H, {RBF_VARIANTS(RBF_TILE_NAME)},
    RBF_FN(exp2_array), RBF_FN(kernel_block), RBF_FN(sphere_hits), RBF_FN(packet_rays),
    RBF_FN(erf_array), {RBF_PROJECTION_VARIANTS(RBF_PROJECTION_NAME)},
};

#endif
