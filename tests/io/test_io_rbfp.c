/* The raw .rbfp reader (RBF_FORMAT_RAW): files whose bytes this test lays out
 * itself from the documented layout (docs/formats.md) read back exactly, by
 * extension and by format, from a file, from memory and compressed; every
 * malformed file (cut, bad magic, version, flags, counts, trailing bytes,
 * non-finite or non-positive numbers, field ids) is refused with an empty
 * container and a message saying what is wrong, before any large allocation. */
#include "io_test.h"

#include <zlib.h>

enum { N = 5 };

static void put_u32(unsigned char *p, uint32_t v)
{
    for (int i = 0; i < 4; ++i)
        p[i] = (unsigned char)(v >> (8 * i));
}

static void put_f32(unsigned char *p, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    put_u32(p, u);
}

/* A file of N particles with the flagged per-particle arrays; returns its length. */
static size_t lay_out(unsigned char *b, uint32_t flags, uint32_t num_fields)
{
    size_t o = 32;
    memcpy(b, "RBFP", 4);
    put_u32(b + 4, 1);
    put_u32(b + 8, N);
    put_u32(b + 12, 0);
    put_u32(b + 16, flags);
    put_u32(b + 20, num_fields);
    put_f32(b + 24, 0.75f);
    put_f32(b + 28, -2.5f);
    for (int i = 0; i < 3 * N; ++i, o += 4)
        put_f32(b + o, 0.5f * (float)i - 3.0f);
    if (flags & 1)
        for (int i = 0; i < N; ++i, o += 4)
            put_f32(b + o, 0.1f + 0.01f * (float)i);
    if (flags & 2)
        for (int i = 0; i < N; ++i, o += 4)
            put_f32(b + o, (float)i - 2.0f);
    if (flags & 4)
        for (int i = 0; i < N; ++i, o += 4)
            put_u32(b + o, (uint32_t)(i % (int)num_fields));
    return o;
}

static void check_read(const rbf_particle_data *d, uint32_t flags, uint32_t num_fields)
{
    assert_int_equal(d->n, N);
    assert_int_equal(d->format, RBF_FORMAT_RAW);
    assert_int_equal(d->num_fields, num_fields);
    for (int i = 0; i < 3 * N; ++i)
        assert_true(d->xyz[i] == 0.5f * (float)i - 3.0f);
    if (flags & 1) {
        for (int i = 0; i < N; ++i)
            assert_true(d->radius[i] == 0.1f + 0.01f * (float)i);
    } else {
        assert_null(d->radius);
        assert_true(d->const_radius == 0.75f);
    }
    if (flags & 2) {
        for (int i = 0; i < N; ++i)
            assert_true(d->value[i] == (float)i - 2.0f);
    } else {
        assert_null(d->value);
        assert_true(d->const_value == -2.5f);
    }
    if (flags & 4)
        for (int i = 0; i < N; ++i)
            assert_int_equal(d->field[i], (uint32_t)(i % (int)num_fields));
    else if (num_fields > 1)
        for (int i = 0; i < N; ++i) /* several fields, no ids: all in field 0 */
            assert_int_equal(d->field[i], 0);
    assert_non_null(d->field_names);
    assert_string_equal(d->field_names[0], num_fields == 1 ? "all" : "field 0");
}

static void test_reads_every_layout(void **state)
{
    unsigned char b[512];
    (void)state;
    for (uint32_t flags = 0; flags < 8; ++flags) {
        uint32_t nf = flags & 4 ? 3 : 1 + (flags & 1);
        size_t len = lay_out(b, flags, nf);
        rbf_particle_data d;
        rbf_io_error e;
        rbf_read_options o = rbf_read_options_default();
        const char *path = write_tmp("p.rbfp", b, len);
        assert_int_equal(rbf_format_from_path(path), RBF_FORMAT_RAW);
        if (rbf_read_particles(path, NULL, &d, &e) != RBF_OK)
            fail_msg("flags %u: %s", flags, e.message);
        check_read(&d, flags, nf);
        rbf_particle_data_free(&d);
        o.format = RBF_FORMAT_RAW; /* by format, any name; and from memory */
        path = write_tmp("p.bin", b, len);
        assert_int_equal(rbf_read_particles(path, &o, &d, &e), RBF_OK);
        check_read(&d, flags, nf);
        rbf_particle_data_free(&d);
        assert_int_equal(rbf_read_particles_mem(b, len, "m.rbfp", NULL, &d, &e), RBF_OK);
        check_read(&d, flags, nf);
        rbf_particle_data_free(&d);
        remove(path);
    }
    assert_int_equal(rbf_format_from_name("raw"), RBF_FORMAT_RAW);
    assert_string_equal(rbf_format_name(RBF_FORMAT_RAW), "raw");
    assert_non_null(strstr(rbf_format_list(), "raw"));
}

/* gzip-compressed: no size to check against, the reads prove the length. */
static void test_reads_gzip(void **state)
{
    unsigned char b[512];
    size_t len = lay_out(b, 7, 3);
    const char *path = tmp_path("p.rbfp.gz");
    gzFile gz = gzopen(path, "wb");
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    assert_non_null(gz);
    assert_int_equal(gzwrite(gz, b, (unsigned)len), (int)len);
    gzclose(gz);
    assert_int_equal(rbf_read_particles(path, NULL, &d, &e), RBF_OK);
    check_read(&d, 7, 3);
    rbf_particle_data_free(&d);
    gz = gzopen(path, "wb"); /* cut by one byte */
    assert_int_equal(gzwrite(gz, b, (unsigned)len - 1), (int)len - 1);
    gzclose(gz);
    assert_int_equal(rbf_read_particles(path, NULL, &d, &e), RBF_IO_ERR_TRUNCATED);
    assert_null(d.xyz);
    remove(path);
}

/* The file laid out with every array, changed by `mutate`, must fail with st
 * and a message holding `words`, leaving the container empty. */
static void expect_refused(void (*mutate)(unsigned char *, size_t *), rbf_status st,
                           const char *words)
{
    unsigned char b[512];
    size_t len = lay_out(b, 7, 3);
    rbf_particle_data d;
    rbf_io_error e;
    rbf_read_options o = rbf_read_options_default();
    const char *path;
    mutate(b, &len);
    path = write_tmp("bad.rbfp", b, len);
    o.max_particles = (size_t)1 << 28;
    memset(&d, 0x55, sizeof d);
    if (rbf_read_particles(path, &o, &d, &e) != st || !strstr(e.message, words))
        fail_msg("got %s '%s', expected %s with '%s'", rbf_io_status_name(e.status), e.message,
                 rbf_io_status_name(st), words);
    assert_int_equal(d.n, 0);
    assert_null(d.xyz);
    assert_null(d.radius);
    assert_null(d.field_names);
    remove(path);
}

static void cut_one(unsigned char *b, size_t *len) { (void)b; *len -= 1; }
static void cut_header(unsigned char *b, size_t *len) { (void)b; *len = 20; }
static void bad_magic(unsigned char *b, size_t *len) { (void)len; b[0] = 'X'; }
static void bad_version(unsigned char *b, size_t *len) { (void)len; b[4] = 2; }
static void bad_flags(unsigned char *b, size_t *len) { (void)len; b[16] |= 8; }
static void zero_n(unsigned char *b, size_t *len) { (void)len; memset(b + 8, 0, 8); }
static void huge_n(unsigned char *b, size_t *len) { (void)len; b[15] = 0x7f; }
static void zero_fields(unsigned char *b, size_t *len) { (void)len; memset(b + 20, 0, 4); }
static void trailing(unsigned char *b, size_t *len) { b[*len] = 0; *len += 1; }
static void bad_field_id(unsigned char *b, size_t *len) { put_u32(b + *len - 4, 9); }
static void nan_position(unsigned char *b, size_t *len) { (void)len; put_f32(b + 32 + 4, NAN); }
static void zero_radius(unsigned char *b, size_t *len) { (void)len; put_f32(b + 32 + 60 + 8, 0.0f); }
static void inf_value(unsigned char *b, size_t *len) { (void)len; put_f32(b + 32 + 80, INFINITY); }
/* Header only, claiming 2^28 particles (the limit asked for): refused from the
 * file size, before the 4 GiB the header asks for would be allocated. */
static void header_only_max_n(unsigned char *b, size_t *len)
{
    memset(b + 8, 0, 8);
    b[11] = 0x10;
    *len = 32;
}
/* No per-particle radii and a constant one of -1; no values and an infinite one. */
/* A header claiming 2^32 - 1 fields (libFuzzer's find: naming them took minutes). */
static void huge_fields(unsigned char *b, size_t *len)
{
    *len = lay_out(b, 0, 1);
    put_u32(b + 20, 0xFFFFFFFFu);
}
static void bad_const_radius(unsigned char *b, size_t *len)
{
    *len = lay_out(b, 0, 1);
    put_f32(b + 24, -1.0f);
}
static void bad_const_value(unsigned char *b, size_t *len)
{
    *len = lay_out(b, 0, 1);
    put_f32(b + 28, INFINITY);
}

static void test_refuses_bad_files(void **state)
{
    (void)state;
    expect_refused(cut_one, RBF_IO_ERR_TRUNCATED, "truncated (header says 5 particles");
    expect_refused(cut_one, RBF_IO_ERR_TRUNCATED, "the file has 151");
    expect_refused(cut_header, RBF_IO_ERR_TRUNCATED, "truncated header");
    expect_refused(bad_magic, RBF_IO_ERR_FORMAT, "bad magic");
    expect_refused(bad_version, RBF_IO_ERR_FORMAT, "unsupported version 2");
    expect_refused(bad_flags, RBF_IO_ERR_FORMAT, "flag bits 0xf");
    expect_refused(zero_n, RBF_IO_ERR_TOO_LARGE, "particle count 0 out of range");
    expect_refused(huge_n, RBF_IO_ERR_TOO_LARGE, "out of range [1, 268435456]");
    expect_refused(zero_fields, RBF_IO_ERR_FORMAT, "num_fields is 0");
    expect_refused(huge_fields, RBF_IO_ERR_TOO_LARGE, "num_fields 4294967295 is more than 65536");
    expect_refused(trailing, RBF_IO_ERR_FORMAT, "trailing bytes");
    expect_refused(bad_field_id, RBF_IO_ERR_PARSE, "field id 9 of particle 4 >= num_fields 3");
    expect_refused(nan_position, RBF_ERR_NONFINITE_POSITION, "particle 0 has a bad position");
    expect_refused(zero_radius, RBF_ERR_BAD_RADIUS, "particle 2 has a bad radius");
    expect_refused(inf_value, RBF_ERR_NONFINITE_VALUE, "particle 0 has a bad value");
    expect_refused(header_only_max_n, RBF_IO_ERR_TRUNCATED,
                   "truncated (header says 268435456 particles");
    expect_refused(bad_const_radius, RBF_ERR_BAD_RADIUS, "the constant radius is -1");
    expect_refused(bad_const_value, RBF_ERR_NONFINITE_VALUE, "the constant value is inf");
}

/* One frame as a trajectory, as .npy. */
static void test_one_frame_trajectory(void **state)
{
    unsigned char b[512];
    size_t len = lay_out(b, 3, 1);
    const char *path = write_tmp("t.rbfp", b, len);
    rbf_trajectory *t = NULL;
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    assert_int_equal(rbf_trajectory_open(path, NULL, &t, &e), RBF_OK);
    assert_int_equal(rbf_trajectory_frames(t), 1);
    assert_int_equal(rbf_trajectory_read(t, 0, &d, &e), RBF_OK);
    check_read(&d, 3, 1);
    rbf_particle_data_free(&d);
    rbf_trajectory_close(t);
    remove(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reads_every_layout),
        cmocka_unit_test(test_reads_gzip),
        cmocka_unit_test(test_refuses_bad_files),
        cmocka_unit_test(test_one_frame_trajectory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
