/* rbfrender's option checks (tools/common/option_checks.h), the "category" and "cpk"
 * colour-map entries, and the projection legend (tools/rbfrender/projection_image.h):
 * each against what it must mean, not against its own output. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "option_checks.h"
#include "projection_image.h"
#include "tfn_colormap.h"

static rbft_status check(const rbft_desc *cli, const rbft_desc *final, const char *const *names,
                         const char *const *args, int n, rbft_error *e)
{
    const rbft_cli_analysis an = {names, args, n};
    return rbft_check_render_options(cli, final, &an, e);
}

static void has(const rbft_error *e, const char *text)
{
    if (!strstr(e->message, text))
        fail_msg("message '%s' lacks '%s'", e->message, text);
}

/* Values the renderer would refuse are refused here, in option terms. */
static void bad_render_values(void **state)
{
    rbft_desc cli, fin;
    rbft_error e;
    (void)state;
    rbft_desc_init(&cli);
    rbft_desc_init(&fin);
    cli.set = RBFT_SET_OF(RBFT_SET_DT);
    cli.params.dt = 0.0f;
    assert_int_equal(check(&cli, &fin, NULL, NULL, 0, &e), RBFT_ERR_ARGUMENT);
    has(&e, "--dt 0: ");
    cli.params.dt = 0.1f;
    assert_int_equal(check(&cli, &fin, NULL, NULL, 0, &e), RBFT_OK);
    cli.set = RBFT_SET_OF(RBFT_SET_SIGMA);
    cli.params.sigma = -1.0f;
    assert_int_equal(check(&cli, &fin, NULL, NULL, 0, &e), RBFT_ERR_ARGUMENT);
    has(&e, "--sigma -1: ");
    cli.params.sigma = 2000.0f;
    assert_int_equal(check(&cli, &fin, NULL, NULL, 0, &e), RBFT_ERR_ARGUMENT);
    cli.set = RBFT_SET_OF(RBFT_SET_ALPHA_EXT);
    cli.params.alpha_ext = 1.5f;
    assert_int_equal(check(&cli, &fin, NULL, NULL, 0, &e), RBFT_ERR_ARGUMENT);
    has(&e, "--alpha-ext 1.5");
    cli.set = RBFT_SET_OF(RBFT_SET_TILE);
    cli.params.tile_size = 5000;
    assert_int_equal(check(&cli, &fin, NULL, NULL, 0, &e), RBFT_ERR_ARGUMENT);
    has(&e, "--tile 5000");
    /* adaptive widths are powers of 3: a factor in (1, 3) changes nothing */
    cli.set = RBFT_SET_OF(RBFT_SET_ADAPTIVE_STEPS);
    cli.params.adaptive_steps = 2.0f;
    assert_int_equal(check(&cli, &fin, NULL, NULL, 0, &e), RBFT_ERR_ARGUMENT);
    has(&e, "--adaptive-steps 2 has no effect");
    cli.params.adaptive_steps = 3.0f;
    assert_int_equal(check(&cli, &fin, NULL, NULL, 0, &e), RBFT_OK);
    cli.params.adaptive_steps = 1.0f; /* every step, as documented */
    assert_int_equal(check(&cli, &fin, NULL, NULL, 0, &e), RBFT_OK);
    /* a value not given on the command line is not checked here */
    cli.set = rbft_set_none();
    assert_int_equal(check(&cli, &fin, NULL, NULL, 0, &e), RBFT_OK);
}

/* Balls must lie inside the support: --spheres S <= sigma (the final sigma). */
static void spheres_within_sigma(void **state)
{
    static const char *const names[] = {"spheres"}, *const five[] = {"5"}, *const one5[] = {"1.5"},
                             *const bad[] = {"-1"};
    rbft_desc cli, fin;
    rbft_error e;
    (void)state;
    rbft_desc_init(&cli);
    rbft_desc_init(&fin);
    assert_int_equal(check(&cli, &fin, names, five, 1, &e), RBFT_ERR_ARGUMENT);
    has(&e, "--spheres 5");
    has(&e, "--sigma (2)");
    assert_int_equal(check(&cli, &fin, names, one5, 1, &e), RBFT_OK);
    assert_int_equal(check(&cli, &fin, names, bad, 1, &e), RBFT_ERR_ARGUMENT);
    has(&e, "--spheres");
    fin.params.sigma = 6.0f; /* --sigma 6 makes room for 5 */
    assert_int_equal(check(&cli, &fin, names, five, 1, &e), RBFT_OK);
    fin.params.sigma = 2.0f;
    fin.params.target_error = 1e-3f; /* sigma is chosen per frame: not checked */
    assert_int_equal(check(&cli, &fin, names, five, 1, &e), RBFT_OK);
}

/* Options without effect in the chosen mode are errors naming them. */
static void ignored_options(void **state)
{
    static const char *const light[] = {"light"}, *const none[] = {NULL};
    static const char *const cmap[] = {"color-map"}, *const inferno[] = {"inferno"};
    static const char *const by_map[] = {"color-by", "color-map"}, *const x_inf[] = {"x", "inferno"};
    rbft_desc cli, fin;
    rbft_error e;
    (void)state;
    rbft_desc_init(&cli);
    rbft_desc_init(&fin);
    fin.projection_mode = 1;
    cli.set = RBFT_SET_OF(RBFT_SET_COLORMAP);
    assert_int_equal(check(&cli, &fin, NULL, NULL, 0, &e), RBFT_ERR_ARGUMENT);
    has(&e, "--colormap has no effect with --mode projection");
    cli.set = RBFT_SET_OF(RBFT_SET_ADAPTIVE_STEPS); /* projection has no steps */
    assert_int_equal(check(&cli, &fin, NULL, NULL, 0, &e), RBFT_ERR_ARGUMENT);
    has(&e, "--adaptive-steps has no effect with --mode projection");
    cli.set = RBFT_SET_OF(RBFT_SET_AMPLITUDE_TOLERANCE); /* item beyond the first 64 */
    assert_int_equal(check(&cli, &fin, NULL, NULL, 0, &e), RBFT_ERR_ARGUMENT);
    has(&e, "--amplitude-tolerance has no effect with --mode projection");
    cli.set = rbft_set_none();
    assert_int_equal(check(&cli, &fin, light, none, 1, &e), RBFT_ERR_ARGUMENT);
    has(&e, "--light has no effect with --mode projection");
    assert_int_equal(check(&cli, &fin, NULL, NULL, 0, &e), RBFT_OK);
    fin.projection_mode = 0;
    assert_int_equal(check(&cli, &fin, light, none, 1, &e), RBFT_OK);
    /* --color-map colours --color-by's quantity: alone it does nothing */
    assert_int_equal(check(&cli, &fin, cmap, inferno, 1, &e), RBFT_ERR_ARGUMENT);
    has(&e, "--color-map");
    has(&e, "--colormap");
    assert_int_equal(check(&cli, &fin, by_map, x_inf, 2, &e), RBFT_OK);
    /* ... or with the scene file's colour-by */
    rbft_set_add(&fin.set, RBFT_SET_COLOR_BY);
    strcpy(fin.color_by, "z");
    assert_int_equal(check(&cli, &fin, cmap, inferno, 1, &e), RBFT_OK);
}

/* --fields ids the particles lack: refused naming the fields present. */
static void field_ids(void **state)
{
    static const char *const names[] = {"fields"}, *const nine[] = {"9"}, *const zero[] = {"0"};
    rbft_cli_analysis an = {names, nine, 1};
    rbft_particles p;
    rbft_error e;
    (void)state;
    memset(&p, 0, sizeof p);
    p.num_fields = 1;
    strcpy(p.field_names[0], "all");
    assert_int_equal(rbft_check_field_ids(&an, &p, &e), RBFT_ERR_ARGUMENT);
    has(&e, "--fields 9: the particles have 1 field (0 all)");
    an.arg = zero;
    assert_int_equal(rbft_check_field_ids(&an, &p, &e), RBFT_OK);
    p.num_fields = 3;
    strcpy(p.field_names[1], "type 2");
    an.arg = nine;
    assert_int_equal(rbft_check_field_ids(&an, &p, &e), RBFT_ERR_ARGUMENT);
    has(&e, "3 fields (0 all, 1 type 2, 2)");
}

static float dist(const float *a, const float *b)
{
    return fabsf(a[0] - b[0]) + fabsf(a[1] - b[1]) + fabsf(a[2] - b[2]);
}

/* "category": every field a distinct solid colour (types would otherwise all
 * be the same viridis); "cpk" needs element fields. */
static void category_and_cpk(void **state)
{
    rbft_particles p;
    rbft_tfns t;
    rbft_error e;
    int f, g;
    (void)state;
    memset(&p, 0, sizeof p);
    p.num_fields = 12;
    for (f = 0; f < 12; ++f)
        snprintf(p.field_names[f], sizeof p.field_names[f], "type %d", f + 1);
    assert_int_equal(rbft_classify("category", &p, 0.0f, 1.0f, 2.0f, 0, &t, &e), RBFT_OK);
    for (f = 0; f < 10; ++f) {
        const float *top = t.points[f][t.num_points[f] - 1].rgba, *bottom = t.points[f][0].rgba;
        assert_true(dist(top, bottom) < 1e-6f); /* solid */
        assert_true(fabsf(top[3] - 2.0f) < 1e-6f);
        for (g = 0; g < f; ++g)
            assert_true(dist(top, t.points[g][t.num_points[g] - 1].rgba) > 0.1f);
    }
    /* the same with a log range: still distinct per field */
    assert_int_equal(rbft_classify("category", &p, 0.1f, 10.0f, 2.0f, 1, &t, &e), RBFT_OK);
    assert_true(dist(t.points[0][t.num_points[0] - 1].rgba, t.points[1][t.num_points[1] - 1].rgba) >
                0.1f);
    assert_int_equal(rbft_classify("cpk", &p, 0.0f, 1.0f, 2.0f, 0, &t, &e), RBFT_ERR_ARGUMENT);
    has(&e, "'type 1', not an element");
    has(&e, "--field-mode element");
    p.num_fields = 1;
    strcpy(p.field_names[0], "all");
    assert_int_equal(rbft_classify("cpk", &p, 0.0f, 1.0f, 2.0f, 0, &t, &e), RBFT_ERR_ARGUMENT);
    p.num_fields = 2;
    strcpy(p.field_names[0], "X"); /* unknown elements keep their colour */
    strcpy(p.field_names[1], "O");
    assert_int_equal(rbft_classify("cpk", &p, 0.0f, 1.0f, 2.0f, 0, &t, &e), RBFT_OK);
}

/* The projection legend's map gives, at each pixel's column density, the colour
 * rbft_projection_image gave that pixel (log and linear scales). */
static void projection_legend_matches_image(void **state)
{
    rbft_particles p;
    rbft_error e;
    rbf_scene *scene = NULL;
    rbf_framebuffer *fb = NULL;
    rbf_render_params params = rbf_render_params_default();
    rbf_camera cam = {RBF_ORTHOGRAPHIC, {0.5, 0.5, 5}, {0.5, 0.5, 0.5}, {0, 1, 0}, 45.0, 1.2};
    rbf_render_stats stats;
    const int w = 40, h = 40;
    float *v = malloc((size_t)w * h * sizeof *v);
    (void)state;
    assert_non_null(v);
    params.width = w;
    params.height = h;
    params.threads = 1;
    assert_int_equal(rbft_scene_generate(RBFT_SCENE_CLUSTERED, 2000, 3, &p, &e), RBFT_OK);
    assert_int_equal(rbf_scene_create(&scene), RBF_OK);
    assert_int_equal(rbft_particles_apply(&p, scene), RBF_OK);
    assert_int_equal(rbf_scene_commit(scene), RBF_OK);
    assert_int_equal(p.num_fields, 1);
    assert_int_equal(rbf_framebuffer_create(w, h, &fb), RBF_OK);
    assert_int_equal(rbf_render_projection(scene, &cam, &params, v, &stats), RBF_OK);
    for (int log_scale = 0; log_scale < 2; ++log_scale) {
        double lo, hi;
        rbft_tfns t;
        int checked = 0;
        assert_int_equal(rbft_projection_image(scene, &cam, &params, 1, log_scale, fb, &stats,
                                               &lo, &hi),
                         RBF_OK);
        rbft_projection_legend(lo, hi, log_scale, &t);
        assert_int_equal(t.count, 1);
        const float *px = rbf_framebuffer_pixels(fb);
        for (int i = 0; i < w * h; ++i) {
            float rgba[4];
            if (!(v[i] > 0.0f))
                continue;
            rbft_tfn_eval(t.points[0], t.num_points[0], v[i], rgba);
            if (dist(rgba, px + 4 * i) > 0.02f)
                fail_msg("log %d pixel %d: value %g, image (%g %g %g), legend (%g %g %g)",
                         log_scale, i, (double)v[i], (double)px[4 * i], (double)px[4 * i + 1],
                         (double)px[4 * i + 2], (double)rgba[0], (double)rgba[1],
                         (double)rgba[2]);
            ++checked;
        }
        assert_true(checked > w * h / 4);
    }
    free(v);
    rbf_framebuffer_release(fb);
    rbf_scene_release(scene);
    rbft_particles_free(&p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bad_render_values),
        cmocka_unit_test(spheres_within_sigma),
        cmocka_unit_test(ignored_options),
        cmocka_unit_test(field_ids),
        cmocka_unit_test(category_and_cpk),
        cmocka_unit_test(projection_legend_matches_image),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
