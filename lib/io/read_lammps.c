/* LAMMPS text dump ("dump atom" / "dump custom"): ITEM: TIMESTEP, NUMBER OF ATOMS,
 * BOX BOUNDS (orthogonal or triclinic "xy xz yz"), ATOMS <columns>. Columns may
 * come in any order; coordinates are x y z, xu yu zu, xs ys zs or xsu ysu zsu
 * (scaled ones are mapped through the box, triclinic tilt included). */
#include "io_internal.h"

#include <string.h>

typedef struct lmp_box {
    int have, triclinic;
    double lo[3], hi[3], tilt[3]; /* tilt: xy, xz, yz */
} lmp_box;

typedef struct lmp_cols {
    size_t ncols;
    int pos, scaled, type, element, radius, value, attribute;
    int pc[3];
} lmp_cols;

static int col_index(const io_tokens *t, const char *name)
{
    size_t i;
    for (i = 2; i < t->count && i < 256; i++)
        if (name && io_streq_nocase(t->tok[i], name))
            return (int)(i - 2);
    return -1;
}

static rbf_status parse_columns(char *header, const rbf_read_options *opt, lmp_cols *c,
                                rbf_io_error *err, unsigned long long line)
{
    static const char *const sets[4][3] = {
        {"x", "y", "z"}, {"xu", "yu", "zu"}, {"xs", "ys", "zs"}, {"xsu", "ysu", "zsu"}};
    io_tokens t;
    const char *vname = NULL;
    int s, k;
    memset(c, 0, sizeof *c);
    io_tokenize(header, &t); /* "ITEM:" "ATOMS" col... */
    if (t.count > 256)
        return io_fail(err, RBF_IO_ERR_FORMAT, line, "more than 254 atom columns");
    c->ncols = t.count - 2;
    c->pos = -1;
    for (s = 0; s < 4 && c->pos < 0; s++) {
        for (k = 0; k < 3; k++)
            c->pc[k] = col_index(&t, sets[s][k]);
        if (c->pc[0] >= 0 && c->pc[1] >= 0 && c->pc[2] >= 0) {
            c->pos = s;
            c->scaled = s >= 2;
        }
    }
    if (c->pos < 0)
        return io_fail(err, RBF_IO_ERR_MISSING, line,
                       "ITEM: ATOMS has no coordinates (x y z, xu yu zu, xs ys zs or xsu ysu zsu)");
    c->type = col_index(&t, "type");
    c->element = col_index(&t, "element");
    c->radius = col_index(&t, io_radius_column(opt));
    if (opt->value_mode == RBF_VALUE_COLUMN)
        vname = opt->value_column;
    else if (opt->value_mode == RBF_VALUE_MASS)
        vname = "mass";
    else if (opt->value_mode == RBF_VALUE_DENSITY)
        vname = col_index(&t, "density") >= 0 ? "density" : "rho";
    c->value = col_index(&t, vname);
    if (vname && c->value < 0)
        return io_fail(err, RBF_IO_ERR_MISSING, line, "ITEM: ATOMS has no column '%s'", vname);
    c->attribute = col_index(&t, opt->attribute_column);
    if (opt->attribute_column && c->attribute < 0) {
        char have[160] = "";
        size_t i;
        for (i = 2; i < t.count && strlen(have) + 1 < sizeof have; i++)
            snprintf(have + strlen(have), sizeof have - strlen(have), "%s%s", i > 2 ? " " : "",
                     t.tok[i]);
        return io_fail_attribute(err, line, opt->attribute_column, have);
    }
    return RBF_OK;
}

static rbf_status parse_box(io_lines *lr, const char *header, lmp_box *box, rbf_io_error *err)
{
    rbf_status st = RBF_OK;
    int k;
    box->triclinic = strstr(header, "xy") != NULL;
    for (k = 0; k < 3; k++) {
        io_tokens t;
        int r = io_lines_next(lr, err, &st);
        if (r <= 0)
            return r < 0 ? st : io_fail(err, RBF_IO_ERR_TRUNCATED, lr->lineno,
                                        "file ends inside BOX BOUNDS");
        io_tokenize(lr->line, &t);
        if (t.count != (size_t)(box->triclinic ? 3 : 2) || io_parse_double(t.tok[0], &box->lo[k]) ||
            io_parse_double(t.tok[1], &box->hi[k]) ||
            (box->triclinic && io_parse_double(t.tok[2], &box->tilt[k])))
            return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno, "BOX BOUNDS line needs %s",
                           box->triclinic ? "lo hi tilt" : "lo hi");
    }
    if (box->triclinic) {
        /* Dumps store the bounding box of the tilted cell; undo it (LAMMPS manual,
         * "Triclinic (non-orthogonal) simulation boxes"). */
        double xy = box->tilt[0], xz = box->tilt[1], yz = box->tilt[2];
        double mn = 0, mx = 0, v[3];
        v[0] = xy; v[1] = xz; v[2] = xy + xz;
        for (k = 0; k < 3; k++) {
            mn = v[k] < mn ? v[k] : mn;
            mx = v[k] > mx ? v[k] : mx;
        }
        box->lo[0] -= mn;
        box->hi[0] -= mx;
        box->lo[1] -= yz < 0 ? yz : 0;
        box->hi[1] -= yz > 0 ? yz : 0;
    }
    box->have = 1;
    return RBF_OK;
}

static rbf_status parse_atom(io_builder *b, io_lines *lr, const lmp_cols *c,
                             const lmp_box *box)
{
    io_tokens t;
    io_atom a;
    double s[3];
    int k;
    memset(&a, 0, sizeof a);
    io_tokenize(lr->line, &t);
    if (t.count != c->ncols)
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                       "row has %zu columns, ITEM: ATOMS names %zu (ragged row)", t.count,
                       c->ncols);
    for (k = 0; k < 3; k++)
        if (io_parse_double(t.tok[c->pc[k]], &s[k]))
            return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                           "coordinate '%s' is not a number", t.tok[c->pc[k]]);
    if (c->scaled) {
        double l[3];
        for (k = 0; k < 3; k++)
            l[k] = box->hi[k] - box->lo[k];
        a.xyz[0] = box->lo[0] + s[0] * l[0] + s[1] * box->tilt[0] + s[2] * box->tilt[1];
        a.xyz[1] = box->lo[1] + s[1] * l[1] + s[2] * box->tilt[2];
        a.xyz[2] = box->lo[2] + s[2] * l[2];
    } else {
        memcpy(a.xyz, s, sizeof s);
    }
    if (c->type >= 0) {
        unsigned long long ty;
        if (io_parse_ulong(t.tok[c->type], &ty) || ty > 0xFFFFFFFFull)
            return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno,
                           "type '%s' is not a non-negative integer", t.tok[c->type]);
        a.type = (uint32_t)ty;
    }
    if (c->element >= 0) {
        const char *e = t.tok[c->element];
        a.z = rbf_element_from_symbol(e, strlen(e));
        if (a.z == 0 && !b->opt->unknown_element_ok &&
            (b->radius_mode == RBF_RADIUS_COVALENT || b->radius_mode == RBF_RADIUS_VDW ||
             b->key_kind == IO_KEY_ELEMENT))
            return io_fail(b->err, RBF_IO_ERR_UNKNOWN_ELEMENT, lr->lineno,
                           "unknown element '%.16s'" IO_UNKNOWN_HINT, e);
    }
    if (c->radius >= 0 && b->radius_mode == RBF_RADIUS_COLUMN &&
        io_parse_double(t.tok[c->radius], &a.radius))
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno, "radius '%s' is not a number",
                       t.tok[c->radius]);
    if (c->value >= 0 && io_parse_double(t.tok[c->value], &a.value))
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno, "value '%s' is not a number",
                       t.tok[c->value]);
    if (c->attribute >= 0 && io_parse_double(t.tok[c->attribute], &a.attribute))
        return io_fail(b->err, RBF_IO_ERR_PARSE, lr->lineno, "attribute '%s' is not a number",
                       t.tok[c->attribute]);
    return io_builder_add(b, &a, lr->lineno);
}

static rbf_status start_frame(io_builder *b, const rbf_read_options *opt, const lmp_cols *c,
                              unsigned long long line)
{
    rbf_radius_mode rm = opt->radius_mode;
    io_key_kind key = IO_KEY_NONE;
    if (rm == RBF_RADIUS_AUTO)
        rm = c->element >= 0 ? RBF_RADIUS_COVALENT
             : c->radius >= 0 ? RBF_RADIUS_COLUMN : RBF_RADIUS_CONSTANT;
    if (rm == RBF_RADIUS_SMOOTHING)
        return io_fail(b->err, RBF_ERR_BAD_PARAMETER, line, "smoothing-length radii need HDF5");
    if (rm == RBF_RADIUS_COLUMN && c->radius < 0)
        return io_fail(b->err, RBF_IO_ERR_MISSING, line, "ITEM: ATOMS has no column '%s'",
                       io_radius_column(opt));
    if ((rm == RBF_RADIUS_COVALENT || rm == RBF_RADIUS_VDW ||
         opt->field_mode == RBF_FIELD_ELEMENT) && c->element < 0)
        return io_fail(b->err, RBF_IO_ERR_MISSING, line,
                       "element radii or fields need an 'element' column (dump_modify element)");
    if (opt->field_mode == RBF_FIELD_TYPE && c->type < 0)
        return io_fail(b->err, RBF_IO_ERR_MISSING, line, "per-type fields need a 'type' column");
    if (opt->field_mode == RBF_FIELD_ELEMENT)
        key = IO_KEY_ELEMENT;
    else if (opt->field_mode == RBF_FIELD_TYPE)
        key = IO_KEY_TYPE;
    io_builder_init(b, opt, b->err, rm, c->value >= 0, key);
    io_builder_keep_labels(b, 1);
    return RBF_OK;
}

/* Reads the one-number line after ITEM: NUMBER OF ATOMS. */
static rbf_status read_natoms(io_lines *lr, const rbf_read_options *opt,
                              unsigned long long *n, rbf_io_error *err)
{
    rbf_status st = RBF_OK;
    io_tokens t;
    int r = io_lines_next(lr, err, &st);
    if (r <= 0)
        return r < 0 ? st : io_fail(err, RBF_IO_ERR_TRUNCATED, lr->lineno,
                                    "file ends after ITEM: NUMBER OF ATOMS");
    io_tokenize(lr->line, &t);
    if (t.count != 1 || io_parse_ulong(t.tok[0], n))
        return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno, "expected the number of atoms");
    if (*n > opt->max_particles)
        return io_fail(err, RBF_IO_ERR_TOO_LARGE, lr->lineno,
                       "%llu atoms exceed max_particles (%zu)", *n, opt->max_particles);
    /* The shortest atom row is "0 0 0\n": a larger count cannot be in the file. */
    if (lr->src->size_known && *n > io_lines_bytes_left(lr) / 6)
        return io_fail(err, RBF_IO_ERR_TRUNCATED, lr->lineno,
                       "header promises %llu atoms but only %llu bytes follow", *n,
                       io_lines_bytes_left(lr));
    return RBF_OK;
}

/* The box as edge vectors a = (lx, 0, 0), b = (xy, ly, 0), c = (xz, yz, lz) from
 * the corner (xlo, ylo, zlo), as LAMMPS defines its cell (and ASE reads it). */
static void box_cell(const lmp_box *box, rbf_particle_data *out)
{
    int k;
    memset(out->cell, 0, sizeof out->cell);
    for (k = 0; k < 3; k++) {
        out->cell[k][k] = box->hi[k] - box->lo[k];
        out->cell_origin[k] = box->lo[k];
    }
    out->cell[1][0] = box->tilt[0];
    out->cell[2][0] = box->tilt[1];
    out->cell[2][1] = box->tilt[2];
    out->has_cell = 1;
}

rbf_status io_read_lammps(io_source *src, const rbf_read_options *opt,
                          rbf_particle_data *out, rbf_io_error *err)
{
    io_lines lr;
    io_builder b;
    lmp_box box;
    rbf_status st = RBF_OK;
    unsigned long long natoms = 0, i;
    unsigned frame = 0;
    int have_n = 0, r = 0, done = 0, frame_starts = 1, tail = 0;
    unsigned long long head_offset = 0, head_line = 1; /* where this timestep began */
    memset(&box, 0, sizeof box);
    io_lines_init(&lr, src);
    io_builder_init(&b, opt, err, RBF_RADIUS_CONSTANT, 0, IO_KEY_NONE);
    while (!done && st == RBF_OK && (r = io_lines_next(&lr, err, &st)) > 0) {
        if (frame_starts && lr.line[strspn(lr.line, " \t")] != '\0')
            tail = 1; /* text after a timestep's atoms: the next one has begun */
        if (strncmp(lr.line, "ITEM:", 5) != 0) {
            if (lr.lineno == 1)
                st = io_fail(err, RBF_IO_ERR_FORMAT, 1, "not a LAMMPS dump: no 'ITEM:' line");
            continue; /* values of items we do not use (TIMESTEP, UNITS, TIME) */
        }
        if (frame_starts) { /* the first item of a timestep: nothing carries over */
            head_offset = lr.line_offset;
            head_line = lr.lineno;
            frame_starts = 0;
            memset(&box, 0, sizeof box);
        }
        if (strstr(lr.line, "NUMBER OF ATOMS")) {
            st = read_natoms(&lr, opt, &natoms, err);
            have_n = 1;
        } else if (strstr(lr.line, "BOX BOUNDS")) {
            char header[64];
            snprintf(header, sizeof header, "%s", lr.line);
            st = parse_box(&lr, header, &box, err);
        } else if (strncmp(lr.line, "ITEM: ATOMS", 11) == 0) {
            lmp_cols c;
            unsigned long long head = lr.lineno;
            if (!have_n) {
                st = io_fail(err, RBF_IO_ERR_FORMAT, lr.lineno,
                             "ITEM: ATOMS before ITEM: NUMBER OF ATOMS");
                break;
            }
            /* A timestep is a frame once it has atoms (a cut-off last one is not). */
            io_frame_mark(src, head_offset, head_line);
            if (frame++ < opt->frame) { /* skip this timestep's rows */
                for (i = 0; i < natoms && (r = io_lines_next(&lr, err, &st)) > 0; i++)
                    ;
                if (i < natoms && r == 0)
                    st = io_fail(err, RBF_IO_ERR_TRUNCATED, lr.lineno,
                                 "file ends after %llu of %llu atoms", i, natoms);
                else if (i == natoms)
                    io_frame_complete(src);
                have_n = 0;
                frame_starts = 1;
                tail = 0;
                continue;
            }
            if ((st = parse_columns(lr.line, opt, &c, err, head)) != RBF_OK)
                break;
            if (c.scaled && !box.have) {
                st = io_fail(err, RBF_IO_ERR_MISSING, head,
                             "scaled coordinates need ITEM: BOX BOUNDS before ITEM: ATOMS");
                break;
            }
            if ((st = start_frame(&b, opt, &c, head)) != RBF_OK ||
                (st = io_builder_reserve(&b, io_plausible_count(src, natoms))) != RBF_OK)
                break;
            for (i = 0; i < natoms && st == RBF_OK; i++) {
                if ((r = io_lines_next(&lr, err, &st)) <= 0) {
                    if (r == 0)
                        st = io_fail(err, RBF_IO_ERR_TRUNCATED, lr.lineno,
                                     "file ends after %llu of %llu atoms", i, natoms);
                    break;
                }
                st = parse_atom(&b, &lr, &c, &box);
            }
            done = 1;
        }
    }
    /* Indexing a trajectory: items after the last timestep's atoms are the head
     * of a timestep the file cut off, which the index reports (its frames stay) */
    if (st == RBF_OK && !done && src->frames && frame > 0 && tail)
        st = io_fail(err, RBF_IO_ERR_TRUNCATED, lr.lineno,
                     "file ends inside the header of timestep %u", frame + src->frame_base);
    if (st == RBF_OK && !done)
        st = frame == 0 ? io_fail(err, RBF_IO_ERR_FORMAT, 0, "no ITEM: ATOMS section")
                        : io_fail_frame(err, opt->frame, frame, "timestep");
    if (st == RBF_OK && (st = io_builder_finish(&b, RBF_FORMAT_LAMMPS, out)) == RBF_OK &&
        box.have)
        box_cell(&box, out);
    io_builder_free(&b);
    io_lines_free(&lr);
    return st;
}
