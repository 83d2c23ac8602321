/* Scene generators: deterministic from the seed, N respected, positions and
 * radii within the documented bounds, the uniform radius formula. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "scenes.h"

static const size_t sizes[] = {1, 2, 3, 7, 63, 64, 100, 1000, 1536, 12345};

static int same_arrays(const rbft_particles *a, const rbft_particles *b)
{
    size_t n = a->n;
    if (a->n != b->n || a->num_fields != b->num_fields || a->radius != b->radius ||
        a->value != b->value || !a->radii != !b->radii || !a->values != !b->values ||
        !a->fields != !b->fields)
        return 0;
    if (memcmp(a->xyz, b->xyz, 3 * n * sizeof(float)) != 0)
        return 0;
    if (a->radii && memcmp(a->radii, b->radii, n * sizeof(float)) != 0)
        return 0;
    if (a->values && memcmp(a->values, b->values, n * sizeof(float)) != 0)
        return 0;
    if (a->fields && memcmp(a->fields, b->fields, n * sizeof(uint32_t)) != 0)
        return 0;
    return 1;
}

static void test_deterministic_from_seed(void **state)
{
    int k;
    (void)state;
    for (k = 0; k < RBFT_SCENE_COUNT; ++k) {
        rbft_particles a, b, c;
        assert_int_equal(rbft_scene_generate((rbft_scene_kind)k, 5000, 42, &a, NULL), RBFT_OK);
        assert_int_equal(rbft_scene_generate((rbft_scene_kind)k, 5000, 42, &b, NULL), RBFT_OK);
        assert_int_equal(rbft_scene_generate((rbft_scene_kind)k, 5000, 43, &c, NULL), RBFT_OK);
        assert_true(same_arrays(&a, &b));
        assert_int_equal(c.n, 5000);
        assert_memory_not_equal(a.xyz, c.xyz, 3 * 5000 * sizeof(float));
        rbft_particles_free(&a);
        rbft_particles_free(&b);
        rbft_particles_free(&c);
    }
}

static void test_n_respected_and_bounds(void **state)
{
    size_t s;
    int k;
    (void)state;
    for (k = 0; k < RBFT_SCENE_COUNT; ++k) {
        for (s = 0; s < sizeof sizes / sizeof sizes[0]; ++s) {
            rbft_particles p;
            size_t i, n = sizes[s];
            rbft_error err;
            assert_int_equal(rbft_scene_generate((rbft_scene_kind)k, n, 7, &p, &err), RBFT_OK);
            assert_int_equal(p.n, n);
            assert_non_null(p.xyz);
            assert_true(p.num_fields >= 1);
            for (i = 0; i < 3 * n; ++i) {
                assert_true(p.xyz[i] >= 0.0f);
                assert_true(p.xyz[i] <= 1.0f);
            }
            for (i = 0; i < n; ++i) {
                float r = p.radii ? p.radii[i] : p.radius;
                float v = p.values ? p.values[i] : p.value;
                assert_true(r > 0.0f && isfinite(r));
                assert_true(isfinite(v));
                if (p.fields)
                    assert_true(p.fields[i] < p.num_fields);
            }
            rbft_particles_free(&p);
        }
    }
}

static void test_uniform_layout(void **state)
{
    size_t s;
    (void)state;
    for (s = 0; s < sizeof sizes / sizeof sizes[0]; ++s) {
        rbft_particles p;
        size_t n = sizes[s], i;
        double expect = 0.5 * pow((double)n, -1.0 / 3.0);
        assert_int_equal(rbft_scene_generate(RBFT_SCENE_UNIFORM, n, 1, &p, NULL), RBFT_OK);
        assert_null(p.radii);
        assert_null(p.values);
        assert_null(p.fields);
        assert_int_equal(p.num_fields, 1);
        assert_true(p.value == 1.0f);
        assert_true(fabs(p.radius - expect) <= 1e-6 * expect);
        for (i = 0; i < 3 * n; ++i)
            assert_true(p.xyz[i] < 1.0f); /* [0, 1) */
        rbft_particles_free(&p);
    }
    {
        /* Uniform in the cube: the mean is 0.5 and the variance 1/12 per axis. */
        rbft_particles p;
        double sum[3] = {0, 0, 0}, sq[3] = {0, 0, 0};
        size_t i, n = 200000;
        int a;
        assert_int_equal(rbft_scene_generate(RBFT_SCENE_UNIFORM, n, 3, &p, NULL), RBFT_OK);
        for (i = 0; i < n; ++i)
            for (a = 0; a < 3; ++a) {
                double x = p.xyz[3 * i + (size_t)a];
                sum[a] += x;
                sq[a] += x * x;
            }
        for (a = 0; a < 3; ++a) {
            double m = sum[a] / (double)n, var = sq[a] / (double)n - m * m;
            assert_true(fabs(m - 0.5) < 0.005);
            assert_true(fabs(var - 1.0 / 12.0) < 0.002);
        }
        rbft_particles_free(&p);
    }
}

static void test_clustered_layout(void **state)
{
    rbft_particles p;
    size_t i, n = 50000;
    float rmin = 1e9f, rmax = 0.0f;
    int vary_v = 0;
    (void)state;
    assert_int_equal(rbft_scene_generate(RBFT_SCENE_CLUSTERED, n, 5, &p, NULL), RBFT_OK);
    assert_non_null(p.radii);
    assert_non_null(p.values);
    assert_null(p.fields);
    for (i = 0; i < n; ++i) {
        if (p.radii[i] < rmin) rmin = p.radii[i];
        if (p.radii[i] > rmax) rmax = p.radii[i];
        if (p.values[i] != p.values[0]) vary_v = 1;
    }
    assert_true(rmax > 1.5f * rmin); /* varied radii */
    assert_true(vary_v);
    rbft_particles_free(&p);
}

static void test_nanosphere_layout(void **state)
{
    rbft_particles p;
    size_t i, n = 20000, count[2] = {0, 0};
    (void)state;
    assert_int_equal(rbft_scene_generate(RBFT_SCENE_NANOSPHERE, n, 9, &p, NULL), RBFT_OK);
    assert_int_equal(p.num_fields, 2);
    assert_non_null(p.fields);
    assert_non_null(p.radii);
    assert_null(p.values);
    for (i = 0; i < n; ++i) {
        double d2 = 0.0;
        int a;
        for (a = 0; a < 3; ++a) {
            double x = p.xyz[3 * i + (size_t)a] - 0.5;
            d2 += x * x;
        }
        /* radius 0.45 plus at most 0.15 h of jitter per axis (h < 0.03 here) */
        assert_true(sqrt(d2) <= 0.45 + 0.01);
        count[p.fields[i]]++;
    }
    /* two species in (almost) equal numbers, species-dependent radii */
    assert_true(count[0] > n * 4 / 10 && count[1] > n * 4 / 10);
    for (i = 1; i < n; ++i)
        if (p.fields[i] != p.fields[0])
            break;
    assert_true(i < n);
    assert_true(p.radii[i] != p.radii[0]);
    rbft_particles_free(&p);
}

static void test_absurd_n_fails_cleanly(void **state)
{
    rbft_particles p;
    rbft_error err;
    int k;
    (void)state;
    for (k = 0; k < RBFT_SCENE_COUNT; ++k) {
        memset(&p, 0xff, sizeof p);
        assert_int_equal(rbft_scene_generate((rbft_scene_kind)k, 0, 1, &p, &err),
                         RBFT_ERR_ARGUMENT);
        assert_null(p.xyz);
        assert_int_equal(p.n, 0);
        assert_int_equal(rbft_scene_generate((rbft_scene_kind)k, RBFT_MAX_PARTICLES + 1, 1, &p,
                                             &err),
                         RBFT_ERR_ARGUMENT);
        assert_non_null(strstr(err.message, "out of range"));
        assert_int_equal(rbft_scene_generate((rbft_scene_kind)k, UINT64_MAX, 1, &p, &err),
                         RBFT_ERR_ARGUMENT);
        assert_null(p.xyz);
    }
    assert_int_equal(rbft_scene_generate(RBFT_SCENE_COUNT, 10, 1, &p, &err), RBFT_ERR_ARGUMENT);
}

static void test_ten_million(void **state)
{
    rbft_particles p;
    (void)state;
    assert_int_equal(rbft_scene_generate(RBFT_SCENE_UNIFORM, 10000000, 1, &p, NULL), RBFT_OK);
    assert_int_equal(p.n, 10000000);
    assert_true(fabs(p.radius - 0.5 / cbrt(1e7)) < 1e-9);
    rbft_particles_free(&p);
}

static void test_names_and_presets(void **state)
{
    rbft_scene_kind kind;
    rbft_error err;
    int k;
    (void)state;
    for (k = 0; k < RBFT_SCENE_COUNT; ++k) {
        rbft_particles p;
        rbft_preset pre;
        int f, i;
        assert_int_equal(rbft_scene_from_name(rbft_scene_name((rbft_scene_kind)k), &kind, &err),
                         RBFT_OK);
        assert_int_equal(kind, k);
        assert_int_equal(rbft_scene_generate((rbft_scene_kind)k, 3000, 1, &p, NULL), RBFT_OK);
        assert_int_equal(rbft_scene_preset((rbft_scene_kind)k, &p, &pre, &err), RBFT_OK);
        assert_int_equal(pre.tfns.count, (int)p.num_fields);
        assert_true(pre.dt > 0.0f);
        for (f = 0; f < pre.tfns.count; ++f) {
            assert_true(pre.tfns.num_points[f] >= 2);
            for (i = 1; i < pre.tfns.num_points[f]; ++i)
                assert_true(pre.tfns.points[f][i].x > pre.tfns.points[f][i - 1].x);
        }
        assert_int_equal(rbft_particles_preset(&p, &pre, &err), RBFT_OK);
        assert_int_equal(pre.tfns.count, (int)p.num_fields);
        rbft_particles_free(&p);
    }
    assert_int_equal(rbft_scene_from_name("cube", &kind, &err), RBFT_ERR_ARGUMENT);
    assert_non_null(strstr(err.message, "cube"));
}

static void test_ramps(void **state)
{
    rbf_tfn_point pts[RBFT_MAX_TFN_POINTS];
    const char *names[] = {"gray", "hot", "cool", "viridis", "rainbow"};
    rbft_error err;
    int n, i, k;
    (void)state;
    for (k = 0; k < 5; ++k) {
        assert_int_equal(rbft_tfn_ramp(names[k], 0.5f, 2.0f, 3.0f, pts, &n, &err), RBFT_OK);
        assert_true(n >= 2);
        assert_true(pts[0].x == 0.5f && pts[0].rgba[3] == 0.0f);
        assert_true(pts[n - 1].x == 2.0f && pts[n - 1].rgba[3] == 3.0f);
        for (i = 1; i < n; ++i)
            assert_true(pts[i].x > pts[i - 1].x);
    }
    assert_int_equal(rbft_tfn_ramp("plasma", 0.0f, 1.0f, 1.0f, pts, &n, &err), RBFT_ERR_ARGUMENT);
    assert_int_equal(rbft_tfn_ramp("gray", 1.0f, 1.0f, 1.0f, pts, &n, &err), RBFT_ERR_ARGUMENT);
}

static void test_rng_reference_values(void **state)
{
    /* splitmix64 seeding + xoshiro256**: fixed outputs guard determinism
     * across refactors (values computed by this implementation at seed 0). */
    rbft_rng a, b;
    int i;
    (void)state;
    rbft_rng_seed(&a, 0);
    rbft_rng_seed(&b, 0);
    for (i = 0; i < 100; ++i)
        assert_true(rbft_rng_next(&a) == rbft_rng_next(&b));
    rbft_rng_seed(&a, 0);
    assert_true(a.s[0] == 0xE220A8397B1DCDAFull); /* splitmix64(0), first output */
    for (i = 0; i < 1000; ++i) {
        double u = rbft_rng_uniform(&a);
        assert_true(u >= 0.0 && u < 1.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_deterministic_from_seed),
        cmocka_unit_test(test_n_respected_and_bounds),
        cmocka_unit_test(test_uniform_layout),
        cmocka_unit_test(test_clustered_layout),
        cmocka_unit_test(test_nanosphere_layout),
        cmocka_unit_test(test_absurd_n_fails_cleanly),
        cmocka_unit_test(test_ten_million),
        cmocka_unit_test(test_names_and_presets),
        cmocka_unit_test(test_ramps),
        cmocka_unit_test(test_rng_reference_values),
    };
    return cmocka_run_group_tests_name("tools_scenes", tests, NULL, NULL);
}
