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
static inline void vf_storeu(float *p, vfloat a) { _mm256_storeu_ps(p, a); }
static inline vfloat vf_lane_index(void) { return _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7); }
static inline unsigned vm_bits(vmask m) { return (unsigned)_mm256_movemask_ps(m); }
static inline vfloat vf_add(vfloat a, vfloat b) { return _mm256_add_ps(a, b); }
static inline vfloat vf_sub(vfloat a, vfloat b) { return _mm256_sub_ps(a, b); }
static inline vfloat vf_mul(vfloat a, vfloat b) { return _mm256_mul_ps(a, b); }
static inline vfloat vf_div(vfloat a, vfloat b) { return _mm256_div_ps(a, b); }
static inline vfloat vf_min(vfloat a, vfloat b) { return _mm256_min_ps(a, b); }
static inline vfloat vf_max(vfloat a, vfloat b) { return _mm256_max_ps(a, b); }
static inline vfloat vf_sqrt(vfloat a) { return _mm256_sqrt_ps(a); }
static inline vfloat vf_rsqrt_est(vfloat a) { return _mm256_rsqrt_ps(a); } /* 1.5 2^-12 */
static inline vfloat vf_fma(vfloat a, vfloat b, vfloat c) { return _mm256_fmadd_ps(a, b, c); }
static inline vfloat vf_fnma(vfloat a, vfloat b, vfloat c) { return _mm256_fnmadd_ps(a, b, c); }
static inline vfloat vf_floor(vfloat a) { return _mm256_floor_ps(a); }
static inline vfloat vf_ceil(vfloat a) { return _mm256_ceil_ps(a); }
static inline vfloat vf_frac(vfloat a) { return _mm256_sub_ps(a, _mm256_floor_ps(a)); }
static inline vfloat vf_exp2_clamp(vfloat x)
{
    return _mm256_min_ps(_mm256_max_ps(x, _mm256_set1_ps(RBF_EXP2_MIN_ARG)),
                         _mm256_set1_ps(RBF_EXP2_MAX_ARG));
}
/* the clamp where the kernel rows discard the lanes outside it (packet.h) */
static inline vfloat vf_exp2_clamp_kept(vfloat x) { return x; }
/* floor(x) added to p's exponent field (p in [1, 2), floor(x) >= -125: the
 * result stays normal); the floor is shared with vf_frac */
static inline vfloat vf_ldexp_floor(vfloat p, vfloat x)
{
    const __m256i n = _mm256_slli_epi32(_mm256_cvtps_epi32(_mm256_floor_ps(x)), 23);
    return _mm256_castsi256_ps(_mm256_add_epi32(_mm256_castps_si256(p), n));
}
static inline vfloat vf_gather(const float *t, vfloat i)
{
    return _mm256_i32gather_ps(t, _mm256_cvttps_epi32(i), 4);
}
/* t[i] for integer-valued 0 <= i < 32 (t: 32 readable floats): four
 * in-register permutes and three blends instead of a gather, which costs
 * several times more here (transfer function tables, simd/kernel/blend_tpl.h) */
#define RBF_HAVE_TABLE32 1
static inline vfloat vf_table32(const float *t, vfloat i)
{
    const __m256i k = _mm256_cvttps_epi32(i);
    const __m256 a = _mm256_permutevar8x32_ps(_mm256_loadu_ps(t), k);
    const __m256 b = _mm256_permutevar8x32_ps(_mm256_loadu_ps(t + 8), k);
    const __m256 c = _mm256_permutevar8x32_ps(_mm256_loadu_ps(t + 16), k);
    const __m256 d = _mm256_permutevar8x32_ps(_mm256_loadu_ps(t + 24), k);
    const __m256 bit3 = _mm256_castsi256_ps(_mm256_slli_epi32(k, 28)); /* to the sign bit */
    const __m256 bit4 = _mm256_castsi256_ps(_mm256_slli_epi32(k, 27));
    return _mm256_blendv_ps(_mm256_blendv_ps(a, b, bit3), _mm256_blendv_ps(c, d, bit3), bit4);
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
/* The selected lanes moved to the front: a lane permutation per mask value,
 * its eight 3-bit lane numbers packed in the nibbles of one word. */
static inline vfloat vf_compress(vmask m, vfloat a)
{
    static const unsigned lanes[256] = {
    0x00000000, 0x00000000, 0x00000001, 0x00000010, 0x00000002, 0x00000020, 0x00000021, 0x00000210,
    0x00000003, 0x00000030, 0x00000031, 0x00000310, 0x00000032, 0x00000320, 0x00000321, 0x00003210,
    0x00000004, 0x00000040, 0x00000041, 0x00000410, 0x00000042, 0x00000420, 0x00000421, 0x00004210,
    0x00000043, 0x00000430, 0x00000431, 0x00004310, 0x00000432, 0x00004320, 0x00004321, 0x00043210,
    0x00000005, 0x00000050, 0x00000051, 0x00000510, 0x00000052, 0x00000520, 0x00000521, 0x00005210,
    0x00000053, 0x00000530, 0x00000531, 0x00005310, 0x00000532, 0x00005320, 0x00005321, 0x00053210,
    0x00000054, 0x00000540, 0x00000541, 0x00005410, 0x00000542, 0x00005420, 0x00005421, 0x00054210,
    0x00000543, 0x00005430, 0x00005431, 0x00054310, 0x00005432, 0x00054320, 0x00054321, 0x00543210,
    0x00000006, 0x00000060, 0x00000061, 0x00000610, 0x00000062, 0x00000620, 0x00000621, 0x00006210,
    0x00000063, 0x00000630, 0x00000631, 0x00006310, 0x00000632, 0x00006320, 0x00006321, 0x00063210,
    0x00000064, 0x00000640, 0x00000641, 0x00006410, 0x00000642, 0x00006420, 0x00006421, 0x00064210,
    0x00000643, 0x00006430, 0x00006431, 0x00064310, 0x00006432, 0x00064320, 0x00064321, 0x00643210,
    0x00000065, 0x00000650, 0x00000651, 0x00006510, 0x00000652, 0x00006520, 0x00006521, 0x00065210,
    0x00000653, 0x00006530, 0x00006531, 0x00065310, 0x00006532, 0x00065320, 0x00065321, 0x00653210,
    0x00000654, 0x00006540, 0x00006541, 0x00065410, 0x00006542, 0x00065420, 0x00065421, 0x00654210,
    0x00006543, 0x00065430, 0x00065431, 0x00654310, 0x00065432, 0x00654320, 0x00654321, 0x06543210,
    0x00000007, 0x00000070, 0x00000071, 0x00000710, 0x00000072, 0x00000720, 0x00000721, 0x00007210,
    0x00000073, 0x00000730, 0x00000731, 0x00007310, 0x00000732, 0x00007320, 0x00007321, 0x00073210,
    0x00000074, 0x00000740, 0x00000741, 0x00007410, 0x00000742, 0x00007420, 0x00007421, 0x00074210,
    0x00000743, 0x00007430, 0x00007431, 0x00074310, 0x00007432, 0x00074320, 0x00074321, 0x00743210,
    0x00000075, 0x00000750, 0x00000751, 0x00007510, 0x00000752, 0x00007520, 0x00007521, 0x00075210,
    0x00000753, 0x00007530, 0x00007531, 0x00075310, 0x00007532, 0x00075320, 0x00075321, 0x00753210,
    0x00000754, 0x00007540, 0x00007541, 0x00075410, 0x00007542, 0x00075420, 0x00075421, 0x00754210,
    0x00007543, 0x00075430, 0x00075431, 0x00754310, 0x00075432, 0x00754320, 0x00754321, 0x07543210,
    0x00000076, 0x00000760, 0x00000761, 0x00007610, 0x00000762, 0x00007620, 0x00007621, 0x00076210,
    0x00000763, 0x00007630, 0x00007631, 0x00076310, 0x00007632, 0x00076320, 0x00076321, 0x00763210,
    0x00000764, 0x00007640, 0x00007641, 0x00076410, 0x00007642, 0x00076420, 0x00076421, 0x00764210,
    0x00007643, 0x00076430, 0x00076431, 0x00764310, 0x00076432, 0x00764320, 0x00764321, 0x07643210,
    0x00000765, 0x00007650, 0x00007651, 0x00076510, 0x00007652, 0x00076520, 0x00076521, 0x00765210,
    0x00007653, 0x00076530, 0x00076531, 0x00765310, 0x00076532, 0x00765320, 0x00765321, 0x07653210,
    0x00007654, 0x00076540, 0x00076541, 0x00765410, 0x00076542, 0x00765420, 0x00765421, 0x07654210,
    0x00076543, 0x00765430, 0x00765431, 0x07654310, 0x00765432, 0x07654320, 0x07654321, 0x76543210,
    };
    const __m256i packed = _mm256_set1_epi32((int)lanes[_mm256_movemask_ps(m)]);
    const __m256i idx = _mm256_and_si256(
        _mm256_srlv_epi32(packed, _mm256_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28)),
        _mm256_set1_epi32(7));
    return _mm256_permutevar8x32_ps(a, idx);
}
static inline vfloat vf_mask_add(vmask m, vfloat acc, vfloat x)
{
    return _mm256_add_ps(acc, _mm256_and_ps(m, x));
}
/* acc + a * (m ? b : 0), a finite: an and instead of a 2-uop blend */
static inline vfloat vf_mask_fma(vmask m, vfloat a, vfloat b, vfloat acc)
{
    return _mm256_fmadd_ps(a, _mm256_and_ps(m, b), acc);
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
