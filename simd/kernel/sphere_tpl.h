/* Opaque spheres: each lane's first hit (at or after the eye) with the
 * spheres of radius sphere_scale * r_i, found by the packet traversing the
 * same BVH as the volume (a node's centre box grown by sphere_scale times its
 * largest radius). The hit ends the lane's samples before it (t_k < t_hit,
 * set before the window loop) and its shaded colour is composited behind the
 * volume in front of it (group_tpl.h). Off (f->spheres = 0), none of this
 * runs: one test per group, no variant. */
#ifndef RBF_KERNEL_SPHERE_TPL_H
#define RBF_KERNEL_SPHERE_TPL_H

/* Finds packet pk's first sphere hits into pk->sph_* (sph_t = RBF_BIG where
 * a lane hits none). Roots are taken in the stable form t = b -+ sqrt(R^2 -
 * h^2), h the ray's closest approach to the centre; the nearer root at or
 * after the eye, else the farther (a ray starting inside a sphere sees its
 * inside). */
static void RBF_FN(sphere_search)(const rbf_frame *f, RBF_FN(packet) *pk)
{
    const rbf_particles *p = f->p;
    const rbf_bvh_node *nodes = f->nodes;
    const float s = f->sphere_scale;
    const vfloat ox = vf_load(pk->ox), oy = vf_load(pk->oy), oz = vf_load(pk->oz);
    const vfloat dx = vf_load(pk->dx), dy = vf_load(pk->dy), dz = vf_load(pk->dz);
    const vfloat ix = vf_load(pk->ix), iy = vf_load(pk->iy), iz = vf_load(pk->iz);
    const vfloat tmin = vf_set1(f->sphere_tmin), zero = vf_set1(0.0f);
    vfloat t = vf_set1(RBF_BIG), hx = zero, hy = zero, hz = zero, hr = vf_set1(1.0f);
    vfloat c0 = zero, c1 = zero, c2 = zero;
    uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const uint32_t ni = stack[--top];
        const rbf_bvh_node *nd = &nodes[ni];
        const float g = s * nd->max_radius;
        const vfloat t0x = vf_mul(vf_sub(vf_set1(nd->lo[0] - g), ox), ix);
        const vfloat t1x = vf_mul(vf_sub(vf_set1(nd->hi[0] + g), ox), ix);
        const vfloat t0y = vf_mul(vf_sub(vf_set1(nd->lo[1] - g), oy), iy);
        const vfloat t1y = vf_mul(vf_sub(vf_set1(nd->hi[1] + g), oy), iy);
        const vfloat t0z = vf_mul(vf_sub(vf_set1(nd->lo[2] - g), oz), iz);
        const vfloat t1z = vf_mul(vf_sub(vf_set1(nd->hi[2] + g), oz), iz);
        const vfloat tn = vf_max(vf_max(vf_min(t0x, t1x), vf_min(t0y, t1y)),
                                 vf_max(vf_min(t0z, t1z), tmin));
        const vfloat tf = vf_min(vf_min(vf_max(t0x, t1x), vf_max(t0y, t1y)),
                                 vf_min(vf_max(t0z, t1z), t));
        if (!vm_any(vf_le(tn, tf)))
            continue;
        if (!nd->count) {
            /* nearer child first (along the packet's first ray), so that the
             * lanes' best hits shrink early and prune the farther subtrees */
            const rbf_bvh_node *a = &nodes[ni + 1], *c = &nodes[nd->index];
            const float da = (a->lo[0] + a->hi[0]) * pk->dx[0] + (a->lo[1] + a->hi[1]) * pk->dy[0] +
                             (a->lo[2] + a->hi[2]) * pk->dz[0];
            const float dc = (c->lo[0] + c->hi[0]) * pk->dx[0] + (c->lo[1] + c->hi[1]) * pk->dy[0] +
                             (c->lo[2] + c->hi[2]) * pk->dz[0];
            stack[top++] = da <= dc ? nd->index : ni + 1;
            stack[top++] = da <= dc ? ni + 1 : nd->index;
            continue;
        }
        for (uint32_t i = nd->index; i < nd->index + nd->count; ++i) {
            const uint32_t m = p->field ? p->field[i] : 0;
            if (m >= 64 || !(f->sphere_fields >> m & 1u))
                continue;
            const float R = s * (p->radius ? p->radius[i] : p->radius_const);
            const vfloat px = vf_set1(p->x[i]), py = vf_set1(p->y[i]), pz = vf_set1(p->z[i]);
            const vfloat qx = vf_sub(px, ox), qy = vf_sub(py, oy), qz = vf_sub(pz, oz);
            const vfloat b = vf_fma(qx, dx, vf_fma(qy, dy, vf_mul(qz, dz)));
            const vfloat ex = vf_fnma(b, dx, qx), ey = vf_fnma(b, dy, qy), ez = vf_fnma(b, dz, qz);
            const vfloat disc = vf_sub(vf_set1(R * R), vf_fma(ex, ex, vf_fma(ey, ey, vf_mul(ez, ez))));
            const vfloat sq = vf_sqrt(vf_max(disc, zero));
            const vfloat near = vf_sub(b, sq), far = vf_add(b, sq);
            const vfloat th = vf_select(vf_ge(near, tmin), near, far);
            const vmask m_hit = vm_and(vm_and(vf_ge(disc, zero), vf_ge(th, tmin)), vf_lt(th, t));
            if (!vm_any(m_hit))
                continue;
            t = vf_select(m_hit, th, t);
            hx = vf_select(m_hit, px, hx), hy = vf_select(m_hit, py, hy), hz = vf_select(m_hit, pz, hz);
            hr = vf_select(m_hit, vf_set1(R), hr);
            c0 = vf_select(m_hit, vf_set1(f->sphere_rgb[m][0]), c0);
            c1 = vf_select(m_hit, vf_set1(f->sphere_rgb[m][1]), c1);
            c2 = vf_select(m_hit, vf_set1(f->sphere_rgb[m][2]), c2);
        }
    }
    vf_store(pk->sph_t, t);
    vf_store(pk->sph_x, hx), vf_store(pk->sph_y, hy), vf_store(pk->sph_z, hz);
    vf_store(pk->sph_r, hr);
    vf_store(pk->sph_c[0], c0), vf_store(pk->sph_c[1], c1), vf_store(pk->sph_c[2], c2);
}

/* Ends each lane's samples before its sphere hit: sample k is taken iff
 * (k + 1/2) dt < t_hit, i.e. k < ceil(t_hit / dt - 1/2). */
static void RBF_FN(clip_at_spheres)(const rbf_frame *f, RBF_FN(packet) *pk)
{
    RBF_FN(sphere_search)(f, pk);
    const vfloat t = vf_load(pk->sph_t);
    const vmask hit = vf_lt(t, vf_set1(0.5f * RBF_BIG));
    const vfloat kc = vf_ceil(vf_sub(vf_mul(t, vf_set1(f->inv_dt)), vf_set1(0.5f)));
    vf_store(pk->khi, vf_select(hit, vf_min(vf_load(pk->khi), kc), vf_load(pk->khi)));
    for (int l = 0; l < L; ++l)
        pk->rays[l].khi = pk->khi[l];
}

/* Composites each hit lane's shaded sphere behind what the volume left:
 * C += T c_lit, T = 0, with Blinn-Phong of the sphere's colour at its normal
 * (the frame's light, ambient, diffuse, specular and shininess). */
RBF_INLINE void RBF_FN(composite_spheres)(const rbf_frame *f, const RBF_FN(packet) *pk,
                                          vfloat C[3], vfloat *T)
{
    const vfloat t = vf_load(pk->sph_t);
    const vmask hit = vf_lt(t, vf_set1(0.5f * RBF_BIG));
    if (!vm_any(hit))
        return;
    const vfloat dx = vf_load(pk->dx), dy = vf_load(pk->dy), dz = vf_load(pk->dz);
    const vfloat inv_r = vf_div(vf_set1(1.0f), vf_load(pk->sph_r));
    const vfloat nx = vf_mul(vf_sub(vf_fma(t, dx, vf_load(pk->ox)), vf_load(pk->sph_x)), inv_r);
    const vfloat ny = vf_mul(vf_sub(vf_fma(t, dy, vf_load(pk->oy)), vf_load(pk->sph_y)), inv_r);
    const vfloat nz = vf_mul(vf_sub(vf_fma(t, dz, vf_load(pk->oz)), vf_load(pk->sph_z)), inv_r);
    const vfloat lx = vf_set1(f->light[0]), ly = vf_set1(f->light[1]), lz = vf_set1(f->light[2]);
    const vfloat gx = vf_sub(lx, dx), gy = vf_sub(ly, dy), gz = vf_sub(lz, dz);
    const vfloat glen = vf_sqrt(vf_fma(gx, gx, vf_fma(gy, gy, vf_mul(gz, gz))));
    const vfloat zero = vf_set1(0.0f);
    const vfloat ginv = vf_select(vf_gt(glen, zero), vf_div(vf_set1(1.0f), glen), zero);
    const vfloat ndl = vf_fma(nx, lx, vf_fma(ny, ly, vf_mul(nz, lz)));
    const vfloat ndh = vf_mul(vf_fma(nx, gx, vf_fma(ny, gy, vf_mul(nz, gz))), ginv);
    const vfloat k = vf_fma(vf_set1(f->diffuse), vf_max(ndl, zero), vf_set1(f->ambient));
    const vfloat spec = vf_mul(vf_set1(f->specular), RBF_FN(pow_int)(vf_max(ndh, zero), f->shininess));
    for (int ch = 0; ch < 3; ++ch) {
        const vfloat c = vf_fma(vf_load(pk->sph_c[ch]), k, spec);
        C[ch] = vf_select(hit, vf_fma(*T, c, C[ch]), C[ch]);
    }
    *T = vf_select(hit, zero, *T);
}

/* Test hook (rbf_backend.sphere_hits): the first hits of the packet at
 * (gx, gy), t from the eye, -1 for none. */
static void RBF_FN(sphere_hits)(const rbf_frame *f, int gx, int gy, float *out)
{
    RBF_FN(packet) pk;
    RBF_FN(setup_packet)(f, &pk, gx, gy, 0, f->width, f->height);
    RBF_FN(sphere_search)(f, &pk);
    for (int l = 0; l < L; ++l)
        out[l] = pk.sph_t[l] < 0.5f * RBF_BIG ? pk.sph_t[l] - f->sphere_tmin : -1.0f;
}

#endif
