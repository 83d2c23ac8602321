/* Failed writes, for every format: each is reported (RBF_IMAGE_ERR_WRITE and a
 * message with the reason), and nothing half-written is left under the final
 * name or beside it.
 *  - a full disk: Linux's always-full device /dev/full, reached through a
 *    symbolic link (the case where PNG output once printed "wrote");
 *  - a file-size limit hit mid-write (RLIMIT_FSIZE, the way a quota or a full
 *    disk stops a regular file): the earlier file of that name keeps its bytes,
 *    and no temporary file remains;
 *  - a directory that does not exist, a directory as the destination, a
 *    read-only directory (skipped as root, who may write anyway).
 * And the ones that must work: a link to a regular file stays a link, its
 * target is replaced and keeps its permissions. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "image_internal.h"
#include "image_test.h"

#define W 16
#define H 16

static const char *const exts[] = {"png", "exr", "pfm", "raw"};
#define NFORMATS 4

static float pixels[W * H * 4];

static int setup(void **state)
{
    char *dir = (char *)calloc(1, 512);
    if (!dir || !make_temp_dir(dir, 512))
        return -1;
    /* varied pixels, so the encoded files are not tiny */
    for (int i = 0; i < W * H * 4; ++i)
        pixels[i] = (float)((i * 7919) % 1000) / 1000.0f;
    *state = dir;
    return 0;
}

static int teardown(void **state)
{
    remove_dir((char *)*state);
    free(*state);
    return 0;
}

static void test_full_device_through_symlink(void **state)
{
    const char *dir = (char *)*state;
    if (access("/dev/full", W_OK) != 0)
        skip();
    for (int f = 0; f < NFORMATS; ++f) {
        char link[700], name[32], target[64];
        snprintf(name, sizeof name, "full.%s", exts[f]);
        join_path(link, sizeof link, dir, name);
        assert_int_equal(symlink("/dev/full", link), 0);
        rbf_status s = rbf_image_write(link, pixels, W, H, NULL);
        if (s != RBF_IMAGE_ERR_WRITE)
            fail_msg(".%s to /dev/full: status %d, message '%s'", exts[f], (int)s, rbf_last_error());
        assert_non_null(strstr(rbf_last_error(), strerror(ENOSPC)));
        assert_non_null(strstr(rbf_last_error(), link));
        /* the link is still the link: not replaced by a file */
        ssize_t n = readlink(link, target, sizeof target - 1);
        assert_true(n > 0);
        target[n] = '\0';
        assert_string_equal(target, "/dev/full");
    }
    assert_int_equal(count_entries(dir), NFORMATS); /* the links, nothing else */
}

static void test_size_limit_keeps_old_file(void **state)
{
    const char *dir = (char *)*state;
    static const char old[] = "the earlier image";
    struct rlimit saved;
    assert_int_equal(getrlimit(RLIMIT_FSIZE, &saved), 0);
    void (*prev)(int) = signal(SIGXFSZ, SIG_IGN); /* write() fails with EFBIG instead */
    for (int f = 0; f < NFORMATS; ++f) {
        char path[700], name[32];
        snprintf(name, sizeof name, "keep.%s", exts[f]);
        join_path(path, sizeof path, dir, name);
        FILE *fp = fopen(path, "wb");
        assert_non_null(fp);
        assert_int_equal(fwrite(old, 1, sizeof old, fp), sizeof old);
        assert_int_equal(fclose(fp), 0);

        struct rlimit lim = saved;
        lim.rlim_cur = 64; /* every encoded 16 x 16 image is larger */
        assert_int_equal(setrlimit(RLIMIT_FSIZE, &lim), 0);
        rbf_status s = rbf_image_write(path, pixels, W, H, NULL);
        char msg[512];
        snprintf(msg, sizeof msg, "%s", rbf_last_error());
        assert_int_equal(setrlimit(RLIMIT_FSIZE, &saved), 0);

        if (s != RBF_IMAGE_ERR_WRITE)
            fail_msg(".%s over the size limit: status %d, message '%s'", exts[f], (int)s, msg);
        assert_non_null(strstr(msg, strerror(EFBIG)));
        size_t n = 0;
        unsigned char *bytes = read_whole(path, &n);
        assert_non_null(bytes);
        assert_int_equal(n, sizeof old);
        assert_memory_equal(bytes, old, sizeof old);
        free(bytes);
        assert_int_equal(count_entries(dir), f + 1); /* the kept files only: no temporary */
    }
    signal(SIGXFSZ, prev);
}

static void test_missing_and_bad_directories(void **state)
{
    const char *dir = (char *)*state;
    for (int f = 0; f < NFORMATS; ++f) {
        char path[700], name[64];
        snprintf(name, sizeof name, "no/such/dir/a.%s", exts[f]);
        join_path(path, sizeof path, dir, name);
        assert_int_equal(rbf_image_write(path, pixels, W, H, NULL), RBF_IMAGE_ERR_WRITE);
        assert_non_null(strstr(rbf_last_error(), strerror(ENOENT)));
        snprintf(name, sizeof name, "sub.%s", exts[f]); /* a directory with an image's name */
        join_path(path, sizeof path, dir, name);
        assert_int_equal(mkdir(path, 0700), 0);
        assert_int_equal(rbf_image_write(path, pixels, W, H, NULL), RBF_IMAGE_ERR_WRITE);
        assert_non_null(strstr(rbf_last_error(), "directory"));
        assert_int_equal(rmdir(path), 0); /* still an empty directory */
    }
    assert_int_equal(count_entries(dir), 0);
}

static void test_read_only_directory(void **state)
{
    const char *dir = (char *)*state;
    if (geteuid() == 0)
        skip(); /* root writes into read-only directories */
    char ro[700], path[760];
    join_path(ro, sizeof ro, dir, "ro");
    assert_int_equal(mkdir(ro, 0500), 0);
    for (int f = 0; f < NFORMATS; ++f) {
        char name[32];
        snprintf(name, sizeof name, "a.%s", exts[f]);
        join_path(path, sizeof path, ro, name);
        assert_int_equal(rbf_image_write(path, pixels, W, H, NULL), RBF_IMAGE_ERR_WRITE);
        assert_non_null(strstr(rbf_last_error(), strerror(EACCES)));
        assert_int_equal(rbf_image_check_path(path, NULL), RBF_IMAGE_ERR_WRITE);
    }
    assert_int_equal(count_entries(ro), 0);
    rmdir(ro);
}

static void test_link_to_regular_file_kept(void **state)
{
    const char *dir = (char *)*state;
    for (int f = 0; f < NFORMATS; ++f) {
        char target[700], link[700], name[32], got[700];
        snprintf(name, sizeof name, "target.%s", exts[f]);
        join_path(target, sizeof target, dir, name);
        FILE *fp = fopen(target, "wb");
        assert_non_null(fp);
        fputs("old", fp);
        assert_int_equal(fclose(fp), 0);
        assert_int_equal(chmod(target, 0640), 0);
        snprintf(name, sizeof name, "link.%s", exts[f]);
        join_path(link, sizeof link, dir, name);
        assert_int_equal(symlink(target, link), 0);

        if (rbf_image_write(link, pixels, W, H, NULL) != RBF_OK)
            fail_msg(".%s through a link: %s", exts[f], rbf_last_error());
        ssize_t n = readlink(link, got, sizeof got - 1);
        assert_true(n > 0);
        got[n] = '\0';
        assert_string_equal(got, target);
        struct stat st;
        assert_int_equal(stat(target, &st), 0);
        assert_true(st.st_size > 3);              /* replaced by the image */
        assert_int_equal(st.st_mode & 0777, 0640); /* with the old permissions */
    }
    assert_int_equal(count_entries(dir), 2 * NFORMATS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_full_device_through_symlink, setup, teardown),
        cmocka_unit_test_setup_teardown(test_size_limit_keeps_old_file, setup, teardown),
        cmocka_unit_test_setup_teardown(test_missing_and_bad_directories, setup, teardown),
        cmocka_unit_test_setup_teardown(test_read_only_directory, setup, teardown),
        cmocka_unit_test_setup_teardown(test_link_to_regular_file_kept, setup, teardown),
    };
    return cmocka_run_group_tests_name("image_failures", tests, NULL, NULL);
}
