/* Phi sampled over particles split among holders (rbf_phi_sample_part, summed,
 * rbf_phi_samples_from_dense; the box from rbfvol.h's rbf_fit_extent_of) against
 * rbf_phi_sample of the whole data: 3000 particles in two fields with their own
 * radii and values, K = 1, 2, 3, 7 uneven holders (some empty): the same
 * samples (count, rays, fields) with Phi equal bit for bit at K = 1 and within
 * the float rounding of a reordered double sum otherwise; refusals by name. */
#include "io_test.h"

#define NP 3000

static float frand(unsigned *s)
{
    *s = *s * 1664525u + 1013904223u;
    return (float)(*s >> 8) / 16777216.0f;
}

static size_t row_start(size_t n, size_t k, size_t K)
{
    return (size_t)((double)n * (double)(k * k) / (double)(K * K));
}

/* Holder [a, b) of d as a container of its own (borrowed arrays). */
static rbf_particle_data rows_of(const rbf_particle_data *d, size_t a, size_t b)
{
    rbf_particle_data r = *d;
    r.n = b - a;
    r.xyz = d->xyz + 3 * a;
    r.radius = d->radius + a;
    r.value = d->value + a;
    r.field = d->field + a;
    return r;
}

static void split_equals_whole(void **state)
{
    static float xyz[3 * NP], radius[NP], value[NP];
    static uint32_t field[NP];
    static const int ks[] = {1, 2, 3, 7};
    rbf_particle_data d;
    rbf_camera cam = rbf_camera_default();
    rbf_phi_samples whole, split;
    unsigned seed = 5;
    size_t i, t;
    (void)state;
    memset(&d, 0, sizeof d);
    for (i = 0; i < NP; ++i) {
        float blob = i % 3 == 0 ? 4.0f : 0.0f;
        for (int a = 0; a < 3; ++a)
            xyz[3 * i + a] = blob + 2.0f * frand(&seed) + (i == 17 ? 900.0f : 0.0f);
        radius[i] = 0.05f + 0.3f * frand(&seed);
        value[i] = 0.1f + frand(&seed);
        field[i] = (uint32_t)(i % 2);
    }
    d.n = NP, d.xyz = xyz, d.radius = radius, d.value = value, d.field = field;
    d.num_fields = 2, d.const_radius = 1, d.const_value = 1;
    cam.eye[0] = 14, cam.eye[1] = 9, cam.eye[2] = 20;
    cam.look_at[0] = cam.look_at[1] = cam.look_at[2] = 3;
    assert_int_equal(rbf_phi_sample(&d, &cam, 160, 128, 2.0f, 1.0f, 64, 192, &whole, NULL),
                     RBF_OK);
    assert_true(whole.count > 10000);
    for (t = 0; t < 4; ++t) {
        size_t K = (size_t)ks[t], len = rbf_phi_dense_size(64, 192, 2), m = 0, differ = 0, k;
        size_t stride = rbf_fit_sample_stride(NP);
        double *sum = (double *)calloc(len, sizeof *sum), *part = (double *)malloc(len * sizeof *part);
        float *sample = (float *)malloc(3 * NP * sizeof *sample);
        rbf_fit_extent all = rbf_fit_extent_empty(), e;
        rbf_fit_cut cut;
        assert_non_null(sum);
        assert_non_null(part);
        for (i = 0; i < NP; i += stride, ++m)
            memcpy(sample + 3 * m, xyz + 3 * i, 3 * sizeof *sample);
        assert_int_equal(rbf_fit_cut_from_sample(NP, m, sample, 0, &cut), RBF_OK);
        for (k = 0; k < K; ++k) {
            size_t a = row_start(NP, k, K), b = row_start(NP, k + 1, K);
            assert_int_equal(rbf_fit_extent_of(&cut, NULL, b - a, xyz + 3 * a, radius + a, 0,
                                               2.0f, &e), RBF_OK);
            rbf_fit_extent_merge(&all, &e);
        }
        for (k = 0; k < K; ++k) { /* each holder's share, added in holder order */
            rbf_particle_data r = rows_of(&d, row_start(NP, k, K), row_start(NP, k + 1, K));
            assert_int_equal(rbf_phi_sample_part(&r, &cam, 160, 128, 2.0f, 1.0f, 64, 192,
                                                 all.lo, all.hi, part, NULL), RBF_OK);
            for (i = 0; i < len; ++i)
                sum[i] += part[i];
        }
        assert_int_equal(rbf_phi_samples_from_dense(sum, 64, 192, 2, all.lo, all.hi, &split,
                                                    NULL), RBF_OK);
        assert_int_equal(split.count, whole.count);
        assert_int_equal(split.num_rays, whole.num_rays);
        assert_memory_equal(&split.step, &whole.step, sizeof whole.step);
        assert_memory_equal(split.ray, whole.ray, whole.count * sizeof *whole.ray);
        assert_memory_equal(split.field, whole.field, whole.count * sizeof *whole.field);
        for (i = 0; i < whole.count; ++i) {
            differ += split.phi[i] != whole.phi[i];
            assert_true(fabsf(split.phi[i] - whole.phi[i]) <= 2.4e-7f * fabsf(whole.phi[i]));
        }
        if (K == 1)
            assert_int_equal(differ, 0);
        print_message("K = %zu: %zu samples, %zu differ in the last float bit\n", K,
                      whole.count, differ);
        rbf_phi_samples_free(&split);
        free(sum);
        free(part);
        free(sample);
    }
    rbf_phi_samples_free(&whole);
}

static void refusals(void **state)
{
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, bad[3] = {0, NAN, 0}, dense[4];
    rbf_particle_data d;
    rbf_camera cam = rbf_camera_default();
    rbf_phi_samples s;
    rbf_io_error e;
    (void)state;
    memset(&d, 0, sizeof d);
    d.num_fields = 1;
    assert_int_equal(rbf_phi_dense_size(2, 1, 1), 12);
    assert_int_equal(rbf_phi_sample_part(NULL, &cam, 8, 8, 2, 1, 2, 1, lo, hi, dense, &e),
                     RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(e.message, "rows"));
    assert_int_equal(rbf_phi_sample_part(&d, &cam, 8, 8, 2, 1, 2, 1, NULL, hi, dense, &e),
                     RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(e.message, "box_lo"));
    assert_int_equal(rbf_phi_sample_part(&d, &cam, 8, 8, 2, 1, 2, 1, lo, bad, dense, &e),
                     RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, "box_hi[1]"));
    assert_int_equal(rbf_phi_sample_part(&d, &cam, 8, 8, 2, 1, 0, 1, lo, hi, dense, &e),
                     RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, "res = 0"));
    /* no particles here: zeros, which add nothing */
    dense[0] = 5;
    assert_int_equal(rbf_phi_sample_part(&d, &cam, 8, 8, 2, 1, 1, 1, lo, hi, dense, &e), RBF_OK);
    assert_true(dense[0] == 0.0 && dense[2] == 0.0);
    assert_int_equal(rbf_phi_samples_from_dense(dense, 1, 1, 1, lo, hi, &s, &e), RBF_OK);
    assert_int_equal(s.count, 0);
    rbf_phi_samples_free(&s);
    assert_int_equal(rbf_phi_samples_from_dense(dense, 1, 1, 0, lo, hi, &s, &e),
                     RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, "num_fields"));
    assert_int_equal(rbf_phi_samples_from_dense(dense, 1, 1, 1, lo, hi, NULL, &e),
                     RBF_ERR_NULL_ARGUMENT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(split_equals_whole),
        cmocka_unit_test(refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
