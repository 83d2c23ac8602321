/* The backends' exp2 against double exp2: accurate <= 2 ulp and fast <= the
 * stated 1.1e-4 relative over the kernel's range; arguments that underflow
 * give exactly 0 and no result is a denormal. Render threads run with FTZ/DAZ
 * and the caller's MXCSR is restored. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <xmmintrin.h>

#include "render/render_internal.h"
#include "test_util.h"

/* ulp of the float nearest to v (v > 0, normal) */
static double ulp_of(double v)
{
    int e;
    frexp(v, &e);
    return ldexp(1.0, e - 24);
}

static void check_exp(int fast)
{
    const rbf_isa isa = tu_backend_or_skip();
    const rbf_backend *b = rbf_backend_for(isa);
    enum { N = 1 << 20 };
    float *in = malloc(N * sizeof(float)), *out = malloc(N * sizeof(float));
    assert_non_null(in);
    assert_non_null(out);
    /* dense over [-125, 127] plus the small arguments around 0 */
    for (int i = 0; i < N; ++i)
        in[i] = (i & 1) ? -125.0f + 252.0f * (float)i / N : ldexpf((float)i / N - 0.5f, -(i % 20));
    b->exp2_array(in, out, N, fast);
    double worst = 0.0, worst_rel = 0.0;
    float worst_x = 0.0f;
    for (int i = 0; i < N; ++i) {
        const double exact = exp2((double)in[i]);
        const double err = fabs(out[i] - exact);
        assert_true(out[i] >= FLT_MIN); /* normal, never denormal */
        const double ulps = err / ulp_of(exact), rel = err / exact;
        if (ulps > worst) {
            worst = ulps;
            worst_x = in[i];
        }
        worst_rel = rel > worst_rel ? rel : worst_rel;
    }
    printf("  %s %s exp2: max %.2f ulp (at x = %g), max relative %.3e\n", rbf_isa_name(isa),
           fast ? "fast" : "accurate", worst, (double)worst_x, worst_rel);
    if (fast)
        assert_true(worst_rel <= 1.1e-4);
    else
        assert_true(worst <= 2.0);
    /* underflow: exactly zero, never NaN */
    const float under[6] = {-125.5f, -126.0f, -149.0f, -1000.0f, -1e30f, -INFINITY};
    float res[6];
    b->exp2_array(under, res, 6, fast);
    for (int i = 0; i < 6; ++i)
        assert_true(res[i] == 0.0f);
    free(in);
    free(out);
}

static void accurate_exp2(void **state)
{
    (void)state;
    check_exp(0);
}

static void fast_exp2(void **state)
{
    (void)state;
    check_exp(1);
}

static unsigned seen_csr;
static void record_csr(void *user, uint32_t node)
{
    (void)user;
    (void)node;
    seen_csr = _mm_getcsr();
}

static void mxcsr_ftz_daz_inside_restored_after(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    rbf_scene *s = tu_one_particle();
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.0f, 1.0f);
    rbf_camera cam = rbf_camera_default();
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 8;
    p.isa = isa;
    const unsigned before = _mm_getcsr();
    /* round toward zero, no FTZ/DAZ: an unusual caller state to be restored */
    const unsigned caller = (before & ~0xE040u) | 0x6000u;
    _mm_setcsr(caller);
    rbf_framebuffer *fb = NULL;
    TU_EXPECT(rbf_framebuffer_create(8, 8, &fb), RBF_OK);
    rbf_trace tr = {NULL, NULL, record_csr, NULL};
    seen_csr = 0;
    rbf_status st = rbf_render_traced(s, &cam, &tf, 1, &p, fb, NULL, &tr);
    const unsigned after = _mm_getcsr();
    TU_EXPECT(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_OK); /* threaded path too */
    const unsigned after_threads = _mm_getcsr();
    _mm_setcsr(before);
    assert_int_equal(st, RBF_OK);
    printf("  caller MXCSR %#x, inside %#x, after %#x / %#x\n", caller, seen_csr, after, after_threads);
    assert_true((seen_csr & 0x8040u) == 0x8040u); /* FTZ and DAZ while rendering */
    assert_true((seen_csr & 0x6000u) == 0);       /* and round to nearest */
    assert_int_equal(after, caller);
    assert_int_equal(after_threads, caller);
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(accurate_exp2),
        cmocka_unit_test(fast_exp2),
        cmocka_unit_test(mxcsr_ftz_daz_inside_restored_after),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
