/* Selections (docs/selections.md) against MDAnalysis: for every selection in
 * data/selections.truth (written by data/make_selections.py from MDAnalysis'
 * u.select_atoms on the same committed files) the atoms kept are exactly
 * MDAnalysis' atoms, by index, and each kept atom carries the position, radius,
 * value, field and attribute it had before the selection. Plus every refusal:
 * unknown keywords, unbalanced parentheses, selections that select nothing,
 * keywords a format cannot serve, nesting and size limits. */
#include "io_test.h"

#include <ctype.h>

/* The 0-based indices of an "indices a-b c ..." line into ix (returns the count). */
static size_t parse_indices(char *s, uint32_t *ix, size_t cap)
{
    size_t n = 0;
    char *tok;
    if (strcmp(s, "none") == 0)
        return 0;
    for (tok = strtok(s, " "); tok; tok = strtok(NULL, " ")) {
        unsigned long a, b;
        char *dash = strchr(tok, '-');
        a = strtoul(tok, NULL, 10);
        b = dash ? strtoul(dash + 1, NULL, 10) : a;
        for (; a <= b; a++) {
            assert_true(n < cap);
            ix[n++] = (uint32_t)a;
        }
    }
    return n;
}

static rbf_read_options label_options(void)
{
    rbf_read_options o = rbf_read_options_default();
    o.keep_labels = 1;
    o.keep_virtual_sites = 1; /* the TIP4P sample's MW, which MDAnalysis keeps */
    o.field_mode = RBF_FIELD_ELEMENT;
    return o;
}

/* The kept atoms equal the truth's, and each equals the unselected read's atom of
 * the same file index. */
static void check_selected(const rbf_particle_data *all, const rbf_particle_data *d,
                           const uint32_t *want, size_t n, const char *what)
{
    size_t i, j = 0;
    if (d->n != n)
        fail_msg("%s: %zu atoms selected, MDAnalysis %zu", what, d->n, n);
    assert_non_null(d->labels);
    for (i = 0; i < n; i++) {
        int k;
        if (d->labels[i].index != want[i])
            fail_msg("%s: atom %zu is file atom %u, MDAnalysis %u", what, i,
                     (unsigned)d->labels[i].index, (unsigned)want[i]);
        while (j < all->n && all->labels[j].index != want[i])
            j++;
        assert_true(j < all->n);
        for (k = 0; k < 3; k++)
            assert_true(d->xyz[3 * i + k] == all->xyz[3 * j + k]);
        assert_true(d->radius[i] == all->radius[j]);
        assert_int_equal(d->field[i], all->field[j]);
        assert_memory_equal(&d->labels[i], &all->labels[j], sizeof(rbf_atom_label));
    }
}

static void mdanalysis_truth(void **state)
{
    FILE *f = fopen(IO_TEST_DATA "/selections.truth", "r");
    static char line[1 << 16];
    static uint32_t want[1 << 16];
    char path[512], sel[1 << 16];
    rbf_particle_data all, d;
    rbf_io_error e;
    rbf_read_options o = label_options();
    int have_all = 0, checked = 0, files = 0;
    unsigned long atoms = 0;
    (void)state;
    memset(&all, 0, sizeof all);
    assert_non_null(f);
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = '\0';
        if (strncmp(line, "file ", 5) == 0) {
            char name[256];
            assert_int_equal(sscanf(line, "file %255s atoms %lu", name, &atoms), 2);
            snprintf(path, sizeof path, "%s/%s", IO_TEST_DATA, name);
            if (have_all)
                rbf_particle_data_free(&all);
            o.select = NULL;
            assert_int_equal(rbf_read_particles(path, &o, &all, &e), RBF_OK);
            assert_non_null(all.labels);
            assert_true(all.n <= atoms && all.labels[all.n - 1].index < atoms);
            have_all = 1;
            files++;
        } else if (strncmp(line, "select ", 7) == 0) {
            snprintf(sel, sizeof sel, "%s", line + 7);
        } else if (strncmp(line, "indices ", 8) == 0) {
            size_t n = parse_indices(line + 8, want, sizeof want / sizeof want[0]);
            rbf_particle_data copy;
            rbf_selection *s;
            static char what[1 << 17];
            snprintf(what, sizeof what, "%s '%s'", path, sel);
            /* through the read option */
            o.select = sel;
            if (rbf_read_particles(path, &o, &d, &e) != RBF_OK)
                fail_msg("%s: %s", what, e.message);
            check_selected(&all, &d, want, n, what);
            rbf_particle_data_free(&d);
            /* and compiled once, applied to a frame already read */
            o.select = NULL;
            assert_int_equal(rbf_read_particles(path, &o, &copy, &e), RBF_OK);
            assert_int_equal(rbf_selection_compile(sel, &s, &e), RBF_OK);
            assert_int_equal(rbf_selection_apply(s, &copy, &e), RBF_OK);
            check_selected(&all, &copy, want, n, what);
            rbf_selection_free(s);
            rbf_particle_data_free(&copy);
            checked++;
        }
    }
    fclose(f);
    rbf_particle_data_free(&all);
    assert_int_equal(files, 3);
    assert_int_equal(checked, 27);
}

/* A selection of a frame read without keep_labels frees the labels it needed. */
static void labels_only_when_asked(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    assert_int_equal(rbf_read_particles(IO_TEST_DATA "/select_adk.pdb.gz", &o, &d, &e), RBF_OK);
    assert_null(d.labels);
    assert_int_equal(d.n, 676);
    rbf_particle_data_free(&d);
    o.select = "name CA";
    assert_int_equal(rbf_read_particles(IO_TEST_DATA "/select_adk.pdb.gz", &o, &d, &e), RBF_OK);
    assert_null(d.labels);
    assert_int_equal(d.n, 45);
    rbf_particle_data_free(&d);
}

static const char pdb[] =
    "ATOM      1  N   ALA A   1       0.000   0.000   0.000  0.10  1.00           N\n"
    "ATOM      2  CA  ALA A   1       1.000   0.000   0.000  0.20  2.00           C\n"
    "ATOM      3  C   ALA A   2       2.000   0.000   0.000  0.30  3.00           C\n"
    "HETATM    4  O   HOH B   3       3.000   0.000   0.000  0.40  4.00           O\n"
    "HETATM    5 NA    NA B   4       4.000   0.000   0.000  0.50  5.00          NA\n";

/* Every per-particle array is compacted alike: value, attribute, field, radius. */
static void arrays_stay_together(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    o.value_mode = RBF_VALUE_COLUMN;
    o.value_column = "occupancy";
    o.attribute_column = "bfactor";
    o.field_mode = RBF_FIELD_ELEMENT;
    o.keep_labels = 1;
    o.select = "not name CA and not ions";
    assert_int_equal(read_text(pdb, RBF_FORMAT_PDB, &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 3);
    assert_true(d.xyz[0] == 0.0f && d.xyz[3] == 2.0f && d.xyz[6] == 3.0f);
    assert_true(d.value[0] == 0.1f && d.value[1] == 0.3f && d.value[2] == 0.4f);
    assert_true(d.attribute[0] == 1.0f && d.attribute[1] == 3.0f && d.attribute[2] == 4.0f);
    assert_int_equal(d.num_fields, 4); /* C N O Na: ids keep their meaning */
    assert_string_equal(d.field_names[d.field[0]], "N");
    assert_string_equal(d.field_names[d.field[1]], "C");
    assert_string_equal(d.field_names[d.field[2]], "O");
    assert_true(d.radius[1] == rbf_element_covalent_radius(6));
    assert_string_equal(d.labels[2].resname, "HOH");
    assert_string_equal(d.labels[2].chain, "B");
    assert_string_equal(d.labels[2].segid, "B"); /* no segment ids: the chains */
    assert_int_equal(d.labels[2].resid, 3);
    assert_int_equal(d.labels[2].index, 3);
    rbf_particle_data_free(&d);
    /* doubles too */
    o.positions_double = 1;
    o.select = "index 4 or resid 1 and name N";
    assert_int_equal(read_text(pdb, RBF_FORMAT_PDB, &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 1); /* (index 4 or resid 1) and name N */
    assert_true(d.xyz64[0] == 0.0);
    rbf_particle_data_free(&d);
    o.select = "index 4 or (resid 1 and name N)";
    assert_int_equal(read_text(pdb, RBF_FORMAT_PDB, &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 2);
    assert_true(d.xyz64[0] == 0.0 && d.xyz64[3] == 4.0);
    assert_int_equal(d.labels[1].z, 11);
    rbf_particle_data_free(&d);
}

static void expect_sel(const char *text, rbf_format f, const char *sel, rbf_status st,
                       const char *words)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    rbf_status got;
    o.select = sel;
    got = read_text(text, f, &o, &d, &e);
    if (got != st || !strstr(e.message, words))
        fail_msg("'%s': got %s '%s', expected %s with '%s'", sel, rbf_io_status_name(got),
                 e.message, rbf_io_status_name(st), words);
    assert_int_equal(d.n, 0);
    assert_null(d.xyz);
    assert_null(d.labels);
}

static void refusals(void **state)
{
    static char deep[400], many[80000];
    rbf_selection *s = (rbf_selection *)&s;
    rbf_io_error e;
    rbf_trajectory *t;
    rbf_read_options o = rbf_read_options_default();
    size_t i;
    (void)state;
    expect_sel(pdb, RBF_FORMAT_PDB, "name CA and foo 3", RBF_IO_ERR_SELECTION,
               "at character 13, 'foo': unknown keyword");
    expect_sel(pdb, RBF_FORMAT_PDB, "(name CA or (resid 1)", RBF_IO_ERR_SELECTION,
               "at character 22, end of text: ')' expected to close the '(' at character 1");
    expect_sel(pdb, RBF_FORMAT_PDB, "name CA)", RBF_IO_ERR_SELECTION,
               "at character 8, ')': ')' without a '(' before it");
    expect_sel(pdb, RBF_FORMAT_PDB, ")", RBF_IO_ERR_SELECTION, "')' without a '('");
    expect_sel(pdb, RBF_FORMAT_PDB, "()", RBF_IO_ERR_SELECTION,
               "at character 2, ')': ')' without a '(' before it");
    expect_sel(pdb, RBF_FORMAT_PDB, "", RBF_IO_ERR_SELECTION,
               "at character 1, end of text: a selection keyword expected");
    expect_sel(pdb, RBF_FORMAT_PDB, "resname XYZ", RBF_IO_ERR_SELECTION,
               "selection 'resname XYZ' selects none of the 5 particles");
    expect_sel(pdb, RBF_FORMAT_PDB, "name", RBF_IO_ERR_SELECTION,
               "'name' needs at least one value");
    expect_sel(pdb, RBF_FORMAT_PDB, "name CA resid 1", RBF_IO_ERR_SELECTION,
               "at character 9, 'resid': 'and' or 'or' expected");
    expect_sel(pdb, RBF_FORMAT_PDB, "resid 5:2", RBF_IO_ERR_SELECTION,
               "'5:2': range ends below its start");
    expect_sel(pdb, RBF_FORMAT_PDB, "resid A", RBF_IO_ERR_SELECTION,
               "'A': not an integer or a range");
    expect_sel(pdb, RBF_FORMAT_PDB, "resid 1 to", RBF_IO_ERR_SELECTION,
               "'to' needs an integer after it");
    expect_sel(pdb, RBF_FORMAT_PDB, "sphere 1 2 3", RBF_IO_ERR_SELECTION,
               "'sphere' needs four numbers");
    expect_sel(pdb, RBF_FORMAT_PDB, "sphere 1 2 3 -1", RBF_IO_ERR_SELECTION,
               "radius is negative");
    expect_sel(pdb, RBF_FORMAT_PDB, "box 0 1 0 1 1 0", RBF_IO_ERR_SELECTION,
               "at character 15, '0': z1 is below z0");
    expect_sel(pdb, RBF_FORMAT_PDB, "box 0 1 0 1 0 nan", RBF_IO_ERR_SELECTION,
               "not a finite number");
    expect_sel(pdb, RBF_FORMAT_PDB, "type 1", RBF_IO_ERR_SELECTION,
               "'type' needs atom types, and no particle of this pdb data has them");
    expect_sel("2\n\nSi 0 0 0\nO 1 0 0\n", RBF_FORMAT_XYZ, "name CA", RBF_IO_ERR_SELECTION,
               "'name' needs atom names, and no particle of this xyz data has them");
    expect_sel("2\n\nSi 0 0 0\nO 1 0 0\n", RBF_FORMAT_XYZ, "element C", RBF_IO_ERR_SELECTION,
               "selects none of the 2 particles");
    /* what an xyz file has: elements (case-insensitive, globs), index, regions */
    {
        rbf_particle_data d;
        o.select = "element si or sphere 1 0 0 0.5";
        assert_int_equal(read_text("3\n\nSi 0 0 0\nO 1 0 0\nO 5 0 0\n", RBF_FORMAT_XYZ, &o, &d,
                                   &e), RBF_OK);
        assert_int_equal(d.n, 2);
        rbf_particle_data_free(&d);
    }
    /* nesting and size are bounded, not a crash */
    for (i = 0; i < 70; i++)
        deep[i] = '(';
    strcpy(deep + 70, "all");
    expect_sel(pdb, RBF_FORMAT_PDB, deep, RBF_IO_ERR_SELECTION, "nested more than 64 deep");
    for (i = 0; i < 21; i++) /* 21 nots of all: none */
        memcpy(deep + 4 * i, "not ", 4);
    strcpy(deep + 4 * 21, "all");
    expect_sel(pdb, RBF_FORMAT_PDB, deep, RBF_IO_ERR_SELECTION, "selects none");
    for (i = 0; i < 70; i++)
        memcpy(deep + 4 * i, "not ", 4);
    strcpy(deep + 4 * 70, "all");
    expect_sel(pdb, RBF_FORMAT_PDB, deep, RBF_IO_ERR_SELECTION, "nested more than 64 deep");
    for (i = 0; i < 10001; i++)
        memcpy(many + 7 * i, "all or ", 7);
    strcpy(many + 7 * 10001, "all");
    expect_sel(pdb, RBF_FORMAT_PDB, many, RBF_IO_ERR_SELECTION,
               "more than 10000 terms and operators");
    /* a bad selection fails the trajectory's open, before any frame is read */
    o.select = "name (";
    assert_int_equal(rbf_trajectory_open(IO_TEST_DATA "/select_adk.pdb.gz", &o, &t, &e),
                     RBF_IO_ERR_SELECTION);
    assert_null(t);
    assert_non_null(strstr(e.message, "'name' needs at least one value"));
    /* arguments */
    assert_int_equal(rbf_selection_compile(NULL, &s, &e), RBF_ERR_NULL_ARGUMENT);
    assert_null(s);
    assert_non_null(strstr(e.message, "text is NULL"));
    assert_int_equal(rbf_selection_compile("all", NULL, &e), RBF_ERR_NULL_ARGUMENT);
    assert_int_equal(rbf_selection_apply(NULL, NULL, &e), RBF_ERR_NULL_ARGUMENT);
    assert_string_equal(rbf_io_status_name(RBF_IO_ERR_SELECTION), "RBF_IO_ERR_SELECTION");
    rbf_selection_free(NULL);
}

/* rbf_selection_match: the mask and count, on a trajectory's frames. */
static void match_mask(void **state)
{
    rbf_read_options o = label_options();
    rbf_particle_data d;
    rbf_io_error e;
    rbf_selection *s;
    unsigned char mask[5];
    size_t count;
    (void)state;
    assert_int_equal(read_text(pdb, RBF_FORMAT_PDB, &o, &d, &e), RBF_OK);
    assert_int_equal(rbf_selection_compile("water or chain A and resid 2", &s, &e), RBF_OK);
    assert_int_equal(rbf_selection_match(s, &d, mask, &count, &e), RBF_OK);
    assert_int_equal(count, 1); /* (water or chain A) and resid 2 */
    assert_int_equal(mask[2], 1);
    rbf_selection_free(s);
    assert_int_equal(rbf_selection_compile("protein", &s, &e), RBF_OK);
    assert_int_equal(rbf_selection_match(s, &d, mask, &count, &e), RBF_OK);
    assert_int_equal(count, 3);
    assert_true(mask[0] && mask[1] && mask[2] && !mask[3] && !mask[4]);
    rbf_selection_free(s);
    rbf_particle_data_free(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(mdanalysis_truth),
        cmocka_unit_test(labels_only_when_asked),
        cmocka_unit_test(arrays_stay_together),
        cmocka_unit_test(refusals),
        cmocka_unit_test(match_mask),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
