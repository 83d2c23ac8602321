/* The layering rbfrender and rbfview share (tools/common/scene_layers.h): options
 * over a scene file over the preset, item by item; the scene file's analysis
 * features handed to the analysis options; their errors name the key. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "scene_layers.h"

static rbft_desc file_d, cli_d, out_d; /* large: not on the stack */

/* A scene file's read options stay when the command line gives another one. */
static void test_read_options_layer_per_item(void **state)
{
    const rbft_desc *layers[2] = {&file_d, &cli_d};
    rbft_error e;
    rbf_read_options ro;
    (void)state;
    rbft_desc_init(&file_d);
    assert_int_equal(rbft_desc_parse("{\"scene\": {\"file\": \"a.xyz\", \"read\": {"
                                     "\"field_mode\": \"element\", \"frame\": 3, "
                                     "\"radius_mode\": \"column\", \"radius_column\": \"rad\"}}}",
                                     &file_d, &e),
                     RBFT_OK);
    rbft_desc_init(&cli_d);
    assert_int_equal(rbft_desc_read_option(&cli_d, "radius-scale", "0.5", &e), RBFT_OK);
    assert_int_equal(rbft_desc_read_option(&cli_d, "value-column", "charge", &e), RBFT_OK);
    assert_null(cli_d.read.value_column); /* copied into the description, not kept as given */
    rbft_desc_stack(&out_d, layers, 2);
    ro = rbft_desc_read_options(&out_d);
    assert_int_equal(ro.field_mode, RBF_FIELD_ELEMENT);
    assert_int_equal(ro.frame, 3);
    assert_string_equal(ro.radius_column, "rad");
    assert_int_equal(ro.radius_mode, RBF_RADIUS_COLUMN);
    assert_true(ro.radius_scale == 0.5f);
    assert_string_equal(ro.value_column, "charge");
    assert_int_equal(ro.value_mode, RBF_VALUE_COLUMN);
    assert_int_equal(rbft_desc_read_option(&cli_d, "radius-scale", "-1", &e), RBFT_ERR_ARGUMENT);
    assert_int_equal(rbft_desc_read_option(&cli_d, "no-such-option", "1", &e), RBFT_ERR_ARGUMENT);
}

/* The preset gives camera, transfer functions, dt, background and size; layers win. */
static void test_on_preset(void **state)
{
    const rbft_desc *layers[2] = {&file_d, &cli_d};
    rbft_preset preset;
    rbft_error e;
    (void)state;
    memset(&preset, 0, sizeof preset);
    preset.camera = rbf_camera_default();
    preset.camera.eye[0] = 7.0;
    preset.dt = 0.125f;
    preset.background[2] = 0.5f;
    preset.tfns.count = 1;
    rbft_desc_init(&file_d);
    assert_int_equal(rbft_desc_parse("{\"render\": {\"dt\": 0.25, \"lighting\": true, "
                                     "\"ambient\": 0.5}}",
                                     &file_d, &e),
                     RBFT_OK);
    rbft_desc_init(&cli_d);
    cli_d.params.ambient = 0.75f;
    rbft_set_add(&cli_d.set, RBFT_SET_AMBIENT);
    rbft_desc_on_preset(&file_d, &preset, 64, 32, layers, 2, &out_d);
    assert_true(out_d.camera.eye[0] == 7.0);
    assert_true(out_d.params.background[2] == 0.5f);
    assert_int_equal(out_d.params.width, 64);
    assert_int_equal(out_d.params.height, 32);
    assert_int_equal(out_d.tfns.count, 1);
    assert_true(out_d.params.dt == 0.25f);      /* the scene file over the preset */
    assert_int_equal(out_d.params.lighting, 1); /* the scene file's, not overwritten */
    assert_true(out_d.params.ambient == 0.75f); /* the command line over the scene file */
}

static void test_analysis_from_the_scene_file(void **state)
{
    rbft_analysis a;
    rbf_render_params p = rbf_render_params_default();
    rbft_error e;
    (void)state;
    rbft_desc_init(&file_d);
    assert_int_equal(rbft_desc_parse("{\"attribute\": {\"source\": \"y\", \"colormap\": \"heat\", "
                                     "\"range\": [0.1, 0.7]}, \"render\": {\"sphere_colors\": "
                                     "[[1, 0, 0], [0, 0.5, 1]]}}",
                                     &file_d, &e),
                     RBFT_OK);
    assert_int_equal(rbft_desc_analysis(&file_d, 2, &a, &p, &e), RBFT_OK);
    assert_string_equal(a.color_by, "y");
    assert_string_equal(a.color_map, "heat");
    assert_int_equal(a.range_set, 1);
    assert_true(a.range[0] == 0.1f && a.range[1] == 0.7f);
    assert_non_null(p.sphere_colors);
    assert_true(p.sphere_colors[3] == 0.0f && p.sphere_colors[4] == 0.5f &&
                p.sphere_colors[5] == 1.0f);
    /* and back into a description (what --save-scene writes) */
    rbft_desc_init(&out_d);
    rbft_desc_record_analysis(&a, &p, 2, &out_d);
    assert_string_equal(out_d.color_by, "y");
    assert_true(rbft_set_has(out_d.set, RBFT_SET_COLOR_RANGE) && out_d.color_range[1] == 0.7f);
    assert_int_equal(out_d.num_sphere_colors, 2);
    assert_true(out_d.sphere_colors[1][2] == 1.0f);
    rbft_analysis_free(&a);
    /* a scene of three fields: two colours are wrong, and the message says which key */
    assert_int_equal(rbft_desc_analysis(&file_d, 3, &a, &p, &e), RBFT_ERR_ARGUMENT);
    assert_non_null(strstr(e.message, "'render.sphere_colors'"));
    rbft_analysis_free(&a);
    rbft_desc_init(&file_d);
    /* any column name is a source (the reader checks it), but not one too long */
    strcpy(file_d.color_by, "a_column_name_of_more_than_31_chars");
    assert_int_equal(rbft_desc_analysis(&file_d, 1, &a, &p, &e), RBFT_ERR_ARGUMENT);
    assert_non_null(strstr(e.message, "'attribute.source'"));
    rbft_analysis_free(&a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_read_options_layer_per_item),
        cmocka_unit_test(test_on_preset),
        cmocka_unit_test(test_analysis_from_the_scene_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
