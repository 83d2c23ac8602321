/* Periodic cells against what ASE and MDAnalysis read from the same files: the
 * cell of PDB CRYST1, GRO box lines, extended XYZ Lattice=, LAMMPS dump and data
 * boxes (triclinic ones too), and none where they see none; options.wrap against
 * ASE's atoms.wrap() and options.replicate against atoms.repeat() (same order),
 * through the read options, a trajectory and the public functions alike; and every
 * refusal (no cell, zero volume, a count of 0, too many particles) naming its
 * argument and leaving the data as it was. The truth is written at test time by
 * tests/io/data/dump_cells.py (argv[1]). */
#include "io_test.h"

static const char *truth_path;

static rbf_read_options opts(const char *format)
{
    rbf_read_options o = rbf_read_options_default();
    o.format = (rbf_format)rbf_format_from_name(format);
    o.radius_mode = RBF_RADIUS_CONSTANT; /* ASE's element names are not the point */
    o.unknown_element_ok = 1;
    return o;
}

static void read_ok(const char *path, const rbf_read_options *o, rbf_particle_data *d)
{
    rbf_io_error e;
    char m[600];
    if (rbf_read_particles(path, o, d, &e) != RBF_OK)
        fail_msg("%s", rbf_io_error_format(&e, m, sizeof m));
}

static int close_to(double a, double b) { return fabs(a - b) <= 1e-4 * (1.0 + fabs(b)); }

static double pos(const rbf_particle_data *d, size_t i, int k)
{
    return d->xyz64 ? d->xyz64[3 * i + k] : (double)d->xyz[3 * i + k];
}

/* N truth lines "x y z" against d's positions, in order. */
static void check_positions(FILE *f, const rbf_particle_data *d, size_t n, const char *what)
{
    size_t i, bad = 0;
    int k;
    if (d->n != n)
        fail_msg("%s: %zu particles, truth %zu", what, d->n, n);
    for (i = 0; i < n; i++) {
        double t[3];
        assert_int_equal(fscanf(f, " %lf %lf %lf", &t[0], &t[1], &t[2]), 3);
        for (k = 0; k < 3; k++)
            if (!close_to(pos(d, i, k), t[k]) && bad++ < 5)
                print_message("%s: particle %zu %c = %.6f, ASE %.6f\n", what, i, "xyz"[k],
                              pos(d, i, k), t[k]);
    }
    if (bad)
        fail_msg("%s: %zu coordinates differ from ASE's", what, bad);
}

static void check_cell(FILE *f, const char *path, const char *format, const char *by)
{
    rbf_read_options o = opts(format);
    rbf_particle_data d;
    char oc[3][32];
    double c[9];
    int k;
    for (k = 0; k < 9; k++)
        assert_int_equal(fscanf(f, " %lf", &c[k]), 1);
    assert_int_equal(fscanf(f, " %31s %31s %31s", oc[0], oc[1], oc[2]), 3);
    read_ok(path, &o, &d);
    if (!d.has_cell)
        fail_msg("%s: no cell, %s reads one", path, by);
    for (k = 0; k < 9; k++)
        if (!close_to(d.cell[k / 3][k % 3], c[k]))
            fail_msg("%s: cell[%d][%d] = %.7g, %s %.7g", path, k / 3, k % 3,
                     d.cell[k / 3][k % 3], by, c[k]);
    for (k = 0; k < 3; k++)
        if (strcmp(oc[k], "-") != 0 && !close_to(d.cell_origin[k], atof(oc[k])))
            fail_msg("%s: cell_origin[%d] = %.7g, %s %s", path, k, d.cell_origin[k], by, oc[k]);
    rbf_particle_data_free(&d);
}

static void check_nocell(const char *path, const char *format)
{
    rbf_read_options o = opts(format);
    rbf_particle_data d;
    int k;
    read_ok(path, &o, &d);
    if (d.has_cell)
        fail_msg("%s: a cell (%g ...), ASE and MDAnalysis read none", path, d.cell[0][0]);
    for (k = 0; k < 9; k++)
        assert_true(d.cell[k / 3][k % 3] == 0.0);
    rbf_particle_data_free(&d);
}

/* options.wrap, the public call on a plain read, and frame 0 of a trajectory. */
static void check_wrap(FILE *f, const char *path, const char *format, size_t n)
{
    rbf_read_options o = opts(format);
    rbf_particle_data d, plain;
    rbf_trajectory *t;
    rbf_io_error e;
    long at = ftell(f);
    size_t i;
    o.wrap = 1;
    read_ok(path, &o, &d);
    check_positions(f, &d, n, path);
    o.wrap = 0;
    read_ok(path, &o, &plain);
    assert_int_equal(rbf_particle_data_wrap(&plain, &e), RBF_OK);
    for (i = 0; i < 3 * n; i++)
        assert_true(plain.xyz[i] == d.xyz[i]);
    rbf_particle_data_free(&plain);
    o.wrap = 1;
    assert_int_equal(rbf_trajectory_open(path, &o, &t, &e), RBF_OK);
    assert_int_equal(rbf_trajectory_read(t, 0, &plain, &e), RBF_OK);
    assert_int_equal(fseek(f, at, SEEK_SET), 0);
    check_positions(f, &plain, n, "trajectory frame 0");
    rbf_trajectory_close(t);
    rbf_particle_data_free(&plain);
    rbf_particle_data_free(&d);
}

/* options.replicate in ASE's order; radii, fields and the cell follow. */
static void check_repeat(FILE *f, const char *path, const char *format, const unsigned r[3],
                         size_t m)
{
    rbf_read_options o = opts(format);
    rbf_particle_data d, one;
    size_t i, n;
    int k;
    const int lammps = strcmp(format, "lammps") == 0; /* types, no elements */
    o.radius_mode = lammps ? RBF_RADIUS_CONSTANT : RBF_RADIUS_COVALENT;
    o.field_mode = lammps ? RBF_FIELD_TYPE : RBF_FIELD_ELEMENT;
    read_ok(path, &o, &one);
    memcpy(o.replicate, r, sizeof o.replicate);
    read_ok(path, &o, &d);
    check_positions(f, &d, m, path);
    n = one.n;
    assert_int_equal(d.n, n * r[0] * r[1] * r[2]);
    assert_true(lammps || d.radius);
    for (i = 0; i < d.n; i++) {
        assert_true(!d.radius || d.radius[i] == one.radius[i % n]);
        assert_int_equal(d.field ? d.field[i] : 0, one.field ? one.field[i % n] : 0);
    }
    for (k = 0; k < 9; k++)
        assert_true(close_to(d.cell[k / 3][k % 3], one.cell[k / 3][k % 3] * r[k / 3]));
    rbf_particle_data_free(&one);
    rbf_particle_data_free(&d);
}

static void against_ase_and_mdanalysis(void **state)
{
    FILE *f = fopen(truth_path, "r");
    char word[16], path[1024], format[32], by[16];
    int cells = 0, nocells = 0, wraps = 0, repeats = 0;
    (void)state;
    assert_non_null(f);
    while (fscanf(f, " %15s", word) == 1) {
        if (word[0] == '#') {
            char line[512];
            assert_non_null(fgets(line, sizeof line, f));
            continue;
        }
        assert_int_equal(fscanf(f, " %1023s %31s", path, format), 2);
        if (strcmp(word, "cell") == 0 || strcmp(word, "nocell") == 0) {
            assert_int_equal(fscanf(f, " %15s", by), 1);
            if (word[0] == 'c')
                check_cell(f, path, format, by), cells++;
            else
                check_nocell(path, format), nocells++;
        } else if (strcmp(word, "wrap") == 0) {
            size_t n;
            assert_int_equal(fscanf(f, " %zu", &n), 1);
            check_wrap(f, path, format, n);
            wraps++;
        } else {
            unsigned r[3];
            size_t m;
            assert_string_equal(word, "repeat");
            assert_int_equal(fscanf(f, " %u %u %u %zu", &r[0], &r[1], &r[2], &m), 4);
            check_repeat(f, path, format, r, m);
            repeats++;
        }
    }
    fclose(f);
    print_message("%d cells, %d without, %d wraps, %d repeats as ASE / MDAnalysis read them\n",
                  cells, nocells, wraps, repeats);
    assert_true(cells >= 10 && nocells >= 3 && wraps >= 4 && repeats >= 4);
}

/* A cubic cell of side 10 and two particles, one outside it. */
static rbf_particle_data two_particles(void)
{
    static const char text[] = "2\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=species:S:1:pos:R:3\n"
                               "C 1 2 3\nO -1 12 25\n";
    rbf_particle_data d;
    rbf_io_error e;
    assert_int_equal(read_text(text, RBF_FORMAT_XYZ, NULL, &d, &e), RBF_OK);
    assert_int_equal(d.has_cell, 1);
    return d;
}

static void refusals_name_their_argument(void **state)
{
    static const unsigned zero[3] = {2, 0, 1}, big[3] = {1000, 1000, 1000};
    rbf_particle_data d = two_particles(), nocell;
    rbf_read_options o = rbf_read_options_default();
    rbf_io_error e;
    float before[6];
    (void)state;
    memcpy(before, d.xyz, sizeof before);
    assert_int_equal(rbf_particle_data_wrap(NULL, &e), RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(e.message, "data"));
    assert_int_equal(rbf_particle_data_replicate(&d, NULL, 100, &e), RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(e.message, "counts"));
    assert_int_equal(rbf_particle_data_replicate(&d, zero, 100, &e), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, "counts[1] is 0"));
    assert_int_equal(rbf_particle_data_replicate(&d, big, 1000, &e), RBF_IO_ERR_TOO_LARGE);
    assert_non_null(strstr(e.message, "max_particles"));
    assert_int_equal(d.n, 2);
    d.cell[2][0] = 10.0, d.cell[2][2] = 0.0; /* c along a: no volume */
    assert_int_equal(rbf_particle_data_wrap(&d, &e), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, "zero volume"));
    assert_memory_equal(before, d.xyz, sizeof before);
    rbf_particle_data_free(&d);
    /* a file without a cell, through the read options: the message names them */
    o.wrap = 1;
    assert_int_equal(read_text("1\n\nC 0 0 0\n", RBF_FORMAT_XYZ, &o, &nocell, &e),
                     RBF_IO_ERR_MISSING);
    assert_non_null(strstr(e.message, "--wrap"));
    assert_int_equal(nocell.n, 0);
    o.wrap = 0;
    o.replicate[2] = 2;
    assert_int_equal(read_text("1\n\nC 0 0 0\n", RBF_FORMAT_XYZ, &o, &nocell, &e),
                     RBF_IO_ERR_MISSING);
    assert_non_null(strstr(e.message, "--replicate"));
    assert_non_null(strstr(e.message, "has none"));
}

/* Hand-computed: wrap moves (-1, 12, 25) by (+10, -10, -20); images of a 1,1,2 replicate. */
static void closed_form(void **state)
{
    static const unsigned r[3] = {1, 1, 2};
    rbf_particle_data d = two_particles();
    rbf_io_error e;
    (void)state;
    assert_int_equal(rbf_particle_data_wrap(&d, &e), RBF_OK);
    assert_true(d.xyz[3] == 9.0f && d.xyz[4] == 2.0f && d.xyz[5] == 5.0f);
    assert_true(d.xyz[0] == 1.0f && d.xyz[1] == 2.0f && d.xyz[2] == 3.0f);
    assert_int_equal(rbf_particle_data_replicate(&d, r, 100, &e), RBF_OK);
    assert_int_equal(d.n, 4);
    assert_true(d.xyz[8] == 13.0f && d.xyz[11] == 15.0f && d.xyz[6] == 1.0f);
    assert_true(d.cell[2][2] == 20.0 && d.cell[0][0] == 10.0);
    rbf_particle_data_free(&d);
}

/* Box lines the readers refuse or read as none. */
static void malformed_cells(void **state)
{
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    expect_fail("1\nLattice=\"1 2 3\" \nC 0 0 0\n", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_PARSE, 2,
                "Lattice=");
    expect_fail("1\nLattice=1 \nC 0 0 0\n", RBF_FORMAT_XYZ, NULL, RBF_IO_ERR_PARSE, 2,
                "Lattice=");
    /* a CRYST1 whose numbers do not parse is no cell (MDAnalysis warns and keeps none) */
    assert_int_equal(read_text("CRYST1   abc      10.000   10.000  90.00  90.00  90.00 P 1\n"
                               "ATOM      1  C   MOL     1       1.000   2.000   3.000\n",
                               RBF_FORMAT_PDB, NULL, &d, &e), RBF_OK);
    assert_int_equal(d.has_cell, 0);
    rbf_particle_data_free(&d);
}

/* A CRYST1 at the top of a multi-model PDB is every model's cell, read directly
 * or through a trajectory that seeks to the model. */
static void pdb_header_cell_for_every_model(void **state)
{
    static const char text[] =
        "CRYST1   20.000   30.000   40.000  90.00  90.00 120.00 P 1           1\n"
        "MODEL        1\nATOM      1  C   MOL     1       1.000   2.000   3.000\nENDMDL\n"
        "MODEL        2\nATOM      1  C   MOL     1      41.000   2.000   3.000\nENDMDL\nEND\n";
    const char *p = write_tmp("models.pdb", text, strlen(text));
    rbf_read_options o = rbf_read_options_default();
    rbf_trajectory *t;
    rbf_particle_data d;
    rbf_io_error e;
    unsigned frame;
    (void)state;
    o.wrap = 1;
    assert_int_equal(rbf_trajectory_open(p, &o, &t, &e), RBF_OK);
    assert_int_equal(rbf_trajectory_frames(t), 2);
    for (frame = 0; frame < 2; frame++) {
        int pass;
        for (pass = 0; pass < 2; pass++) { /* the trajectory, then a direct read */
            if (pass == 0) {
                assert_int_equal(rbf_trajectory_read(t, frame, &d, &e), RBF_OK);
            } else {
                o.frame = frame;
                read_ok(p, &o, &d);
            }
            assert_int_equal(d.has_cell, 1);
            assert_true(close_to(d.cell[1][0], -15.0) && close_to(d.cell[1][1], 30.0 * sqrt(0.75)));
            assert_true(close_to(d.xyz[0], 1.0)); /* 41 - 2 a */
            rbf_particle_data_free(&d);
        }
    }
    rbf_trajectory_close(t);
    unlink(p);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(against_ase_and_mdanalysis),
        cmocka_unit_test(refusals_name_their_argument),
        cmocka_unit_test(closed_form),
        cmocka_unit_test(malformed_cells),
        cmocka_unit_test(pdb_header_cell_for_every_model),
    };
    if (argc < 2) {
        fprintf(stderr, "usage: test_io_periodic cells.truth (tests/io/data/dump_cells.py)\n");
        return 2;
    }
    truth_path = argv[1];
    return cmocka_run_group_tests(tests, NULL, NULL);
}
