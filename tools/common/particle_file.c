/* Loading particle files of every format, raw .rbfp too, through rbfvol_io. */
#include "particle_file.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "attribute_magnitude.h"
#include "cli_parse.h"
#include "particle_io.h"

/* Index of s in names[0..count), or -1. */
static int pick(const char *s, const char *const *names, int count)
{
    int i;
    for (i = 0; i < count; ++i)
        if (strcmp(s, names[i]) == 0)
            return i;
    return -1;
}

/* rbfvol_io's format names but raw, ", "-separated: the tools name their own
 * raw .rbfp apart, beside auto, in --help and in messages. */
static const char *formats_but_raw(void)
{
    static char list[256];
    if (!list[0]) {
        size_t len = 0;
        int k;
        /* every format the library names, but raw (said apart, before the list) */
        for (k = 1; strcmp(rbf_format_name((rbf_format)k), "unknown") && len < sizeof list; ++k)
            if (k != (int)RBF_FORMAT_RAW)
                len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", len ? ", " : "",
                                        rbf_format_name((rbf_format)k));
    }
    return list;
}

rbft_status rbft_format_check(const char *format, rbft_error *err)
{
    if (!format || rbf_format_from_name(format) < 0)
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "unknown format '%s' (expected auto, raw, %s)", format ? format : "",
                         formats_but_raw());
    return RBFT_OK;
}

rbft_status rbft_status_from_io(rbf_status st)
{
    switch ((int)st) {
    case RBF_ERR_NULL_ARGUMENT:
    case RBF_ERR_BAD_PARAMETER:
    case RBF_IO_ERR_MISSING: return RBFT_ERR_ARGUMENT;
    case RBF_ERR_OUT_OF_MEMORY: return RBFT_ERR_MEMORY;
    case RBF_IO_ERR_OPEN: return RBFT_ERR_IO;
    default: return RBFT_ERR_FORMAT;
    }
}

/* Hands d's arrays over to out (rbft_particles_free releases them with free()). */
rbft_status rbft_take_data(const char *path, rbf_particle_data *dp, rbft_particles *out,
                             rbft_error *err)
{
    rbf_particle_data d = *dp;
    uint32_t f;
    if (d.num_fields > RBFT_MAX_FIELDS) {
        rbft_status st = rbft_fail(err, RBFT_ERR_ARGUMENT,
                                   "%s: %u fields (the tools handle at most %d; try "
                                   "--field-mode one)", path, d.num_fields, RBFT_MAX_FIELDS);
        rbf_particle_data_free(&d);
        return st;
    }
    out->n = d.n;
    out->xyz = d.xyz;
    out->radii = d.radius;
    out->radius = d.const_radius;
    out->values = d.value;
    out->value = d.const_value;
    out->fields = d.field;
    out->num_fields = d.num_fields;
    out->attribute = d.attribute;
    out->has_cell = d.has_cell;
    memcpy(out->cell, d.cell, sizeof out->cell);
    memcpy(out->cell_origin, d.cell_origin, sizeof out->cell_origin);
    free(d.labels); /* asked for by no tool; NULL unless a caller set keep_labels */
    if (d.format == RBF_FORMAT_RAW && d.field_names) /* .rbfp names no field: "" stays */
        for (f = 0; f < d.num_fields; ++f)
            d.field_names[f][0] = '\0';
    /* the one line the dropped sites are worth (docs/formats.md) */
    if (d.virtual_sites)
        fprintf(stderr, "%s: dropped %zu virtual sites (massless M, MW, LP, EP of 4- and "
                "5-site water: no element); --keep-virtual-sites keeps them\n", path,
                d.virtual_sites);
    for (f = 0; f < d.num_fields; ++f) {
        if (d.field_names && d.field_names[f])
            snprintf(out->field_names[f], sizeof out->field_names[f], "%s", d.field_names[f]);
        free(d.field_names ? d.field_names[f] : NULL);
    }
    free(d.field_names);
    return RBFT_OK;
}

rbf_particle_data rbft_particles_view(const rbft_particles *p)
{
    rbf_particle_data d;
    memset(&d, 0, sizeof d);
    d.n = p->n;
    d.xyz = p->xyz;
    d.radius = p->radii;
    d.const_radius = p->radius;
    d.value = p->values;
    d.const_value = p->value;
    d.field = p->fields;
    d.num_fields = p->num_fields;
    d.attribute = p->attribute;
    return d;
}

rbf_status rbft_particles_apply(const rbft_particles *p, rbf_scene *scene)
{
    rbf_particle_data d;
    if (!p)
        return RBF_ERR_NULL_ARGUMENT;
    d = rbft_particles_view(p);
    if (!d.field) /* no ids: one field, whatever num_fields says */
        d.num_fields = 1;
    return rbf_particle_data_apply(&d, scene);
}

static rbft_status load_one(const char *path, rbf_format format, const rbf_read_options *opt,
                            rbft_particles *out, rbft_error *err)
{
    rbf_read_options o = opt ? *opt : rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error ioe;
    char buf[600];
    o.format = format;
    if (o.max_particles > RBFT_MAX_PARTICLES)
        o.max_particles = (size_t)RBFT_MAX_PARTICLES;
    memset(&ioe, 0, sizeof ioe);
    if (rbf_read_particles(path, &o, &d, &ioe) != RBF_OK)
        return rbft_fail(err, rbft_status_from_io(ioe.status), "%s",
                         rbf_io_error_format(&ioe, buf, sizeof buf));
    return rbft_take_data(path, &d, out, err);
}

/* The component reads of a magnitude agree on the particles: the same file,
 * the same options but the column. */
rbft_status rbft_same_particles(const char *path, const char *column, size_t n, size_t m,
                                  rbft_error *err)
{
    if (n == m)
        return RBFT_OK;
    return rbft_fail(err, RBFT_ERR_FORMAT, "%s: reading column '%s' gave %zu particles, the "
                     "first component %zu", path, column, m, n);
}

/* attribute_column '|A,B,C|' or '|v|': one read per component, the attribute
 * their magnitude (attribute_magnitude.h); '|v|' is vx, vy, vz, else v[0..2]. */
static rbft_status load_magnitude(const char *path, rbf_format format, const rbf_read_options *opt,
                                  rbft_particles *out, rbft_error *err)
{
    char comps[RBFT_MAGNITUDE_MAX][RBFT_MAGNITUDE_NAME];
    rbf_read_options o = *opt;
    rbft_status st = RBFT_ERR_ARGUMENT;
    double *acc = NULL;
    int count = 0, k, alt;
    for (alt = 0; rbft_magnitude_components(opt->attribute_column, alt, comps, &count); ++alt) {
        rbft_error e;
        o.attribute_column = comps[0];
        st = load_one(path, format, &o, out, alt == 0 ? err : &e);
        if (st == RBFT_OK || st != RBFT_ERR_ARGUMENT)
            break;
    }
    if (st != RBFT_OK)
        return st; /* the first spelling's error: it names the file's columns */
    acc = (double *)calloc(out->n ? out->n : 1, sizeof *acc);
    if (!acc) {
        rbft_particles_free(out);
        return rbft_fail(err, RBFT_ERR_MEMORY, "%s: cannot allocate a magnitude", path);
    }
    rbft_magnitude_accumulate(acc, out->attribute, out->n);
    for (k = 1; k < count && st == RBFT_OK; ++k) {
        rbft_particles c;
        o.attribute_column = comps[k];
        if ((st = load_one(path, format, &o, &c, err)) == RBFT_OK) {
            if ((st = rbft_same_particles(path, comps[k], out->n, c.n, err)) == RBFT_OK)
                rbft_magnitude_accumulate(acc, c.attribute, c.n);
            rbft_particles_free(&c);
        }
    }
    if (st == RBFT_OK)
        rbft_magnitude_finish(out->attribute, acc, out->n);
    else
        rbft_particles_free(out);
    free(acc);
    return st;
}

static rbft_status load_io(const char *path, rbf_format format, const rbf_read_options *opt,
                           rbft_particles *out, rbft_error *err)
{
    if (opt && rbft_magnitude_parse(opt->attribute_column, NULL, NULL))
        return load_magnitude(path, format, opt, out, err);
    return load_one(path, format, opt, out, err);
}

rbft_status rbft_load_particles(const char *path, const char *format,
                                const rbf_read_options *opt, rbft_particles *out,
                                rbft_error *err)
{
    int k;
    rbft_status st;
    if (!path || !out)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "load particles: NULL argument");
    memset(out, 0, sizeof *out);
    if ((st = rbft_format_check(format ? format : "auto", err)) != RBFT_OK)
        return st;
    k = rbf_format_from_name(format ? format : "auto");
    return load_io(path, (rbf_format)k, opt, out, err);
}

static rbft_status bad_radius(float r, size_t i, int per_particle, const char *source,
                              rbft_error *err)
{
    char which[48];
    if (per_particle)
        snprintf(which, sizeof which, "particle %zu has radius", i);
    else
        snprintf(which, sizeof which, "the radius is");
    if (!(r > 0.0f) || r != r)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "%s: %s %g: radii must be > 0", source, which,
                         (double)r);
    if (r < RBFT_MIN_RADIUS)
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "%s: %s %g, too small: radii must be at least %g (rescale the "
                         "coordinates, or use --radius-scale)",
                         source, which, (double)r, (double)RBFT_MIN_RADIUS);
    return rbft_fail(err, RBFT_ERR_ARGUMENT,
                     "%s: %s %g, too large: radii must be at most %g (rescale the "
                     "coordinates, or use --radius-scale)",
                     source, which, (double)r, (double)RBFT_MAX_RADIUS);
}

static int radius_ok(float r) { return r >= RBFT_MIN_RADIUS && r <= RBFT_MAX_RADIUS; }

/* The library's range of positions (rbfvol.h), checked here so that a file's
 * coordinate is named before a camera or colour range is fitted to it. */
static rbft_status check_positions(const rbft_particles *p, const char *source, rbft_error *err)
{
    size_t i, lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    int a;
    for (i = 0; i < p->n; ++i)
        for (a = 0; a < 3; ++a) {
            const float x = p->xyz[3 * i + (size_t)a];
            if (!(fabsf(x) <= (float)RBF_COORD_MAX))
                return rbft_fail(err, RBFT_ERR_ARGUMENT,
                                 "%s: particle %zu has %c = %g: coordinates must be finite and "
                                 "within the representable range |coordinate| <= %g",
                                 source, i, "xyz"[a], (double)x, RBF_COORD_MAX);
            if (x < p->xyz[3 * lo[a] + (size_t)a])
                lo[a] = i;
            if (x > p->xyz[3 * hi[a] + (size_t)a])
                hi[a] = i;
        }
    for (a = 0; p->n && a < 3; ++a) {
        const double x0 = p->xyz[3 * lo[a] + (size_t)a], x1 = p->xyz[3 * hi[a] + (size_t)a];
        if (x1 - x0 > RBF_EXTENT_MAX)
            return rbft_fail(err, RBFT_ERR_ARGUMENT,
                             "%s: particles %zu (%c = %g) and %zu (%c = %g) are %g apart: the "
                             "particles' extent must stay within the representable range <= %g",
                             source, lo[a], "xyz"[a], x0, hi[a], "xyz"[a], x1, x1 - x0,
                             RBF_EXTENT_MAX);
    }
    return RBFT_OK;
}

rbft_status rbft_particles_check_kappa(const rbft_particles *p, float kappa, const char *source,
                                       rbft_error *err)
{
    double sum = 0.0;
    size_t i;
    if (p->values)
        for (i = 0; i < p->n; ++i)
            sum += fabs((double)p->values[i]);
    else
        sum = (double)p->n * fabs((double)p->value);
    if ((double)kappa * sum > RBF_FIELD_MAX)
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "%s: kappa = %g times the sum of |values| (%g) is %g: the field could "
                         "overflow float (representable range: kappa * sum |k_i| <= %g); scale "
                         "--kappa or the values down",
                         source, (double)kappa, sum, (double)kappa * sum, RBF_FIELD_MAX);
    return RBFT_OK;
}

rbft_status rbft_particles_check(const rbft_particles *p, const char *source, rbft_error *err)
{
    size_t i;
    rbft_status st;
    if (!p || !source)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "particle check: NULL argument");
    if ((st = check_positions(p, source, err)) != RBFT_OK)
        return st;
    if (p->radii) {
        for (i = 0; i < p->n; ++i)
            if (!radius_ok(p->radii[i]))
                return bad_radius(p->radii[i], i, 1, source, err);
    } else if (!radius_ok(p->radius)) {
        return bad_radius(p->radius, 0, 0, source, err);
    }
    if (p->values) {
        for (i = 0; i < p->n; ++i)
            if (!isfinite(p->values[i]))
                return rbft_fail(err, RBFT_ERR_ARGUMENT,
                                 "%s: particle %zu has value %g: values must be finite", source,
                                 i, (double)p->values[i]);
    } else if (!isfinite(p->value)) {
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "%s: the constant value is %g: values must be finite", source,
                         (double)p->value);
    }
    return RBFT_OK;
}

/* ------------------------------------------------------------ command line */
typedef enum read_opt {
    R_RADIUS_MODE, R_RADIUS, R_RADIUS_SCALE, R_RADIUS_COLUMN, R_VALUE_MODE, R_VALUE_COLUMN,
    R_FIELD_MODE, R_FRAME, R_PART_TYPE, R_UNKNOWN_ELEMENT_OK, R_NPY_VALUES, R_NPY_RADII,
    R_NPY_FIELDS, R_SELECT, R_KEEP_VIRTUAL_SITES, R_TOPOLOGY, R_WRAP, R_REPLICATE, R_COUNT
} read_opt;

static const char *const read_opt_names[R_COUNT] = {
    "radius-mode", "radius", "radius-scale", "radius-column", "value-mode", "value-column",
    "field-mode", "frame", "part-type", "unknown-element-ok", "npy-values", "npy-radii",
    "npy-fields", "select", "keep-virtual-sites", "topology", "wrap", "replicate"};

int rbft_read_option_arity(const char *name)
{
    int k = name ? pick(name, read_opt_names, R_COUNT) : -1;
    return k < 0 ? -1 : k != R_UNKNOWN_ELEMENT_OK && k != R_KEEP_VIRTUAL_SITES && k != R_WRAP;
}

/* "NA,NB,NC", each 1 .. 1000, into counts; 0 if malformed. */
static int parse_replicate(const char *s, unsigned counts[3])
{
    int k, used = 0;
    if (sscanf(s, "%u,%u,%u%n", &counts[0], &counts[1], &counts[2], &used) != 3 ||
        s[used] != '\0' || strspn(s, "0123456789,") != strlen(s))
        return 0;
    for (k = 0; k < 3; k++)
        if (counts[k] < 1 || counts[k] > 1000)
            return 0;
    return 1;
}

static int parse_positive(const char *s, float *out)
{
    return rbft_parse_float(s, out) && *out > 0.0f;
}

static int parse_uint(const char *s, unsigned long hi, unsigned long *out)
{
    char *end;
    if (!*s || strspn(s, "0123456789") != strlen(s))
        return 0;
    errno = 0;
    *out = strtoul(s, &end, 10);
    return errno == 0 && *out <= hi;
}

static const char *const radius_modes[] = {"auto",   "covalent", "vdw",
                                           "constant", "column", "smoothing"};
static const char *const value_modes[] = {"constant", "column", "mass", "density",
                                          "mass-density"};
static const char *const field_modes[] = {"one", "element", "type"};

const char *rbft_radius_mode_name(rbf_radius_mode m)
{
    return (unsigned)m < 6 ? radius_modes[m] : "unknown";
}
const char *rbft_value_mode_name(rbf_value_mode m)
{
    return (unsigned)m < 5 ? value_modes[m] : "unknown";
}
const char *rbft_field_mode_name(rbf_field_mode m)
{
    return (unsigned)m < 3 ? field_modes[m] : "unknown";
}
int rbft_radius_mode_from_name(const char *s, rbf_radius_mode *out)
{
    int k = s ? pick(s, radius_modes, 6) : -1;
    if (k >= 0)
        *out = (rbf_radius_mode)k;
    return k >= 0;
}
int rbft_value_mode_from_name(const char *s, rbf_value_mode *out)
{
    int k = s ? pick(s, value_modes, 5) : -1;
    if (k >= 0)
        *out = (rbf_value_mode)k;
    return k >= 0;
}
int rbft_field_mode_from_name(const char *s, rbf_field_mode *out)
{
    int k = s ? pick(s, field_modes, 3) : -1;
    if (k >= 0)
        *out = (rbf_field_mode)k;
    return k >= 0;
}

rbft_status rbft_read_option_apply(rbf_read_options *opt, const char *name, const char *arg,
                                   rbft_error *err)
{
    int k = name ? pick(name, read_opt_names, R_COUNT) : -1, m = 0;
    unsigned long u = 0;
    if (!opt || k < 0)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "unknown read option '--%s'", name ? name : "");
    if (rbft_read_option_arity(name) == 1 && !arg)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "--%s needs a value", name);
    if (rbft_read_option_arity(name) == 1 && !arg[0])
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "--%s needs a non-empty value", name);
    switch ((read_opt)k) {
    case R_RADIUS_MODE:
        if ((m = pick(arg, radius_modes, 6)) >= 0)
            opt->radius_mode = (rbf_radius_mode)m;
        break;
    case R_RADIUS: m = parse_positive(arg, &opt->radius) - 1; break;
    case R_RADIUS_SCALE: m = parse_positive(arg, &opt->radius_scale) - 1; break;
    case R_RADIUS_COLUMN: /* implies --radius-mode column */
        opt->radius_column = arg;
        opt->radius_mode = RBF_RADIUS_COLUMN;
        break;
    case R_VALUE_MODE:
        if ((m = pick(arg, value_modes, 5)) >= 0)
            opt->value_mode = (rbf_value_mode)m;
        break;
    case R_VALUE_COLUMN: /* implies --value-mode column */
        opt->value_column = arg;
        opt->value_mode = RBF_VALUE_COLUMN;
        break;
    case R_FIELD_MODE:
        if ((m = pick(arg, field_modes, 3)) >= 0)
            opt->field_mode = (rbf_field_mode)m;
        break;
    case R_FRAME:
        m = parse_uint(arg, 0xFFFFFFFFul, &u) - 1;
        opt->frame = (unsigned)u;
        break;
    case R_PART_TYPE:
        m = parse_uint(arg, 99, &u) - 1;
        opt->hdf5_part_type = (int)u;
        break;
    case R_UNKNOWN_ELEMENT_OK: opt->unknown_element_ok = 1; break;
    case R_NPY_VALUES: /* the values beside .npy positions: implies --value-mode column */
        opt->npy_values = arg;
        opt->value_mode = RBF_VALUE_COLUMN;
        break;
    case R_NPY_RADII:
        opt->npy_radii = arg;
        opt->radius_mode = RBF_RADIUS_COLUMN;
        break;
    case R_NPY_FIELDS: /* field ids: implies --field-mode type (the ids are the types) */
        opt->npy_fields = arg;
        opt->field_mode = RBF_FIELD_TYPE;
        break;
    case R_SELECT: opt->select = arg; break; /* checked when the file is read */
    case R_KEEP_VIRTUAL_SITES: opt->keep_virtual_sites = 1; break;
    case R_TOPOLOGY: opt->topology = arg; break; /* read with the file */
    case R_WRAP: opt->wrap = 1; break;
    case R_REPLICATE:
        if (!parse_replicate(arg, opt->replicate))
            return rbft_fail(err, RBFT_ERR_ARGUMENT, "bad value '%s' for --replicate: "
                             "expected NA,NB,NC, three whole numbers from 1 to 1000 (e.g. 2,2,1)",
                             arg);
        break;
    default: break;
    }
    if (m < 0)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "bad value '%s' for --%s", arg, name);
    return RBFT_OK;
}

static const char read_options_help_rest[] =
           "  --radius-mode M     auto | covalent | vdw | constant | column | smoothing\n"
           "  --radius R          constant radius, and that of unknown elements (1)\n"
           "  --radius-scale S    multiplies every radius (1)\n"
           "  --radius-column C   column or dataset of radii (implies --radius-mode column)\n"
           "  --value-mode M      constant | column | mass | density | mass-density\n"
           "                      (HDF5 default: density when the file has it;\n"
           "                      mass-density: Phi ~ the mass density, docs/formats.md)\n"
           "  --value-column C    column or dataset of values (implies --value-mode column)\n"
           "  --field-mode M      one | element | type (one field per element or type)\n"
           "  --frame N           0-based PDB model, LAMMPS timestep or XYZ frame\n"
           "  --part-type N       HDF5 PartTypeN (0 = gas)\n"
           "  --unknown-element-ok  unknown elements become X with --radius\n"
           "  --npy-values F.npy  N values beside .npy positions (implies --value-mode column)\n"
           "  --npy-radii F.npy   N radii beside .npy positions (implies --radius-mode column)\n"
           "  --npy-fields F.npy  N field ids (integers from 0) beside .npy positions\n"
           "                      (implies --field-mode type)\n"
           "  --select \"S\"        keep only the atoms S selects, e.g. \"protein and not\n"
           "                      name H*\" (docs/selections.md)\n"
           "  --keep-virtual-sites  keep the massless sites of TIP4P/TIP5P water (M, MW,\n"
           "                      LP, EP) as element X with --radius (default: dropped)\n"
           "  --topology T.psf    a PSF or PRMTOP naming the atoms of --file (a DCD, XTC,\n"
           "                      TRR ... of the same atoms): elements, residues, segments\n"
           "  --wrap              wrap the atoms into the file's periodic cell\n"
           "  --replicate NA,NB,NC  NA x NB x NC images of the cell (after --select, --wrap)\n";

const char *rbft_read_options_help(void)
{
    /* The format names come from rbfvol_io, so a new reader needs no edit here. */
    static char help[4096];
    if (!help[0])
        snprintf(help, sizeof help, "  --format F          auto (default: .rbfp is raw, else by "
                 "extension), raw, or one of\n                      %s\n"
                 "                      (docs/formats.md)\n%s", formats_but_raw(),
                 read_options_help_rest);
    return help;
}

