/* Elements of a LAMMPS data file without labels, guessed from its masses: a
 * CHARMM-converted system (an excerpt of MDAnalysisTests' ifabp_apo_100mM.data, 32
 * types) against lammps_masses.truth, written by make_lammps_masses.py from
 * MDAnalysis (the atoms' types as its parser reads them, each type's element by
 * MDAnalysis' own mass table). Before, every type had no element and every radius
 * was 1. Plus the masses no element has: refused as before. */
#include "io_test.h"

#define IFABP IO_TEST_DATA "/charmm_ifabp.data.gz"

static void charmm_masses(void **state)
{
    FILE *f = fopen(IO_TEST_DATA "/lammps_masses.truth", "r");
    static char line[1 << 16];
    char element[33][4];
    static unsigned types[4096];
    unsigned long atoms = 0;
    size_t n = 0, i;
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    assert_non_null(f);
    memset(element, 0, sizeof element);
    while (fgets(line, sizeof line, f)) {
        unsigned t;
        double m;
        char el[4];
        if (sscanf(line, "atoms %lu", &atoms) == 1)
            continue;
        if (sscanf(line, "type %u mass %lf element %3s", &t, &m, el) == 3) {
            assert_true(t >= 1 && t <= 32);
            strcpy(element[t], el);
        } else if (strncmp(line, "types ", 6) == 0) {
            char *tok;
            for (tok = strtok(line + 6, " \n"); tok; tok = strtok(NULL, " \n"))
                types[n++] = (unsigned)strtoul(tok, NULL, 10);
        }
    }
    fclose(f);
    assert_int_equal(n, atoms);
    o.keep_labels = 1;
    o.field_mode = RBF_FIELD_ELEMENT;
    if (rbf_read_particles(IFABP, &o, &d, &e) != RBF_OK)
        fail_msg("%s", e.message);
    assert_int_equal(d.n, atoms);
    assert_non_null(d.radius); /* covalent radii, not the constant 1 */
    assert_int_equal(d.num_fields, 7); /* H C N O Na S Cl */
    for (i = 0; i < d.n; i++) {
        unsigned t = types[i];
        int z = rbf_element_from_symbol(element[t], strlen(element[t]));
        assert_int_equal(d.labels[i].type, t);
        assert_int_not_equal(z, 0);
        if (strcmp(d.field_names[d.field[i]], element[t]) != 0)
            fail_msg("atom %zu of type %u: %s, MDAnalysis' masses %s", i, t,
                     d.field_names[d.field[i]], element[t]);
        assert_true(d.radius[i] == rbf_element_covalent_radius(z));
    }
    rbf_particle_data_free(&d);
}

static void masses_no_element_has(void **state)
{
    static const char head[] = "x\n\n3 atoms\n3 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n"
                               "0 1 zlo zhi\n\nMasses\n\n";
    static const char atoms[] = "\nAtoms # atomic\n\n1 1 0 0 0\n2 2 0.5 0 0\n3 3 0 0.5 0\n";
    char text[512];
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    (void)state;
    /* united-atom CH2 (14.027, not N), repartitioned H (3.024), real units / 1000 */
    snprintf(text, sizeof text, "%s1 14.027\n2 3.024\n3 0.0010078\n%s", head, atoms);
    o.field_mode = RBF_FIELD_ELEMENT;
    expect_fail(text, RBF_FORMAT_LAMMPS_DATA, &o, RBF_IO_ERR_UNKNOWN_ELEMENT, 17,
                "type 1 has no element (its mass 14.027 is no element's");
    /* a label wins over the mass; the rest by their masses */
    snprintf(text, sizeof text, "%s1 14.027 # C\n2 1.008\n3 195.08\n%s", head, atoms);
    assert_int_equal(read_text(text, RBF_FORMAT_LAMMPS_DATA, &o, &d, &e), RBF_OK);
    assert_int_equal(d.num_fields, 3);
    assert_string_equal(d.field_names[d.field[0]], "C");
    assert_string_equal(d.field_names[d.field[1]], "H");
    assert_string_equal(d.field_names[d.field[2]], "Pt");
    rbf_particle_data_free(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(charmm_masses),
        cmocka_unit_test(masses_no_element_has),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
