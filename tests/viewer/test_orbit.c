/* rbfview's camera control (tools/rbfview/rbfview_orbit.c) against closed-form
 * geometry: a yaw of 90 degrees puts the eye where the rotation matrix says,
 * orbiting keeps the distance to look_at and (yaw) the height along up, four
 * quarter turns and a pitch there and back return to the start, the pitch
 * stops 2 degrees short of the pole, pan moves eye and look_at by the same
 * vector of length dx times the view height, zoom scales the distance (or the
 * orthographic height). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "rbfview_orbit.h"

#define PI_D 3.14159265358979323846

static rbf_camera cam_at(double d)
{
    rbf_camera c = rbf_camera_default();
    c.projection = RBF_PERSPECTIVE;
    c.fovy_degrees = 40.0;
    c.look_at[0] = 0.5, c.look_at[1] = 0.25, c.look_at[2] = -1.0;
    c.eye[0] = c.look_at[0], c.eye[1] = c.look_at[1], c.eye[2] = c.look_at[2] + d;
    c.up[0] = 0.0, c.up[1] = 1.0, c.up[2] = 0.0;
    return c;
}

static double dist(const rbf_camera *c)
{
    double s = 0.0;
    int a;
    for (a = 0; a < 3; ++a)
        s += (c->eye[a] - c->look_at[a]) * (c->eye[a] - c->look_at[a]);
    return sqrt(s);
}

static void yaw_quarter_turn(void **state)
{
    rbf_camera c = cam_at(2.0);
    (void)state;
    rbfv_orbit(&c, 90.0, 0.0);
    /* off = (0, 0, 2) rotated by -90 degrees about +y is (-2, 0, 0) */
    assert_true(fabs(c.eye[0] - (0.5 - 2.0)) < 1e-12);
    assert_true(fabs(c.eye[1] - 0.25) < 1e-12);
    assert_true(fabs(c.eye[2] - (-1.0)) < 1e-12);
}

static void orbit_keeps_distance_and_returns(void **state)
{
    rbf_camera c = cam_at(3.0), start;
    int i, a;
    (void)state;
    rbfv_orbit(&c, 10.0, 25.0); /* off the equator */
    start = c;
    for (i = 0; i < 4; ++i) {
        double h = c.eye[1];
        rbfv_orbit(&c, 90.0, 0.0);
        assert_true(fabs(dist(&c) - 3.0) < 1e-12);
        assert_true(fabs(c.eye[1] - h) < 1e-12); /* yaw keeps the height along up */
    }
    for (a = 0; a < 3; ++a)
        assert_true(fabs(c.eye[a] - start.eye[a]) < 1e-12);
    rbfv_orbit(&c, 0.0, 30.0);
    rbfv_orbit(&c, 0.0, -30.0);
    for (a = 0; a < 3; ++a)
        assert_true(fabs(c.eye[a] - start.eye[a]) < 1e-12);
    for (a = 0; a < 3; ++a)
        assert_true(c.up[a] == start.up[a]);
}

static void pitch_stops_short_of_the_poles(void **state)
{
    rbf_camera c = cam_at(2.0);
    double angle;
    (void)state;
    rbfv_orbit(&c, 0.0, 1000.0);
    angle = acos((c.eye[1] - c.look_at[1]) / dist(&c)) * 180.0 / PI_D;
    assert_true(fabs(angle - 2.0) < 1e-9);
    rbfv_orbit(&c, 0.0, -1000.0);
    angle = acos((c.eye[1] - c.look_at[1]) / dist(&c)) * 180.0 / PI_D;
    assert_true(fabs(angle - 178.0) < 1e-9);
    assert_true(fabs(dist(&c) - 2.0) < 1e-12);
}

static void pan_moves_eye_and_look_at_together(void **state)
{
    rbf_camera c = cam_at(2.0), start = c;
    double height = 2.0 * 2.0 * tan(20.0 * PI_D / 180.0), m[3], len = 0.0;
    int a;
    (void)state;
    rbfv_pan(&c, 0.1, 0.0);
    for (a = 0; a < 3; ++a) {
        m[a] = c.eye[a] - start.eye[a];
        assert_true(fabs(m[a] - (c.look_at[a] - start.look_at[a])) < 1e-12);
        len += m[a] * m[a];
    }
    assert_true(fabs(sqrt(len) - 0.1 * height) < 1e-12);
    assert_true(fabs(m[2]) < 1e-12 && fabs(m[1]) < 1e-12); /* in the view plane, sideways */
    rbfv_pan(&c, 0.0, 0.1);
    assert_true(fabs(c.eye[1] - start.eye[1] + 0.1 * height) < 1e-12); /* +dy moves the camera down */
}

static void zoom_scales_distance_or_height(void **state)
{
    rbf_camera c = cam_at(2.0), o = cam_at(2.0);
    int a;
    (void)state;
    rbfv_zoom(&c, 0.5);
    assert_true(fabs(dist(&c) - 1.0) < 1e-12);
    o.projection = RBF_ORTHOGRAPHIC;
    o.height = 1.5;
    rbfv_zoom(&o, 2.0);
    assert_true(o.height == 3.0);
    for (a = 0; a < 3; ++a)
        assert_true(o.eye[a] == cam_at(2.0).eye[a]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(yaw_quarter_turn),
        cmocka_unit_test(orbit_keeps_distance_and_returns),
        cmocka_unit_test(pitch_stops_short_of_the_poles),
        cmocka_unit_test(pan_moves_eye_and_look_at_together),
        cmocka_unit_test(zoom_scales_distance_or_height),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
