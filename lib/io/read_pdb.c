/* PDB: fixed-column ATOM/HETATM records (x 31-38, y 39-46, z 47-54, occupancy
 * 55-60, B-factor 61-66, element 77-78). Multi-model files: options.frame picks
 * the MODEL. Alternate locations other than blank, 'A' or '1' are skipped so a
 * residue with two conformers is not drawn twice. */
#include "io_internal.h"

#include <ctype.h>
#include <math.h>
#include <string.h>

/* Element from columns 77-78, else from the atom name (13-16) and residue name
 * (18-21, four columns as CHARMM writes them): io_element_from_name. */
static int pdb_element(const char *line, size_t len, char sym[3])
{
    char name[5], res[5], el[3];
    io_fixed_field(line, len, 77, 78, el, sizeof el);
    if (el[0] && !isdigit((unsigned char)el[0])) {
        strcpy(sym, el);
        return rbf_element_from_symbol(el, strlen(el));
    }
    memset(name, ' ', 4);
    name[4] = '\0';
    if (len > 12)
        memcpy(name, line + 12, len >= 16 ? 4 : len - 12);
    io_fixed_field(line, len, 18, 21, res, sizeof res);
    return io_element_from_name(name, res, sym);
}

/* A massless site of a 4- or 5-site water or a lone pair (options.keep_virtual_sites),
 * by its name when columns 77-78 name no element (CHARMM's TIP4P OM would guess O). */
static int pdb_virtual_site(const char *line, size_t len)
{
    char name[5], res[5], el[3];
    io_fixed_field(line, len, 77, 78, el, sizeof el);
    if (el[0] && !isdigit((unsigned char)el[0]) && rbf_element_from_symbol(el, strlen(el)))
        return 0;
    memset(name, ' ', 4);
    name[4] = '\0';
    if (len > 12)
        memcpy(name, line + 12, len >= 16 ? 4 : len - 12);
    io_fixed_field(line, len, 18, 21, res, sizeof res);
    return io_is_virtual_site(name, res);
}

static int column_of(const char *name)
{
    if (!name)
        return 0;
    if (io_streq_nocase(name, "occupancy"))
        return 55;
    if (io_streq_nocase(name, "bfactor") || io_streq_nocase(name, "tempfactor") ||
        io_streq_nocase(name, "b"))
        return 61;
    return -1;
}

#define PDB_CHARGE_COLUMN 79

/* The formal charge of columns 79-80: "2+", "1-" (the format's), also "+1", "-2",
 * "2"; blank is 0. */
static rbf_status charge(io_builder *b, const io_lines *lr, double *out)
{
    char f[4];
    size_t n;
    io_fixed_field(lr->line, lr->len, 79, 80, f, sizeof f);
    n = strlen(f);
    *out = 0.0;
    if (n == 0)
        return RBF_OK;
    if (n == 2 && isdigit((unsigned char)f[0]) && (f[1] == '+' || f[1] == '-'))
        *out = (f[1] == '-' ? -1.0 : 1.0) * (f[0] - '0');
    else if (io_parse_double(f, out))
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                       "charge in columns 79-80 is '%s', not a charge such as 1- or 2+", f);
    return RBF_OK;
}

static rbf_status number(io_builder *b, const io_lines *lr, size_t from, const char *what,
                         double *out)
{
    char f[16];
    io_fixed_field(lr->line, lr->len, from, from + (from >= 55 ? 5 : 7), f, sizeof f);
    if (io_parse_double(f, out))
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                       "%s in columns %zu-%zu is '%s', not a number", what, from,
                       from + (from >= 55 ? 5 : 7), f);
    return RBF_OK;
}

/* Name, residue, chain and segment of a record, as MDAnalysis reads them; index
 * counts every record of the model, skipped alternate locations too. */
static rbf_status fill_label(rbf_atom_label *l, const io_lines *lr, uint32_t index,
                             io_builder *b)
{
    const char *s = lr->line;
    size_t len = lr->len;
    char f[8];
    double v;
    memset(l, 0, sizeof *l);
    l->index = index;
    io_label_copy(l->name, sizeof l->name, s + 12, len >= 16 ? 4 : len - 12);
    io_label_copy(l->resname, sizeof l->resname, len > 17 ? s + 17 : s,
                  len >= 21 ? 4 : len > 17 ? len - 17 : 0);
    io_label_copy(l->chain, sizeof l->chain, len > 21 ? s + 21 : s, len > 21 ? 1 : 0);
    io_label_copy(l->segid, sizeof l->segid, len > 72 ? s + 72 : s,
                  len >= 76 ? 4 : len > 72 ? len - 72 : 0);
    io_fixed_field(s, len, 23, 26, f, sizeof f);
    if (f[0] && (io_parse_double(f, &v) || !(v >= -1e9 && v <= 1e9) || v != floor(v)))
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                       "residue number in columns 23-26 is '%s', not an integer", f);
    l->resid = f[0] ? (int32_t)v : 0;
    return RBF_OK;
}

/* MDAnalysis' rule: a file without segment ids takes its chains as segments. */
static void segids_from_chains(rbf_particle_data *d)
{
    size_t i;
    if (!d->labels)
        return;
    for (i = 0; i < d->n; i++)
        if (d->labels[i].segid[0])
            return;
    for (i = 0; i < d->n; i++)
        strcpy(d->labels[i].segid, d->labels[i].chain);
}

static rbf_status atom_record(io_builder *b, const io_lines *lr, int rcol, int vcol, int acol,
                              uint32_t *records)
{
    static const char *const axis[3] = {"x", "y", "z"};
    io_atom a;
    rbf_atom_label label;
    char sym[3];
    int k;
    rbf_status st;
    uint32_t index = (*records)++;
    if (lr->len > 16 && lr->line[16] != ' ' && lr->line[16] != 'A' && lr->line[16] != '1')
        return RBF_OK; /* alternate location */
    if (lr->len < 54)
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                       "ATOM/HETATM record has %zu columns, coordinates need 54", lr->len);
    memset(&a, 0, sizeof a);
    for (k = 0; k < 3; k++)
        if ((st = number(b, lr, 31 + 8 * (size_t)k, axis[k], &a.xyz[k])) != RBF_OK)
            return st;
    if (rcol > 0 && (st = number(b, lr, (size_t)rcol, "radius column", &a.radius)) != RBF_OK)
        return st;
    if (vcol > 0 && (st = number(b, lr, (size_t)vcol, "value column", &a.value)) != RBF_OK)
        return st;
    if (acol == PDB_CHARGE_COLUMN && (st = charge(b, lr, &a.attribute)) != RBF_OK)
        return st;
    if (acol > 0 && acol != PDB_CHARGE_COLUMN &&
        (st = number(b, lr, (size_t)acol, "attribute column", &a.attribute)) != RBF_OK)
        return st;
    a.z = pdb_element(lr->line, lr->len, sym);
    if (pdb_virtual_site(lr->line, lr->len) && io_builder_virtual_site(b, &a))
        return RBF_OK;
    if (a.z == 0 && !a.virtual_site && !b->opt->unknown_element_ok &&
        (b->key_kind == IO_KEY_ELEMENT || b->radius_mode == RBF_RADIUS_COVALENT ||
         b->radius_mode == RBF_RADIUS_VDW))
        return io_fail(b->err, RBF_IO_ERR_UNKNOWN_ELEMENT, lr->lineno,
                       "unknown element '%s' (from columns 77-78, or the atom name "
                       "13-16 and residue 18-21)" IO_UNKNOWN_HINT, sym);
    a.type = (uint32_t)a.z;
    if (b->per_labels) {
        if ((st = fill_label(&label, lr, index, b)) != RBF_OK)
            return st;
        a.label = &label;
    }
    return io_builder_add(b, &a, lr->lineno);
}

/* A CRYST1 record: a b c (columns 7-15, 16-24, 25-33) and alpha beta gamma (34-40,
 * 41-47, 48-54) into *cell (1), or 0 for none: a record that does not parse (as
 * MDAnalysis, which warns and keeps no cell), and the PDB standard's placeholder
 * a = b = c = 1 of a structure that is not a crystal. */
static int cryst1_cell(const char *line, size_t len, double cell[3][3])
{
    static const size_t col[6][2] = {{7, 15}, {16, 24}, {25, 33}, {34, 40}, {41, 47}, {48, 54}};
    double v[6];
    char f[16];
    int k;
    for (k = 0; k < 6; k++) {
        io_fixed_field(line, len, col[k][0], col[k][1], f, sizeof f);
        if (io_parse_double(f, &v[k]) || !(k < 3 ? v[k] > 0.0 : v[k] > 0.0 && v[k] < 180.0))
            return 0;
    }
    if (v[0] == 1.0 && v[1] == 1.0 && v[2] == 1.0)
        return 0;
    io_cell_from_lengths(cell, v[0], v[1], v[2], v[3], v[4], v[5]);
    return 1;
}

int io_pdb_header_cell(io_source *src, double cell[3][3])
{
    io_lines lr;
    rbf_io_error err;
    rbf_status st = RBF_OK;
    int has = 0;
    io_lines_init(&lr, src);
    while (io_lines_next(&lr, &err, &st) > 0 && strncmp(lr.line, "ATOM  ", 6) != 0 &&
           strncmp(lr.line, "HETATM", 6) != 0 && strncmp(lr.line, "ENDMDL", 6) != 0)
        if (strncmp(lr.line, "CRYST1", 6) == 0)
            has = cryst1_cell(lr.line, lr.len, cell);
    io_lines_free(&lr);
    return has;
}

static rbf_status pdb_modes(const rbf_read_options *opt, rbf_radius_mode *rm, int *rcol,
                            int *vcol, int *acol, rbf_io_error *err)
{
    const char *a = opt->attribute_column;
    *rm = opt->radius_mode == RBF_RADIUS_AUTO ? RBF_RADIUS_COVALENT : opt->radius_mode;
    *rcol = *rm == RBF_RADIUS_COLUMN ? column_of(io_radius_column(opt)) : 0;
    *vcol = opt->value_mode == RBF_VALUE_COLUMN ? column_of(opt->value_column) : 0;
    if (*rm == RBF_RADIUS_SMOOTHING)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "smoothing-length radii need HDF5");
    if (*rcol < 0 || *vcol < 0 || opt->value_mode == RBF_VALUE_MASS ||
        opt->value_mode == RBF_VALUE_DENSITY)
        return io_fail(err, RBF_IO_ERR_MISSING, 0,
                       "PDB columns are 'occupancy' and 'bfactor' (no mass or density)");
    *acol = a && io_streq_nocase(a, "charge") ? PDB_CHARGE_COLUMN : column_of(a);
    if (*acol < 0)
        return io_fail_attribute(err, 0, a, "occupancy bfactor (alias tempfactor, b) charge");
    return RBF_OK;
}

rbf_status io_read_pdb(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                       rbf_io_error *err)
{
    io_lines lr;
    io_builder b;
    rbf_radius_mode rm;
    rbf_status st;
    int rcol = 0, vcol = 0, acol = 0, r; /* pdb_modes sets them */
    unsigned models = 0, ended = 0; /* MODEL and ENDMDL records seen */
    uint32_t records = 0;
    int in_target = opt->frame == 0; /* atoms before any MODEL belong to model 0 */
    int has_cell = 0; /* the last CRYST1 read before the model ends */
    double cell[3][3];
    if ((st = pdb_modes(opt, &rm, &rcol, &vcol, &acol, err)) != RBF_OK)
        return st;
    io_lines_init(&lr, src);
    io_builder_init(&b, opt, err, rm, opt->value_mode != RBF_VALUE_CONSTANT,
                    opt->field_mode == RBF_FIELD_ONE ? IO_KEY_NONE : IO_KEY_ELEMENT);
    io_builder_keep_labels(&b, 0);
    int cut_tail = 0; /* the last line ends the file unterminated, too short for a record */
    while ((r = io_lines_next(&lr, err, &st)) > 0) {
        const char *l = lr.line;
        cut_tail = lr.at_eof && lr.len < 6 && strcmp(l, "END") != 0;
        if (strncmp(l, "MODEL ", 6) == 0 || strcmp(l, "MODEL") == 0) {
            /* Frame 0 starts at the file's start: atoms before the first MODEL
             * belong to it, as when reading frame 0 directly. */
            if (models == 0)
                io_frame_mark(src, 0, 1);
            else
                io_frame_mark(src, lr.line_offset, lr.lineno);
            in_target = models == opt->frame;
            models++;
        } else if (strncmp(l, "ENDMDL", 6) == 0) {
            ended++;
            io_frame_complete(src); /* a trajectory cut after here keeps this model */
            if (in_target && b.n > 0)
                break;
            in_target = 0;
        } else if (strncmp(l, "END", 3) == 0 && (l[3] == '\0' || l[3] == ' ')) {
            break;
        } else if (strncmp(l, "CRYST1", 6) == 0) {
            has_cell = cryst1_cell(l, lr.len, cell);
        } else if (in_target && (strncmp(l, "ATOM  ", 6) == 0 ||
                                 strncmp(l, "HETATM", 6) == 0)) {
            if ((st = atom_record(&b, &lr, rcol, vcol, acol, &records)) != RBF_OK)
                break;
        }
    }
    /* A multi-model file that ends inside a model (every earlier one closed by
     * ENDMDL, this one not) was cut, e.g. by a killed simulation: that model's
     * atoms are incomplete, so it is not a frame (trajectories keep the
     * complete ones, with a warning). */
    if (r == 0 && st == RBF_OK && models >= 2 && ended == models - 1 &&
        (in_target || opt->frame >= models))
        st = io_fail(err, RBF_IO_ERR_TRUNCATED, lr.lineno,
                     "the file ends inside model %u (no ENDMDL record)", models - 1);
    else if (r == 0 && st == RBF_OK && models >= 2 && ended == models && cut_tail &&
             opt->frame >= models)
        st = io_fail(err, RBF_IO_ERR_TRUNCATED, lr.lineno,
                     "the file ends inside a record after model %u", models - 1);
    if (r >= 0 && st == RBF_OK) {
        if (b.n == 0 && opt->frame > 0 && opt->frame >= (models ? models : 1))
            st = io_fail_frame(err, opt->frame, models ? models : 1, "model");
        else if (b.n == 0)
            st = io_fail(err, RBF_ERR_NO_PARTICLES, 0, "no ATOM or HETATM records%s%s",
                         models ? " in the requested model" : "",
                         b.virtual_sites ? " but virtual sites (keep_virtual_sites, "
                         "--keep-virtual-sites in the tools, keeps them)" : "");
        else if ((st = io_builder_finish(&b, RBF_FORMAT_PDB, out)) == RBF_OK) {
            segids_from_chains(out);
            if ((out->has_cell = has_cell) != 0)
                memcpy(out->cell, cell, sizeof cell);
        }
    }
    io_builder_free(&b);
    io_lines_free(&lr);
    return st;
}
