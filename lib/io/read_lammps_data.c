/* LAMMPS data file (read_data / write_data, also written by ASE and VMD's
 * topotools): a comment line, header lines ("N atoms", "M atom types", box
 * bounds), then sections ("Masses", "Atoms # style", "Velocities", ...), each a
 * keyword line followed by rows. The Atoms columns depend on the atom style,
 * named after '#' on the Atoms line as write_data does; without it the style is
 * guessed from the column count (5 atomic, 7 full; 6 is ambiguous). Rows may end
 * with three image flags (ignored: positions are read as stored). "# Si" after a
 * Masses row, or an "Atom Type Labels" section, gives that type an element; an
 * unlabelled type takes the element its mass is (io_element_from_mass).
 * Sections after Atoms are not read; Masses must come before Atoms, as
 * write_data writes them. */
#include "io_internal.h"

#include <stdlib.h>
#include <string.h>

#define LMP_MAX_TYPES 65536u
#define LMP_ATTR_MASS (-2) /* the attribute is the type's mass (Masses section) */

typedef struct lmp_style {
    const char *name;
    int ncols, type, x, q, mol, diameter, density;
} lmp_style;

static const lmp_style styles[] = {
    {"atomic", 5, 1, 2, -1, -1, -1, -1},    {"charge", 6, 1, 3, 2, -1, -1, -1},
    {"bond", 6, 2, 3, -1, 1, -1, -1},       {"angle", 6, 2, 3, -1, 1, -1, -1},
    {"molecular", 6, 2, 3, -1, 1, -1, -1},  {"full", 7, 2, 4, 3, 1, -1, -1},
    {"sphere", 7, 1, 4, -1, -1, 2, 3},      {"dipole", 9, 1, 3, 2, -1, -1, -1},
    {"ellipsoid", 7, 1, 4, -1, -1, -1, 3},  {NULL, 0, 0, 0, 0, 0, 0, 0}};

typedef struct lmp_data {
    unsigned long long natoms, ntypes;
    double *mass;          /* ntypes + 1, 0 = not given */
    int *z;                /* ntypes + 1 element from a type label, 0 = none */
    const lmp_style *style;
    int value_col, radius_col; /* row columns, -1 none */
    int attr_col;              /* row column of attribute_column, LMP_ATTR_MASS, or -1 */
    rbf_radius_mode rm;
    double lo[3], hi[3], tilt[3]; /* "xlo xhi" ... and "xy xz yz" header lines */
    int box_axes;                 /* bit k: axis k's bounds were given */
} lmp_data;

static int is_keyword_line(const char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    return (*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z');
}

static void strip_comment(char *s)
{
    char *h = strchr(s, '#');
    if (h)
        *h = '\0';
}

/* A box header line, "xlo xhi" (and y, z) or "xy xz yz": 1 if it is one (read
 * into d), 0 if not, -1 if its numbers do not parse. */
static int box_line(lmp_data *d, const io_tokens *t)
{
    static const char *const lo[3] = {"xlo", "ylo", "zlo"}, *const hi[3] = {"xhi", "yhi", "zhi"};
    int k;
    if (t->count == 6 && strcmp(t->tok[3], "xy") == 0 && strcmp(t->tok[4], "xz") == 0 &&
        strcmp(t->tok[5], "yz") == 0) {
        for (k = 0; k < 3; k++)
            if (io_parse_double(t->tok[k], &d->tilt[k]))
                return -1;
        return 1;
    }
    for (k = 0; t->count == 4 && k < 3; k++)
        if (strcmp(t->tok[2], lo[k]) == 0 && strcmp(t->tok[3], hi[k]) == 0) {
            if (io_parse_double(t->tok[0], &d->lo[k]) || io_parse_double(t->tok[1], &d->hi[k]))
                return -1;
            d->box_axes |= 1 << k;
            return 1;
        }
    return 0;
}

/* The box as edge vectors a = (lx, 0, 0), b = (xy, ly, 0), c = (xz, yz, lz) from
 * (xlo, ylo, zlo), once all three axes' bounds were given. */
static void box_cell(const lmp_data *d, rbf_particle_data *out)
{
    int k;
    if (d->box_axes != 7)
        return;
    for (k = 0; k < 3; k++) {
        out->cell[k][k] = d->hi[k] - d->lo[k];
        out->cell_origin[k] = d->lo[k];
    }
    out->cell[1][0] = d->tilt[0];
    out->cell[2][0] = d->tilt[1];
    out->cell[2][1] = d->tilt[2];
    out->has_cell = 1;
}

/* Header line "N atoms", "M atom types", the box; others (bonds, ...) are not needed. */
static rbf_status header_line(lmp_data *d, io_lines *lr, const rbf_read_options *opt,
                              rbf_io_error *err)
{
    io_tokens t;
    unsigned long long v;
    int box;
    strip_comment(lr->line);
    io_tokenize(lr->line, &t);
    if ((box = box_line(d, &t)) != 0)
        return box > 0 ? RBF_OK : io_fail(err, RBF_IO_ERR_PARSE, lr->lineno,
                                          "box line: its numbers do not parse");
    if (t.count < 2 || io_parse_ulong(t.tok[0], &v))
        return RBF_OK;
    if (t.count == 2 && strcmp(t.tok[1], "atoms") == 0) {
        if (v > opt->max_particles)
            return io_fail(err, RBF_IO_ERR_TOO_LARGE, lr->lineno,
                           "%llu atoms exceed max_particles (%zu)", v, opt->max_particles);
        /* Every Atoms row takes at least 10 bytes ("1 1 0 0 0\n"). */
        if (lr->src->size_known && v > io_lines_bytes_left(lr) / 10)
            return io_fail(err, RBF_IO_ERR_TRUNCATED, lr->lineno,
                           "header promises %llu atoms but only %llu bytes follow", v,
                           io_lines_bytes_left(lr));
        d->natoms = v;
    } else if (t.count == 3 && strcmp(t.tok[1], "atom") == 0 && strcmp(t.tok[2], "types") == 0) {
        if (d->mass)
            return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno, "'atom types' given twice");
        if (v == 0 || v > LMP_MAX_TYPES)
            return io_fail(err, RBF_IO_ERR_TOO_LARGE, lr->lineno,
                           "%llu atom types (1 to %u are read)", v, LMP_MAX_TYPES);
        d->ntypes = v;
        d->mass = (double *)calloc((size_t)v + 1, sizeof *d->mass);
        d->z = (int *)calloc((size_t)v + 1, sizeof *d->z);
        if (!d->mass || !d->z)
            return io_fail(err, RBF_ERR_OUT_OF_MEMORY, lr->lineno, "out of memory");
    }
    return RBF_OK;
}

/* "type mass [# label]" */
static rbf_status mass_row(lmp_data *d, io_lines *lr, rbf_io_error *err)
{
    char *label = strchr(lr->line, '#');
    io_tokens t;
    unsigned long long type;
    double m;
    if (label)
        *label++ = '\0';
    io_tokenize(lr->line, &t);
    if (t.count != 2 || io_parse_ulong(t.tok[0], &type) || io_parse_double(t.tok[1], &m))
        return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno, "Masses row must be 'type mass'");
    if (!d->mass || type == 0 || type > d->ntypes)
        return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno,
                       "Masses row for type %llu, the header declares %llu atom types", type,
                       d->ntypes);
    d->mass[type] = m;
    if (label) {
        io_tokens l;
        io_tokenize(label, &l);
        if (l.count >= 1)
            d->z[type] = rbf_element_from_symbol(l.tok[0], strlen(l.tok[0]));
    }
    return RBF_OK;
}

/* "type label" (Atom Type Labels section, LAMMPS 2022 and later) */
static rbf_status label_row(lmp_data *d, io_lines *lr, rbf_io_error *err)
{
    io_tokens t;
    unsigned long long type;
    io_tokenize(lr->line, &t);
    if (t.count != 2 || io_parse_ulong(t.tok[0], &type) || !d->z || type == 0 ||
        type > d->ntypes)
        return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno,
                       "Atom Type Labels row must be 'type label' with a declared type");
    d->z[type] = rbf_element_from_symbol(t.tok[1], strlen(t.tok[1]));
    return RBF_OK;
}

/* The style named after '#' on the Atoms line, or NULL. */
static const lmp_style *named_style(const char *line)
{
    const char *h = strchr(line, '#');
    size_t i;
    char name[32];
    if (!h || sscanf(h + 1, "%31s", name) != 1)
        return NULL;
    for (i = 0; styles[i].name; i++)
        if (strcmp(name, styles[i].name) == 0)
            return &styles[i];
    return NULL;
}

static const lmp_style *guessed_style(size_t ncols)
{
    if (ncols == 5 || ncols == 8)
        return &styles[0]; /* atomic */
    if (ncols == 7 || ncols == 10)
        return &styles[5]; /* full */
    return NULL;
}

/* The Atoms column (or the per-type mass) named by the attribute option. */
static rbf_status resolve_attribute(lmp_data *d, const rbf_read_options *opt,
                                    unsigned long long line, rbf_io_error *err)
{
    const lmp_style *s = d->style;
    const char *a = opt->attribute_column;
    char have[96];
    d->attr_col = -1;
    if (!a)
        return RBF_OK;
    if (io_streq_nocase(a, "id"))
        d->attr_col = 0;
    else if (io_streq_nocase(a, "type"))
        d->attr_col = s->type;
    else if (io_streq_nocase(a, "q") || io_streq_nocase(a, "charge"))
        d->attr_col = s->q;
    else if (io_streq_nocase(a, "mol") || io_streq_nocase(a, "molecule"))
        d->attr_col = s->mol;
    else if (io_streq_nocase(a, "diameter"))
        d->attr_col = s->diameter;
    else if (io_streq_nocase(a, "density"))
        d->attr_col = s->density;
    else if (io_streq_nocase(a, "mass") && d->mass)
        d->attr_col = LMP_ATTR_MASS;
    if (d->attr_col != -1)
        return RBF_OK;
    snprintf(have, sizeof have, "id type%s%s%s%s%s (atom style %s)", s->mol >= 0 ? " mol" : "",
             s->q >= 0 ? " q" : "", s->diameter >= 0 ? " diameter" : "",
             s->density >= 0 ? " density" : "", d->mass ? " mass" : "", s->name);
    return io_fail_attribute(err, line, a, have);
}

static rbf_status resolve(lmp_data *d, const rbf_read_options *opt, unsigned long long line,
                          rbf_io_error *err)
{
    const lmp_style *s = d->style;
    const char *v = opt->value_column, *r = io_radius_column(opt);
    int labelled = d->ntypes > 0;
    unsigned long long t;
    for (t = 1; t <= d->ntypes; t++) {
        if (d->z[t] == 0) /* no label: the element of its mass, if it is one */
            d->z[t] = io_element_from_mass(d->mass[t]);
        labelled = labelled && d->z[t] != 0;
    }
    d->value_col = d->radius_col = -1;
    d->rm = opt->radius_mode;
    if (d->rm == RBF_RADIUS_AUTO)
        d->rm = s->diameter >= 0 ? RBF_RADIUS_COLUMN
                : labelled       ? RBF_RADIUS_COVALENT
                                 : RBF_RADIUS_CONSTANT;
    if (d->rm == RBF_RADIUS_SMOOTHING)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, line, "smoothing-length radii need HDF5");
    if (d->rm == RBF_RADIUS_COLUMN) {
        if (s->diameter < 0 || !(io_streq_nocase(r, "radius") || io_streq_nocase(r, "diameter")))
            return io_fail(err, RBF_IO_ERR_MISSING, line, "no radius column '%s' in atom style "
                           "%s (only sphere has a diameter)", r, s->name);
        d->radius_col = s->diameter;
    }
    if (opt->value_mode == RBF_VALUE_COLUMN) {
        d->value_col = (v && (io_streq_nocase(v, "q") || io_streq_nocase(v, "charge"))) ? s->q
                       : (v && io_streq_nocase(v, "density"))                          ? s->density
                       : (v && (io_streq_nocase(v, "mol") || io_streq_nocase(v, "molecule")))
                           ? s->mol
                           : -1;
        if (d->value_col < 0)
            return io_fail(err, RBF_IO_ERR_MISSING, line, "no value column '%s' in atom style %s "
                           "(columns: q, density, mol as the style has them)", v ? v : "",
                           s->name);
    } else if (opt->value_mode == RBF_VALUE_DENSITY) {
        if ((d->value_col = s->density) < 0)
            return io_fail(err, RBF_IO_ERR_MISSING, line, "atom style %s has no density",
                           s->name);
    } else if (opt->value_mode == RBF_VALUE_MASS && !d->mass) {
        return io_fail(err, RBF_IO_ERR_MISSING, line, "masses need 'atom types' and Masses");
    }
    return resolve_attribute(d, opt, line, err);
}

static rbf_status atom_row(lmp_data *d, io_builder *b, io_lines *lr)
{
    io_tokens t;
    io_atom a;
    unsigned long long type;
    int k;
    strip_comment(lr->line);
    io_tokenize(lr->line, &t);
    if (t.count != (size_t)d->style->ncols && t.count != (size_t)d->style->ncols + 3)
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                       "Atoms row has %zu columns, atom style %s has %d (+3 image flags)",
                       t.count, d->style->name, d->style->ncols);
    memset(&a, 0, sizeof a);
    if (io_parse_ulong(t.tok[d->style->type], &type) || type == 0 ||
        (d->ntypes && type > d->ntypes) || type > 0xffffffffull)
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                       "atom type '%s' is not in 1..%llu", t.tok[d->style->type], d->ntypes);
    for (k = 0; k < 3; k++)
        if (io_parse_double(t.tok[d->style->x + k], &a.xyz[k]))
            return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                           "coordinate '%s' is not a number", t.tok[d->style->x + k]);
    if (d->radius_col >= 0) {
        if (io_parse_double(t.tok[d->radius_col], &a.radius))
            return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno, "diameter '%s' is not a number",
                           t.tok[d->radius_col]);
        a.radius *= 0.5;
    }
    if (d->value_col >= 0 && io_parse_double(t.tok[d->value_col], &a.value))
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno, "value '%s' is not a number",
                       t.tok[d->value_col]);
    if (b->opt->value_mode == RBF_VALUE_MASS) {
        if (!(d->mass[type] > 0))
            return io_fail(b->err, RBF_IO_ERR_MISSING, lr->lineno,
                           "no mass for type %llu (Masses section before Atoms)", type);
        a.value = d->mass[type];
    }
    if (d->attr_col >= 0 && io_parse_double(t.tok[d->attr_col], &a.attribute))
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno, "attribute '%s' is not a number",
                       t.tok[d->attr_col]);
    if (d->attr_col == LMP_ATTR_MASS) {
        if (!(d->mass[type] > 0))
            return io_fail(b->err, RBF_IO_ERR_MISSING, lr->lineno,
                           "no mass for type %llu (Masses section before Atoms)", type);
        a.attribute = d->mass[type];
    }
    a.type = (uint32_t)type;
    a.z = d->z ? d->z[type] : 0;
    if (a.z == 0 && !b->opt->unknown_element_ok &&
        (b->key_kind == IO_KEY_ELEMENT || b->radius_mode == RBF_RADIUS_COVALENT ||
         b->radius_mode == RBF_RADIUS_VDW))
        return io_fail(b->err, RBF_IO_ERR_UNKNOWN_ELEMENT, lr->lineno,
                       "type %llu has no element (its mass %g is no element's; label Masses "
                       "rows with '# Si')" IO_UNKNOWN_HINT, type, d->mass ? d->mass[type] : 0.0);
    return io_builder_add(b, &a, lr->lineno);
}

rbf_status io_read_lammps_data(io_source *src, const rbf_read_options *opt,
                               rbf_particle_data *out, rbf_io_error *err)
{
    enum { HEADER, SKIP, MASSES, LABELS, ATOMS } where = HEADER;
    lmp_data d;
    io_lines lr;
    io_builder b;
    rbf_status st = RBF_OK;
    int r, atoms_seen = 0, started = 0;
    unsigned long long atoms_line = 0;
    memset(&d, 0, sizeof d);
    memset(&b, 0, sizeof b);
    io_lines_init(&lr, src);
    if ((r = io_lines_next(&lr, err, &st)) <= 0) /* line 1: a comment */
        st = r == 0 ? io_fail(err, RBF_IO_ERR_TRUNCATED, 0, "file is empty") : st;
    while (st == RBF_OK && (r = io_lines_next(&lr, err, &st)) > 0) {
        io_tokens t;
        char copy[64];
        if (is_keyword_line(lr.line)) {
            snprintf(copy, sizeof copy, "%s", lr.line);
            strip_comment(copy);
            io_tokenize(copy, &t);
            /* Header lines start with numbers ("0 5.43 xlo xhi"), sections with words. */
            if (atoms_seen)
                break; /* Atoms done: Velocities, Bonds ... are not needed */
            if (t.count == 1 && strcmp(t.tok[0], "Masses") == 0) {
                where = MASSES;
            } else if (t.count == 3 && strcmp(t.tok[0], "Atom") == 0 &&
                       strcmp(t.tok[1], "Type") == 0 && strcmp(t.tok[2], "Labels") == 0) {
                where = LABELS;
            } else if (t.count == 1 && strcmp(t.tok[0], "Atoms") == 0) {
                where = ATOMS;
                atoms_line = lr.lineno;
                d.style = named_style(lr.line);
                atoms_seen = 1;
            } else {
                where = SKIP;
            }
            continue;
        }
        if (where == HEADER) {
            st = header_line(&d, &lr, opt, err);
            continue;
        }
        snprintf(copy, sizeof copy, "%s", lr.line);
        strip_comment(copy);
        io_tokenize(copy, &t);
        if (t.count == 0 || where == SKIP)
            continue;
        if (where == MASSES || where == LABELS) {
            st = where == MASSES ? mass_row(&d, &lr, err) : label_row(&d, &lr, err);
            continue;
        }
        if (!started) { /* first Atoms row: settle the style and the modes */
            io_tokens all;
            char row[1024];
            snprintf(row, sizeof row, "%s", lr.line);
            strip_comment(row);
            io_tokenize(row, &all);
            if (!d.style && !(d.style = guessed_style(all.count))) {
                st = io_fail(err, RBF_IO_ERR_FORMAT, atoms_line,
                             "Atoms rows have %zu columns and the atom style is not named: "
                             "write it as 'Atoms # charge' (or molecular, full, ...)",
                             all.count);
                break;
            }
            if ((st = resolve(&d, opt, atoms_line, err)) != RBF_OK)
                break;
            io_builder_init(&b, opt, err, d.rm, opt->value_mode != RBF_VALUE_CONSTANT,
                            opt->field_mode == RBF_FIELD_ONE     ? IO_KEY_NONE
                            : opt->field_mode == RBF_FIELD_TYPE ? IO_KEY_TYPE
                                                                 : IO_KEY_ELEMENT);
            io_builder_keep_labels(&b, 1);
            if ((st = io_builder_reserve(&b, io_plausible_count(src, d.natoms))) != RBF_OK)
                break;
            started = 1;
        }
        st = atom_row(&d, &b, &lr);
    }
    if (st == RBF_OK) {
        if (!atoms_seen)
            st = io_fail(err, RBF_IO_ERR_FORMAT, 0, "no Atoms section (not a LAMMPS data file?)");
        else if (b.n == 0)
            st = io_fail(err, RBF_ERR_NO_PARTICLES, atoms_line, "the Atoms section is empty");
        else if (d.natoms && b.n != d.natoms)
            st = io_fail(err, RBF_IO_ERR_TRUNCATED, atoms_line,
                         "the header promises %llu atoms, the Atoms section has %zu", d.natoms,
                         b.n);
        else if ((st = io_builder_finish(&b, RBF_FORMAT_LAMMPS_DATA, out)) == RBF_OK)
            box_cell(&d, out);
    }
    io_builder_free(&b);
    io_lines_free(&lr);
    free(d.mass);
    free(d.z);
    return st;
}
