/* Selections (docs/selections.md), the evaluation: a compiled selection
 * (lib/io/select_parse.c) is matched per particle against its labels and
 * position, and applied to a particle set. */
#include "select_internal.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* MDAnalysis 2.11's ProteinSelection.prot_res (CHARMM, OPLS-AA, GROMOS, AMBER names). */
static const char *const protein_res[] = {
    "ALA", "ARG", "ASN", "ASP", "CYS", "GLN", "GLU", "GLY", "HSD", "HSE", "HSP", "ILE",
    "LEU", "LYS", "MET", "PHE", "PRO", "SER", "THR", "TRP", "TYR", "VAL", "ALAD", "HIS",
    "MSE", "ARGN", "ASPH", "CYS2", "CYSH", "QLN", "PGLU", "GLUH", "HIS1", "HISD", "HISE",
    "HISH", "LYSH", "ASN1", "CYS1", "HISA", "HISB", "HIS2", "HID", "HIE", "HIP", "ORN",
    "DAB", "LYN", "HYP", "CYM", "CYX", "ASH", "GLH", "ACE", "NME", "NALA", "NGLY", "NSER",
    "NTHR", "NLEU", "NILE", "NVAL", "NASN", "NGLN", "NARG", "NHID", "NHIE", "NHIP", "NTRP",
    "NPHE", "NTYR", "NGLU", "NASP", "NLYS", "NPRO", "NCYS", "NCYX", "NMET", "CALA", "CGLY",
    "CSER", "CTHR", "CLEU", "CILE", "CVAL", "CASF", "CASN", "CGLN", "CARG", "CHID", "CHIE",
    "CHIP", "CTRP", "CPHE", "CTYR", "CGLU", "CASP", "CLYS", "CPRO", "CCYS", "CCYX", "CMET",
    "CME", "ASF", NULL};
/* MDAnalysis 2.11's WaterSelection.water_res. */
static const char *const water_res[] = {"H2O", "HOH", "OH2", "HHO", "OHH", "T3P", "T4P",
                                        "T5P", "SOL", "WAT", "TIP", "TIP2", "TIP3", "TIP4",
                                        NULL};
/* Ours (MDAnalysis has no ions keyword): monatomic ions as GROMACS, CHARMM, AMBER and
 * the PDB name them. */
static const char *const ion_res[] = {
    "NA", "NA+", "Na+", "SOD", "K", "K+", "POT", "CL", "CL-", "Cl-", "CLA", "MG", "MG2",
    "Mg+", "CA", "CA2", "CAL", "Ca+", "ZN", "ZN2", "Zn+", "LI", "LI+", "Li+", "LIT", "RB",
    "RB+", "Rb+", "CS", "CS+", "Cs+", "CES", "F", "F-", "BR", "BR-", "Br-", "IOD", "I-",
    "BA", "BAR", "CD", "CD2", "MN", "FE2", "FE", "CO", "NI", "CU", "CU1", NULL};

/* -------------------------------------------------------------- evaluation */
/* Glob match of * and ? (case-insensitive when nocase), greedy with one backtrack
 * point, linear in practice. */
static int glob(const char *pat, const char *s, int nocase)
{
    const char *star = NULL, *resume = NULL;
    while (*s) {
        if (*pat == '*') {
            star = pat++;
            resume = s;
        } else if (*pat == '?' || *pat == *s ||
                   (nocase && *pat && tolower((unsigned char)*pat) == tolower((unsigned char)*s))) {
            pat++;
            s++;
        } else if (star) {
            pat = star + 1;
            s = ++resume;
        } else {
            return 0;
        }
    }
    while (*pat == '*')
        pat++;
    return *pat == '\0';
}

static int in_set(const char *const *set, const char *resname)
{
    for (; *set; set++)
        if (strcmp(*set, resname) == 0)
            return 1;
    return 0;
}

static double position(const rbf_particle_data *d, size_t i, int k)
{
    return d->xyz64 ? d->xyz64[3 * i + (size_t)k] : (double)d->xyz[3 * i + (size_t)k];
}

static const char *label_string(const rbf_atom_label *l, int op)
{
    switch (op) {
    case S_NAME: return l->name;
    case S_RESNAME: return l->resname;
    case S_CHAIN: return l->chain;
    case S_SEGID: return l->segid;
    default: return rbf_element_symbol(l->z);
    }
}

static int matches(const rbf_selection *s, int node, const rbf_particle_data *d, size_t i)
{
    const sel_node *n = &s->nodes[node];
    const rbf_atom_label *l = d->labels ? &d->labels[i] : NULL;
    size_t k;
    long long v;
    switch (n->op) {
    case S_ALL: return 1;
    case S_NOT: return !matches(s, n->a, d, i);
    case S_AND: return matches(s, n->a, d, i) && matches(s, n->b, d, i);
    case S_OR: return matches(s, n->a, d, i) || matches(s, n->b, d, i);
    case S_NAME: case S_RESNAME: case S_ELEMENT: case S_CHAIN: case S_SEGID:
        if (n->op == S_ELEMENT && l->z == 0)
            return 0;
        for (k = 0; k < n->count; k++)
            if (glob(s->patterns[n->first + k], label_string(l, n->op), n->op == S_ELEMENT))
                return 1;
        return 0;
    case S_RESID: case S_INDEX: case S_TYPE:
        v = n->op == S_RESID ? (long long)l->resid
            : n->op == S_TYPE ? (long long)l->type
            : l ? (long long)l->index : (long long)i;
        for (k = 0; k < n->count; k++)
            if (v >= s->ranges[n->first + k].lo && v <= s->ranges[n->first + k].hi)
                return 1;
        return 0;
    case S_PROTEIN: return in_set(protein_res, l->resname);
    case S_WATER: return in_set(water_res, l->resname);
    case S_IONS: return in_set(ion_res, l->resname);
    case S_SPHERE: {
        double r2 = 0.0;
        int a;
        for (a = 0; a < 3; a++) {
            double t = position(d, i, a) - n->geo[a];
            r2 += t * t;
        }
        return r2 <= n->geo[3] * n->geo[3];
    }
    default: { /* S_BOX */
        int a;
        for (a = 0; a < 3; a++) {
            double x = position(d, i, a);
            if (!(x >= n->geo[2 * a] && x <= n->geo[2 * a + 1]))
                return 0;
        }
        return 1;
    }
    }
}

/* Whether some particle has the label field a keyword reads; index and the regions
 * need none. */
static int data_has(const rbf_particle_data *d, int op)
{
    size_t i;
    if (op == S_ALL || op == S_NOT || op == S_AND || op == S_OR || op == S_INDEX ||
        op == S_SPHERE || op == S_BOX)
        return 1;
    if (!d->labels)
        return 0;
    for (i = 0; i < d->n; i++) {
        const rbf_atom_label *l = &d->labels[i];
        if ((op == S_ELEMENT && l->z) || (op == S_TYPE && l->type) ||
            (op == S_RESID && (l->resid || l->resname[0])) ||
            (op == S_CHAIN && l->chain[0]) || (op == S_SEGID && l->segid[0]) ||
            (op == S_NAME && l->name[0]) ||
            ((op == S_RESNAME || op >= S_PROTEIN) && l->resname[0]))
            return 1;
    }
    return 0;
}

static const char *what_needed(int op)
{
    switch (op) {
    case S_NAME: return "atom names";
    case S_ELEMENT: return "elements";
    case S_CHAIN: return "chain identifiers";
    case S_SEGID: return "segment ids";
    case S_RESID: return "residue numbers";
    case S_TYPE: return "atom types";
    default: return "residue names";
    }
}

static rbf_status match(const rbf_selection *sel, const rbf_particle_data *data,
                        unsigned char *mask, size_t *count, rbf_io_error *err)
{
    size_t i, c = 0;
    if (count)
        *count = 0;
    if (!sel || !data || !mask || !count)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL",
                       !sel ? "sel" : !data ? "data" : !mask ? "mask" : "count");
    for (i = 0; i < sel->n_nodes; i++)
        if (!data_has(data, sel->nodes[i].op)) {
            const char *word = io_selection_keyword(sel->nodes[i].op);
            return io_fail(err, RBF_IO_ERR_SELECTION, 0,
                           "selection '%s': '%s' needs %s, and no particle of this %s data "
                           "has them (docs/selections.md lists what each format has)",
                           sel->text, word, what_needed(sel->nodes[i].op),
                           rbf_format_name(data->format));
        }
    for (i = 0; i < data->n; i++)
        c += mask[i] = (unsigned char)matches(sel, sel->root, data, i);
    *count = c;
    return RBF_OK;
}

/* Moves the kept rows of an array of n rows of `row` bytes to its front. */
static void compact(void *a, size_t row, const unsigned char *mask, size_t n)
{
    unsigned char *b = (unsigned char *)a;
    size_t i, j = 0;
    if (!b)
        return;
    for (i = 0; i < n; i++)
        if (mask[i]) {
            if (i != j)
                memmove(b + j * row, b + i * row, row);
            j++;
        }
}

static rbf_status apply(const rbf_selection *sel, rbf_particle_data *data, rbf_io_error *err)
{
    unsigned char *mask;
    size_t count;
    rbf_status st;
    if (!sel || !data)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL", sel ? "data" : "sel");
    if (data->n == 0)
        return io_fail(err, RBF_ERR_NO_PARTICLES, 0, "the data holds no particles");
    if (!(mask = (unsigned char *)malloc(data->n)))
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for a selection mask");
    if ((st = match(sel, data, mask, &count, err)) == RBF_OK && count == 0)
        st = io_fail(err, RBF_IO_ERR_SELECTION, 0,
                     "selection '%s' selects none of the %zu particles", sel->text, data->n);
    if (st == RBF_OK && count < data->n) {
        compact(data->xyz, 3 * sizeof(float), mask, data->n);
        compact(data->xyz64, 3 * sizeof(double), mask, data->n);
        compact(data->radius, sizeof(float), mask, data->n);
        compact(data->value, sizeof(float), mask, data->n);
        compact(data->field, sizeof(uint32_t), mask, data->n);
        compact(data->attribute, sizeof(float), mask, data->n);
        compact(data->labels, sizeof(rbf_atom_label), mask, data->n);
        data->n = count;
    }
    free(mask);
    return st;
}

/* The public calls start a fresh error record; the readers' own use keeps the file name. */
static rbf_status do_selection_compile(const char *text, rbf_selection **out, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err)
        err = &scratch;
    io_error_reset(err, NULL);
    return io_selection_compile(text, out, err);
}

static rbf_status do_selection_match(const rbf_selection *sel, const rbf_particle_data *data,
                                     unsigned char *mask, size_t *count, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err)
        err = &scratch;
    io_error_reset(err, NULL);
    return match(sel, data, mask, count, err);
}

static rbf_status do_selection_apply(const rbf_selection *sel, rbf_particle_data *data,
                                     rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err)
        err = &scratch;
    io_error_reset(err, NULL);
    return apply(sel, data, err);
}

rbf_status io_apply_select(const rbf_read_options *opt, rbf_particle_data *out,
                           rbf_io_error *err)
{
    rbf_selection *sel;
    rbf_status st;
    if (!opt->select)
        return RBF_OK;
    if ((st = io_selection_compile(opt->select, &sel, err)) != RBF_OK)
        return st;
    st = apply(sel, out, err);
    rbf_selection_free(sel);
    if (st == RBF_OK && !opt->keep_labels) { /* asked only for the selection */
        free(out->labels);
        out->labels = NULL;
    }
    return st;
}

/* The public entry points: each failure also becomes the thread's last error
 * (rbf_last_error), worded as err says it (io_report, lib/io/io_error.c). */

rbf_status rbf_selection_compile(const char *text, rbf_selection **out, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err, do_selection_compile(text, out, err), "rbf_selection_compile");
}

rbf_status rbf_selection_match(const rbf_selection *sel, const rbf_particle_data *data,
                               unsigned char *mask, size_t *count, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err, do_selection_match(sel, data, mask, count, err), "rbf_selection_match");
}

rbf_status rbf_selection_apply(const rbf_selection *sel, rbf_particle_data *data,
                               rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err, do_selection_apply(sel, data, err), "rbf_selection_apply");
}
