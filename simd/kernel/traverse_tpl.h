/* BVH traversal by the group, once per window: a node is entered when its
 * centre box grown by sigma * max radius meets an active lane's part of the
 * window; leaves go to the filter. */
#ifndef RBF_KERNEL_TRAVERSE_TPL_H
#define RBF_KERNEL_TRAVERSE_TPL_H

/* One traversal of the BVH by the group for the current window: a node is
 * entered when its grown box meets some active lane of some packet. */
RBF_INLINE void RBF_FN(traverse)(const rbf_frame *f, RBF_FN(group) *grp, rbf_counters *cnt,
                                 const rbf_trace *trace, const rbf_variant v)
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
            RBF_FN(collect_leaf)(f, nd, grp, cnt, trace, v);
        } else {
            /* Fixed order (first child first) keeps every lane's sum in the same
             * order whatever the packet, tile or thread. */
            stack[top++] = nd->index;
            stack[top++] = ni + 1;
        }
    }
    RBF_FN(process)(f, grp, cnt, trace, v);
}

#endif
