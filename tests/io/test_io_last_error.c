/* Every failing public function of rbfvol_io sets the thread's last error:
 * rbf_last_error() starts with the code's name and says what the rbf_io_error
 * says (the file, the line, the reason), also when the caller passes no
 * rbf_io_error; a NULL argument is named. Walks each public function
 * that can fail through a NULL argument, and the file functions through a
 * missing file and a file of the wrong format. */
#include "io_test.h"
#include "../last_error_check.h"

#include <sys/stat.h>

/* Clears the last error, so a message left by an earlier call cannot pass. */
static void clear(void)
{
    rbf_set_error(RBF_OK, "%s", "");
    assert_string_equal(rbf_last_error(), "");
}

/* st is want; the last error starts "NAME: " and holds each word; with err, it
 * also holds err's own message (the same words through both channels). */
static void check(int line, rbf_status st, rbf_status want, const rbf_io_error *err,
                  const char *word1, const char *word2)
{
    const char *last = rbf_last_error();
    const char *name = rbf_status_name(want);
    check_last_error(line, st, want, word1, word2);
    if (err) {
        char formatted[600];
        if (err->status != want)
            fail_msg("line %d: err holds %s, expected %s", line, rbf_status_name(err->status),
                     name);
        if (!err->message[0] || !strstr(last, err->message))
            fail_msg("line %d: last error \"%s\" lacks err's message \"%s\"", line, last,
                     err->message);
        if (err->file[0]) { /* the file named: exactly rbf_io_error_format's words */
            rbf_io_error_format(err, formatted, sizeof formatted);
            if (strcmp(last + strlen(name) + 2, formatted) != 0)
                fail_msg("line %d: last error \"%s\", err says \"%s\"", line, last, formatted);
        }
    }
}
#define CHECK(call, want, err, w1, w2)                                                           \
    do {                                                                                         \
        clear();                                                                                 \
        rbf_status st_ = (call);                                                                 \
        check(__LINE__, st_, want, err, w1, w2);                                                 \
    } while (0)

static const char *missing_path(void) { return tmp_path("no_such_file.xyz"); }

static void read_particles(void **state)
{
    (void)state;
    rbf_particle_data d;
    rbf_io_error e;
    const char *bad = write_tmp("bad_count.xyz", "three\natoms\n", 12);
    const char *odd = write_tmp("data.unknownext", "1\n\nC 0 0 0\n", 11);
    CHECK(rbf_read_particles(NULL, NULL, &d, &e), RBF_ERR_NULL_ARGUMENT, &e, "path", NULL);
    CHECK(rbf_read_particles(NULL, NULL, &d, NULL), RBF_ERR_NULL_ARGUMENT, NULL, "path",
          "rbf_read_particles");
    CHECK(rbf_read_particles(bad, NULL, NULL, &e), RBF_ERR_NULL_ARGUMENT, &e, "out", NULL);
    CHECK(rbf_read_particles(missing_path(), NULL, &d, &e), RBF_IO_ERR_OPEN, &e,
          "no_such_file.xyz", "No such file");
    CHECK(rbf_read_particles(missing_path(), NULL, &d, NULL), RBF_IO_ERR_OPEN, NULL,
          "no_such_file.xyz", "No such file");
    CHECK(rbf_read_particles(bad, NULL, &d, &e), RBF_IO_ERR_PARSE, &e, "bad_count.xyz", ":1:");
    CHECK(rbf_read_particles(bad, NULL, &d, NULL), RBF_IO_ERR_PARSE, NULL, "bad_count.xyz",
          ":1:");
    CHECK(rbf_read_particles(odd, NULL, &d, &e), RBF_IO_ERR_FORMAT, &e, "data.unknownext",
          "'.unknownext'");
    CHECK(rbf_read_particles("/tmp", NULL, &d, &e), RBF_IO_ERR_OPEN, &e, "/tmp", "directory");
    remove(bad);
    remove(odd);
}

static void read_particles_mem(void **state)
{
    (void)state;
    rbf_particle_data d;
    rbf_io_error e;
    rbf_read_options o = rbf_read_options_default();
    o.format = RBF_FORMAT_XYZ;
    CHECK(rbf_read_particles_mem(NULL, 4, "m.xyz", &o, &d, &e), RBF_ERR_NULL_ARGUMENT, &e,
          "data", NULL);
    CHECK(rbf_read_particles_mem("x", 1, "m.xyz", &o, NULL, NULL), RBF_ERR_NULL_ARGUMENT, NULL,
          "out", NULL);
    CHECK(rbf_read_particles_mem("2\n\nC 0 0 0\n", 11, "mem.xyz", &o, &d, &e),
          RBF_IO_ERR_TRUNCATED, &e, "mem.xyz", NULL);
    CHECK(rbf_read_particles_mem("2\n\nC 0 0 0\n", 11, "mem.xyz", &o, &d, NULL),
          RBF_IO_ERR_TRUNCATED, NULL, "mem.xyz", NULL);
}

static void selections(void **state)
{
    (void)state;
    rbf_selection *sel = NULL;
    rbf_particle_data d;
    rbf_io_error e;
    unsigned char mask[4];
    size_t count;
    CHECK(rbf_selection_compile(NULL, &sel, &e), RBF_ERR_NULL_ARGUMENT, &e, "text",
          "rbf_selection_compile");
    CHECK(rbf_selection_compile("name CA", NULL, NULL), RBF_ERR_NULL_ARGUMENT, NULL, "out",
          "rbf_selection_compile");
    CHECK(rbf_selection_compile("name CA and (resid 3", &sel, &e), RBF_IO_ERR_SELECTION, &e,
          "end of text", "character 13");
    CHECK(rbf_selection_compile("name CA and (resid 3", &sel, NULL), RBF_IO_ERR_SELECTION, NULL,
          "end of text", "character 13");
    assert_int_equal(rbf_selection_compile("sphere 50 50 50 1", &sel, &e), RBF_OK);
    assert_int_equal(read_text("2\n\nC 0 0 0\nO 1 0 0\n", RBF_FORMAT_XYZ, NULL, &d, &e), RBF_OK);
    CHECK(rbf_selection_apply(NULL, &d, &e), RBF_ERR_NULL_ARGUMENT, &e, "sel",
          "rbf_selection_apply");
    CHECK(rbf_selection_apply(sel, NULL, NULL), RBF_ERR_NULL_ARGUMENT, NULL, "data",
          "rbf_selection_apply");
    CHECK(rbf_selection_apply(sel, &d, &e), RBF_IO_ERR_SELECTION, &e, "sphere 50 50 50 1", NULL);
    CHECK(rbf_selection_match(NULL, &d, mask, &count, &e), RBF_ERR_NULL_ARGUMENT, &e, "sel",
          "rbf_selection_match");
    CHECK(rbf_selection_match(sel, NULL, mask, &count, NULL), RBF_ERR_NULL_ARGUMENT, NULL,
          "data", NULL);
    CHECK(rbf_selection_match(sel, &d, NULL, &count, &e), RBF_ERR_NULL_ARGUMENT, &e, "mask",
          NULL);
    CHECK(rbf_selection_match(sel, &d, mask, NULL, &e), RBF_ERR_NULL_ARGUMENT, &e, "count",
          NULL);
    rbf_selection_free(sel);
    rbf_particle_data_free(&d);
}

static void trajectories(void **state)
{
    (void)state;
    rbf_trajectory *t = NULL;
    rbf_particle_data d;
    rbf_io_error e;
    size_t n;
    const char *one = write_tmp("one_frame.xyz", "1\n\nC 0 0 0\n", 11);
    const char *bad = write_tmp("bad_traj.xyz", "x\n", 2);
    CHECK(rbf_trajectory_open(NULL, NULL, &t, &e), RBF_ERR_NULL_ARGUMENT, &e, "path", NULL);
    CHECK(rbf_trajectory_open(one, NULL, NULL, NULL), RBF_ERR_NULL_ARGUMENT, NULL, "out",
          "one_frame.xyz");
    CHECK(rbf_trajectory_open(missing_path(), NULL, &t, &e), RBF_IO_ERR_OPEN, &e,
          "no_such_file.xyz", NULL);
    CHECK(rbf_trajectory_open(bad, NULL, &t, NULL), RBF_IO_ERR_PARSE, NULL, "bad_traj.xyz",
          NULL);
    CHECK(rbf_trajectory_read(NULL, 0, &d, &e), RBF_ERR_NULL_ARGUMENT, &e, "trajectory",
          "rbf_trajectory_read");
    assert_int_equal(rbf_trajectory_open(one, NULL, &t, &e), RBF_OK);
    CHECK(rbf_trajectory_read(t, 0, NULL, NULL), RBF_ERR_NULL_ARGUMENT, NULL, "out", NULL);
    CHECK(rbf_trajectory_read(t, 5, &d, &e), RBF_IO_ERR_MISSING, &e, "one_frame.xyz",
          "frame 5");
    CHECK(rbf_trajectory_read(t, 5, &d, NULL), RBF_IO_ERR_MISSING, NULL, "one_frame.xyz",
          "frame 5");
    rbf_trajectory_close(t);
    CHECK(rbf_count_frames(one, NULL, NULL, &e), RBF_ERR_NULL_ARGUMENT, &e, "count", NULL);
    CHECK(rbf_count_frames(NULL, NULL, &n, NULL), RBF_ERR_NULL_ARGUMENT, NULL, "path", NULL);
    CHECK(rbf_count_frames(missing_path(), NULL, &n, &e), RBF_IO_ERR_OPEN, &e,
          "no_such_file.xyz", NULL);
    /* slices of a file (rbf_read_range): a text format cannot be read by range */
    CHECK(rbf_read_count(one, NULL, NULL, &e), RBF_ERR_NULL_ARGUMENT, &e, "count", NULL);
    CHECK(rbf_read_count(missing_path(), NULL, &n, NULL), RBF_IO_ERR_OPEN, NULL,
          "no_such_file.xyz", NULL);
    CHECK(rbf_read_count(one, NULL, &n, &e), RBF_IO_ERR_FORMAT, &e, "one_frame.xyz",
          "not read by range");
    CHECK(rbf_read_range(NULL, NULL, 0, 1, &d, &e), RBF_ERR_NULL_ARGUMENT, &e, "path", NULL);
    CHECK(rbf_read_range(one, NULL, 0, 1, NULL, NULL), RBF_ERR_NULL_ARGUMENT, NULL, "out", NULL);
    CHECK(rbf_read_range(one, NULL, 0, 1, &d, NULL), RBF_IO_ERR_FORMAT, NULL, "one_frame.xyz",
          "not read by range");
    remove(one);
    remove(bad);
}

static void colormaps(void **state)
{
    (void)state;
    rbf_colormap m;
    rbf_io_error e;
    const char *bad = write_tmp("bad_map.json", "[{\"RGBPoints\": [0, 1", 20);
    CHECK(rbf_colormap_builtin(NULL, 0, 1, 0, 1, &m, &e), RBF_ERR_NULL_ARGUMENT, &e, "name",
          NULL);
    CHECK(rbf_colormap_builtin("viridis", 0, 1, 0, 1, NULL, NULL), RBF_ERR_NULL_ARGUMENT, NULL,
          "out", NULL);
    CHECK(rbf_colormap_builtin("nosuchmap", 0, 1, 0, 1, &m, &e), RBF_ERR_BAD_PARAMETER, &e,
          "nosuchmap", NULL);
    CHECK(rbf_colormap_builtin("viridis", 1, 0, 0, 1, &m, NULL), RBF_ERR_BAD_PARAMETER, NULL,
          "v0 < v1", NULL);
    CHECK(rbf_colormap_parse_paraview(NULL, 0, NULL, 0, 1, 0, 1, &m, &e), RBF_ERR_NULL_ARGUMENT,
          &e, "json", NULL);
    CHECK(rbf_colormap_parse_paraview("[]", 2, NULL, 0, 1, 0, 1, NULL, NULL),
          RBF_ERR_NULL_ARGUMENT, NULL, "out", NULL);
    CHECK(rbf_colormap_parse_paraview("{", 1, NULL, 0, 1, 0, 1, &m, NULL), RBF_IO_ERR_PARSE,
          NULL, "not valid JSON", NULL);
    CHECK(rbf_colormap_read_paraview(NULL, NULL, 0, 1, 0, 1, &m, &e), RBF_ERR_NULL_ARGUMENT, &e,
          "path", NULL);
    CHECK(rbf_colormap_read_paraview(bad, NULL, 0, 1, 0, 1, NULL, NULL), RBF_ERR_NULL_ARGUMENT,
          NULL, "out", NULL);
    CHECK(rbf_colormap_read_paraview(missing_path(), NULL, 0, 1, 0, 1, &m, &e), RBF_IO_ERR_OPEN,
          &e, "no_such_file.xyz", NULL);
    CHECK(rbf_colormap_read_paraview(bad, NULL, 0, 1, 0, 1, &m, &e), RBF_IO_ERR_PARSE, &e,
          "bad_map.json", "not valid JSON");
    remove(bad);
}

static void open_regular(void **state)
{
    (void)state;
    rbf_io_error e;
    clear();
    assert_null(rbf_io_open_regular(NULL, &e));
    check(__LINE__, e.status, RBF_ERR_NULL_ARGUMENT, &e, "path", "rbf_io_open_regular");
    clear();
    assert_null(rbf_io_open_regular(missing_path(), NULL));
    check(__LINE__, RBF_ERR_NULL_ARGUMENT, RBF_ERR_NULL_ARGUMENT, NULL, "err is NULL",
          "rbf_io_open_regular");
    clear();
    assert_null(rbf_io_open_regular(missing_path(), &e));
    check(__LINE__, e.status, RBF_IO_ERR_OPEN, &e, "no_such_file.xyz", NULL);
    clear();
    assert_null(rbf_io_open_regular("/tmp", &e));
    check(__LINE__, e.status, RBF_IO_ERR_OPEN, &e, "/tmp", "directory");
}

static void apply_to_scene(void **state)
{
    (void)state;
    rbf_particle_data d, empty;
    rbf_scene *s = NULL;
    rbf_io_error e;
    memset(&empty, 0, sizeof empty);
    assert_int_equal(rbf_scene_create(&s), RBF_OK);
    assert_int_equal(read_text("1\n\nC 0 0 0\n", RBF_FORMAT_XYZ, NULL, &d, &e), RBF_OK);
    CHECK(rbf_particle_data_apply(NULL, s), RBF_ERR_NULL_ARGUMENT, NULL, "data",
          "rbf_particle_data_apply");
    CHECK(rbf_particle_data_apply(&d, NULL), RBF_ERR_NULL_ARGUMENT, NULL, "scene", NULL);
    CHECK(rbf_particle_data_apply(&empty, s), RBF_ERR_NULL_ARGUMENT, NULL, "positions", NULL);
    d.n = 0;
    CHECK(rbf_particle_data_apply(&d, s), RBF_ERR_NO_PARTICLES, NULL, "n = 0", NULL);
    d.n = 1;
    d.num_fields = 2;
    CHECK(rbf_particle_data_apply(&d, s), RBF_ERR_BAD_FIELD_ID, NULL, "field ids", NULL);
    d.num_fields = 1;
    assert_int_equal(rbf_particle_data_apply(&d, s), RBF_OK);
    rbf_particle_data_free(&d);
    rbf_scene_release(s);
}

/* The readers' old name function is rbf_status_name now, for every value. */
static void old_name_function_agrees(void **state)
{
    (void)state;
    for (int v = -2; v < RBF_STATUS_END + 4; v++)
        assert_string_equal(rbf_io_status_name(v), rbf_status_name((rbf_status)v));
    assert_string_equal(rbf_io_status_name(RBF_IO_ERR_PARSE), "RBF_IO_ERR_PARSE");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(read_particles), cmocka_unit_test(read_particles_mem),
        cmocka_unit_test(selections),     cmocka_unit_test(trajectories),
        cmocka_unit_test(colormaps),      cmocka_unit_test(open_regular),
        cmocka_unit_test(apply_to_scene), cmocka_unit_test(old_name_function_agrees),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
