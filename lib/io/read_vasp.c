/* VASP structure files. POSCAR / CONTCAR: a comment line; the scale (one number, or
 * a negative one giving the cell volume, or three numbers scaling x, y and z); three
 * lattice vectors; the species names (VASP 5; VASP 4 files have none, and ASE then
 * takes them from the comment line, as here); the count of each species; optional
 * "Selective dynamics"; "Direct" (fractions of the lattice vectors) or "Cartesian"
 * (scaled by the scale); one line per atom. What follows the atoms (velocities,
 * predictor-corrector data) is not read. XDATCAR: the same header up to the counts,
 * then frames "Direct configuration= k" of fractional coordinates; a run with a
 * changing cell repeats the header before each frame. Lengths are angstrom. */
#include "io_internal.h"

#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <string.h>

#define VASP_MAX_SPECIES 256

typedef struct vasp_header {
    double cell[3][3];           /* rows, scaled */
    double axis_scale[3];        /* Cartesian coordinates are multiplied by these */
    int z[VASP_MAX_SPECIES];
    unsigned long long count[VASP_MAX_SPECIES];
    size_t nspecies;
    unsigned long long natoms;
} vasp_header;

static rbf_status need_line(io_lines *lr, rbf_io_error *err, const char *what)
{
    rbf_status st = RBF_OK;
    int r = io_lines_next(lr, err, &st);
    if (r == 0)
        return io_fail(err, RBF_IO_ERR_TRUNCATED, lr->lineno, "file ends before %s", what);
    return r < 0 ? st : RBF_OK;
}

/* Reads n numbers from the current line's first tokens. */
static rbf_status numbers(io_lines *lr, size_t n, double *v, rbf_io_error *err, const char *what)
{
    io_tokens t;
    size_t k;
    io_tokenize(lr->line, &t);
    if (t.count < n)
        return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno, "%s needs %zu numbers, the line has "
                       "%zu words", what, n, t.count);
    for (k = 0; k < n; k++)
        if (io_parse_double(t.tok[k], &v[k]) || !isfinite(v[k]))
            return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno, "%s: '%.32s' is not a finite "
                           "number", what, t.tok[k]);
    return RBF_OK;
}

/* An element from a species label: "Fe", "Fe_pv", "Fe/..." (POTCAR names). */
static int species_element(const char *label)
{
    size_t len = strcspn(label, "_/:.");
    return rbf_element_from_symbol(label, len);
}

/* Lines 2 up to the counts (the comment line is the current one). */
static rbf_status read_header(io_lines *lr, const rbf_read_options *opt, vasp_header *h,
                              rbf_io_error *err)
{
    char comment[512];
    double scale[3], vol;
    io_tokens t;
    size_t k, i;
    rbf_status st;
    int named;
    memset(h, 0, sizeof *h);
    snprintf(comment, sizeof comment, "%s", lr->line);
    if ((st = need_line(lr, err, "the scale line (line 2 of a POSCAR)")) != RBF_OK)
        return st;
    io_tokenize(lr->line, &t);
    if ((st = numbers(lr, t.count >= 3 ? 3 : 1, scale, err, "the scale")) != RBF_OK)
        return st;
    if (t.count < 3)
        scale[1] = scale[2] = scale[0];
    for (k = 0; k < 3; k++) {
        if ((st = need_line(lr, err, "the three lattice vectors")) != RBF_OK ||
            (st = numbers(lr, 3, h->cell[k], err, "a lattice vector")) != RBF_OK)
            return st;
    }
    vol = h->cell[0][0] * (h->cell[1][1] * h->cell[2][2] - h->cell[1][2] * h->cell[2][1]) -
          h->cell[0][1] * (h->cell[1][0] * h->cell[2][2] - h->cell[1][2] * h->cell[2][0]) +
          h->cell[0][2] * (h->cell[1][0] * h->cell[2][1] - h->cell[1][1] * h->cell[2][0]);
    if (t.count < 3 && scale[0] < 0) { /* a negative scale is the cell's volume */
        if (fabs(vol) == 0)
            return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno, "the lattice vectors span no "
                           "volume, so a negative scale (a volume) cannot apply");
        scale[0] = scale[1] = scale[2] = cbrt(-scale[0] / fabs(vol));
    }
    for (k = 0; k < 3; k++) {
        if (!(scale[k] > 0))
            return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno - 3, "scale %g is not positive "
                           "(three scales must all be)", scale[k]);
        h->axis_scale[k] = scale[k];
    }
    for (k = 0; k < 3; k++)
        for (i = 0; i < 3; i++)
            h->cell[k][i] *= scale[i];
    /* Line 6: species names (VASP 5), or already the counts (VASP 4). */
    if ((st = need_line(lr, err, "the species and counts lines")) != RBF_OK)
        return st;
    io_tokenize(lr->line, &t);
    named = t.count > 0 && !isdigit((unsigned char)t.tok[0][0]);
    if (named) {
        if (t.count > VASP_MAX_SPECIES)
            return io_fail(err, RBF_IO_ERR_TOO_LARGE, lr->lineno, "more than %d species",
                           VASP_MAX_SPECIES);
        h->nspecies = t.count;
        for (k = 0; k < t.count; k++)
            if (!(h->z[k] = species_element(t.tok[k])) && !opt->unknown_element_ok)
                return io_fail(err, RBF_IO_ERR_UNKNOWN_ELEMENT, lr->lineno,
                               "unknown element '%.16s' in the species line" IO_UNKNOWN_HINT,
                               t.tok[k]);
        if ((st = need_line(lr, err, "the counts line")) != RBF_OK)
            return st;
        io_tokenize(lr->line, &t);
    }
    if (t.count == 0 || t.count > VASP_MAX_SPECIES || (named && t.count != h->nspecies))
        return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno, "expected %zu atom counts (one per "
                       "species), found %zu words", named ? h->nspecies : t.count, t.count);
    for (k = 0; k < t.count; k++) {
        if (io_parse_ulong(t.tok[k], &h->count[k]))
            return io_fail(err, RBF_IO_ERR_PARSE, lr->lineno, "atom count '%.32s' is not a "
                           "whole number", t.tok[k]);
        h->natoms += h->count[k];
        if (h->natoms > opt->max_particles)
            return io_fail(err, RBF_IO_ERR_TOO_LARGE, lr->lineno, "%llu atoms exceed "
                           "max_particles (%zu)", h->natoms, opt->max_particles);
    }
    if (!named) { /* VASP 4: the comment line may name the species, one word each (as
                     ASE writes and reads it) */
        io_tokens c;
        h->nspecies = t.count;
        io_tokenize(comment, &c);
        for (k = 0; k < h->nspecies; k++) {
            h->z[k] = c.count == h->nspecies ? species_element(c.tok[k]) : 0;
            if (!h->z[k] && !opt->unknown_element_ok)
                return io_fail(err, RBF_IO_ERR_UNKNOWN_ELEMENT, lr->lineno - 5,
                               "no species names (a VASP 4 file) and the comment line does "
                               "not name %zu elements: add a line of element symbols above "
                               "the counts" IO_UNKNOWN_HINT, h->nspecies);
        }
    }
    if (h->natoms == 0)
        return io_fail(err, RBF_ERR_NO_PARTICLES, lr->lineno, "the counts add up to 0 atoms");
    /* Every atom line holds at least "0 0 0\n". */
    if (lr->src->size_known && io_lines_bytes_left(lr) / 6 < h->natoms)
        return io_fail(err, RBF_IO_ERR_TRUNCATED, lr->lineno, "the counts promise %llu atoms, "
                       "more than the %llu bytes left can hold", h->natoms,
                       io_lines_bytes_left(lr));
    return RBF_OK;
}

static rbf_status vasp_modes(const rbf_read_options *opt, rbf_radius_mode *rm,
                             rbf_io_error *err)
{
    *rm = opt->radius_mode == RBF_RADIUS_AUTO ? RBF_RADIUS_COVALENT : opt->radius_mode;
    if (*rm == RBF_RADIUS_SMOOTHING || *rm == RBF_RADIUS_COLUMN)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0,
                       "VASP files have no radius column: use covalent, vdw or constant radii");
    if (opt->value_mode != RBF_VALUE_CONSTANT)
        return io_fail(err, RBF_IO_ERR_MISSING, 0,
                       "VASP files have no value columns: use a constant value");
    if (opt->attribute_column)
        return io_fail_attribute(err, 0, opt->attribute_column, "none (VASP positions only)");
    return RBF_OK;
}

/* The atoms of one frame, the current line being the one before the first atom. */
static rbf_status read_atoms(io_lines *lr, const vasp_header *h, int cartesian,
                             const rbf_read_options *opt, rbf_format format,
                             rbf_particle_data *out, rbf_io_error *err)
{
    io_builder b;
    rbf_radius_mode rm;
    rbf_status st;
    size_t s, i;
    if ((st = vasp_modes(opt, &rm, err)) != RBF_OK)
        return st;
    io_builder_init(&b, opt, err, rm, 0,
                    opt->field_mode == RBF_FIELD_ONE ? IO_KEY_NONE : IO_KEY_ELEMENT);
    io_builder_keep_labels(&b, 0);
    st = io_builder_reserve(&b, io_plausible_count(lr->src, h->natoms));
    for (s = 0; st == RBF_OK && s < h->nspecies; s++)
        for (i = 0; st == RBF_OK && i < h->count[s]; i++) {
            double v[3];
            io_atom a;
            int k;
            if ((st = need_line(lr, err, "the last atom")) != RBF_OK ||
                (st = numbers(lr, 3, v, err, "an atom line")) != RBF_OK)
                break;
            memset(&a, 0, sizeof a);
            for (k = 0; k < 3; k++)
                a.xyz[k] = cartesian ? v[k] * h->axis_scale[k]
                                     : v[0] * h->cell[0][k] + v[1] * h->cell[1][k] +
                                           v[2] * h->cell[2][k];
            a.z = h->z[s];
            a.type = (uint32_t)a.z;
            st = io_builder_add(&b, &a, lr->lineno);
        }
    if (st == RBF_OK && (st = io_builder_finish(&b, format, out)) == RBF_OK) {
        memcpy(out->cell, h->cell, sizeof out->cell);
        out->has_cell = 1;
    }
    io_builder_free(&b);
    return st;
}

/* "Direct" / "Cartesian" (only the first letter counts, as in VASP): 1 Cartesian. */
static int is_cartesian(const char *line)
{
    while (*line == ' ' || *line == '\t')
        line++;
    return strchr("CcKk", *line) != NULL && *line;
}

rbf_status io_read_poscar(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                          rbf_io_error *err)
{
    io_lines lr;
    vasp_header h;
    rbf_status st;
    const char *p;
    if (opt->frame > 0)
        return io_fail_frame(err, opt->frame, 1, "frame");
    io_lines_init(&lr, src);
    io_frame_mark(src, 0, 1);
    if ((st = need_line(&lr, err, "the comment line")) == RBF_OK &&
        (st = read_header(&lr, opt, &h, err)) == RBF_OK &&
        (st = need_line(&lr, err, "the Direct or Cartesian line")) == RBF_OK) {
        for (p = lr.line; *p == ' ' || *p == '\t'; p++)
            ;
        if (*p == 'S' || *p == 's') /* selective dynamics: the coordinate mode follows */
            st = need_line(&lr, err, "the Direct or Cartesian line");
        if (st == RBF_OK)
            st = opt->frame == UINT_MAX /* the trajectory index: one frame, marked */
                     ? io_fail_frame(err, opt->frame, 1, "frame")
                     : read_atoms(&lr, &h, is_cartesian(lr.line), opt, RBF_FORMAT_POSCAR, out,
                                  err);
    }
    io_lines_free(&lr);
    return st;
}

/* "Direct configuration=  12" (or Cartesian): the line that starts an XDATCAR frame. */
static int is_configuration(const char *line)
{
    const char *c = strstr(line, "configuration");
    while (*line == ' ' || *line == '\t')
        line++;
    return c && strchr("DdCcKk", *line) && *line;
}

rbf_status io_read_xdatcar(io_source *src, const rbf_read_options *opt,
                           rbf_particle_data *out, rbf_io_error *err)
{
    unsigned long long start = src->consumed, base = src->line_base;
    io_lines lr;
    vasp_header h;
    rbf_status st = RBF_OK;
    unsigned f;
    int have = 0;
    if (start) { /* a trajectory starts us at a frame: the file's header first */
        src->line_base = 0;
        if ((st = io_source_seek(src, 0, err)) != RBF_OK)
            return st;
        io_lines_init(&lr, src);
        if ((st = need_line(&lr, err, "the comment line")) == RBF_OK)
            st = read_header(&lr, opt, &h, err);
        io_lines_free(&lr);
        src->line_base = base;
        if (st != RBF_OK || (st = io_source_seek(src, start, err)) != RBF_OK)
            return st;
        have = 1;
    }
    io_lines_init(&lr, src);
    for (f = 0;; f++) {
        unsigned long long at, line;
        int r = io_lines_next(&lr, err, &st);
        unsigned long long i;
        if (r < 0)
            break;
        if (r == 0) {
            st = f == 0 && !have ? io_fail(err, RBF_IO_ERR_TRUNCATED, 0, "file is empty")
                                 : io_fail_frame(err, opt->frame, f, "frame");
            break;
        }
        at = lr.line_offset;
        line = lr.lineno;
        if (!is_configuration(lr.line)) { /* a header: the file's first, or a new cell */
            if ((st = read_header(&lr, opt, &h, err)) != RBF_OK ||
                (st = need_line(&lr, err, "a 'Direct configuration=' line")) != RBF_OK)
                break;
            if (!is_configuration(lr.line)) {
                st = io_fail(err, RBF_IO_ERR_PARSE, lr.lineno, "expected 'Direct "
                             "configuration= N' after the counts (an XDATCAR frame)");
                break;
            }
            have = 1;
        } else if (!have) {
            st = io_fail(err, RBF_IO_ERR_PARSE, lr.lineno, "a configuration before any "
                         "header (an XDATCAR starts with the POSCAR-like header)");
            break;
        }
        /* Frames with their own header start at it, so a seek there reads it. */
        io_frame_mark(src, at, line);
        if (f < opt->frame) {
            for (i = 0; i < h.natoms && st == RBF_OK; i++)
                st = need_line(&lr, err, "the last atom of a frame");
            if (st != RBF_OK)
                break;
            continue;
        }
        st = read_atoms(&lr, &h, is_cartesian(lr.line), opt, RBF_FORMAT_XDATCAR, out, err);
        break;
    }
    io_lines_free(&lr);
    return st;
}
