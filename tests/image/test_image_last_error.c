/* Every failing public function of rbfvol_image sets the thread's last error,
 * starting with the code's name as rbf_status_name spells it
 * (the image codes are members of rbf_status) and naming the NULL argument or
 * the file: each function with each NULL argument, a bad extension, a bad
 * option and a missing directory. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>

#include "image_test.h"
#include "rbfvol_image.h"
#include "../last_error_check.h"

#define CHECK(call, want, w1, w2)                                                                \
    do {                                                                                         \
        rbf_set_error(RBF_OK, "%s", "");                                                         \
        check_last_error(__LINE__, (call), want, w1, w2);                                        \
    } while (0)

static void image_codes_are_named(void **state)
{
    (void)state;
    assert_string_equal(rbf_status_name(RBF_IMAGE_ERR_FORMAT), "RBF_IMAGE_ERR_FORMAT");
    assert_string_equal(rbf_status_name(RBF_IMAGE_ERR_WRITE), "RBF_IMAGE_ERR_WRITE");
}

static void every_function_fails_with_a_message(void **state)
{
    (void)state;
    char dir[256], ok[512], gone[512];
    const float rgba[4] = {0.5f, 0.5f, 0.5f, 1.0f};
    rbf_image_format f;
    rbf_framebuffer *fb = NULL;
    assert_true(make_temp_dir(dir, sizeof dir));
    join_path(ok, sizeof ok, dir, "ok.png");
    join_path(gone, sizeof gone, dir, "no_such_dir/x.png");
    assert_int_equal(rbf_framebuffer_create(1, 1, &fb), RBF_OK);

    CHECK(rbf_image_format_from_path(NULL, &f), RBF_ERR_NULL_ARGUMENT, "path", NULL);
    CHECK(rbf_image_format_from_path(ok, NULL), RBF_ERR_NULL_ARGUMENT, "out", NULL);
    CHECK(rbf_image_format_from_path("pic.jpg", &f), RBF_IMAGE_ERR_FORMAT, "pic.jpg", NULL);

    CHECK(rbf_image_check_path(NULL, NULL), RBF_ERR_NULL_ARGUMENT, "path", NULL);
    CHECK(rbf_image_check_path("pic.jpg", NULL), RBF_IMAGE_ERR_FORMAT, "pic.jpg", NULL);
    CHECK(rbf_image_check_path(gone, NULL), RBF_IMAGE_ERR_WRITE, "no_such_dir", NULL);

    rbf_image_options bad = rbf_image_options_default();
    bad.background[2] = NAN;
    CHECK(rbf_image_write(NULL, rgba, 1, 1, NULL), RBF_ERR_NULL_ARGUMENT, "path", NULL);
    CHECK(rbf_image_write(ok, NULL, 1, 1, NULL), RBF_ERR_NULL_ARGUMENT, "rgba", "ok.png");
    CHECK(rbf_image_write(ok, rgba, 0, 1, NULL), RBF_ERR_BAD_IMAGE_SIZE, "ok.png", "0 x 1");
    CHECK(rbf_image_write(ok, rgba, 1, 1, &bad), RBF_ERR_BAD_PARAMETER, "background[2]", NULL);
    CHECK(rbf_image_write("pic.jpg", rgba, 1, 1, NULL), RBF_IMAGE_ERR_FORMAT, "pic.jpg", NULL);
    CHECK(rbf_image_write(gone, rgba, 1, 1, NULL), RBF_IMAGE_ERR_WRITE, "no_such_dir", NULL);

    CHECK(rbf_image_write_framebuffer(ok, NULL, NULL), RBF_ERR_NULL_ARGUMENT, "fb", "ok.png");
    CHECK(rbf_image_write_framebuffer(NULL, fb, NULL), RBF_ERR_NULL_ARGUMENT, "path", NULL);
    CHECK(rbf_image_write_framebuffer(gone, fb, NULL), RBF_IMAGE_ERR_WRITE, "no_such_dir",
          NULL);

    /* the failures created nothing; the same path then writes */
    assert_int_equal(count_entries(dir), 0);
    rbf_set_error(RBF_OK, "%s", "");
    assert_int_equal(rbf_image_write_framebuffer(ok, fb, NULL), RBF_OK);
    size_t size = 0;
    unsigned char *bytes = read_whole(ok, &size);
    assert_non_null(bytes);
    assert_true(size > 8 && memcmp(bytes, "\x89PNG", 4) == 0);
    free(bytes);
    rbf_framebuffer_release(fb);
    remove_dir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(image_codes_are_named),
        cmocka_unit_test(every_function_fails_with_a_message),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
