/* The library's camera fit (rbf_camera_fit, rbf_camera_fit_view) against
 * closed forms: a sphere of radius R at a known centre fills the fraction asked
 * of the image's limiting side (perspective: half-angle asin(R / D) with
 * tan = fill tan(fovy / 2) min(1, aspect); orthographic: height 2R / fill /
 * min(1, aspect)), for several aspects; every sphere of a cloud lies inside the
 * frustum shrunk by fill and one touches it; the named views give the camera
 * axes of their table; up is honoured; bad arguments are refused by name. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "rbfvol.h"

#define PI_D 3.14159265358979323846

static double dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static void normalize(double v[3])
{
    double l = sqrt(dot(v, v));
    v[0] /= l, v[1] /= l, v[2] /= l;
}

/* The camera's right, up and forward unit vectors (as rbf_render builds them). */
static void axes(const rbf_camera *c, double r[3], double u[3], double f[3])
{
    for (int a = 0; a < 3; ++a)
        f[a] = c->look_at[a] - c->eye[a];
    normalize(f);
    cross(f, c->up, r);
    normalize(r);
    cross(r, f, u);
}

static void assert_vec(const double *got, double x, double y, double z, double tol)
{
    assert_float_equal(got[0], x, tol);
    assert_float_equal(got[1], y, tol);
    assert_float_equal(got[2], z, tol);
}

static const double aspects[] = {1.0, 2.0, 0.5, 1.7, 0.3};

static void test_one_sphere_perspective(void **state)
{
    const float c[3] = {10.0f, -3.0f, 7.0f}, radius = 1.25f; /* support sigma r = 2.5 */
    const double R = 2.5;
    (void)state;
    for (size_t k = 0; k < sizeof aspects / sizeof *aspects; ++k) {
        for (int f = 0; f < 3; ++f) {
            const double fill = f == 0 ? 0.85 : f == 1 ? 0.5 : 1.0;
            rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
            rbf_camera cam;
            spec.aspect = aspects[k];
            spec.fill = fill;
            spec.fovy_degrees = 30.0 + 10.0 * f;
            assert_int_equal(rbf_camera_fit(1, c, NULL, radius, 2.0f, &spec, &cam, NULL), RBF_OK);
            assert_int_equal(cam.projection, RBF_PERSPECTIVE);
            /* centred on the sphere, along spec.direction */
            assert_vec(cam.look_at, 10.0, -3.0, 7.0, 1e-9);
            double off[3] = {cam.eye[0] - 10.0, cam.eye[1] + 3.0, cam.eye[2] - 7.0}, d[3];
            memcpy(d, spec.direction, sizeof d);
            normalize(d);
            double D = sqrt(dot(off, off));
            assert_float_equal(dot(off, d) / D, 1.0, 1e-12);
            /* the silhouette's half-extent on the image, against the limiting side */
            double half = tan(asin(R / D));
            double side = tan(0.5 * spec.fovy_degrees * PI_D / 180.0) *
                          (aspects[k] < 1.0 ? aspects[k] : 1.0);
            assert_float_equal(half / side, fill, 1e-9);
        }
    }
}

static void test_one_sphere_orthographic(void **state)
{
    const float c[3] = {-4.0f, 0.5f, 100.0f};
    const double R = 3.0;
    (void)state;
    for (size_t k = 0; k < sizeof aspects / sizeof *aspects; ++k) {
        rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
        rbf_camera cam;
        double r[3], u[3], f[3];
        spec.projection = RBF_ORTHOGRAPHIC;
        spec.aspect = aspects[k];
        assert_int_equal(rbf_camera_fit(1, c, NULL, 1.5f, 2.0f, &spec, &cam, NULL), RBF_OK);
        assert_int_equal(cam.projection, RBF_ORTHOGRAPHIC);
        assert_float_equal(cam.height, 2.0 * R / 0.85 / (aspects[k] < 1.0 ? aspects[k] : 1.0),
                           1e-9);
        /* the view's axis passes through the centre, and the eye's plane is in
         * front of the sphere (orthographic rays start there) */
        axes(&cam, r, u, f);
        double off[3] = {-4.0 - cam.eye[0], 0.5 - cam.eye[1], 100.0 - cam.eye[2]};
        assert_float_equal(dot(off, r), 0.0, 1e-9);
        assert_float_equal(dot(off, u), 0.0, 1e-9);
        assert_true(dot(off, f) > R);
    }
}

/* Every support of a cloud inside the frustum shrunk by fill, one touching. */
static void test_cloud_inside_and_tight(void **state)
{
    enum { N = 400 };
    float xyz[3 * N], radii[N];
    (void)state;
    for (int i = 0; i < N; ++i) {
        xyz[3 * i + 0] = (float)((i * 7) % 11) * 0.3f;
        xyz[3 * i + 1] = (float)((i * 3) % 13) * 0.1f - 5.0f;
        xyz[3 * i + 2] = (float)((i * 5) % 17) * 0.2f;
        radii[i] = 0.05f + 0.1f * (float)(i % 5);
    }
    for (int proj = 0; proj < 2; ++proj)
        for (size_t k = 0; k < sizeof aspects / sizeof *aspects; ++k) {
            rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
            rbf_camera cam;
            double r[3], u[3], f[3], worst = 0.0;
            size_t left = 99;
            spec.projection = proj ? RBF_ORTHOGRAPHIC : RBF_PERSPECTIVE;
            spec.aspect = aspects[k];
            assert_int_equal(rbf_camera_fit(N, xyz, radii, 0.0f, 2.0f, &spec, &cam, &left), RBF_OK);
            assert_int_equal(left, 0);
            axes(&cam, r, u, f);
            const double ty = proj ? 0.5 * cam.height
                                   : tan(0.5 * cam.fovy_degrees * PI_D / 180.0);
            const double t[2] = {0.85 * ty * spec.aspect, 0.85 * ty};
            for (int i = 0; i < N; ++i) {
                double q[3], rad = 2.0 * radii[i];
                for (int a = 0; a < 3; ++a)
                    q[a] = xyz[3 * i + a] - cam.eye[a];
                double z = dot(q, f), x[2] = {dot(q, r), dot(q, u)};
                for (int a = 0; a < 2; ++a) {
                    /* how far the sphere reaches past each side of the shrunk
                     * frame: orthographic in world units, perspective as the
                     * signed distance to the side plane through the eye */
                    double reach;
                    if (proj) {
                        reach = fabs(x[a]) + rad - t[a];
                        worst = fmax(worst, (fabs(x[a]) + rad) / t[a]);
                    } else {
                        double n = sqrt(1.0 + t[a] * t[a]); /* plane x = t z */
                        reach = (fabs(x[a]) - t[a] * z) / n + rad;
                        worst = fmax(worst, (fabs(x[a]) - t[a] * z) / n + rad + 1.0);
                    }
                    assert_true(reach <= 1e-9);
                }
            }
            assert_float_equal(worst, 1.0, 1e-9); /* tight: a sphere touches */
        }
}

static void test_named_views_axes(void **state)
{
    static const struct {
        const char *name;
        double right[3], up[3], fwd[3];
    } table[] = {
        {"z", {1, 0, 0}, {0, 1, 0}, {0, 0, -1}},  {"-z", {-1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
        {"x", {0, 0, -1}, {0, 1, 0}, {-1, 0, 0}}, {"-x", {0, 0, 1}, {0, 1, 0}, {1, 0, 0}},
        {"y", {1, 0, 0}, {0, 0, -1}, {0, -1, 0}}, {"-y", {1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
    };
    const float c[6] = {0, 0, 0, 1, 2, 3};
    (void)state;
    for (size_t k = 0; k < sizeof table / sizeof *table; ++k) {
        rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
        rbf_camera cam;
        double r[3], u[3], f[3];
        assert_int_equal(rbf_camera_fit_view(table[k].name, NULL, &spec), RBF_OK);
        assert_int_equal(spec.projection, RBF_ORTHOGRAPHIC);
        assert_int_equal(rbf_camera_fit(2, c, NULL, 0.5f, 2.0f, &spec, &cam, NULL), RBF_OK);
        axes(&cam, r, u, f);
        assert_vec(r, table[k].right[0], table[k].right[1], table[k].right[2], 1e-12);
        assert_vec(u, table[k].up[0], table[k].up[1], table[k].up[2], 1e-12);
        assert_vec(f, table[k].fwd[0], table[k].fwd[1], table[k].fwd[2], 1e-12);
    }
    {
        rbf_camera_fit_spec spec;
        memset(&spec, 0, sizeof spec);
        assert_int_equal(rbf_camera_fit_view("iso", NULL, &spec), RBF_OK);
        assert_int_equal(spec.projection, RBF_PERSPECTIVE);
        double d[3] = {0.50, 0.38, 0.78};
        normalize(d);
        double got[3];
        memcpy(got, spec.direction, sizeof got);
        normalize(got);
        assert_vec(got, d[0], d[1], d[2], 1e-12);
        assert_vec(spec.up, 0, 1, 0, 0);
    }
}

/* up replaces the view's up; the iso direction turns with it (y -> z is a
 * quarter turn about x: (a, b, c) -> (a, -c, b)), keeping its elevation. */
static void test_up_is_honoured(void **state)
{
    const float c[3] = {1, 1, 1};
    const double z_up[3] = {0, 0, 2}, y_up[3] = {0, 1, 0};
    rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
    rbf_camera a, b;
    double ra[3], ua[3], fa[3], rb[3], ub[3], fb[3];
    (void)state;
    assert_int_equal(rbf_camera_fit_view("iso", z_up, &spec), RBF_OK);
    double d[3] = {0.50, -0.78, 0.38};
    normalize(d);
    double got[3];
    memcpy(got, spec.direction, sizeof got);
    normalize(got);
    assert_vec(got, d[0], d[1], d[2], 1e-12);
    assert_int_equal(rbf_camera_fit(1, c, NULL, 1.0f, 2.0f, &spec, &a, NULL), RBF_OK);
    axes(&a, ra, ua, fa);
    assert_float_equal(ua[2], sqrt(1.0 - pow(dot(fa, (double[]){0, 0, 1}), 2)), 1e-12);
    /* an axis view with up z against up y: the image turns a quarter */
    assert_int_equal(rbf_camera_fit_view("x", y_up, &spec), RBF_OK);
    assert_int_equal(rbf_camera_fit(1, c, NULL, 1.0f, 2.0f, &spec, &a, NULL), RBF_OK);
    assert_int_equal(rbf_camera_fit_view("x", z_up, &spec), RBF_OK);
    assert_int_equal(rbf_camera_fit(1, c, NULL, 1.0f, 2.0f, &spec, &b, NULL), RBF_OK);
    axes(&a, ra, ua, fa);
    axes(&b, rb, ub, fb);
    assert_vec(fb, fa[0], fa[1], fa[2], 1e-12);
    assert_vec(ub, 0, 0, 1, 1e-12);
    assert_vec(rb, ua[0], ua[1], ua[2], 1e-12); /* b's right is a's up */
    assert_float_equal(a.height, b.height, 1e-12);
    /* up along the view is refused */
    assert_int_equal(rbf_camera_fit_view("z", z_up, &spec), RBF_ERR_BAD_CAMERA);
    assert_non_null(strstr(rbf_last_error(), "parallel"));
}

static void test_outliers_left_out(void **state)
{
    enum { N = 300 };
    float xyz[3 * (N + 3)];
    rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
    rbf_camera with, without, all;
    size_t left = 0;
    (void)state;
    for (int i = 0; i < N + 3; ++i) {
        xyz[3 * i + 0] = (float)((i * 7) % 11) / 10.0f;
        xyz[3 * i + 1] = (float)((i * 3) % 13) / 12.0f;
        xyz[3 * i + 2] = (float)((i * 5) % 17) / 16.0f;
    }
    for (int i = N; i < N + 3; ++i)
        xyz[3 * i] = 1e4f * (float)(i - N + 1);
    assert_int_equal(rbf_camera_fit(N + 3, xyz, NULL, 0.02f, 2.0f, &spec, &with, &left), RBF_OK);
    assert_int_equal(left, 3);
    assert_int_equal(rbf_camera_fit(N, xyz, NULL, 0.02f, 2.0f, &spec, &without, NULL), RBF_OK);
    for (int a = 0; a < 3; ++a) {
        assert_float_equal(with.eye[a], without.eye[a], 1e-9);
        assert_float_equal(with.look_at[a], without.look_at[a], 1e-9);
    }
    spec.keep_outliers = 1;
    assert_int_equal(rbf_camera_fit(N + 3, xyz, NULL, 0.02f, 2.0f, &spec, &all, &left), RBF_OK);
    assert_int_equal(left, 0);
    assert_true(all.look_at[0] > 1e3);
}

/* The scene's committed particles give the fit of the same arrays. */
static void test_scene_equals_arrays(void **state)
{
    enum { N = 50 };
    float xyz[3 * N], radii[N];
    rbf_scene *s = NULL;
    rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
    rbf_camera a, b;
    (void)state;
    for (int i = 0; i < N; ++i) {
        xyz[3 * i + 0] = 100.0f + (float)(i % 7);
        xyz[3 * i + 1] = (float)(i % 5) * 0.5f;
        xyz[3 * i + 2] = -(float)(i % 3);
        radii[i] = 0.1f + 0.01f * (float)i;
    }
    assert_int_equal(rbf_scene_create(&s), RBF_OK);
    assert_int_equal(rbf_scene_set_positions(s, xyz, N), RBF_OK);
    assert_int_equal(rbf_scene_set_radii(s, radii, N), RBF_OK);
    assert_int_equal(rbf_camera_fit_scene(s, 2.0f, &spec, &a, NULL), RBF_ERR_NOT_COMMITTED);
    assert_int_equal(rbf_scene_commit(s), RBF_OK);
    assert_int_equal(rbf_camera_fit_scene(s, 2.0f, &spec, &a, NULL), RBF_OK);
    assert_int_equal(rbf_camera_fit(N, xyz, radii, 0.0f, 2.0f, &spec, &b, NULL), RBF_OK);
    for (int k = 0; k < 3; ++k) {
        assert_float_equal(a.eye[k], b.eye[k], 1e-4);
        assert_float_equal(a.look_at[k], b.look_at[k], 1e-4);
    }
    assert_int_equal(rbf_camera_fit_scene(s, 0.0f, &spec, &a, NULL), RBF_ERR_BAD_SIGMA);
    rbf_scene_release(s);
}

/* rbf_support_box: centres grown by sigma r (closed form for two spheres), the
 * fit's outliers left out (the same count rbf_camera_fit reports), every
 * sphere inside, bad arguments named. */
static void test_support_box(void **state)
{
    enum { N = 300 };
    const float two[6] = {0, 0, 0, 4, 1, -2}, r2[2] = {0.5f, 0.25f}, nan3[3] = {0, NAN, 0};
    float xyz[3 * (N + 3)];
    rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
    rbf_camera cam;
    double lo[3], hi[3];
    size_t left = 99, fit_left = 0;
    (void)state;
    assert_int_equal(rbf_support_box(2, two, r2, 0.0f, 2.0f, 0, lo, hi, &left), RBF_OK);
    assert_int_equal(left, 0);
    assert_float_equal(lo[0], -1.0, 1e-12);
    assert_float_equal(hi[0], 4.5, 1e-12);
    assert_float_equal(lo[1], -1.0, 1e-12);
    assert_float_equal(hi[1], 1.5, 1e-12);
    assert_float_equal(lo[2], -2.5, 1e-12);
    assert_float_equal(hi[2], 1.0, 1e-12);
    for (int i = 0; i < N + 3; ++i) {
        xyz[3 * i + 0] = (float)((i * 7) % 11) / 10.0f;
        xyz[3 * i + 1] = (float)((i * 3) % 13) / 12.0f;
        xyz[3 * i + 2] = (float)((i * 5) % 17) / 16.0f;
    }
    for (int i = N; i < N + 3; ++i)
        xyz[3 * i] = 1e4f * (float)(i - N + 1);
    assert_int_equal(rbf_camera_fit(N + 3, xyz, NULL, 0.02f, 2.0f, &spec, &cam, &fit_left),
                     RBF_OK);
    assert_int_equal(rbf_support_box(N + 3, xyz, NULL, 0.02f, 2.0f, 0, lo, hi, &left), RBF_OK);
    assert_int_equal(left, fit_left);
    assert_int_equal(left, 3);
    for (int i = 0; i < N; ++i) /* by brute force: every kept sphere inside */
        for (int a = 0; a < 3; ++a) {
            assert_true(xyz[3 * i + a] - 0.04 >= lo[a] - 1e-7);
            assert_true(xyz[3 * i + a] + 0.04 <= hi[a] + 1e-7);
        }
    assert_float_equal(hi[0], 1.0 + 0.04, 1e-6); /* the largest kept x is 1.0 */
    assert_int_equal(rbf_support_box(N + 3, xyz, NULL, 0.02f, 2.0f, 1, lo, hi, &left), RBF_OK);
    assert_int_equal(left, 0);
    assert_true(hi[0] > 3e4);
    assert_int_equal(rbf_support_box(1, NULL, NULL, 1, 2, 0, lo, hi, NULL), RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(rbf_last_error(), "xyz"));
    assert_int_equal(rbf_support_box(1, two, NULL, 1, 2, 0, NULL, hi, NULL), RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(rbf_last_error(), "lo"));
    assert_int_equal(rbf_support_box(0, two, NULL, 1, 2, 0, lo, hi, NULL), RBF_ERR_NO_PARTICLES);
    assert_non_null(strstr(rbf_last_error(), "n = 0"));
    assert_int_equal(rbf_support_box(1, nan3, NULL, 1, 2, 0, lo, hi, NULL),
                     RBF_ERR_NONFINITE_POSITION);
    assert_int_equal(rbf_support_box(1, two, NULL, 1, 0, 0, lo, hi, NULL), RBF_ERR_BAD_SIGMA);
    assert_non_null(strstr(rbf_last_error(), "sigma"));
}

static void test_bad_arguments_named(void **state)
{
    const float c[3] = {0, 0, 0}, nan3[3] = {0, NAN, 0}, bad_r[1] = {-1.0f};
    rbf_camera_fit_spec spec = rbf_camera_fit_spec_default(), bad;
    rbf_camera cam;
    (void)state;
#define REFUSED(call, code, word)                                                          \
    do {                                                                                   \
        assert_int_equal(call, code);                                                      \
        assert_non_null(strstr(rbf_last_error(), word));                                   \
    } while (0)
    REFUSED(rbf_camera_fit(1, NULL, NULL, 1, 2, &spec, &cam, NULL), RBF_ERR_NULL_ARGUMENT, "xyz");
    REFUSED(rbf_camera_fit(1, c, NULL, 1, 2, NULL, &cam, NULL), RBF_ERR_NULL_ARGUMENT, "spec");
    REFUSED(rbf_camera_fit(1, c, NULL, 1, 2, &spec, NULL, NULL), RBF_ERR_NULL_ARGUMENT, "camera");
    REFUSED(rbf_camera_fit(0, c, NULL, 1, 2, &spec, &cam, NULL), RBF_ERR_NO_PARTICLES, "n = 0");
    REFUSED(rbf_camera_fit(1, nan3, NULL, 1, 2, &spec, &cam, NULL), RBF_ERR_NONFINITE_POSITION,
            "particle 0");
    REFUSED(rbf_camera_fit(1, c, bad_r, 1, 2, &spec, &cam, NULL), RBF_ERR_BAD_RADIUS, "radii[0]");
    REFUSED(rbf_camera_fit(1, c, NULL, 1, -2, &spec, &cam, NULL), RBF_ERR_BAD_SIGMA, "sigma");
    bad = spec, bad.fill = 0.0;
    REFUSED(rbf_camera_fit(1, c, NULL, 1, 2, &bad, &cam, NULL), RBF_ERR_BAD_PARAMETER, "fill");
    bad = spec, bad.fill = 1.5;
    REFUSED(rbf_camera_fit(1, c, NULL, 1, 2, &bad, &cam, NULL), RBF_ERR_BAD_PARAMETER, "fill");
    bad = spec, bad.aspect = INFINITY;
    REFUSED(rbf_camera_fit(1, c, NULL, 1, 2, &bad, &cam, NULL), RBF_ERR_BAD_PARAMETER, "aspect");
    bad = spec, bad.fovy_degrees = 180.0;
    REFUSED(rbf_camera_fit(1, c, NULL, 1, 2, &bad, &cam, NULL), RBF_ERR_BAD_CAMERA, "fovy");
    bad = spec, bad.projection = (rbf_projection)7;
    REFUSED(rbf_camera_fit(1, c, NULL, 1, 2, &bad, &cam, NULL), RBF_ERR_BAD_CAMERA, "projection");
    bad = spec, bad.direction[0] = bad.direction[1] = bad.direction[2] = 0.0;
    REFUSED(rbf_camera_fit(1, c, NULL, 1, 2, &bad, &cam, NULL), RBF_ERR_BAD_CAMERA, "direction");
    bad = spec, bad.up[0] = bad.direction[0], bad.up[1] = bad.direction[1],
    bad.up[2] = bad.direction[2];
    REFUSED(rbf_camera_fit(1, c, NULL, 1, 2, &bad, &cam, NULL), RBF_ERR_BAD_CAMERA, "parallel");
    REFUSED(rbf_camera_fit_view("top", NULL, &spec), RBF_ERR_BAD_PARAMETER, "'top'");
    REFUSED(rbf_camera_fit_view(NULL, NULL, &spec), RBF_ERR_NULL_ARGUMENT, "name");
    REFUSED(rbf_camera_fit_scene(NULL, 2, &spec, &cam, NULL), RBF_ERR_NULL_ARGUMENT, "scene");
#undef REFUSED
    /* one point of radius 0 still gives a usable camera */
    assert_int_equal(rbf_camera_fit(1, c, NULL, 0.0f, 2.0f, &spec, &cam, NULL), RBF_OK);
    assert_true(cam.eye[0] != cam.look_at[0] || cam.eye[2] != cam.look_at[2]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_sphere_perspective),
        cmocka_unit_test(test_one_sphere_orthographic),
        cmocka_unit_test(test_cloud_inside_and_tight),
        cmocka_unit_test(test_named_views_axes),
        cmocka_unit_test(test_up_is_honoured),
        cmocka_unit_test(test_outliers_left_out),
        cmocka_unit_test(test_scene_equals_arrays),
        cmocka_unit_test(test_support_box),
        cmocka_unit_test(test_bad_arguments_named),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
