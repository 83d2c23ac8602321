/* rbf_read_range and rbf_read_count against rbf_read_particles of the same file:
 * for .rbfp (every flag), .npy (float32 and float64, radii and values side files,
 * positions in double) and HDF5 snapshots (Coordinates, SmoothingLength, Masses,
 * Density, MassTable, an attribute component, cell radii), the concatenation of
 * K = 1, 2, 3, 7 uneven ranges equals the whole read bit for bit; ranges past the
 * end are refused naming first and count; count 0 works; formats, options and
 * arguments a range cannot serve are refused by name. */
#include "io_test.h"

#include <hdf5.h>

#define N 101

/* Deterministic numbers of every magnitude (not round: bits must survive). */
static double num(unsigned k)
{
    unsigned long long x = 6364136223846793005ull * (k + 1) + 1442695040888963407ull;
    return (double)(x >> 11) / 9007199254740992.0 * 20.0 - 10.0 + 1e-3 * k;
}

static void put_u32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v;
    p[1] = (unsigned char)(v >> 8);
    p[2] = (unsigned char)(v >> 16);
    p[3] = (unsigned char)(v >> 24);
}

static void put_f32(unsigned char *p, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    put_u32(p, u);
}

/* An .rbfp of N particles with the given flags (radius 1, value 2, field 4), 3 fields. */
static const char *make_rbfp(const char *name, uint32_t flags)
{
    static unsigned char b[32 + N * 24];
    unsigned char *p = b + 32;
    unsigned i;
    memcpy(b, "RBFP", 4);
    put_u32(b + 4, 1);
    put_u32(b + 8, N);
    put_u32(b + 12, 0);
    put_u32(b + 16, flags);
    put_u32(b + 20, 3);
    put_f32(b + 24, 0.5f);
    put_f32(b + 28, 2.0f);
    for (i = 0; i < 3 * N; ++i, p += 4)
        put_f32(p, (float)num(i));
    for (i = 0; (flags & 1) && i < N; ++i, p += 4)
        put_f32(p, 0.1f + (float)fabs(num(1000 + i)));
    for (i = 0; (flags & 2) && i < N; ++i, p += 4)
        put_f32(p, (float)num(2000 + i));
    for (i = 0; (flags & 4) && i < N; ++i, p += 4)
        put_u32(p, i % 3);
    return write_tmp(name, b, (size_t)(p - b));
}

/* An .npy the way numpy.save writes it (version 1). */
static const char *make_npy(const char *name, const char *descr, const char *shape,
                            const void *data, size_t bytes)
{
    static char buf[128 + N * 24];
    char dict[160];
    size_t len, hlen;
    snprintf(dict, sizeof dict, "{'descr': '%s', 'fortran_order': False, 'shape': %s, }", descr,
             shape);
    len = strlen(dict);
    hlen = ((10 + len + 1 + 63) / 64) * 64 - 10;
    memcpy(buf, "\x93NUMPY\x01\x00", 8);
    buf[8] = (char)(hlen & 0xff);
    buf[9] = (char)(hlen >> 8);
    memset(buf + 10, ' ', hlen);
    memcpy(buf + 10, dict, len);
    buf[10 + hlen - 1] = '\n';
    memcpy(buf + 10 + hlen, data, bytes);
    return write_tmp(name, buf, 10 + hlen + bytes);
}

static void put(hid_t g, const char *name, hid_t type, int rank, hsize_t cols, const void *data)
{
    hsize_t dims[2] = {N, cols};
    hid_t s = H5Screate_simple(rank, dims, NULL);
    hid_t d = H5Dcreate2(g, name, type, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    assert_true(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0);
    H5Dclose(d);
    H5Sclose(s);
}

/* A GADGET-like snapshot: PartType0 with double Coordinates, SmoothingLength,
 * Masses, Density (as (N, 1)), Velocities (N, 3); PartType1 with Coordinates only
 * (chunked) and its mass in MassTable. */
static const char *make_snapshot(const char *name)
{
    static double xyz[3 * N];
    static float hsml[N], mass[N], rho[N], vel[3 * N];
    const double table[6] = {0, 0.25, 0, 0, 0, 0};
    const char *p = tmp_path(name);
    hid_t f = H5Fcreate(p, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), g, s, a, dcpl, d;
    hsize_t six = 6, dims[2] = {N, 3}, chunk[2] = {7, 3};
    unsigned i;
    for (i = 0; i < 3 * N; ++i) {
        xyz[i] = 1e6 + num(i);
        vel[i] = (float)num(5000 + i);
    }
    for (i = 0; i < N; ++i) {
        hsml[i] = 0.2f + (float)fabs(num(1000 + i));
        mass[i] = 1.0f + (float)fabs(num(2000 + i));
        rho[i] = 0.5f + (float)fabs(num(3000 + i));
    }
    assert_true(f >= 0);
    g = H5Gcreate2(f, "Header", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    s = H5Screate_simple(1, &six, NULL);
    a = H5Acreate2(g, "MassTable", H5T_NATIVE_DOUBLE, s, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, table);
    H5Aclose(a);
    H5Sclose(s);
    H5Gclose(g);
    g = H5Gcreate2(f, "PartType0", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    put(g, "Coordinates", H5T_NATIVE_DOUBLE, 2, 3, xyz);
    put(g, "SmoothingLength", H5T_NATIVE_FLOAT, 1, 1, hsml);
    put(g, "Masses", H5T_NATIVE_FLOAT, 1, 1, mass);
    put(g, "Density", H5T_NATIVE_FLOAT, 2, 1, rho);
    put(g, "Velocities", H5T_NATIVE_FLOAT, 2, 3, vel);
    H5Gclose(g);
    g = H5Gcreate2(f, "PartType1", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    s = H5Screate_simple(2, dims, NULL);
    dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 2, chunk);
    d = H5Dcreate2(g, "Coordinates", H5T_NATIVE_DOUBLE, s, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    assert_true(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, xyz) >= 0);
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(s);
    H5Gclose(g);
    H5Fclose(f);
    return p;
}

/* Asserts that part has a's arrays at rows [at, at + part->n), bit for bit, and
 * the same fields and constants. */
static void expect_rows_of(const rbf_particle_data *a, const rbf_particle_data *part, size_t at)
{
    size_t n = part->n;
    uint32_t f;
    assert_true(at + n <= a->n);
    assert_int_equal(part->num_fields, a->num_fields);
    assert_int_equal(part->format, a->format);
    assert_memory_equal(&part->const_radius, &a->const_radius, sizeof a->const_radius);
    assert_memory_equal(&part->const_value, &a->const_value, sizeof a->const_value);
    for (f = 0; f < a->num_fields; ++f)
        assert_string_equal(part->field_names[f], a->field_names[f]);
#define SAME(member, per)                                                                    \
    do {                                                                                     \
        assert_int_equal(part->member == NULL, a->member == NULL);                           \
        if (a->member)                                                                       \
            assert_memory_equal(part->member, a->member + (per) * at,                        \
                                (per) * n * sizeof *a->member);                              \
    } while (0)
    SAME(xyz, 3);
    SAME(xyz64, 3);
    SAME(radius, 1);
    SAME(value, 1);
    SAME(field, 1);
    SAME(attribute, 1);
#undef SAME
}

/* The whole read, its count, then K uneven ranges (quadratic boundaries, so some
 * are empty for K = 7 of small files) that must tile it exactly. */
static void expect_ranges_tile(const char *path, const rbf_read_options *o)
{
    static const int ks[] = {1, 2, 3, 7};
    rbf_particle_data whole, part;
    rbf_io_error e;
    size_t count = 0, k;
    int t;
    assert_int_equal(rbf_read_particles(path, o, &whole, &e), RBF_OK);
    assert_int_equal(rbf_read_count(path, o, &count, &e), RBF_OK);
    assert_int_equal(count, whole.n);
    for (t = 0; t < 4; ++t) {
        size_t K = (size_t)ks[t], covered = 0;
        for (k = 0; k < K; ++k) {
            size_t lo = whole.n * k * k / (K * K), hi = whole.n * (k + 1) * (k + 1) / (K * K);
            rbf_status st = rbf_read_range(path, o, lo, hi - lo, &part, &e);
            if (st != RBF_OK)
                print_error("%s [%zu, %zu): %s\n", path, lo, hi, e.message);
            assert_int_equal(st, RBF_OK);
            assert_int_equal(part.n, hi - lo);
            if (part.n)
                expect_rows_of(&whole, &part, lo);
            else
                assert_null(part.xyz);
            covered += part.n;
            rbf_particle_data_free(&part);
        }
        assert_int_equal(covered, whole.n);
    }
    /* past the end: refused with an empty container, naming first and count */
    assert_int_equal(rbf_read_range(path, o, whole.n - 1, 2, &part, &e), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, "first = "));
    assert_non_null(strstr(e.message, "count = 2"));
    assert_int_equal(part.n, 0);
    assert_null(part.xyz);
    assert_int_equal(rbf_read_range(path, o, whole.n + 1, 0, &part, &e), RBF_ERR_BAD_PARAMETER);
    assert_int_equal(rbf_read_range(path, o, (size_t)-1, 2, &part, &e), RBF_ERR_BAD_PARAMETER);
    assert_int_equal(rbf_read_range(path, o, whole.n, 0, &part, &e), RBF_OK);
    assert_int_equal(part.n, 0);
    assert_null(part.xyz);
    rbf_particle_data_free(&whole);
}

static void rbfp_every_layout(void **state)
{
    uint32_t flags;
    (void)state;
    for (flags = 0; flags < 8; ++flags) {
        char name[32];
        snprintf(name, sizeof name, "range%u.rbfp", flags);
        expect_ranges_tile(make_rbfp(name, flags), NULL);
    }
}

static void npy_with_side_files(void **state)
{
    static float xyz[3 * N], radii[N], values[N];
    static double xyz64[3 * N];
    rbf_read_options o = rbf_read_options_default();
    const char *pos4, *pos8;
    unsigned i;
    (void)state;
    for (i = 0; i < 3 * N; ++i) {
        xyz[i] = (float)num(i);
        xyz64[i] = 1e7 + num(i);
    }
    for (i = 0; i < N; ++i) {
        radii[i] = 0.1f + (float)fabs(num(1000 + i));
        values[i] = (float)num(2000 + i);
    }
    pos4 = make_npy("range_f4.npy", "<f4", "(101, 3)", xyz, sizeof xyz);
    pos8 = make_npy("range_f8.npy", "<f8", "(101, 3)", xyz64, sizeof xyz64);
    expect_ranges_tile(pos4, NULL);
    expect_ranges_tile(pos8, NULL);
    o.npy_radii = make_npy("range_r.npy", "<f4", "(101,)", radii, sizeof radii);
    o.npy_values = make_npy("range_v.npy", "<f4", "(101,)", values, sizeof values);
    o.radius_mode = RBF_RADIUS_COLUMN;
    o.value_mode = RBF_VALUE_COLUMN;
    expect_ranges_tile(pos4, &o);
    o.positions_double = 1;
    expect_ranges_tile(pos8, &o);
    /* the repository's numpy-written files */
    o = rbf_read_options_default();
    o.npy_values = IO_TEST_DATA "/values16.npy";
    o.value_mode = RBF_VALUE_COLUMN;
    expect_ranges_tile(IO_TEST_DATA "/points16.npy", &o);
}

static void hdf5_every_dataset(void **state)
{
    static const rbf_value_mode modes[] = {RBF_VALUE_CONSTANT, RBF_VALUE_MASS, RBF_VALUE_DENSITY,
                                           RBF_VALUE_MASS_DENSITY};
    rbf_read_options o = rbf_read_options_default();
    const char *p = make_snapshot("range.hdf5");
    int m;
    (void)state;
    for (m = 0; m < 4; ++m) { /* smoothing radii; the values each mode reads */
        o.value_mode = modes[m];
        expect_ranges_tile(p, &o);
    }
    o.value_mode = RBF_VALUE_COLUMN;
    o.value_column = "Masses";
    o.attribute_column = "Velocities[1]";
    o.positions_double = 1;
    expect_ranges_tile(p, &o);
    o = rbf_read_options_default();
    o.attribute_column = "Masses";
    o.radius_mode = RBF_RADIUS_SMOOTHING;
    o.value_mode = RBF_VALUE_MASS;
    expect_ranges_tile(p, &o);
    /* a chunked dataset; masses from the Header's MassTable */
    o = rbf_read_options_default();
    o.hdf5_part_type = 1;
    o.value_mode = RBF_VALUE_MASS;
    expect_ranges_tile(p, &o);
    /* the repository's h5py-written snapshot, as rbfrender reads it (Density) */
    o = rbf_read_options_default();
    o.value_mode = RBF_VALUE_DENSITY;
    expect_ranges_tile(IO_TEST_DATA "/snap_gadget.hdf5", &o);
    expect_ranges_tile(IO_TEST_DATA "/attr_snap.hdf5", NULL);
}

static void refusals(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    const char *rbfp = make_rbfp("refuse.rbfp", 7);
    rbf_particle_data d;
    rbf_io_error e;
    size_t count = 7;
    (void)state;
    assert_int_equal(rbf_format_reads_ranges(RBF_FORMAT_RAW), 1);
    assert_int_equal(rbf_format_reads_ranges(RBF_FORMAT_NPY), 1);
    assert_int_equal(rbf_format_reads_ranges(RBF_FORMAT_HDF5), 1);
    assert_int_equal(rbf_format_reads_ranges(RBF_FORMAT_XYZ), 0);
    assert_int_equal(rbf_format_reads_ranges(RBF_FORMAT_PDB), 0);
    assert_int_equal(rbf_format_reads_ranges(RBF_FORMAT_AUTO), 0);
    /* a text format: a clear code, the message says which formats can */
    assert_int_equal(rbf_read_range(IO_TEST_DATA "/si8.xyz", NULL, 0, 1, &d, &e),
                     RBF_IO_ERR_FORMAT);
    assert_non_null(strstr(e.message, "xyz is not read by range"));
    assert_non_null(strstr(rbf_last_error(), "RBF_IO_ERR_FORMAT"));
    assert_int_equal(d.n, 0);
    assert_int_equal(rbf_read_count(IO_TEST_DATA "/si8.xyz", NULL, &count, &e),
                     RBF_IO_ERR_FORMAT);
    assert_int_equal(count, 0);
    /* arguments */
    assert_int_equal(rbf_read_range(NULL, NULL, 0, 1, &d, &e), RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(e.message, "path is NULL"));
    assert_int_equal(rbf_read_range(rbfp, NULL, 0, 1, NULL, &e), RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(e.message, "out is NULL"));
    assert_int_equal(rbf_read_count(rbfp, NULL, NULL, NULL), RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(rbf_last_error(), "count is NULL"));
    assert_int_equal(rbf_read_count("/nonexistent.rbfp", NULL, &count, &e), RBF_IO_ERR_OPEN);
    /* options a range cannot honour */
    o.select = "all";
    assert_int_equal(rbf_read_range(rbfp, &o, 0, 1, &d, &e), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, "options.select"));
    o = rbf_read_options_default();
    o.npy_fields = IO_TEST_DATA "/fields16_i4.npy";
    o.field_mode = RBF_FIELD_TYPE;
    assert_int_equal(rbf_read_range(IO_TEST_DATA "/points16.npy", &o, 0, 4, &d, &e),
                     RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(e.message, "options.npy_fields"));
    /* max_particles bounds the range read, not the file */
    o = rbf_read_options_default();
    o.max_particles = 10;
    assert_int_equal(rbf_read_range(rbfp, &o, 50, 10, &d, &e), RBF_OK);
    assert_int_equal(d.n, 10);
    rbf_particle_data_free(&d);
    assert_int_equal(rbf_read_range(rbfp, &o, 50, 11, &d, &e), RBF_IO_ERR_TOO_LARGE);
    assert_int_equal(rbf_read_count(rbfp, NULL, &count, &e), RBF_OK);
    assert_int_equal(count, N);
}

/* A zero radius at particle 60: a range holding it names row 61 of the file; a
 * range before it reads. */
static void bad_number_at_its_row(void **state)
{
    const char *p = make_rbfp("bad.rbfp", 1);
    unsigned char zero[4] = {0, 0, 0, 0};
    rbf_particle_data d;
    rbf_io_error e;
    FILE *f = fopen(p, "r+b");
    (void)state;
    assert_non_null(f);
    assert_int_equal(fseek(f, 32 + 12 * N + 4 * 60, SEEK_SET), 0);
    assert_int_equal(fwrite(zero, 1, 4, f), 4);
    fclose(f);
    assert_int_equal(rbf_read_range(p, NULL, 50, 20, &d, &e), RBF_ERR_BAD_RADIUS);
    assert_int_equal(e.line, 61);
    assert_non_null(strstr(e.message, "particle 60"));
    assert_null(d.xyz);
    assert_int_equal(rbf_read_range(p, NULL, 0, 60, &d, &e), RBF_OK);
    rbf_particle_data_free(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rbfp_every_layout),
        cmocka_unit_test(npy_with_side_files),
        cmocka_unit_test(hdf5_every_dataset),
        cmocka_unit_test(refusals),
        cmocka_unit_test(bad_number_at_its_row),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
