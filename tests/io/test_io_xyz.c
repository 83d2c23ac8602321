/* XYZ and extended XYZ: exact numbers, radius/value/field modes, frames, and
 * every malformed-input case with its line. */
#include "io_test.h"

static const char *sio2 =
    "3\n"
    "silica fragment\n"
    "Si 0.0 0.0 0.0\n"
    "O  1.6 0.0 0.0\n"
    "O  -1.6 0.5 -0.25\n";

static void plain_covalent(void **state)
{
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    assert_int_equal(read_text(sio2, RBF_FORMAT_XYZ, NULL, &d, &e), RBF_OK);
    assert_int_equal(d.n, 3);
    assert_float_equal(d.xyz[3], 1.6f, 0);
    assert_float_equal(d.xyz[6], -1.6f, 0);
    assert_float_equal(d.xyz[8], -0.25f, 0);
    assert_non_null(d.radius);
    assert_float_equal(d.radius[0], 1.11f, 0); /* Cordero Si */
    assert_float_equal(d.radius[1], 0.66f, 0); /* Cordero O */
    assert_null(d.value);
    assert_float_equal(d.const_value, 1.0f, 0);
    assert_int_equal(d.num_fields, 1);
    assert_null(d.field);
    assert_int_equal(d.format, RBF_FORMAT_XYZ);
    rbf_particle_data_free(&d);
    assert_null(d.xyz);
}

static void per_element_fields_and_vdw(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    o.field_mode = RBF_FIELD_ELEMENT;
    o.radius_mode = RBF_RADIUS_VDW;
    o.radius_scale = 0.5f;
    assert_int_equal(read_text(sio2, RBF_FORMAT_XYZ, &o, &d, &e), RBF_OK);
    assert_int_equal(d.num_fields, 2);
    assert_string_equal(d.field_names[0], "O"); /* ordered by atomic number */
    assert_string_equal(d.field_names[1], "Si");
    assert_int_equal(d.field[0], 1);
    assert_int_equal(d.field[1], 0);
    assert_int_equal(d.field[2], 0);
    assert_float_equal(d.radius[0], 0.5f * 2.10f, 1e-6); /* Bondi Si */
    assert_float_equal(d.radius[1], 0.5f * 1.52f, 1e-6); /* Bondi O */
    rbf_particle_data_free(&d);
}

static void constant_radius(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    o.radius_mode = RBF_RADIUS_CONSTANT;
    o.radius = 0.25f;
    o.radius_scale = 2.0f;
    assert_int_equal(read_text(sio2, RBF_FORMAT_XYZ, &o, &d, &e), RBF_OK);
    assert_null(d.radius);
    assert_float_equal(d.const_radius, 0.5f, 0);
    rbf_particle_data_free(&d);
}

static const char *ext =
    "2\n"
    "Lattice=\"5 0 0 0 5 0 0 0 5\" Properties=species:S:1:pos:R:3:radius:R:1:charge:R:1 pbc=\"T T T\"\n"
    "C 1 2 3 0.5 -1.25\n"
    "14 4 5 6 0.75 2.5\n";

static void extended_columns(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    o.radius_mode = RBF_RADIUS_COLUMN;
    o.value_mode = RBF_VALUE_COLUMN;
    o.value_column = "charge";
    o.field_mode = RBF_FIELD_ELEMENT;
    assert_int_equal(read_text(ext, RBF_FORMAT_XYZ, &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 2);
    assert_float_equal(d.xyz[5], 6.0f, 0);
    assert_float_equal(d.radius[0], 0.5f, 0);
    assert_float_equal(d.radius[1], 0.75f, 0);
    assert_float_equal(d.value[0], -1.25f, 0);
    assert_float_equal(d.value[1], 2.5f, 0);
    assert_string_equal(d.field_names[1], "Si"); /* "14" is an atomic number */
    rbf_particle_data_free(&d);
    o.value_column = "energy";
    expect_fail(ext, RBF_FORMAT_XYZ, &o, RBF_IO_ERR_MISSING, 2, "energy");
}

static void frames(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    const char *two = "1\nf0\nH 0 0 0\n\n2\nf1\nH 1 1 1\nHe 2 2 2\n";
    (void)state;
    o.frame = 1;
    assert_int_equal(read_text(two, RBF_FORMAT_XYZ, &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 2);
    assert_float_equal(d.xyz[3], 2.0f, 0);
    assert_float_equal(d.radius[1], 0.28f, 0);
    rbf_particle_data_free(&d);
    o.frame = 2;
    expect_fail(two, RBF_FORMAT_XYZ, &o, RBF_IO_ERR_MISSING, 0,
                "has 2 frames (frames count from 0: 0 to 1)");
}

static void from_file(void **state)
{
    rbf_particle_data d;
    rbf_io_error e;
    const char *p = write_tmp("a.xyz", sio2, strlen(sio2));
    (void)state;
    assert_int_equal(rbf_read_particles(p, NULL, &d, &e), RBF_OK);
    assert_int_equal(d.n, 3);
    rbf_particle_data_free(&d);
    remove(p);
    assert_int_equal(rbf_read_particles(p, NULL, &d, &e), RBF_IO_ERR_OPEN);
    assert_non_null(strstr(e.file, "a.xyz"));
    assert_non_null(strstr(e.message, "No such file"));
}

static void bad_inputs(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    (void)state;
    expect_fail("", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_TRUNCATED, 0, "empty");
    expect_fail("three\nc\n", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_PARSE, 1, "number of atoms");
    expect_fail("3\nc\nH 0 0 0\nH 1 0 0\n", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_TRUNCATED, 1,
                "promises 3 atoms");
    expect_fail("2\nc\nH 0.0000000000 0 0\n", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_TRUNCATED, 4,
                "ends after 1 of 2 atoms");
    expect_fail("2\nc\nH 0 0 0\nH 1 0 0 0.5\n", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_PARSE, 4,
                "ragged");
    expect_fail("2\nc\nH 0 0 0\nH 1 0\n          \n", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_PARSE, 4,
                "row has 3 columns, expected 4");
    expect_fail("1\nc\nH 1 0\n          \n", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_PARSE, 3,
                "needs 'element x y z'");
    expect_fail("2\nc\nH 0 0 0\nH 1 nan 0\n", RBF_FORMAT_XYZ, NULL, RBF_ERR_NONFINITE_POSITION,
                4, "coordinate y");
    expect_fail("1\nc\nH 0 1e99 0\n", RBF_FORMAT_XYZ, NULL, RBF_ERR_NONFINITE_POSITION, 3,
                "not a finite float");
    expect_fail("1\nc\nH 0 1.5x 0\n", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_PARSE, 3, "'1.5x'");
    expect_fail("2\nc\nH 0 0 0\nXx 1 0 0\n", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_UNKNOWN_ELEMENT, 4,
                "'Xx'");
    expect_fail("1\nc\nBk 0 0 0\n", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_UNKNOWN_ELEMENT, 3,
                "no covalent radius");
    expect_fail("1000000000000000\nc\nH 0 0 0\n", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_TOO_LARGE, 1,
                "max_particles");
    expect_fail("1000000000\nc\nH 0 0 0\n", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_TRUNCATED, 1,
                "promises 1000000000");
    expect_fail("1\nc\nH 0 \xff 0\n", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_ENCODING, 3,
                "0xff at column 5");
    expect_fail("1\nc\xc3\nH 0 0 0\n", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_ENCODING, 2, "not UTF-8");
    {
        static const char nul[] = "1\nc\nH 0\0 0 0\n";
        rbf_particle_data d;
        rbf_io_error e;
        assert_int_equal(rbf_read_particles_mem(nul, sizeof nul - 1, "nul.xyz", NULL, &d, &e),
                         RBF_IO_ERR_ENCODING);
        assert_int_equal(e.line, 3);
    }
    o.radius_mode = RBF_RADIUS_COLUMN;
    expect_fail("1\nProperties=species:S:1:pos:R:3:radius:R:1\nH 0 0 0 -1\n", RBF_FORMAT_XYZ, &o,
                RBF_ERR_BAD_RADIUS, 3, "-1 is not positive");
    expect_fail(sio2, RBF_FORMAT_XYZ, &o, RBF_IO_ERR_MISSING, 2, "plain XYZ");
    expect_fail("1\nProperties=species:S:pos:R:3\nH 0 0 0\n", RBF_FORMAT_XYZ, NULL,
                RBF_IO_ERR_PARSE, 2, "triples");
    expect_fail("1\nProperties=species:S:1:x:R:1\nH 0\n", RBF_FORMAT_XYZ, NULL,
                RBF_IO_ERR_MISSING, 2, "pos:R:3");
    expect_fail("0\nempty frame\n", RBF_FORMAT_XYZ, NULL, RBF_ERR_NO_PARTICLES, 0, "no particles");
    o = rbf_read_options_default();
    o.radius = -1.0f;
    expect_fail(sio2, RBF_FORMAT_XYZ, &o, RBF_ERR_BAD_PARAMETER, 0, "radius");
    o = rbf_read_options_default();
    o.max_particles = 2;
    expect_fail(sio2, RBF_FORMAT_XYZ, &o, RBF_IO_ERR_TOO_LARGE, 1, "max_particles");
}

static void unknown_element_default(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    expect_fail("2\nc\nDummy 0 0 0\nC 1 0 0\n", RBF_FORMAT_XYZ, &o, RBF_IO_ERR_UNKNOWN_ELEMENT, 3,
                "unknown element 'Dummy' (unknown_element_ok, --unknown-element-ok");
    o.unknown_element_ok = 1;
    o.radius = 0.3f;
    o.field_mode = RBF_FIELD_ELEMENT;
    assert_int_equal(read_text("2\nc\nDummy 0 0 0\nC 1 0 0\n", RBF_FORMAT_XYZ, &o, &d, &e),
                     RBF_OK);
    assert_float_equal(d.radius[0], 0.3f, 0);
    assert_float_equal(d.radius[1], 0.76f, 0);
    assert_string_equal(d.field_names[0], "X");
    assert_string_equal(d.field_names[1], "C");
    rbf_particle_data_free(&d);
}

static void arguments(void **state)
{
    rbf_particle_data d;
    rbf_io_error e;
    char buf[64];
    (void)state;
    assert_int_equal(rbf_read_particles(NULL, NULL, &d, &e), RBF_ERR_NULL_ARGUMENT);
    assert_int_equal(rbf_read_particles("x.xyz", NULL, NULL, &e), RBF_ERR_NULL_ARGUMENT);
    assert_int_equal(rbf_read_particles_mem("1", 1, "noext", NULL, &d, &e), RBF_IO_ERR_FORMAT);
    assert_int_equal(rbf_read_particles_mem(NULL, 0, "a.xyz", NULL, &d, NULL),
                     RBF_IO_ERR_TRUNCATED);
    rbf_particle_data_free(NULL);
    assert_int_equal(rbf_format_from_path("dir.v2/a.XYZ"), RBF_FORMAT_XYZ);
    assert_int_equal(rbf_format_from_path("dir.pdb/a"), RBF_FORMAT_AUTO);
    assert_int_equal(rbf_format_from_path("s.hdf5"), RBF_FORMAT_HDF5);
    assert_string_equal(rbf_io_status_name(RBF_IO_ERR_PARSE), "RBF_IO_ERR_PARSE");
    e.line = 7;
    strcpy(e.file, "f.xyz");
    strcpy(e.message, "bad");
    assert_string_equal(rbf_io_error_format(&e, buf, sizeof buf), "f.xyz:7: bad");
}

static void elements(void **state)
{
    (void)state;
    assert_int_equal(rbf_element_from_symbol("Si", 2), 14);
    assert_int_equal(rbf_element_from_symbol("SI", 2), 14);
    assert_int_equal(rbf_element_from_symbol("o", 1), 8);
    assert_int_equal(rbf_element_from_symbol("118", 3), 118);
    assert_int_equal(rbf_element_from_symbol("119", 3), 0);
    assert_int_equal(rbf_element_from_symbol("Qq", 2), 0);
    assert_int_equal(rbf_element_from_symbol("D", 1), 1);
    assert_string_equal(rbf_element_symbol(26), "Fe");
    assert_float_equal(rbf_element_covalent_radius(6), 0.76f, 0);
    assert_float_equal(rbf_element_covalent_radius(1), 0.31f, 0);
    assert_float_equal(rbf_element_vdw_radius(1), 1.20f, 0);
    assert_float_equal(rbf_element_vdw_radius(6), 1.70f, 0);
    assert_float_equal(rbf_element_vdw_radius(4), 1.98f, 0); /* Alvarez: Bondi has no Be */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(plain_covalent),   cmocka_unit_test(per_element_fields_and_vdw),
        cmocka_unit_test(constant_radius),  cmocka_unit_test(extended_columns),
        cmocka_unit_test(frames),           cmocka_unit_test(from_file),
        cmocka_unit_test(bad_inputs),       cmocka_unit_test(unknown_element_default),
        cmocka_unit_test(arguments),        cmocka_unit_test(elements),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
