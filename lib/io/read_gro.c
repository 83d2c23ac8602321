/* GROMACS .gro: line 1 a title, line 2 the atom count, then one fixed-column
 * line per atom (residue number 1-5, residue name 6-10, atom name 11-15, atom
 * number 16-20, then x y z in nm, and optionally velocities), then the box line.
 * GROMACS writes %8.3f coordinates but reads any precision: the field width is
 * the distance between the first two decimal points, as in GROMACS' own reader.
 * Positions are converted from nm to angstrom (x10), as MDAnalysis and ASE do,
 * so the angstrom radius tables fit. Frames follow each other. */
#include "io_internal.h"

#include <math.h>
#include <string.h>

#define GRO_NM_TO_ANGSTROM 10.0

/* Width of one coordinate field from the first atom line (8 unless written with
 * another precision): the distance between the first two '.' after column 20. */
static size_t field_width(const char *line, size_t len)
{
    const char *a = len > 20 ? memchr(line + 20, '.', len - 20) : NULL, *b;
    if (!a)
        return 8;
    b = memchr(a + 1, '.', len - (size_t)(a + 1 - line));
    return b && b - a >= 4 && b - a <= 20 ? (size_t)(b - a) : 8;
}

/* Velocity component 0..2 for the attribute "vx" "vy" "vz", else -1. */
static int velocity_component(const char *name)
{
    static const char *const v[3] = {"vx", "vy", "vz"};
    int k;
    for (k = 0; name && k < 3; k++)
        if (io_streq_nocase(name, v[k]))
            return k;
    return -1;
}

/* Velocity k (nm/ps, as stored) after the coordinates, same field width. */
static rbf_status velocity(io_builder *b, const io_lines *lr, size_t width, int k, double *out)
{
    const size_t from = 21 + (3 + (size_t)k) * width, to = 20 + (4 + (size_t)k) * width;
    char f[24];
    if (lr->len < to)
        return io_fail(b->err, RBF_IO_ERR_MISSING, lr->lineno,
                       "attribute '%s': this atom line has no velocities (columns %zu-%zu)",
                       b->opt->attribute_column, from, to);
    io_fixed_field(lr->line, lr->len, from, to, f, sizeof f);
    if (io_parse_double(f, out))
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                       "velocity in columns %zu-%zu is '%s', not a number", from, to, f);
    return RBF_OK;
}

static rbf_status parse_atom(io_builder *b, const io_lines *lr, size_t width, uint32_t index)
{
    rbf_status st;
    static const char *const axis[3] = {"x", "y", "z"};
    char res[8], name[8], name4[5], f[24], sym[3];
    io_atom a;
    rbf_atom_label label;
    size_t k, n;
    if (lr->len < 20 + 3 * width)
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                       "atom line has %zu columns, coordinates need %zu (GRO format)",
                       lr->len, 20 + 3 * width);
    memset(&a, 0, sizeof a);
    for (k = 0; k < 3; k++) {
        double v;
        io_fixed_field(lr->line, lr->len, 21 + k * width, 20 + (k + 1) * width, f, sizeof f);
        if (io_parse_double(f, &v))
            return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                           "%s in columns %zu-%zu is '%s', not a number", axis[k],
                           21 + k * width, 20 + (k + 1) * width, f);
        a.xyz[k] = v * GRO_NM_TO_ANGSTROM;
    }
    io_fixed_field(lr->line, lr->len, 6, 10, res, sizeof res);
    io_fixed_field(lr->line, lr->len, 11, 15, name, sizeof name);
    /* GROMACS right-justifies names: the element is read from the trimmed name. */
    n = strlen(name) < 4 ? strlen(name) : 4;
    memset(name4, ' ', 4);
    memcpy(name4, name, n);
    name4[4] = '\0';
    a.z = io_element_from_name(name4, res, sym);
    /* by name: CHARMM's TIP4P OM would guess O */
    if (io_is_virtual_site(name4, res) && io_builder_virtual_site(b, &a))
        return RBF_OK;
    if (a.z == 0 && !a.virtual_site && !b->opt->unknown_element_ok &&
        (b->key_kind == IO_KEY_ELEMENT || b->radius_mode == RBF_RADIUS_COVALENT ||
         b->radius_mode == RBF_RADIUS_VDW))
        return io_fail(b->err, RBF_IO_ERR_UNKNOWN_ELEMENT, lr->lineno,
                       "unknown element for atom '%s' in residue '%s'" IO_UNKNOWN_HINT, name,
                       res);
    a.type = (uint32_t)a.z;
    if (b->per_labels) {
        double v;
        memset(&label, 0, sizeof label);
        label.index = index;
        io_label_copy(label.name, sizeof label.name, name, strlen(name));
        io_label_copy(label.resname, sizeof label.resname, res, strlen(res));
        io_fixed_field(lr->line, lr->len, 1, 5, f, sizeof f);
        if (io_parse_double(f, &v) || !(v >= -1e9 && v <= 1e9) || v != floor(v))
            return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                           "residue number in columns 1-5 is '%s', not an integer", f);
        label.resid = (int32_t)v;
        a.label = &label;
    }
    if (b->per_attribute &&
        (st = velocity(b, lr, width, velocity_component(b->opt->attribute_column),
                       &a.attribute)) != RBF_OK)
        return st;
    return io_builder_add(b, &a, lr->lineno);
}

static rbf_status gro_modes(const rbf_read_options *opt, rbf_radius_mode *rm, rbf_io_error *err)
{
    *rm = opt->radius_mode == RBF_RADIUS_AUTO ? RBF_RADIUS_COVALENT : opt->radius_mode;
    if (*rm == RBF_RADIUS_SMOOTHING || *rm == RBF_RADIUS_COLUMN)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0,
                       "GRO files have no radius column: use covalent, vdw or constant radii");
    if (opt->value_mode != RBF_VALUE_CONSTANT)
        return io_fail(err, RBF_IO_ERR_MISSING, 0,
                       "GRO files have no value columns: use a constant value");
    if (opt->attribute_column && velocity_component(opt->attribute_column) < 0)
        return io_fail_attribute(err, 0, opt->attribute_column,
                                 "vx vy vz (the velocities, when the file has them)");
    return RBF_OK;
}

/* Reads a line that must exist; 0 ok, else an error status. */
static rbf_status need_line(io_lines *lr, rbf_io_error *err, const char *what)
{
    rbf_status st = RBF_OK;
    int r = io_lines_next(lr, err, &st);
    if (r == 0)
        return io_fail(err, RBF_IO_ERR_TRUNCATED, lr->lineno, "file ends before %s", what);
    return r < 0 ? st : RBF_OK;
}

/* The box line holds 3 or 9 numbers (GROMACS reads them free-format), or none
 * (ASE writes an empty line for a system without a cell); 1 or 2 on the file's
 * last line is a cut file, else a malformed one. box gets the 9 numbers in the
 * file's order, v1(x) v2(y) v3(z) v1(y) v1(z) v2(x) v2(z) v3(x) v3(y), 0 where absent. */
static rbf_status check_box_line(const io_lines *lr, double box[9], rbf_io_error *err)
{
    io_tokens t;
    size_t k;
    io_tokenize(lr->line, &t);
    memset(box, 0, 9 * sizeof *box);
    for (k = 0; k < t.count; k++)
        if (k >= 9 || io_parse_double(t.tok[k], &box[k]))
            return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno, k >= 9
                           ? "box line has more than 9 numbers (GRO format)"
                           : "box line: '%s' is not a number (GRO format)", t.tok[k]);
    if (t.count == 0 || t.count == 3 || t.count == 9)
        return RBF_OK;
    return io_fail(err, t.count < 3 && io_lines_bytes_left(lr) == 0 ? RBF_IO_ERR_TRUNCATED
                                                                     : RBF_IO_ERR_PARSE,
                   lr->lineno, "box line has %zu numbers, not 3 or 9 (or none) (GRO format)",
                   (size_t)t.count);
}

/* The box (nm) as edge vectors in angstrom: a = (v1x v1y v1z), b = (v2x v2y v2z),
 * c = (v3x v3y v3z), as GROMACS and MDAnalysis read it; an all-zero box is none. */
static void set_cell(const double box[9], rbf_particle_data *out)
{
    static const int where[9][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2},
                                    {1, 0}, {1, 2}, {2, 0}, {2, 1}};
    int k;
    for (k = 0; k < 9; k++) {
        out->cell[where[k][0]][where[k][1]] = 10.0 * box[k];
        out->has_cell |= box[k] != 0.0;
    }
}

rbf_status io_read_gro(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                       rbf_io_error *err)
{
    io_lines lr;
    io_builder b;
    rbf_radius_mode rm;
    rbf_status st;
    unsigned f;
    double box[9];
    if ((st = gro_modes(opt, &rm, err)) != RBF_OK)
        return st;
    io_lines_init(&lr, src);
    io_builder_init(&b, opt, err, rm, 0,
                    opt->field_mode == RBF_FIELD_ONE ? IO_KEY_NONE : IO_KEY_ELEMENT);
    io_builder_keep_labels(&b, 0);
    for (f = 0;; f++) {
        unsigned long long count, i;
        io_tokens t;
        size_t width = 8;
        int r = io_lines_next(&lr, err, &st);
        if (r < 0)
            break;
        if (r == 0) {
            st = f == 0 ? io_fail(err, RBF_IO_ERR_TRUNCATED, 0, "file is empty")
                        : io_fail_frame(err, opt->frame, f, "frame");
            break;
        }
        io_frame_mark(src, lr.line_offset, lr.lineno); /* the title line */
        if ((st = need_line(&lr, err, "the atom count (line 2 of a GRO frame)")) != RBF_OK)
            break;
        io_tokenize(lr.line, &t);
        if (t.count != 1 || io_parse_ulong(t.tok[0], &count)) {
            st = io_fail(err, RBF_IO_ERR_PARSE, lr.lineno,
                         "expected the number of atoms on this line (GRO format)");
            break;
        }
        /* Every atom line holds at least 44 bytes: refuse counts the file cannot hold. */
        if (count > opt->max_particles ||
            (src->size_known && count > io_lines_bytes_left(&lr) / 44)) {
            st = io_fail(err, count > opt->max_particles ? RBF_IO_ERR_TOO_LARGE
                                                         : RBF_IO_ERR_TRUNCATED,
                         lr.lineno, "atom count %llu: %s", count,
                         count > opt->max_particles ? "exceeds max_particles"
                                                    : "more than the file's size can hold");
            break;
        }
        if (f == opt->frame &&
            (st = io_builder_reserve(&b, io_plausible_count(src, count))) != RBF_OK)
            break;
        for (i = 0; i < count && st == RBF_OK; i++) {
            if ((st = need_line(&lr, err, "the last atom of the frame")) != RBF_OK)
                break;
            if (f != opt->frame)
                continue;
            if (i == 0)
                width = field_width(lr.line, lr.len);
            st = parse_atom(&b, &lr, width, (uint32_t)i);
        }
        if (st == RBF_OK)
            st = need_line(&lr, err, "the box line that ends a GRO frame");
        if (st == RBF_OK)
            st = check_box_line(&lr, box, err);
        if (st != RBF_OK)
            break;
        io_frame_complete(src); /* a trajectory cut after here keeps this frame */
        if (f < opt->frame)
            continue;
        if (b.n == 0)
            st = io_fail(err, RBF_ERR_NO_PARTICLES, lr.lineno, "frame %u has no atoms%s",
                         f + src->frame_base, b.virtual_sites ? " but virtual sites "
                         "(keep_virtual_sites, --keep-virtual-sites in the tools, keeps them)" : "");
        else if ((st = io_builder_finish(&b, RBF_FORMAT_GRO, out)) == RBF_OK)
            set_cell(box, out);
        break;
    }
    io_builder_free(&b);
    io_lines_free(&lr);
    return st;
}
