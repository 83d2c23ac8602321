/* HDF5 snapshots in the GADGET-2/4, SWIFT and AREPO layout: /PartTypeN/Coordinates
 * (N x 3), SmoothingLength, Masses (or /Header MassTable[N]), Density; float or
 * double (HDF5 converts to float while reading, in its own small buffer). One file
 * (read_hdf5_pieces.c joins the pieces of a multi-file snapshot). HDF5's own error printing is switched off
 * while reading: every failure becomes one message naming the dataset.
 * A dataset's shape is believed only as far as the bytes stored for it can hold:
 * a 3 KB file declaring a never-written (2^24, 3) chunked dataset would otherwise
 * cost 200 MB of fill values per column (options.trust_counts overrides). */
#include "io_internal.h"

#include <hdf5.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A uniform sphere of radius R has per-axis variance R^2/5: the Gaussian width
 * that matches a Voronoi cell of volume m/rho (AREPO stores no smoothing length). */
#define IO_CELL_FACTOR 0.4472136f

/* Deflate expands at most 1032:1 (zlib's technical notes); other filters are
 * taken to be no better. */
#define IO_MAX_FILTER_RATIO 1032.0

typedef struct h5_ctx {
    hid_t file, group;
    char group_name[16];
    rbf_io_error *err;
    const rbf_read_options *opt;
    int corrupt;            /* an HDF5 call failed where the file should answer */
    io_range *range;        /* the rows to read (whole: all of them) */
    hsize_t first, rows;    /* rows [first, first + rows) of every N-row dataset */
} h5_ctx;

/* 1 if the link exists, 0 if not; a failing lookup marks the file corrupt, so
 * that a damaged file is reported as such, not as a missing dataset. */
static int exists(h5_ctx *c, hid_t loc, const char *name)
{
    htri_t r = H5Lexists(loc, name, H5P_DEFAULT);
    if (r < 0)
        c->corrupt = 1;
    return r > 0;
}

static rbf_status corrupt(h5_ctx *c, const char *what)
{
    return io_fail(c->err, RBF_IO_ERR_FORMAT, 0, "HDF5 cannot read %s (corrupt file?)", what);
}

/* Refuses a shape the stored bytes cannot hold: a never-written dataset (no
 * storage), or more data than the filters could expand the stored bytes into. */
static rbf_status check_storage(h5_ctx *c, const char *name, hid_t ds, hsize_t rows, int cols)
{
    hid_t type = H5Dget_type(ds), dcpl = H5Dget_create_plist(ds);
    double need = (double)rows * cols * (double)(type >= 0 ? H5Tget_size(type) : 4);
    double stored = (double)H5Dget_storage_size(ds);
    H5D_layout_t layout = dcpl >= 0 ? H5Pget_layout(dcpl) : H5D_LAYOUT_ERROR;
    int filters = dcpl >= 0 ? H5Pget_nfilters(dcpl) : 0;
    if (type >= 0)
        H5Tclose(type);
    if (dcpl >= 0)
        H5Pclose(dcpl);
    if (c->opt->trust_counts || rows == 0 || layout == H5D_COMPACT)
        return RBF_OK;
    if (stored <= 0)
        return io_fail(c->err, RBF_IO_ERR_TRUNCATED, 0, "%s/%s declares %llu rows but no data "
                       "was ever written to it (set trust_counts to read its fill values)",
                       c->group_name, name, (unsigned long long)rows);
    if (need > stored * (filters > 0 ? IO_MAX_FILTER_RATIO : 1.0))
        return io_fail(c->err, RBF_IO_ERR_TRUNCATED, 0, "%s/%s declares %llu rows (%.0f bytes) "
                       "but stores only %.0f bytes%s (set trust_counts to read it anyway)",
                       c->group_name, name, (unsigned long long)rows, need, stored,
                       filters > 0 ? ", more than compression can expand" : "");
    return RBF_OK;
}

/* Opens a numeric dataset of shape (n) or (n, cols) and checks it. */
static rbf_status open_dataset(h5_ctx *c, const char *name, int cols, hsize_t *n, hid_t *out)
{
    hid_t ds, space, type;
    hsize_t dims[3] = {0, 0, 0};
    int rank, ok;
    rbf_status st;
    H5T_class_t cls;
    if (!exists(c, c->group, name))
        return c->corrupt ? corrupt(c, name)
                          : io_fail(c->err, RBF_IO_ERR_MISSING, 0, "no dataset %s/%s",
                                    c->group_name, name);
    ds = H5Dopen2(c->group, name, H5P_DEFAULT);
    if (ds < 0)
        return io_fail(c->err, RBF_IO_ERR_FORMAT, 0, "%s/%s is not a dataset (or the file is "
                       "corrupt)", c->group_name, name);
    space = H5Dget_space(ds);
    rank = space >= 0 ? H5Sget_simple_extent_ndims(space) : -1;
    if (rank >= 1 && rank <= 2 && H5Sget_simple_extent_dims(space, dims, NULL) < 0)
        rank = -1;
    if (space >= 0)
        H5Sclose(space);
    type = H5Dget_type(ds);
    cls = type >= 0 ? H5Tget_class(type) : H5T_NO_CLASS;
    if (type >= 0)
        H5Tclose(type);
    ok = (cls == H5T_FLOAT || cls == H5T_INTEGER) &&
         (cols == 1 ? (rank == 1 || (rank == 2 && dims[1] == 1)) : (rank == 2 && dims[1] == (hsize_t)cols));
    if (!ok || (*n && dims[0] != *n)) {
        H5Dclose(ds);
        if (ok)
            return io_fail(c->err, RBF_ERR_SIZE_MISMATCH, 0, "%s/%s has %llu rows, Coordinates %llu",
                           c->group_name, name, (unsigned long long)dims[0], (unsigned long long)*n);
        return io_fail(c->err, RBF_IO_ERR_FORMAT, 0, "%s/%s must be numeric with shape (N%s)",
                       c->group_name, name, cols == 3 ? ", 3" : "");
    }
    if ((st = check_storage(c, name, ds, dims[0], cols)) != RBF_OK) {
        H5Dclose(ds);
        return st;
    }
    *n = dims[0];
    *out = ds;
    return RBF_OK;
}

/* Rows [c->first, c->first + c->rows) x columns [col, col + cols) of a dataset
 * of one or two dimensions into dst as memtype, by a hyperslab. */
static herr_t read_rows(h5_ctx *c, hid_t ds, hid_t memtype, hsize_t col, hsize_t cols, void *dst)
{
    hsize_t start[2] = {c->first, col}, count[2] = {c->rows, cols}, elems = c->rows * cols;
    hid_t fspace = H5Dget_space(ds), mspace = H5Screate_simple(1, &elems, NULL);
    int rank = fspace >= 0 ? H5Sget_simple_extent_ndims(fspace) : -1;
    herr_t r = (rank == 1 || rank == 2) && mspace >= 0 && c->rows > 0 &&
                       H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, NULL, count, NULL) >= 0
                   ? H5Dread(ds, memtype, mspace, fspace, H5P_DEFAULT, dst)
                   : -1;
    if (mspace >= 0)
        H5Sclose(mspace);
    if (fspace >= 0)
        H5Sclose(fspace);
    return r;
}

/* Reads a dataset converted by HDF5 to memtype (float or double) into dst: all
 * of it, or the range's rows. */
static rbf_status read_as(h5_ctx *c, const char *name, int cols, hsize_t n, hid_t memtype,
                          void *dst)
{
    hid_t ds = -1;
    herr_t r;
    rbf_status st = open_dataset(c, name, cols, &n, &ds);
    if (st != RBF_OK)
        return st;
    r = !n ? 0
        : c->range->whole ? H5Dread(ds, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, dst)
                          : read_rows(c, ds, memtype, 0, (hsize_t)cols, dst);
    H5Dclose(ds);
    if (r < 0)
        return io_fail(c->err, RBF_IO_ERR_TRUNCATED, 0, "cannot read %s/%s (truncated or "
                       "corrupt file?)", c->group_name, name);
    return RBF_OK;
}

static rbf_status read_floats(h5_ctx *c, const char *name, int cols, hsize_t n, float *dst)
{
    return read_as(c, name, cols, n, H5T_NATIVE_FLOAT, dst);
}

/* Masses from the dataset, else the Header's MassTable entry for this type. */
static rbf_status read_masses(h5_ctx *c, int type, hsize_t n, float *dst)
{
    double table[64];
    hid_t attr, space, atype;
    hssize_t len;
    hsize_t i;
    H5T_class_t cls;
    if (exists(c, c->group, "Masses"))
        return read_floats(c, "Masses", 1, n, dst);
    if (!exists(c, c->file, "Header"))
        return io_fail(c->err, RBF_IO_ERR_MISSING, 0, "no %s/Masses and no /Header", c->group_name);
    attr = H5Aopen_by_name(c->file, "Header", "MassTable", H5P_DEFAULT, H5P_DEFAULT);
    if (attr < 0)
        return io_fail(c->err, RBF_IO_ERR_MISSING, 0, "no %s/Masses and no Header/MassTable",
                       c->group_name);
    atype = H5Aget_type(attr);
    cls = atype >= 0 ? H5Tget_class(atype) : H5T_NO_CLASS;
    if (atype >= 0)
        H5Tclose(atype);
    if (cls != H5T_FLOAT && cls != H5T_INTEGER) {
        H5Aclose(attr);
        return io_fail(c->err, RBF_IO_ERR_FORMAT, 0, "Header/MassTable is not numeric (a "
                       "string or compound attribute): cannot take masses from it");
    }
    space = H5Aget_space(attr);
    len = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
    if (space >= 0)
        H5Sclose(space);
    if (len <= type || len > 64) {
        H5Aclose(attr);
        return io_fail(c->err, RBF_IO_ERR_MISSING, 0,
                       "no %s/Masses and Header/MassTable has %lld entries, none for type %d",
                       c->group_name, (long long)len, type);
    }
    if (H5Aread(attr, H5T_NATIVE_DOUBLE, table) < 0) {
        H5Aclose(attr);
        return corrupt(c, "Header/MassTable");
    }
    H5Aclose(attr);
    if (table[type] == 0.0) /* the usual meaning: masses are per particle, in Masses */
        return io_fail(c->err, RBF_IO_ERR_MISSING, 0, "no %s/Masses and MassTable[%d] is 0",
                       c->group_name, type);
    if (!(table[type] > 0.0 && table[type] <= 3.4e38)) /* NaN, negative, infinite */
        return io_fail(c->err, RBF_IO_ERR_FORMAT, 0,
                       "no %s/Masses and MassTable[%d] is %g: a mass must be finite and > 0",
                       c->group_name, type, table[type]);
    for (i = 0; i < c->rows; i++)
        dst[i] = (float)table[type];
    return RBF_OK;
}

static rbf_status read_values(h5_ctx *c, const rbf_read_options *opt, hsize_t n, float *dst)
{
    switch (opt->value_mode) {
    case RBF_VALUE_MASS:
    case RBF_VALUE_MASS_DENSITY: return read_masses(c, opt->hdf5_part_type, n, dst);
    case RBF_VALUE_DENSITY: return read_floats(c, "Density", 1, n, dst);
    default: return read_floats(c, opt->value_column, 1, n, dst);
    }
}

/* Names of the group's members, for the message of a missing attribute. */
static herr_t collect_name(hid_t group, const char *name, const H5L_info_t *info, void *data)
{
    char *have = (char *)data;
    size_t len = strlen(have);
    (void)group;
    (void)info;
    if (len + 1 < 160)
        snprintf(have + len, 160 - len, "%s%.40s", len ? " " : "", name);
    return 0;
}

/* The attribute: an N-row dataset, or component k of an (N, m) one ("Velocities[2]"). */
static rbf_status read_attribute(h5_ctx *c, const char *spec, hsize_t n, float *dst)
{
    char name[128], have[160] = "";
    size_t blen;
    unsigned k;
    hid_t ds, fspace;
    hsize_t dims[2] = {0, 0};
    herr_t r;
    if (!io_column_component(spec, &blen, &k) || blen >= sizeof name)
        return io_fail(c->err, RBF_ERR_BAD_PARAMETER, 0, "attribute_column '%.64s': expected "
                       "a dataset name, or NAME[k] for column k", spec);
    memcpy(name, spec, blen);
    name[blen] = '\0';
    if (!exists(c, c->group, name)) {
        if (c->corrupt)
            return corrupt(c, name);
        if (H5Literate(c->group, H5_INDEX_NAME, H5_ITER_INC, NULL, collect_name, have) < 0)
            return corrupt(c, "the list of datasets");
        return io_fail_attribute(c->err, 0, spec, have);
    }
    if (!strchr(spec, '['))
        return read_floats(c, name, 1, n, dst);
    if ((ds = H5Dopen2(c->group, name, H5P_DEFAULT)) < 0)
        return io_fail(c->err, RBF_IO_ERR_FORMAT, 0, "%s/%s is not a dataset", c->group_name,
                       name);
    fspace = H5Dget_space(ds);
    if (fspace < 0 || H5Sget_simple_extent_ndims(fspace) != 2 ||
        H5Sget_simple_extent_dims(fspace, dims, NULL) < 0 || dims[0] != n || dims[1] <= k) {
        if (fspace >= 0)
            H5Sclose(fspace);
        H5Dclose(ds);
        return io_fail(c->err, RBF_IO_ERR_MISSING, 0, "attribute '%.64s': %s/%s must have "
                       "shape (%llu, > %u)", spec, c->group_name, name, (unsigned long long)n, k);
    }
    H5Sclose(fspace);
    {
        hid_t type = H5Dget_type(ds);
        H5T_class_t cls = type >= 0 ? H5Tget_class(type) : H5T_NO_CLASS;
        rbf_status st;
        if (type >= 0)
            H5Tclose(type);
        if (cls != H5T_FLOAT && cls != H5T_INTEGER) {
            H5Dclose(ds);
            return io_fail(c->err, RBF_IO_ERR_FORMAT, 0, "%s/%s is not numeric", c->group_name,
                           name);
        }
        if ((st = check_storage(c, name, ds, dims[0], (int)dims[1])) != RBF_OK) {
            H5Dclose(ds);
            return st;
        }
    }
    r = read_rows(c, ds, H5T_NATIVE_FLOAT, k, 1, dst);
    H5Dclose(ds);
    if (r < 0)
        return io_fail(c->err, RBF_IO_ERR_TRUNCATED, 0, "cannot read %s/%s (truncated or "
                       "corrupt file?)", c->group_name, name);
    return RBF_OK;
}

/* k = m / ((2 pi)^(3/2) r^3): the unit-integral Gaussian of width r times m, so
 * that the sum of the kernels approximates the mass density (in double: r^3
 * of small radii underflows float). */
static float mass_density(float m, float r)
{
    const double two_pi_3_2 = 15.749609945722419; /* (2 pi)^(3/2) */
    return (float)((double)m / (two_pi_3_2 * (double)r * (double)r * (double)r));
}

/* SWIFT writes /HydroScheme; GADGET and AREPO do not. */
static float smoothing_factor(h5_ctx *c, const rbf_read_options *opt)
{
    if (opt->smoothing_factor > 0)
        return opt->smoothing_factor;
    return exists(c, c->file, "HydroScheme") ? RBF_SMOOTHING_FACTOR_SWIFT
                                          : RBF_SMOOTHING_FACTOR_GADGET;
}

/* Radius from cell volume m / rho (AREPO). */
static rbf_status cell_radii(h5_ctx *c, const rbf_read_options *opt, hsize_t n, float *dst)
{
    float *rho = (float *)malloc((size_t)c->rows * sizeof(float) + 1);
    rbf_status st;
    hsize_t i;
    if (!rho)
        return io_fail(c->err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
    if ((st = read_masses(c, opt->hdf5_part_type, n, dst)) == RBF_OK &&
        (st = read_floats(c, "Density", 1, n, rho)) == RBF_OK)
        for (i = 0; i < c->rows; i++)
            dst[i] = IO_CELL_FACTOR * cbrtf(3.0f * dst[i] / (4.0f * 3.14159265f * rho[i]));
    free(rho);
    return st;
}

static rbf_status read_group(h5_ctx *c, const rbf_read_options *opt, rbf_particle_data *out)
{
    const char *coords = opt->hdf5_coordinates ? opt->hdf5_coordinates : "Coordinates";
    rbf_radius_mode rm = opt->radius_mode;
    io_builder b;
    hsize_t n = 0, i;
    hid_t ds = -1;
    rbf_status st;
    int cells = 0;
    float factor = 1.0f;
    /* every snapshot group has its Coordinates: missing, the file is at fault
     * (a named --hdf5-coordinates missing is the option's, RBF_IO_ERR_MISSING) */
    if (!opt->hdf5_coordinates && !c->corrupt && !exists(c, c->group, coords))
        return c->corrupt ? corrupt(c, coords)
                          : io_fail(c->err, RBF_IO_ERR_FORMAT, 0,
                                    "no dataset %s/%s: not a snapshot's particle group (or a "
                                    "corrupt file)",
                                    c->group_name, coords);
    if ((st = open_dataset(c, coords, 3, &n, &ds)) != RBF_OK)
        return st;
    H5Dclose(ds);
    if (n == 0)
        return io_fail(c->err, RBF_ERR_NO_PARTICLES, 0, "/%s/%s has 0 rows: no particles of "
                       "part type %d in this file", c->group_name, coords, opt->hdf5_part_type);
    if ((st = io_range_apply(c->range, n, opt, c->err)) != RBF_OK || c->range->count_only)
        return st;
    c->first = c->range->first;
    c->rows = c->range->count;
    if (rm == RBF_RADIUS_AUTO)
        rm = exists(c, c->group, "SmoothingLength") ? RBF_RADIUS_SMOOTHING
             : exists(c, c->group, "Density") ? RBF_RADIUS_SMOOTHING : RBF_RADIUS_CONSTANT;
    if (rm == RBF_RADIUS_COVALENT || rm == RBF_RADIUS_VDW)
        return io_fail(c->err, RBF_ERR_BAD_PARAMETER, 0, "snapshots have no elements: use "
                       "smoothing, column or constant radii");
    if (rm == RBF_RADIUS_SMOOTHING) {
        cells = !exists(c, c->group, "SmoothingLength");
        factor = cells ? 1.0f : smoothing_factor(c, opt);
    }
    if (c->range->whole && n > opt->max_particles)
        return io_fail(c->err, RBF_IO_ERR_TOO_LARGE, 0, "%llu particles exceed max_particles",
                       (unsigned long long)n);
    io_builder_init(&b, opt, c->err, rm, opt->value_mode != RBF_VALUE_CONSTANT, IO_KEY_NONE);
    if ((st = io_builder_reserve(&b, (size_t)c->rows)) != RBF_OK ||
        (st = b.xyz64 ? read_as(c, coords, 3, n, H5T_NATIVE_DOUBLE, b.xyz64)
                      : read_floats(c, coords, 3, n, b.xyz)) != RBF_OK)
        goto done;
    if (rm == RBF_RADIUS_SMOOTHING)
        st = cells ? cell_radii(c, opt, n, b.radius)
                   : read_floats(c, "SmoothingLength", 1, n, b.radius);
    else if (rm == RBF_RADIUS_COLUMN)
        st = read_floats(c, io_radius_column(opt), 1, n, b.radius);
    if (st == RBF_OK && b.per_value)
        st = read_values(c, opt, n, b.value);
    if (st == RBF_OK && b.per_attribute)
        st = read_attribute(c, opt->attribute_column, n, b.attribute);
    for (i = 0; st == RBF_OK && i < c->rows; i++) {
        if (b.per_radius)
            b.radius[i] *= factor * opt->radius_scale;
        if (opt->value_mode == RBF_VALUE_MASS_DENSITY) /* m over the kernel's volume */
            b.value[i] = mass_density(b.value[i], b.per_radius ? b.radius[i]
                                                             : opt->radius * opt->radius_scale);
        st = io_check_particle(&b, (size_t)i, (unsigned long long)(c->first + i) + 1);
    }
    b.n = (size_t)c->rows;
    if (st == RBF_OK)
        st = io_builder_finish(&b, RBF_FORMAT_HDF5, out);
done:
    io_builder_free(&b);
    return st;
}

static rbf_status read_file(h5_ctx *c, const char *path, const rbf_read_options *opt,
                            rbf_particle_data *out)
{
    rbf_status st;
    hid_t fapl;
    if (H5Fis_hdf5(path) <= 0)
        return io_fail(c->err, RBF_IO_ERR_FORMAT, 0, "not an HDF5 file (wrong magic)");
    /* Strong close: H5Fclose releases everything even when a damaged file made
     * some object's close fail, so nothing stays open in the library. */
    fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG);
    c->file = H5Fopen(path, H5F_ACC_RDONLY, fapl);
    H5Pclose(fapl);
    if (c->file < 0)
        return io_fail(c->err, RBF_IO_ERR_FORMAT, 0,
                       "HDF5 cannot open it (truncated or corrupt?)");
    snprintf(c->group_name, sizeof c->group_name, "PartType%d", opt->hdf5_part_type);
    if (!exists(c, c->file, c->group_name)) {
        char have[128] = "";
        int t;
        for (t = 0; t < 10 && !c->corrupt; t++) {
            char g[16];
            snprintf(g, sizeof g, "PartType%d", t);
            if (exists(c, c->file, g))
                snprintf(have + strlen(have), sizeof have - strlen(have), " %d", t);
        }
        /* No PartTypeN at all: not a snapshot (the file's fault, not the option's). */
        st = c->corrupt ? corrupt(c, "the list of groups")
             : have[0]  ? io_fail(c->err, RBF_IO_ERR_MISSING, 0,
                                  "no group /%s (part types present:%s)", c->group_name, have)
                        : io_fail(c->err, RBF_IO_ERR_FORMAT, 0, "no /PartTypeN group: not a "
                                  "GADGET, SWIFT or AREPO snapshot");
    } else {
        c->group = H5Gopen2(c->file, c->group_name, H5P_DEFAULT);
        st = c->group < 0 ? io_fail(c->err, RBF_IO_ERR_FORMAT, 0, "/%s is not a group (or the "
                                    "file is corrupt)", c->group_name)
                          : read_group(c, opt, out);
        if (c->group >= 0)
            H5Gclose(c->group);
    }
    H5Fclose(c->file);
    return st;
}

rbf_status io_read_hdf5_range(const char *path, const rbf_read_options *opt, io_range *r,
                              rbf_particle_data *out, rbf_io_error *err)
{
    h5_ctx c;
    H5E_auto2_t print;
    void *print_data;
    rbf_status st;
    FILE *probe;
    if ((st = io_check_regular(path, err)) != RBF_OK)
        return st;
    if (!(probe = rbf_io_open_regular(path, err))) /* readable, and still no FIFO */
        return err->status;
    fclose(probe);
    memset(&c, 0, sizeof c);
    c.err = err;
    c.opt = opt;
    c.range = r;
    /* HDF5 prints its error stack to stderr by default: off while we read, so a
     * failure is our one message; the caller's setting is restored. */
    H5Eget_auto2(H5E_DEFAULT, &print, &print_data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    st = read_file(&c, path, opt, out);
    H5Eset_auto2(H5E_DEFAULT, print, print_data);
    return st;
}

rbf_status io_read_hdf5_file(const char *path, const rbf_read_options *opt,
                             rbf_particle_data *out, rbf_io_error *err)
{
    io_range whole = io_range_whole();
    return io_read_hdf5_range(path, opt, &whole, out, err);
}
