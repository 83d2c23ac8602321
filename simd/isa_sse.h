/* SSE4.1 backend: 4 lanes, packets of 2x2 rays (the squarest 4-ray shape, so
 * the rays of a packet stay close together deep into the volume). No FMA:
 * vf_fma is a multiply and an add. */
#ifndef RBF_ISA_SSE_H
#define RBF_ISA_SSE_H
#if !defined(__SSE4_1__)
#error "isa_sse.h needs -msse4.1"
#endif
#include <smmintrin.h>

#define RBF_LANES 4
#define RBF_PACKET_W 2
#define RBF_PACKET_H 2
#define RBF_ISA_SUFFIX sse
#define RBF_ISA_ENUM RBF_ISA_SSE

/* Clamp of exp2 arguments: 2^-125 * p (p >= 0.707) is still a normal float, so
 * clamped lanes never produce denormals (which are ~10x slower without FTZ). */
#define RBF_EXP2_MIN_ARG (-125.0f)
#define RBF_EXP2_MAX_ARG (127.0f)

typedef __m128 vfloat;
typedef __m128 vmask;

static inline vfloat vf_set1(float s) { return _mm_set1_ps(s); }
static inline vfloat vf_load(const float *p) { return _mm_load_ps(p); }
static inline void vf_store(float *p, vfloat a) { _mm_store_ps(p, a); }
static inline vfloat vf_loadu(const float *p) { return _mm_loadu_ps(p); }
static inline void vf_storeu(float *p, vfloat a) { _mm_storeu_ps(p, a); }
static inline vfloat vf_lane_index(void) { return _mm_setr_ps(0, 1, 2, 3); }
static inline unsigned vm_bits(vmask m) { return (unsigned)_mm_movemask_ps(m); }
static inline vfloat vf_add(vfloat a, vfloat b) { return _mm_add_ps(a, b); }
static inline vfloat vf_sub(vfloat a, vfloat b) { return _mm_sub_ps(a, b); }
static inline vfloat vf_mul(vfloat a, vfloat b) { return _mm_mul_ps(a, b); }
static inline vfloat vf_div(vfloat a, vfloat b) { return _mm_div_ps(a, b); }
static inline vfloat vf_min(vfloat a, vfloat b) { return _mm_min_ps(a, b); }
static inline vfloat vf_max(vfloat a, vfloat b) { return _mm_max_ps(a, b); }
static inline vfloat vf_sqrt(vfloat a) { return _mm_sqrt_ps(a); }
static inline vfloat vf_rsqrt_est(vfloat a) { return _mm_rsqrt_ps(a); } /* 1.5 2^-12 */
static inline vfloat vf_fma(vfloat a, vfloat b, vfloat c) { return _mm_add_ps(_mm_mul_ps(a, b), c); }
static inline vfloat vf_fnma(vfloat a, vfloat b, vfloat c) { return _mm_sub_ps(c, _mm_mul_ps(a, b)); }
static inline vfloat vf_floor(vfloat a) { return _mm_floor_ps(a); }
static inline vfloat vf_ceil(vfloat a) { return _mm_ceil_ps(a); }
static inline vfloat vf_frac(vfloat a) { return _mm_sub_ps(a, _mm_floor_ps(a)); }
static inline vfloat vf_exp2_clamp(vfloat x)
{
    return _mm_min_ps(_mm_max_ps(x, _mm_set1_ps(RBF_EXP2_MIN_ARG)), _mm_set1_ps(RBF_EXP2_MAX_ARG));
}
/* the clamp where the kernel rows discard the lanes outside it (packet.h) */
static inline vfloat vf_exp2_clamp_kept(vfloat x) { return x; }
/* floor(x) added to p's exponent field (p in [1, 2), floor(x) >= -125: the
 * result stays normal) */
static inline vfloat vf_ldexp_floor(vfloat p, vfloat x)
{
    const __m128i n = _mm_slli_epi32(_mm_cvtps_epi32(_mm_floor_ps(x)), 23);
    return _mm_castsi128_ps(_mm_add_epi32(_mm_castps_si128(p), n));
}
static inline vfloat vf_gather(const float *t, vfloat i)
{
    __m128i k = _mm_cvttps_epi32(i);
    return _mm_setr_ps(t[_mm_extract_epi32(k, 0)], t[_mm_extract_epi32(k, 1)],
                       t[_mm_extract_epi32(k, 2)], t[_mm_extract_epi32(k, 3)]);
}
static inline vmask vf_lt(vfloat a, vfloat b) { return _mm_cmplt_ps(a, b); }
static inline vmask vf_le(vfloat a, vfloat b) { return _mm_cmple_ps(a, b); }
static inline vmask vf_gt(vfloat a, vfloat b) { return _mm_cmpgt_ps(a, b); }
static inline vmask vf_ge(vfloat a, vfloat b) { return _mm_cmpge_ps(a, b); }
static inline vmask vm_and(vmask a, vmask b) { return _mm_and_ps(a, b); }
static inline vmask vm_or(vmask a, vmask b) { return _mm_or_ps(a, b); }
static inline vmask vm_andnot(vmask a, vmask b) { return _mm_andnot_ps(b, a); }
static inline int vm_any(vmask m) { return _mm_movemask_ps(m) != 0; }
/* a table, not __builtin_popcount: SSE4.1 does not imply POPCNT, and the
 * libgcc call it became took 5% of a frame */
static inline int vm_count(vmask m)
{
    static const unsigned char bits[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
    return bits[_mm_movemask_ps(m)];
}
static inline vfloat vf_select(vmask m, vfloat a, vfloat b) { return _mm_blendv_ps(b, a, m); }
/* The selected lanes moved to the front (a byte shuffle per mask value). */
static inline vfloat vf_compress(vmask m, vfloat a)
{
#define L4(i) 4 * (i), 4 * (i) + 1, 4 * (i) + 2, 4 * (i) + 3
    static const unsigned char lanes[16][16] __attribute__((aligned(16))) = {
    {L4(0), L4(0), L4(0), L4(0)},
    {L4(0), L4(0), L4(0), L4(0)},
    {L4(1), L4(0), L4(0), L4(0)},
    {L4(0), L4(1), L4(0), L4(0)},
    {L4(2), L4(0), L4(0), L4(0)},
    {L4(0), L4(2), L4(0), L4(0)},
    {L4(1), L4(2), L4(0), L4(0)},
    {L4(0), L4(1), L4(2), L4(0)},
    {L4(3), L4(0), L4(0), L4(0)},
    {L4(0), L4(3), L4(0), L4(0)},
    {L4(1), L4(3), L4(0), L4(0)},
    {L4(0), L4(1), L4(3), L4(0)},
    {L4(2), L4(3), L4(0), L4(0)},
    {L4(0), L4(2), L4(3), L4(0)},
    {L4(1), L4(2), L4(3), L4(0)},
    {L4(0), L4(1), L4(2), L4(3)},
    };
#undef L4
    const __m128i ctl = _mm_load_si128((const __m128i *)lanes[_mm_movemask_ps(m)]);
    return _mm_castsi128_ps(_mm_shuffle_epi8(_mm_castps_si128(a), ctl));
}
static inline vfloat vf_mask_add(vmask m, vfloat acc, vfloat x)
{
    return _mm_add_ps(acc, _mm_and_ps(m, x));
}
static inline vfloat vf_mask_fma(vmask m, vfloat a, vfloat b, vfloat acc)
{
    return _mm_add_ps(acc, _mm_and_ps(m, _mm_mul_ps(a, b)));
}
static inline float vf_hmin(vfloat a)
{
    a = _mm_min_ps(a, _mm_shuffle_ps(a, a, _MM_SHUFFLE(1, 0, 3, 2)));
    a = _mm_min_ps(a, _mm_shuffle_ps(a, a, _MM_SHUFFLE(2, 3, 0, 1)));
    return _mm_cvtss_f32(a);
}
static inline float vf_hmax(vfloat a)
{
    a = _mm_max_ps(a, _mm_shuffle_ps(a, a, _MM_SHUFFLE(1, 0, 3, 2)));
    a = _mm_max_ps(a, _mm_shuffle_ps(a, a, _MM_SHUFFLE(2, 3, 0, 1)));
    return _mm_cvtss_f32(a);
}
static inline float vf_hsum(vfloat a)
{
    a = _mm_add_ps(a, _mm_shuffle_ps(a, a, _MM_SHUFFLE(1, 0, 3, 2)));
    a = _mm_add_ps(a, _mm_shuffle_ps(a, a, _MM_SHUFFLE(2, 3, 0, 1)));
    return _mm_cvtss_f32(a);
}

#endif
