/* The raw particle writer: round trips through the loader (which reads .rbfp
 * with rbfvol_io), the documented layout byte by byte, and failed writes. (The
 * reader's refusals of bad files: tests/io/test_io_rbfp.c.) */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "particle_file.h"
#include "raw_particles.h"
#include "test_util.h"

typedef struct fixture {
    char dir[512];
    char path[600];
} fixture;

static int setup(void **state)
{
    fixture *f = (fixture *)calloc(1, sizeof *f);
    if (!f || !make_temp_dir(f->dir, sizeof f->dir))
        return -1;
    join_path(f->path, sizeof f->path, f->dir, "p.rbfp");
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = (fixture *)*state;
    remove(f->path);
    rmdir(f->dir);
    free(f);
    return 0;
}

static long file_size(const char *path)
{
    FILE *fp = fopen(path, "rb");
    long n;
    if (!fp)
        return -1;
    fseek(fp, 0, SEEK_END);
    n = ftell(fp);
    fclose(fp);
    return n;
}

static unsigned char *slurp(const char *path, long *len)
{
    FILE *fp = fopen(path, "rb");
    unsigned char *buf;
    *len = file_size(path);
    buf = (unsigned char *)malloc((size_t)*len + 16);
    assert_non_null(fp);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)*len, fp), (size_t)*len);
    fclose(fp);
    return buf;
}

static void check_equal(const rbft_particles *a, const rbft_particles *b)
{
    assert_int_equal(a->n, b->n);
    assert_int_equal(a->num_fields, b->num_fields);
    assert_true(a->radius == b->radius);
    assert_true(a->value == b->value);
    assert_memory_equal(a->xyz, b->xyz, 3 * a->n * sizeof(float));
    assert_true(!a->radii == !b->radii && !a->values == !b->values && !a->fields == !b->fields);
    if (a->radii)
        assert_memory_equal(a->radii, b->radii, a->n * sizeof(float));
    if (a->values)
        assert_memory_equal(a->values, b->values, a->n * sizeof(float));
    if (a->fields)
        assert_memory_equal(a->fields, b->fields, a->n * sizeof(uint32_t));
}

static void test_round_trip_all_scenes(void **state)
{
    fixture *f = (fixture *)*state;
    int k;
    for (k = 0; k < RBFT_SCENE_COUNT; ++k) {
        rbft_particles a, b;
        rbft_error err;
        long expect;
        assert_int_equal(rbft_scene_generate((rbft_scene_kind)k, 777, 11, &a, NULL), RBFT_OK);
        assert_int_equal(rbft_raw_write(f->path, &a, &err), RBFT_OK);
        expect = (long)RBFT_RAW_HEADER_BYTES + 12L * 777 + (a.radii ? 4L * 777 : 0) +
                 (a.values ? 4L * 777 : 0) + (a.fields ? 4L * 777 : 0);
        assert_int_equal(file_size(f->path), expect);
        assert_int_equal(rbft_load_particles(f->path, "auto", NULL, &b, &err), RBFT_OK);
        check_equal(&a, &b);
        rbft_particles_free(&a);
        rbft_particles_free(&b);
    }
}

static void test_round_trip_constants_and_layout(void **state)
{
    fixture *f = (fixture *)*state;
    rbft_particles a, b;
    unsigned char *buf;
    long len;
    size_t i;
    assert_int_equal(rbft_particles_alloc(&a, 3, 0, 1, 1, NULL), RBFT_OK);
    for (i = 0; i < 9; ++i)
        a.xyz[i] = (float)i - 4.5f;
    a.values[0] = -1.0f;
    a.values[1] = 0.0f;
    a.values[2] = 3.25f;
    a.fields[0] = 2;
    a.fields[1] = 0;
    a.fields[2] = 1;
    a.num_fields = 3;
    a.radius = 0.125f;
    assert_int_equal(rbft_raw_write(f->path, &a, NULL), RBFT_OK);
    /* The documented header, byte by byte (little-endian). */
    buf = slurp(f->path, &len);
    assert_int_equal(len, 32 + 36 + 12 + 12);
    assert_memory_equal(buf, "RBFP", 4);
    assert_int_equal(buf[4], 1);                  /* version */
    assert_int_equal(buf[8], 3);                  /* n */
    assert_int_equal(buf[16], 2 | 4);             /* per-particle value + field */
    assert_int_equal(buf[20], 3);                 /* num_fields */
    {
        float r;
        memcpy(&r, buf + 24, 4);
        assert_true(r == 0.125f);
    }
    free(buf);
    assert_int_equal(rbft_load_particles(f->path, "raw", NULL, &b, NULL), RBFT_OK);
    check_equal(&a, &b);
    assert_null(b.radii);
    rbft_particles_free(&a);
    rbft_particles_free(&b);
}

static void test_io_errors(void **state)
{
    fixture *f = (fixture *)*state;
    rbft_particles p, q;
    rbft_error err;
    char missing[700];
    join_path(missing, sizeof missing, f->dir, "does-not-exist.rbfp");
    assert_int_equal(rbft_load_particles(missing, "auto", NULL, &q, &err), RBFT_ERR_IO);
    assert_non_null(strstr(err.message, "does-not-exist"));
    assert_int_equal(rbft_scene_generate(RBFT_SCENE_UNIFORM, 10, 1, &p, NULL), RBFT_OK);
    join_path(missing, sizeof missing, f->dir, "no/such/dir/p.rbfp");
    assert_int_equal(rbft_raw_write(missing, &p, &err), RBFT_ERR_IO);
    assert_int_equal(rbft_raw_write(NULL, &p, &err), RBFT_ERR_ARGUMENT);
    rbft_particles_free(&p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_round_trip_all_scenes, setup, teardown),
        cmocka_unit_test_setup_teardown(test_round_trip_constants_and_layout, setup, teardown),
        cmocka_unit_test_setup_teardown(test_io_errors, setup, teardown),
    };
    return cmocka_run_group_tests_name("tools_raw_particles", tests, NULL, NULL);
}
