/* Multi-file snapshots (snap_004.0.hdf5 ... snap_004.2.hdf5) written with h5py by
 * tests/io/data/write_snapshot_pieces.py into argv[1], with h5py's concatenation of
 * the pieces (truth.txt): read from any piece or the stem, positions, masses and an
 * attribute equal that concatenation (the floats HDF5 converts them to, and the
 * doubles themselves with positions_double), radii equal the one-file snapshot's,
 * a piece without the part type is skipped, the series of such snapshots is a
 * trajectory, and a missing piece, a renamed piece and a lying NumPart_Total are
 * refused by name. */
#include "io_test.h"

static const char *dir;

typedef struct truth_rows {
    size_t n;
    double (*row)[6]; /* x y z h m vy */
} truth_rows;

static const char *in_dir(const char *name)
{
    static char buf[4][1024];
    static int next;
    char *p = buf[next++ & 3];
    snprintf(p, 1024, "%s/%s", dir, name);
    return p;
}

static truth_rows truth(const char *snapshot, int type)
{
    FILE *f = fopen(in_dir("truth.txt"), "r");
    char snap[64];
    int t;
    size_t n, i, k;
    truth_rows r = {0, NULL};
    assert_non_null(f);
    while (fscanf(f, " snapshot %63s type %d n %zu", snap, &t, &n) == 3) {
        int want = strcmp(snap, snapshot) == 0 && t == type;
        double v;
        if (want)
            assert_non_null(r.row = (double(*)[6])calloc(n, sizeof *r.row));
        for (i = 0; i < n; i++)
            for (k = 0; k < 6; k++) {
                assert_int_equal(fscanf(f, "%lf", &v), 1);
                if (want)
                    r.row[i][k] = v;
            }
        if (want) {
            r.n = n;
            break;
        }
    }
    fclose(f);
    assert_non_null(r.row);
    return r;
}

/* Positions, values (masses) and the attribute (vy) of d against the truth. */
static void check_rows(const rbf_particle_data *d, const truth_rows *t, int attribute)
{
    size_t i, k;
    assert_int_equal(d->n, t->n);
    for (i = 0; i < t->n; i++) {
        for (k = 0; k < 3; k++)
            if (d->xyz ? d->xyz[3 * i + k] != (float)t->row[i][k]
                       : d->xyz64[3 * i + k] != t->row[i][k])
                fail_msg("particle %zu coordinate %zu: %.9g, h5py %.17g", i, k,
                         d->xyz ? (double)d->xyz[3 * i + k] : d->xyz64[3 * i + k],
                         t->row[i][k]);
        if ((d->value ? d->value[i] : d->const_value) != (float)t->row[i][4])
            fail_msg("particle %zu: mass %.9g, h5py %.9g", i,
                     (double)(d->value ? d->value[i] : d->const_value), t->row[i][4]);
        if (attribute && d->attribute[i] != (float)t->row[i][5])
            fail_msg("particle %zu: vy %.9g, h5py %.9g", i, (double)d->attribute[i],
                     t->row[i][5]);
    }
}

static void test_every_name_reads_every_piece(void **state)
{
    static const char *const names[] = {"snap_004.0.hdf5", "snap_004.1.hdf5",
                                        "snap_004.2.hdf5", "snap_004"};
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d, one;
    rbf_io_error e;
    truth_rows t = truth("snap_004", 0);
    size_t k, i;
    (void)state;
    o.value_mode = RBF_VALUE_MASS;
    o.attribute_column = "Velocities[1]";
    if (rbf_read_particles(in_dir("single_004.hdf5"), &o, &one, &e) != RBF_OK)
        fail_msg("%s", e.message);
    check_rows(&one, &t, 1);
    assert_non_null(one.radius);
    for (k = 0; k < sizeof names / sizeof names[0]; k++) {
        if (rbf_read_particles(in_dir(names[k]), &o, &d, &e) != RBF_OK)
            fail_msg("%s: %s", names[k], e.message);
        check_rows(&d, &t, 1);
        for (i = 0; i < d.n; i++) /* smoothing lengths times the GADGET factor */
            assert_true(d.radius[i] == one.radius[i]);
        rbf_particle_data_free(&d);
    }
    rbf_particle_data_free(&one);
    o.positions_double = 1; /* the doubles as written */
    assert_int_equal(rbf_read_particles(in_dir("snap_004.2.hdf5"), &o, &d, &e), RBF_OK);
    assert_null(d.xyz);
    check_rows(&d, &t, 1);
    rbf_particle_data_free(&d);
    free(t.row);
}

/* Dark matter: piece 1 has none (and no PartType1 group); masses from MassTable. */
static void test_part_type_missing_from_a_piece(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    truth_rows t = truth("snap_004", 1);
    (void)state;
    o.hdf5_part_type = 1;
    o.value_mode = RBF_VALUE_MASS;
    if (rbf_read_particles(in_dir("snap_004.1.hdf5"), &o, &d, &e) != RBF_OK)
        fail_msg("%s", e.message);
    assert_int_equal(d.n, 5);
    check_rows(&d, &t, 0);
    assert_null(d.radius); /* no smoothing lengths: the constant radius */
    assert_float_near(d.const_radius, 1.0, 0);
    rbf_particle_data_free(&d);
    free(t.row);
}

static void test_series_of_multi_file_snapshots(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_trajectory *tr;
    rbf_particle_data d;
    rbf_io_error e;
    truth_rows t = truth("snap_005", 0);
    (void)state;
    o.value_mode = RBF_VALUE_MASS;
    assert_int_equal(rbf_trajectory_open(in_dir("snap_004"), &o, &tr, &e), RBF_OK);
    assert_int_equal(rbf_trajectory_frames(tr), 2);
    assert_int_equal(rbf_trajectory_read(tr, 1, &d, &e), RBF_OK);
    check_rows(&d, &t, 0);
    rbf_particle_data_free(&d);
    rbf_trajectory_close(tr);
    free(t.row);
}

static void copy_file(const char *from, const char *to)
{
    FILE *a = fopen(from, "rb"), *b = fopen(to, "wb");
    char buf[4096];
    size_t n;
    assert_non_null(a);
    assert_non_null(b);
    while ((n = fread(buf, 1, sizeof buf, a)) > 0)
        assert_int_equal(fwrite(buf, 1, n, b), n);
    fclose(a);
    fclose(b);
}

static void test_refusals(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    const char *p0 = tmp_path("cut_004.0.hdf5"), *p1 = tmp_path("cut_004.1.hdf5");
    const char *renamed = tmp_path("renamed.hdf5");
    (void)state;
    copy_file(in_dir("snap_004.0.hdf5"), p0);
    copy_file(in_dir("snap_004.1.hdf5"), p1);
    copy_file(in_dir("snap_004.1.hdf5"), renamed);
    assert_int_equal(rbf_read_particles(p1, &o, &d, &e), RBF_IO_ERR_OPEN);
    print_message("%s\n", e.message);
    assert_non_null(strstr(e.message, "missing piece"));
    assert_non_null(strstr(e.message, "cut_004.2.hdf5"));
    assert_non_null(strstr(e.message, "3 files"));
    assert_null(d.xyz);
    assert_int_equal(rbf_read_particles(renamed, &o, &d, &e), RBF_IO_ERR_FORMAT);
    assert_non_null(strstr(e.message, "not STEM.K.hdf5"));
    assert_int_equal(rbf_read_particles(in_dir("lying_004.1.hdf5"), &o, &d, &e),
                     RBF_ERR_SIZE_MISMATCH);
    assert_non_null(strstr(e.message, "hold 12 particles of part type 0, the Header's "
                                      "NumPart_Total says 13"));
    assert_null(d.xyz);
    /* a range of one piece is not that range of the snapshot: refused, for the
     * count too (a one-file snapshot is read by range, io_range) */
    {
        size_t n = 0;
        assert_int_equal(rbf_read_range(in_dir("snap_004.1.hdf5"), &o, 0, 1, &d, &e),
                         RBF_IO_ERR_FORMAT);
        assert_non_null(strstr(e.message, "in 3 files is not read by range"));
        assert_int_equal(rbf_read_count(in_dir("snap_004.0.hdf5"), &o, &n, &e),
                         RBF_IO_ERR_FORMAT);
        assert_int_equal(rbf_read_count(in_dir("single_004.hdf5"), &o, &n, &e), RBF_OK);
        assert_int_equal(n, 12);
    }
    unlink(p0);
    unlink(p1);
    unlink(renamed);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_name_reads_every_piece),
        cmocka_unit_test(test_part_type_missing_from_a_piece),
        cmocka_unit_test(test_series_of_multi_file_snapshots),
        cmocka_unit_test(test_refusals),
    };
    if (argc < 2) {
        fprintf(stderr, "usage: %s DIR (written by write_snapshot_pieces.py)\n", argv[0]);
        return 2;
    }
    dir = argv[1];
    return cmocka_run_group_tests(tests, NULL, NULL);
}
