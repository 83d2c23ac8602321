/* PDBx/mmCIF: the _atom_site category of the first data block, its columns found
 * by name (Cartn_x/y/z, type_symbol, auth_atom_id or label_atom_id, ...), as a
 * loop_ or, for a single atom, as name-value pairs. The rest of the file is
 * tokenized only to be skipped: quoted strings ('..' and ".." end at a quote
 * followed by a blank or the line's end), ;-delimited text fields, # comments.
 * Unquoted ? (unknown) and . (inapplicable) are missing values. Models
 * (pdbx_PDB_model_num) are frames, as a multi-model PDB's MODELs; alternate
 * locations other than '.', 'A' or '1' are skipped, as in read_pdb.c. */
#include "cif_lexer.h"
#include "io_internal.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ----------------------------------------------------------------- columns */
/* What a reader needs of a row: the _atom_site items by name. */
enum {
    R_X, R_Y, R_Z, R_TYPE, R_AUTH_ATOM, R_LABEL_ATOM, R_AUTH_COMP, R_LABEL_COMP, R_AUTH_SEQ,
    R_LABEL_SEQ, R_AUTH_ASYM, R_LABEL_ASYM, R_ALT, R_MODEL,
    R_RADIUS, R_VALUE, R_ATTRIBUTE, /* the options' columns, by name */
    R_COUNT
};

static const char *const item_of[R_RADIUS] = {
    "Cartn_x", "Cartn_y", "Cartn_z", "type_symbol", "auth_atom_id", "label_atom_id",
    "auth_comp_id", "label_comp_id", "auth_seq_id", "label_seq_id", "auth_asym_id",
    "label_asym_id", "label_alt_id", "pdbx_PDB_model_num"};

#define CIF_SLOT 64 /* longer values are cut: only a number that long fails to parse */

typedef struct cif_row {
    char v[R_COUNT][CIF_SLOT];
    int missing[R_COUNT];   /* ? or . (or the item is absent) */
    int too_long[R_COUNT];
} cif_row;

/* The _atom_site item an option's column name means: PDB's names (occupancy,
 * bfactor, charge) or an item's own name, with or without "_atom_site.". */
static const char *item_of_option(const char *name)
{
    if (!name)
        return NULL;
    if (cif_starts_nocase(name, "_atom_site."))
        name += strlen("_atom_site.");
    if (io_streq_nocase(name, "bfactor") || io_streq_nocase(name, "tempfactor") ||
        io_streq_nocase(name, "b"))
        return "B_iso_or_equiv";
    if (io_streq_nocase(name, "charge"))
        return "pdbx_formal_charge";
    return name;
}

typedef struct cif_reader {
    cif_lexer x;
    io_builder *b;              /* NULL when only counting models */
    const rbf_read_options *opt;
    const char *option_item[3]; /* items of R_RADIUS, R_VALUE, R_ATTRIBUTE, or NULL */
    int col[R_COUNT];           /* column of each role in the loop, -1 absent */
    size_t ncols;
    char tags[256];             /* the loop's items, for messages */
    cif_row row;
    unsigned long long row_line;
    char model[CIF_SLOT];       /* the current model's number */
    unsigned models;            /* models seen */
    uint32_t records;           /* rows of the target model, skipped ones too */
    int done;                   /* the target model is complete */
} cif_reader;

static int role_of_item(const cif_reader *c, const char *item, int role)
{
    if (role < R_RADIUS)
        return io_streq_nocase(item, item_of[role]);
    return c->option_item[role - R_RADIUS] && io_streq_nocase(item, c->option_item[role - R_RADIUS]);
}

/* A column's item (after "_atom_site."): every role it serves gets column k. */
static void add_column(cif_reader *c, const char *item, size_t k)
{
    int r;
    size_t used = strlen(c->tags);
    for (r = 0; r < R_COUNT; r++)
        if (c->col[r] < 0 && role_of_item(c, item, r))
            c->col[r] = (int)k;
    if (used + strlen(item) + 2 < sizeof c->tags)
        snprintf(c->tags + used, sizeof c->tags - used, "%s%s", used ? " " : "", item);
}

static void store_value(cif_reader *c, const cif_token *t, size_t k)
{
    int r;
    for (r = 0; r < R_COUNT; r++)
        if (c->col[r] == (int)k) {
            size_t n = strlen(t->s);
            c->row.too_long[r] = n >= CIF_SLOT;
            c->row.missing[r] = t->missing;
            if (n >= CIF_SLOT)
                n = CIF_SLOT - 1;
            memcpy(c->row.v[r], t->s, n);
            c->row.v[r][n] = '\0';
        }
}

/* -------------------------------------------------------------------- rows */
/* A number, with a CIF standard uncertainty "(3)" after it dropped. */
static rbf_status row_number(cif_reader *c, int role, const char *what, double *out)
{
    char s[CIF_SLOT];
    size_t n;
    const char *item = role < R_RADIUS ? item_of[role] : c->option_item[role - R_RADIUS];
    if (c->row.missing[role])
        return io_fail(c->b->err, RBF_IO_ERR_PARSE, c->row_line,
                       "%s (_atom_site.%s) is '%s' (no value)", what, item, c->row.v[role]);
    strcpy(s, c->row.v[role]);
    n = strlen(s);
    if (n > 2 && s[n - 1] == ')' && strchr(s, '('))
        *strchr(s, '(') = '\0';
    if (c->row.too_long[role] || io_parse_double(s, out) || !isfinite(*out))
        return io_fail(c->b->err, RBF_IO_ERR_PARSE, c->row_line,
                       "%s (_atom_site.%s) is '%s%s', not a finite number", what, item,
                       c->row.v[role], c->row.too_long[role] ? "..." : "");
    return RBF_OK;
}

/* The auth_ item, else the label_ one ("" when neither has a value). */
static const char *preferred(const cif_reader *c, int auth, int label)
{
    if (c->col[auth] >= 0 && !c->row.missing[auth])
        return c->row.v[auth];
    if (c->col[label] >= 0 && !c->row.missing[label])
        return c->row.v[label];
    return "";
}

static rbf_status fill_label(cif_reader *c, rbf_atom_label *l, const char *name,
                             const char *res, uint32_t index)
{
    const char *chain = preferred(c, R_AUTH_ASYM, R_LABEL_ASYM);
    const char *seq = preferred(c, R_AUTH_SEQ, R_LABEL_SEQ);
    double v;
    memset(l, 0, sizeof *l);
    l->index = index;
    io_label_copy(l->name, sizeof l->name, name, strlen(name));
    io_label_copy(l->resname, sizeof l->resname, res, strlen(res));
    io_label_copy(l->chain, sizeof l->chain, chain, strlen(chain));
    /* no segments in mmCIF: the chain is the segment, as for a PDB without them */
    io_label_copy(l->segid, sizeof l->segid, chain, strlen(chain));
    if (seq[0] && (io_parse_double(seq, &v) || !(v >= -1e9 && v <= 1e9) || v != floor(v)))
        return io_fail(c->b->err, RBF_IO_ERR_PARSE, c->row_line,
                       "residue number (auth_seq_id, else label_seq_id) is '%s', not an "
                       "integer", seq);
    l->resid = seq[0] ? (int32_t)v : 0;
    return RBF_OK;
}

/* An unknown formal charge (?) is none, as a blank PDB charge column. */
static rbf_status option_number(cif_reader *c, int role, const char *what, double *out)
{
    if (c->row.missing[role] && io_streq_nocase(c->option_item[role - R_RADIUS],
                                                "pdbx_formal_charge")) {
        *out = 0.0;
        return RBF_OK;
    }
    return row_number(c, role, what, out);
}

static rbf_status atom_row(cif_reader *c)
{
    static const char *const axis[3] = {"x", "y", "z"};
    io_builder *b = c->b;
    const char *name = preferred(c, R_AUTH_ATOM, R_LABEL_ATOM);
    const char *res = preferred(c, R_AUTH_COMP, R_LABEL_COMP);
    const char *alt = c->col[R_ALT] >= 0 && !c->row.missing[R_ALT] ? c->row.v[R_ALT] : "";
    const char *sym = c->col[R_TYPE] >= 0 && !c->row.missing[R_TYPE] ? c->row.v[R_TYPE] : "";
    char name4[5], guess[3];
    rbf_atom_label label;
    io_atom a;
    rbf_status st;
    int k;
    uint32_t index = c->records++;
    if (alt[0] && strcmp(alt, "A") != 0 && strcmp(alt, "1") != 0)
        return RBF_OK; /* alternate location */
    memset(&a, 0, sizeof a);
    for (k = 0; k < 3; k++)
        if ((st = row_number(c, R_X + k, axis[k], &a.xyz[k])) != RBF_OK)
            return st;
    if (b->radius_mode == RBF_RADIUS_COLUMN &&
        (st = option_number(c, R_RADIUS, "radius column", &a.radius)) != RBF_OK)
        return st;
    if (b->per_value && (st = option_number(c, R_VALUE, "value column", &a.value)) != RBF_OK)
        return st;
    if (b->per_attribute &&
        (st = option_number(c, R_ATTRIBUTE, "attribute column", &a.attribute)) != RBF_OK)
        return st;
    /* the element from type_symbol, else guessed from the name as for a .gro atom */
    memset(name4, ' ', 4);
    name4[4] = '\0';
    memcpy(name4, name, strlen(name) < 4 ? strlen(name) : 4);
    a.z = sym[0] ? rbf_element_from_symbol(sym, strlen(sym)) : 0;
    if (a.z == 0) {
        if (!sym[0] && io_is_virtual_site(name4, res) && io_builder_virtual_site(b, &a))
            return RBF_OK;
        if (!sym[0])
            a.z = io_element_from_name(name4, res, guess);
        else
            io_label_copy(guess, sizeof guess, sym, strlen(sym));
    }
    if (a.z == 0 && !a.virtual_site && !b->opt->unknown_element_ok &&
        (b->key_kind == IO_KEY_ELEMENT || b->radius_mode == RBF_RADIUS_COVALENT ||
         b->radius_mode == RBF_RADIUS_VDW))
        return io_fail(b->err, RBF_IO_ERR_UNKNOWN_ELEMENT, c->row_line,
                       "unknown element '%s' (from _atom_site.type_symbol, else the atom "
                       "name)" IO_UNKNOWN_HINT, sym[0] ? sym : guess);
    a.type = (uint32_t)a.z;
    if (b->per_labels) {
        if ((st = fill_label(c, &label, name, res, index)) != RBF_OK)
            return st;
        a.label = &label;
    }
    return io_builder_add(b, &a, c->row_line);
}

/* A complete row: a new model number starts a frame; rows of the target model
 * are atoms. */
static rbf_status end_row(cif_reader *c)
{
    const char *m = c->col[R_MODEL] >= 0 ? c->row.v[R_MODEL] : "";
    if (c->models == 0 || strcmp(m, c->model) != 0) {
        if (c->models > 0 && c->b && c->models - 1 == c->opt->frame) {
            c->done = 1; /* the target model ended */
            return RBF_OK;
        }
        strcpy(c->model, m);
        c->models++;
        c->records = 0;
    }
    if (c->b && c->models - 1 == c->opt->frame)
        return atom_row(c);
    return RBF_OK;
}

/* The row's items are there: positions, and the options' columns. */
static rbf_status check_columns(cif_reader *c)
{
    static const char *const what[3] = {"radius", "value", "attribute"};
    int r;
    for (r = R_X; r <= R_Z; r++)
        if (c->col[r] < 0)
            return io_fail(c->x.err, RBF_IO_ERR_MISSING, c->x.lr.lineno,
                           "_atom_site has no %s (positions); its items: %s", item_of[r],
                           c->tags);
    for (r = R_RADIUS; r <= R_ATTRIBUTE && c->b; r++)
        if (c->option_item[r - R_RADIUS] && c->col[r] < 0) {
            if (r == R_ATTRIBUTE)
                return io_fail_attribute(c->x.err, 0, c->opt->attribute_column, c->tags);
            return io_fail(c->x.err, RBF_IO_ERR_MISSING, 0,
                           "%s column '%s': _atom_site has no item %s; its items: %s",
                           what[r - R_RADIUS], r == R_RADIUS ? io_radius_column(c->opt)
                                                             : c->opt->value_column,
                           c->option_item[r - R_RADIUS], c->tags);
        }
    return RBF_OK;
}

/* The values of the _atom_site loop, row by row, up to the token after them
 * (left in *t). */
static rbf_status atom_loop(cif_reader *c, cif_token *t)
{
    size_t k = 0;
    rbf_status st;
    if ((st = check_columns(c)) != RBF_OK)
        return st;
    for (; t->kind == CIF_VALUE && !c->done; cif_next_token(&c->x, t)) {
        if (k == 0)
            c->row_line = t->line;
        store_value(c, t, k);
        if (++k == c->ncols) {
            k = 0;
            if ((st = end_row(c)) != RBF_OK)
                return st;
        }
    }
    if (t->kind == CIF_ERROR)
        return c->x.st;
    if (k != 0 && !c->done)
        return io_fail(c->x.err, RBF_IO_ERR_TRUNCATED, c->row_line,
                       "the _atom_site loop ends inside a row (%zu of its %zu values)", k,
                       c->ncols);
    return RBF_OK;
}

static int atom_site_item(const char *tag, const char **item)
{
    if (!cif_starts_nocase(tag, "_atom_site."))
        return 0;
    *item = tag + strlen("_atom_site.");
    return 1;
}

/* A coreCIF (small-molecule) file names its atoms by fractional coordinates. */
static rbf_status refuse_core_cif(cif_reader *c, const cif_token *t)
{
    return io_fail(c->x.err, RBF_IO_ERR_FORMAT, t->line,
                   "%s: this is a small-molecule (coreCIF) file with fractional "
                   "coordinates; the mmcif reader reads PDBx/mmCIF's _atom_site.Cartn_x/y/z",
                   t->s);
}

/* Reads the first data block's _atom_site (as a loop or name-value pairs) and
 * stops after it. */
static rbf_status parse(cif_reader *c)
{
    cif_token t;
    int blocks = 0, pairs = 0; /* pairs: _atom_site name-value items seen */
    rbf_status st = RBF_OK;
    const char *item;
    cif_next_token(&c->x, &t);
    while (t.kind != CIF_END && t.kind != CIF_ERROR && !c->done) {
        if (t.kind == CIF_DATA) {
            if (blocks++ > 0 && pairs > 0)
                break; /* the first block with atoms is read */
            cif_next_token(&c->x, &t);
        } else if (t.kind == CIF_LOOP) {
            int ours = -1; /* unknown until the first item */
            cif_next_token(&c->x, &t);
            for (; t.kind == CIF_TAG; cif_next_token(&c->x, &t)) {
                if (cif_starts_nocase(t.s, "_atom_site_fract_"))
                    return refuse_core_cif(c, &t);
                if (ours < 0)
                    ours = atom_site_item(t.s, &item);
                if (ours) { /* every item of the loop is a column, ours or not */
                    if (atom_site_item(t.s, &item))
                        add_column(c, item, c->ncols);
                    c->ncols++;
                }
            }
            if (ours == 1 && pairs == 0)
                return atom_loop(c, &t);
            while (t.kind == CIF_VALUE) /* another category's values */
                cif_next_token(&c->x, &t);
        } else if (t.kind == CIF_TAG) {
            int ours;
            const unsigned long long tag_line = t.line;
            if (cif_starts_nocase(t.s, "_atom_site_fract_"))
                return refuse_core_cif(c, &t);
            ours = atom_site_item(t.s, &item);
            if (ours)
                add_column(c, item, c->ncols);
            if (cif_next_token(&c->x, &t) != CIF_VALUE)
                return t.kind == CIF_ERROR ? c->x.st
                       : io_fail(c->x.err, RBF_IO_ERR_PARSE, tag_line,
                                 "a data name without its value before '%s'",
                                 t.kind == CIF_END ? "the end of the file" : t.s);
            if (ours) {
                if (pairs == 0)
                    c->row_line = t.line;
                store_value(c, &t, c->ncols++);
                pairs++;
            }
            cif_next_token(&c->x, &t);
        } else if (t.kind == CIF_VALUE) {
            return io_fail(c->x.err, RBF_IO_ERR_PARSE, t.line,
                           "value '%s' without a data name (mmCIF is data_ blocks of "
                           "_category.item values and loop_s)", t.text ? ";...;" : t.s);
        } else {
            cif_next_token(&c->x, &t); /* save_ frames and the like: their items are skipped */
        }
    }
    if (t.kind == CIF_ERROR)
        return c->x.st;
    if (pairs > 0 && !c->done) { /* a single atom written as name-value pairs */
        if ((st = check_columns(c)) != RBF_OK)
            return st;
        return end_row(c);
    }
    return st;
}

static void reader_init(cif_reader *c, io_source *src, const rbf_read_options *opt,
                        io_builder *b, rbf_io_error *err)
{
    int r;
    memset(c, 0, sizeof *c);
    io_lines_init(&c->x.lr, src);
    c->x.err = err;
    c->opt = opt;
    c->b = b;
    for (r = 0; r < R_COUNT; r++)
        c->col[r] = -1;
    if (b) {
        c->option_item[0] = b->radius_mode == RBF_RADIUS_COLUMN
                                ? item_of_option(io_radius_column(opt)) : NULL;
        c->option_item[1] = b->per_value ? item_of_option(opt->value_column) : NULL;
        c->option_item[2] = b->per_attribute ? item_of_option(opt->attribute_column) : NULL;
    }
}

rbf_status io_read_mmcif(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                         rbf_io_error *err)
{
    cif_reader *c;
    io_builder b;
    rbf_status st;
    const rbf_radius_mode rm =
        opt->radius_mode == RBF_RADIUS_AUTO ? RBF_RADIUS_COVALENT : opt->radius_mode;
    if (rm == RBF_RADIUS_SMOOTHING)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "smoothing-length radii need HDF5");
    if (opt->value_mode == RBF_VALUE_MASS || opt->value_mode == RBF_VALUE_DENSITY)
        return io_fail(err, RBF_IO_ERR_MISSING, 0,
                       "mmCIF has no masses or densities: a value column names an "
                       "_atom_site item (occupancy, bfactor, ...)");
    if (opt->value_mode == RBF_VALUE_COLUMN && !opt->value_column) /* npy_values only */
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0,
                       "mmCIF values come from an _atom_site item: set value_column");
    if (!(c = (cif_reader *)malloc(sizeof *c)))
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
    io_builder_init(&b, opt, err, rm, opt->value_mode != RBF_VALUE_CONSTANT,
                    opt->field_mode == RBF_FIELD_ONE ? IO_KEY_NONE : IO_KEY_ELEMENT);
    io_builder_keep_labels(&b, 0);
    reader_init(c, src, opt, &b, err);
    st = parse(c);
    if (st == RBF_OK) {
        if (b.n == 0 && opt->frame > 0 && opt->frame >= (c->models ? c->models : 1))
            st = io_fail_frame(err, opt->frame, c->models ? c->models : 1, "model");
        else if (b.n == 0)
            st = io_fail(err, RBF_ERR_NO_PARTICLES, 0, "no _atom_site rows%s%s",
                         c->models > 1 ? " in the requested model" : "",
                         b.virtual_sites ? " but virtual sites (keep_virtual_sites, "
                         "--keep-virtual-sites in the tools, keeps them)" : "");
        else
            st = io_builder_finish(&b, RBF_FORMAT_MMCIF, out);
    }
    io_builder_free(&b);
    io_lines_free(&c->x.lr);
    free(c);
    return st;
}

rbf_status io_mmcif_frames(const char *path, size_t *frames, rbf_io_error *err)
{
    rbf_read_options o = rbf_read_options_default();
    cif_reader *c;
    io_source src;
    rbf_status st;
    *frames = 0;
    if ((st = io_source_open(&src, path, err)) != RBF_OK)
        return st;
    if (!(c = (cif_reader *)malloc(sizeof *c))) {
        io_source_close(&src);
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
    }
    o.frame = UINT_MAX;
    reader_init(c, &src, &o, NULL, err);
    if ((st = parse(c)) == RBF_OK)
        *frames = c->models ? c->models : 1;
    io_lines_free(&c->x.lr);
    free(c);
    io_source_close(&src);
    return st;
}
