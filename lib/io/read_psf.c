/* PSF topologies (CHARMM, NAMD, X-PLOR, VMD): a "PSF" header line with flags (EXT,
 * CMAP, CHEQ, XPLOR), "N !NTITLE" and N title lines, then "N !NATOM" and one line
 * per atom: number, segment, residue number (with an insertion letter, ignored),
 * residue name, atom name, type (a number in CHARMM files, a name in X-PLOR ones),
 * charge (e), mass (u), and further CHEQ/Drude columns (ignored). The lines are
 * read by blanks (VMD writes wide ones), else by the fixed columns CHARMM writes
 * (which allow a blank segment): I8 1X A4 1X A4 1X A4 1X A4 1X A4 1X 2G14.6, or
 * with EXT I10 1X A8 1X A8 1X A8 1X A8 1X A6 1X 2G14.6. The bonds and the rest
 * that follow are not read. Elements come from the masses, else the names. */
#include "io_internal.h"

#include <stdlib.h>
#include <string.h>

/* Parses a leading integer of s ("12", "12A", "-3"); 0 on success. */
static int leading_int(const char *s, long *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (end == s)
        return -1;
    *out = v;
    return 0;
}

/* A type as label.type: a number as it is, a name by its order of first appearance
 * (1, 2, ...), so that field mode type and "type N" have something to count. */
static uint32_t type_id(const char *type, char (*names)[8], size_t *count, size_t cap)
{
    unsigned long long v;
    size_t i;
    if (io_parse_ulong(type, &v) == 0 && v < 0xffffffffull)
        return (uint32_t)v;
    for (i = 0; i < *count; i++)
        if (strcmp(names[i], type) == 0)
            return (uint32_t)(i + 1);
    if (*count == cap)
        return 0;
    io_label_copy(names[*count], sizeof names[0], type, strlen(type));
    return (uint32_t)++*count;
}

typedef struct psf_atom {
    char seg[8], resid[12], resname[8], name[8], type[12];
    double charge, mass;
} psf_atom;

/* By blanks: number seg resid resname name type charge mass [more]. */
static int split_atom(char *line, psf_atom *a)
{
    io_tokens t;
    unsigned long long id;
    long r;
    io_tokenize(line, &t);
    if (t.count < 8 || io_parse_ulong(t.tok[0], &id) || leading_int(t.tok[2], &r) ||
        io_parse_double(t.tok[6], &a->charge) || io_parse_double(t.tok[7], &a->mass))
        return -1;
    io_label_copy(a->seg, sizeof a->seg, t.tok[1], strlen(t.tok[1]));
    io_label_copy(a->resid, sizeof a->resid, t.tok[2], strlen(t.tok[2]));
    io_label_copy(a->resname, sizeof a->resname, t.tok[3], strlen(t.tok[3]));
    io_label_copy(a->name, sizeof a->name, t.tok[4], strlen(t.tok[4]));
    io_label_copy(a->type, sizeof a->type, t.tok[5], strlen(t.tok[5]));
    return 0;
}

/* By CHARMM's fixed columns (ext: the EXT widths). */
static int fixed_atom(const char *line, size_t len, int ext, psf_atom *a)
{
    const size_t w = ext ? 8 : 4, i0 = ext ? 10 : 8, tw = ext ? 6 : 4;
    size_t at = i0 + 2; /* 1-based column of the segment */
    char id[16], q[20], m[20];
    unsigned long long v;
    long r;
    io_fixed_field(line, len, 1, i0, id, sizeof id);
    io_fixed_field(line, len, at, at + w - 1, a->seg, sizeof a->seg);
    at += w + 1;
    io_fixed_field(line, len, at, at + w - 1, a->resid, sizeof a->resid);
    at += w + 1;
    io_fixed_field(line, len, at, at + w - 1, a->resname, sizeof a->resname);
    at += w + 1;
    io_fixed_field(line, len, at, at + w - 1, a->name, sizeof a->name);
    at += w + 1;
    io_fixed_field(line, len, at, at + tw - 1, a->type, sizeof a->type);
    at += tw + 1;
    io_fixed_field(line, len, at, at + 13, q, sizeof q);
    io_fixed_field(line, len, at + 14, at + 27, m, sizeof m);
    return io_parse_ulong(id, &v) || leading_int(a->resid, &r) ||
                   io_parse_double(q, &a->charge) || io_parse_double(m, &a->mass)
               ? -1 : 0;
}

/* The next line, which must exist (what: what it should hold). */
static rbf_status need_line(io_lines *lr, rbf_io_error *err, const char *what)
{
    rbf_status st = RBF_OK;
    int r = io_lines_next(lr, err, &st);
    if (r < 0)
        return st;
    if (r == 0)
        return io_fail(err, RBF_IO_ERR_TRUNCATED, lr->lineno, "the PSF ends before %s", what);
    return RBF_OK;
}

/* A "N !KEY" section head, after blank lines; N into *count. */
static rbf_status section(io_lines *lr, const char *key, unsigned long long *count,
                          rbf_io_error *err)
{
    rbf_status st;
    io_tokens t;
    char what[40];
    snprintf(what, sizeof what, "its !%s line", key);
    do {
        if ((st = need_line(lr, err, what)) != RBF_OK)
            return st;
        io_tokenize(lr->line, &t);
    } while (t.count == 0);
    if (t.count < 2 || io_parse_ulong(t.tok[0], count) || strncmp(t.tok[1], "!", 1) != 0 ||
        !io_streq_nocase(t.tok[1] + 1, key))
        return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno,
                       "expected 'N !%s' here (a PSF topology)", key);
    return RBF_OK;
}

static rbf_status read_atoms(io_lines *lr, const rbf_read_options *opt, int ext,
                             unsigned long long count, io_topology *t, rbf_io_error *err)
{
    char (*types)[8] = (char (*)[8])calloc(1024, 8);
    size_t ntypes = 0, i;
    rbf_status st;
    if (!types)
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
    if ((st = io_topology_alloc(t, (size_t)count, err)) != RBF_OK) {
        free(types);
        return st;
    }
    for (i = 0; i < t->n && st == RBF_OK; i++) {
        rbf_atom_label *l = &t->labels[i];
        psf_atom a;
        long resid = 0;
        char copy[256];
        if ((st = need_line(lr, err, "its last atom")) != RBF_OK)
            break;
        memset(&a, 0, sizeof a);
        io_label_copy(copy, sizeof copy, lr->line, lr->len);
        if (split_atom(copy, &a) && fixed_atom(lr->line, lr->len, ext, &a)) {
            st = io_fail(err, RBF_IO_ERR_PARSE, lr->lineno,
                         "atom %zu of %llu: expected 'number segment residue-number "
                         "residue-name name type charge mass' (a PSF atom line)", i + 1, count);
            break;
        }
        (void)leading_int(a.resid, &resid);
        l->resid = (int32_t)(resid > INT32_MAX ? INT32_MAX : resid < INT32_MIN ? INT32_MIN : resid);
        io_label_copy(l->name, sizeof l->name, a.name, strlen(a.name));
        io_label_copy(l->resname, sizeof l->resname, a.resname, strlen(a.resname));
        io_label_copy(l->segid, sizeof l->segid, a.seg, strlen(a.seg));
        l->type = type_id(a.type, types, &ntypes, 1024);
        l->z = (uint16_t)io_topology_element(a.mass, a.name, a.resname);
        t->charge[i] = a.charge;
        t->mass[i] = a.mass;
    }
    (void)opt;
    free(types);
    if (st != RBF_OK)
        io_topology_free(t);
    return st;
}

rbf_status io_read_psf(io_source *src, const rbf_read_options *opt, io_topology *t,
                       rbf_io_error *err)
{
    unsigned long long ntitle, natom, k;
    io_lines lr;
    io_tokens tk;
    rbf_status st;
    int ext = 0;
    size_t i;
    memset(t, 0, sizeof *t);
    io_lines_init(&lr, src);
    st = need_line(&lr, err, "its header");
    if (st == RBF_OK && strncmp(lr.line, "PSF", 3) != 0)
        st = io_fail(err, RBF_IO_ERR_FORMAT, lr.lineno,
                     "not a PSF topology: the first line does not start with 'PSF'");
    if (st == RBF_OK) {
        io_tokenize(lr.line, &tk);
        for (i = 1; i < tk.count && i < 256; i++)
            if (strcmp(tk.tok[i], "EXT") == 0)
                ext = 1;
        st = section(&lr, "NTITLE", &ntitle, err);
    }
    for (k = 0; st == RBF_OK && k < ntitle; k++)
        st = need_line(&lr, err, "the end of its title");
    if (st == RBF_OK)
        st = section(&lr, "NATOM", &natom, err);
    /* Every atom line holds at least 30 bytes: refuse counts the file cannot hold. */
    if (st == RBF_OK && (natom > opt->max_particles ||
                         (src->size_known && natom > io_lines_bytes_left(&lr) / 30)))
        st = io_fail(err, natom > opt->max_particles ? RBF_IO_ERR_TOO_LARGE
                                                     : RBF_IO_ERR_TRUNCATED,
                     lr.lineno, "atom count %llu: %s", natom,
                     natom > opt->max_particles ? "exceeds max_particles"
                                                : "more than the file's size can hold");
    if (st == RBF_OK && natom == 0)
        st = io_fail(err, RBF_ERR_NO_PARTICLES, lr.lineno, "the PSF holds no atoms");
    if (st == RBF_OK)
        st = read_atoms(&lr, opt, ext, natom, t, err);
    io_lines_free(&lr);
    return st;
}
