/* The PDBx/mmCIF reader: MDAnalysisTests' mmCIF files against what MDAnalysis reads
 * from their PDB twins (positions within the PDB's 3-decimal rounding, names,
 * residue names and numbers, chains, elements, B-factors, occupancies, selection
 * counts), the models of a multi-model file against its rows counted by the truth
 * script (tests/io/data/dump_mda_mmcif.py writes argv[1] at test time), and small
 * files written here whose every value is checked by hand: quoting, text fields,
 * ? and ., columns in any order, name-value pairs, models, and the refusals. */
#include "io_test.h"

static const char *truth_path;

/* "-" in the truth is an empty string here. */
static const char *dash(const char *s)
{
    return strcmp(s, "-") == 0 ? "" : s;
}

static void check_case(FILE *f, const char *cif, size_t n)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d, occ;
    rbf_io_error err;
    char word[64], text[256];
    size_t i, count, bad = 0;
    o.keep_labels = 1;
    o.attribute_column = "bfactor";
    if (rbf_read_particles(cif, &o, &d, &err) != RBF_OK)
        fail_msg("%s: %s", cif, err.message);
    o.attribute_column = "occupancy";
    if (rbf_read_particles(cif, &o, &occ, &err) != RBF_OK)
        fail_msg("%s: %s", cif, err.message);
    assert_int_equal(d.format, RBF_FORMAT_MMCIF);
    if (d.n != n)
        fail_msg("%s: %zu atoms, MDAnalysis' read of the PDB twin %zu", cif, d.n, n);
    assert_non_null(d.labels);
    for (i = 0; i < n; i++) {
        char name[16], res[16], chain[8], el[8];
        long resid;
        double b, q, x[3];
        const rbf_atom_label *l = &d.labels[i];
        int k;
        assert_int_equal(fscanf(f, " atom %15s %15s %ld %7s %7s %lf %lf %lf %lf %lf", name,
                                res, &resid, chain, el, &b, &q, &x[0], &x[1], &x[2]), 10);
        /* the PDB writes 3 decimals: the same numbers, up to float rounding */
        for (k = 0; k < 3; k++)
            if (fabs(d.xyz[3 * i + k] - x[k]) > 5e-4 + 1e-6 * fabs(x[k]))
                fail_msg("%s atom %zu: coordinate %d %.5f, PDB %.3f", cif, i, k,
                         (double)d.xyz[3 * i + k], x[k]);
        if (strcmp(l->name, dash(name)) || strcmp(l->resname, dash(res)) ||
            l->resid != resid || strcmp(l->chain, dash(chain)) ||
            strcmp(l->segid, dash(chain)))
            fail_msg("%s atom %zu: %s %s %d %s/%s, PDB %s %s %ld %s", cif, i, l->name,
                     l->resname, (int)l->resid, l->chain, l->segid, name, res, resid, chain);
        if (strcmp(rbf_element_symbol(l->z), el) != 0 && bad++ < 5)
            print_message("%s atom %zu (%s): element %s, PDB %s\n", cif, i, l->name,
                          rbf_element_symbol(l->z), el);
        if (fabs(d.attribute[i] - b) > 5e-3 || fabs(occ.attribute[i] - q) > 5e-3)
            fail_msg("%s atom %zu: B %.3f occupancy %.3f, PDB %.2f %.2f", cif, i,
                     (double)d.attribute[i], (double)occ.attribute[i], b, q);
    }
    if (bad)
        fail_msg("%s: %zu of %zu elements differ from the PDB's", cif, bad, n);
    rbf_particle_data_free(&d);
    rbf_particle_data_free(&occ);
    o.attribute_column = NULL;
    while (fscanf(f, " %63s", word) == 1 && strcmp(word, "end") != 0) {
        rbf_status st;
        assert_string_equal(word, "select");
        assert_int_equal(fscanf(f, "%zu %255[^\n]", &count, text), 2);
        o.select = text;
        st = rbf_read_particles(cif, &o, &d, &err);
        if (count == 0) {
            assert_int_equal(st, RBF_IO_ERR_SELECTION);
            continue;
        }
        if (st != RBF_OK)
            fail_msg("%s select '%s': %s", cif, text, err.message);
        if (d.n != count)
            fail_msg("%s select '%s': %zu atoms, MDAnalysis %zu", cif, text, d.n, count);
        rbf_particle_data_free(&d);
    }
}

/* Every model of a multi-model file is a frame with the rows the truth counted. */
static void check_models(FILE *f, const char *cif)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_trajectory *t;
    rbf_particle_data d;
    rbf_io_error err;
    size_t want[64], m = 0, k;
    char rest[512], *p = rest;
    assert_non_null(fgets(rest, sizeof rest, f));
    for (;;) {
        char *end;
        unsigned long v = strtoul(p, &end, 10);
        if (end == p || m == 64)
            break;
        want[m++] = v;
        p = end;
    }
    assert_true(m >= 2);
    if (rbf_trajectory_open(cif, &o, &t, &err) != RBF_OK)
        fail_msg("%s: %s", cif, err.message);
    assert_int_equal(rbf_trajectory_frames(t), m);
    for (k = 0; k < m; k++) {
        assert_int_equal(rbf_trajectory_read(t, k, &d, &err), RBF_OK);
        if (d.n != want[k])
            fail_msg("%s model %zu: %zu atoms, %zu rows", cif, k, d.n, want[k]);
        rbf_particle_data_free(&d);
    }
    rbf_trajectory_close(t);
}

static void test_against_mdanalysis(void **state)
{
    FILE *f = fopen(truth_path, "r");
    char cif[512], line[256], word[16];
    size_t n;
    int cases = 0, multi = 0;
    (void)state;
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f)); /* the comment */
    while (fscanf(f, " %15s %511s", word, cif) == 2) {
        if (strcmp(word, "case") == 0) {
            assert_int_equal(fscanf(f, " atoms %zu", &n), 1);
            check_case(f, cif, n);
            cases++;
        } else {
            assert_string_equal(word, "models");
            check_models(f, cif);
            multi++;
        }
    }
    assert_true(feof(f));
    fclose(f);
    assert_true(cases >= 4);
    assert_true(multi >= 1);
}

/* Columns in another order than RCSB's, label_ items only for some, quoting, a text
 * field and comments in other categories, ? and ., an alternate location B left
 * out, two models. Every number below is the file's. */
static const char *const small =
    "data_test\n"
    "# a comment\n"
    "_struct.title\n"
    ";A title over lines\n"
    "loop_ with 'quotes' and _a.tag inside\n"
    ";\n"
    "_struct.pdbx_descriptor 'it''s \"fine\"'\n"
    "loop_\n"
    "_chem_comp.id\n"
    "_chem_comp.name\n"
    "ALA 'ALANINE'\n"
    "HOH\n"
    ";water\n"
    ";\n"
    "loop_\n"
    "_atom_site.group_PDB\n"
    "_atom_site.Cartn_z\n"
    "_atom_site.label_atom_id\n"
    "_atom_site.Cartn_x\n"
    "_atom_site.type_symbol\n"
    "_atom_site.Cartn_y\n"
    "_atom_site.label_alt_id\n"
    "_atom_site.label_comp_id\n"
    "_atom_site.label_asym_id\n"
    "_atom_site.auth_asym_id\n"
    "_atom_site.label_seq_id\n"
    "_atom_site.auth_seq_id\n"
    "_atom_site.B_iso_or_equiv\n"
    "_atom_site.occupancy\n"
    "_atom_site.pdbx_formal_charge\n"
    "_atom_site.pdbx_PDB_model_num\n"
    "ATOM 3.0 N 1.0 N 2.0 . ALA A B 1 7 10.5 1.00 ? 1\n"
    "ATOM -3.25 \"O5'\" 1.5 O 2.5 A ALA A B 1 7 11.25 0.60 1 1\n"
    "ATOM 9 'C1' 9 C 9 B ALA A B 1 7 99 0.40 ? 1 # conformer B: skipped\n"
    "HETATM 0.5 ZN 4\n"
    "ZN 5 . ZN C ? . ? 20 1 2 1\n"
    "ATOM 30 N 10 N 20 . ALA A B 1 7 10.5 1.00 ? 2\n"
    "ATOM 31 CA 11 C 21 . ALA A B 1 7 12.5 1.00 ? 2\n"
    "#\n"
    "loop_\n"
    "_atom_site_anisotrop.id\n"
    "1\n";

static void test_small_file(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    o.keep_labels = 1;
    o.attribute_column = "bfactor";
    o.field_mode = RBF_FIELD_ELEMENT;
    assert_int_equal(read_text(small, RBF_FORMAT_MMCIF, &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 3);
    assert_float_near(d.xyz[0], 1.0, 0);
    assert_float_near(d.xyz[1], 2.0, 0);
    assert_float_near(d.xyz[2], 3.0, 0);
    assert_float_near(d.xyz[3], 1.5, 0);
    assert_float_near(d.xyz[4], 2.5, 0);
    assert_float_near(d.xyz[5], -3.25, 0);
    assert_float_near(d.xyz[6], 4.0, 0); /* a row over two lines */
    assert_float_near(d.xyz[7], 5.0, 0);
    assert_float_near(d.xyz[8], 0.5, 0);
    assert_string_equal(d.labels[0].name, "N");
    assert_string_equal(d.labels[1].name, "O5'");
    assert_string_equal(d.labels[2].name, "ZN");
    assert_string_equal(d.labels[0].resname, "ALA");
    assert_string_equal(d.labels[2].resname, "ZN");
    assert_string_equal(d.labels[0].chain, "B"); /* auth_asym_id before label_asym_id */
    assert_string_equal(d.labels[2].chain, "C"); /* auth ? : the label one */
    assert_int_equal(d.labels[0].resid, 7);      /* auth_seq_id before label_seq_id */
    assert_int_equal(d.labels[2].resid, 0);      /* both ? and . */
    assert_int_equal(d.labels[0].index, 0);
    assert_int_equal(d.labels[1].index, 1);
    assert_int_equal(d.labels[2].index, 3); /* the skipped conformer counts */
    assert_int_equal(d.labels[0].z, 7);
    assert_int_equal(d.labels[1].z, 8);
    assert_int_equal(d.labels[2].z, 30);
    assert_float_near(d.attribute[1], 11.25, 0);
    assert_float_near(d.attribute[2], 20, 0);
    assert_int_equal(d.num_fields, 3); /* N O Zn */
    rbf_particle_data_free(&d);
    o.attribute_column = "charge"; /* ? is no charge */
    assert_int_equal(read_text(small, RBF_FORMAT_MMCIF, &o, &d, &e), RBF_OK);
    assert_float_near(d.attribute[0], 0, 0);
    assert_float_near(d.attribute[1], 1, 0);
    assert_float_near(d.attribute[2], 2, 0);
    rbf_particle_data_free(&d);
    o.attribute_column = "occupancy";
    o.frame = 1;
    assert_int_equal(read_text(small, RBF_FORMAT_MMCIF, &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 2);
    assert_float_near(d.xyz[3], 11, 0);
    assert_float_near(d.xyz[5], 31, 0);
    assert_int_equal(d.labels[1].index, 1); /* indices count within the model */
    rbf_particle_data_free(&d);
    o.frame = 2;
    expect_fail(small, RBF_FORMAT_MMCIF, &o, RBF_IO_ERR_MISSING, 0,
                "frame 2 requested, the file has 2 models");
    o.frame = 0;
    o.select = "element N and resid 7";
    assert_int_equal(read_text(small, RBF_FORMAT_MMCIF, &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 1);
    rbf_particle_data_free(&d);
    o.select = NULL;
    o.attribute_column = "nope";
    expect_fail(small, RBF_FORMAT_MMCIF, &o, RBF_IO_ERR_MISSING, 0, "Cartn_z label_atom_id");
    o.attribute_column = "_atom_site.Cartn_y"; /* an item by its own name */
    assert_int_equal(read_text(small, RBF_FORMAT_MMCIF, &o, &d, &e), RBF_OK);
    assert_float_near(d.attribute[1], 2.5, 0);
    rbf_particle_data_free(&d);
}

/* A trajectory of the models of a file on disk, compressed or not by name. */
static void test_models_as_frames(void **state)
{
    const char *p = write_tmp("models.cif", small, strlen(small));
    rbf_trajectory *t;
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    assert_int_equal(rbf_format_from_path("1abc.cif"), RBF_FORMAT_MMCIF);
    assert_int_equal(rbf_format_from_path("x/1ABC.CIF.gz"), RBF_FORMAT_MMCIF);
    assert_int_equal(rbf_format_from_path("1abc.mmcif"), RBF_FORMAT_MMCIF);
    assert_int_equal(rbf_format_from_name("mmcif"), RBF_FORMAT_MMCIF);
    assert_string_equal(rbf_format_name(RBF_FORMAT_MMCIF), "mmcif");
    assert_int_equal(rbf_trajectory_open(p, NULL, &t, &e), RBF_OK);
    assert_int_equal(rbf_trajectory_frames(t), 2);
    assert_int_equal(rbf_trajectory_read(t, 1, &d, &e), RBF_OK);
    assert_int_equal(d.n, 2);
    assert_float_near(d.xyz[0], 10, 0);
    rbf_particle_data_free(&d);
    assert_int_equal(rbf_trajectory_read(t, 0, &d, &e), RBF_OK);
    assert_int_equal(d.n, 3);
    rbf_particle_data_free(&d);
    rbf_trajectory_close(t);
    unlink(p);
}

/* One atom as name-value pairs (how writers put a one-row category), no models. */
static void test_pairs(void **state)
{
    static const char *const one =
        "data_one\n_atom_site.group_PDB HETATM\n_atom_site.type_symbol Na\n"
        "_atom_site.label_atom_id NA\n_atom_site.Cartn_x 1.5(2)\n_atom_site.Cartn_y -2\n"
        "_atom_site.Cartn_z 3e1\n_atom_site.label_comp_id NA\n";
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    o.keep_labels = 1;
    assert_int_equal(read_text(one, RBF_FORMAT_MMCIF, &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 1);
    assert_float_near(d.xyz[0], 1.5, 0); /* the uncertainty (2) dropped */
    assert_float_near(d.xyz[1], -2, 0);
    assert_float_near(d.xyz[2], 30, 0);
    assert_int_equal(d.labels[0].z, 11);
    assert_float_near(d.radius ? d.radius[0] : d.const_radius,
                      rbf_element_covalent_radius(11), 1e-6);
    rbf_particle_data_free(&d);
}

#define HEAD "data_x\nloop_\n_atom_site.type_symbol\n_atom_site.Cartn_x\n" \
             "_atom_site.Cartn_y\n_atom_site.Cartn_z\n"

static void test_refusals(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    (void)state;
    expect_fail(HEAD "C 1 2 3\nC 1 2\n", RBF_FORMAT_MMCIF, NULL, RBF_IO_ERR_TRUNCATED, 8,
                "ends inside a row (3 of its 4 values)");
    expect_fail(HEAD "C 1 ? 3\n", RBF_FORMAT_MMCIF, NULL, RBF_IO_ERR_PARSE, 7,
                "y (_atom_site.Cartn_y) is '?' (no value)");
    expect_fail(HEAD "C 1 2x 3\n", RBF_FORMAT_MMCIF, NULL, RBF_IO_ERR_PARSE, 7,
                "'2x', not a finite number");
    expect_fail(HEAD "C 1 2 'x\n", RBF_FORMAT_MMCIF, NULL, RBF_IO_ERR_PARSE, 7,
                "the string opened by ' at character 7 is not closed");
    expect_fail(HEAD "C 1 2 3\n;never closed\n", RBF_FORMAT_MMCIF, NULL, RBF_IO_ERR_TRUNCATED,
                8, "text field opened by ';' here is not closed");
    expect_fail(HEAD "Qq 1 2 3\n", RBF_FORMAT_MMCIF, NULL, RBF_IO_ERR_UNKNOWN_ELEMENT, 7,
                "unknown element 'Qq'");
    expect_fail("data_x\nloop_\n_atom_site.Cartn_x\n_atom_site.Cartn_y\n1 2\n",
                RBF_FORMAT_MMCIF, NULL, RBF_IO_ERR_MISSING, 5,
                "_atom_site has no Cartn_z (positions); its items: Cartn_x Cartn_y");
    expect_fail("data_x\nloop_\n_atom_site_label\n_atom_site_fract_x\nC1 0.5\n",
                RBF_FORMAT_MMCIF, NULL, RBF_IO_ERR_FORMAT, 4, "small-molecule (coreCIF)");
    expect_fail("data_x\n_cell.length_a 1\n", RBF_FORMAT_MMCIF, NULL, RBF_ERR_NO_PARTICLES, 0,
                "no _atom_site rows");
    expect_fail("data_x\n_cell.length_a\n", RBF_FORMAT_MMCIF, NULL, RBF_IO_ERR_PARSE, 2,
                "a data name without its value");
    expect_fail("1 2 3\n", RBF_FORMAT_MMCIF, NULL, RBF_IO_ERR_PARSE, 1,
                "value '1' without a data name");
    o.value_mode = RBF_VALUE_MASS;
    expect_fail(HEAD "C 1 2 3\n", RBF_FORMAT_MMCIF, &o, RBF_IO_ERR_MISSING, 0, "no masses");
    o.value_mode = RBF_VALUE_COLUMN;
    o.npy_values = "v.npy"; /* a side file, no item */
    expect_fail(HEAD "C 1 2 3\n", RBF_FORMAT_MMCIF, &o, RBF_ERR_BAD_PARAMETER, 0,
                "set value_column");
    o.npy_values = NULL;
    o.value_column = "occupancy";
    expect_fail(HEAD "C 1 2 3\n", RBF_FORMAT_MMCIF, &o, RBF_IO_ERR_MISSING, 0,
                "value column 'occupancy': _atom_site has no item occupancy");
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_small_file),  cmocka_unit_test(test_models_as_frames),
        cmocka_unit_test(test_pairs),       cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_against_mdanalysis),
    };
    if (argc < 2) {
        fprintf(stderr, "usage: %s TRUTH (written by dump_mda_mmcif.py)\n", argv[0]);
        return 2;
    }
    truth_path = argv[1];
    return cmocka_run_group_tests(tests, NULL, NULL);
}
