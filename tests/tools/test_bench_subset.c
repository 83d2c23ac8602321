/* rbfbench --subset (tools/rbfbench/bench_subset.h): every particle is tagged with its
 * index in every per-particle array, so a subset tells which particles it kept.
 * Checks: exactly N distinct particles of the original, in the original order;
 * every array kept its particle's entries; the subsets of one seed are nested
 * across N; other seeds pick others; the picks are spread over the whole set
 * (not a prefix); bad N is refused and leaves the particles as they were. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "bench_subset.h"
#include "scenes.h"

#define FULL 5000

/* xyz = (i, -i, 0.5 i), radius 0.25 i + 1, value 2 i, field i % 3, attribute
 * -3 i: every array says which particle an entry belongs to (exact in float). */
static void tagged(rbft_particles *p, size_t n, int with_arrays)
{
    size_t i;
    assert_int_equal(rbft_particles_alloc(p, n, with_arrays, with_arrays, with_arrays, NULL),
                     RBFT_OK);
    p->num_fields = 3;
    p->radius = 0.75f;
    p->value = 1.5f;
    if (with_arrays) {
        p->attribute = (float *)malloc(n * sizeof(float));
        assert_non_null(p->attribute);
    }
    for (i = 0; i < n; ++i) {
        p->xyz[3 * i] = (float)i;
        p->xyz[3 * i + 1] = -(float)i;
        p->xyz[3 * i + 2] = 0.5f * (float)i;
        if (with_arrays) {
            p->radii[i] = 0.25f * (float)i + 1.0f;
            p->values[i] = 2.0f * (float)i;
            p->fields[i] = (uint32_t)(i % 3);
            p->attribute[i] = -3.0f * (float)i;
        }
    }
}

/* The original indices of s's particles (checked against every array) into
 * idx, and a membership flag per original index into in (FULL entries). */
static void kept_indices(const rbft_particles *s, size_t *idx, unsigned char *in)
{
    size_t k;
    memset(in, 0, FULL);
    for (k = 0; k < s->n; ++k) {
        const size_t i = (size_t)s->xyz[3 * k];
        assert_true(i < FULL);
        assert_true(s->xyz[3 * k] == (float)i);
        assert_true(s->xyz[3 * k + 1] == -(float)i);
        assert_true(s->xyz[3 * k + 2] == 0.5f * (float)i);
        if (s->radii) {
            assert_true(s->radii[k] == 0.25f * (float)i + 1.0f);
            assert_true(s->values[k] == 2.0f * (float)i);
            assert_int_equal(s->fields[k], i % 3);
            assert_true(s->attribute[k] == -3.0f * (float)i);
        }
        if (k > 0)
            assert_true(i > idx[k - 1]); /* original order, so all distinct */
        idx[k] = i;
        in[i] = 1;
    }
}

static void test_exact_distinct_and_attributes_follow(void **state)
{
    static const size_t sizes[] = {1, 2, 10, 100, 1000, 2500, FULL - 1, FULL};
    size_t *idx = (size_t *)malloc(FULL * sizeof *idx);
    unsigned char *in = (unsigned char *)malloc(FULL);
    size_t k;
    (void)state;
    assert_non_null(idx);
    assert_non_null(in);
    for (k = 0; k < sizeof sizes / sizeof *sizes; ++k) {
        rbft_particles p;
        tagged(&p, FULL, 1);
        assert_int_equal(rbft_particles_subset(&p, sizes[k], 7, NULL), RBFT_OK);
        assert_int_equal(p.n, sizes[k]);
        assert_int_equal(p.num_fields, 3);
        kept_indices(&p, idx, in);
        rbft_particles_free(&p);
    }
    free(idx);
    free(in);
}

static void test_nested_across_sizes(void **state)
{
    static const size_t sizes[] = {1, 10, 100, 1000, 4000};
    size_t *idx = (size_t *)malloc(FULL * sizeof *idx), i, k;
    unsigned char *in = (unsigned char *)malloc(FULL), *prev = (unsigned char *)calloc(FULL, 1);
    (void)state;
    assert_non_null(idx);
    assert_non_null(in);
    assert_non_null(prev);
    for (k = 0; k < sizeof sizes / sizeof *sizes; ++k) {
        rbft_particles p;
        size_t common = 0, before = 0;
        tagged(&p, FULL, 1);
        assert_int_equal(rbft_particles_subset(&p, sizes[k], 42, NULL), RBFT_OK);
        kept_indices(&p, idx, in);
        for (i = 0; i < FULL; ++i) {
            before += prev[i];
            common += prev[i] && in[i];
        }
        assert_int_equal(common, before); /* the smaller subset lies inside this one */
        memcpy(prev, in, FULL);
        rbft_particles_free(&p);
    }
    free(idx);
    free(in);
    free(prev);
}

static void test_seeds_and_spread(void **state)
{
    size_t *idx = (size_t *)malloc(FULL * sizeof *idx), *other = (size_t *)malloc(FULL * sizeof *other);
    unsigned char *in = (unsigned char *)malloc(FULL);
    size_t k, decile[10] = {0};
    rbft_particles a, b, c;
    (void)state;
    assert_non_null(idx);
    assert_non_null(other);
    assert_non_null(in);
    tagged(&a, FULL, 0);
    tagged(&b, FULL, 0);
    tagged(&c, FULL, 0);
    assert_int_equal(rbft_particles_subset(&a, 500, 3, NULL), RBFT_OK);
    assert_int_equal(rbft_particles_subset(&b, 500, 3, NULL), RBFT_OK);
    assert_int_equal(rbft_particles_subset(&c, 500, 4, NULL), RBFT_OK);
    assert_memory_equal(a.xyz, b.xyz, 3 * 500 * sizeof(float)); /* deterministic */
    assert_memory_not_equal(a.xyz, c.xyz, 3 * 500 * sizeof(float));
    /* Constants (no arrays) stay as they were. */
    assert_null(a.radii);
    assert_null(a.values);
    assert_null(a.fields);
    assert_null(a.attribute);
    assert_true(a.radius == 0.75f && a.value == 1.5f);
    kept_indices(&a, idx, in);
    kept_indices(&c, other, in);
    /* 500 of 5000 is 50 per tenth of the file on average (hypergeometric, sd
     * about 6.4): a prefix or a stride would be far outside [20, 80]. */
    for (k = 0; k < 500; ++k)
        ++decile[idx[k] / (FULL / 10)];
    for (k = 0; k < 10; ++k) {
        assert_true(decile[k] >= 20);
        assert_true(decile[k] <= 80);
    }
    rbft_particles_free(&a);
    rbft_particles_free(&b);
    rbft_particles_free(&c);
    free(idx);
    free(other);
    free(in);
}

static void test_bad_n_refused(void **state)
{
    rbft_particles p;
    rbft_error e;
    (void)state;
    tagged(&p, 100, 1);
    assert_int_equal(rbft_particles_subset(&p, 0, 1, &e), RBFT_ERR_ARGUMENT);
    assert_non_null(strstr(e.message, "keep"));
    assert_int_equal(rbft_particles_subset(&p, 101, 1, &e), RBFT_ERR_ARGUMENT);
    assert_non_null(strstr(e.message, "[1, 100]"));
    assert_int_equal(p.n, 100); /* unchanged */
    assert_true(p.xyz[3 * 99] == 99.0f && p.attribute[99] == -297.0f);
    assert_int_equal(rbft_particles_subset(NULL, 1, 1, &e), RBFT_ERR_ARGUMENT);
    rbft_particles_free(&p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exact_distinct_and_attributes_follow),
        cmocka_unit_test(test_nested_across_sizes),
        cmocka_unit_test(test_seeds_and_spread),
        cmocka_unit_test(test_bad_n_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
