/* Orbits of a camera around its look-at (tools/common/camera_orbit.h), checked against
 * the geometry: the distance kept, the turn by the angles asked. (The fit to
 * the supports is the library's: tests/test_fit_view.c.) */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "camera_orbit.h"

#define PI_D 3.14159265358979323846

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
        cmocka_unit_test(test_orbit_angles),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
