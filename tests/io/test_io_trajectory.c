/* Trajectories and compressed inputs. Every sample (written by make_trajectories.py
 * with ASE, h5py, gzip and bzip2) holds the ASE water molecule moved by
 * (0.5 k, 0, 0) in frame k: each frame read is checked against that rule. */
#include "io_test.h"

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
        cmocka_unit_test(broken_compressed)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
