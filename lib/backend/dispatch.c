/* The one place where CPU features become kernels (after zlib-ng's
 * functable.c): the backend table (names, packet shapes, entry points),
 * RBFVOL_ISA, the resolution of RBF_ISA_AUTO, and the variant a frame runs.
 * CPU detection itself is lib/backend/cpu.c. */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "backend/dispatch.h"
#include "runtime/error.h"

/* Indexed by rbf_isa; AUTO has no backend of its own. */
static const rbf_backend *const backends[RBF_ISA_COUNT] = {
    NULL, &rbf_backend_scalar, &rbf_backend_sse, &rbf_backend_avx2, &rbf_backend_avx512};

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
    if (f->p->num_fields > 1) /* hidden fields are dropped by the multi-field filter */
        v |= RBF_VARIANT_MULTI_FIELD;
    if (f->p->radius != NULL)
        v |= RBF_VARIANT_PER_RADIUS;
    if (f->lighting)
        v |= RBF_VARIANT_LIT;
    if (f->attribute_map)
        v |= RBF_VARIANT_ATTRIBUTE;
    return v;
}

static const char *const feature_names[] = {"multi_field", "per_radius", "lit", "attribute"};

const char *rbf_variant_name(rbf_variant v, char *buf, size_t size)
{
    size_t at = 0;
    buf[0] = '\0';
    for (unsigned bit = 0; bit < sizeof feature_names / sizeof *feature_names; ++bit)
        if (v >> bit & 1u)
            at += (size_t)snprintf(buf + at, at < size ? size - at : 0, "%s%s", at ? "+" : "",
                                   feature_names[bit]);
    if (at == 0)
        snprintf(buf, size, "lean");
    return buf;
}

/* Entry points run by this process, counted for the tests; with
 * RBFVOL_VARIANT_LOG=PATH each one's first run also appends
 * "ISA VARIANT NAME" (a projection's: "ISA projection VARIANT NAME") to PATH,
 * so a check after the whole suite can name the compiled entry points no test
 * ran (tools/scripts/check_variant_coverage.sh). */
static uint64_t runs[RBF_ISA_COUNT][RBF_VARIANT_COUNT];
static uint64_t projection_runs[RBF_ISA_COUNT][RBF_PROJECTION_VARIANT_COUNT];

static void log_first_run(rbf_isa isa, rbf_variant v, int projection)
{
    const char *path = getenv("RBFVOL_VARIANT_LOG");
    if (!path || !*path)
        return;
    const int fd = open(path, O_WRONLY | O_APPEND | O_CREAT, 0644);
    if (fd < 0)
        return; /* a diagnostic: never fails a render */
    char name[96], line[128];
    const int n = snprintf(line, sizeof line, "%s %s%u %s\n", rbf_isa_name(isa),
                           projection ? "projection " : "", v, rbf_variant_name(v, name, sizeof name));
    if (n > 0 && write(fd, line, (size_t)n) != n) { /* one short append: nothing to retry */
    }
    close(fd);
}

rbf_tile_fn rbf_tile_for(const rbf_backend *b, const rbf_frame *f)
{
    const rbf_variant v = rbf_frame_variant(f);
    if (__atomic_fetch_add(&runs[b->isa][v], 1, __ATOMIC_RELAXED) == 0)
        log_first_run((rbf_isa)b->isa, v, 0);
    return b->tiles[v];
}

unsigned rbf_projection_variant(const rbf_particles *p)
{
    return (p->num_fields > 1 ? RBF_VARIANT_MULTI_FIELD : 0u) |
           (p->radius != NULL ? RBF_VARIANT_PER_RADIUS : 0u);
}

rbf_projection_fn rbf_projection_for(const rbf_backend *b, const rbf_particles *p)
{
    const unsigned v = rbf_projection_variant(p);
    if (__atomic_fetch_add(&projection_runs[b->isa][v], 1, __ATOMIC_RELAXED) == 0)
        log_first_run((rbf_isa)b->isa, v, 1);
    return b->projection[v];
}

uint64_t rbf_projection_runs(rbf_isa isa, unsigned v)
{
    if ((int)isa <= RBF_ISA_AUTO || isa >= RBF_ISA_COUNT || v >= RBF_PROJECTION_VARIANT_COUNT)
        return 0;
    return __atomic_load_n(&projection_runs[isa][v], __ATOMIC_RELAXED);
}

uint64_t rbf_variant_runs(rbf_isa isa, rbf_variant v)
{
    if ((int)isa <= RBF_ISA_AUTO || isa >= RBF_ISA_COUNT || v >= RBF_VARIANT_COUNT)
        return 0;
    return __atomic_load_n(&runs[isa][v], __ATOMIC_RELAXED);
}
