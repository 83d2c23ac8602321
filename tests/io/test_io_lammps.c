/* LAMMPS text dumps: column order, scaled and triclinic coordinates, timesteps,
 * per-type fields, element column, and malformed dumps. */
#include "io_test.h"

static const char *ortho =
    "ITEM: TIMESTEP\n0\n"
    "ITEM: NUMBER OF ATOMS\n3\n"
    "ITEM: BOX BOUNDS pp pp pp\n0 10\n-5 5\n0 2\n"
    "ITEM: ATOMS z type id x y\n"
    "0.5 2 1 1.0 2.0\n"
    "1.5 1 2 3.0 4.0\n"
    "0.0 2 3 5.0 6.0\n"
    "ITEM: TIMESTEP\n100\n"
    "ITEM: NUMBER OF ATOMS\n2\n"
    "ITEM: BOX BOUNDS pp pp pp\n0 10\n-5 5\n0 2\n"
    "ITEM: ATOMS id type xs ys zs\n"
    "1 7 0.5 0.5 0.5\n"
    "2 7 0.1 0.0 1.0\n";

static void any_column_order_and_types(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    o.field_mode = RBF_FIELD_TYPE;
    assert_int_equal(read_text(ortho, RBF_FORMAT_LAMMPS, &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 3);
    assert_float_equal(d.xyz[0], 1.0f, 0);
    assert_float_equal(d.xyz[1], 2.0f, 0);
    assert_float_equal(d.xyz[2], 0.5f, 0);
    assert_float_equal(d.xyz[5], 1.5f, 0);
    assert_null(d.radius); /* no element or radius column: constant */
    assert_int_equal(d.num_fields, 2);
    assert_string_equal(d.field_names[0], "type 1");
    assert_string_equal(d.field_names[1], "type 2");
    assert_int_equal(d.field[0], 1);
    assert_int_equal(d.field[1], 0);
    rbf_particle_data_free(&d);
}

static void scaled_second_timestep(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    o.frame = 1;
    o.field_mode = RBF_FIELD_TYPE;
    assert_int_equal(read_text(ortho, RBF_FORMAT_LAMMPS, &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 2);
    assert_float_equal(d.xyz[0], 5.0f, 0);
    assert_float_equal(d.xyz[1], 0.0f, 0);
    assert_float_equal(d.xyz[2], 1.0f, 0);
    assert_float_equal(d.xyz[3], 1.0f, 1e-6);
    assert_float_equal(d.xyz[4], -5.0f, 0);
    assert_float_equal(d.xyz[5], 2.0f, 0);
    assert_int_equal(d.num_fields, 1);
    assert_string_equal(d.field_names[0], "type 7");
    rbf_particle_data_free(&d);
    o.frame = 2;
    expect_fail(ortho, RBF_FORMAT_LAMMPS, &o, RBF_IO_ERR_MISSING, 0,
                "frame 2 requested, the file has 2 timesteps (frames count from 0: 0 to 1)");
}

static void triclinic(void **state)
{
    /* Cell a = (4,0,0), b = (1,3,0), c = (0.5,-1,2): xy = 1, xz = 0.5, yz = -1, origin 0.
     * Bounding box: xlo_b = 0 + min(0,1,0.5,1.5) = 0, xhi_b = 4 + 1.5 = 5.5,
     * ylo_b = 0 + min(0,-1) = -1, yhi_b = 3. */
    const char *tri =
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n"
        "ITEM: BOX BOUNDS xy xz yz pp pp pp\n0 5.5 1\n-1 3 0.5\n0 2 -1\n"
        "ITEM: ATOMS id type element xs ys zs\n"
        "1 1 Si 1 1 1\n";
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    assert_int_equal(read_text(tri, RBF_FORMAT_LAMMPS, NULL, &d, &e), RBF_OK);
    assert_float_equal(d.xyz[0], 5.5f, 1e-6); /* a + b + c */
    assert_float_equal(d.xyz[1], 2.0f, 1e-6);
    assert_float_equal(d.xyz[2], 2.0f, 1e-6);
    assert_non_null(d.radius);
    assert_float_equal(d.radius[0], 1.11f, 0); /* element column: covalent Si */
    rbf_particle_data_free(&d);
}

static void value_and_radius_columns(void **state)
{
    const char *t =
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n"
        "ITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
        "ITEM: ATOMS id x y z radius mass c_pe\n"
        "1 0 0 0 0.5 12 -1.5\n"
        "2 1 1 1 0.25 16 2.5\n";
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    o.value_mode = RBF_VALUE_COLUMN;
    o.value_column = "c_pe";
    assert_int_equal(read_text(t, RBF_FORMAT_LAMMPS, &o, &d, &e), RBF_OK);
    assert_float_equal(d.radius[1], 0.25f, 0); /* AUTO picks the radius column */
    assert_float_equal(d.value[0], -1.5f, 0);
    rbf_particle_data_free(&d);
    o.value_mode = RBF_VALUE_MASS;
    assert_int_equal(read_text(t, RBF_FORMAT_LAMMPS, &o, &d, &e), RBF_OK);
    assert_float_equal(d.value[1], 16.0f, 0);
    rbf_particle_data_free(&d);
    o.value_mode = RBF_VALUE_DENSITY;
    expect_fail(t, RBF_FORMAT_LAMMPS, &o, RBF_IO_ERR_MISSING, 9, "'rho'");
    o.value_mode = RBF_VALUE_CONSTANT;
    o.field_mode = RBF_FIELD_ELEMENT;
    expect_fail(t, RBF_FORMAT_LAMMPS, &o, RBF_IO_ERR_MISSING, 9, "'element' column");
}

static void bad_dumps(void **state)
{
    const char *head = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n"
                       "ITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n";
    char buf[512];
    (void)state;
    expect_fail("hello\n", RBF_FORMAT_LAMMPS, NULL, RBF_IO_ERR_FORMAT, 1, "not a LAMMPS dump");
    expect_fail("", RBF_FORMAT_LAMMPS, NULL, RBF_IO_ERR_FORMAT, 0, "no ITEM: ATOMS");
    snprintf(buf, sizeof buf, "%sITEM: ATOMS id type x y z\n1 1 0 0 0\n1 1 0 0 0 0 0 0 0\n", head);
    expect_fail(buf, RBF_FORMAT_LAMMPS, NULL, RBF_IO_ERR_PARSE, 11, "ragged");
    snprintf(buf, sizeof buf, "%sITEM: ATOMS id type x y z\n1 1 0 0 0.000000000\n", head);
    expect_fail(buf, RBF_FORMAT_LAMMPS, NULL, RBF_IO_ERR_TRUNCATED, 11, "after 1 of 2");
    snprintf(buf, sizeof buf, "%sITEM: ATOMS id type x y z\n1 1 0 0 0\n2 1 inf 0 0\n", head);
    expect_fail(buf, RBF_FORMAT_LAMMPS, NULL, RBF_ERR_NONFINITE_POSITION, 11, "coordinate x");
    snprintf(buf, sizeof buf, "%sITEM: ATOMS id type vx vy vz\n1 1 0 0 0\n2 1 0 0 0\n", head);
    expect_fail(buf, RBF_FORMAT_LAMMPS, NULL, RBF_IO_ERR_MISSING, 9, "no coordinates");
    snprintf(buf, sizeof buf, "%sITEM: ATOMS id type x y z\n1 -1 0 0 0\n2 1 0 0 0\n", head);
    expect_fail(buf, RBF_FORMAT_LAMMPS, NULL, RBF_IO_ERR_PARSE, 10, "type '-1'");
    expect_fail("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n99999999999\nITEM: ATOMS x y z\n",
                RBF_FORMAT_LAMMPS, NULL, RBF_IO_ERR_TOO_LARGE, 4, "max_particles");
    expect_fail("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n999999\nITEM: ATOMS x y z\n",
                RBF_FORMAT_LAMMPS, NULL, RBF_IO_ERR_TRUNCATED, 4, "promises 999999");
    expect_fail("ITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS xs ys zs\n0 0 0\n", RBF_FORMAT_LAMMPS,
                NULL, RBF_IO_ERR_MISSING, 3, "BOX BOUNDS");
    expect_fail("ITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0\n", RBF_FORMAT_LAMMPS,
                NULL, RBF_IO_ERR_PARSE, 5, "lo hi");
    expect_fail("ITEM: ATOMS x y z\n0 0 0\n", RBF_FORMAT_LAMMPS, NULL, RBF_IO_ERR_FORMAT, 1,
                "before ITEM: NUMBER");
    expect_fail("ITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS x y z\n0 0 \x80\n", RBF_FORMAT_LAMMPS,
                NULL, RBF_IO_ERR_ENCODING, 4, "0x80");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(any_column_order_and_types), cmocka_unit_test(scaled_second_timestep),
        cmocka_unit_test(triclinic), cmocka_unit_test(value_and_radius_columns),
        cmocka_unit_test(bad_dumps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
