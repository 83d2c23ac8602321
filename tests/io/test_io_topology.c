/* A topology (PSF, PRMTOP) plus a coordinates-only trajectory (options.topology)
 * against what MDAnalysis reads from the same MDAnalysisTests files: every atom's
 * name, residue name and number, segment, element, type and charge and mass (as the
 * attribute), several frames' positions and cells, the frame count, and the atom
 * counts of selections. The truth is written at test time by
 * tests/io/data/dump_mda_topology.py (argv[1]); a trajectory format this build does
 * not read (NetCDF without libnetcdf) is said and skipped. */
#include "io_test.h"

#include "traj_truth.h"

static const char *truth_path;

typedef struct truth_atom {
    char name[16], resname[16], segid[16], element[8], type[16];
    long resid;
    double charge, mass;
} truth_atom;

/* "-" in the truth is an empty string here. */
static const char *dash(const char *s)
{
    return strcmp(s, "-") == 0 ? "" : s;
}

/* 0 for a NetCDF trajectory in a build without libnetcdf (the reader says so). */
static int readable(const char *traj)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_io_error err;
    size_t frames;
    return rbf_count_frames(traj, &o, &frames, &err) == RBF_OK ||
           !strstr(err.message, "reads no AMBER NetCDF");
}

/* Labels, the charge or mass attribute and elements of frame d against the truth. */
static void check_atoms(const rbf_particle_data *d, const truth_atom *a, size_t n, int mass,
                        const char *top)
{
    size_t i, wrong_z = 0;
    assert_non_null(d->labels);
    assert_non_null(d->attribute);
    for (i = 0; i < n; i++) {
        const rbf_atom_label *l = &d->labels[i];
        double want = mass ? a[i].mass : a[i].charge;
        if (strcmp(l->name, dash(a[i].name)) || strcmp(l->resname, dash(a[i].resname)) ||
            l->resid != a[i].resid || strcmp(l->segid, dash(a[i].segid)) || l->index != i)
            fail_msg("%s atom %zu: %s %s %d %s (index %u), truth %s %s %ld %s", top, i,
                     l->name, l->resname, (int)l->resid, l->segid, (unsigned)l->index,
                     a[i].name, a[i].resname, a[i].resid, a[i].segid);
        if (strcmp(rbf_element_symbol(l->z), a[i].element) != 0 && wrong_z++ < 5)
            print_message("%s atom %zu (%s in %s): element %s, MDAnalysis %s\n", top, i,
                          l->name, l->resname, rbf_element_symbol(l->z), a[i].element);
        /* numeric types (CHARMM, X-PLOR numbers) are kept as they are */
        if (a[i].type[0] >= '0' && a[i].type[0] <= '9' && l->type != (uint32_t)atol(a[i].type))
            fail_msg("%s atom %zu: type %u, truth %s", top, i, (unsigned)l->type, a[i].type);
        if (fabs(d->attribute[i] - want) > 1e-5 * (1.0 + fabs(want)))
            fail_msg("%s atom %zu: %s %.7g, truth %.7g", top, i, mass ? "mass" : "charge",
                     (double)d->attribute[i], want);
    }
    if (wrong_z)
        fail_msg("%s: %zu of %zu elements differ from MDAnalysis'", top, wrong_z, n);
}

static void check_case(FILE *f, const char *top, const char *traj, size_t n, size_t frames)
{
    truth_atom *a = (truth_atom *)calloc(n, sizeof *a);
    rbf_read_options o = rbf_read_options_default();
    rbf_trajectory *t = NULL;
    rbf_particle_data d;
    rbf_io_error err;
    char word[64], text[256];
    size_t i, k, frame, count;
    int run = readable(traj);
    assert_non_null(a);
    for (i = 0; i < n; i++)
        assert_int_equal(fscanf(f, " atom %15s %15s %ld %15s %7s %15s %lf %lf", a[i].name,
                                a[i].resname, &a[i].resid, a[i].segid, a[i].element,
                                a[i].type, &a[i].charge, &a[i].mass), 8);
    if (!run)
        print_message("%s: skipped (this build reads no NetCDF)\n", traj);
    o.topology = top;
    o.keep_labels = 1;
    o.field_mode = RBF_FIELD_ELEMENT;
    o.attribute_column = "charge";
    if (run) {
        if (rbf_trajectory_open(traj, &o, &t, &err) != RBF_OK)
            fail_msg("%s + %s: %s: %s", top, traj, err.file, err.message);
        assert_int_equal(rbf_trajectory_frames(t), frames);
        assert_int_equal(rbf_trajectory_read(t, 0, &d, &err), RBF_OK);
        check_atoms(&d, a, n, 0, top);
        rbf_particle_data_free(&d);
        o.attribute_column = "mass";
        o.frame = (unsigned)(frames - 1);
        if (rbf_read_particles(traj, &o, &d, &err) != RBF_OK)
            fail_msg("%s: %s", err.file, err.message);
        check_atoms(&d, a, n, 1, top);
        rbf_particle_data_free(&d);
        o.attribute_column = NULL;
    }
    while (fscanf(f, " %63s", word) == 1 && strcmp(word, "end") != 0) {
        if (strcmp(word, "select") == 0) {
            assert_int_equal(fscanf(f, "%zu %255[^\n]", &count, text), 2);
            if (!run)
                continue;
            o.select = text;
            o.frame = 0;
            {
                rbf_status st = rbf_read_particles(traj, &o, &d, &err);
                if (count == 0) {
                    assert_int_equal(st, RBF_IO_ERR_SELECTION);
                } else {
                    if (st != RBF_OK)
                        fail_msg("select '%s': %s", text, err.message);
                    if (d.n != count)
                        fail_msg("%s select '%s': %zu atoms, MDAnalysis %zu", top, text, d.n,
                                 count);
                    rbf_particle_data_free(&d);
                }
            }
            o.select = NULL;
            continue;
        }
        assert_string_equal(word, "frame");
        {
            double dims[6] = {0};
            int has_cell;
            assert_int_equal(fscanf(f, "%zu %63s", &frame, word), 2);
            has_cell = strcmp(word, "cell") == 0;
            for (k = 0; has_cell && k < 6; k++)
                assert_int_equal(fscanf(f, "%lf", &dims[k]), 1);
            if (!run) {
                for (i = 0; i < 3 * n; i++)
                    assert_int_equal(fscanf(f, "%lf", &dims[0]), 1);
                continue;
            }
            assert_int_equal(rbf_trajectory_read(t, frame, &d, &err), RBF_OK);
            check_frame(&d, f, traj, frame, n, has_cell, dims, 2e-5);
            rbf_particle_data_free(&d);
        }
    }
    rbf_trajectory_close(t);
    free(a);
}

static void test_against_mdanalysis(void **state)
{
    FILE *f = fopen(truth_path, "r");
    char top[512], traj[512], line[256];
    size_t n, frames;
    int cases = 0;
    (void)state;
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f)); /* the comment */
    while (fscanf(f, " case %511s %511s atoms %zu frames %zu", top, traj, &n, &frames) == 4) {
        check_case(f, top, traj, n, frames);
        cases++;
    }
    assert_true(feof(f));
    fclose(f);
    assert_true(cases >= 4);
}

/* A topology and a trajectory of other atom counts: an error naming both and both counts. */
static void test_count_mismatch(void **state)
{
    FILE *f = fopen(truth_path, "r");
    char psf[512], dcd[512], line[256];
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error err;
    rbf_trajectory *t;
    (void)state;
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    assert_int_equal(fscanf(f, " case %511s", psf), 1);
    fclose(f);
    /* bala.dcd (2661 atoms) sits beside the truth file */
    snprintf(dcd, sizeof dcd, "%.*s/bala.dcd", (int)(strrchr(truth_path, '/') - truth_path),
             truth_path);
    o.topology = psf;
    assert_int_equal(rbf_read_particles(dcd, &o, &d, &err), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(err.message, "adk.psf has 3341 atoms"));
    assert_non_null(strstr(err.message, "bala.dcd has 2661"));
    assert_null(d.xyz);
    assert_int_equal(rbf_trajectory_open(dcd, &o, &t, &err), RBF_OK);
    assert_int_equal(rbf_trajectory_read(t, 1, &d, &err), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(err.message, "3341"));
    rbf_trajectory_close(t);
    /* a topology that is not one: the message says which file and what */
    o.topology = dcd;
    assert_int_equal(rbf_read_particles(dcd, &o, &d, &err), RBF_IO_ERR_ENCODING);
    assert_string_equal(err.file, dcd);
    print_message("%s\n", err.message);
    assert_true(strncmp(err.message, "topology: ", 10) == 0);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_against_mdanalysis),
        cmocka_unit_test(test_count_mismatch),
    };
    if (argc < 2) {
        fprintf(stderr, "usage: %s TRUTH (written by dump_mda_topology.py)\n", argv[0]);
        return 2;
    }
    truth_path = argv[1];
    return cmocka_run_group_tests(tests, NULL, NULL);
}
