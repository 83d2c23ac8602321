/* Run-time backend selection: cpuid says what the CPU has, xgetbv whether the
 * OS saves the wider registers on context switches. Detected once. */
#include <cpuid.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "rbfvol.h"

static const char *const isa_names[RBF_ISA_COUNT] = {"auto", "scalar", "sse", "avx2", "avx512"};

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

static unsigned long long xgetbv0(void)
{
    unsigned lo, hi;
    __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
    return ((unsigned long long)hi << 32) | lo;
}

static int detect(rbf_isa isa)
{
    unsigned a, b, c, d;
    if (isa == RBF_ISA_SCALAR)
        return 1;
    if (!__get_cpuid(1, &a, &b, &c, &d))
        return 0;
    const int sse41 = (c >> 19) & 1, fma = (c >> 12) & 1, osxsave = (c >> 27) & 1,
              avx = (c >> 28) & 1;
    if (isa == RBF_ISA_SSE)
        return sse41;
    if (!osxsave || !avx)
        return 0;
    const unsigned long long xcr0 = xgetbv0();
    if (!__get_cpuid_count(7, 0, &a, &b, &c, &d))
        return 0;
    const int avx2 = (b >> 5) & 1, avx512f = (b >> 16) & 1, avx512dq = (b >> 17) & 1;
    if (isa == RBF_ISA_AVX2)
        return avx2 && fma && (xcr0 & 0x6) == 0x6;          /* XMM + YMM state */
    if (isa == RBF_ISA_AVX512)
        return avx512f && avx512dq && (xcr0 & 0xE6) == 0xE6; /* + opmask, ZMM */
    return 0;
}

int rbf_isa_supported(rbf_isa isa)
{
    static int cached[RBF_ISA_COUNT] = {0}; /* 0 unknown, 1 no, 2 yes */
    if ((int)isa <= RBF_ISA_AUTO || isa >= RBF_ISA_COUNT)
        return 0;
    int v = __atomic_load_n(&cached[isa], __ATOMIC_RELAXED);
    if (!v) {
        v = detect(isa) ? 2 : 1;
        __atomic_store_n(&cached[isa], v, __ATOMIC_RELAXED);
    }
    return v == 2;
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

void rbf_isa_packet_shape(rbf_isa isa, int *lanes, int *width, int *height)
{
    static const int shape[RBF_ISA_COUNT][3] = {{0, 0, 0}, {1, 1, 1}, {4, 2, 2}, {8, 4, 2}, {16, 4, 4}};
    int k = ((int)isa < 0 || isa >= RBF_ISA_COUNT) ? 0 : (int)isa;
    if (lanes) *lanes = shape[k][0];
    if (width) *width = shape[k][1];
    if (height) *height = shape[k][2];
}
