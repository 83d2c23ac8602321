/* The packet abstraction: the contract every backend implements, and the code
 * written once on top of it (exp2).
 *
 * A backend header (isa_scalar.h, isa_sse.h, isa_avx2.h, isa_avx512.h) defines
 *   RBF_LANES            lanes per vector = rays per packet
 *   RBF_PACKET_W/_H      packet shape in pixels (W * H == RBF_LANES)
 *   RBF_ISA_SUFFIX       token appended to the names of the kernel functions
 *   RBF_ISA_ENUM         the rbf_isa value
 *   vfloat               RBF_LANES floats
 *   vmask                a per-lane boolean
 * and these static inline operations (lane-wise unless said otherwise):
 *   vf_set1(s) vf_load(p) vf_store(p, a)   p aligned to RBF_LANES*4 bytes
 *   vf_loadu(p)          unaligned load
 *   vf_storeu(p, a)      unaligned store
 *   vf_lane_index()      0, 1, ..., RBF_LANES - 1
 *   vf_add vf_sub vf_mul vf_div vf_min vf_max vf_sqrt
 *   vf_rsqrt_est(a)      about 1/sqrt(a), a > 0 finite (relative error <= 2^-11;
 *                        vf_rsqrt refines it)
 *   vf_fma(a, b, c)      a*b + c (fused where the ISA has FMA)
 *   vf_fnma(a, b, c)     c - a*b (likewise)
 *   vf_floor vf_ceil
 *   vf_frac(x)           x - floor(x), in [0, 1)
 *   vf_ldexp_floor(p, x) p * 2^floor(x) (x in [-125, 127] where vf_exp2_clamp
 *                        is not the identity)
 *   vf_exp2_clamp(x)     x clamped to [RBF_EXP2_MIN_ARG, RBF_EXP2_MAX_ARG], or x
 *                        itself where vf_ldexp_floor handles any x (AVX-512 scalef)
 *   vf_gather(t, i)      t[i] for integer-valued float indices i
 *   vf_lt vf_le vf_ge vf_gt -> vmask
 *   vm_and vm_or vm_andnot(a, b) = a & !b, vm_any, vm_count (set lanes),
 *   vm_bits (lane l -> bit l)
 *   vf_select(m, a, b)   m ? a : b
 *   vf_compress(m, a)    the lanes of a selected by m, in order, moved to the
 *                        first vm_count(m) lanes (the others: anything)
 *   vf_mask_add(m, acc, x)      m ? acc + x : acc
 *   vf_mask_fma(m, a, b, acc)   m ? a*b + acc : acc (a finite)
 *   vf_hmin vf_hmax vf_hsum     horizontal reductions to a float
 *
 * Every header starts with #error when compiled without its ISA flags, so a
 * kernel cannot silently be built for the wrong target. */
#ifndef RBF_SIMD_PACKET_INCLUDED
#define RBF_SIMD_PACKET_INCLUDED

#if !defined(RBF_LANES)
#error "include one isa_<name>.h before packet.h"
#endif

#define RBF_CAT_(a, b) a##_##b
#define RBF_CAT(a, b) RBF_CAT_(a, b)
/* Name of a per-ISA function: RBF_FN(render_tile) -> render_tile_avx2. */
#define RBF_FN(name) RBF_CAT(name, RBF_ISA_SUFFIX)


/* 2^x for x in [RBF_EXP2_MIN_ARG, RBF_EXP2_MAX_ARG] (clamped outside, or
 * exact underflow/overflow with AVX-512's scalef): x = n + f, n = floor(x),
 * f in [0, 1), 2^f by a polynomial: sqrt(2) q(f - 1/2), q the minimax
 * polynomial of 2^g on [-1/2, 1/2] (coefficients fitted for minimum max
 * relative error by linear programming, see tests/test_exp.c), expanded in
 * double and rounded. The floor split is one instruction with AVX-512DQ
 * (vreduceps) and lets scalef take x itself.
 * Accurate: degree 6, max relative error 6.3e-8 in float arithmetic (<= 2 ulp).
 * Fast: degree 3, max relative error 1.02e-4. */
static inline vfloat vf_exp2_accurate_unclamped(vfloat x)
{
    const vfloat f = vf_frac(x);
    vfloat p = vf_set1(2.107534528e-04f);
    p = vf_fma(p, f, vf_set1(1.261312515e-03f));
    p = vf_fma(p, f, vf_set1(9.661152959e-03f));
    p = vf_fma(p, f, vf_set1(5.549154431e-02f));
    p = vf_fma(p, f, vf_set1(2.402281165e-01f));
    p = vf_fma(p, f, vf_set1(6.931471229e-01f));
    p = vf_fma(p, f, vf_set1(1.0f));
    return vf_ldexp_floor(p, x);
}

static inline vfloat vf_exp2_fast_unclamped(vfloat x)
{
    const vfloat f = vf_frac(x);
    vfloat p = vf_set1(7.779455930e-02f);
    p = vf_fma(p, f, vf_set1(2.258462161e-01f));
    p = vf_fma(p, f, vf_set1(6.962579489e-01f));
    p = vf_fma(p, f, vf_set1(9.998987317e-01f));
    return vf_ldexp_floor(p, x);
}

static inline vfloat vf_exp2_accurate(vfloat x)
{
    return vf_exp2_accurate_unclamped(vf_exp2_clamp(x));
}
static inline vfloat vf_exp2_fast(vfloat x) { return vf_exp2_fast_unclamped(vf_exp2_clamp(x)); }

/* For a caller that keeps only the lanes with x in [RBF_EXP2_MIN_ARG, 0] and
 * discards the others by its mask (the kernel rows: a support ends before
 * exp2 would fall below 2^-125, lib/frame/frame.c, and the exponent is never
 * positive): the same values in the kept lanes, without the two clamp uops
 * where the ISA's float-to-int conversion is defined for any input (the
 * other lanes get an unspecified value, NaN included); the scalar build
 * keeps the clamp (an out-of-range conversion is undefined in C). */
static inline vfloat vf_exp2_accurate_kept(vfloat x)
{
    return vf_exp2_accurate_unclamped(vf_exp2_clamp_kept(x));
}
static inline vfloat vf_exp2_fast_kept(vfloat x)
{
    return vf_exp2_fast_unclamped(vf_exp2_clamp_kept(x));
}

/* 1/sqrt(a) for a > 0 finite: the ISA's estimate and one Newton step
 * y (3 - a y^2) / 2 (relative error about 1e-7 from AVX-512's 2^-14
 * estimate, 6e-7 from SSE's and AVX2's 1.5 2^-12; exact in scalar) instead
 * of a square root and a division, whose latency the shading waited on. */
static inline vfloat vf_rsqrt(vfloat a)
{
    const vfloat y = vf_rsqrt_est(a);
    return vf_mul(vf_mul(vf_set1(0.5f), y), vf_fnma(vf_mul(a, y), y, vf_set1(3.0f)));
}

/* As above, but arguments below the clamp give exactly 0 (true underflow). */
static inline vfloat vf_exp2_accurate_or_zero(vfloat x)
{
    return vf_select(vf_lt(x, vf_set1(RBF_EXP2_MIN_ARG)), vf_set1(0.0f), vf_exp2_accurate(x));
}
static inline vfloat vf_exp2_fast_or_zero(vfloat x)
{
    return vf_select(vf_lt(x, vf_set1(RBF_EXP2_MIN_ARG)), vf_set1(0.0f), vf_exp2_fast(x));
}

#endif
