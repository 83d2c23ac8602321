/* The version three ways must agree: the project's (CMake, passed in by the
 * build), the generated header's macros, and what the library returns. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "rbfvol.h"
#include "rbfvol_version.h"

static void test_runtime_equals_headers(void **state)
{
    (void)state;
    assert_non_null(rbf_version());
    assert_string_equal(rbf_version(), RBFVOL_VERSION_STRING);
    assert_string_equal(rbf_version(), RBFVOL_PROJECT_VERSION);
}

static void test_macros_equal_string(void **state)
{
    (void)state;
    char s[64];
    snprintf(s, sizeof s, "%d.%d.%d", RBFVOL_VERSION_MAJOR, RBFVOL_VERSION_MINOR,
             RBFVOL_VERSION_PATCH);
    assert_string_equal(s, RBFVOL_VERSION_STRING);
    assert_int_equal(RBFVOL_VERSION, 10000 * RBFVOL_VERSION_MAJOR + 100 * RBFVOL_VERSION_MINOR +
                                         RBFVOL_VERSION_PATCH);
    /* the preprocessor can compare it */
#if RBFVOL_VERSION < 100
    fail_msg("RBFVOL_VERSION below 0.1.0");
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_runtime_equals_headers),
        cmocka_unit_test(test_macros_equal_string),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
