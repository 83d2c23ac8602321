/* Every bad input gets its own error code and a message naming the argument,
 * and leaves the scene as it was. Runs under ASan+UBSan in CI. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "test_util.h"

#define EXPECT_NAMES(call, expected, word)                                                       \
    do {                                                                                         \
        TU_EXPECT(call, expected);                                                               \
        if (!strstr(rbf_last_error(), word))                                                     \
            fail_msg("message \"%s\" does not name \"%s\"", rbf_last_error(), word);            \
    } while (0)

static rbf_scene *three_particles(void)
{
    const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    rbf_scene *s = NULL;
    TU_EXPECT(rbf_scene_create(&s), RBF_OK);
    TU_EXPECT(rbf_scene_set_positions(s, xyz, 3), RBF_OK);
    TU_EXPECT(rbf_scene_set_radius(s, 0.5f), RBF_OK);
    TU_EXPECT(rbf_scene_commit(s), RBF_OK);
    return s;
}

static void scene_setters(void **state)
{
    (void)state;
    const float nan = NAN, inf = INFINITY;
    float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0}, r3[3] = {1, 1, 1};
    uint32_t ids[3] = {0, 1, 2};
    EXPECT_NAMES(rbf_scene_create(NULL), RBF_ERR_NULL_ARGUMENT, "out");
    EXPECT_NAMES(rbf_scene_set_positions(NULL, xyz, 3), RBF_ERR_NULL_ARGUMENT, "scene");
    rbf_scene *s = three_particles();
    EXPECT_NAMES(rbf_scene_set_positions(s, NULL, 3), RBF_ERR_NULL_ARGUMENT, "xyz");
    EXPECT_NAMES(rbf_scene_set_positions(s, xyz, 0), RBF_ERR_NO_PARTICLES, "n = 0");
    xyz[4] = nan;
    EXPECT_NAMES(rbf_scene_set_positions(s, xyz, 3), RBF_ERR_NONFINITE_POSITION, "xyz[4]");
    xyz[4] = inf;
    EXPECT_NAMES(rbf_scene_set_positions(s, xyz, 3), RBF_ERR_NONFINITE_POSITION, "xyz[4]");
    xyz[4] = 0;
    EXPECT_NAMES(rbf_scene_set_positions(s, xyz, (size_t)1 << 40), RBF_ERR_BAD_PARAMETER, "n =");
    EXPECT_NAMES(rbf_scene_set_radius(s, 0.0f), RBF_ERR_BAD_RADIUS, "radius");
    EXPECT_NAMES(rbf_scene_set_radius(s, -1.0f), RBF_ERR_BAD_RADIUS, "radius");
    EXPECT_NAMES(rbf_scene_set_radius(s, nan), RBF_ERR_BAD_RADIUS, "radius");
    EXPECT_NAMES(rbf_scene_set_radius(s, inf), RBF_ERR_BAD_RADIUS, "radius");
    EXPECT_NAMES(rbf_scene_set_radius(s, 1e30f), RBF_ERR_BAD_RADIUS, "radius"); /* r^2 overflows */
    r3[2] = -0.5f;
    EXPECT_NAMES(rbf_scene_set_radii(s, r3, 3), RBF_ERR_BAD_RADIUS, "radii[2]");
    EXPECT_NAMES(rbf_scene_set_radii(s, NULL, 3), RBF_ERR_NULL_ARGUMENT, "radii");
    EXPECT_NAMES(rbf_scene_set_value(s, nan), RBF_ERR_NONFINITE_VALUE, "value");
    r3[2] = inf;
    EXPECT_NAMES(rbf_scene_set_values(s, r3, 3), RBF_ERR_NONFINITE_VALUE, "values[2]");
    EXPECT_NAMES(rbf_scene_set_fields(s, ids, 3, 2), RBF_ERR_BAD_FIELD_ID, "ids[2]");
    EXPECT_NAMES(rbf_scene_set_fields(s, ids, 3, 0), RBF_ERR_BAD_FIELD_ID, "num_fields");
    EXPECT_NAMES(rbf_scene_set_fields(s, NULL, 3, 3), RBF_ERR_NULL_ARGUMENT, "ids");
    EXPECT_NAMES(rbf_scene_set_bvh_options(s, RBF_BVH_LOW, 0), RBF_ERR_BAD_PARAMETER, "max_leaf_size");
    EXPECT_NAMES(rbf_scene_set_bvh_options(s, RBF_BVH_LOW, 33), RBF_ERR_BAD_PARAMETER, "max_leaf_size");
    EXPECT_NAMES(rbf_scene_set_bvh_options(s, (rbf_bvh_quality)7, 8), RBF_ERR_BAD_PARAMETER, "quality");
    /* nothing above changed the scene: it is still committed as it was */
    rbf_scene_info info;
    TU_EXPECT(rbf_scene_get_info(s, &info), RBF_OK);
    assert_int_equal(info.num_particles, 3);
    assert_true(info.max_radius == 0.5f);
    assert_int_equal(info.builds, 1);
    assert_int_equal(info.num_fields, 1);
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.0f, 1.0f);
    rbf_camera cam = rbf_camera_default();
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 4;
    rbf_framebuffer *fb = tu_render(s, &cam, &tf, 1, &p, NULL);
    /* size mismatch is found at commit, and leaves the last commit's data */
    const float r2[2] = {1, 1};
    TU_EXPECT(rbf_scene_set_radii(s, r2, 2), RBF_OK);
    EXPECT_NAMES(rbf_scene_commit(s), RBF_ERR_SIZE_MISMATCH, "2 radii for 3 particles");
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_NOT_COMMITTED, "commit");
    TU_EXPECT(rbf_scene_set_radius(s, 0.5f), RBF_OK);
    TU_EXPECT(rbf_scene_commit(s), RBF_OK);
    TU_EXPECT(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_OK);
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
    rbf_scene_release(NULL);

    rbf_scene *empty = NULL;
    TU_EXPECT(rbf_scene_create(&empty), RBF_OK);
    EXPECT_NAMES(rbf_scene_commit(empty), RBF_ERR_NO_PARTICLES, "positions");
    EXPECT_NAMES(rbf_scene_get_info(empty, NULL), RBF_ERR_NULL_ARGUMENT, "info");
    rbf_scene_release(empty);
}

static void render_parameters(void **state)
{
    (void)state;
    rbf_scene *s = three_particles();
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.0f, 1.0f);
    rbf_camera cam = rbf_camera_default();
    const rbf_render_params good = rbf_render_params_default();
    rbf_framebuffer *fb = NULL;
    TU_EXPECT(rbf_framebuffer_create(good.width, good.height, &fb), RBF_OK);
    rbf_render_params p = good;
#define BAD(field, value, code, word)                                                            \
    do {                                                                                         \
        p = good;                                                                                \
        p.field = value;                                                                         \
        EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), code, word);                     \
        EXPECT_NAMES(rbf_render_reference(s, &cam, &tf, 1, &p, fb), code, word);                 \
    } while (0)
    BAD(dt, 0.0f, RBF_ERR_BAD_DT, "dt");
    BAD(dt, -0.1f, RBF_ERR_BAD_DT, "dt");
    BAD(dt, NAN, RBF_ERR_BAD_DT, "dt");
    BAD(dt, 1e-9f, RBF_ERR_BAD_DT, "too small");
    BAD(sigma, 0.0f, RBF_ERR_BAD_SIGMA, "sigma");
    BAD(sigma, -2.0f, RBF_ERR_BAD_SIGMA, "sigma");
    BAD(sigma, INFINITY, RBF_ERR_BAD_SIGMA, "sigma");
    BAD(kappa, 0.0f, RBF_ERR_BAD_KAPPA, "kappa");
    BAD(kappa, NAN, RBF_ERR_BAD_KAPPA, "kappa");
    BAD(opacity_scale, -1.0f, RBF_ERR_BAD_PARAMETER, "opacity_scale");
    BAD(alpha_ext, 0.0f, RBF_ERR_BAD_PARAMETER, "alpha_ext");
    BAD(alpha_ext, 1.5f, RBF_ERR_BAD_PARAMETER, "alpha_ext");
    BAD(buffer_len, 0, RBF_ERR_BAD_PARAMETER, "buffer_len");
    BAD(threads, -1, RBF_ERR_BAD_PARAMETER, "threads");
    BAD(tile_size, 0, RBF_ERR_BAD_PARAMETER, "tile_size");
    BAD(count_work, 2, RBF_ERR_BAD_PARAMETER, "count_work");
    BAD(isa, (rbf_isa)42, RBF_ERR_BAD_PARAMETER, "isa");
    BAD(exp_mode, (rbf_exp_mode)3, RBF_ERR_BAD_PARAMETER, "exp_mode");
    BAD(background[2], NAN, RBF_ERR_BAD_PARAMETER, "background[2]");
    BAD(width, 0, RBF_ERR_BAD_IMAGE_SIZE, "size");
    BAD(width, 100, RBF_ERR_BAD_IMAGE_SIZE, "framebuffer is");
    BAD(height, 1 << 20, RBF_ERR_BAD_IMAGE_SIZE, "exceeds");
#undef BAD
    EXPECT_NAMES(rbf_render(NULL, &cam, &tf, 1, &good, fb, NULL), RBF_ERR_NULL_ARGUMENT, "scene");
    EXPECT_NAMES(rbf_render(s, NULL, &tf, 1, &good, fb, NULL), RBF_ERR_NULL_ARGUMENT, "camera");
    EXPECT_NAMES(rbf_render(s, &cam, NULL, 1, &good, fb, NULL), RBF_ERR_NULL_ARGUMENT, "tfns");
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, NULL, fb, NULL), RBF_ERR_NULL_ARGUMENT, "params");
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &good, NULL, NULL), RBF_ERR_NULL_ARGUMENT, "framebuffer");
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 2, &good, fb, NULL), RBF_ERR_BAD_TRANSFER_FUNCTION, "num_tfns");
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
}

static void framebuffers(void **state)
{
    (void)state;
    rbf_framebuffer *fb = NULL;
    EXPECT_NAMES(rbf_framebuffer_create(0, 10, &fb), RBF_ERR_BAD_IMAGE_SIZE, "size");
    EXPECT_NAMES(rbf_framebuffer_create(10, -3, &fb), RBF_ERR_BAD_IMAGE_SIZE, "size");
    EXPECT_NAMES(rbf_framebuffer_create(1 << 30, 1 << 30, &fb), RBF_ERR_BAD_IMAGE_SIZE, "exceeds");
    EXPECT_NAMES(rbf_framebuffer_create(65536, 65536, &fb), RBF_ERR_BAD_IMAGE_SIZE, "exceeds");
    EXPECT_NAMES(rbf_framebuffer_create(4, 4, NULL), RBF_ERR_NULL_ARGUMENT, "out");
    assert_null(fb);
    rbf_framebuffer_release(NULL);
}

static void transfer_functions(void **state)
{
    (void)state;
    rbf_scene *s = three_particles();
    rbf_camera cam = rbf_camera_default();
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 4;
    rbf_framebuffer *fb = NULL;
    TU_EXPECT(rbf_framebuffer_create(4, 4, &fb), RBF_OK);
    rbf_tfn_point pts[3] = {{0, {0, 0, 0, 0}}, {1, {1, 1, 1, 1}}, {2, {1, 1, 1, 1}}};
    rbf_tfn tf = {pts, 3};
    pts[2].x = 0.5f; /* decreasing (equal x is a step, allowed) */
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_TRANSFER_FUNCTION, "decrease");
    pts[2].x = NAN;
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_TRANSFER_FUNCTION, "points[2].x");
    pts[2].x = 2.0f;
    pts[1].rgba[3] = -1.0f;
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_TRANSFER_FUNCTION, "rgba[3]");
    pts[1].rgba[3] = 1.0f;
    pts[1].rgba[0] = INFINITY;
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_TRANSFER_FUNCTION, "rgba[0]");
    pts[1].rgba[0] = 1.0f;
    tf.num_points = 0; /* one point is a constant, allowed */
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_TRANSFER_FUNCTION, "num_points");
    tf.num_points = 3;
    tf.points = NULL;
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_NULL_ARGUMENT, "points");
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
}

static void cameras(void **state)
{
    (void)state;
    rbf_scene *s = three_particles();
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.0f, 1.0f);
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 4;
    rbf_framebuffer *fb = NULL;
    TU_EXPECT(rbf_framebuffer_create(4, 4, &fb), RBF_OK);
    rbf_camera cam = rbf_camera_default();
    cam.look_at[0] = cam.eye[0], cam.look_at[1] = cam.eye[1], cam.look_at[2] = cam.eye[2];
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_CAMERA, "eye equals look_at");
    cam = rbf_camera_default();
    cam.up[0] = 0, cam.up[1] = 0, cam.up[2] = -3; /* parallel to the view */
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_CAMERA, "parallel");
    cam = rbf_camera_default();
    cam.up[1] = 0;
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_CAMERA, "up");
    cam = rbf_camera_default();
    cam.fovy_degrees = 180.0;
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_CAMERA, "fovy");
    cam = rbf_camera_default();
    cam.projection = RBF_ORTHOGRAPHIC;
    cam.height = 0.0;
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_CAMERA, "height");
    cam = rbf_camera_default();
    cam.eye[1] = NAN;
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_CAMERA, "finite");
    cam = rbf_camera_default();
    cam.projection = (rbf_projection)9;
    EXPECT_NAMES(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_CAMERA, "projection");
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
}

/* Out of memory is reported, not a crash: cap the address space, then ask for
 * a framebuffer larger than the cap. (ASan reserves terabytes of shadow
 * address space, so the cap cannot be used under it.) */
static void out_of_memory(void **state)
{
    (void)state;
#if defined(__SANITIZE_ADDRESS__)
    printf("[  SKIPPED ] out-of-memory check needs RLIMIT_AS, which ASan's shadow memory prevents\n");
    skip();
#else
    struct rlimit old;
    assert_int_equal(getrlimit(RLIMIT_AS, &old), 0);
    struct rlimit cap = old;
    cap.rlim_cur = (rlim_t)2 << 30; /* 2 GiB; the request below is 4 GiB */
    assert_int_equal(setrlimit(RLIMIT_AS, &cap), 0);
    rbf_framebuffer *fb = NULL;
    rbf_status st = rbf_framebuffer_create(32768, 8192, &fb);
    setrlimit(RLIMIT_AS, &old);
    if (st != RBF_ERR_OUT_OF_MEMORY)
        fail_msg("expected RBF_ERR_OUT_OF_MEMORY, got %s", rbf_status_name(st));
    assert_null(fb);
    assert_true(strstr(rbf_last_error(), "allocate") != NULL);
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(scene_setters),  cmocka_unit_test(render_parameters),
        cmocka_unit_test(framebuffers),   cmocka_unit_test(transfer_functions),
        cmocka_unit_test(cameras),        cmocka_unit_test(out_of_memory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
