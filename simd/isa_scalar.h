/* Scalar backend: one lane. Plain C float arithmetic (no FMA contraction:
 * -std=c99 sets -ffp-contract=off), the reference the SIMD backends are
 * compared with. */
#ifndef RBF_ISA_SCALAR_H
#define RBF_ISA_SCALAR_H
#include <math.h>
#include <stdint.h>
#include <string.h>

#define RBF_LANES 1
#define RBF_PACKET_W 1
#define RBF_PACKET_H 1
#define RBF_ISA_SUFFIX scalar
#define RBF_ISA_ENUM RBF_ISA_SCALAR

/* Clamp of exp2 arguments: 2^-125 * p (p >= 0.707) is still a normal float, so
 * clamped lanes never produce denormals (which are ~10x slower without FTZ). */
#define RBF_EXP2_MIN_ARG (-125.0f)
#define RBF_EXP2_MAX_ARG (127.0f)

typedef float vfloat;
typedef int vmask;

static inline vfloat vf_set1(float s) { return s; }
static inline vfloat vf_load(const float *p) { return *p; }
static inline void vf_store(float *p, vfloat a) { *p = a; }
static inline vfloat vf_loadu(const float *p) { return *p; }
static inline void vf_storeu(float *p, vfloat a) { *p = a; }
static inline vfloat vf_lane_index(void) { return 0.0f; }
static inline unsigned vm_bits(vmask m) { return m ? 1u : 0u; }
static inline vfloat vf_add(vfloat a, vfloat b) { return a + b; }
static inline vfloat vf_sub(vfloat a, vfloat b) { return a - b; }
static inline vfloat vf_mul(vfloat a, vfloat b) { return a * b; }
static inline vfloat vf_div(vfloat a, vfloat b) { return a / b; }
static inline vfloat vf_min(vfloat a, vfloat b) { return a < b ? a : b; }
static inline vfloat vf_max(vfloat a, vfloat b) { return a > b ? a : b; }
static inline vfloat vf_sqrt(vfloat a) { return sqrtf(a); }
static inline vfloat vf_rsqrt_est(vfloat a) { return 1.0f / sqrtf(a); }
static inline vfloat vf_fma(vfloat a, vfloat b, vfloat c) { return a * b + c; }
static inline vfloat vf_fnma(vfloat a, vfloat b, vfloat c) { return c - a * b; }
static inline vfloat vf_floor(vfloat a) { return floorf(a); }
static inline vfloat vf_ceil(vfloat a) { return ceilf(a); }
static inline vfloat vf_frac(vfloat a) { return a - floorf(a); }
static inline vfloat vf_pow2i(vfloat n)
{
    uint32_t bits = (uint32_t)((int32_t)n + 127) << 23;
    float r;
    memcpy(&r, &bits, sizeof r);
    return r;
}
static inline vfloat vf_exp2_clamp(vfloat x)
{
    return x < RBF_EXP2_MIN_ARG ? RBF_EXP2_MIN_ARG : (x > RBF_EXP2_MAX_ARG ? RBF_EXP2_MAX_ARG : x);
}
/* the clamp where the kernel rows discard the lanes outside it (packet.h) */
static inline vfloat vf_exp2_clamp_kept(vfloat x) { return vf_exp2_clamp(x); }
static inline vfloat vf_ldexp_floor(vfloat p, vfloat x) { return p * vf_pow2i(floorf(x)); }
static inline vfloat vf_gather(const float *t, vfloat i) { return t[(int)i]; }
static inline vmask vf_lt(vfloat a, vfloat b) { return a < b; }
static inline vmask vf_le(vfloat a, vfloat b) { return a <= b; }
static inline vmask vf_gt(vfloat a, vfloat b) { return a > b; }
static inline vmask vf_ge(vfloat a, vfloat b) { return a >= b; }
static inline vmask vm_and(vmask a, vmask b) { return a && b; }
static inline vmask vm_or(vmask a, vmask b) { return a || b; }
static inline vmask vm_andnot(vmask a, vmask b) { return a && !b; }
static inline int vm_any(vmask m) { return m; }
static inline int vm_count(vmask m) { return m ? 1 : 0; }
static inline vfloat vf_select(vmask m, vfloat a, vfloat b) { return m ? a : b; }
static inline vfloat vf_compress(vmask m, vfloat a) { (void)m; return a; }
static inline vfloat vf_mask_add(vmask m, vfloat acc, vfloat x) { return m ? acc + x : acc; }
static inline vfloat vf_mask_fma(vmask m, vfloat a, vfloat b, vfloat acc)
{
    return m ? a * b + acc : acc;
}
static inline float vf_hmin(vfloat a) { return a; }
static inline float vf_hmax(vfloat a) { return a; }
static inline float vf_hsum(vfloat a) { return a; }

#endif
