/* One status type for the three libraries: every code of
 * rbfvol, rbfvol_io and rbfvol_image is a member of rbf_status with its fixed
 * number, rbf_status_name names each one, rbf_status_from_name takes the name
 * back, and every other value is "unknown status N". The table below is the
 * truth: the numbers and names as the headers have documented them (compiled
 * programs compare against these numbers), written here, not read from lib/. */
#include <stdio.h>
#include <string.h>

#include "test_util.h"

static const struct {
    int code;
    const char *name;
} truth[] = {
    {0, "RBF_OK"},
    {1, "RBF_ERR_NULL_ARGUMENT"},
    {2, "RBF_ERR_NO_PARTICLES"},
    {3, "RBF_ERR_NONFINITE_POSITION"},
    {4, "RBF_ERR_NONFINITE_VALUE"},
    {5, "RBF_ERR_BAD_RADIUS"},
    {6, "RBF_ERR_BAD_FIELD_ID"},
    {7, "RBF_ERR_SIZE_MISMATCH"},
    {8, "RBF_ERR_BAD_DT"},
    {9, "RBF_ERR_BAD_SIGMA"},
    {10, "RBF_ERR_BAD_KAPPA"},
    {11, "RBF_ERR_BAD_PARAMETER"},
    {12, "RBF_ERR_BAD_IMAGE_SIZE"},
    {13, "RBF_ERR_BAD_TRANSFER_FUNCTION"},
    {14, "RBF_ERR_BAD_CAMERA"},
    {15, "RBF_ERR_NOT_COMMITTED"},
    {16, "RBF_ERR_OUT_OF_MEMORY"},
    {17, "RBF_ERR_ISA_UNSUPPORTED"},
    {18, "RBF_ERR_BVH_BUILD"},
    {19, "RBF_ERR_THREAD"},
    {64, "RBF_IO_ERR_OPEN"},
    {65, "RBF_IO_ERR_FORMAT"},
    {66, "RBF_IO_ERR_PARSE"},
    {67, "RBF_IO_ERR_TRUNCATED"},
    {68, "RBF_IO_ERR_ENCODING"},
    {69, "RBF_IO_ERR_UNKNOWN_ELEMENT"},
    {70, "RBF_IO_ERR_MISSING"},
    {71, "RBF_IO_ERR_TOO_LARGE"},
    {72, "RBF_IO_ERR_SELECTION"},
    {80, "RBF_IMAGE_ERR_FORMAT"},
    {81, "RBF_IMAGE_ERR_WRITE"},
};
#define NUM_TRUTH (sizeof truth / sizeof truth[0])

static const char *truth_name(int code)
{
    for (size_t i = 0; i < NUM_TRUTH; i++)
        if (truth[i].code == code)
            return truth[i].name;
    return NULL;
}

/* The enumerators carry the documented numbers (the ABI). */
static void members_keep_their_numbers(void **state)
{
    (void)state;
    assert_int_equal(RBF_ERR_THREAD, 19);
    assert_int_equal(RBF_STATUS_COUNT, 20);
    assert_int_equal(RBF_IO_ERR_OPEN, 64);
    assert_int_equal(RBF_IO_ERR_SELECTION, 72);
    assert_int_equal(RBF_IMAGE_ERR_FORMAT, 80);
    assert_int_equal(RBF_IMAGE_ERR_WRITE, 81);
    assert_int_equal(RBF_STATUS_END, 82);
    assert_int_equal(sizeof(rbf_status), sizeof(int));
}

/* Every value in [0, RBF_STATUS_END) and around it: a code has its own name,
 * which rbf_status_from_name takes back to the code (and that code's name is the
 * same string); any other value reads "unknown status N". */
static void every_value_round_trips(void **state)
{
    (void)state;
    char seen[RBF_STATUS_END + 64][40];
    int named = 0;
    for (int v = -3; v < RBF_STATUS_END + 40; v++) {
        const char *want = truth_name(v);
        const char *name = rbf_status_name((rbf_status)v);
        assert_non_null(name);
        if (!want) {
            char unknown[40];
            snprintf(unknown, sizeof unknown, "unknown status %d", v);
            if (strcmp(name, unknown) != 0)
                fail_msg("value %d: named \"%s\", expected \"%s\"", v, name, unknown);
            rbf_status back = RBF_OK;
            assert_int_equal(rbf_status_from_name(name, &back), RBF_ERR_BAD_PARAMETER);
            assert_int_equal(back, RBF_OK); /* untouched */
            continue;
        }
        if (strcmp(name, want) != 0)
            fail_msg("code %d: named \"%s\", expected \"%s\"", v, name, want);
        rbf_status back = (rbf_status)-1;
        assert_int_equal(rbf_status_from_name(name, &back), RBF_OK);
        assert_int_equal((int)back, v);
        assert_string_equal(rbf_status_name(back), name);
        /* distinct: no earlier code has this name */
        for (int k = 0; k < named; k++)
            if (strcmp(seen[k], name) == 0)
                fail_msg("code %d shares the name \"%s\"", v, name);
        snprintf(seen[named++], sizeof seen[0], "%s", name);
    }
    assert_int_equal(named, (int)NUM_TRUTH);
}

/* The names are the library's own strings, the same pointer each call. */
static void names_are_stable(void **state)
{
    (void)state;
    for (size_t i = 0; i < NUM_TRUTH; i++)
        assert_ptr_equal(rbf_status_name((rbf_status)truth[i].code),
                         rbf_status_name((rbf_status)truth[i].code));
    /* an unknown value's text is not kept: the next call may overwrite it */
    assert_string_equal(rbf_status_name((rbf_status)1000), "unknown status 1000");
    assert_string_equal(rbf_status_name((rbf_status)-7), "unknown status -7");
}

static void from_name_refusals(void **state)
{
    (void)state;
    rbf_status st = RBF_OK;
    assert_int_equal(rbf_status_from_name(NULL, &st), RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(rbf_last_error(), "name is NULL"));
    assert_int_equal(rbf_status_from_name("RBF_OK", NULL), RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(rbf_last_error(), "out is NULL"));
    assert_int_equal(rbf_status_from_name("RBF_ERR_NOPE", &st), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "'RBF_ERR_NOPE'"));
    /* exact spelling only: no prefix, no other case */
    assert_int_equal(rbf_status_from_name("RBF_ERR_BAD", &st), RBF_ERR_BAD_PARAMETER);
    assert_int_equal(rbf_status_from_name("rbf_err_bad_dt", &st), RBF_ERR_BAD_PARAMETER);
    assert_int_equal(st, RBF_OK);
}

/* The core's own failures start their message with the code's name, so an io or
 * image code named by the core reads the same as a core code. */
static void messages_start_with_the_name(void **state)
{
    (void)state;
    assert_int_equal(rbf_scene_create(NULL), RBF_ERR_NULL_ARGUMENT);
    assert_int_equal(strncmp(rbf_last_error(), "RBF_ERR_NULL_ARGUMENT: ", 23), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(members_keep_their_numbers),
        cmocka_unit_test(every_value_round_trips),
        cmocka_unit_test(names_are_stable),
        cmocka_unit_test(from_name_refusals),
        cmocka_unit_test(messages_start_with_the_name),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
