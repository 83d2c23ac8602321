/* PDB: fixed columns, element columns and the atom-name fallback, models, altlocs. */
#include "io_test.h"

int io_element_from_name(const char *name4, const char *residue, char sym[3]);

/* Columns:          1         2         3         4         5         6         7         8
 *          12345678901234567890123456789012345678901234567890123456789012345678901234567890 */
static const char *pdb =
    "HEADER    TEST\n"
    "ATOM      1  CA  ALA A   1      11.104   6.134  -6.504  1.00 20.00           C\n"
    "ATOM      2  OXT ALA A   1      12.000   7.000  -5.000  0.50 30.00\n"
    "HETATM    3 CA    CA A 101       1.000   2.000   3.000  1.00 40.00\n"
    "ATOM      4 HG21 THR A   2       0.500   0.250   0.125  1.00 10.00\n"
    "ATOM      5 1HB2 THR A   2      -0.500   0.250   0.125  1.00 10.00\n"
    "ATOM      6  N  BALA A   3       9.000   9.000   9.000  1.00 10.00           N\n"
    "ATOM      7 FE   HEM A   4       4.000   4.000   4.000  1.00 10.00          FE2+\n"
    "END\n"
    "ATOM      8  C   ALA A   9      99.000  99.000  99.000  1.00 10.00           C\n";

static void records_and_fallbacks(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    o.field_mode = RBF_FIELD_ELEMENT;
    assert_int_equal(read_text(pdb, RBF_FORMAT_PDB, &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 6); /* altloc B and everything after END are skipped */
    assert_float_equal(d.xyz[0], 11.104f, 0);
    assert_float_equal(d.xyz[2], -6.504f, 0);
    assert_float_equal(d.xyz[3 * 5 + 1], 4.0f, 0);
    assert_int_equal(d.num_fields, 5); /* H C O Ca Fe */
    assert_string_equal(d.field_names[0], "H");
    assert_string_equal(d.field_names[1], "C");
    assert_string_equal(d.field_names[2], "O");
    assert_string_equal(d.field_names[3], "Ca");
    assert_string_equal(d.field_names[4], "Fe");
    assert_int_equal(d.field[0], 1); /* " CA " in ATOM: carbon */
    assert_int_equal(d.field[1], 2); /* " OXT": oxygen */
    assert_int_equal(d.field[2], 3); /* "CA  " HETATM: calcium */
    assert_int_equal(d.field[3], 0); /* "HG21": hydrogen, not mercury */
    assert_int_equal(d.field[4], 0); /* "1HB2": hydrogen */
    assert_int_equal(d.field[5], 4); /* element columns "FE" (charge after it) */
    assert_float_equal(d.radius[2], 1.76f, 0);
    rbf_particle_data_free(&d);
}

static void columns_as_values(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    o.value_mode = RBF_VALUE_COLUMN;
    o.value_column = "bfactor";
    o.radius_mode = RBF_RADIUS_COLUMN;
    o.radius_column = "occupancy";
    assert_int_equal(read_text(pdb, RBF_FORMAT_PDB, &o, &d, &e), RBF_OK);
    assert_float_equal(d.value[0], 20.0f, 0);
    assert_float_equal(d.value[2], 40.0f, 0);
    assert_float_equal(d.radius[1], 0.5f, 0);
    rbf_particle_data_free(&d);
    o.value_column = "charge";
    expect_fail(pdb, RBF_FORMAT_PDB, &o, RBF_IO_ERR_MISSING, 0, "occupancy");
}

static const char *models =
    "MODEL        1\n"
    "ATOM      1  O   HOH A   1       0.000   0.000   0.000  1.00  0.00           O\n"
    "ENDMDL\n"
    "MODEL        2\n"
    "ATOM      1  O   HOH A   1       1.000   0.000   0.000  1.00  0.00           O\n"
    "ATOM      2  H1  HOH A   1       1.500   0.000   0.000  1.00  0.00           H\n"
    "ENDMDL\n"
    "END\n";

static void multi_model(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    assert_int_equal(read_text(models, RBF_FORMAT_PDB, &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 1);
    rbf_particle_data_free(&d);
    o.frame = 1;
    assert_int_equal(read_text(models, RBF_FORMAT_PDB, &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 2);
    assert_float_equal(d.xyz[3], 1.5f, 0);
    rbf_particle_data_free(&d);
    o.frame = 2;
    expect_fail(models, RBF_FORMAT_PDB, &o, RBF_IO_ERR_MISSING, 0, "frame 2 requested, the file has 2 models (frames count from 0: 0 to 1)");
    o.frame = 1;
    expect_fail(pdb, RBF_FORMAT_PDB, &o, RBF_IO_ERR_MISSING, 0, "the file has 1");
}

static void bad_records(void **state)
{
    (void)state;
    expect_fail("ATOM      1  CA  ALA A   1      11.104   6.134\n", RBF_FORMAT_PDB, NULL,
                RBF_IO_ERR_PARSE, 1, "coordinates need 54");
    expect_fail("REMARK\nATOM      1  CA  ALA A   1      11.104   6.1x4  -6.504\n", RBF_FORMAT_PDB,
                NULL, RBF_IO_ERR_PARSE, 2, "y in columns 39-46");
    expect_fail("ATOM      1  CA  ALA A   1         nan   6.134  -6.504\n", RBF_FORMAT_PDB, NULL,
                RBF_ERR_NONFINITE_POSITION, 1, "coordinate x");
    expect_fail("ATOM      1  QQ  ALA A   1       1.000   6.134  -6.504  1.00 20.00          QQ\n",
                RBF_FORMAT_PDB, NULL, RBF_IO_ERR_UNKNOWN_ELEMENT, 1, "'QQ'");
    expect_fail("HEADER\nREMARK \xe9t\xe9\n", RBF_FORMAT_PDB, NULL, RBF_IO_ERR_ENCODING, 2,
                "0xe9");
    expect_fail("HEADER only\n", RBF_FORMAT_PDB, NULL, RBF_ERR_NO_PARTICLES, 0, "no ATOM");
    expect_fail("", RBF_FORMAT_PDB, NULL, RBF_ERR_NO_PARTICLES, 0, "no ATOM");
}

/* A CHARMM-style protein PDB (left-justified names, no element columns; written by
 * make_charmm_pdb.py from MDAnalysisTests' adenylate kinase) against the elements
 * of the PSF masses: "CA" carbon, "NE"/"NZ" nitrogen, "HG1" hydrogen, "SG"/"SD"
 * sulfur, "OG" oxygen, ions SOD/CLA and a calcium HETATM. */
static void charmm_names_give_psf_elements(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    char line[16];
    FILE *truth = fopen(IO_TEST_DATA "/charmm_adk.elements", "r");
    size_t i = 0, wrong = 0;
    (void)state;
    assert_non_null(truth);
    o.field_mode = RBF_FIELD_ELEMENT;
    assert_int_equal(rbf_read_particles(IO_TEST_DATA "/charmm_adk.pdb", &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 308);
    assert_non_null(d.field);
    while (fgets(line, sizeof line, truth)) {
        line[strcspn(line, "\n")] = '\0';
        assert_true(i < d.n);
        if (strcmp(d.field_names[d.field[i]], line) != 0) {
            print_message("atom %zu: read %s, PSF mass says %s\n", i + 1,
                          d.field_names[d.field[i]], line);
            wrong++;
        }
        i++;
    }
    fclose(truth);
    assert_int_equal(i, d.n);
    assert_int_equal(wrong, 0);
    rbf_particle_data_free(&d);
}

/* Name rules one by one: the residue decides the ambiguous names. */
static void names_by_residue(void **state)
{
    static const struct { const char *name, *res, *el; } cases[] = {
        {"CA  ", "ALA", "C"}, {" CA ", "ALA", "C"}, {"NE  ", "ARG", "N"}, {"HG  ", "SER", "H"},
        {"SG  ", "CYS", "S"}, {"OG  ", "SER", "O"}, {"CD1 ", "LEU", "C"}, {"HE2 ", "HSE", "H"},
        {"OH2 ", "TIP3", "O"}, {"1HB2", "ALA", "H"}, {"P   ", "DA", "P"},
        {"CA  ", "CA", "Ca"}, {"ZN  ", "ZN", "Zn"}, {"MG  ", "MG", "Mg"}, {"SOD ", "SOD", "Na"},
        {"POT ", "POT", "K"}, {"CLA ", "CLA", "Cl"}, {"NA  ", "NA", "Na"},
        {"FE  ", "HEM", "Fe"}, {"NA  ", "HEM", "N"}, {"CL1 ", "LIG", "Cl"},
        {"HG1 ", "LIG", "H"}, {"HG21", "LIG", "H"}, {"CD  ", "LIG", "C"}, {" CA ", "LIG", "C"},
        {"C21 ", "POPC", "C"}, {"O11 ", "POPC", "O"}};
    size_t i;
    char sym[3];
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int z = io_element_from_name(cases[i].name, cases[i].res, sym);
        if (strcmp(rbf_element_symbol(z), cases[i].el) != 0)
            print_error("'%s' in %s: got %s, expected %s\n", cases[i].name, cases[i].res,
                        rbf_element_symbol(z), cases[i].el);
        assert_string_equal(rbf_element_symbol(z), cases[i].el);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(records_and_fallbacks), cmocka_unit_test(columns_as_values),
        cmocka_unit_test(multi_model), cmocka_unit_test(bad_records),
        cmocka_unit_test(charmm_names_give_psf_elements), cmocka_unit_test(names_by_residue),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
