/* Transfer functions chosen from the data (field_sample.h, tfn_auto.h) and
 * built per field (rbft_classify): sampled Phi against closed forms, ranges
 * and peak opacity against hand-made samples, log / signed / per-element
 * maps point by point, and the first image of real files (tests/io/data)
 * rendered through rbfvol: neither empty nor a saturated block. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "camera_fit.h"
#include "field_sample.h"
#include "particle_file.h"
#include "tfn_auto.h"
#include "tfn_colormap.h"

#ifndef DATA_DIR
#define DATA_DIR "tests/io/data"
#endif

static void two_particles(rbft_particles *p, float v0, float v1)
{
    rbft_error e;
    assert_int_equal(rbft_particles_alloc(p, 2, 0, 1, 0, &e), RBFT_OK);
    memset(p->xyz, 0, 6 * sizeof(float));
    p->xyz[3] = 10.0f; /* far apart: the supports (sigma r = 2) do not overlap */
    p->radius = 1.0f;
    p->values[0] = v0;
    p->values[1] = v1;
}

/* Phi of one isolated particle is kappa k exp(-d^2/2r^2): every sample lies in
 * (kappa k exp(-sigma^2/2), kappa k], and rays near the centre come close to the peak. */
static void test_samples_of_one_particle(void **state)
{
    rbft_particles p;
    rbft_phi_samples s;
    rbft_error e;
    rbf_camera cam;
    size_t i;
    float mx = 0.0f;
    (void)state;
    two_particles(&p, 3.0f, 3.0f);
    p.n = 1;
    assert_int_equal(rbft_camera_fit(&p, 2.0f, NULL, &cam, NULL, &e), RBFT_OK);
    assert_int_equal(rbft_phi_sample(&p, &cam, 32, 32, 2.0f, 0.5f, 64, 256, &s, &e), RBFT_OK);
    assert_true(s.count > 100);
    for (i = 0; i < s.count; ++i) {
        assert_true(s.phi[i] <= 1.5f * (1.0f + 1e-6f));
        assert_true(s.phi[i] >= 1.5f * expf(-2.0f) * (1.0f - 1e-5f));
        mx = s.phi[i] > mx ? s.phi[i] : mx;
        assert_true(s.ray[i] < (uint32_t)s.num_rays);
    }
    assert_true(mx > 0.97f * 1.5f);
    rbft_phi_samples_free(&s);
    rbft_particles_free(&p);
}

/* A camera that gives no rays is refused, not sampled with NaN directions (Python's
 * auto_range reaches this with whatever camera the user passed to render). */
static void test_degenerate_cameras_refused(void **state)
{
    rbft_particles p;
    rbft_phi_samples s;
    rbft_error e;
    rbf_camera good, cam;
    int k;
    (void)state;
    two_particles(&p, 1.0f, 1.0f);
    assert_int_equal(rbft_camera_fit(&p, 2.0f, NULL, &good, NULL, &e), RBFT_OK);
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
        assert_int_equal(rbft_phi_sample(&p, &cam, 16, 16, 2.0f, 1.0f, 8, 16, &s, &e),
                         RBFT_ERR_ARGUMENT);
        assert_non_null(strstr(e.message, "camera"));
        assert_int_equal(s.count, 0);
    }
    assert_int_equal(rbft_phi_sample(&p, &good, 16, 16, 2.0f, 1.0f, 8, 16, &s, &e), RBFT_OK);
    rbft_phi_samples_free(&s);
    rbft_particles_free(&p);
}

/* A field id at or above num_fields is refused with a message naming it, not
 * summed into the per-field array past its end (issue 26 N1: a Python array
 * changed after Scene() reached here with id 17 of 16 and crashed). */
static void test_field_ids_out_of_range_refused(void **state)
{
    rbft_particles p;
    rbft_phi_samples s;
    rbft_error e;
    rbf_camera cam;
    uint32_t ids[2] = {0, 17};
    (void)state;
    two_particles(&p, 1.0f, 1.0f);
    assert_int_equal(rbft_camera_fit(&p, 2.0f, NULL, &cam, NULL, &e), RBFT_OK);
    p.fields = ids;
    p.num_fields = 2;
    memset(&s, 0, sizeof s);
    assert_int_equal(rbft_phi_sample(&p, &cam, 16, 16, 2.0f, 1.0f, 8, 16, &s, &e),
                     RBFT_ERR_ARGUMENT);
    assert_non_null(strstr(e.message, "fields[1] = 17"));
    assert_int_equal(s.count, 0);
    ids[1] = 1; /* in range: sampled */
    assert_int_equal(rbft_phi_sample(&p, &cam, 16, 16, 2.0f, 1.0f, 8, 16, &s, &e), RBFT_OK);
    rbft_phi_samples_free(&s);
    p.num_fields = RBFT_MAX_FIELDS + 1;
    assert_int_equal(rbft_phi_sample(&p, &cam, 16, 16, 2.0f, 1.0f, 8, 16, &s, &e),
                     RBFT_ERR_ARGUMENT);
    p.fields = NULL; /* not ours to free */
    rbft_particles_free(&p);
}

/* Values of both signs: a signed range, symmetric about 0. */
static void test_auto_range_signed(void **state)
{
    rbft_particles p;
    rbft_phi_samples s;
    rbft_error e;
    rbf_camera cam;
    float range[2];
    int sgn = 0;
    (void)state;
    two_particles(&p, 1.0f, -2.0f);
    assert_true(rbft_values_signed(&p));
    assert_int_equal(rbft_camera_fit(&p, 2.0f, NULL, &cam, NULL, &e), RBFT_OK);
    assert_int_equal(rbft_phi_sample(&p, &cam, 32, 32, 2.0f, 1.0f, 64, 256, &s, &e), RBFT_OK);
    assert_int_equal(rbft_auto_range(&s, 1, 0, range, &sgn, &e), RBFT_OK);
    assert_true(sgn);
    assert_true(range[0] == -range[1]);
    assert_true(range[1] > 1.8f && range[1] <= 2.0f);
    rbft_phi_samples_free(&s);
    rbft_particles_free(&p);
    /* one sign only: [0, p99.5] */
    two_particles(&p, 1.0f, 2.0f);
    assert_false(rbft_values_signed(&p));
    rbft_particles_free(&p);
}

/* Hand-made samples: the range is [0, the 99.5th percentile]; the peak makes
 * the median ray's optical depth RBFT_AUTO_TAU. */
static void test_range_and_peak_from_samples(void **state)
{
    float phi[200];
    uint32_t ray[200];
    rbft_phi_samples s;
    rbft_error e;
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
    assert_int_equal(rbft_auto_range(&s, 0, 0, range, &sgn, &e), RBFT_OK);
    assert_false(sgn);
    assert_true(range[0] == 0.0f);
    assert_true(range[1] == 200.0f || range[1] == 199.0f);
    /* with hi = 200: ray r holds i = r, r+4, ...: tau_r = step * sum (i+1)/200 */
    a = rbft_auto_peak(&s, 0.0f, 200.0f, 0);
    {
        double tau[4] = {0, 0, 0, 0}, med;
        for (i = 0; i < 200; ++i)
            tau[i % 4] += 0.5 * (i + 1) / 200.0;
        med = tau[2]; /* sorted ascending tau: rays 0,1,2,3; the median of 4 is index 2 */
        assert_float_equal(a, RBFT_AUTO_TAU / med, 1e-4 * a);
    }
    assert_int_equal(rbft_auto_range(&s, 0, 1, range, &sgn, &e), RBFT_OK);
    assert_true(range[0] > 0.0f && range[0] < 10.0f);
    s.count = 0;
    assert_int_equal(rbft_auto_range(&s, 0, 0, range, &sgn, &e), RBFT_ERR_ARGUMENT);
    assert_non_null(strstr(e.message, "--range"));
}

/* Per field: field 0 holds 1..100, field 1 holds 1000..1099 (interleaved): each
 * field's range is its own [0, p99.5]; all fields together give field 1's. A
 * field with no samples is an error naming --range. The peak with per-field
 * ranges is that of each sample over its own field's range. */
static void test_range_per_field(void **state)
{
    float phi[200], range[2], r0[2], r1[2], a, ranges[2][2];
    uint32_t ray[200];
    uint8_t field[200];
    rbft_phi_samples s;
    rbft_error e;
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
    assert_int_equal(rbft_auto_range_field(&s, 0, 0, 0, r0, &sgn, &e), RBFT_OK);
    assert_int_equal(rbft_auto_range_field(&s, 1, 0, 0, r1, &sgn, &e), RBFT_OK);
    assert_int_equal(rbft_auto_range(&s, 0, 0, range, &sgn, &e), RBFT_OK);
    assert_true(r0[0] == 0.0f && (r0[1] == 100.0f || r0[1] == 99.0f)); /* p99.5 of 1..100 */
    assert_true(r1[0] == 0.0f && (r1[1] == 1099.0f || r1[1] == 1098.0f));
    assert_true(range[1] >= 1097.0f && range[1] <= 1099.0f); /* p99.5 of both: field 1's top */
    assert_int_equal(rbft_auto_range_field(&s, 2, 0, 0, range, &sgn, &e), RBFT_ERR_ARGUMENT);
    assert_non_null(strstr(e.message, "--range"));
    memcpy(ranges[0], r0, sizeof r0);
    memcpy(ranges[1], r1, sizeof r1);
    a = rbft_auto_peak_fields(&s, (const float (*)[2])ranges, 2, 0);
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
        assert_float_equal(a, RBFT_AUTO_TAU / sorted[2], 1e-4 * a);
    }
}

static void test_opacity_shape(void **state)
{
    (void)state;
    assert_float_equal(rbft_opacity_shape(0.5f, 0.0f, 2.0f, 0), 0.25, 1e-7);
    assert_float_equal(rbft_opacity_shape(-1.0f, -2.0f, 2.0f, 0), 0.5, 1e-7);
    assert_float_equal(rbft_opacity_shape(1.0f, -2.0f, 2.0f, 0), 0.5, 1e-7);
    assert_float_equal(rbft_opacity_shape(10.0f, 1.0f, 100.0f, 1), 0.5, 1e-6);
    assert_float_equal(rbft_opacity_shape(1000.0f, 1.0f, 100.0f, 1), 1.0, 0.0);
}

static rbft_particles one_field(const char *name)
{
    rbft_particles p;
    memset(&p, 0, sizeof p);
    p.n = 1;
    p.num_fields = 1;
    strcpy(p.field_names[0], name);
    return p;
}

/* --log: geometric x from lo to hi, opacity linear in log(x). */
static void test_classify_log(void **state)
{
    rbft_particles p = one_field("");
    rbft_tfns t;
    rbft_error e;
    int k, n;
    (void)state;
    assert_int_equal(rbft_classify("grey", &p, 0.01f, 100.0f, 8.0f, 1, &t, &e), RBFT_OK);
    n = t.num_points[0];
    assert_int_equal(n, RBFT_MAX_TFN_POINTS);
    assert_float_equal(t.points[0][0].x, 0.01, 1e-8);
    assert_true(t.points[0][n - 1].x == 100.0f);
    for (k = 0; k < n; ++k) {
        const rbf_tfn_point *q = &t.points[0][k];
        double want = 8.0 * log(q->x / 0.01) / log(1e4);
        assert_float_equal(q->rgba[3], want, 1e-3);
        /* grey: sRGB colour t, as linear light: encoded again (the closed form)
         * within the built-in tables' half an 8-bit step */
        assert_float_equal(255.0 * (q->rgba[0] <= 0.0031308
                                        ? 12.92 * q->rgba[0]
                                        : 1.055 * pow(q->rgba[0], 1 / 2.4) - 0.055),
                           255.0 * want / 8.0, 0.55);
        if (k)
            assert_true(q->x > t.points[0][k - 1].x);
    }
    assert_int_equal(rbft_classify("grey", &p, -1.0f, 100.0f, 8.0f, 1, &t, &e), RBFT_ERR_ARGUMENT);
    assert_non_null(strstr(e.message, "--log needs a range above 0"));
}

/* Signed range: a point at 0 with opacity 0, full opacity at both ends,
 * diverging colours blue (negative) and red (positive). */
static void test_classify_signed(void **state)
{
    rbft_particles p = one_field("");
    rbft_tfns t;
    rbft_error e;
    int k, n, zero = -1;
    (void)state;
    assert_int_equal(rbft_classify("diverging", &p, -2.0f, 2.0f, 5.0f, 0, &t, &e), RBFT_OK);
    n = t.num_points[0];
    assert_true(n <= RBFT_MAX_TFN_POINTS);
    for (k = 0; k < n; ++k) {
        const rbf_tfn_point *q = &t.points[0][k];
        assert_float_equal(q->rgba[3], 5.0 * fabs(q->x) / 2.0, 1e-5);
        if (q->x == 0.0f)
            zero = k;
        if (k)
            assert_true(q->x > t.points[0][k - 1].x);
    }
    assert_true(zero > 0);
    assert_true(t.points[0][0].rgba[2] > t.points[0][0].rgba[0]);         /* blue end */
    assert_true(t.points[0][n - 1].rgba[0] > t.points[0][n - 1].rgba[2]); /* red end */
    assert_float_equal(t.points[0][n - 1].rgba[3], 5.0, 1e-6);
    assert_float_equal(t.points[0][0].rgba[3], 5.0, 1e-6);
}

/* cpk: the solid Jmol colour of each field's element. */
static void test_classify_cpk(void **state)
{
    rbft_particles p;
    rbft_tfns t;
    rbft_error e;
    float rgb[3];
    (void)state;
    memset(&p, 0, sizeof p);
    p.n = 1;
    p.num_fields = 3;
    strcpy(p.field_names[0], "C");
    strcpy(p.field_names[1], "O");
    strcpy(p.field_names[2], "Qq");
    assert_int_equal(rbft_classify("cpk", &p, 0.0f, 1.0f, 2.0f, 0, &t, &e), RBFT_OK);
    assert_int_equal(t.count, 3);
    /* Jmol's sRGB colours, as linear light (the closed-form decode) */
    assert_float_equal(t.points[0][1].rgba[0], pow((0x90 / 255.0 + 0.055) / 1.055, 2.4),
                       1e-6);                                      /* carbon grey 909090 */
    assert_float_equal(t.points[1][1].rgba[0], 1.0, 1e-6);          /* oxygen FF0D0D */
    assert_float_equal(t.points[1][1].rgba[1], pow((0x0D / 255.0 + 0.055) / 1.055, 2.4), 1e-6);
    assert_float_equal(t.points[1][0].rgba[3], 0.0, 0.0);
    assert_float_equal(t.points[1][1].rgba[3], 2.0, 0.0);
    assert_int_equal(rbft_element_rgb("Qq", rgb), 0); /* unknown: deep pink */
    assert_float_equal(t.points[2][1].rgba[0], rgb[0], 0.0);
    assert_float_equal(rgb[2], pow((0x93 / 255.0 + 0.055) / 1.055, 2.4), 1e-6);
}

/* The first image of a real file, as rbfrender makes it by default (fitted
 * camera, automatic range and opacity), is readable: part of the image is
 * covered, not all of it, and most covered pixels are not opaque. */
static void check_first_image(const char *name, rbf_field_mode mode)
{
    char path[512];
    rbf_read_options o = rbf_read_options_default();
    rbft_particles p;
    rbft_phi_samples s;
    rbft_tfns t;
    rbft_error e;
    rbf_camera cam;
    rbf_scene *scene = NULL;
    rbf_framebuffer *fb = NULL;
    rbf_render_params prm = rbf_render_params_default();
    rbf_tfn views[RBFT_MAX_FIELDS];
    float range[2], a_max;
    int sgn, i, covered = 0, opaque = 0, n;
    const float *px;
    snprintf(path, sizeof path, "%s/%s", DATA_DIR, name);
    o.field_mode = mode;
    if (rbft_load_particles(path, "auto", &o, &p, &e) != RBFT_OK)
        fail_msg("%s", e.message);
    prm.width = prm.height = 96;
    prm.threads = 2;
    prm.dt = 0.25f * (p.radii ? p.radii[0] : p.radius);
    assert_int_equal(rbft_camera_fit(&p, prm.sigma, NULL, &cam, NULL, &e), RBFT_OK);
    assert_int_equal(rbft_phi_sample(&p, &cam, 96, 96, prm.sigma, prm.kappa, 64, 192, &s, &e),
                     RBFT_OK);
    assert_int_equal(rbft_auto_range(&s, rbft_values_signed(&p), 0, range, &sgn, &e), RBFT_OK);
    a_max = rbft_auto_peak(&s, range[0], range[1], 0);
    rbft_phi_samples_free(&s);
    assert_int_equal(rbft_classify(mode == RBF_FIELD_ELEMENT ? "cpk" : "viridis", &p, range[0],
                                   range[1], a_max, 0, &t, &e),
                     RBFT_OK);
    assert_int_equal(rbf_scene_create(&scene), RBF_OK);
    assert_int_equal(rbft_particles_apply(&p, scene), RBF_OK);
    assert_int_equal(rbf_scene_commit(scene), RBF_OK);
    assert_int_equal(rbf_framebuffer_create(96, 96, &fb), RBF_OK);
    n = rbft_tfns_view(&t, views);
    assert_int_equal(rbf_render(scene, &cam, views, n, &prm, fb, NULL), RBF_OK);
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
    rbf_framebuffer_release(fb);
    rbf_scene_release(scene);
    rbft_particles_free(&p);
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
        cmocka_unit_test(test_auto_range_signed),
        cmocka_unit_test(test_range_and_peak_from_samples),
        cmocka_unit_test(test_range_per_field),
        cmocka_unit_test(test_opacity_shape),
        cmocka_unit_test(test_classify_log),
        cmocka_unit_test(test_classify_signed),
        cmocka_unit_test(test_classify_cpk),
        cmocka_unit_test(test_first_image_of_real_files),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
