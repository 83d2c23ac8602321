/* positions_double: every reader keeps the parsed doubles (a cloud 1e7 from the
 * origin keeps its 1e-6 digits, which float would round to 1), and
 * rbf_particle_data_apply hands them to rbf_scene_set_positions_d. */
#include "io_test.h"

#include <hdf5.h>

static const double far_x = 12345678.123456; /* float spacing there is 1 */

static void check_far(rbf_particle_data *d, int expect_double)
{
    assert_int_equal(d->n, 2);
    if (expect_double) {
        assert_null(d->xyz);
        assert_non_null(d->xyz64);
        assert_true(d->xyz64[0] == far_x);
        assert_true(d->xyz64[3] == far_x + 0.5);
    } else {
        assert_null(d->xyz64);
        assert_true(d->xyz[0] == (float)far_x);
    }
}

static void text_formats(void **state)
{
    static const char xyz[] = "2\nc\nC 12345678.123456 0 0\nC 12345678.623456 0 0\n";
    static const char lmp[] = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id x y z\n"
                              "1 12345678.123456 0 0\n2 12345678.623456 0 0\n";
    static const char data[] = "c\n\n2 atoms\n\nAtoms # atomic\n\n1 1 12345678.123456 0 0\n"
                               "2 1 12345678.623456 0 0\n";
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    int dbl;
    (void)state;
    for (dbl = 0; dbl <= 1; dbl++) {
        o.positions_double = dbl;
        assert_int_equal(read_text(xyz, RBF_FORMAT_XYZ, &o, &d, &e), RBF_OK);
        check_far(&d, dbl);
        rbf_particle_data_free(&d);
        assert_int_equal(read_text(lmp, RBF_FORMAT_LAMMPS, &o, &d, &e), RBF_OK);
        check_far(&d, dbl);
        rbf_particle_data_free(&d);
        assert_int_equal(read_text(data, RBF_FORMAT_LAMMPS_DATA, &o, &d, &e), RBF_OK);
        check_far(&d, dbl);
        rbf_particle_data_free(&d);
    }
    o.positions_double = 1;
    expect_fail("1\nc\nC 1e400 0 0\n", RBF_FORMAT_XYZ, &o, RBF_ERR_NONFINITE_POSITION, 3,
                "not a finite double");
}

static void npy_and_hdf5(void **state)
{
    static const char head[] = "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }";
    const double xyz[6] = {far_x, 0, 0, far_x + 0.5, 0, 0};
    unsigned char buf[256];
    const char *p;
    hsize_t dims[2] = {2, 3};
    hid_t f, g, s, ds;
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    memcpy(buf, "\x93NUMPY\x01\x00\x76\x00", 10);
    memset(buf + 10, ' ', 118);
    memcpy(buf + 10, head, sizeof head - 1);
    buf[127] = '\n';
    memcpy(buf + 128, xyz, sizeof xyz); /* little-endian host */
    p = write_tmp("far.npy", buf, 128 + sizeof xyz);
    o.positions_double = 1;
    assert_int_equal(rbf_read_particles(p, &o, &d, &e), RBF_OK);
    check_far(&d, 1);
    rbf_particle_data_free(&d);
    remove(p);
    p = tmp_path("far.hdf5");
    f = H5Fcreate(p, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    g = H5Gcreate2(f, "PartType0", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    s = H5Screate_simple(2, dims, NULL);
    ds = H5Dcreate2(g, "Coordinates", H5T_IEEE_F64LE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, xyz);
    H5Dclose(ds);
    H5Sclose(s);
    H5Gclose(g);
    H5Fclose(f);
    assert_int_equal(rbf_read_particles(p, &o, &d, &e), RBF_OK);
    check_far(&d, 1);
    rbf_particle_data_free(&d);
    remove(p);
}

/* A container read with positions_double applies to a scene and commits. */
static void apply_accepts_double_positions(void **state)
{
    static const char xyz[] = "2\nc\nC 12345678.123456 0 0\nC 12345678.623456 0 0\n";
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    rbf_scene *scene = NULL;
    (void)state;
    o.positions_double = 1;
    assert_int_equal(read_text(xyz, RBF_FORMAT_XYZ, &o, &d, &e), RBF_OK);
    assert_int_equal(rbf_scene_create(&scene), RBF_OK);
    assert_int_equal(rbf_particle_data_apply(&d, scene), RBF_OK);
    assert_int_equal(rbf_scene_commit(scene), RBF_OK);
    rbf_scene_release(scene);
    rbf_particle_data_free(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(text_formats),
                                       cmocka_unit_test(npy_and_hdf5),
                                       cmocka_unit_test(apply_accepts_double_positions)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
