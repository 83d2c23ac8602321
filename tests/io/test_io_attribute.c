/* The attribute column (rbf_read_options.attribute_column) and .npy field ids,
 * against files other programs wrote: attributes.truth holds the values
 * MDAnalysis, ASE, h5py and NumPy give for each (file, column)
 * (data/make_attributes.py). Also: a missing column names the ones the file has,
 * bad attribute values fail with the line, and every frame of a trajectory
 * carries its own attribute. */
#include "io_test.h"

#define MAX_VALUES 64

typedef struct truth_line {
    char file[64], column[64];
    double v[MAX_VALUES];
    size_t n;
} truth_line;

static size_t read_truth(truth_line *t, size_t cap)
{
    FILE *f = fopen(IO_TEST_DATA "/attributes.truth", "r");
    char line[4096];
    size_t count = 0;
    assert_non_null(f);
    while (count < cap && fgets(line, sizeof line, f)) {
        char *s = line, *end;
        int used = 0;
        if (sscanf(s, "%63s %63s%n", t[count].file, t[count].column, &used) != 2)
            continue;
        s += used;
        t[count].n = 0;
        for (;;) {
            double v = strtod(s, &end);
            if (end == s || t[count].n == MAX_VALUES)
                break;
            t[count].v[t[count].n++] = v;
            s = end;
        }
        count++;
    }
    fclose(f);
    return count;
}

static void test_columns_match_other_programs(void **state)
{
    truth_line t[32];
    size_t count = read_truth(t, 32), k, i, checked = 0;
    (void)state;
    assert_true(count >= 12);
    for (k = 0; k < count; k++) {
        rbf_read_options o = rbf_read_options_default();
        rbf_particle_data d;
        rbf_io_error e;
        char path[512], msg[600];
        if (strcmp(t[k].column, "fields") == 0)
            continue; /* test_npy_field_ids */
        snprintf(path, sizeof path, "%s/%.63s", IO_TEST_DATA, t[k].file);
        o.attribute_column = t[k].column;
        o.radius_mode = RBF_RADIUS_CONSTANT;
        if (rbf_read_particles(path, &o, &d, &e) != RBF_OK)
            fail_msg("%s", rbf_io_error_format(&e, msg, sizeof msg));
        assert_int_equal(d.n, t[k].n);
        assert_non_null(d.attribute);
        for (i = 0; i < d.n; i++)
            if (!(fabs(d.attribute[i] - t[k].v[i]) <= 1e-6 * (1.0 + fabs(t[k].v[i]))))
                fail_msg("%s '%s' atom %zu: %g, the other program says %g", t[k].file,
                         t[k].column, i, (double)d.attribute[i], t[k].v[i]);
        rbf_particle_data_free(&d);
        checked++;
    }
    assert_true(checked >= 11);
}

/* Reading path with attribute `column` fails with RBF_IO_ERR_MISSING, and the
 * message names the column and the words listing what the file has. */
static void expect_missing(const char *file, const char *column, const char *lists)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    char path[512];
    snprintf(path, sizeof path, "%s/%.200s", IO_TEST_DATA, file);
    o.attribute_column = column;
    o.radius_mode = RBF_RADIUS_CONSTANT;
    assert_int_equal(rbf_read_particles(path, &o, &d, &e), RBF_IO_ERR_MISSING);
    assert_null(d.attribute);
    assert_null(d.xyz);
    if (!strstr(e.message, column) || !strstr(e.message, lists))
        fail_msg("%s: '%s' does not name '%s' and '%s'", file, e.message, column, lists);
}

static void test_missing_column_lists_the_columns(void **state)
{
    (void)state;
    expect_missing("mass_q_elem.lammpstrj", "charge", "id mol type x y z element q proc mass");
    expect_missing("charges_ase.extxyz", "charges", "initial_charges momenta[0..2]");
    expect_missing("charges_ase.extxyz", "momenta", "momenta[0..2]"); /* needs a component */
    expect_missing("charges_ase.extxyz", "momenta[3]", "momenta[0..2]");
    expect_missing("si8.xyz", "q", "plain XYZ");
    expect_missing("tempfactors_mda.pdb", "mass", "occupancy bfactor");
    expect_missing("velocity.gro", "speed", "vx vy vz");
    expect_missing("attr_snap.hdf5", "Density", "Coordinates InternalEnergy SmoothingLength "
                                                "Velocities");
    expect_missing("water_full_ase.data", "diameter", "id type mol q");
    expect_missing("points16.npy", "x", "no named columns");
}

static void test_bad_attribute_values(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    (void)state;
    o.attribute_column = "q";
    expect_fail("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS x y z q\n"
                "0 0 0 1\n1 0 0 abc\n",
                RBF_FORMAT_LAMMPS, &o, RBF_IO_ERR_PARSE, 7, "attribute 'abc'");
    expect_fail("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS x y z q\n"
                "0 0 0 1\n1 0 0 inf\n",
                RBF_FORMAT_LAMMPS, &o, RBF_ERR_NONFINITE_VALUE, 7, "attribute 'q'");
    o.attribute_column = "charge";
    expect_fail("ATOM      1  N   GLY A   1       0.000   0.000   0.000  1.00 10.50           NXY\n",
                RBF_FORMAT_PDB, &o, RBF_IO_ERR_PARSE, 1, "charge in columns 79-80");
    o.attribute_column = "vx";
    expect_fail("t\n1\n    1SOL     OW    1   0.126   1.624   1.679\n 1 1 1\n", RBF_FORMAT_GRO,
                &o, RBF_IO_ERR_MISSING, 3, "no velocities");
    o.attribute_column = "";
    expect_fail("1\n\nH 0 0 0\n", RBF_FORMAT_XYZ, &o, RBF_ERR_BAD_PARAMETER, 0,
                "attribute_column");
}

/* Each LAMMPS timestep's q column is that frame's attribute (traj.lammpstrj has
 * none: a dump written here with q = frame + id / 10). */
static void test_trajectory_frames_keep_their_attribute(void **state)
{
    char text[2048] = "";
    const char *path;
    rbf_read_options o = rbf_read_options_default();
    rbf_trajectory *t;
    rbf_particle_data d;
    rbf_io_error e;
    size_t f, i;
    (void)state;
    for (f = 0; f < 3; f++) {
        size_t len = strlen(text);
        snprintf(text + len, sizeof text - len,
                 "ITEM: TIMESTEP\n%zu\nITEM: NUMBER OF ATOMS\n2\nITEM: ATOMS id x y z q\n"
                 "1 0 0 0 %zu.1\n2 1 0 0 %zu.2\n", f, f, f);
    }
    path = write_tmp("attr.lammpstrj", text, strlen(text));
    o.attribute_column = "q";
    assert_int_equal(rbf_trajectory_open(path, &o, &t, &e), RBF_OK);
    assert_int_equal(rbf_trajectory_frames(t), 3);
    for (f = 0; f < 3; f++) {
        assert_int_equal(rbf_trajectory_read(t, f, &d, &e), RBF_OK);
        for (i = 0; i < 2; i++)
            assert_float_equal(d.attribute[i], (double)f + 0.1 * (double)(i + 1), 1e-6);
        rbf_particle_data_free(&d);
    }
    rbf_trajectory_close(t);
    unlink(path);
}

static void test_npy_field_ids(void **state)
{
    truth_line t[32];
    size_t count = read_truth(t, 32), k, i;
    static const char *const files[2] = {"fields16_i4.npy", "fields16_u1.npy"};
    int which;
    (void)state;
    for (k = 0; k < count && strcmp(t[k].column, "fields") != 0; k++)
        ;
    assert_true(k < count);
    for (which = 0; which < 2; which++) {
        rbf_read_options o = rbf_read_options_default();
        rbf_particle_data d;
        rbf_io_error e;
        char path[512], msg[600];
        snprintf(path, sizeof path, "%s/%.63s", IO_TEST_DATA, files[which]);
        o.npy_fields = path;
        o.field_mode = RBF_FIELD_TYPE;
        if (rbf_read_particles(IO_TEST_DATA "/points16.npy", &o, &d, &e) != RBF_OK)
            fail_msg("%s", rbf_io_error_format(&e, msg, sizeof msg));
        assert_int_equal(d.n, t[k].n);
        assert_int_equal(d.num_fields, 3);
        assert_string_equal(d.field_names[2], "field 2");
        for (i = 0; i < d.n; i++)
            assert_int_equal(d.field[i], (uint32_t)t[k].v[i]);
        rbf_particle_data_free(&d);
    }
}

/* A (N,) float64 .npy of the given values, written here. */
static const char *ids_npy(const char *name, const double *v, size_t n)
{
    unsigned char buf[512];
    char head[128];
    size_t h;
    snprintf(head, sizeof head, "{'descr': '<f8', 'fortran_order': False, 'shape': (%zu,), }",
             n);
    h = 118;
    memcpy(buf, "\x93NUMPY\x01\x00", 8);
    buf[8] = (unsigned char)h;
    buf[9] = 0;
    memset(buf + 10, ' ', h);
    memcpy(buf + 10, head, strlen(head));
    buf[10 + h - 1] = '\n';
    memcpy(buf + 128, v, n * sizeof *v);
    return write_tmp(name, buf, 128 + n * sizeof *v);
}

static void test_npy_field_ids_errors(void **state)
{
    static const double frac[16] = {0, 1, 2, 0.5};
    static const double neg[16] = {0, -1};
    static const double big[16] = {0, 70000};
    double ok[16] = {0};
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    o.field_mode = RBF_FIELD_TYPE;
    o.npy_fields = ids_npy("frac.npy", frac, 16);
    assert_int_equal(rbf_read_particles(IO_TEST_DATA "/points16.npy", &o, &d, &e),
                     RBF_ERR_BAD_PARAMETER);
    assert_int_equal(e.line, 4);
    assert_non_null(strstr(e.message, "field id 0.5"));
    assert_non_null(strstr(e.file, "frac.npy"));
    o.npy_fields = ids_npy("neg.npy", neg, 16);
    assert_int_equal(rbf_read_particles(IO_TEST_DATA "/points16.npy", &o, &d, &e),
                     RBF_ERR_BAD_PARAMETER);
    o.npy_fields = ids_npy("big.npy", big, 16);
    assert_int_equal(rbf_read_particles(IO_TEST_DATA "/points16.npy", &o, &d, &e),
                     RBF_ERR_BAD_PARAMETER);
    o.npy_fields = ids_npy("short.npy", ok, 15);
    assert_int_equal(rbf_read_particles(IO_TEST_DATA "/points16.npy", &o, &d, &e),
                     RBF_ERR_SIZE_MISMATCH);
    o.npy_fields = ids_npy("ok.npy", ok, 16); /* all 0: one field, no id array */
    assert_int_equal(rbf_read_particles(IO_TEST_DATA "/points16.npy", &o, &d, &e), RBF_OK);
    assert_int_equal(d.num_fields, 1);
    assert_null(d.field);
    rbf_particle_data_free(&d);
    o.field_mode = RBF_FIELD_ONE; /* the ids are the types: ONE is refused, naming it */
    assert_int_equal(rbf_read_particles(IO_TEST_DATA "/points16.npy", &o, &d, &e),
                     RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, "npy_fields"));
    o.field_mode = RBF_FIELD_TYPE; /* integer values are refused, naming the dtype */
    o.npy_fields = NULL;
    o.value_mode = RBF_VALUE_COLUMN;
    o.npy_values = IO_TEST_DATA "/fields16_i4.npy";
    assert_int_equal(rbf_read_particles(IO_TEST_DATA "/points16.npy", &o, &d, &e),
                     RBF_ERR_BAD_PARAMETER);
    o.field_mode = RBF_FIELD_ONE;
    assert_int_equal(rbf_read_particles(IO_TEST_DATA "/points16.npy", &o, &d, &e),
                     RBF_IO_ERR_FORMAT);
    assert_non_null(strstr(e.message, "integer"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_columns_match_other_programs),
        cmocka_unit_test(test_missing_column_lists_the_columns),
        cmocka_unit_test(test_bad_attribute_values),
        cmocka_unit_test(test_trajectory_frames_keep_their_attribute),
        cmocka_unit_test(test_npy_field_ids),
        cmocka_unit_test(test_npy_field_ids_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
