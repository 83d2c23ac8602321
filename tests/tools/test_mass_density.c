/* Value mode mass-density (RBF_VALUE_MASS_DENSITY): two cubes of the same
 * density rho = 1, one sampled at spacing 0.1 (m = 1e-3, h = 0.2), one at 0.2
 * (m = 8e-3, h = 0.4), written as a GADGET-style snapshot through libhdf5.
 * The column density through each cube's centre must be the closed form
 * kappa * rho * thickness * P(sigma) (P: the fraction of a 3-D Gaussian within
 * sigma radii, the kernel's truncation) for both resolutions; with MASS values
 * the two differ several-fold, which is what the mode is for. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <hdf5.h>

#include "particle_file.h"
#include "rbfvol.h"
#include "scenes.h"
#include "test_util.h"

#define W 120
#define H 60

static char dir[512], snap[600];

static void put(hid_t g, const char *name, int rank, hsize_t n, const float *data)
{
    hsize_t dims[2] = {n, 3};
    hid_t s = H5Screate_simple(rank, dims, NULL);
    hid_t d = H5Dcreate2(g, name, H5T_NATIVE_FLOAT, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    assert_true(H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0);
    H5Dclose(d);
    H5Sclose(s);
}

/* Cube A: [0,2)^3 at spacing 0.1; cube B: [3,5) x [0,2)^2 at spacing 0.2. */
static void write_two_cubes(void)
{
    const int na = 20, nb = 10, n = na * na * na + nb * nb * nb;
    float *xyz = malloc((size_t)n * 3 * sizeof *xyz), *hsml = malloc((size_t)n * sizeof *hsml),
          *m = malloc((size_t)n * sizeof *m), *rho = malloc((size_t)n * sizeof *rho);
    int k = 0;
    assert_non_null(xyz);
    assert_non_null(hsml);
    assert_non_null(m);
    assert_non_null(rho);
    for (int cube = 0; cube < 2; ++cube) {
        const int c = cube ? nb : na;
        const float a = cube ? 0.2f : 0.1f, x0 = cube ? 3.0f : 0.0f;
        for (int i = 0; i < c; ++i)
            for (int j = 0; j < c; ++j)
                for (int l = 0; l < c; ++l, ++k) {
                    xyz[3 * k] = x0 + a * ((float)i + 0.5f);
                    xyz[3 * k + 1] = a * ((float)j + 0.5f);
                    xyz[3 * k + 2] = a * ((float)l + 0.5f);
                    hsml[k] = 2.0f * a;
                    m[k] = a * a * a; /* rho = 1 */
                    rho[k] = 1.0f;
                }
    }
    hid_t f = H5Fcreate(snap, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    assert_true(f >= 0);
    hid_t g = H5Gcreate2(f, "PartType0", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    put(g, "Coordinates", 2, (hsize_t)n, xyz);
    put(g, "SmoothingLength", 1, (hsize_t)n, hsml);
    put(g, "Masses", 1, (hsize_t)n, m);
    put(g, "Density", 1, (hsize_t)n, rho);
    H5Gclose(g);
    H5Fclose(f);
    free(xyz);
    free(hsml);
    free(m);
    free(rho);
}

/* Column density at the centres of cube A (x = 1) and B (x = 4), y = 1, looking down z,
 * each the mean of a 3 x 3 pixel block. */
static void columns(rbf_value_mode mode, double out[2])
{
    rbf_read_options ro = rbf_read_options_default();
    rbft_particles p;
    rbft_error e;
    rbf_scene *scene = NULL;
    rbf_render_params params = rbf_render_params_default();
    rbf_camera cam = {RBF_ORTHOGRAPHIC, {2.5, 1, 20}, {2.5, 1, 1}, {0, 1, 0}, 45.0, 3.0};
    float *v = malloc((size_t)W * H * sizeof *v);
    rbf_render_stats stats;
    assert_non_null(v);
    ro.value_mode = mode;
    assert_int_equal(rbft_load_particles(snap, "auto", &ro, &p, &e), RBFT_OK);
    assert_int_equal(rbf_scene_create(&scene), RBF_OK);
    assert_int_equal(rbft_particles_apply(&p, scene), RBF_OK);
    assert_int_equal(rbf_scene_commit(scene), RBF_OK);
    params.width = W;
    params.height = H;
    params.threads = 1;
    assert_int_equal(rbf_render_projection(scene, &cam, &params, v, &stats), RBF_OK);
    /* 20 pixels per unit: x = 1 is between columns 29 and 30, x = 4 between 89 and 90 */
    for (int c = 0; c < 2; ++c) {
        const int ci = c ? 90 : 30, cj = 30;
        double s = 0.0;
        for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di)
                s += v[(size_t)(cj + dj) * W + (size_t)(ci + di)];
        out[c] = s / 9.0;
    }
    free(v);
    rbf_scene_release(scene);
    rbft_particles_free(&p);
}

static void equal_density_equal_columns(void **state)
{
    const double sigma = 2.0, /* the default support, in radii */
        p_sigma = erf(sigma / sqrt(2.0)) - sqrt(2.0 / 3.14159265358979323846) * sigma * exp(-0.5 * sigma * sigma),
        truth = 1.0 /* kappa */ * 1.0 /* rho */ * 2.0 /* thickness */ * p_sigma;
    double md[2], mass[2];
    (void)state;
    columns(RBF_VALUE_MASS_DENSITY, md);
    columns(RBF_VALUE_MASS, mass);
    print_message("mass-density columns %.5f (spacing 0.1), %.5f (0.2), closed form %.5f; "
                  "mass columns %.5g, %.5g\n", md[0], md[1], truth, mass[0], mass[1]);
    assert_true(fabs(md[0] - truth) < 0.03 * truth);
    assert_true(fabs(md[1] - truth) < 0.03 * truth);
    assert_true(fabs(md[0] - md[1]) < 0.03 * md[0]);
    assert_true(mass[1] > 3.0 * mass[0]); /* mass alone depends on the resolution */
}

/* Other formats refuse the mode (they have no smoothing radii), naming it. */
static void text_formats_refuse(void **state)
{
    char xyz[600];
    FILE *f;
    rbf_read_options ro = rbf_read_options_default();
    rbft_particles p;
    rbft_error e;
    (void)state;
    join_path(xyz, sizeof xyz, dir, "a.xyz");
    f = fopen(xyz, "w");
    assert_non_null(f);
    fputs("1\n\nC 0 0 0\n", f);
    fclose(f);
    ro.value_mode = RBF_VALUE_MASS_DENSITY;
    assert_int_not_equal(rbft_load_particles(xyz, "auto", &ro, &p, &e), RBFT_OK);
    assert_non_null(strstr(e.message, "mass-density is for HDF5"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(equal_density_equal_columns),
        cmocka_unit_test(text_formats_refuse),
    };
    if (!make_temp_dir(dir, sizeof dir))
        return 1;
    join_path(snap, sizeof snap, dir, "twocubes.hdf5");
    write_two_cubes();
    return cmocka_run_group_tests(tests, NULL, NULL);
}
