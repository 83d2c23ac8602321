/* GROMACS .gro and LAMMPS data files written by ASE and MDAnalysis
 * (make_gro_lammps_data.py): positions against the numbers those tools were given,
 * elements from names and type labels, frames, styles and errors. */
#include "io_test.h"

static const double water[3][3] = {
    {0.0, 0.0, 0.119262}, {0.0, 0.763239, -0.477047}, {0.0, -0.763239, -0.477047}};

static void read_ok(const char *name, rbf_read_options *o, rbf_particle_data *d)
{
    char path[512], msg[600];
    rbf_io_error e;
    snprintf(path, sizeof path, "%s/%s", IO_TEST_DATA, name);
    if (rbf_read_particles(path, o, d, &e) != RBF_OK)
        fail_msg("%s", rbf_io_error_format(&e, msg, sizeof msg));
}

/* .gro holds nm with 3 decimals: positions come back in angstrom to 0.005. */
static void gro_from_ase_and_mdanalysis(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_trajectory *t;
    rbf_io_error e;
    size_t i, c, k;
    (void)state;
    o.field_mode = RBF_FIELD_ELEMENT;
    read_ok("water_ase.gro", &o, &d);
    assert_int_equal(d.format, RBF_FORMAT_GRO);
    assert_int_equal(d.n, 3);
    for (i = 0; i < 3; i++)
        for (c = 0; c < 3; c++)
            assert_float_equal(d.xyz[3 * i + c], water[i][c], 0.005);
    assert_int_equal(d.num_fields, 2);
    assert_string_equal(d.field_names[d.field[0]], "O");
    assert_string_equal(d.field_names[d.field[1]], "H");
    assert_float_equal(d.radius[0], 0.66f, 0); /* covalent O */
    rbf_particle_data_free(&d);
    /* MDAnalysis' OW/HW1/HW2 in SOL: water names; three frames */
    assert_int_equal(rbf_trajectory_open(IO_TEST_DATA "/traj.gro", &o, &t, &e), RBF_OK);
    assert_int_equal(rbf_trajectory_frames(t), 3);
    for (k = 0; k < 3; k++) {
        assert_int_equal(rbf_trajectory_read(t, k, &d, &e), RBF_OK);
        assert_string_equal(d.field_names[d.field[0]], "O");
        assert_string_equal(d.field_names[d.field[2]], "H");
        for (i = 0; i < 3; i++)
            for (c = 0; c < 3; c++)
                assert_float_equal(d.xyz[3 * i + c], water[i][c] + (c == 0 ? 0.5 * k : 0), 0.005);
        rbf_particle_data_free(&d);
    }
    rbf_trajectory_close(t);
}

static void gro_precision_and_errors(void **state)
{
    /* GROMACS reads any precision: %10.5f fields here */
    static const char wide[] =
        "t\n 1\n    1SOL     OW    1   0.12345   1.00000  -2.50000\n   1.0 1.0 1.0\n";
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    assert_int_equal(read_text(wide, RBF_FORMAT_GRO, NULL, &d, &e), RBF_OK);
    assert_float_equal(d.xyz[0], 1.2345f, 1e-6);
    assert_float_equal(d.xyz[2], -25.0f, 1e-6);
    rbf_particle_data_free(&d);
    expect_fail("t\n 2\n    1SOL     OW    1   0.000   0.000   0.000\n", RBF_FORMAT_GRO, NULL,
                RBF_IO_ERR_TRUNCATED, 2, "atom count 2: more than the file's size");
    expect_fail("t\nthree\n", RBF_FORMAT_GRO, NULL, RBF_IO_ERR_PARSE, 2, "number of atoms");
    expect_fail("t\n 1\n    1SOL     OW    1   0.000   x.000   0.000\n  1 1 1\n", RBF_FORMAT_GRO,
                NULL, RBF_IO_ERR_PARSE, 3, "y in columns 29-36");
    expect_fail("t\n 1\n    1SOL     OW    1   0.000   0.000   0.000\n", RBF_FORMAT_GRO, NULL,
                RBF_IO_ERR_TRUNCATED, 4, "box line");
    expect_fail("t\n 1\n    1LIG     XX    1   0.000   0.000   0.000\n 1 1 1\n", RBF_FORMAT_GRO,
                NULL, RBF_IO_ERR_UNKNOWN_ELEMENT, 3, "--unknown-element-ok");
    o.frame = 1;
    expect_fail(wide, RBF_FORMAT_GRO, &o, RBF_IO_ERR_MISSING, 0, "frames count from 0");
}

/* ASE's atomic-style Si cell: "# Si" labels give covalent radii and fields. */
static void lammps_data_atomic(void **state)
{
    static const double si[8][3] = {{0, 0, 0},           {1.3575, 1.3575, 1.3575},
                                    {0, 2.715, 2.715},   {1.3575, 4.0725, 4.0725},
                                    {2.715, 0, 2.715},   {4.0725, 1.3575, 4.0725},
                                    {2.715, 2.715, 0},   {4.0725, 4.0725, 1.3575}};
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    size_t i, c;
    (void)state;
    o.field_mode = RBF_FIELD_ELEMENT;
    read_ok("si8_ase.data", &o, &d);
    assert_int_equal(d.format, RBF_FORMAT_LAMMPS_DATA);
    assert_int_equal(d.n, 8);
    for (i = 0; i < 8; i++)
        for (c = 0; c < 3; c++)
            assert_float_equal(d.xyz[3 * i + c], si[i][c], 1e-6);
    assert_float_equal(d.radius[0], 1.11f, 0); /* covalent Si */
    assert_int_equal(d.num_fields, 1);
    assert_string_equal(d.field_names[0], "Si");
    rbf_particle_data_free(&d);
    o.value_mode = RBF_VALUE_MASS;
    o.field_mode = RBF_FIELD_TYPE;
    read_ok("si8_ase.data", &o, &d);
    assert_float_equal(d.value[7], 28.085f, 1e-4);
    assert_string_equal(d.field_names[0], "type 1");
    rbf_particle_data_free(&d);
}

/* ASE's full-style water: charges as values, types as fields ordered by number. */
static void lammps_data_full(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    size_t i, c;
    (void)state;
    o.value_mode = RBF_VALUE_COLUMN;
    o.value_column = "q";
    o.field_mode = RBF_FIELD_TYPE;
    read_ok("water_full_ase.data", &o, &d);
    assert_int_equal(d.n, 3);
    for (i = 0; i < 3; i++)
        for (c = 0; c < 3; c++)
            assert_float_equal(d.xyz[3 * i + c], water[i][c], 1e-6);
    assert_float_equal(d.value[0], -0.8f, 1e-7);
    assert_float_equal(d.value[1], 0.4f, 1e-7);
    assert_int_equal(d.num_fields, 2);
    assert_int_equal(d.field[0], 1); /* O is type 2 */
    assert_int_equal(d.field[1], 0);
    assert_float_equal(d.radius[1], 0.31f, 0); /* covalent H from "# H" */
    rbf_particle_data_free(&d);
}

static void lammps_data_styles_and_errors(void **state)
{
    static const char sphere[] =
        "comment\n\n2 atoms\n1 atom types\n\nAtoms # sphere\n\n"
        "1 1 2.0 1.5 0 0 0\n2 1 0.5 1.5 1 2 3 0 0 1\n";
    static const char unnamed6[] =
        "c\n\n1 atoms\n\nAtoms\n\n1 1 1 0 0 0\n";
    static const char unnamed5[] = "c\n\n1 atoms\n\nAtoms\n\n1 1 7 8 9\n\nVelocities\n\n1 0 0 0\n";
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    o.value_mode = RBF_VALUE_DENSITY;
    assert_int_equal(read_text(sphere, RBF_FORMAT_LAMMPS_DATA, &o, &d, &e), RBF_OK);
    assert_float_equal(d.radius[0], 1.0f, 0); /* diameter / 2 */
    assert_float_equal(d.radius[1], 0.25f, 0);
    assert_float_equal(d.value[0], 1.5f, 0);
    assert_float_equal(d.xyz[5], 3.0f, 0);
    rbf_particle_data_free(&d);
    assert_int_equal(read_text(unnamed5, RBF_FORMAT_LAMMPS_DATA, NULL, &d, &e), RBF_OK);
    assert_float_equal(d.xyz[2], 9.0f, 0);
    rbf_particle_data_free(&d);
    expect_fail(unnamed6, RBF_FORMAT_LAMMPS_DATA, NULL, RBF_IO_ERR_FORMAT, 5,
                "atom style is not named");
    expect_fail("c\n\n2 atoms\n\nAtoms # atomic\n\n1 1 0 0 0\n", RBF_FORMAT_LAMMPS_DATA, NULL,
                RBF_IO_ERR_TRUNCATED, 5, "promises 2 atoms");
    expect_fail("c\n\n1 atoms\n\nAtoms # atomic\n\n1 1 0 0\n", RBF_FORMAT_LAMMPS_DATA, NULL,
                RBF_IO_ERR_PARSE, 7, "atom style atomic has 5");
    expect_fail("c\n\n1 atoms\n\nAtoms # atomic\n\n1 1 0 0 0\n", RBF_FORMAT_LAMMPS_DATA, &o,
                RBF_IO_ERR_MISSING, 5, "has no density");
    expect_fail("c\n\n1000000 atoms\n\nAtoms # atomic\n\n1 1 0 0 0\n", RBF_FORMAT_LAMMPS_DATA,
                NULL, RBF_IO_ERR_TRUNCATED, 3, "promises 1000000 atoms");
    expect_fail("c\n\n2 atom types\n", RBF_FORMAT_LAMMPS_DATA, NULL, RBF_IO_ERR_FORMAT, 0,
                "no Atoms section");
    o = rbf_read_options_default();
    o.field_mode = RBF_FIELD_ELEMENT;
    expect_fail("c\n\n1 atoms\n1 atom types\n\nAtoms # atomic\n\n1 1 0 0 0\n",
                RBF_FORMAT_LAMMPS_DATA, &o, RBF_IO_ERR_UNKNOWN_ELEMENT, 8, "label Masses rows");
    assert_int_equal(rbf_format_from_path("data.lmp"), RBF_FORMAT_LAMMPS_DATA);
    assert_int_equal(rbf_format_from_path("x/si.data.gz"), RBF_FORMAT_LAMMPS_DATA);
    assert_int_equal(rbf_format_from_path("conf.gro.bz2"), RBF_FORMAT_GRO);
    assert_string_equal(rbf_format_name(RBF_FORMAT_LAMMPS_DATA), "lammps-data");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(gro_from_ase_and_mdanalysis), cmocka_unit_test(gro_precision_and_errors),
        cmocka_unit_test(lammps_data_atomic), cmocka_unit_test(lammps_data_full),
        cmocka_unit_test(lammps_data_styles_and_errors)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
