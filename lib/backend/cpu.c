/* CPU features only: cpuid says what the CPU has, xgetbv whether the OS saves
 * the wider registers on context switches. Detected once. What the features
 * select is lib/backend/dispatch.c. */
#include <cpuid.h>
#include "rbfvol.h"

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
