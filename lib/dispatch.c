/* The one place where CPU features become kernels (after zlib-ng's
 * functable.c): the backend table (names, packet shapes, entry points),
 * RBFVOL_ISA, the resolution of RBF_ISA_AUTO, and the variant a frame runs.
 * CPU detection itself is lib/cpu.c. */
#include <stdlib.h>
#include <string.h>

#include "dispatch.h"
#include "error.h"

static const char *const isa_names[RBF_ISA_COUNT] = {"auto", "scalar", "sse", "avx2", "avx512"};

/* Indexed by rbf_isa; AUTO has no backend of its own. */
static const rbf_backend *const backends[RBF_ISA_COUNT] = {
    NULL, &rbf_backend_scalar, &rbf_backend_sse, &rbf_backend_avx2, &rbf_backend_avx512};

const char *rbf_isa_name(rbf_isa isa)
{
    if ((int)isa < 0 || isa >= RBF_ISA_COUNT)
        return "unknown";
    return isa_names[isa];
}

rbf_status rbf_isa_from_name(const char *name, rbf_isa *out)
{
    if (!name || !out)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s is NULL", name ? "out" : "name");
    for (int i = 0; i < RBF_ISA_COUNT; ++i)
        if (strcmp(name, isa_names[i]) == 0) {
            *out = (rbf_isa)i;
            return RBF_OK;
        }
    return rbf_fail(RBF_ERR_BAD_PARAMETER,
                    "unknown backend \"%s\": expected auto, scalar, sse, avx2 or avx512", name);
}

rbf_status rbf_isa_resolve(rbf_isa requested, rbf_isa *out)
{
    if (!out)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "out is NULL");
    if ((int)requested < 0 || requested >= RBF_ISA_COUNT)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "isa = %d is not an rbf_isa", (int)requested);
    const char *from = "requested";
    if (requested == RBF_ISA_AUTO) {
        const char *env = getenv("RBFVOL_ISA");
        if (env && *env) {
            rbf_status st = rbf_isa_from_name(env, &requested);
            if (st)
                return rbf_fail(st, "RBFVOL_ISA=%s: expected auto, scalar, sse, avx2 or avx512", env);
            from = "RBFVOL_ISA";
        }
    }
    if (requested == RBF_ISA_AUTO) {
        for (int i = RBF_ISA_COUNT - 1; i > RBF_ISA_AUTO; --i)
            if (rbf_isa_supported((rbf_isa)i)) {
                *out = (rbf_isa)i;
                return RBF_OK;
            }
    }
    if (!rbf_isa_supported(requested))
        return rbf_fail(RBF_ERR_ISA_UNSUPPORTED, "%s backend \"%s\" is not supported by this CPU/OS",
                        from, rbf_isa_name(requested));
    *out = requested;
    return RBF_OK;
}

const rbf_backend *rbf_backend_for(rbf_isa isa)
{
    if ((int)isa <= RBF_ISA_AUTO || isa >= RBF_ISA_COUNT)
        return &rbf_backend_scalar;
    return backends[isa];
}

void rbf_isa_packet_shape(rbf_isa isa, int *lanes, int *width, int *height)
{
    /* from the backends themselves, so the shapes are written once */
    const rbf_backend *b = ((int)isa <= RBF_ISA_AUTO || isa >= RBF_ISA_COUNT) ? NULL : backends[isa];
    if (lanes) *lanes = b ? b->lanes : 0;
    if (width) *width = b ? b->packet_w : 0;
    if (height) *height = b ? b->packet_h : 0;
}

rbf_variant rbf_frame_variant(const rbf_frame *f)
{
    rbf_variant v = 0;
    if (f->exp_mode == RBF_EXP_FAST)
        v |= RBF_VARIANT_EXP_FAST;
    if (f->num_fields > 1)
        v |= RBF_VARIANT_MULTI_FIELD;
    if (f->p->radius != NULL)
        v |= RBF_VARIANT_PER_RADIUS;
    return v;
}

rbf_tile_fn rbf_tile_for(const rbf_backend *b, const rbf_frame *f)
{
    return b->tiles[rbf_frame_variant(f)];
}
