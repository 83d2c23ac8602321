/* Colour maps: built-ins (tables and ramps, aliases) and ParaView JSON (RGBPoints,
 * Points, names, rescaling). */
#include "io_test.h"

static void builtins(void **state)
{
    rbf_colormap m;
    rbf_io_error e;
    int i, n;
    (void)state;
    assert_int_equal(rbf_colormap_builtin("viridis", -1, 3, 0, 2, &m, &e), RBF_OK);
    n = m.num_points;
    assert_true(n >= 2 && n <= 64);
    assert_float_equal(m.points[0].x, -1.0f, 0);
    assert_float_equal(m.points[n - 1].x, 3.0f, 0);
    /* matplotlib's viridis(0) = (0.267004, 0.004874, 0.329415) in sRGB, decoded:
     * ((c + 0.055) / 1.055)^2.4, or c / 12.92 below 0.04045 */
    assert_float_near(m.points[0].rgba[0], pow((0.267004 + 0.055) / 1.055, 2.4), 1e-6);
    assert_float_near(m.points[0].rgba[1], 0.004874 / 12.92, 1e-7);
    assert_float_near(m.points[n - 1].rgba[1], pow((0.906157 + 0.055) / 1.055, 2.4), 1e-6);
    assert_float_equal(m.points[n - 1].rgba[3], 2.0f, 0);
    for (i = 1; i < n; i++) { /* opacity linear in x from a0 to a1 */
        assert_true(m.points[i].x > m.points[i - 1].x);
        assert_float_near(m.points[i].rgba[3], (m.points[i].x + 1.0) / 2.0, 1e-5);
    }
    assert_int_equal(rbf_colormap_tfn(&m).num_points, n);
    rbf_colormap_free(&m);
    assert_int_equal(rbf_colormap_builtin("GREY", 0, 1, 1, 1, &m, &e), RBF_OK);
    for (i = 0; i < m.num_points; i++) /* sRGB grey c at x = c, decoded */
        assert_float_near(m.points[i].rgba[2],
                          m.points[i].x <= 0.04045 ? m.points[i].x / 12.92
                                                  : pow((m.points[i].x + 0.055) / 1.055, 2.4),
                          2e-6);
    assert_float_equal(m.points[m.num_points - 1].rgba[2], 1.0f, 0);
    rbf_colormap_free(&m);
    assert_int_equal(rbf_colormap_builtin("heat", 0, 1, 0, 1, &m, &e), RBF_OK);
    rbf_colormap_free(&m);
    assert_int_equal(rbf_colormap_builtin("inferno", 0, 1, 0, 1, &m, &e), RBF_OK);
    rbf_colormap_free(&m);
    assert_int_equal(rbf_colormap_builtin("jet", 0, 1, 0, 1, &m, &e), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, "'jet'"));
    assert_int_equal(rbf_colormap_builtin("grey", 1, 1, 0, 1, &m, &e), RBF_ERR_BAD_PARAMETER);
    assert_int_equal(rbf_colormap_builtin(NULL, 0, 1, 0, 1, &m, &e), RBF_ERR_NULL_ARGUMENT);
}

static const char *pv =
    "[\n"
    " {\"Name\": \"first\", \"RGBPoints\": [0, 0, 0, 0, 1, 1, 1, 1]},\n"
    " {\"ColorSpace\": \"RGB\", \"Name\": \"two\",\n"
    "  \"RGBPoints\": [-1, 1, 0, 0,  1, 0, 0, 1],\n"
    "  \"Points\": [-1, 0, 0.5, 0,  0, 0.8, 0.5, 0,  1, 0.2, 0.5, 0]}\n"
    "]\n";

static void paraview(void **state)
{
    rbf_colormap m;
    rbf_io_error e;
    (void)state;
    memset(&e, 0, sizeof e);
    assert_int_equal(rbf_colormap_parse_paraview(pv, strlen(pv), "two", 0, 0, 0, 1, &m, &e),
                     RBF_OK);
    assert_string_equal(m.name, "two");
    assert_int_equal(m.num_points, 3); /* union of x: -1, 0, 1 */
    assert_float_equal(m.points[1].x, 0.0f, 0);
    /* sRGB 0.5 halfway between red and blue, decoded to linear */
    assert_float_near(m.points[1].rgba[0], pow((0.5 + 0.055) / 1.055, 2.4), 1e-6);
    assert_float_near(m.points[1].rgba[2], pow((0.5 + 0.055) / 1.055, 2.4), 1e-6);
    assert_float_equal(m.points[1].rgba[3], 0.8f, 0);
    assert_float_equal(m.points[2].rgba[3], 0.2f, 0);
    rbf_colormap_free(&m);
    /* first map, no Points: opacity ramp a0..a1, x rescaled onto [10, 20] */
    assert_int_equal(rbf_colormap_parse_paraview(pv, strlen(pv), NULL, 10, 20, 0, 0.5f, &m, &e),
                     RBF_OK);
    assert_string_equal(m.name, "first");
    assert_float_equal(m.points[0].x, 10.0f, 0);
    assert_float_equal(m.points[1].x, 20.0f, 0);
    assert_float_equal(m.points[1].rgba[3], 0.5f, 0);
    rbf_colormap_free(&m);
    {
        const char *path = write_tmp("cm.json", pv, strlen(pv));
        assert_int_equal(rbf_colormap_read_paraview(path, "two", 0, 0, 0, 1, &m, &e), RBF_OK);
        rbf_colormap_free(&m);
        remove(path);
        assert_int_equal(rbf_colormap_read_paraview(path, "two", 0, 0, 0, 1, &m, &e),
                         RBF_IO_ERR_OPEN);
    }
}

static void paraview_errors(void **state)
{
    rbf_colormap m;
    rbf_io_error e;
    const char *bad_json = "[\n{\"Name\": \"x\",\n \"RGBPoints\": [0, 0, 0 0]}]";
    const char *dec = "{\"RGBPoints\": [1, 0, 0, 0, 0, 1, 1, 1]}";
    const char *step = "{\"RGBPoints\": [0, 0, 0, 0, 1, 1, 0, 0, 1, 0, 0, 1, 2, 1, 1, 1]}";
    (void)state;
    memset(&e, 0, sizeof e);
    assert_int_equal(rbf_colormap_parse_paraview(bad_json, strlen(bad_json), NULL, 0, 0, 0, 1, &m,
                                                 &e), RBF_IO_ERR_PARSE);
    assert_int_equal(e.line, 3);
    assert_int_equal(rbf_colormap_parse_paraview(pv, strlen(pv), "nope", 0, 0, 0, 1, &m, &e),
                     RBF_IO_ERR_MISSING);
    assert_non_null(strstr(e.message, "'nope'"));
    assert_int_equal(rbf_colormap_parse_paraview(dec, strlen(dec), NULL, 0, 0, 0, 1, &m, &e),
                     RBF_ERR_BAD_TRANSFER_FUNCTION);
    assert_int_equal(rbf_colormap_parse_paraview("{\"RGBPoints\": [0, 0, 0]}", 24, NULL, 0, 0, 0,
                                                 1, &m, &e), RBF_ERR_BAD_TRANSFER_FUNCTION);
    assert_int_equal(rbf_colormap_parse_paraview("{\"Points\": []}", 14, NULL, 0, 0, 0, 1, &m, &e),
                     RBF_IO_ERR_MISSING);
    /* a step (two points at x = 1) is kept with strictly increasing x */
    assert_int_equal(rbf_colormap_parse_paraview(step, strlen(step), NULL, 0, 0, 0, 1, &m, &e),
                     RBF_OK);
    assert_int_equal(m.num_points, 4);
    assert_true(m.points[2].x > m.points[1].x);
    rbf_colormap_free(&m);
}

/* sRGB c decoded (the closed form). */
static double lin(double c)
{
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

/* The ramps: cool is transparent black, then cyan at the middle sample, magenta
 * at the end (its sRGB colours, decoded); rainbow's last colour at the end;
 * diverging's grey at the middle, opacity a0..a1; the aliases give their maps;
 * the names list every canonical name, and an unknown name's message lists it. */
static void ramps(void **state)
{
    rbf_colormap m, a;
    rbf_io_error e;
    int i;
    (void)state;
    assert_int_equal(rbf_colormap_builtin("cool", 2, 4, 0, 8, &m, &e), RBF_OK);
    assert_int_equal(m.num_points, 33);
    assert_float_equal(m.points[0].x, 2.0f, 0);
    assert_float_equal(m.points[32].x, 4.0f, 0);
    for (i = 0; i < 3; i++)
        assert_float_equal(m.points[0].rgba[i], 0.0f, 0);
    assert_float_near(m.points[16].rgba[0], 0.0, 1e-7);
    assert_float_near(m.points[16].rgba[1], 1.0, 1e-6);
    assert_float_near(m.points[16].rgba[2], 1.0, 1e-6);
    assert_float_near(m.points[32].rgba[0], 1.0, 1e-6);
    assert_float_near(m.points[32].rgba[1], 0.0, 1e-7);
    assert_float_near(m.points[8].rgba[1], lin(0.5), 1e-6); /* sRGB 0.5 between black and cyan */
    for (i = 0; i < 33; i++)
        assert_float_near(m.points[i].rgba[3], 8.0 * i / 32.0, 1e-5);
    rbf_colormap_free(&m);
    assert_int_equal(rbf_colormap_builtin("rainbow", 0, 1, 0, 1, &m, &e), RBF_OK);
    assert_float_near(m.points[32].rgba[0], 1.0, 1e-6); /* its last colour: red (1, 0.15, 0.05) */
    assert_float_near(m.points[32].rgba[1], lin(0.15), 1e-6);
    assert_float_near(m.points[32].rgba[2], lin(0.05), 1e-6);
    rbf_colormap_free(&m);
    assert_int_equal(rbf_colormap_builtin("diverging", -1, 1, 0, 1, &m, &e), RBF_OK);
    for (i = 0; i < 3; i++)
        assert_float_near(m.points[16].rgba[i], lin(0.866), 1e-6);
    assert_int_equal(rbf_colormap_builtin("coolwarm", -1, 1, 0, 1, &a, &e), RBF_OK);
    assert_int_equal(a.num_points, m.num_points);
    assert_memory_equal(a.points, m.points, (size_t)m.num_points * sizeof *m.points);
    rbf_colormap_free(&a);
    rbf_colormap_free(&m);
    assert_int_equal(rbf_colormap_builtin("heat", 0, 1, 0, 1, &m, &e), RBF_OK);
    assert_int_equal(rbf_colormap_builtin("hot", 0, 1, 0, 1, &a, &e), RBF_OK);
    assert_memory_equal(a.points, m.points, (size_t)m.num_points * sizeof *m.points);
    rbf_colormap_free(&a);
    rbf_colormap_free(&m);
    assert_string_equal(rbf_colormap_names(), "viridis, inferno, heat, grey, cool, rainbow, diverging");
    assert_int_equal(rbf_colormap_builtin("jet", 0, 1, 0, 1, &m, &e), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, rbf_colormap_names()));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(builtins), cmocka_unit_test(ramps), cmocka_unit_test(paraview),
        cmocka_unit_test(paraview_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
