/* HDF5 snapshots in the GADGET-2/4, SWIFT and AREPO layout: /PartTypeN/Coordinates
 * (N x 3), SmoothingLength, Masses (or /Header MassTable[N]), Density; float or
 * double (HDF5 converts to float while reading, in its own small buffer). One file
 * of a multi-file snapshot is read. */
#include "io_internal.h"

#include <hdf5.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A uniform sphere of radius R has per-axis variance R^2/5: the Gaussian width
 * that matches a Voronoi cell of volume m/rho (AREPO stores no smoothing length). */
#define IO_CELL_FACTOR 0.4472136f

typedef struct h5_ctx {
    hid_t file, group;
    char group_name[16];
    rbf_io_error *err;
} h5_ctx;

static int exists(hid_t loc, const char *name)
{
    htri_t r;
    H5E_BEGIN_TRY { r = H5Lexists(loc, name, H5P_DEFAULT); } H5E_END_TRY;
    return r > 0;
}

/* Opens a numeric dataset of shape (n) or (n, cols) and checks it. */
static rbf_status open_dataset(h5_ctx *c, const char *name, int cols, hsize_t *n, hid_t *out)
{
    hid_t ds, space, type;
    hsize_t dims[3] = {0, 0, 0};
    int rank, ok;
    H5T_class_t cls;
    if (!exists(c->group, name))
        return io_fail(c->err, RBF_IO_ERR_MISSING, 0, "no dataset %s/%s", c->group_name, name);
    H5E_BEGIN_TRY { ds = H5Dopen2(c->group, name, H5P_DEFAULT); } H5E_END_TRY;
    if (ds < 0)
        return io_fail(c->err, RBF_IO_ERR_FORMAT, 0, "%s/%s is not a dataset", c->group_name, name);
    space = H5Dget_space(ds);
    rank = H5Sget_simple_extent_ndims(space);
    if (rank >= 1 && rank <= 2)
        H5Sget_simple_extent_dims(space, dims, NULL);
    H5Sclose(space);
    type = H5Dget_type(ds);
    cls = H5Tget_class(type);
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
    *n = dims[0];
    *out = ds;
    return RBF_OK;
}

static rbf_status read_floats(h5_ctx *c, const char *name, int cols, hsize_t n, float *dst)
{
    hid_t ds;
    herr_t r;
    rbf_status st = open_dataset(c, name, cols, &n, &ds);
    if (st != RBF_OK)
        return st;
    H5E_BEGIN_TRY { r = H5Dread(ds, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, dst); }
    H5E_END_TRY;
    H5Dclose(ds);
    if (r < 0)
        return io_fail(c->err, RBF_IO_ERR_TRUNCATED, 0, "cannot read %s/%s (truncated or "
                       "corrupt file?)", c->group_name, name);
    return RBF_OK;
}

/* Masses from the dataset, else the Header's MassTable entry for this type. */
static rbf_status read_masses(h5_ctx *c, int type, hsize_t n, float *dst)
{
    double table[64];
    hid_t attr, space;
    hssize_t len;
    hsize_t i;
    if (exists(c->group, "Masses"))
        return read_floats(c, "Masses", 1, n, dst);
    if (!exists(c->file, "Header"))
        return io_fail(c->err, RBF_IO_ERR_MISSING, 0, "no %s/Masses and no /Header", c->group_name);
    H5E_BEGIN_TRY { attr = H5Aopen_by_name(c->file, "Header", "MassTable", H5P_DEFAULT, H5P_DEFAULT); }
    H5E_END_TRY;
    if (attr < 0)
        return io_fail(c->err, RBF_IO_ERR_MISSING, 0, "no %s/Masses and no Header/MassTable",
                       c->group_name);
    space = H5Aget_space(attr);
    len = H5Sget_simple_extent_npoints(space);
    H5Sclose(space);
    if (len <= type || len > 64 || H5Aread(attr, H5T_NATIVE_DOUBLE, table) < 0 ||
        !(table[type] > 0)) {
        H5Aclose(attr);
        return io_fail(c->err, RBF_IO_ERR_MISSING, 0, "no %s/Masses and MassTable[%d] is 0",
                       c->group_name, type);
    }
    H5Aclose(attr);
    for (i = 0; i < n; i++)
        dst[i] = (float)table[type];
    return RBF_OK;
}

static rbf_status read_values(h5_ctx *c, const rbf_read_options *opt, hsize_t n, float *dst)
{
    switch (opt->value_mode) {
    case RBF_VALUE_MASS: return read_masses(c, opt->hdf5_part_type, n, dst);
    case RBF_VALUE_DENSITY: return read_floats(c, "Density", 1, n, dst);
    default: return read_floats(c, opt->value_column, 1, n, dst);
    }
}

/* SWIFT writes /HydroScheme; GADGET and AREPO do not. */
static float smoothing_factor(h5_ctx *c, const rbf_read_options *opt)
{
    if (opt->smoothing_factor > 0)
        return opt->smoothing_factor;
    return exists(c->file, "HydroScheme") ? RBF_SMOOTHING_FACTOR_SWIFT
                                          : RBF_SMOOTHING_FACTOR_GADGET;
}

/* Radius from cell volume m / rho (AREPO). */
static rbf_status cell_radii(h5_ctx *c, const rbf_read_options *opt, hsize_t n, float *dst)
{
    float *rho = (float *)malloc((size_t)n * sizeof(float) + 1);
    rbf_status st;
    hsize_t i;
    if (!rho)
        return io_fail(c->err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
    if ((st = read_masses(c, opt->hdf5_part_type, n, dst)) == RBF_OK &&
        (st = read_floats(c, "Density", 1, n, rho)) == RBF_OK)
        for (i = 0; i < n; i++)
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
    hid_t ds;
    rbf_status st;
    int cells = 0;
    float factor = 1.0f;
    if ((st = open_dataset(c, coords, 3, &n, &ds)) != RBF_OK)
        return st;
    H5Dclose(ds);
    if (rm == RBF_RADIUS_AUTO)
        rm = exists(c->group, "SmoothingLength") ? RBF_RADIUS_SMOOTHING
             : exists(c->group, "Density") ? RBF_RADIUS_SMOOTHING : RBF_RADIUS_CONSTANT;
    if (rm == RBF_RADIUS_COVALENT || rm == RBF_RADIUS_VDW)
        return io_fail(c->err, RBF_ERR_BAD_PARAMETER, 0, "snapshots have no elements: use "
                       "smoothing, column or constant radii");
    if (rm == RBF_RADIUS_SMOOTHING) {
        cells = !exists(c->group, "SmoothingLength");
        factor = cells ? 1.0f : smoothing_factor(c, opt);
    }
    if (n > opt->max_particles)
        return io_fail(c->err, RBF_IO_ERR_TOO_LARGE, 0, "%llu particles exceed max_particles",
                       (unsigned long long)n);
    io_builder_init(&b, opt, c->err, rm, opt->value_mode != RBF_VALUE_CONSTANT, IO_KEY_NONE);
    if ((st = io_builder_reserve(&b, (size_t)n)) != RBF_OK ||
        (st = read_floats(c, coords, 3, n, b.xyz)) != RBF_OK)
        goto done;
    if (rm == RBF_RADIUS_SMOOTHING)
        st = cells ? cell_radii(c, opt, n, b.radius)
                   : read_floats(c, "SmoothingLength", 1, n, b.radius);
    else if (rm == RBF_RADIUS_COLUMN)
        st = read_floats(c, io_radius_column(opt), 1, n, b.radius);
    if (st == RBF_OK && b.per_value)
        st = read_values(c, opt, n, b.value);
    for (i = 0; st == RBF_OK && i < n; i++) {
        if (b.per_radius)
            b.radius[i] *= factor * opt->radius_scale;
        st = io_check_particle(&b, (size_t)i, (unsigned long long)i + 1);
    }
    b.n = (size_t)n;
    if (st == RBF_OK)
        st = io_builder_finish(&b, RBF_FORMAT_HDF5, out);
done:
    io_builder_free(&b);
    return st;
}

rbf_status io_read_hdf5(const char *path, const rbf_read_options *opt, rbf_particle_data *out,
                        rbf_io_error *err)
{
    h5_ctx c;
    htri_t is;
    rbf_status st;
    FILE *probe = fopen(path, "rb");
    if (!probe)
        return io_fail(err, RBF_IO_ERR_OPEN, 0, "cannot open the file");
    fclose(probe);
    H5E_BEGIN_TRY { is = H5Fis_hdf5(path); } H5E_END_TRY;
    if (is <= 0)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "not an HDF5 file (wrong magic)");
    memset(&c, 0, sizeof c);
    c.err = err;
    H5E_BEGIN_TRY { c.file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT); } H5E_END_TRY;
    if (c.file < 0)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "HDF5 cannot open it (truncated or corrupt?)");
    snprintf(c.group_name, sizeof c.group_name, "PartType%d", opt->hdf5_part_type);
    if (!exists(c.file, c.group_name)) {
        char have[128] = "";
        int t;
        for (t = 0; t < 10; t++) {
            char g[16];
            snprintf(g, sizeof g, "PartType%d", t);
            if (exists(c.file, g))
                snprintf(have + strlen(have), sizeof have - strlen(have), " %d", t);
        }
        st = io_fail(err, RBF_IO_ERR_MISSING, 0, "no group /%s (part types present:%s)",
                     c.group_name, have[0] ? have : " none");
    } else {
        H5E_BEGIN_TRY { c.group = H5Gopen2(c.file, c.group_name, H5P_DEFAULT); } H5E_END_TRY;
        st = c.group < 0 ? io_fail(err, RBF_IO_ERR_FORMAT, 0, "/%s is not a group", c.group_name)
                         : read_group(&c, opt, out);
        if (c.group >= 0)
            H5Gclose(c.group);
    }
    H5Fclose(c.file);
    return st;
}
