/* Camera fit to the supports and orbits (tools/camera_fit.h), checked against
 * the geometry: exact support boxes, every support inside the view frustum
 * of the fit (the library's, through rbft_camera_fit), far outliers left out,
 * orbits that keep the distance and turn by the angles asked. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "camera_fit.h"

#define PI_D 3.14159265358979323846

static double dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void sub(const double *a, const double *b, double *out)
{
    out[0] = a[0] - b[0];
    out[1] = a[1] - b[1];
    out[2] = a[2] - b[2];
}

/* n particles on a deterministic lattice in [0,1]^3, radii 0.01..0.05. */
static void lattice(rbft_particles *p, size_t n, size_t extra)
{
    size_t i;
    rbft_error e;
    assert_int_equal(rbft_particles_alloc(p, n + extra, 1, 0, 0, &e), RBFT_OK);
    for (i = 0; i < n + extra; ++i) {
        p->xyz[3 * i + 0] = (float)((i * 7) % 11) / 10.0f;
        p->xyz[3 * i + 1] = (float)((i * 3) % 13) / 12.0f;
        p->xyz[3 * i + 2] = (float)((i * 5) % 17) / 16.0f;
        p->radii[i] = 0.01f + 0.04f * (float)(i % 5) / 4.0f;
    }
}

static void test_support_box_is_centres_grown_by_sigma_r(void **state)
{
    rbft_particles p;
    rbft_error e;
    double lo[3], hi[3];
    (void)state;
    assert_int_equal(rbft_particles_alloc(&p, 2, 1, 0, 0, &e), RBFT_OK);
    p.xyz[0] = 0; p.xyz[1] = 0; p.xyz[2] = 0; p.radii[0] = 0.5f;
    p.xyz[3] = 4; p.xyz[4] = 1; p.xyz[5] = -2; p.radii[1] = 0.25f;
    assert_int_equal(rbft_support_box(&p, 2.0f, lo, hi), 0);
    assert_float_equal(lo[0], -1.0, 1e-12);
    assert_float_equal(hi[0], 4.5, 1e-12);
    assert_float_equal(lo[1], -1.0, 1e-12);
    assert_float_equal(hi[1], 1.5, 1e-12);
    assert_float_equal(lo[2], -2.5, 1e-12);
    assert_float_equal(hi[2], 1.0, 1e-12);
    rbft_particles_free(&p);
}

static void cross(const double *a, const double *b, double *o)
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* Every support sphere (sigma r_i around its centre) lies inside the square
 * view frustum of the fit: on the inner side of its four side planes. */
static void check_frames_supports(const rbf_camera *cam, const rbft_particles *p, float sigma)
{
    double f[3], r[3], u[3], len, h = 0.5 * cam->fovy_degrees * PI_D / 180.0;
    size_t i;
    int a;
    sub(cam->look_at, cam->eye, f);
    len = sqrt(dot(f, f));
    for (a = 0; a < 3; ++a)
        f[a] /= len;
    cross(f, cam->up, r);
    len = sqrt(dot(r, r));
    for (a = 0; a < 3; ++a)
        r[a] /= len;
    cross(r, f, u);
    for (i = 0; i < p->n; ++i) {
        double c[3], v[3], z;
        c[0] = p->xyz[3 * i], c[1] = p->xyz[3 * i + 1], c[2] = p->xyz[3 * i + 2];
        sub(c, cam->eye, v);
        z = dot(v, f);
        assert_true(fabs(dot(v, r)) * cos(h) - z * sin(h) + sigma * p->radii[i] < 0.0);
        assert_true(fabs(dot(v, u)) * cos(h) - z * sin(h) + sigma * p->radii[i] < 0.0);
    }
}

static void test_fit_frames_supports(void **state)
{
    rbft_particles p;
    double lo[3], hi[3];
    size_t left = 99;
    rbf_camera cam;
    rbft_error e;
    (void)state;
    lattice(&p, 500, 0);
    assert_int_equal(rbft_camera_fit(&p, 2.0f, NULL, &cam, &left, &e), RBFT_OK);
    assert_int_equal(left, 0);
    assert_int_equal(rbft_support_box(&p, 2.0f, lo, hi), 0);
    check_frames_supports(&cam, &p, 2.0f);
    /* and the fit is tight: half the box would not be framed this far away */
    {
        double fwd[3], dist, rad = 0.0;
        int a;
        sub(cam.look_at, cam.eye, fwd);
        dist = sqrt(dot(fwd, fwd));
        for (a = 0; a < 3; ++a)
            rad += 0.25 * (hi[a] - lo[a]) * (hi[a] - lo[a]);
        assert_true(dist < 1.2 * sqrt(rad) / sin(20.0 * PI_D / 180.0));
    }
    rbft_particles_free(&p);
}

/* Three stray particles 1e4 away do not shrink the view to a dot. */
static void test_fit_ignores_far_outliers(void **state)
{
    rbft_particles p, q;
    double lo[3], hi[3];
    size_t left = 0, i;
    rbf_camera cam, ref;
    rbft_error e;
    (void)state;
    lattice(&p, 300, 3);
    for (i = 300; i < 303; ++i)
        p.xyz[3 * i] = 1e4f * (float)(i - 298);
    assert_int_equal(rbft_camera_fit(&p, 2.0f, NULL, &cam, &left, &e), RBFT_OK);
    assert_int_equal(left, 3);
    lattice(&q, 300, 0);
    assert_int_equal(rbft_camera_fit(&q, 2.0f, NULL, &ref, NULL, &e), RBFT_OK);
    for (i = 0; i < 3; ++i) {
        assert_float_equal(cam.look_at[i], ref.look_at[i], 1e-9);
        assert_float_equal(cam.eye[i], ref.eye[i], 1e-9);
    }
    assert_int_equal(rbft_support_box(&q, 2.0f, lo, hi), 0);
    check_frames_supports(&cam, &q, 2.0f);
    rbft_particles_free(&p);
    rbft_particles_free(&q);
}

static rbf_camera axis_camera(void)
{
    rbf_camera c = rbf_camera_default();
    c.look_at[0] = 1; c.look_at[1] = 2; c.look_at[2] = 3;
    c.eye[0] = 1; c.eye[1] = 2; c.eye[2] = 13; /* 10 along +z */
    c.up[0] = 0; c.up[1] = 1; c.up[2] = 0;
    c.height = 4.0;
    return c;
}

static void test_orbit_angles(void **state)
{
    rbf_camera c = axis_camera();
    (void)state;
    /* azimuth 90 about +y takes +z to +x */
    assert_true(rbft_camera_orbit(&c, 90.0, 0.0, 0.0, 1.0));
    assert_float_equal(c.eye[0], 11.0, 1e-9);
    assert_float_equal(c.eye[1], 2.0, 1e-9);
    assert_float_equal(c.eye[2], 3.0, 1e-9);
    /* elevation 90 looks straight down, up turns to the old view direction */
    c = axis_camera();
    assert_true(rbft_camera_orbit(&c, 0.0, 90.0, 0.0, 1.0));
    assert_float_equal(c.eye[1], 12.0, 1e-9);
    assert_float_equal(c.eye[2], 3.0, 1e-9);
    assert_float_equal(c.up[2], -1.0, 1e-9);
    /* elevation 30: 30 degrees above the horizon, distance kept */
    c = axis_camera();
    assert_true(rbft_camera_orbit(&c, 0.0, 30.0, 0.0, 1.0));
    assert_float_equal(c.eye[1] - 2.0, 10.0 * sin(30.0 * PI_D / 180.0), 1e-9);
    assert_float_equal(c.eye[2] - 3.0, 10.0 * cos(30.0 * PI_D / 180.0), 1e-9);
    /* roll 90 turns up onto the horizontal axis, the eye stays */
    c = axis_camera();
    assert_true(rbft_camera_orbit(&c, 0.0, 0.0, 90.0, 1.0));
    assert_float_equal(c.eye[2], 13.0, 1e-9);
    assert_float_equal(fabs(c.up[0]), 1.0, 1e-9);
    assert_float_equal(c.up[1], 0.0, 1e-9);
    /* zoom 2: half the distance and half the orthographic height */
    c = axis_camera();
    assert_true(rbft_camera_orbit(&c, 0.0, 0.0, 0.0, 2.0));
    assert_float_equal(c.eye[2], 8.0, 1e-9);
    assert_float_equal(c.height, 2.0, 1e-12);
    /* a full turn comes back */
    c = axis_camera();
    assert_true(rbft_camera_orbit(&c, 360.0, 0.0, 0.0, 1.0));
    assert_float_equal(c.eye[2], 13.0, 1e-9);
    assert_float_equal(c.eye[0], 1.0, 1e-9);
    /* refused: no view direction, zoom <= 0 */
    c = axis_camera();
    c.eye[2] = 3.0;
    assert_false(rbft_camera_orbit(&c, 10.0, 0.0, 0.0, 1.0));
    c = axis_camera();
    assert_false(rbft_camera_orbit(&c, 0.0, 0.0, 0.0, 0.0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_support_box_is_centres_grown_by_sigma_r),
        cmocka_unit_test(test_fit_frames_supports),
        cmocka_unit_test(test_fit_ignores_far_outliers),
        cmocka_unit_test(test_orbit_angles),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
