/* Virtual sites (rbf_read_options.keep_virtual_sites): the massless sites of 4- and
 * 5-site water models are dropped by default and counted, or kept as element X with
 * the constant radius. Truth: the TIP4P sample (an excerpt of MDAnalysisTests'
 * adk_oplsaa.gro) has exactly the 150 MW atoms MDAnalysis' "name MW" selects
 * (selections.truth), and reading it used to fail with "unknown element". */
#include "io_test.h"

#define TIP4P IO_TEST_DATA "/select_tip4p.gro.gz"

/* The indices MDAnalysis gives for `sel` in `file` (selections.truth). */
static size_t truth_indices(const char *file, const char *sel, uint32_t *ix, size_t cap)
{
    FILE *f = fopen(IO_TEST_DATA "/selections.truth", "r");
    static char line[1 << 16];
    int in_file = 0, hit = 0;
    size_t n = 0;
    assert_non_null(f);
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = '\0';
        if (strncmp(line, "file ", 5) == 0)
            in_file = strncmp(line + 5, file, strlen(file)) == 0;
        else if (in_file && strncmp(line, "select ", 7) == 0)
            hit = strcmp(line + 7, sel) == 0;
        else if (in_file && hit && strncmp(line, "indices ", 8) == 0) {
            char *tok;
            for (tok = strtok(line + 8, " "); tok; tok = strtok(NULL, " ")) {
                unsigned long a = strtoul(tok, NULL, 10), b = a;
                if (strchr(tok, '-'))
                    b = strtoul(strchr(tok, '-') + 1, NULL, 10);
                for (; a <= b && n < cap; a++)
                    ix[n++] = (uint32_t)a;
            }
            break;
        }
    }
    fclose(f);
    return n;
}

static void tip4p_dropped_by_default(void **state)
{
    static uint32_t mw[4096];
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d, all;
    rbf_io_error e;
    size_t n_mw = truth_indices("select_tip4p.gro.gz", "name MW", mw, 4096), i, j = 0, k = 0;
    (void)state;
    assert_int_equal(n_mw, 150);
    o.keep_labels = 1;
    if (rbf_read_particles(TIP4P, &o, &d, &e) != RBF_OK)
        fail_msg("%s", e.message);
    assert_int_equal(d.virtual_sites, 150);
    o.keep_virtual_sites = 1;
    assert_int_equal(rbf_read_particles(TIP4P, &o, &all, &e), RBF_OK);
    assert_int_equal(all.virtual_sites, 0);
    assert_int_equal(all.n, d.n + 150);
    /* the dropped atoms are exactly MDAnalysis' MW atoms; the rest are all kept */
    for (i = 0; i < all.n; i++) {
        if (k < n_mw && all.labels[i].index == mw[k]) {
            assert_string_equal(all.labels[i].name, "MW");
            assert_int_equal(all.labels[i].z, 0);
            assert_true(all.radius[i] == o.radius); /* kept as X with the constant radius */
            k++;
            continue;
        }
        assert_true(j < d.n);
        assert_int_equal(d.labels[j].index, all.labels[i].index);
        assert_true(d.xyz[3 * j] == all.xyz[3 * i] && d.xyz[3 * j + 2] == all.xyz[3 * i + 2]);
        assert_int_not_equal(d.labels[j].z, 0); /* every atom kept has its element */
        j++;
    }
    assert_int_equal(k, 150);
    assert_int_equal(j, d.n);
    rbf_particle_data_free(&d);
    rbf_particle_data_free(&all);
}

/* GROMACS' NA in residue NA+ is sodium (it was read as nitrogen). */
static void ion_residue_with_charge(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    size_t i, na = 0;
    (void)state;
    o.keep_labels = 1;
    o.select = "ions";
    assert_int_equal(rbf_read_particles(TIP4P, &o, &d, &e), RBF_OK);
    for (i = 0; i < d.n; i++)
        na += d.labels[i].z == 11;
    assert_int_equal(na, 4);
    assert_int_equal(d.n, 4);
    rbf_particle_data_free(&d);
}

/* TIP4P (M, MW, OM), TIP5P (LP1, LP2, EP1) and AMBER's EPW; a ligand lone pair LP1;
 * the real atoms of the same residues, and an "M"-named atom outside water with an
 * element column, are kept. */
static void pdb_models(void **state)
{
    static const char pdb[] =
        "HETATM    1  OW  SOL     1       0.000   0.000   0.000  1.00  0.00\n"
        "HETATM    2  HW1 SOL     1       0.957   0.000   0.000  1.00  0.00\n"
        "HETATM    3  HW2 SOL     1      -0.240   0.927   0.000  1.00  0.00\n"
        "HETATM    4  MW  SOL     1       0.010   0.010   0.000  1.00  0.00\n"
        "HETATM    5  OH2 TIP4    2       5.000   0.000   0.000  1.00  0.00\n"
        "HETATM    6  OM  TIP4    2       5.010   0.010   0.000  1.00  0.00\n"
        "HETATM    7  M   HOH     3       9.000   0.000   0.000  1.00  0.00\n"
        "HETATM    8  O   T5P     4      12.000   0.000   0.000  1.00  0.00\n"
        "HETATM    9  LP1 T5P     4      12.300   0.300   0.000  1.00  0.00\n"
        "HETATM   10  LP2 T5P     4      12.300  -0.300   0.000  1.00  0.00\n"
        "HETATM   11  EPW WAT     5      15.000   0.000   0.000  1.00  0.00\n"
        "HETATM   12  LP1 LIG     6      20.000   0.000   0.000  1.00  0.00\n"
        "HETATM   13 MG    MG     7      25.000   0.000   0.000  1.00  0.00          MG\n";
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    o.keep_labels = 1;
    if (read_text(pdb, RBF_FORMAT_PDB, &o, &d, &e) != RBF_OK)
        fail_msg("%s", e.message);
    assert_int_equal(d.n, 6);
    assert_int_equal(d.virtual_sites, 7);
    assert_int_equal(d.labels[3].index, 4);  /* OH2 */
    assert_int_equal(d.labels[4].index, 7);  /* the T5P oxygen */
    assert_int_equal(d.labels[5].z, 12);     /* magnesium, by its element column */
    rbf_particle_data_free(&d);
    o.keep_virtual_sites = 1;
    o.field_mode = RBF_FIELD_ELEMENT;
    assert_int_equal(read_text(pdb, RBF_FORMAT_PDB, &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 13);
    assert_int_equal(d.virtual_sites, 0);
    assert_string_equal(d.field_names[d.field[3]], "X");
    rbf_particle_data_free(&d);
    /* a file of sites only says so */
    o.keep_virtual_sites = 0;
    expect_fail("HETATM    4  MW  SOL     1       0.010   0.010   0.000  1.00  0.00\n",
                RBF_FORMAT_PDB, &o, RBF_ERR_NO_PARTICLES, 0, "but virtual sites");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(tip4p_dropped_by_default),
        cmocka_unit_test(ion_residue_with_charge),
        cmocka_unit_test(pdb_models),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
