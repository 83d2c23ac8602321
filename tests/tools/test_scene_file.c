/* JSON scene files: write-then-read round trips every item exactly; unknown
 * keys and wrong types are rejected with a message naming the key. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "scene_file.h"
#include "test_util.h"

/* A description with every item set to a non-default, awkward value. */
static void make_full(rbft_desc *d)
{
    int f, i;
    rbft_desc_init(d);
    d->source = RBFT_SOURCE_GENERATOR;
    d->generator = RBFT_SCENE_NANOSPHERE;
    d->n = 123457;
    d->seed = 18446744073709551557ull; /* > 2^53: written as a string */
    d->bvh_quality = RBF_BVH_HIGH;
    d->leaf_size = 17;
    d->camera.projection = RBF_ORTHOGRAPHIC;
    d->camera.eye[0] = 0.1;
    d->camera.eye[1] = -2.0 / 3.0;
    d->camera.eye[2] = 1e6 + 0.3;
    d->camera.look_at[0] = 0.5;
    d->camera.look_at[1] = 0.25;
    d->camera.look_at[2] = 1.0 / 7.0;
    d->camera.up[0] = 0.0;
    d->camera.up[1] = 0.0;
    d->camera.up[2] = 1.0;
    d->camera.fovy_degrees = 33.3;
    d->camera.height = 2.0 / 3.0;
    d->tfns.count = 2;
    for (f = 0; f < 2; ++f) {
        d->tfns.num_points[f] = 3 + f;
        for (i = 0; i < 3 + f; ++i) {
            d->tfns.points[f][i].x = 0.1f * (float)i + 1.0f / 3.0f;
            d->tfns.points[f][i].rgba[0] = 1.0f / (float)(i + 3);
            d->tfns.points[f][i].rgba[1] = 0.7f;
            d->tfns.points[f][i].rgba[2] = (float)f;
            d->tfns.points[f][i].rgba[3] = 12.345678f * (float)i;
        }
    }
    d->params.width = 321;
    d->params.height = 123;
    d->params.dt = 0.0123456789f;
    d->params.sigma = 3.1f;
    d->params.kappa = 0.7f;
    d->params.opacity_scale = 1.7f;
    d->params.alpha_ext = 0.95f;
    d->params.buffer_len = 64;
    d->params.tile_size = 16;
    d->params.threads = 3;
    d->params.isa = RBF_ISA_SSE;
    d->params.exp_mode = RBF_EXP_FAST;
    d->params.kernel = RBF_KERNEL_SMOOTH;
    d->params.target_error = 1e-3f;
    d->params.adaptive_steps = 27.5f;
    d->params.amplitude_tolerance = 1.0f / 3000.0f;
    d->params.background[0] = 0.1f;
    d->params.background[1] = 0.2f;
    d->params.background[2] = 1.0f / 3.0f;
    d->params.background[3] = 1.0f;
    d->reference = 1;
    strcpy(d->output, "out dir/ü.exr");
    /* read options (written for a file source) and the classification */
    d->read.radius_mode = RBF_RADIUS_COLUMN;
    d->read.radius = 0.3f + 1e-7f;
    d->read.radius_scale = 1.0f / 3.0f;
    strcpy(d->radius_column, "r \"col\"");
    d->read.value_mode = RBF_VALUE_DENSITY;
    strcpy(d->value_column, "charge");
    d->read.field_mode = RBF_FIELD_TYPE;
    d->read.frame = 4000000000u;
    d->read.hdf5_part_type = 5;
    d->read.unknown_element_ok = 1;
    strcpy(d->select, "protein and name \"C*\" or sphere 1 2 3 4");
    d->read.keep_virtual_sites = 1;
    d->read.wrap = 1;
    d->read.replicate[0] = 2, d->read.replicate[1] = 1, d->read.replicate[2] = 1000;
    strcpy(d->colormap, "heat,inferno");
    d->range[0] = -1.0f / 3.0f;
    d->range[1] = 7.25f;
    d->log_scale = 1;
    d->legend = 1;
    /* image mode and analysis features */
    d->projection_mode = 1;
    d->projection_linear = 1;
    d->params.lighting = 1;
    d->params.light_dir[0] = -1.0f / 3.0f;
    d->params.light_dir[1] = 0.0f;
    d->params.light_dir[2] = 2.5f;
    d->params.ambient = 0.1f + 1e-7f;
    d->params.diffuse = 2.0f / 3.0f;
    d->params.specular = 0.0f;
    d->params.shininess = 1024;
    d->params.visible_fields = ((uint64_t)1 << 63) | 2u;
    d->params.sphere_scale = 1.0f / 7.0f;
    d->params.sphere_fields = 1u;
    d->num_sphere_colors = 2;
    for (f = 0; f < 2; ++f)
        for (i = 0; i < 3; ++i)
            d->sphere_colors[f][i] = 0.1f * (float)(f + 1) + (float)i / 3.0f;
    strcpy(d->color_by, "radius");
    strcpy(d->color_map, "inferno");
    d->color_range[0] = -2.0f / 3.0f;
    d->color_range[1] = 1e-3f;
    d->color_scale = 2; /* symlog: "linear" is not written */
    d->color_linthresh = 1.0f / 3.0f;
    d->set = RBFT_SET_OF(RBFT_SET_BVH_QUALITY, RBFT_SET_LEAF_SIZE, RBFT_SET_COLOR_RANGE,
                         RBFT_SET_COLOR_LINTHRESH);
}

/* The read options and classification of two descriptions agree. */
static void check_same_read(const rbft_desc *a, const rbft_desc *b)
{
    assert_int_equal(a->read.radius_mode, b->read.radius_mode);
    assert_true(a->read.radius == b->read.radius);
    assert_true(a->read.radius_scale == b->read.radius_scale);
    assert_string_equal(a->radius_column, b->radius_column);
    assert_int_equal(a->read.value_mode, b->read.value_mode);
    assert_string_equal(a->value_column, b->value_column);
    assert_int_equal(a->read.field_mode, b->read.field_mode);
    assert_int_equal(a->read.frame, b->read.frame);
    assert_int_equal(a->read.hdf5_part_type, b->read.hdf5_part_type);
    assert_int_equal(a->read.unknown_element_ok, b->read.unknown_element_ok);
    assert_string_equal(a->select, b->select);
    assert_int_equal(a->read.keep_virtual_sites, b->read.keep_virtual_sites);
    assert_int_equal(a->read.wrap, b->read.wrap);
    assert_memory_equal(a->read.replicate, b->read.replicate, sizeof a->read.replicate);
    assert_true(rbft_set_equal(rbft_set_intersect(b->set, RBFT_SET_READ_ALL), RBFT_SET_READ_ALL));
}

/* Field by field: rbf_camera has padding after `projection`. */
static void check_camera(const rbf_camera *a, const rbf_camera *b)
{
    int i;
    assert_int_equal(a->projection, b->projection);
    for (i = 0; i < 3; ++i) {
        assert_true(a->eye[i] == b->eye[i]);
        assert_true(a->look_at[i] == b->look_at[i]);
        assert_true(a->up[i] == b->up[i]);
    }
    assert_true(a->fovy_degrees == b->fovy_degrees);
    assert_true(a->height == b->height);
}

static void check_same(const rbft_desc *a, const rbft_desc *b)
{
    int f, i, c;
    assert_int_equal(a->source, b->source);
    if (a->source == RBFT_SOURCE_GENERATOR) {
        assert_int_equal(a->generator, b->generator);
        assert_true(a->n == b->n);
        assert_true(a->seed == b->seed);
    } else {
        assert_string_equal(a->file, b->file);
        assert_string_equal(a->format, b->format);
    }
    assert_int_equal(a->bvh_quality, b->bvh_quality);
    assert_int_equal(a->leaf_size, b->leaf_size);
    check_camera(&a->camera, &b->camera);
    assert_int_equal(a->tfns.count, b->tfns.count);
    for (f = 0; f < a->tfns.count; ++f) {
        assert_int_equal(a->tfns.num_points[f], b->tfns.num_points[f]);
        for (i = 0; i < a->tfns.num_points[f]; ++i) {
            assert_true(a->tfns.points[f][i].x == b->tfns.points[f][i].x);
            for (c = 0; c < 4; ++c)
                assert_true(a->tfns.points[f][i].rgba[c] == b->tfns.points[f][i].rgba[c]);
        }
    }
    assert_memory_equal(&a->params, &b->params, sizeof a->params);
    assert_int_equal(a->reference, b->reference);
    assert_string_equal(a->output, b->output);
    assert_int_equal(a->projection_mode, b->projection_mode);
    assert_int_equal(a->projection_linear, b->projection_linear);
    assert_int_equal(a->num_sphere_colors, b->num_sphere_colors);
    for (f = 0; f < a->num_sphere_colors; ++f)
        for (c = 0; c < 3; ++c)
            assert_true(a->sphere_colors[f][c] == b->sphere_colors[f][c]);
    assert_string_equal(a->color_by, b->color_by);
    assert_string_equal(a->color_map, b->color_map);
    if (rbft_set_has(a->set, RBFT_SET_COLOR_RANGE)) {
        assert_true(a->color_range[0] == b->color_range[0]);
        assert_true(a->color_range[1] == b->color_range[1]);
    }
    assert_int_equal(a->color_scale, b->color_scale);
    if (rbft_set_has(a->set, RBFT_SET_COLOR_LINTHRESH))
        assert_true(a->color_linthresh == b->color_linthresh);
}

static void test_round_trip_text(void **state)
{
    rbft_desc a, b;
    char *json = NULL;
    rbft_error err;
    (void)state;
    make_full(&a);
    assert_int_equal(rbft_desc_to_json(&a, &json, &err), RBFT_OK);
    rbft_desc_init(&b);
    if (rbft_desc_parse(json, &b, &err) != RBFT_OK)
        fail_msg("parse: %s\n%s", err.message, json);
    free(json);
    check_same(&a, &b);
    /* Every item was written, so every item is set after reading, except what
     * a generator source without a trajectory or field ranges does not write
     * (the file format and read options, the trajectory, field ranges). */
    {
        rbft_set want = rbft_set_none();
        int k;
        for (k = 0; k < RBFT_SET_COUNT; ++k)
            rbft_set_add(&want, k);
        want = rbft_set_minus(want, RBFT_SET_READ_ALL);
        want = rbft_set_minus(want, RBFT_SET_OF(RBFT_SET_FORMAT, RBFT_SET_NPY,
                                                RBFT_SET_TRAJECTORY, RBFT_SET_MP4, RBFT_SET_FPS,
                                                RBFT_SET_FIELD_RANGES));
        assert_true(rbft_set_has(want, RBFT_SET_ADAPTIVE_STEPS)); /* beyond 64 items */
        assert_true(rbft_set_equal(b.set, want));
    }
}

static void test_round_trip_file_source(void **state)
{
    char dir[512], path[600];
    rbft_desc a, b;
    rbft_error err;
    (void)state;
    assert_true(make_temp_dir(dir, sizeof dir));
    join_path(path, sizeof path, dir, "scene.json");
    make_full(&a);
    a.source = RBFT_SOURCE_FILE;
    strcpy(a.file, "/data/atoms \"quoted\".rbfp");
    strcpy(a.format, "raw");
    a.set = rbft_set_none(); /* bvh options not written */
    a.params.isa = RBF_ISA_AUTO;
    assert_int_equal(rbft_desc_write(path, &a, &err), RBFT_OK);
    rbft_desc_init(&b);
    assert_int_equal(rbft_desc_read(path, &b, &err), RBFT_OK);
    assert_false(rbft_set_any(b.set, RBFT_SET_OF(RBFT_SET_BVH_QUALITY, RBFT_SET_LEAF_SIZE)));
    b.bvh_quality = a.bvh_quality;
    b.leaf_size = a.leaf_size;
    /* an output in a directory that does not exist (yet) is stored absolute,
     * so that it names the same file from the scene file's directory */
    {
        char cwd[2048], want[8192];
        assert_non_null(getcwd(cwd, sizeof cwd));
        strcpy(want, cwd);
        strcat(want, "/");
        strcat(want, a.output);
        assert_string_equal(b.output, want);
        strcpy(b.output, a.output);
    }
    check_same(&a, &b);
    check_same_read(&a, &b);
    assert_string_equal(a.colormap, b.colormap);
    assert_true(a.range[0] == b.range[0] && a.range[1] == b.range[1]);
    assert_int_equal(a.log_scale, b.log_scale);
    assert_int_equal(a.legend, b.legend);
    remove(path);
    rmdir(dir);
}

static void test_partial_file_sets_only_its_keys(void **state)
{
    rbft_desc d, before;
    rbft_error err;
    (void)state;
    rbft_desc_init(&d);
    before = d;
    assert_int_equal(rbft_desc_parse("{\"render\": {\"dt\": 0.5}, \"camera\": {\"fovy\": 20}}",
                                     &d, &err),
                     RBFT_OK);
    assert_true(rbft_set_equal(d.set, RBFT_SET_OF(RBFT_SET_DT, RBFT_SET_FOVY)));
    assert_true(d.params.dt == 0.5f);
    assert_true(d.camera.fovy_degrees == 20.0);
    d.params.dt = before.params.dt;
    d.camera.fovy_degrees = before.camera.fovy_degrees;
    d.set = rbft_set_none();
    assert_memory_equal(&d.params, &before.params, sizeof d.params);
    check_camera(&d.camera, &before.camera);
    assert_int_equal(rbft_desc_parse("{}", &d, &err), RBFT_OK);
}

static void test_merge_layers(void **state)
{
    rbft_desc base, file, cli;
    rbft_error err;
    (void)state;
    rbft_desc_init(&base);
    base.params.dt = 1.0f;
    base.params.sigma = 5.0f;
    rbft_desc_init(&file);
    assert_int_equal(rbft_desc_parse("{\"render\": {\"dt\": 0.25, \"sigma\": 3}}", &file, &err),
                     RBFT_OK);
    rbft_desc_init(&cli);
    cli.params.sigma = 4.0f;
    cli.set = RBFT_SET_OF(RBFT_SET_SIGMA);
    rbft_desc_merge(&base, &file);
    rbft_desc_merge(&base, &cli);
    assert_true(base.params.dt == 0.25f);  /* file over base */
    assert_true(base.params.sigma == 4.0f); /* command line over file */
    assert_true(rbft_set_equal(base.set, RBFT_SET_OF(RBFT_SET_DT, RBFT_SET_SIGMA)));
}

typedef struct bad_case {
    const char *json, *needle;
} bad_case;

static void test_rejects_bad_keys_and_types(void **state)
{
    static const bad_case cases[] = {
        {"{\"bogus\": 1}", "unknown key 'bogus'"},
        {"{\"camera\": {\"fov\": 40}}", "unknown key 'camera.fov'"},
        {"{\"render\": {\"dtt\": 0.1}}", "unknown key 'render.dtt'"},
        {"{\"scene\": {\"generator\": \"uniform\", \"size\": 3}}", "unknown key 'scene.size'"},
        {"{\"transfer_functions\": [{\"points\": [{\"x\": 0, \"rgba\": [0,0,0,0], \"y\": 1},"
         "{\"x\": 1, \"rgba\": [1,1,1,1]}]}]}",
         "unknown key 'transfer_functions[0].points[0].y'"},
        {"{\"transfer_functions\": [{\"pts\": []}]}", "unknown key 'transfer_functions[0].pts'"},
        {"{\"render\": {\"dt\": \"0.1\"}}", "'render.dt' must be a number"},
        {"{\"render\": {\"width\": 10.5}}", "'render.width' must be an integer"},
        {"{\"render\": {\"width\": 0}}", "'render.width' must be an integer"},
        {"{\"render\": {\"threads\": -1}}", "'render.threads'"},
        {"{\"render\": {\"reference\": 1}}", "'render.reference' must be true or false"},
        {"{\"render\": {\"isa\": \"neon\"}}", "'render.isa'"},
        {"{\"render\": {\"exp\": 3}}", "'render.exp' must be a string"},
        {"{\"render\": {\"adaptive_steps\": 0.5}}", "'render.adaptive_steps' must be 0"},
        {"{\"render\": {\"adaptive_steps\": 20000}}", "'render.adaptive_steps' must be 0"},
        {"{\"render\": {\"adaptive_steps\": \"9\"}}", "'render.adaptive_steps' must be"},
        {"{\"render\": {\"amplitude_tolerance\": 1}}", "'render.amplitude_tolerance' must be 0"},
        {"{\"render\": {\"amplitude_tolerance\": -1e-3}}",
         "'render.amplitude_tolerance' must be 0"},
        {"{\"render\": {\"background\": [0, 0, 0]}}", "'render.background' must be an array of 4"},
        {"{\"render\": []}", "'render' must be an object"},
        {"{\"camera\": {\"eye\": [0, 0]}}", "'camera.eye' must be an array of 3"},
        {"{\"camera\": {\"eye\": [0, \"a\", 0]}}", "'camera.eye'"},
        {"{\"camera\": {\"projection\": \"fisheye\"}}", "'camera.projection'"},
        {"{\"scene\": {\"generator\": \"cube\"}}", "'scene.generator'"},
        {"{\"scene\": {\"n\": 1.5}}", "'scene.n' must be an integer"},
        {"{\"scene\": {\"read\": {\"replicate\": [2, 0, 1]}}}", "'scene.read.replicate' must be [NA"},
        {"{\"scene\": {\"read\": {\"replicate\": [2, 1.5, 1]}}}", "'scene.read.replicate' must be [NA"},
        {"{\"scene\": {\"read\": {\"replicate\": [2, 1]}}}", "'scene.read.replicate'"},
        {"{\"scene\": {\"read\": {\"wrap\": 1}}}", "'scene.read.wrap' must be true or false"},
        {"{\"scene\": {\"n\": 0}}", "'scene.n' must be an integer"},
        {"{\"scene\": {\"seed\": \"12x\"}}", "'scene.seed'"},
        {"{\"scene\": {\"generator\": \"uniform\", \"file\": \"a.rbfp\"}}", "exclusive"},
        {"{\"scene\": {\"leaf_size\": true}}", "'scene.leaf_size' must be a number"},
        {"{\"transfer_functions\": {}}", "'transfer_functions' must be an array"},
        {"{\"transfer_functions\": [{\"points\": [{\"x\": 0, \"rgba\": [0,0,0,0]}]}]}",
         "'transfer_functions[0].points' must be an array of 2"},
        {"{\"transfer_functions\": [{\"points\": [{\"rgba\": [0,0,0,0]}, {\"x\": 1, "
         "\"rgba\": [1,1,1,1]}]}]}",
         "'transfer_functions[0].points[0].x' is missing"},
        {"{\"transfer_functions\": [{\"points\": [{\"x\": 0, \"rgba\": [0,0,0]}, {\"x\": 1, "
         "\"rgba\": [1,1,1,1]}]}]}",
         "'transfer_functions[0].points[0].rgba' must be an array of 4"},
        {"{\"output\": 5}", "'output' must be a string"},
        {"{\"trajectory\": []}", "'trajectory' must be an object"},
        {"{\"trajectory\": {\"every\": 2}}", "unknown key 'trajectory.every'"},
        {"{\"trajectory\": {\"first\": -1}}", "'trajectory.first'"},
        {"{\"trajectory\": {\"first\": 3, \"last\": 2}}", "'trajectory.last' must be a frame at"},
        {"{\"trajectory\": {\"fps\": 0}}", "'trajectory.fps' must be an integer"},
        {"{\"trajectory\": {\"mp4\": 1}}", "'trajectory.mp4' must be a string"},
        {"{\"classification\": {\"field_ranges\": [[0]]}}", "'classification.field_ranges'"},
        {"{\"scene\": {\"read\": {\"npy_fields\": 3}}}", "'scene.read.npy_fields' must be a string"},
        {"{\"version\": 2}", "'version' must be 1"},
        {"[1, 2]", "top level must be an object"},
        {"{\"render\": {\"dt\": 0.1,}}", "invalid JSON"},
        {"{\n\n\"render\": }", "line 3"},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        rbft_desc d;
        rbft_error err;
        rbft_status st;
        rbft_desc_init(&d);
        err.message[0] = '\0';
        st = rbft_desc_parse(cases[i].json, &d, &err);
        if (st != RBFT_ERR_FORMAT || !strstr(err.message, cases[i].needle))
            fail_msg("case %zu %s: status %d, message '%s', expected '%s'", i, cases[i].json,
                     (int)st, err.message, cases[i].needle);
    }
}

static void test_read_errors_name_the_file(void **state)
{
    char dir[512], path[600];
    rbft_desc d;
    rbft_error err;
    FILE *fp;
    (void)state;
    assert_true(make_temp_dir(dir, sizeof dir));
    join_path(path, sizeof path, dir, "bad.json");
    fp = fopen(path, "w");
    assert_non_null(fp);
    fputs("{\"render\": {\"sigmaa\": 2}}", fp);
    fclose(fp);
    rbft_desc_init(&d);
    assert_int_equal(rbft_desc_read(path, &d, &err), RBFT_ERR_FORMAT);
    assert_non_null(strstr(err.message, "bad.json"));
    assert_non_null(strstr(err.message, "render.sigmaa"));
    remove(path);
    join_path(path, sizeof path, dir, "missing.json");
    assert_int_equal(rbft_desc_read(path, &d, &err), RBFT_ERR_IO);
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_text),
        cmocka_unit_test(test_round_trip_file_source),
        cmocka_unit_test(test_partial_file_sets_only_its_keys),
        cmocka_unit_test(test_merge_layers),
        cmocka_unit_test(test_rejects_bad_keys_and_types),
        cmocka_unit_test(test_read_errors_name_the_file),
    };
    return cmocka_run_group_tests_name("tools_scene_file", tests, NULL, NULL);
}
