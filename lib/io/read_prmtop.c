/* AMBER PRMTOP / parm7 topologies (the "%FLAG" format of Amber 7 and later): each
 * section is "%FLAG NAME", "%FORMAT(NtW.D)" (N items of width W per line: a text,
 * I integer, E/F real), then its items. Read: POINTERS (NATOM first, NRES 12th),
 * ATOM_NAME, CHARGE (in e times 18.2223, Amber's unit; divided back to e), MASS,
 * ATOM_TYPE_INDEX (label.type), ATOMIC_NUMBER (newer files), RESIDUE_LABEL and
 * RESIDUE_POINTER (the first atom of each residue). Residues are numbered 1..NRES,
 * as MDAnalysis does; a PRMTOP has no segments (MDAnalysis' placeholder "SYSTEM"
 * is not a segment of the file): segid stays "". Other sections are skipped. */
#include "io_internal.h"

#include <stdlib.h>
#include <string.h>

#define AMBER_CHARGE_UNIT 18.2223 /* sqrt of Coulomb's constant in kcal/mol A / e^2 */

enum { S_NONE, S_POINTERS, S_NAME, S_CHARGE, S_MASS, S_TYPE, S_Z, S_RESNAME, S_RESPTR,
       S_COUNT };

typedef struct prmtop {
    unsigned long long natom, nres;
    int section;                 /* of the lines being read */
    size_t per_line, width;      /* the section's %FORMAT */
    size_t got[S_COUNT];         /* items read per section */
    int seen[S_COUNT];
    unsigned long long pointers[12];
    char (*names)[5], (*resnames)[5];
    double *charge, *mass;
    long *type, *z, *resptr;
} prmtop;

static const char *const section_names[S_COUNT] = {
    "", "POINTERS", "ATOM_NAME", "CHARGE", "MASS", "ATOM_TYPE_INDEX", "ATOMIC_NUMBER",
    "RESIDUE_LABEL", "RESIDUE_POINTER"};

static void prmtop_free(prmtop *p)
{
    free(p->names);
    free(p->resnames);
    free(p->charge);
    free(p->mass);
    free(p->type);
    free(p->z);
    free(p->resptr);
}

/* Items the section holds: NATOM or NRES (POINTERS: the 12 read here). */
static size_t section_count(const prmtop *p, int s)
{
    return s == S_POINTERS ? 12 : s == S_RESNAME || s == S_RESPTR ? (size_t)p->nres
                                                                   : (size_t)p->natom;
}

/* After POINTERS: the arrays of NATOM and NRES items. */
static rbf_status allocate(prmtop *p, const rbf_read_options *opt, const io_lines *lr,
                           rbf_io_error *err)
{
    size_t n, r;
    p->natom = p->pointers[0];
    p->nres = p->pointers[11];
    if (p->natom == 0)
        return io_fail(err, RBF_ERR_NO_PARTICLES, lr->lineno, "NATOM is 0: no atoms");
    /* every atom takes at least 4 bytes of its name and 16 of its charge and mass */
    if (p->natom > opt->max_particles || p->nres > p->natom ||
        (lr->src->size_known && p->natom > io_lines_bytes_left(lr) / 36))
        return io_fail(err, p->natom > opt->max_particles ? RBF_IO_ERR_TOO_LARGE
                                                           : RBF_IO_ERR_TRUNCATED,
                       lr->lineno, "POINTERS: NATOM %llu with NRES %llu is more than %s",
                       p->natom, p->nres, p->natom > opt->max_particles
                       ? "max_particles" : "the file can hold");
    n = (size_t)p->natom;
    r = (size_t)p->nres ? (size_t)p->nres : 1;
    p->names = (char (*)[5])calloc(n, 5);
    p->resnames = (char (*)[5])calloc(r, 5);
    p->charge = (double *)calloc(n, sizeof *p->charge);
    p->mass = (double *)calloc(n, sizeof *p->mass);
    p->type = (long *)calloc(n, sizeof *p->type);
    p->z = (long *)calloc(n, sizeof *p->z);
    p->resptr = (long *)calloc(r, sizeof *p->resptr);
    if (!p->names || !p->resnames || !p->charge || !p->mass || !p->type || !p->z ||
        !p->resptr)
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for %zu atoms", n);
    return RBF_OK;
}

/* "%FORMAT(20a4)" -> 20 per line, width 4. */
static rbf_status parse_format(prmtop *p, const io_lines *lr, rbf_io_error *err)
{
    const char *s = strchr(lr->line, '(');
    char *end;
    unsigned long n, w;
    if (!s)
        return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno, "malformed %%FORMAT line");
    n = strtoul(s + 1, &end, 10);
    if (end == s + 1 || !strchr("aAiIeEfF", *end) || end[1] < '0' || end[1] > '9')
        return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno, "malformed %%FORMAT line");
    w = strtoul(end + 1, NULL, 10);
    if (n == 0 || n > 1000 || w == 0 || w > 80)
        return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno, "%%FORMAT(%lu items of width %lu) "
                       "is not a layout of PRMTOP sections", n, w);
    p->per_line = n;
    p->width = w;
    return RBF_OK;
}

/* Stores item k (text of width w) of the current section. */
static rbf_status store(prmtop *p, const char *item, size_t w, unsigned long long line,
                        rbf_io_error *err)
{
    int s = p->section;
    size_t k = p->got[s];
    char f[84];
    double v = 0.0;
    io_label_copy(f, sizeof f, item, w);
    if (s != S_NAME && s != S_RESNAME && !f[0])
        return RBF_OK; /* blanks after the last number of a line */
    if (s != S_NAME && s != S_RESNAME && io_parse_double(f, &v))
        return io_fail(err, RBF_IO_ERR_PARSE, line, "%s item %zu: '%s' is not a number",
                       section_names[s], k + 1, f);
    switch (s) {
    case S_POINTERS:
        if (!(v >= 0.0 && v < 4294967296.0))
            return io_fail(err, RBF_IO_ERR_PARSE, line, "POINTERS item %zu is %g", k + 1, v);
        p->pointers[k] = (unsigned long long)v;
        break;
    case S_NAME: io_label_copy(p->names[k], 5, item, w); break;
    case S_RESNAME: io_label_copy(p->resnames[k], 5, item, w); break;
    case S_CHARGE: p->charge[k] = v / AMBER_CHARGE_UNIT; break;
    case S_MASS: p->mass[k] = v; break;
    case S_TYPE: p->type[k] = v > 0 && v < 1e9 ? (long)v : 0; break;
    case S_Z: p->z[k] = v > 0 && v < 200 ? (long)v : 0; break;
    case S_RESPTR: p->resptr[k] = v >= 1 && v <= (double)p->natom ? (long)v : 0; break;
    default: break;
    }
    p->got[s]++;
    return RBF_OK;
}

/* A data line of the current section: up to per_line items of width. */
static rbf_status data_line(prmtop *p, const io_lines *lr, rbf_io_error *err)
{
    size_t at, want = section_count(p, p->section);
    rbf_status st;
    if (p->section == S_NONE)
        return RBF_OK;
    for (at = 0; at < lr->len && p->got[p->section] < want; at += p->width) {
        size_t w = lr->len - at < p->width ? lr->len - at : p->width;
        if ((st = store(p, lr->line + at, w, lr->lineno, err)) != RBF_OK)
            return st;
    }
    return RBF_OK;
}

/* A section ends: POINTERS sizes the rest; every other must be complete. */
static rbf_status end_section(prmtop *p, const rbf_read_options *opt, const io_lines *lr,
                              rbf_io_error *err)
{
    int s = p->section;
    if (s == S_NONE)
        return RBF_OK;
    if (p->got[s] < section_count(p, s))
        return io_fail(err, RBF_IO_ERR_TRUNCATED, lr->lineno, "%%FLAG %s holds %zu items, "
                       "not %zu", section_names[s], p->got[s], section_count(p, s));
    p->section = S_NONE;
    return s == S_POINTERS ? allocate(p, opt, lr, err) : RBF_OK;
}

static rbf_status flag_line(prmtop *p, const io_lines *lr, rbf_io_error *err)
{
    char name[40];
    int s;
    io_label_copy(name, sizeof name, lr->line + 5, lr->len - 5);
    p->section = S_NONE;
    for (s = 1; s < S_COUNT; s++)
        if (strcmp(name, section_names[s]) == 0) {
            if (p->seen[s])
                return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno, "%%FLAG %s twice", name);
            if (s != S_POINTERS && !p->seen[S_POINTERS])
                return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno,
                               "%%FLAG %s before %%FLAG POINTERS", name);
            p->seen[s] = 1;
            p->section = s;
            p->width = 0;
        }
    return RBF_OK;
}

/* The topology from the sections read. */
static rbf_status build(const prmtop *p, io_topology *t, rbf_io_error *err)
{
    size_t i, r = 0;
    rbf_status st;
    static const int needed[] = {S_NAME, S_MASS, S_RESNAME, S_RESPTR};
    for (i = 0; i < sizeof needed / sizeof needed[0]; i++)
        if (!p->seen[needed[i]])
            return io_fail(err, RBF_IO_ERR_MISSING, 0, "no %%FLAG %s (a PRMTOP topology has "
                           "one)", section_names[needed[i]]);
    for (i = 0; i < p->nres; i++)
        if (p->resptr[i] == 0 || (i > 0 && p->resptr[i] <= p->resptr[i - 1]))
            return io_fail(err, RBF_IO_ERR_PARSE, 0, "RESIDUE_POINTER %zu is %ld: residues "
                           "start at increasing atoms 1..NATOM", i + 1, p->resptr[i]);
    if ((st = io_topology_alloc(t, (size_t)p->natom, err)) != RBF_OK)
        return st;
    for (i = 0; i < t->n; i++) {
        rbf_atom_label *l = &t->labels[i];
        while (r + 1 < p->nres && (size_t)p->resptr[r + 1] <= i + 1)
            r++;
        memcpy(l->name, p->names[i], 5);
        if (p->nres) {
            memcpy(l->resname, p->resnames[r], 5);
            l->resid = (int32_t)(r + 1);
        }
        l->type = (uint32_t)p->type[i];
        l->z = (uint16_t)(p->z[i] > 0 ? p->z[i]
                                      : io_topology_element(p->mass[i], l->name, l->resname));
        t->charge[i] = p->charge[i];
        t->mass[i] = p->mass[i];
    }
    return RBF_OK;
}

rbf_status io_read_prmtop(io_source *src, const rbf_read_options *opt, io_topology *t,
                          rbf_io_error *err)
{
    io_lines lr;
    prmtop p;
    rbf_status st = RBF_OK;
    int r, first = 1;
    memset(t, 0, sizeof *t);
    memset(&p, 0, sizeof p);
    io_lines_init(&lr, src);
    while ((r = io_lines_next(&lr, err, &st)) > 0) {
        if (first && strncmp(lr.line, "%VERSION", 8) != 0 && strncmp(lr.line, "%FLAG", 5) != 0) {
            st = io_fail(err, RBF_IO_ERR_FORMAT, lr.lineno, "not a PRMTOP topology of Amber 7 "
                         "or later: it does not start with %%VERSION or %%FLAG");
            break;
        }
        first = 0;
        if (strncmp(lr.line, "%FLAG", 5) == 0) {
            if ((st = end_section(&p, opt, &lr, err)) != RBF_OK ||
                (st = flag_line(&p, &lr, err)) != RBF_OK)
                break;
        } else if (strncmp(lr.line, "%FORMAT", 7) == 0) {
            if (p.section != S_NONE && (st = parse_format(&p, &lr, err)) != RBF_OK)
                break;
        } else if (lr.line[0] != '%' && p.section != S_NONE) {
            if (p.width == 0) {
                st = io_fail(err, RBF_IO_ERR_PARSE, lr.lineno, "%%FLAG %s has no %%FORMAT "
                             "line before its data", section_names[p.section]);
                break;
            }
            if ((st = data_line(&p, &lr, err)) != RBF_OK)
                break;
        }
    }
    if (r == 0 && first)
        st = io_fail(err, RBF_IO_ERR_TRUNCATED, 0, "file is empty");
    else if (r == 0)
        st = end_section(&p, opt, &lr, err);
    if (st == RBF_OK && !p.seen[S_POINTERS])
        st = io_fail(err, RBF_IO_ERR_MISSING, 0, "no %%FLAG POINTERS (a PRMTOP topology has "
                     "one)");
    if (st == RBF_OK)
        st = build(&p, t, err);
    prmtop_free(&p);
    io_lines_free(&lr);
    return st;
}
