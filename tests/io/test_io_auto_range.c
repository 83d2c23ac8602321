/* Ranges from the data (rbfvol_io.h: rbf_phi_sample, rbf_auto_range(s),
 * rbf_auto_peak, rbf_opacity_shape): sampled Phi against the closed form of
 * one particle, ranges and peak opacity against hand-made samples and sums
 * written in the test, refusals naming the argument, and the first image of
 * real files (tests/io/data) rendered through rbfvol: neither empty nor a
 * saturated block. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "rbfvol_io.h"

/* Two particles of radius 1 far apart (their supports, sigma r = 2, do not
 * overlap), values v0 and v1; the arrays are the test's. */
typedef struct pair {
    float xyz[6], values[2];
    rbf_particle_data d;
} pair;

static void two_particles(pair *p, float v0, float v1)
{
    memset(p, 0, sizeof *p);
    p->xyz[3] = 10.0f;
    p->values[0] = v0;
    p->values[1] = v1;
    p->d.n = 2;
    p->d.xyz = p->xyz;
    p->d.const_radius = 1.0f;
    p->d.value = p->values;
    p->d.const_value = 1.0f;
    p->d.num_fields = 1;
}

static void fit(const rbf_particle_data *d, rbf_camera *cam)
{
    rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
    assert_int_equal(rbf_camera_fit(d->n, d->xyz, d->radius, d->const_radius, 2.0f, &spec, cam,
                                    NULL), RBF_OK);
}

/* Phi of one isolated particle is kappa k exp(-d^2/2r^2): every sample lies in
 * (kappa k exp(-sigma^2/2), kappa k], and rays near the centre come close to the peak. */
static void test_samples_of_one_particle(void **state)
{
    pair p;
    rbf_phi_samples s;
    rbf_io_error e;
    rbf_camera cam;
    size_t i;
    float mx = 0.0f;
    (void)state;
    two_particles(&p, 3.0f, 3.0f);
    p.d.n = 1;
    fit(&p.d, &cam);
    assert_int_equal(rbf_phi_sample(&p.d, &cam, 32, 32, 2.0f, 0.5f, 64, 256, &s, &e), RBF_OK);
    assert_true(s.count > 100);
    for (i = 0; i < s.count; ++i) {
        assert_true(s.phi[i] <= 1.5f * (1.0f + 1e-6f));
        assert_true(s.phi[i] >= 1.5f * expf(-2.0f) * (1.0f - 1e-5f));
        mx = s.phi[i] > mx ? s.phi[i] : mx;
        assert_true(s.ray[i] < (uint32_t)s.num_rays);
    }
    assert_true(mx > 0.97f * 1.5f);
    rbf_phi_samples_free(&s);
}

/* A camera that gives no rays is refused, not sampled with NaN directions (Python's
 * auto_range reaches this with whatever camera the user passed to render). */
static void test_degenerate_cameras_refused(void **state)
{
    pair p;
    rbf_phi_samples s;
    rbf_io_error e;
    rbf_camera good, cam;
    int k;
    (void)state;
    two_particles(&p, 1.0f, 1.0f);
    fit(&p.d, &good);
    for (k = 0; k < 5; ++k) {
        cam = good;
        if (k == 0) /* eye at the look-at point */
            memcpy(cam.eye, cam.look_at, sizeof cam.eye);
        else if (k == 1) /* up along the view direction */
            for (int a = 0; a < 3; ++a)
                cam.up[a] = cam.look_at[a] - cam.eye[a];
        else if (k == 2)
            cam.eye[1] = NAN;
        else if (k == 3)
            cam.fovy_degrees = 0.0;
        else {
            cam.projection = RBF_ORTHOGRAPHIC;
            cam.height = -1.0;
        }
        memset(&s, 0, sizeof s);
        assert_int_equal(rbf_phi_sample(&p.d, &cam, 16, 16, 2.0f, 1.0f, 8, 16, &s, &e),
                         RBF_ERR_BAD_CAMERA);
        assert_non_null(strstr(e.message, "camera"));
        assert_int_equal(s.count, 0);
    }
    assert_int_equal(rbf_phi_sample(&p.d, &good, 16, 16, 2.0f, 1.0f, 8, 16, &s, &e), RBF_OK);
    rbf_phi_samples_free(&s);
}

/* A field id at or above num_fields is refused with a message naming it, not
 * summed into the per-field array past its end (issue 26 N1: a Python array
 * changed after Scene() reached here with id 17 of 16 and crashed). */
static void test_field_ids_out_of_range_refused(void **state)
{
    pair p;
    rbf_phi_samples s;
    rbf_io_error e;
    rbf_camera cam;
    uint32_t ids[2] = {0, 17};
    (void)state;
    two_particles(&p, 1.0f, 1.0f);
    fit(&p.d, &cam);
    p.d.field = ids;
    p.d.num_fields = 2;
    memset(&s, 0, sizeof s);
    assert_int_equal(rbf_phi_sample(&p.d, &cam, 16, 16, 2.0f, 1.0f, 8, 16, &s, &e),
                     RBF_ERR_BAD_FIELD_ID);
    assert_non_null(strstr(e.message, "fields[1] = 17"));
    assert_int_equal(s.count, 0);
    ids[1] = 1; /* in range: sampled */
    assert_int_equal(rbf_phi_sample(&p.d, &cam, 16, 16, 2.0f, 1.0f, 8, 16, &s, &e), RBF_OK);
    rbf_phi_samples_free(&s);
    p.d.num_fields = RBF_PHI_MAX_FIELDS + 1;
    assert_int_equal(rbf_phi_sample(&p.d, &cam, 16, 16, 2.0f, 1.0f, 8, 16, &s, &e),
                     RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, "num_fields"));
}

/* Every other argument refused with a message naming it; *out left empty. */
static void test_bad_arguments_named(void **state)
{
    pair p;
    rbf_phi_samples s;
    rbf_io_error e;
    rbf_camera cam;
    float range[2], ranges[2][2];
    int sgn;
    (void)state;
    two_particles(&p, 1.0f, 1.0f);
    fit(&p.d, &cam);
#define REFUSED(call, code, word)                                                          \
    do {                                                                                   \
        memset(&s, 0x5a, sizeof s);                                                        \
        assert_int_equal(call, code);                                                      \
        assert_non_null(strstr(e.message, word));                                          \
    } while (0)
    REFUSED(rbf_phi_sample(NULL, &cam, 8, 8, 2, 1, 8, 8, &s, &e), RBF_ERR_NULL_ARGUMENT, "data");
    REFUSED(rbf_phi_sample(&p.d, NULL, 8, 8, 2, 1, 8, 8, &s, &e), RBF_ERR_NULL_ARGUMENT, "camera");
    REFUSED(rbf_phi_sample(&p.d, &cam, 8, 8, 2, 1, 8, 8, NULL, &e), RBF_ERR_NULL_ARGUMENT, "out");
    REFUSED(rbf_phi_sample(&p.d, &cam, 0, 8, 2, 1, 8, 8, &s, &e), RBF_ERR_BAD_PARAMETER, "width");
    assert_int_equal(s.count, 0);
    REFUSED(rbf_phi_sample(&p.d, &cam, 8, -1, 2, 1, 8, 8, &s, &e), RBF_ERR_BAD_PARAMETER, "height");
    REFUSED(rbf_phi_sample(&p.d, &cam, 8, 8, 0, 1, 8, 8, &s, &e), RBF_ERR_BAD_SIGMA, "sigma");
    REFUSED(rbf_phi_sample(&p.d, &cam, 8, 8, 2, NAN, 8, 8, &s, &e), RBF_ERR_BAD_PARAMETER, "kappa");
    REFUSED(rbf_phi_sample(&p.d, &cam, 8, 8, 2, 1, 0, 8, &s, &e), RBF_ERR_BAD_PARAMETER, "res");
    REFUSED(rbf_phi_sample(&p.d, &cam, 8, 8, 2, 1, 1025, 8, &s, &e), RBF_ERR_BAD_PARAMETER, "res");
    REFUSED(rbf_phi_sample(&p.d, &cam, 8, 8, 2, 1, 8, 0, &s, &e), RBF_ERR_BAD_PARAMETER,
            "max_steps");
    p.d.n = 0;
    REFUSED(rbf_phi_sample(&p.d, &cam, 8, 8, 2, 1, 8, 8, &s, &e), RBF_ERR_NO_PARTICLES, "n = 0");
    p.d.n = 2;
    p.d.xyz = NULL;
    REFUSED(rbf_phi_sample(&p.d, &cam, 8, 8, 2, 1, 8, 8, &s, &e), RBF_ERR_NULL_ARGUMENT,
            "positions");
    p.d.xyz = p.xyz;
    p.xyz[4] = NAN;
    REFUSED(rbf_phi_sample(&p.d, &cam, 8, 8, 2, 1, 8, 8, &s, &e), RBF_ERR_NONFINITE_POSITION,
            "particle 1");
    REFUSED(rbf_auto_range(NULL, -1, 0, 0, range, &sgn, &e), RBF_ERR_NULL_ARGUMENT, "samples");
    memset(&s, 0, sizeof s);
    assert_int_equal(rbf_auto_range(&s, -1, 0, 0, NULL, &sgn, &e), RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(e.message, "range"));
    assert_int_equal(rbf_auto_range(&s, -2, 0, 0, range, &sgn, &e), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, "field = -2"));
    assert_int_equal(rbf_auto_ranges(&s, 0, 0, 0, range, ranges, &sgn, &e), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, "num_fields = 0"));
    assert_int_equal(rbf_auto_ranges(&s, 2, 0, 0, range, NULL, &sgn, &e), RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(e.message, "ranges"));
    /* no samples or no ranges: the fallback peak, never a crash */
    assert_float_equal(rbf_auto_peak(NULL, NULL, 0, 0), 1.0, 0.0);
    s.step = 0.5f;
    s.num_rays = 4;
    assert_float_equal(rbf_auto_peak(&s, NULL, 1, 0), 2.0, 0.0);
#undef REFUSED
}

/* Positions read in double (xyz64) give the samples of the same positions in float. */
static void test_double_positions_sampled_as_floats(void **state)
{
    pair p;
    double xyz64[6];
    rbf_phi_samples a, b;
    rbf_camera cam;
    (void)state;
    two_particles(&p, 1.0f, 2.0f);
    fit(&p.d, &cam);
    assert_int_equal(rbf_phi_sample(&p.d, &cam, 16, 16, 2.0f, 1.0f, 16, 64, &a, NULL), RBF_OK);
    for (int k = 0; k < 6; ++k)
        xyz64[k] = p.xyz[k];
    p.d.xyz = NULL;
    p.d.xyz64 = xyz64;
    assert_int_equal(rbf_phi_sample(&p.d, &cam, 16, 16, 2.0f, 1.0f, 16, 64, &b, NULL), RBF_OK);
    assert_true(a.count > 0);
    assert_int_equal(a.count, b.count);
    assert_memory_equal(a.phi, b.phi, a.count * sizeof *a.phi);
    assert_memory_equal(a.ray, b.ray, a.count * sizeof *a.ray);
    rbf_phi_samples_free(&a);
    rbf_phi_samples_free(&b);
}

/* Values of both signs: a signed range, symmetric about 0. */
static void test_auto_range_signed(void **state)
{
    pair p;
    rbf_phi_samples s;
    rbf_io_error e;
    rbf_camera cam;
    float range[2];
    int sgn = 0;
    (void)state;
    two_particles(&p, 1.0f, -2.0f);
    assert_true(rbf_particle_values_signed(&p.d));
    fit(&p.d, &cam);
    assert_int_equal(rbf_phi_sample(&p.d, &cam, 32, 32, 2.0f, 1.0f, 64, 256, &s, &e), RBF_OK);
    assert_int_equal(rbf_auto_range(&s, -1, 1, 0, range, &sgn, &e), RBF_OK);
    assert_true(sgn);
    assert_true(range[0] == -range[1]);
    assert_true(range[1] > 1.8f && range[1] <= 2.0f);
    rbf_phi_samples_free(&s);
    /* one sign only: [0, p99.5] */
    two_particles(&p, 1.0f, 2.0f);
    assert_false(rbf_particle_values_signed(&p.d));
}

/* Hand-made samples: the range is [0, the 99.5th percentile]; the peak makes
 * the median ray's optical depth RBF_AUTO_TAU. */
static void test_range_and_peak_from_samples(void **state)
{
    float phi[200];
    uint32_t ray[200];
    rbf_phi_samples s;
    rbf_io_error e;
    float range[2], a;
    int i, sgn;
    (void)state;
    for (i = 0; i < 200; ++i) {
        phi[i] = (float)(i + 1); /* 1 .. 200 */
        ray[i] = (uint32_t)(i % 4); /* rays 0..3 */
    }
    s.count = 200;
    s.phi = phi;
    s.ray = ray;
    s.field = NULL; /* all field 0 */
    s.num_rays = 9; /* 5 rays see nothing */
    s.step = 0.5f;
    assert_int_equal(rbf_auto_range(&s, -1, 0, 0, range, &sgn, &e), RBF_OK);
    assert_false(sgn);
    assert_true(range[0] == 0.0f);
    assert_true(range[1] == 200.0f || range[1] == 199.0f);
    /* with hi = 200: ray r holds i = r, r+4, ...: tau_r = step * sum (i+1)/200 */
    {
        const float r[1][2] = {{0.0f, 200.0f}};
        a = rbf_auto_peak(&s, r, 1, 0);
    }
    {
        double tau[4] = {0, 0, 0, 0}, med;
        for (i = 0; i < 200; ++i)
            tau[i % 4] += 0.5 * (i + 1) / 200.0;
        med = tau[2]; /* sorted ascending tau: rays 0,1,2,3; the median of 4 is index 2 */
        assert_float_equal(a, RBF_AUTO_TAU / med, 1e-4 * a);
    }
    assert_int_equal(rbf_auto_range(&s, -1, 0, 1, range, &sgn, &e), RBF_OK);
    assert_true(range[0] > 0.0f && range[0] < 10.0f);
    s.count = 0;
    assert_int_equal(rbf_auto_range(&s, -1, 0, 0, range, &sgn, &e), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, "is 0 wherever the camera looks"));
}

/* Per field: field 0 holds 1..100, field 1 holds 1000..1099 (interleaved): each
 * field's range is its own [0, p99.5]; all fields together give field 1's. A
 * field with no samples is an error naming the field. The peak with per-field
 * ranges is that of each sample over its own field's range. */
static void test_range_per_field(void **state)
{
    float phi[200], range[2], r0[2], r1[2], a, ranges[2][2];
    uint32_t ray[200];
    uint8_t field[200];
    rbf_phi_samples s;
    rbf_io_error e;
    int i, sgn;
    (void)state;
    for (i = 0; i < 200; ++i) {
        field[i] = (uint8_t)(i % 2);
        phi[i] = field[i] ? 1000.0f + (float)(i / 2) : 1.0f + (float)(i / 2);
        ray[i] = (uint32_t)(i / 2 % 4);
    }
    memset(&s, 0, sizeof s);
    s.count = 200;
    s.phi = phi;
    s.ray = ray;
    s.field = field;
    s.num_rays = 4;
    s.step = 1.0f;
    assert_int_equal(rbf_auto_range(&s, 0, 0, 0, r0, &sgn, &e), RBF_OK);
    assert_int_equal(rbf_auto_range(&s, 1, 0, 0, r1, &sgn, &e), RBF_OK);
    assert_int_equal(rbf_auto_range(&s, -1, 0, 0, range, &sgn, &e), RBF_OK);
    assert_true(r0[0] == 0.0f && (r0[1] == 100.0f || r0[1] == 99.0f)); /* p99.5 of 1..100 */
    assert_true(r1[0] == 0.0f && (r1[1] == 1099.0f || r1[1] == 1098.0f));
    assert_true(range[1] >= 1097.0f && range[1] <= 1099.0f); /* p99.5 of both: field 1's top */
    assert_int_equal(rbf_auto_range(&s, 2, 0, 0, range, &sgn, &e), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, "field 2 is 0"));
    memcpy(ranges[0], r0, sizeof r0);
    memcpy(ranges[1], r1, sizeof r1);
    a = rbf_auto_peak(&s, (const float (*)[2])ranges, 2, 0);
    {
        double tau[4] = {0, 0, 0, 0}, sorted[4], t;
        int j, k;
        for (i = 0; i < 200; ++i) {
            double v = phi[i] / ranges[field[i]][1];
            tau[ray[i]] += v > 1.0 ? 1.0 : v;
        }
        memcpy(sorted, tau, sizeof tau);
        for (j = 0; j < 4; ++j)
            for (k = j + 1; k < 4; ++k)
                if (sorted[k] < sorted[j])
                    t = sorted[j], sorted[j] = sorted[k], sorted[k] = t;
        assert_float_equal(a, RBF_AUTO_TAU / sorted[2], 1e-4 * a);
    }
}

static void test_opacity_shape(void **state)
{
    (void)state;
    assert_float_equal(rbf_opacity_shape(0.5f, 0.0f, 2.0f, 0), 0.25, 1e-7);
    assert_float_equal(rbf_opacity_shape(-1.0f, -2.0f, 2.0f, 0), 0.5, 1e-7);
    assert_float_equal(rbf_opacity_shape(1.0f, -2.0f, 2.0f, 0), 0.5, 1e-7);
    assert_float_equal(rbf_opacity_shape(10.0f, 1.0f, 100.0f, 1), 0.5, 1e-6);
    assert_float_equal(rbf_opacity_shape(1000.0f, 1.0f, 100.0f, 1), 1.0, 0.0);
}

/* The first image of a real file, as rbfrender makes it by default (fitted
 * camera, automatic range and opacity; viridis here for every field), is
 * readable: part of the image is covered, not all of it, and most covered
 * pixels are not opaque. */
static void check_first_image(const char *name, rbf_field_mode mode)
{
    char path[512];
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data p;
    rbf_phi_samples s;
    rbf_io_error e;
    rbf_camera cam;
    rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
    rbf_scene *scene = NULL;
    rbf_framebuffer *fb = NULL;
    rbf_render_params prm = rbf_render_params_default();
    rbf_colormap maps[RBF_PHI_MAX_FIELDS];
    rbf_tfn views[RBF_PHI_MAX_FIELDS];
    float range[2], ranges[RBF_PHI_MAX_FIELDS][2], a_max;
    int sgn, i, covered = 0, opaque = 0, nf;
    const float *px;
    snprintf(path, sizeof path, "%s/%s", IO_TEST_DATA, name);
    o.field_mode = mode;
    if (rbf_read_particles(path, &o, &p, &e) != RBF_OK)
        fail_msg("%s", e.message);
    nf = (int)p.num_fields;
    prm.width = prm.height = 96;
    prm.threads = 2;
    prm.dt = 0.25f * (p.radius ? p.radius[0] : p.const_radius);
    assert_int_equal(rbf_camera_fit(p.n, p.xyz, p.radius, p.const_radius, prm.sigma, &spec, &cam,
                                    NULL), RBF_OK);
    assert_int_equal(rbf_phi_sample(&p, &cam, 96, 96, prm.sigma, prm.kappa, RBF_PHI_RAYS,
                                    RBF_PHI_STEPS, &s, &e), RBF_OK);
    assert_int_equal(rbf_auto_ranges(&s, nf, rbf_particle_values_signed(&p), 0, range, ranges,
                                     &sgn, &e), RBF_OK);
    a_max = rbf_auto_peak(&s, (const float (*)[2])ranges, nf, 0);
    rbf_phi_samples_free(&s);
    for (i = 0; i < nf; ++i) {
        assert_int_equal(rbf_colormap_builtin("viridis", ranges[i][0], ranges[i][1], 0.0f, a_max,
                                              &maps[i], &e), RBF_OK);
        views[i] = rbf_colormap_tfn(&maps[i]);
    }
    assert_int_equal(rbf_scene_create(&scene), RBF_OK);
    assert_int_equal(rbf_particle_data_apply(&p, scene), RBF_OK);
    assert_int_equal(rbf_scene_commit(scene), RBF_OK);
    assert_int_equal(rbf_framebuffer_create(96, 96, &fb), RBF_OK);
    assert_int_equal(rbf_render(scene, &cam, views, nf, &prm, fb, NULL), RBF_OK);
    px = rbf_framebuffer_pixels(fb);
    for (i = 0; i < 96 * 96; ++i) {
        covered += px[4 * i + 3] > 0.02f;
        opaque += px[4 * i + 3] > 0.99f;
    }
    print_message("%s: range %g:%g, peak %g, covered %d, opaque %d of %d\n", name,
                  (double)range[0], (double)range[1], (double)a_max, covered, opaque, 96 * 96);
    assert_true(covered > 96 * 96 / 50);      /* not empty */
    assert_true(covered < 96 * 96 * 98 / 100); /* not a block filling the view */
    assert_true(opaque < covered / 2);         /* not saturated */
    for (i = 0; i < nf; ++i)
        rbf_colormap_free(&maps[i]);
    rbf_framebuffer_release(fb);
    rbf_scene_release(scene);
    rbf_particle_data_free(&p);
}

static void test_first_image_of_real_files(void **state)
{
    (void)state;
    check_first_image("charmm_adk.pdb", RBF_FIELD_ONE);
    check_first_image("charmm_adk.pdb", RBF_FIELD_ELEMENT);
    check_first_image("water.pdb", RBF_FIELD_ELEMENT);
    check_first_image("si8.xyz", RBF_FIELD_ONE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_samples_of_one_particle),
        cmocka_unit_test(test_degenerate_cameras_refused),
        cmocka_unit_test(test_field_ids_out_of_range_refused),
        cmocka_unit_test(test_bad_arguments_named),
        cmocka_unit_test(test_double_positions_sampled_as_floats),
        cmocka_unit_test(test_auto_range_signed),
        cmocka_unit_test(test_range_and_peak_from_samples),
        cmocka_unit_test(test_range_per_field),
        cmocka_unit_test(test_opacity_shape),
        cmocka_unit_test(test_first_image_of_real_files),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
