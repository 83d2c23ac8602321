/* The camera fit and support box of particles split over holders (rbfvol.h,
 * "rbf_fit_..."), run in one process as the ranks of a job would run them,
 * against rbf_camera_fit and rbf_support_box of the whole array: the camera,
 * the box and the outlier count are the same bit for bit for K = 1, 2, 3, 7
 * uneven holders (some empty), with far outliers, 200 000 particles (a strided
 * outlier sample), per-particle radii, every named view, keep_outliers, and a
 * lone point of radius 0; wrong samples and arguments are refused by name. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "rbfvol.h"

static const int holders[] = {1, 2, 3, 7};

/* Row k's first of K uneven holders of n rows (quadratic: early ones small). */
static size_t row_start(size_t n, size_t k, size_t K)
{
    return (size_t)((double)n * (double)(k * k) / (double)(K * K));
}

/* The protocol of rbfvol.h over K holders of the rows of xyz: sample, cut,
 * extents, wedges, finish (spec NULL: the support box into lo, hi). */
static rbf_status fit_over(size_t n, const float *xyz, const float *radii, float radius,
                           float sigma, const rbf_camera_fit_spec *spec, int keep, size_t K,
                           rbf_camera *cam, double lo[3], double hi[3], size_t *left)
{
    size_t stride = rbf_fit_sample_stride(n), m = 0, k, i;
    float *sample = (float *)malloc(3 * (n / stride + 2) * sizeof *sample);
    rbf_fit_extent all = rbf_fit_extent_empty(), part, wall;
    rbf_fit_cut cut;
    rbf_status st;
    assert_non_null(sample);
    for (k = 0; k < K; ++k) /* each holder's rows at multiples of stride, in order */
        for (i = row_start(n, k, K); i < row_start(n, k + 1, K); ++i)
            if (i % stride == 0) {
                memcpy(sample + 3 * m, xyz + 3 * i, 3 * sizeof *sample);
                ++m;
            }
    st = rbf_fit_cut_from_sample(n, m, sample, keep, &cut);
    free(sample);
    if (st)
        return st;
    for (k = 0; k < K; ++k) {
        size_t a = row_start(n, k, K), b = row_start(n, k + 1, K);
        if ((st = rbf_fit_extent_of(&cut, spec, b - a, b > a ? xyz + 3 * a : NULL,
                                    radii ? radii + a : NULL, radius, sigma, &part)))
            return st;
        rbf_fit_extent_merge(&all, &part);
    }
    if (!spec) {
        memcpy(lo, all.lo, sizeof all.lo);
        memcpy(hi, all.hi, sizeof all.hi);
        *left = (size_t)all.left;
        return RBF_OK;
    }
    if (spec->projection == RBF_PERSPECTIVE) {
        wall = rbf_fit_extent_empty();
        for (k = 0; k < K; ++k) {
            size_t a = row_start(n, k, K), b = row_start(n, k + 1, K);
            if ((st = rbf_fit_wedge_of(&cut, spec, &all, b - a, b > a ? xyz + 3 * a : NULL,
                                       radii ? radii + a : NULL, radius, sigma, &part)))
                return st;
            rbf_fit_extent_merge(&wall, &part);
        }
        memcpy(all.wedge, wall.wedge, sizeof all.wedge);
    }
    return rbf_fit_finish(spec, &all, cam, left);
}

/* Every number of the two cameras the same bit for bit (not the padding). */
static void expect_camera_bits(const rbf_camera *a, const rbf_camera *b)
{
    assert_int_equal(a->projection, b->projection);
    assert_memory_equal(a->eye, b->eye, sizeof a->eye);
    assert_memory_equal(a->look_at, b->look_at, sizeof a->look_at);
    assert_memory_equal(a->up, b->up, sizeof a->up);
    assert_memory_equal(&a->fovy_degrees, &b->fovy_degrees, sizeof a->fovy_degrees);
    assert_memory_equal(&a->height, &b->height, sizeof a->height);
}

/* Every view and holder count against the one-call fit and box. */
static void expect_same(size_t n, const float *xyz, const float *radii, float radius)
{
    static const char *views[] = {"iso", "x", "-y", "z"};
    size_t t, v, left1, box1;
    for (v = 0; v < 4; ++v)
        for (int keep = 0; keep < 2; ++keep) {
            rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
            rbf_camera one, split;
            double lo1[3], hi1[3], lo2[3], hi2[3];
            assert_int_equal(rbf_camera_fit_view(views[v], NULL, &spec), RBF_OK);
            spec.keep_outliers = keep;
            spec.aspect = 1.6;
            assert_int_equal(rbf_camera_fit(n, xyz, radii, radius, 2.0f, &spec, &one, &left1),
                             RBF_OK);
            assert_int_equal(rbf_support_box(n, xyz, radii, radius, 2.0f, keep, lo1, hi1,
                                             &box1),
                             RBF_OK);
            for (t = 0; t < 4; ++t) {
                size_t box_left = 0, cam_left = 99;
                memset(&split, 0xab, sizeof split);
                assert_int_equal(fit_over(n, xyz, radii, radius, 2.0f, &spec, keep,
                                          (size_t)holders[t], &split, NULL, NULL, &cam_left),
                                 RBF_OK);
                expect_camera_bits(&split, &one);
                assert_int_equal(cam_left, left1);
                assert_int_equal(fit_over(n, xyz, radii, radius, 2.0f, NULL, keep,
                                          (size_t)holders[t], NULL, lo2, hi2, &box_left),
                                 RBF_OK);
                assert_memory_equal(lo2, lo1, sizeof lo1);
                assert_memory_equal(hi2, hi1, sizeof hi1);
                assert_int_equal(box_left, box1);
            }
        }
}

static float frand(unsigned *s)
{
    *s = *s * 1664525u + 1013904223u;
    return (float)(*s >> 8) / 16777216.0f;
}

static void test_cloud_with_outliers(void **state)
{
    size_t n = 1000, i;
    float *xyz = (float *)malloc(3 * n * sizeof *xyz), *r = (float *)malloc(n * sizeof *r);
    unsigned seed = 7;
    (void)state;
    for (i = 0; i < n; ++i) {
        for (int a = 0; a < 3; ++a)
            xyz[3 * i + a] = 100.0f + 10.0f * frand(&seed) + (i % 97 == 3 ? 5000.0f : 0.0f);
        r[i] = 0.1f + frand(&seed);
    }
    expect_same(n, xyz, r, 0.0f);
    expect_same(n, xyz, NULL, 0.7f);
    expect_same(3, xyz, r, 0.0f); /* too few for the outlier rule */
    free(xyz);
    free(r);
}

static void test_strided_sample(void **state)
{
    size_t n = 200003, i; /* more than the sample's 65536: every 3rd centre */
    float *xyz = (float *)malloc(3 * n * sizeof *xyz), *r = (float *)malloc(n * sizeof *r);
    unsigned seed = 11;
    (void)state;
    assert_int_equal(rbf_fit_sample_stride(n), 3);
    assert_int_equal(rbf_fit_sample_stride(65536), 1);
    for (i = 0; i < n; ++i) {
        float g = frand(&seed) < 0.02f ? 300.0f : 1.0f; /* 2 % far: left out */
        for (int a = 0; a < 3; ++a)
            xyz[3 * i + a] = -50.0f + g * frand(&seed);
        r[i] = 0.05f + 0.1f * frand(&seed);
    }
    expect_same(n, xyz, r, 0.0f);
    free(xyz);
    free(r);
}

static void test_lone_point(void **state)
{
    const float p[6] = {3.0f, -2.0f, 1.0f, 3.0f, -2.0f, 1.0f};
    (void)state;
    expect_same(1, p, NULL, 0.0f);
    expect_same(2, p, NULL, 0.0f);
}

static void test_refusals(void **state)
{
    const float p[6] = {0, 0, 0, 1, 1, 1}, nan3[3] = {NAN, 0, 0};
    rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
    rbf_fit_extent e = rbf_fit_extent_empty();
    rbf_fit_cut cut;
    rbf_camera cam;
    (void)state;
    assert_int_equal(rbf_fit_cut_from_sample(2, 1, p, 0, &cut), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "m = 1"));
    assert_int_equal(rbf_fit_cut_from_sample(0, 0, p, 0, &cut), RBF_ERR_NO_PARTICLES);
    assert_int_equal(rbf_fit_cut_from_sample(1, 1, NULL, 0, &cut), RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(rbf_last_error(), "centres"));
    assert_int_equal(rbf_fit_cut_from_sample(1, 1, nan3, 0, &cut), RBF_ERR_NONFINITE_POSITION);
    assert_int_equal(rbf_fit_cut_from_sample(2, 2, p, 0, &cut), RBF_OK);
    assert_int_equal(rbf_fit_extent_of(NULL, NULL, 2, p, NULL, 1.0f, 2.0f, &e),
                     RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(rbf_last_error(), "cut is NULL"));
    assert_int_equal(rbf_fit_extent_of(&cut, NULL, 2, NULL, NULL, 1.0f, 2.0f, &e),
                     RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(rbf_last_error(), "xyz is NULL"));
    assert_int_equal(rbf_fit_extent_of(&cut, NULL, 2, p, NULL, -1.0f, 2.0f, &e),
                     RBF_ERR_BAD_RADIUS);
    assert_int_equal(rbf_fit_extent_of(&cut, NULL, 0, NULL, NULL, 1.0f, 2.0f, &e), RBF_OK);
    assert_int_equal(rbf_fit_finish(&spec, &e, &cam, NULL), RBF_ERR_NO_PARTICLES);
    assert_int_equal(rbf_fit_wedge_of(&cut, NULL, &e, 0, NULL, NULL, 1.0f, 2.0f, &e),
                     RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(rbf_last_error(), "spec is NULL"));
    spec.fill = 2.0;
    assert_int_equal(rbf_fit_extent_of(&cut, &spec, 2, p, NULL, 1.0f, 2.0f, &e),
                     RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "fill"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cloud_with_outliers),
        cmocka_unit_test(test_strided_sample),
        cmocka_unit_test(test_lone_point),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
