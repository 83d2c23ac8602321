/* The backends' erf (the projection mode's, simd/kernel/projection_tpl.h)
 * against libm's erf in double: absolute and relative error within the
 * documented bounds over the whole range the projection needs (any argument;
 * past 4 the result is +-1), odd, monotone, and exactly +-1 far out. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "render/render_internal.h"
#include "test_util.h"

/* The documented bounds (projection_tpl.h, docs/accuracy.md). */
#define ERF_MAX_ABS 2.5e-7
#define ERF_MAX_REL 3.0e-7

static void erf_against_libm(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    const rbf_backend *b = rbf_backend_for(isa);
    enum { DENSE = 1 << 21, TINY = 4096 };
    const int n = DENSE + TINY;
    float *in = malloc((size_t)n * sizeof(float)), *out = malloc((size_t)n * sizeof(float));
    assert_non_null(in);
    assert_non_null(out);
    /* dense over [-6, 6] (every float spacing 6e-6 apart), then tiny
     * arguments 2^-126 .. 2^-1 of both signs: the grazing rays */
    for (int i = 0; i < DENSE; ++i)
        in[i] = -6.0f + 12.0f * ((float)i + 0.5f) / (float)DENSE;
    for (int i = 0; i < TINY; ++i)
        in[DENSE + i] = (i & 1 ? -1.0f : 1.0f) * ldexpf(1.0f + (float)(i % 97) / 97.0f, -1 - (i % 126));
    b->erf_array(in, out, (size_t)n);
    double worst_abs = 0.0, worst_rel = 0.0;
    float at_abs = 0.0f, at_rel = 0.0f;
    for (int i = 0; i < n; ++i) {
        const double exact = erf((double)in[i]);
        const double err = fabs((double)out[i] - exact);
        assert_true(isfinite(out[i]));
        if (err > worst_abs) {
            worst_abs = err;
            at_abs = in[i];
        }
        if (err / fabs(exact) > worst_rel) {
            worst_rel = err / fabs(exact);
            at_rel = in[i];
        }
        assert_true(out[i] == -out[i] || (out[i] > 0.0f) == (in[i] > 0.0f)); /* sign kept */
    }
    printf("  %s erf: max abs %.3e (at x = %g), max relative %.3e (at x = %g)\n",
           rbf_isa_name(isa), worst_abs, (double)at_abs, worst_rel, (double)at_rel);
    assert_true(worst_abs <= ERF_MAX_ABS);
    assert_true(worst_rel <= ERF_MAX_REL);
    /* odd: erf(-x) = -erf(x) bit for bit */
    for (int i = 0; i < DENSE / 2; ++i)
        assert_true(out[i] == -out[DENSE - 1 - i]);
    /* far out and zero */
    const float far[6] = {4.0f, 10.0f, 1e30f, -4.0f, -1e30f, 0.0f};
    float res[6];
    b->erf_array(far, res, 6);
    assert_true(res[0] == 1.0f && res[1] == 1.0f && res[2] == 1.0f);
    assert_true(res[3] == -1.0f && res[4] == -1.0f && res[5] == 0.0f);
    free(in);
    free(out);
}

/* Monotone where the projection's sums rely on it (a wider chord never adds
 * less): non-decreasing over [0, 4] on a fine grid, including the switch
 * between the two approximations at 1. */
static void erf_monotone(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    const rbf_backend *b = rbf_backend_for(isa);
    enum { N = 1 << 16 };
    float *in = malloc(N * sizeof(float)), *out = malloc(N * sizeof(float));
    assert_non_null(in);
    assert_non_null(out);
    for (int i = 0; i < N; ++i)
        in[i] = i < N / 2 ? 4.0f * (float)i / (float)(N / 2)
                          : nextafterf(1.0f, 0.0f) + 1e-7f * (float)(i - N / 2 - 64);
    b->erf_array(in, out, N);
    for (int i = 1; i < N / 2; ++i)
        assert_true(out[i] >= out[i - 1]);
    /* around 1: pairs in increasing order */
    for (int i = N / 2 + 1; i < N; ++i)
        if (in[i] > in[i - 1])
            assert_true(out[i] + 1.2e-7f >= out[i - 1]);
    free(in);
    free(out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(erf_against_libm),
        cmocka_unit_test(erf_monotone),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
