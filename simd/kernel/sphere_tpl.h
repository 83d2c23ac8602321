/* Opaque spheres: each lane's first hit (at or after the eye) with the
 * spheres of radius sphere_scale * r_i, found by the packet traversing the
 * same BVH as the volume (a node's centre box grown by sphere_scale times its
 * largest radius). The hit ends the lane's samples before it (t_k < t_hit,
 * set before the window loop) and its shaded colour is composited behind the
 * volume in front of it (group_tpl.h). Off (f->spheres = 0), none of this
 * runs: one test per group, no variant. */
#ifndef RBF_KERNEL_SPHERE_TPL_H
#define RBF_KERNEL_SPHERE_TPL_H

/* Entry and exit t of each lane's ray through a node's centre box grown by
 * g, the entry at least tmin, the exit at most tcap. */
RBF_INLINE void RBF_FN(sphere_slab)(const rbf_bvh_node *nd, float g, const vfloat o[3],
                                    const vfloat inv[3], vfloat tmin, vfloat tcap, vfloat *tn,
                                    vfloat *tf)
{
    vfloat n = tmin, x = tcap;
    for (int a = 0; a < 3; ++a) {
        const vfloat t0 = vf_mul(vf_sub(vf_set1(nd->lo[a] - g), o[a]), inv[a]);
        const vfloat t1 = vf_mul(vf_sub(vf_set1(nd->hi[a] + g), o[a]), inv[a]);
        n = vf_max(n, vf_min(t0, t1));
        x = vf_min(x, vf_max(t0, t1));
    }
    *tn = n;
    *tf = x;
}

/* Finds packet pk's first sphere hits into pk->sph_* (sph_t = RBF_BIG where
 * a lane hits none). Roots are taken in the stable form t = b -+ sqrt(R^2 -
 * h^2), h the ray's closest approach to the centre; the nearer root at or
 * after the eye, else the farther (a ray starting inside a sphere sees its
 * inside). A leaf's particles are first culled RBF_LANES at a time against
 * the packet's bounding cylinder over the root box (the volume filter's
 * test, filter_tpl.h; rays that miss the root box hit no sphere): only the
 * few inside it get the per-lane test, in the same order as before, so the
 * hits are the same bit for bit. Uses pk->tlo, thi and cyl as scratch (each
 * window pass sets them anew). */
static void RBF_FN(sphere_search)(const rbf_frame *f, RBF_FN(packet) *pk)
{
    const rbf_particles *p = f->p;
    const rbf_bvh_node *nodes = f->nodes;
    const float s = f->sphere_scale;
    const vfloat ox = vf_load(pk->ox), oy = vf_load(pk->oy), oz = vf_load(pk->oz);
    const vfloat dx = vf_load(pk->dx), dy = vf_load(pk->dy), dz = vf_load(pk->dz);
    const vfloat o[3] = {ox, oy, oz};
    const vfloat inv[3] = {vf_load(pk->ix), vf_load(pk->iy), vf_load(pk->iz)};
    const vfloat tmin = vf_set1(f->sphere_tmin), zero = vf_set1(0.0f), big = vf_set1(RBF_BIG);
    vfloat t = big, hx = zero, hy = zero, hz = zero, hr = vf_set1(1.0f);
    vfloat c0 = zero, c1 = zero, c2 = zero;
    vfloat tn, tf;
    RBF_FN(sphere_slab)(&nodes[0], s * nodes[0].max_radius, o, inv, tmin, t, &tn, &tf);
    const vmask in_root = vf_le(tn, tf);
    vf_store(pk->tlo, vf_select(in_root, tn, big));
    vf_store(pk->thi, vf_select(in_root, tf, vf_sub(zero, big)));
    rbf_cylinder cyl;
    memset(&cyl, 0, sizeof cyl);
    if (vm_any(in_root)) /* bound_pass needs a lane */
        RBF_FN(bound_pass)(pk, &in_root, 1, &cyl);
    const float tb_root = cyl.tb;
    const vfloat scale_v = vf_set1(s * 1.0001f), rc = vf_set1(p->radius_const);
    /* every field's particles are balls: no per-particle field test */
    const int all_fields = p->num_fields <= 64 &&
                           (f->sphere_fields | (p->num_fields == 64 ? 0 : ~0ull << p->num_fields)) ==
                               ~0ull;
    uint32_t stack[128];
    int top = 0;
    if (vm_any(in_root))
        stack[top++] = 0;
    while (top > 0) {
        const uint32_t ni = stack[--top];
        const rbf_bvh_node *nd = &nodes[ni];
        RBF_FN(sphere_slab)(nd, s * nd->max_radius, o, inv, tmin, t, &tn, &tf);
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
        /* once every lane in the root box has a hit, nothing beyond the
         * farthest of them matters */
        const float t_far = vf_hmax(vf_select(in_root, t, vf_sub(zero, big)));
        cyl.tb = t_far < tb_root ? t_far : tb_root;
        const uint32_t end = nd->index + nd->count;
        for (uint32_t base = nd->index; base < end; base += L) {
            const vfloat r = p->radius ? vf_loadu(p->radius + base) : rc;
            vfloat tc, h2;
            const vmask near = vm_and(vf_lt(vf_lane_index(), vf_set1((float)(end - base))),
                                      RBF_FN(cylinder_test)(&cyl, vf_loadu(p->x + base),
                                                            vf_loadu(p->y + base),
                                                            vf_loadu(p->z + base),
                                                            vf_mul(scale_v, r), &tc, &h2));
            for (unsigned bits = vm_bits(near); bits; bits &= bits - 1) {
                const uint32_t i = base + (uint32_t)__builtin_ctz(bits);
                const uint32_t m = p->field ? p->field[i] : 0;
                if (!all_fields && (m >= 64 || !(f->sphere_fields >> m & 1u)))
                    continue;
                const float R = s * (p->radius ? p->radius[i] : p->radius_const);
                const vfloat px = vf_set1(p->x[i]), py = vf_set1(p->y[i]), pz = vf_set1(p->z[i]);
                const vfloat qx = vf_sub(px, ox), qy = vf_sub(py, oy), qz = vf_sub(pz, oz);
                const vfloat b = vf_fma(qx, dx, vf_fma(qy, dy, vf_mul(qz, dz)));
                const vfloat ex = vf_fnma(b, dx, qx), ey = vf_fnma(b, dy, qy),
                             ez = vf_fnma(b, dz, qz);
                const vfloat disc =
                    vf_sub(vf_set1(R * R), vf_fma(ex, ex, vf_fma(ey, ey, vf_mul(ez, ez))));
                const vfloat sq = vf_sqrt(vf_max(disc, zero));
                const vfloat near_t = vf_sub(b, sq), far_t = vf_add(b, sq);
                const vfloat th = vf_select(vf_ge(near_t, tmin), near_t, far_t);
                const vmask m_hit =
                    vm_and(vm_and(vf_ge(disc, zero), vf_ge(th, tmin)), vf_lt(th, t));
                if (!vm_any(m_hit))
                    continue;
                t = vf_select(m_hit, th, t);
                hx = vf_select(m_hit, px, hx), hy = vf_select(m_hit, py, hy);
                hz = vf_select(m_hit, pz, hz);
                hr = vf_select(m_hit, vf_set1(R), hr);
                c0 = vf_select(m_hit, vf_set1(f->sphere_rgb[m][0]), c0);
                c1 = vf_select(m_hit, vf_set1(f->sphere_rgb[m][1]), c1);
                c2 = vf_select(m_hit, vf_set1(f->sphere_rgb[m][2]), c2);
            }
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
    if (f->brick) { /* a brick draws only the balls it holds the hit of */
        const vfloat th = vf_load(pk->sph_t);
        const vmask in = vm_and(vf_ge(th, vf_load(pk->brick_tin)), vf_lt(th, vf_load(pk->brick_tout)));
        vf_store(pk->sph_t, vf_select(in, th, vf_set1(RBF_BIG)));
    }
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
