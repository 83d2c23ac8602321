/* The parameter table (lib/params/params.c) against what the header documents, and
 * every row's range against what the render calls actually accept. The
 * expected defaults and ranges below are written from include/rbfvol.h's
 * comments, not read from the table. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "test_util.h"

typedef struct documented {
    const char *key;
    double def, lo, hi; /* accepted range: lo..hi (exclusivity below) */
    int lo_x, hi_x, zero_off;
} documented;

static const documented docs_rows[] = {
    {"width", 512, 1, 65536, 0, 0, 0},        {"height", 512, 1, 65536, 0, 0, 0},
    {"dt", 0.5, 0, INFINITY, 1, 0, 0},        {"sigma", 2, 0, 1000, 1, 0, 0},
    {"kappa", 1, 0, INFINITY, 1, 0, 0},       {"opacity_scale", 1, 0, INFINITY, 0, 0, 0},
    {"alpha_ext", 0.99, 0, 1, 1, 0, 0},       {"buffer_len", 128, 1, 4096, 0, 0, 0},
    {"threads", 0, 0, 1024, 0, 0, 0},         {"tile_size", 32, 1, 4096, 0, 0, 0},
    {"shininess", 24, 1, 1024, 0, 0, 0},      {"ambient", 0.25, 0, INFINITY, 0, 0, 0},
    {"diffuse", 0.75, 0, INFINITY, 0, 0, 0},  {"specular", 0.3, 0, INFINITY, 0, 0, 0},
    {"target_error", 0, 1e-6, 1, 0, 0, 1},    {"adaptive_steps", 0, 1, 10000, 0, 0, 1},
    {"amplitude_tolerance", 0, 0, 1, 1, 1, 1}, {"leaf_size", 32, 1, 32, 0, 0, 0},
};

static void table_matches_the_header(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof docs_rows / sizeof docs_rows[0]; ++i) {
        const documented *d = &docs_rows[i];
        const rbf_param_info *info = rbf_param_find(d->key);
        print_message("%s\n", d->key);
        assert_non_null(info);
        assert_string_equal(info->key, d->key);
        assert_true(info->default_value == (double)(float)d->def || info->default_value == d->def);
        assert_true(info->min == d->lo && info->max == d->hi);
        assert_int_equal(info->min_exclusive, d->lo_x);
        assert_int_equal(info->max_exclusive, d->hi_x);
        assert_int_equal(info->zero_is_off, d->zero_off);
        assert_non_null(info->doc);
        assert_true(strlen(info->doc) > 5);
    }
    assert_null(rbf_param_find("no_such_key"));
    assert_null(rbf_param_at(-1));
    assert_null(rbf_param_at(rbf_param_count()));
    for (int i = 0; i < rbf_param_count(); ++i) /* every key once */
        for (int j = i + 1; j < rbf_param_count(); ++j)
            assert_string_not_equal(rbf_param_at(i)->key, rbf_param_at(j)->key);
}

static void defaults_are_the_tables(void **state)
{
    (void)state;
    const rbf_render_params p = rbf_render_params_default();
    assert_int_equal(p.width, 512);
    assert_int_equal(p.height, 512);
    assert_true(p.dt == 0.5f && p.sigma == 2.0f && p.kappa == 1.0f && p.opacity_scale == 1.0f);
    assert_true(p.alpha_ext == 0.99f);
    assert_int_equal(p.buffer_len, 128);
    assert_int_equal(p.tile_size, 32);
    assert_int_equal(p.threads, 0);
    assert_int_equal(p.isa, RBF_ISA_AUTO);
    assert_int_equal(p.exp_mode, RBF_EXP_ACCURATE);
    assert_int_equal(p.kernel, RBF_KERNEL_GAUSSIAN);
    assert_true(p.ambient == 0.25f && p.diffuse == 0.75f && p.specular == 0.3f);
    assert_int_equal(p.shininess, 24);
    assert_true(p.target_error == 0.0f && p.adaptive_steps == 0.0f && p.amplitude_tolerance == 0.0f);
    assert_true(p.light_dir[0] == 0.0f && p.light_dir[1] == 0.0f && p.light_dir[2] == 0.0f);
    assert_null(p.attribute_colormap);
    assert_null(p.sphere_colors);
    assert_true(p.visible_fields == 0 && p.sphere_fields == 0 && p.sphere_scale == 0.0f);
    assert_int_equal(p.lighting, 0);
    assert_int_equal(p.count_work, 0);
}

/* Each enum row names its values as the rbf_*_name functions do. */
static void enum_rows_use_the_enum_names(void **state)
{
    (void)state;
    const rbf_param_info *isa = rbf_param_find("isa"), *ex = rbf_param_find("exp_mode"),
                         *kn = rbf_param_find("kernel"), *q = rbf_param_find("bvh_quality");
    assert_int_equal(isa->num_names, RBF_ISA_COUNT);
    for (int i = 0; i < RBF_ISA_COUNT; ++i)
        assert_string_equal(isa->names[i], rbf_isa_name((rbf_isa)i));
    assert_string_equal(ex->names[1], "fast");
    assert_string_equal(kn->names[1], "smooth");
    assert_string_equal(q->names[0], "low");
    assert_string_equal(q->names[(int)q->default_value], "medium");
    rbf_bvh_quality bq;
    rbf_projection pr;
    assert_int_equal(rbf_bvh_quality_from_name("high", &bq), RBF_OK);
    assert_int_equal(bq, RBF_BVH_HIGH);
    assert_int_equal(rbf_projection_from_name("orthographic", &pr), RBF_OK);
    assert_int_equal(pr, RBF_ORTHOGRAPHIC);
    assert_string_equal(rbf_projection_name(RBF_PERSPECTIVE), "perspective");
    assert_int_equal(rbf_bvh_quality_from_name("best", &bq), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "low, medium or high"));
}

static void set_by_name(void **state)
{
    (void)state;
    rbf_render_params p = rbf_render_params_default(), before;
    assert_int_equal(rbf_params_set(&p, "sigma", "3.5"), RBF_OK);
    assert_true(p.sigma == 3.5f);
    assert_int_equal(rbf_params_set(&p, "exp_mode", "fast"), RBF_OK);
    assert_int_equal(p.exp_mode, RBF_EXP_FAST);
    assert_int_equal(rbf_params_set(&p, "lighting", "on"), RBF_OK);
    assert_int_equal(p.lighting, 1);
    assert_int_equal(rbf_params_set(&p, "light_dir", "1,-2,0.5"), RBF_OK);
    assert_true(p.light_dir[0] == 1.0f && p.light_dir[1] == -2.0f && p.light_dir[2] == 0.5f);
    assert_int_equal(rbf_params_set(&p, "visible_fields", "0,2"), RBF_OK);
    assert_true(p.visible_fields == 5u);
    before = p;
    struct { const char *key, *value; rbf_status code; } bad[] = {
        {"sigma", "0", RBF_ERR_BAD_SIGMA},        {"sigma", "1000.5", RBF_ERR_BAD_SIGMA},
        {"sigma", "abc", RBF_ERR_BAD_PARAMETER},  {"dt", "-1", RBF_ERR_BAD_DT},
        {"kappa", "inf", RBF_ERR_BAD_KAPPA},      {"width", "0", RBF_ERR_BAD_IMAGE_SIZE},
        {"width", "10.5", RBF_ERR_BAD_IMAGE_SIZE}, {"exp_mode", "slow", RBF_ERR_BAD_PARAMETER},
        {"light_dir", "1,2", RBF_ERR_BAD_PARAMETER}, {"visible_fields", "64", RBF_ERR_BAD_PARAMETER},
        {"alpha_ext", "0", RBF_ERR_BAD_PARAMETER}, {"leaf_size", "8", RBF_ERR_BAD_PARAMETER},
        {"nonsense", "1", RBF_ERR_BAD_PARAMETER},  {"target_error", "2", RBF_ERR_BAD_PARAMETER},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        print_message("%s = %s\n", bad[i].key, bad[i].value);
        assert_int_equal(rbf_params_set(&p, bad[i].key, bad[i].value), bad[i].code);
        assert_non_null(strstr(rbf_last_error(), bad[i].key));
        assert_memory_equal(&p, &before, sizeof p); /* unchanged */
    }
}

/* The documented bound itself is accepted, the float below it is not (the
 * bound is compared in float: 1e-6 as a user types it is the float 1e-6f). */
static void float_bounds_compare_in_float(void **state)
{
    (void)state;
    const rbf_param_info *te = rbf_param_find("target_error");
    assert_int_equal(rbf_param_check_value(te, 1e-6f, NULL), RBF_OK);
    assert_int_equal(rbf_param_check_value(te, nextafterf(1e-6f, 0.0f), NULL), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "target_error"));
    assert_int_equal(rbf_param_check_value(te, 0.0, "--target-error"), RBF_OK); /* off */
    assert_int_equal(rbf_param_check_value(te, 1.0, NULL), RBF_OK);
    assert_int_equal(rbf_param_check_value(te, nextafterf(1.0f, 2.0f), "--target-error"),
                     RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "--target-error"));
    rbf_render_params p = rbf_render_params_default();
    assert_int_equal(rbf_params_set(&p, "target_error", "1e-6"), RBF_OK);
}

/* Walk the table: for every render row, a value just outside its range set in
 * the struct is refused by rbf_render with the row's key in the message, and
 * the bound itself (or a value inside) is not refused because of this row. */
static void render_refuses_every_rows_out_of_range_value(void **state)
{
    (void)state;
    rbf_scene *s = tu_one_particle();
    rbf_camera cam = rbf_camera_default();
    cam.eye[2] = 10.0;
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.0f, 1.0f);
    rbf_framebuffer *fb;
    assert_int_equal(rbf_framebuffer_create(8, 8, &fb), RBF_OK);
    int checked = 0;
    for (int i = 0; i < rbf_param_count(); ++i) {
        const rbf_param_info *info = rbf_param_at(i);
        if (info->modes & RBF_PARAM_SCENE || info->type == RBF_PARAM_MASK ||
            info->type == RBF_PARAM_FLOAT3 || !strcmp(info->key, "width") ||
            !strcmp(info->key, "height"))
            continue; /* image size: the framebuffer must match; masks: any bits */
        double outside[2] = {info->min - (info->type == RBF_PARAM_FLOAT ? 0.5 * fabs(info->min) + 1e-3 : 1),
                             info->max + (info->type == RBF_PARAM_FLOAT ? 0.5 * fabs(info->max) + 1e-3 : 1)};
        if (info->min_exclusive)
            outside[0] = info->min;
        if (info->zero_is_off && outside[0] <= 0.0 && info->min > 0.0)
            outside[0] = info->min / 2; /* 0 itself is "off" */
        for (int b = 0; b < 2; ++b) {
            if (isinf(outside[b]) || (info->zero_is_off && outside[b] == 0.0))
                continue;
            char text[64];
            rbf_render_params p = rbf_render_params_default();
            p.width = p.height = 8;
            p.dt = 0.25f;
            p.lighting = 1; /* so the shading rows are read */
            snprintf(text, sizeof text, "%.9g", outside[b]);
            assert_int_not_equal(rbf_params_set(&p, info->key, text), RBF_OK);
            /* write it past rbf_params_set, as a C caller can */
            if (info->type == RBF_PARAM_FLOAT) {
                float v = (float)outside[b];
                if (!strcmp(info->key, "dt")) p.dt = v;
                else if (!strcmp(info->key, "sigma")) p.sigma = v;
                else if (!strcmp(info->key, "kappa")) p.kappa = v;
                else if (!strcmp(info->key, "opacity_scale")) p.opacity_scale = v;
                else if (!strcmp(info->key, "alpha_ext")) p.alpha_ext = v;
                else if (!strcmp(info->key, "ambient")) p.ambient = v;
                else if (!strcmp(info->key, "diffuse")) p.diffuse = v;
                else if (!strcmp(info->key, "specular")) p.specular = v;
                else if (!strcmp(info->key, "sphere_scale")) p.sphere_scale = v;
                else if (!strcmp(info->key, "target_error")) p.target_error = v;
                else if (!strcmp(info->key, "adaptive_steps")) p.adaptive_steps = v;
                else if (!strcmp(info->key, "amplitude_tolerance")) p.amplitude_tolerance = v;
                else fail_msg("float row %s not handled by the test", info->key);
            } else {
                int v = (int)outside[b];
                if (!strcmp(info->key, "buffer_len")) p.buffer_len = v;
                else if (!strcmp(info->key, "threads")) p.threads = v;
                else if (!strcmp(info->key, "tile_size")) p.tile_size = v;
                else if (!strcmp(info->key, "shininess")) p.shininess = v;
                else if (!strcmp(info->key, "count_work")) p.count_work = v;
                else if (!strcmp(info->key, "lighting")) p.lighting = v;
                else if (!strcmp(info->key, "isa")) p.isa = (rbf_isa)v;
                else if (!strcmp(info->key, "exp_mode")) p.exp_mode = (rbf_exp_mode)v;
                else if (!strcmp(info->key, "kernel")) p.kernel = (rbf_kernel)v;
                else fail_msg("row %s not handled by the test", info->key);
            }
            print_message("%s = %s\n", info->key, text);
            assert_int_not_equal(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_OK);
            assert_non_null(strstr(rbf_last_error(), info->key));
            ++checked;
        }
    }
    assert_true(checked >= 30);
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
}

static void bvh_options_use_the_table(void **state)
{
    (void)state;
    rbf_scene *s;
    const rbf_param_info *leaf = rbf_param_find("leaf_size");
    assert_int_equal(rbf_scene_create(&s), RBF_OK);
    assert_int_equal(rbf_scene_set_bvh_options(s, RBF_BVH_MEDIUM, (int)leaf->max), RBF_OK);
    assert_int_equal(rbf_scene_set_bvh_options(s, RBF_BVH_MEDIUM, (int)leaf->max + 1),
                     RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "max_leaf_size"));
    assert_int_equal(rbf_scene_set_bvh_options(s, RBF_BVH_MEDIUM, (int)leaf->min - 1),
                     RBF_ERR_BAD_PARAMETER);
    rbf_scene_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(table_matches_the_header),
        cmocka_unit_test(defaults_are_the_tables),
        cmocka_unit_test(enum_rows_use_the_enum_names),
        cmocka_unit_test(set_by_name),
        cmocka_unit_test(float_bounds_compare_in_float),
        cmocka_unit_test(render_refuses_every_rows_out_of_range_value),
        cmocka_unit_test(bvh_options_use_the_table),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
