/* libFuzzer target for the selection language (lib/io/select.c): the input is the
 * selection text. A text that compiles is applied to a small PDB frame with labels
 * and to a DCD-like frame without them (positions only); either it is refused with
 * a message and the data untouched, or the atoms kept are exactly those
 * rbf_selection_match marks, in order, with their own positions and labels. */
#include "fuzz_check.h"

#include <stdint.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char pdb[] =
    "ATOM      1  N   ALA A   1       0.000   0.000   0.000  1.00  0.00      PRO  N\n"
    "ATOM      2  CA  ALA A   1       1.000   1.000   0.000  1.00  0.00      PRO  C\n"
    "ATOM      3  CB BALA A   1       1.000   1.000   9.000  1.00  0.00      PRO  C\n"
    "ATOM      4  C   GLY A   2       2.000  -1.000   0.500  1.00  0.00      PRO  C\n"
    "HETATM    5  OW  SOL B 300       3.000   0.000   4.000  1.00  0.00      WAT  O\n"
    "HETATM    6  MW  SOL B 300       3.100   0.100   4.000  1.00  0.00      WAT\n"
    "HETATM    7 NA    NA C 301      -4.000   2.000   1.000  1.00  0.00           NA\n"
    "HETATM    8 CL   CLA C 302      10.000 -20.000   3.000  1.00  0.00          CL\n";

static void check(const rbf_selection *s, const rbf_particle_data *all)
{
    rbf_particle_data d;
    rbf_io_error e;
    unsigned char mask[16];
    size_t count, i, j = 0;
    rbf_status st;
    memset(&d, 0, sizeof d);
    if (all->n > sizeof mask)
        abort();
    /* a copy of all's arrays to select from */
    d = *all; /* sharing nothing with all: the arrays apply compacts are copies or NULL */
    d.xyz64 = NULL;
    d.radius = d.value = d.attribute = NULL;
    d.field = NULL;
    d.xyz = (float *)malloc(3 * all->n * sizeof(float));
    d.labels = all->labels ? (rbf_atom_label *)malloc(all->n * sizeof(rbf_atom_label)) : NULL;
    if (!d.xyz || (all->labels && !d.labels))
        abort();
    memcpy(d.xyz, all->xyz, 3 * all->n * sizeof(float));
    if (d.labels)
        memcpy(d.labels, all->labels, all->n * sizeof(rbf_atom_label));
    st = rbf_selection_match(s, all, mask, &count, &e);
    if (st != RBF_OK) {
        if (st != RBF_IO_ERR_SELECTION || !e.message[0] ||
            rbf_selection_apply(s, &d, &e) != st || d.n != all->n)
            abort();
    } else {
        st = rbf_selection_apply(s, &d, &e);
        if (count == 0 ? (st != RBF_IO_ERR_SELECTION || d.n != all->n)
                       : (st != RBF_OK || d.n != count))
            abort();
        for (i = 0; st == RBF_OK && i < all->n; i++) {
            if (!mask[i])
                continue;
            if (memcmp(&d.xyz[3 * j], &all->xyz[3 * i], 3 * sizeof(float)) ||
                (d.labels && memcmp(&d.labels[j], &all->labels[i], sizeof *d.labels)))
                abort();
            j++;
        }
    }
    free(d.xyz);
    free(d.labels);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static rbf_particle_data labelled, bare;
    static int ready;
    rbf_selection *s;
    rbf_io_error e;
    char *text = (char *)malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    if (!ready) {
        rbf_read_options o = rbf_read_options_default();
        o.format = RBF_FORMAT_PDB;
        o.keep_labels = 1;
        o.unknown_element_ok = 1;
        if (rbf_read_particles_mem(pdb, sizeof pdb - 1, "fuzz.pdb", &o, &labelled, &e) != RBF_OK)
            abort();
        o.keep_labels = 0;
        if (rbf_read_particles_mem(pdb, sizeof pdb - 1, "fuzz.pdb", &o, &bare, &e) != RBF_OK)
            abort();
        ready = 1;
    }
    if (rbf_selection_compile(text, &s, &e) != RBF_OK) {
        if (s || !e.message[0])
            abort();
    } else {
        check(s, &labelled);
        check(s, &bare);
        rbf_selection_free(s);
    }
    free(text);
    return 0;
}
