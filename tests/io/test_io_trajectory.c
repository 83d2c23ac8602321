/* Trajectories and compressed inputs. Every sample (written by make_trajectories.py
 * with ASE, h5py, gzip and bzip2) holds the ASE water molecule moved by
 * (0.5 k, 0, 0) in frame k: each frame read is checked against that rule. */
#define _POSIX_C_SOURCE 200809L /* mkfifo, alarm */
#include "io_test.h"

#include <sys/stat.h>

static const double water[3][3] = {
    {0.0, 0.0, 0.119262}, {0.0, 0.763239, -0.477047}, {0.0, -0.763239, -0.477047}};

/* Frame k of a trajectory is the water moved by 0.5 k along x (to the file's
 * printed precision: PDB 3 decimals). */
static void assert_water_frame(const rbf_particle_data *d, size_t k, double tol)
{
    size_t i, c;
    assert_int_equal(d->n, 3);
    for (i = 0; i < 3; i++)
        for (c = 0; c < 3; c++)
            assert_float_equal(d->xyz[3 * i + c], water[i][c] + (c == 0 ? 0.5 * (double)k : 0.0),
                               tol);
}

static void frames_of(const char *name, size_t expect, double tol)
{
    char path[512];
    rbf_trajectory *t;
    rbf_particle_data d;
    rbf_io_error e;
    char msg[600];
    size_t k, n = 0;
    snprintf(path, sizeof path, "%s/%s", IO_TEST_DATA, name);
    if (rbf_trajectory_open(path, NULL, &t, &e) != RBF_OK)
        fail_msg("%s", rbf_io_error_format(&e, msg, sizeof msg));
    assert_int_equal(rbf_trajectory_frames(t), expect);
    /* Out of order on purpose: each read must stand on its own. */
    for (k = expect; k-- > 0;) {
        if (rbf_trajectory_read(t, k, &d, &e) != RBF_OK)
            fail_msg("%s frame %zu: %s", name, k, rbf_io_error_format(&e, msg, sizeof msg));
        assert_water_frame(&d, k, tol);
        rbf_particle_data_free(&d);
    }
    assert_int_equal(rbf_trajectory_read(t, expect, &d, &e), RBF_IO_ERR_MISSING);
    assert_non_null(strstr(e.message, "frames count from 0"));
    assert_null(d.xyz);
    rbf_trajectory_close(t);
    assert_int_equal(rbf_count_frames(path, NULL, &n, &e), RBF_OK);
    assert_int_equal(n, expect);
}

static void xyz_frames(void **state)
{
    (void)state;
    frames_of("traj.extxyz", 4, 1e-6);
    frames_of("traj.extxyz.gz", 4, 1e-6);
    frames_of("traj.extxyz.bz2", 4, 1e-6);
}

static void pdb_models(void **state)
{
    (void)state;
    frames_of("traj.pdb", 4, 5e-4);
    frames_of("traj.pdb.gz", 4, 5e-4);
    frames_of("traj.pdb.bz2", 4, 5e-4);
}

static void lammps_timesteps(void **state)
{
    (void)state;
    frames_of("traj.lammpstrj", 4, 1e-6);
    frames_of("traj.lammpstrj.gz", 4, 1e-6);
    frames_of("traj.lammpstrj.bz2", 4, 1e-6);
}

static void hdf5_series(void **state)
{
    rbf_trajectory *t;
    rbf_io_error e;
    (void)state;
    frames_of("snap_000.h5", 3, 0);
    /* Starting in the middle: the series runs from there. */
    assert_int_equal(rbf_trajectory_open(IO_TEST_DATA "/snap_001.h5", NULL, &t, &e), RBF_OK);
    assert_int_equal(rbf_trajectory_frames(t), 2);
    assert_non_null(strstr(rbf_trajectory_frame_path(t, 1), "snap_002.h5"));
    assert_null(rbf_trajectory_frame_path(t, 2));
    rbf_trajectory_close(t);
}

/* A single-frame file is a one-frame trajectory; errors of a frame name its line. */
static void single_frames_and_errors(void **state)
{
    static const char two[] = "1\nc\nH 0 0 0\n1\nc\nH 1 zero 0\n";
    rbf_trajectory *t;
    rbf_particle_data d;
    rbf_io_error e;
    size_t n;
    const char *p = write_tmp("two.xyz", two, sizeof two - 1);
    (void)state;
    assert_int_equal(rbf_count_frames(IO_TEST_DATA "/si8.xyz", NULL, &n, &e), RBF_OK);
    assert_int_equal(n, 1);
    assert_int_equal(rbf_count_frames(IO_TEST_DATA "/points16.npy", NULL, &n, &e), RBF_OK);
    assert_int_equal(n, 1);
    assert_int_equal(rbf_trajectory_open(p, NULL, &t, &e), RBF_OK);
    assert_int_equal(rbf_trajectory_frames(t), 2);
    assert_int_equal(rbf_trajectory_read(t, 0, &d, &e), RBF_OK);
    rbf_particle_data_free(&d);
    assert_int_equal(rbf_trajectory_read(t, 1, &d, &e), RBF_IO_ERR_PARSE);
    assert_int_equal(e.line, 6); /* the line in the file, not in the frame */
    rbf_trajectory_close(t);
    remove(p);
    assert_int_equal(rbf_trajectory_open("/tmp", NULL, &t, &e), RBF_IO_ERR_OPEN);
    assert_non_null(strstr(e.message, "is a directory"));
    assert_int_equal(rbf_read_particles("/tmp", NULL, &d, &e), RBF_IO_ERR_OPEN);
    assert_string_equal(e.file, "/tmp");
    assert_non_null(strstr(e.message, "is a directory"));
    assert_int_equal(rbf_trajectory_open(NULL, NULL, &t, &e), RBF_ERR_NULL_ARGUMENT);
    assert_int_equal(rbf_count_frames(IO_TEST_DATA "/si8.xyz", NULL, NULL, &e),
                     RBF_ERR_NULL_ARGUMENT);
    rbf_trajectory_close(NULL);
}

/* The last occurrence of needle in text (the head of the last frame). */
static size_t last_at(const char *text, const char *needle)
{
    const char *p = text, *last = NULL;
    while ((p = strstr(p, needle)) != NULL)
        last = p++;
    assert_non_null(last);
    return (size_t)(last - text);
}

/* A written trajectory cut at byte `at`, inside its last frame, opens with the
 * `keep` complete frames before it (each still the water rule) and says so. */
static void expect_cut(const char *name, const char *text, size_t at, size_t keep, double tol)
{
    char said[64];
    const char *p = write_tmp(name, text, at);
    rbf_trajectory *t;
    rbf_particle_data d;
    rbf_io_error e;
    char msg[600];
    size_t k;
    if (rbf_trajectory_open(p, NULL, &t, &e) != RBF_OK)
        fail_msg("%s cut at %zu: %s", name, at, rbf_io_error_format(&e, msg, sizeof msg));
    if (rbf_trajectory_frames(t) != keep)
        fail_msg("%s cut at %zu: %zu frames", name, at, rbf_trajectory_frames(t));
    snprintf(said, sizeof said, "kept the %zu complete frames", keep);
    if (!rbf_trajectory_warning(t) || !strstr(rbf_trajectory_warning(t), said))
        fail_msg("%s cut at %zu: warning '%s'", name, at,
                 rbf_trajectory_warning(t) ? rbf_trajectory_warning(t) : "(none)");
    for (k = 0; k < keep; k++) {
        assert_int_equal(rbf_trajectory_read(t, k, &d, &e), RBF_OK);
        assert_water_frame(&d, k, tol);
        rbf_particle_data_free(&d);
    }
    rbf_trajectory_close(t);
    remove(p);
}

/* Byte offset just after the k-th newline at or after `from` (a cut at a line
 * boundary, which a row count cannot see as a cut). */
static size_t after_lines(const char *text, size_t from, int k)
{
    const char *p = text + from;
    while (k-- > 0 && (p = strchr(p, '\n')) != NULL)
        p++;
    assert_non_null(p);
    return (size_t)(p - text);
}

/* A trajectory cut inside its last frame (a killed simulation) keeps the frames
 * before it: cuts in the frame's first line, its header, a row (inside it and
 * at its end) and its last number's column; an intact file has no warning.
 * PDB: a model without its ENDMDL is cut; GRO: a frame without its box line. */
static void cut_last_frame(void **state)
{
    static const char *const names[4] = {"traj.extxyz", "traj.lammpstrj", "traj.pdb",
                                         "traj.gro"};
    static const char *const heads[4] = {"\n3\nProperties", "ITEM: TIMESTEP", "MODEL",
                                         "Written by"};
    /* printed precision: xyz/lammps 6+ decimals, PDB 3 (angstrom), GRO 3 (nm) */
    static const double tols[4] = {1e-6, 1e-6, 5e-4, 5e-3};
    static const size_t frames[4] = {4, 4, 4, 3}; /* make_trajectories.py, make_gro_lammps_data.py */
    (void)state;
    for (int f = 0; f < 4; f++) {
        size_t n, head;
        char *text = (char *)slurp(names[f], &n);
        char out[32], intact[512];
        rbf_trajectory *t;
        rbf_io_error e;
        head = last_at(text, heads[f]) + (f == 0 ? 1 : 0);
        snprintf(out, sizeof out, "cut.%s", strchr(names[f], '.') + 1);
        expect_cut(out, text, head + 1, frames[f] - 1, tols[f]);
        expect_cut(out, text, head + 40, frames[f] - 1, tols[f]);
        expect_cut(out, text, (head + n) / 2, frames[f] - 1, tols[f]);
        expect_cut(out, text, n - 12, frames[f] - 1, tols[f]); /* the last row without its z column */
        expect_cut(out, text, after_lines(text, head, 2), frames[f] - 1, tols[f]); /* at a line's end */
        expect_cut(out, text, after_lines(text, head, 3), frames[f] - 1, tols[f]);
        snprintf(intact, sizeof intact, "%s/%s", IO_TEST_DATA, names[f]);
        assert_int_equal(rbf_trajectory_open(intact, NULL, &t, &e), RBF_OK);
        assert_int_equal(rbf_trajectory_frames(t), frames[f]);
        assert_null(rbf_trajectory_warning(t));
        rbf_trajectory_close(t);
        free(text);
    }
    assert_null(rbf_trajectory_warning(NULL));
}

/* A FIFO is refused at once, not waited on (alarm: a hang fails the test). */
static void fifo_refused(void **state)
{
    const char *p = tmp_path("pipe.xyz");
    rbf_particle_data d;
    rbf_trajectory *t;
    rbf_io_error e;
    (void)state;
    remove(p);
    assert_int_equal(mkfifo(p, 0600), 0);
    alarm(10);
    assert_int_equal(rbf_read_particles(p, NULL, &d, &e), RBF_IO_ERR_OPEN);
    assert_non_null(strstr(e.message, "FIFO"));
    assert_string_equal(e.file, p);
    assert_int_equal(rbf_trajectory_open(p, NULL, &t, &e), RBF_IO_ERR_OPEN);
    assert_non_null(strstr(e.message, "FIFO"));
    assert_null(rbf_io_open_regular(p, &e));
    assert_int_equal(e.status, RBF_IO_ERR_OPEN);
    alarm(0);
    remove(p);
    assert_null(rbf_io_open_regular(NULL, &e));
    assert_int_equal(e.status, RBF_ERR_NULL_ARGUMENT);
    assert_null(rbf_io_open_regular(IO_TEST_DATA "/si8.xyz", NULL));
    assert_int_equal(rbf_read_particles("/dev/null", NULL, &d, &e), RBF_IO_ERR_OPEN);
    assert_non_null(strstr(e.message, "device"));
}

/* Compressed files read exactly as the plain ones (gzip and bzip2 wrote them). */
static void compressed_equals_plain(void **state)
{
    static const char *const names[] = {"si8.xyz.gz", "si8.xyz.bz2"};
    rbf_particle_data plain, z;
    rbf_io_error e;
    size_t i;
    (void)state;
    assert_int_equal(rbf_read_particles(IO_TEST_DATA "/si8.xyz", NULL, &plain, &e), RBF_OK);
    for (i = 0; i < 2; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/%s", IO_TEST_DATA, names[i]);
        assert_int_equal(rbf_format_from_path(path), RBF_FORMAT_XYZ);
        assert_int_equal(rbf_read_particles(path, NULL, &z, &e), RBF_OK);
        assert_int_equal(z.n, plain.n);
        assert_memory_equal(z.xyz, plain.xyz, 3 * plain.n * sizeof(float));
        assert_memory_equal(z.radius, plain.radius, plain.n * sizeof(float));
        rbf_particle_data_free(&z);
    }
    rbf_particle_data_free(&plain);
}

/* Truncated and corrupt compressed data are errors that say so. */
static void broken_compressed(void **state)
{
    unsigned char buf[4096];
    FILE *f = fopen(IO_TEST_DATA "/traj.extxyz.gz", "rb");
    size_t n, frames;
    const char *p;
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    assert_non_null(f);
    n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    o.format = RBF_FORMAT_XYZ;
    o.frame = 3;
    assert_int_equal(rbf_read_particles_mem(buf, n / 2, "cut.gz", &o, &d, &e), RBF_IO_ERR_FORMAT);
    assert_non_null(strstr(e.message, "gzip data ends early"));
    /* A wrong CRC in the trailer: found when the whole stream is read (frame index). */
    buf[n - 8] ^= 0xff;
    p = write_tmp("bad.extxyz.gz", buf, n);
    assert_int_equal(rbf_count_frames(p, NULL, &frames, &e), RBF_IO_ERR_FORMAT);
    assert_non_null(strstr(e.message, "corrupt gzip data"));
    remove(p);
    assert_null(d.xyz);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(xyz_frames),       cmocka_unit_test(pdb_models),
        cmocka_unit_test(lammps_timesteps), cmocka_unit_test(hdf5_series),
        cmocka_unit_test(single_frames_and_errors), cmocka_unit_test(compressed_equals_plain),
        cmocka_unit_test(broken_compressed), cmocka_unit_test(cut_last_frame),
        cmocka_unit_test(fifo_refused)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
