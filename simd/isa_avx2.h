/* AVX2 + FMA backend: 8 lanes, packets of 4x2 rays (the squarest 8-ray shape
 * that tiles the image rows). vf_fma is fused. */
#ifndef RBF_ISA_AVX2_H
#define RBF_ISA_AVX2_H
#if !defined(__AVX2__) || !defined(__FMA__)
#error "isa_avx2.h needs -mavx2 -mfma"
#endif
#include <immintrin.h>

#define RBF_LANES 8
#define RBF_PACKET_W 4
#define RBF_PACKET_H 2
#define RBF_ISA_SUFFIX avx2
#define RBF_ISA_ENUM RBF_ISA_AVX2

/* Clamp of exp2 arguments: 2^-125 * p (p >= 0.707) is still a normal float, so
 * clamped lanes never produce denormals (which are ~10x slower without FTZ). */
#define RBF_EXP2_MIN_ARG (-125.0f)
#define RBF_EXP2_MAX_ARG (127.0f)

typedef __m256 vfloat;
typedef __m256 vmask;

static inline vfloat vf_set1(float s) { return _mm256_set1_ps(s); }
static inline vfloat vf_load(const float *p) { return _mm256_load_ps(p); }
static inline void vf_store(float *p, vfloat a) { _mm256_store_ps(p, a); }
static inline vfloat vf_loadu(const float *p) { return _mm256_loadu_ps(p); }
static inline vfloat vf_lane_index(void) { return _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7); }
static inline unsigned vm_bits(vmask m) { return (unsigned)_mm256_movemask_ps(m); }
static inline vfloat vf_add(vfloat a, vfloat b) { return _mm256_add_ps(a, b); }
static inline vfloat vf_sub(vfloat a, vfloat b) { return _mm256_sub_ps(a, b); }
static inline vfloat vf_mul(vfloat a, vfloat b) { return _mm256_mul_ps(a, b); }
static inline vfloat vf_div(vfloat a, vfloat b) { return _mm256_div_ps(a, b); }
static inline vfloat vf_min(vfloat a, vfloat b) { return _mm256_min_ps(a, b); }
static inline vfloat vf_max(vfloat a, vfloat b) { return _mm256_max_ps(a, b); }
static inline vfloat vf_sqrt(vfloat a) { return _mm256_sqrt_ps(a); }
static inline vfloat vf_fma(vfloat a, vfloat b, vfloat c) { return _mm256_fmadd_ps(a, b, c); }
static inline vfloat vf_floor(vfloat a) { return _mm256_floor_ps(a); }
static inline vfloat vf_ceil(vfloat a) { return _mm256_ceil_ps(a); }
static inline vfloat vf_round(vfloat a)
{
    return _mm256_round_ps(a, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
}
static inline vfloat vf_pow2i(vfloat n)
{
    __m256i e = _mm256_add_epi32(_mm256_cvtps_epi32(n), _mm256_set1_epi32(127));
    return _mm256_castsi256_ps(_mm256_slli_epi32(e, 23));
}
static inline vfloat vf_exp2_clamp(vfloat x)
{
    return _mm256_min_ps(_mm256_max_ps(x, _mm256_set1_ps(RBF_EXP2_MIN_ARG)),
                         _mm256_set1_ps(RBF_EXP2_MAX_ARG));
}
static inline vfloat vf_ldexp(vfloat p, vfloat n) { return _mm256_mul_ps(p, vf_pow2i(n)); }
static inline vfloat vf_gather(const float *t, vfloat i)
{
    return _mm256_i32gather_ps(t, _mm256_cvttps_epi32(i), 4);
}
static inline vmask vf_lt(vfloat a, vfloat b) { return _mm256_cmp_ps(a, b, _CMP_LT_OQ); }
static inline vmask vf_le(vfloat a, vfloat b) { return _mm256_cmp_ps(a, b, _CMP_LE_OQ); }
static inline vmask vf_gt(vfloat a, vfloat b) { return _mm256_cmp_ps(a, b, _CMP_GT_OQ); }
static inline vmask vf_ge(vfloat a, vfloat b) { return _mm256_cmp_ps(a, b, _CMP_GE_OQ); }
static inline vmask vm_and(vmask a, vmask b) { return _mm256_and_ps(a, b); }
static inline vmask vm_or(vmask a, vmask b) { return _mm256_or_ps(a, b); }
static inline vmask vm_andnot(vmask a, vmask b) { return _mm256_andnot_ps(b, a); }
static inline int vm_any(vmask m) { return _mm256_movemask_ps(m) != 0; }
static inline int vm_count(vmask m) { return __builtin_popcount((unsigned)_mm256_movemask_ps(m)); }
static inline vfloat vf_select(vmask m, vfloat a, vfloat b) { return _mm256_blendv_ps(b, a, m); }
static inline vfloat vf_mask_add(vmask m, vfloat acc, vfloat x)
{
    return _mm256_add_ps(acc, _mm256_and_ps(m, x));
}
static inline vfloat vf_mask_fma(vmask m, vfloat a, vfloat b, vfloat acc)
{
    return _mm256_blendv_ps(acc, _mm256_fmadd_ps(a, b, acc), m);
}
static inline __m128 rbf_avx2_fold(vfloat a, __m128 (*op)(__m128, __m128))
{
    __m128 v = op(_mm256_castps256_ps128(a), _mm256_extractf128_ps(a, 1));
    v = op(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(1, 0, 3, 2)));
    return op(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(2, 3, 0, 1)));
}
static inline __m128 rbf_avx2_min4(__m128 a, __m128 b) { return _mm_min_ps(a, b); }
static inline __m128 rbf_avx2_max4(__m128 a, __m128 b) { return _mm_max_ps(a, b); }
static inline __m128 rbf_avx2_add4(__m128 a, __m128 b) { return _mm_add_ps(a, b); }
static inline float vf_hmin(vfloat a) { return _mm_cvtss_f32(rbf_avx2_fold(a, rbf_avx2_min4)); }
static inline float vf_hmax(vfloat a) { return _mm_cvtss_f32(rbf_avx2_fold(a, rbf_avx2_max4)); }
static inline float vf_hsum(vfloat a) { return _mm_cvtss_f32(rbf_avx2_fold(a, rbf_avx2_add4)); }

#endif
