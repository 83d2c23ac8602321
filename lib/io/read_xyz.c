/* XYZ and extended XYZ: line 1 the atom count, line 2 a comment (extended XYZ puts
 * Properties=species:S:1:pos:R:3:... there), then one atom per line. Frames follow
 * each other; options.frame picks one. */
#include "io_internal.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct xyz_layout {
    int extended;
    size_t ncols;                       /* tokens per atom row (plain: set by row 1) */
    int species, z, pos, radius, value; /* first token of each, -1 if absent */
    int attribute;
    char names[160];                    /* the Properties names, for messages */
} xyz_layout;

static int find_key(const char *s, const char *key)
{
    size_t k = strlen(key), i;
    for (i = 0; s[i]; i++) {
        size_t j;
        if (i > 0 && s[i - 1] != ' ' && s[i - 1] != '\t')
            continue;
        for (j = 0; j < k && s[i + j] && tolower((unsigned char)s[i + j]) == key[j]; j++)
            ;
        if (j == k)
            return (int)(i + k);
    }
    return -1;
}

/* Lattice="ax ay az bx by bz cx cy cz" of an extended XYZ comment: the cell's edge
 * vectors as rows (ASE's extxyz). 0 without the key, 1 read, -1 malformed. */
static int parse_lattice(const char *comment, double cell[3][3])
{
    int at = find_key(comment, "lattice="), k;
    const char *v;
    char *end;
    if (at < 0)
        return 0;
    v = comment + at;
    if (*v++ != '"')
        return -1;
    for (k = 0; k < 9; k++) {
        cell[k / 3][k % 3] = strtod(v, &end);
        if (end == v || !isfinite(cell[k / 3][k % 3]))
            return -1;
        v = end;
    }
    v += strspn(v, " \t");
    return *v == '"' ? 1 : -1;
}

/* Parses "name:T:count:..." of the Properties value into columns. */
static rbf_status parse_properties(const char *comment, const rbf_read_options *opt,
                                   const char *value_col, xyz_layout *lay, rbf_io_error *err,
                                   unsigned long long line)
{
    char buf[1024], *p, *fields[3 * 64];
    size_t nf = 0, i, len;
    int at = find_key(comment, "properties=");
    const char *v;
    if (at < 0)
        return RBF_OK;
    v = comment + at;
    if (*v == '"') {
        const char *end = strchr(++v, '"');
        len = end ? (size_t)(end - v) : strlen(v);
    } else {
        len = strcspn(v, " \t");
    }
    if (len >= sizeof buf)
        return io_fail(err, RBF_IO_ERR_PARSE, line, "Properties= is too long");
    memcpy(buf, v, len);
    buf[len] = '\0';
    for (p = buf; nf < sizeof fields / sizeof fields[0];) {
        fields[nf++] = p;
        if (!(p = strchr(p, ':')))
            break;
        *p++ = '\0';
    }
    if (p || nf % 3 != 0)
        return io_fail(err, RBF_IO_ERR_PARSE, line,
                       "Properties= must be name:type:count triples, e.g. "
                       "species:S:1:pos:R:3");
    lay->extended = 1;
    lay->ncols = 0;
    lay->names[0] = '\0';
    lay->species = lay->z = lay->pos = -1;
    for (i = 0; i < nf; i += 3) {
        unsigned long long count;
        const char *name = fields[i], *type = fields[i + 1];
        int col = (int)lay->ncols;
        if (io_parse_ulong(fields[i + 2], &count) || count == 0 || count > 256 ||
            strlen(type) != 1 || !strchr("SRILsril", type[0]))
            return io_fail(err, RBF_IO_ERR_PARSE, line,
                           "Properties entry '%s:%s:%s' has a bad type or count", name, type,
                           fields[i + 2]);
        if (io_streq_nocase(name, "species") && count == 1)
            lay->species = col;
        else if (io_streq_nocase(name, "Z") && count == 1)
            lay->z = col;
        else if (io_streq_nocase(name, "pos") && count == 3)
            lay->pos = col;
        if (count == 1 && io_streq_nocase(name, io_radius_column(opt)))
            lay->radius = col;
        if (count == 1 && value_col && io_streq_nocase(name, value_col))
            lay->value = col;
        if (opt->attribute_column) {
            /* "charges", or one component of a wider column: "momenta[2]" */
            char base[64];
            size_t blen;
            unsigned k;
            if (io_column_component(opt->attribute_column, &blen, &k) && blen < sizeof base) {
                memcpy(base, opt->attribute_column, blen);
                base[blen] = '\0';
                if (io_streq_nocase(name, base) && k < count &&
                    (count > 1) == (strchr(opt->attribute_column, '[') != NULL))
                    lay->attribute = col + (int)k;
            }
            len = strlen(lay->names);
            if (count > 1)
                snprintf(lay->names + len, sizeof lay->names - len, "%s%.20s[0..%llu]",
                         len ? " " : "", name, count - 1);
            else
                snprintf(lay->names + len, sizeof lay->names - len, "%s%.20s", len ? " " : "",
                         name);
        }
        lay->ncols += (size_t)count;
    }
    if (lay->ncols > 256)
        return io_fail(err, RBF_IO_ERR_FORMAT, line, "more than 256 columns per atom");
    if (lay->pos < 0)
        return io_fail(err, RBF_IO_ERR_MISSING, line, "Properties= has no pos:R:3 column");
    if (lay->species < 0 && lay->z < 0)
        return io_fail(err, RBF_IO_ERR_MISSING, line, "Properties= has no species:S:1 column");
    return RBF_OK;
}

static const char *value_column_name(const rbf_read_options *opt, int extended)
{
    (void)extended;
    switch (opt->value_mode) {
    case RBF_VALUE_COLUMN: return opt->value_column;
    case RBF_VALUE_MASS: return "masses";
    case RBF_VALUE_DENSITY: return "density";
    default: return NULL;
    }
}

/* Reads the count line; 0 ok, 1 end of file, else an error status in *st. */
static int read_count(io_lines *lr, const rbf_read_options *opt, unsigned long long *count,
                      rbf_io_error *err, rbf_status *st)
{
    io_tokens t;
    int r;
    do {
        if ((r = io_lines_next(lr, err, st)) <= 0)
            return r < 0 ? -1 : 1;
        io_tokenize(lr->line, &t);
    } while (t.count == 0 && lr->lineno > 1); /* blank lines between frames */
    if (t.count != 1 || io_parse_ulong(t.tok[0], count)) {
        *st = io_fail(err, RBF_IO_ERR_PARSE, lr->lineno,
                      "expected the number of atoms on this line (XYZ format)");
        return -1;
    }
    if (*count > opt->max_particles) {
        *st = io_fail(err, RBF_IO_ERR_TOO_LARGE, lr->lineno,
                      "atom count %llu exceeds max_particles (%zu)", *count, opt->max_particles);
        return -1;
    }
    /* Every atom row needs at least "H 0 0 0\n": refuse counts the file cannot hold. */
    if (lr->src->size_known && *count > io_lines_bytes_left(lr) / 8) {
        *st = io_fail(err, RBF_IO_ERR_TRUNCATED, lr->lineno,
                      "header promises %llu atoms but only %llu bytes follow", *count,
                      io_lines_bytes_left(lr));
        return -1;
    }
    return 0;
}

static rbf_status parse_atom(io_builder *b, io_lines *lr, xyz_layout *lay, io_atom *a)
{
    io_tokens t;
    const char *sym;
    int k;
    io_tokenize(lr->line, &t);
    if (lay->ncols == 0 && !lay->extended) {
        if (t.count < 4)
            return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                           "atom row needs 'element x y z', found %zu columns", t.count);
        lay->ncols = t.count > 256 ? 256 : t.count;
    }
    if (t.count != lay->ncols)
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                       "row has %zu columns, expected %zu (ragged row or truncated line)",
                       t.count, lay->ncols);
    for (k = 0; k < 3; k++)
        if (io_parse_double(t.tok[lay->pos + k], &a->xyz[k]))
            return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                           "coordinate '%s' is not a number", t.tok[lay->pos + k]);
    sym = t.tok[lay->species >= 0 ? lay->species : lay->z];
    a->z = rbf_element_from_symbol(sym, strlen(sym));
    if (a->z == 0 && !b->opt->unknown_element_ok &&
        (b->key_kind == IO_KEY_ELEMENT || b->radius_mode == RBF_RADIUS_COVALENT ||
         b->radius_mode == RBF_RADIUS_VDW))
        return io_fail(b->err, RBF_IO_ERR_UNKNOWN_ELEMENT, lr->lineno,
                       "unknown element '%.16s'" IO_UNKNOWN_HINT, sym);
    if (lay->radius >= 0 && io_parse_double(t.tok[lay->radius], &a->radius))
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno, "radius '%s' is not a number",
                       t.tok[lay->radius]);
    if (lay->value >= 0 && io_parse_double(t.tok[lay->value], &a->value))
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno, "value '%s' is not a number",
                       t.tok[lay->value]);
    if (lay->attribute >= 0 && io_parse_double(t.tok[lay->attribute], &a->attribute))
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno, "attribute '%s' is not a number",
                       t.tok[lay->attribute]);
    a->type = (uint32_t)a->z;
    return io_builder_add(b, a, lr->lineno);
}

static rbf_status resolve_modes(const rbf_read_options *opt, const xyz_layout *lay,
                                const char *value_col, rbf_radius_mode *rm, rbf_io_error *err,
                                unsigned long long line)
{
    *rm = opt->radius_mode == RBF_RADIUS_AUTO ? RBF_RADIUS_COVALENT : opt->radius_mode;
    if (*rm == RBF_RADIUS_SMOOTHING)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, line,
                       "smoothing-length radii need an HDF5 snapshot");
    if (*rm == RBF_RADIUS_COLUMN && lay->radius < 0)
        return io_fail(err, RBF_IO_ERR_MISSING, line, "no column '%s' for the radius%s",
                       io_radius_column(opt), lay->extended ? "" : " (plain XYZ has no named "
                       "columns: use extended XYZ Properties=)");
    if (value_col && lay->value < 0)
        return io_fail(err, RBF_IO_ERR_MISSING, line, "no column '%s' for the value%s",
                       value_col, lay->extended ? "" : " (plain XYZ has no named columns)");
    if (opt->attribute_column && lay->attribute < 0)
        return io_fail_attribute(err, line, opt->attribute_column,
                                 lay->extended ? lay->names
                                               : "no named columns (plain XYZ: write extended "
                                                 "XYZ with Properties=)");
    return RBF_OK;
}

rbf_status io_read_xyz(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                       rbf_io_error *err)
{
    io_lines lr;
    io_builder b;
    rbf_status st = RBF_OK;
    unsigned long long count = 0, i;
    unsigned f;
    int has_cell = 0;
    double cell[3][3];
    io_lines_init(&lr, src);
    memset(&b, 0, sizeof b);
    for (f = 0;; f++) {
        xyz_layout lay = {0, 0, 0, -1, 1, -1, -1, -1, ""}; /* plain: El x y z */
        const char *value_col;
        rbf_radius_mode rm;
        io_atom a;
        int r = read_count(&lr, opt, &count, err, &st);
        if (r == 1) {
            st = f == 0 ? io_fail(err, RBF_IO_ERR_TRUNCATED, 0, "file is empty")
                        : io_fail_frame(err, opt->frame, f, "frame");
            break;
        }
        if (r < 0)
            break;
        io_frame_mark(src, lr.line_offset, lr.lineno);
        if ((r = io_lines_next(&lr, err, &st)) <= 0) {
            if (r == 0)
                st = io_fail(err, RBF_IO_ERR_TRUNCATED, lr.lineno, "file ends before the "
                             "comment line of frame %u", f + src->frame_base);
            break;
        }
        if (f < opt->frame) {
            for (i = 0; i < count && (r = io_lines_next(&lr, err, &st)) > 0; i++)
                ;
            if (i < count) {
                if (r == 0)
                    st = io_fail(err, RBF_IO_ERR_TRUNCATED, lr.lineno,
                                 "file ends after %llu of %llu atoms", i, count);
                break;
            }
            io_frame_complete(src);
            continue;
        }
        value_col = value_column_name(opt, 0);
        if ((has_cell = parse_lattice(lr.line, cell)) < 0) {
            st = io_fail(err, RBF_IO_ERR_PARSE, lr.lineno,
                         "Lattice= must be 9 numbers in double quotes (the cell's vectors)");
            break;
        }
        if ((st = parse_properties(lr.line, opt, value_col, &lay, err, lr.lineno)) != RBF_OK ||
            (st = resolve_modes(opt, &lay, value_col, &rm, err, lr.lineno)) != RBF_OK)
            break;
        io_builder_init(&b, opt, err, rm, value_col != NULL,
                        opt->field_mode == RBF_FIELD_ONE ? IO_KEY_NONE : IO_KEY_ELEMENT);
        io_builder_keep_labels(&b, 0);
        if ((st = io_builder_reserve(&b, io_plausible_count(src, count))) != RBF_OK)
            break;
        memset(&a, 0, sizeof a);
        for (i = 0; i < count; i++) {
            if ((r = io_lines_next(&lr, err, &st)) <= 0) {
                if (r == 0)
                    st = io_fail(err, RBF_IO_ERR_TRUNCATED, lr.lineno,
                                 "file ends after %llu of %llu atoms", i, count);
                break;
            }
            if ((st = parse_atom(&b, &lr, &lay, &a)) != RBF_OK)
                break;
        }
        if (st == RBF_OK && (st = io_builder_finish(&b, RBF_FORMAT_XYZ, out)) == RBF_OK &&
            (out->has_cell = has_cell) != 0)
            memcpy(out->cell, cell, sizeof cell);
        break;
    }
    io_builder_free(&b);
    io_lines_free(&lr);
    return st;
}
