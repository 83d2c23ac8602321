/* ParaView colour maps at scale and with repeated x (lib/io/colormaps.c), and
 * the tools' path helpers (tools/common/paths.h): relative paths that resolve back
 * to the same file, output checks. */
#define _XOPEN_SOURCE 700
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "paths.h"
#include "rbfvol_io.h"
#include "test_util.h"

/* {"RGBPoints": [...]} with n points x = i, colour r = i / (n - 1). */
static char *big_map(int n)
{
    size_t cap = (size_t)n * 48 + 64, len = 0;
    char *s = (char *)malloc(cap);
    int i;
    assert_non_null(s);
    len += (size_t)snprintf(s + len, cap - len, "{\"Name\": \"big\", \"RGBPoints\": [");
    for (i = 0; i < n; ++i)
        len += (size_t)snprintf(s + len, cap - len, "%s%d, %.6f, 0.5, 0.25", i ? ", " : "", i,
                                (double)i / (n - 1));
    snprintf(s + len, cap - len, "]}");
    return s;
}

/* 200 000 points parse (the parser was quadratic: 30 s), keep their order and
 * interpolate exactly at the points. */
static void test_paraview_200k_points(void **state)
{
    const int n = 200000;
    char *json = big_map(n);
    rbf_colormap m;
    rbf_io_error e;
    int i;
    (void)state;
    memset(&e, 0, sizeof e);
    assert_int_equal(rbf_colormap_parse_paraview(json, strlen(json), NULL, 0.0f, 0.0f, 0.0f,
                                                 1.0f, &m, &e),
                     RBF_OK);
    assert_int_equal(m.num_points, n);
    for (i = 0; i < n; i += 997) {
        assert_true(m.points[i].x == (float)i);
        /* the file's sRGB values, decoded to linear light (the closed form) */
        const double c = (double)i / (n - 1);
        assert_float_equal(m.points[i].rgba[0],
                           c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4), 3e-6);
        assert_float_equal(m.points[i].rgba[1], pow((0.5 + 0.055) / 1.055, 2.4), 1e-6);
    }
    for (i = 1; i < n; ++i)
        assert_true(m.points[i].x > m.points[i - 1].x);
    rbf_colormap_free(&m);
    free(json);
}

/* Three points at one x are a step, not "x values decrease"; each is nudged
 * one ulp above the one before, and colours stay with their points. */
static void test_paraview_three_equal_x(void **state)
{
    const char *json = "{\"RGBPoints\": [0, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  1, 1, 1, 1]}";
    rbf_colormap m;
    rbf_io_error e;
    (void)state;
    memset(&e, 0, sizeof e);
    assert_int_equal(rbf_colormap_parse_paraview(json, strlen(json), NULL, 0.0f, 0.0f, 0.0f,
                                                 1.0f, &m, &e),
                     RBF_OK);
    assert_int_equal(m.num_points, 4);
    assert_true(m.points[0].x == 0.0f);
    assert_true(m.points[1].x > 0.0f && m.points[2].x > m.points[1].x);
    assert_true(m.points[2].x < 1e-40f);
    assert_float_equal(m.points[1].rgba[0], 1.0, 0.0);
    assert_float_equal(m.points[2].rgba[1], 1.0, 0.0);
    rbf_colormap_free(&m);
}

/* A real decrease is still refused, and the message says where and what. */
static void test_paraview_decrease_message(void **state)
{
    const char *json = "{\"RGBPoints\": [0, 0, 0, 0,  2, 1, 0, 0,  1, 0, 1, 0]}";
    rbf_colormap m;
    rbf_io_error e;
    (void)state;
    memset(&e, 0, sizeof e);
    assert_int_not_equal(rbf_colormap_parse_paraview(json, strlen(json), NULL, 0.0f, 0.0f,
                                                     0.0f, 1.0f, &m, &e),
                         RBF_OK);
    assert_non_null(strstr(e.message, "x values decrease at entry 8 (1 after 2)"));
}

static char g_dir[512];

static void touch(const char *path)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fclose(f);
}

/* relative(target, base) joined to base names the same file, from sibling,
 * parent and child directories, and "." for a file beside itself. */
static void test_relative_resolves_back(void **state)
{
    char a[600], b[600], c[600], file[700], rel[700], back[1400], r1[4096], r2[4096];
    (void)state;
    join_path(a, sizeof a, g_dir, "a");
    join_path(b, sizeof b, g_dir, "a/b");
    join_path(c, sizeof c, g_dir, "c");
    assert_int_equal(mkdir(a, 0700), 0);
    assert_int_equal(mkdir(b, 0700), 0);
    assert_int_equal(mkdir(c, 0700), 0);
    join_path(file, sizeof file, a, "data.xyz");
    touch(file);
    assert_true(rbft_path_relative(file, c, rel, sizeof rel));
    assert_string_equal(rel, "../a/data.xyz");
    assert_true(rbft_path_relative(file, b, rel, sizeof rel));
    assert_string_equal(rel, "../data.xyz");
    assert_true(rbft_path_relative(file, a, rel, sizeof rel));
    assert_string_equal(rel, "data.xyz");
    assert_true(rbft_path_relative(file, g_dir, rel, sizeof rel));
    assert_string_equal(rel, "a/data.xyz");
    assert_true(rbft_path_resolve(rel, g_dir, back, sizeof back));
    assert_non_null(realpath(back, r1));
    assert_non_null(realpath(file, r2));
    assert_string_equal(r1, r2);
    /* a target that does not exist yet (an output) */
    join_path(file, sizeof file, c, "out.png");
    assert_true(rbft_path_relative(file, b, rel, sizeof rel));
    assert_string_equal(rel, "../../c/out.png");
    /* absolute paths resolve to themselves */
    assert_true(rbft_path_resolve("/x/y", "somewhere", back, sizeof back));
    assert_string_equal(back, "/x/y");
}

static void test_output_checks(void **state)
{
    char path[700];
    rbft_error e;
    (void)state;
    join_path(path, sizeof path, g_dir, "img.PNG");
    assert_int_equal(rbft_check_image_output(path, "-o", &e), RBFT_OK);
    assert_int_equal(rbft_image_kind_of("x.Exr"), RBFT_IMAGE_EXR);
    assert_int_equal(rbft_check_image_output("x.jpg", "-o", &e), RBFT_ERR_ARGUMENT);
    assert_non_null(strstr(e.message, "unknown image format"));
    assert_int_equal(rbft_check_image_output("/nonexistent_dir/x.png", "-o", &e), RBFT_ERR_IO);
    assert_non_null(strstr(e.message, "does not exist"));
    assert_int_equal(rbft_check_writable(g_dir, "--save-scene", &e), RBFT_ERR_ARGUMENT);
    assert_non_null(strstr(e.message, "is a directory"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paraview_200k_points),
        cmocka_unit_test(test_paraview_three_equal_x),
        cmocka_unit_test(test_paraview_decrease_message),
        cmocka_unit_test(test_relative_resolves_back),
        cmocka_unit_test(test_output_checks),
    };
    if (!make_temp_dir(g_dir, sizeof g_dir))
        return 1;
    return cmocka_run_group_tests(tests, NULL, NULL);
}
