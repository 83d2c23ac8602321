/* rbf_scene_set_keep_staged: a scene committed with keep = 0 frees the
 * setters' copies, renders bit for bit like the same scene that keeps them,
 * and refuses a re-commit, naming each dropped array, until it is set again. */
#include <string.h>

#include "test_util.h"

#define EXPECT_NAMES(call, expected, word)                                                       \
    do {                                                                                         \
        TU_EXPECT(call, expected);                                                               \
        if (!strstr(rbf_last_error(), word))                                                     \
            fail_msg("message \"%s\" does not name \"%s\"", rbf_last_error(), word);            \
    } while (0)

enum { N = 3000, W = 48 };

static rbf_scene *make_scene(const tu_cloud *c, int keep)
{
    rbf_scene *s = NULL;
    TU_EXPECT(rbf_scene_create(&s), RBF_OK);
    TU_EXPECT(rbf_scene_set_keep_staged(s, keep), RBF_OK);
    TU_EXPECT(rbf_scene_set_positions(s, c->xyz, c->n), RBF_OK);
    TU_EXPECT(rbf_scene_set_radii(s, c->radii, c->n), RBF_OK);
    TU_EXPECT(rbf_scene_set_values(s, c->values, c->n), RBF_OK);
    TU_EXPECT(rbf_scene_commit(s), RBF_OK);
    return s;
}

static rbf_framebuffer *render(const rbf_scene *s)
{
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 2.0f, 4.0f);
    rbf_camera cam = rbf_camera_default();
    cam.eye[2] = 6;
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = W;
    return tu_render(s, &cam, &tf, 1, &p, NULL);
}

static void assert_same_pixels(const rbf_framebuffer *a, const rbf_framebuffer *b)
{
    assert_memory_equal(rbf_framebuffer_pixels(a), rbf_framebuffer_pixels(b),
                        4 * W * W * sizeof(float));
}

static void test_dropped_copies_render_the_same(void **state)
{
    (void)state;
    tu_cloud c = tu_cloud_random(N, 7, 1.0, NULL, 0.05f, 0.12f, 0.2f, 1.0f, 1);
    rbf_scene *kept = make_scene(&c, 1), *dropped = make_scene(&c, 0);
    rbf_scene_info ik, id;
    TU_EXPECT(rbf_scene_get_info(kept, &ik), RBF_OK);
    TU_EXPECT(rbf_scene_get_info(dropped, &id), RBF_OK);
    /* float positions + radii + values */
    assert_int_equal(ik.staged_bytes, (size_t)N * (3 + 1 + 1) * sizeof(float));
    assert_int_equal(id.staged_bytes, 0);
    assert_int_equal(id.bytes, ik.bytes);
    assert_int_equal(id.num_particles, N);
    assert_true(id.per_particle_radius && id.per_particle_value);
    rbf_framebuffer *a = render(kept), *b = render(dropped);
    assert_same_pixels(a, b);
    rbf_framebuffer_release(b);

    /* re-commit: refused until every dropped array is set again */
    EXPECT_NAMES(rbf_scene_commit(dropped), RBF_ERR_NO_PARTICLES, "positions");
    TU_EXPECT(rbf_scene_set_positions(dropped, c.xyz, N), RBF_OK);
    EXPECT_NAMES(rbf_scene_commit(dropped), RBF_ERR_NO_PARTICLES, "radii");
    TU_EXPECT(rbf_scene_set_radii(dropped, c.radii, N), RBF_OK);
    EXPECT_NAMES(rbf_scene_commit(dropped), RBF_ERR_NO_PARTICLES, "values");
    TU_EXPECT(rbf_scene_set_values(dropped, c.values, N), RBF_OK);
    TU_EXPECT(rbf_scene_commit(dropped), RBF_OK);
    b = render(dropped);
    assert_same_pixels(a, b);
    rbf_framebuffer_release(b);

    /* a constant setter also satisfies the dropped per-particle array */
    TU_EXPECT(rbf_scene_set_positions(dropped, c.xyz, N), RBF_OK);
    TU_EXPECT(rbf_scene_set_radius(dropped, 0.1f), RBF_OK);
    TU_EXPECT(rbf_scene_set_value(dropped, 1.0f), RBF_OK);
    TU_EXPECT(rbf_scene_commit(dropped), RBF_OK);
    TU_EXPECT(rbf_scene_get_info(dropped, &id), RBF_OK);
    assert_false(id.per_particle_radius || id.per_particle_value);

    /* keep = 1 again: copies stay, re-commit without setters works */
    TU_EXPECT(rbf_scene_set_keep_staged(dropped, 1), RBF_OK);
    TU_EXPECT(rbf_scene_set_positions(dropped, c.xyz, N), RBF_OK);
    TU_EXPECT(rbf_scene_commit(dropped), RBF_OK);
    TU_EXPECT(rbf_scene_commit(dropped), RBF_OK);

    rbf_framebuffer_release(a);
    rbf_scene_release(kept);
    rbf_scene_release(dropped);
    tu_cloud_free(&c);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    rbf_scene *s = tu_one_particle();
    EXPECT_NAMES(rbf_scene_set_keep_staged(NULL, 0), RBF_ERR_NULL_ARGUMENT, "scene");
    EXPECT_NAMES(rbf_scene_set_keep_staged(s, 2), RBF_ERR_BAD_PARAMETER, "keep");
    EXPECT_NAMES(rbf_scene_set_keep_staged(s, -1), RBF_ERR_BAD_PARAMETER, "keep");
    rbf_scene_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dropped_copies_render_the_same),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
