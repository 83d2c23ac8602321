/* AVX-512 (F + DQ) backend: 16 lanes (standing in for the paper's 16-wide Xeon Phi),
 * packets of 4x4 rays. Masks are k-registers, so masked adds are one
 * instruction and need no blend. */
#ifndef RBF_ISA_AVX512_H
#define RBF_ISA_AVX512_H
#if !defined(__AVX512F__) || !defined(__AVX512DQ__)
#error "isa_avx512.h needs -mavx512f -mavx512dq"
#endif
#include <immintrin.h>

#define RBF_LANES 16
#define RBF_PACKET_W 4
#define RBF_PACKET_H 4
#define RBF_ISA_SUFFIX avx512
#define RBF_ISA_ENUM RBF_ISA_AVX512

/* Clamp of exp2 arguments: 2^-125 * p (p >= 0.707) is still a normal float, so
 * clamped lanes never produce denormals (which are ~10x slower without FTZ). */
#define RBF_EXP2_MIN_ARG (-125.0f)
#define RBF_EXP2_MAX_ARG (127.0f)

typedef __m512 vfloat;
typedef __mmask16 vmask;

static inline vfloat vf_set1(float s) { return _mm512_set1_ps(s); }
static inline vfloat vf_load(const float *p) { return _mm512_load_ps(p); }
static inline void vf_store(float *p, vfloat a) { _mm512_store_ps(p, a); }
static inline vfloat vf_loadu(const float *p) { return _mm512_loadu_ps(p); }
static inline void vf_storeu(float *p, vfloat a) { _mm512_storeu_ps(p, a); }
static inline vfloat vf_lane_index(void)
{
    return _mm512_setr_ps(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
}
static inline unsigned vm_bits(vmask m) { return (unsigned)m; }
static inline vfloat vf_add(vfloat a, vfloat b) { return _mm512_add_ps(a, b); }
static inline vfloat vf_sub(vfloat a, vfloat b) { return _mm512_sub_ps(a, b); }
static inline vfloat vf_mul(vfloat a, vfloat b) { return _mm512_mul_ps(a, b); }
static inline vfloat vf_div(vfloat a, vfloat b) { return _mm512_div_ps(a, b); }
static inline vfloat vf_min(vfloat a, vfloat b) { return _mm512_min_ps(a, b); }
static inline vfloat vf_max(vfloat a, vfloat b) { return _mm512_max_ps(a, b); }
static inline vfloat vf_sqrt(vfloat a) { return _mm512_sqrt_ps(a); }
static inline vfloat vf_rsqrt_est(vfloat a) { return _mm512_rsqrt14_ps(a); } /* 2^-14 */
static inline vfloat vf_fma(vfloat a, vfloat b, vfloat c) { return _mm512_fmadd_ps(a, b, c); }
static inline vfloat vf_fnma(vfloat a, vfloat b, vfloat c) { return _mm512_fnmadd_ps(a, b, c); }
static inline vfloat vf_floor(vfloat a) { return _mm512_floor_ps(a); }
static inline vfloat vf_ceil(vfloat a) { return _mm512_ceil_ps(a); }
/* vreduceps (AVX-512DQ): x - floor(x) in one instruction, exactly */
static inline vfloat vf_frac(vfloat a)
{
    return _mm512_reduce_ps(a, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
}
/* scalef computes p * 2^floor(x) for any x, underflowing to 0 (FTZ) and
 * overflowing to inf correctly: no clamp and no separate floor needed. */
static inline vfloat vf_exp2_clamp(vfloat x) { return x; }
/* the clamp where the kernel rows discard the lanes outside it (packet.h) */
static inline vfloat vf_exp2_clamp_kept(vfloat x) { return x; }
static inline vfloat vf_ldexp_floor(vfloat p, vfloat x) { return _mm512_scalef_ps(p, x); }
static inline vfloat vf_gather(const float *t, vfloat i)
{
    return _mm512_i32gather_ps(_mm512_cvttps_epi32(i), t, 4);
}
static inline vmask vf_lt(vfloat a, vfloat b) { return _mm512_cmp_ps_mask(a, b, _CMP_LT_OQ); }
static inline vmask vf_le(vfloat a, vfloat b) { return _mm512_cmp_ps_mask(a, b, _CMP_LE_OQ); }
static inline vmask vf_gt(vfloat a, vfloat b) { return _mm512_cmp_ps_mask(a, b, _CMP_GT_OQ); }
static inline vmask vf_ge(vfloat a, vfloat b) { return _mm512_cmp_ps_mask(a, b, _CMP_GE_OQ); }
static inline vmask vm_and(vmask a, vmask b) { return (vmask)(a & b); }
static inline vmask vm_or(vmask a, vmask b) { return (vmask)(a | b); }
static inline vmask vm_andnot(vmask a, vmask b) { return (vmask)(a & ~b); }
static inline int vm_any(vmask m) { return m != 0; }
static inline int vm_count(vmask m) { return __builtin_popcount((unsigned)m); }
static inline vfloat vf_select(vmask m, vfloat a, vfloat b) { return _mm512_mask_blend_ps(m, b, a); }
static inline vfloat vf_compress(vmask m, vfloat a) { return _mm512_maskz_compress_ps(m, a); }
static inline vfloat vf_mask_add(vmask m, vfloat acc, vfloat x) { return _mm512_mask_add_ps(acc, m, acc, x); }
/* m ? a * b + acc : acc by one merge-masked fma (a zero-masked move and an
 * fma were two uops on the kernel's busiest ports). The empty asm hides that
 * the masked-off lanes are acc: otherwise GCC turns load-fma-store into a
 * masked store, which the next particle's load of the same row cannot
 * forward from. */
static inline vfloat vf_mask_fma(vmask m, vfloat a, vfloat b, vfloat acc)
{
    vfloat r = _mm512_mask3_fmadd_ps(a, b, acc, m);
    __asm__("" : "+v"(r));
    return r;
}
static inline float vf_hmin(vfloat a) { return _mm512_reduce_min_ps(a); }
static inline float vf_hmax(vfloat a) { return _mm512_reduce_max_ps(a); }
static inline float vf_hsum(vfloat a) { return _mm512_reduce_add_ps(a); }

#endif
