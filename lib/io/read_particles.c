/* Entry points: pick the format (option or extension), open the source, run the
 * reader, and guarantee that *out is either complete or empty. */
#include "io_internal.h"

#include <string.h>

static const char *const format_names[] = {"auto", "xyz",  "pdb", "lammps",
                                           "hdf5", "npy", "gro", "lammps-data"};

const char *rbf_format_name(rbf_format f)
{
    return (unsigned)f <= RBF_FORMAT_LAMMPS_DATA ? format_names[f] : "unknown";
}

rbf_format rbf_format_from_path(const char *path)
{
    static const struct { const char *ext; rbf_format f; } map[] = {
        {"xyz", RBF_FORMAT_XYZ},       {"extxyz", RBF_FORMAT_XYZ}, {"pdb", RBF_FORMAT_PDB},
        {"ent", RBF_FORMAT_PDB},       {"lammpstrj", RBF_FORMAT_LAMMPS},
        {"dump", RBF_FORMAT_LAMMPS},   {"lammps", RBF_FORMAT_LAMMPS},
        {"h5", RBF_FORMAT_HDF5},       {"hdf5", RBF_FORMAT_HDF5},  {"hdf", RBF_FORMAT_HDF5},
        {"npy", RBF_FORMAT_NPY},       {"gro", RBF_FORMAT_GRO},
        {"data", RBF_FORMAT_LAMMPS_DATA}, {"lmp", RBF_FORMAT_LAMMPS_DATA}};
    const char *slash, *end;
    char ext[16];
    size_t i, len;
    if (!path)
        return RBF_FORMAT_AUTO;
    slash = strrchr(path, '/');
    if (slash)
        path = slash + 1;
    end = path + strlen(path);
    /* "water.pdb.gz": the format is that of the name without the compression suffix. */
    for (i = 0; i < 3; i++) {
        static const char *const zext[3] = {".gz", ".bz2", ".bz"};
        len = strlen(zext[i]);
        if ((size_t)(end - path) > len && io_streq_nocase(end - len, zext[i])) {
            end -= len;
            break;
        }
    }
    for (i = (size_t)(end - path); i > 0 && path[i - 1] != '.'; i--)
        ;
    if (i == 0 || (size_t)(end - path) - i >= sizeof ext)
        return RBF_FORMAT_AUTO;
    len = (size_t)(end - path) - i;
    memcpy(ext, path + i, len);
    ext[len] = '\0';
    for (i = 0; i < sizeof map / sizeof map[0]; i++)
        if (io_streq_nocase(ext, map[i].ext))
            return map[i].f;
    return RBF_FORMAT_AUTO;
}

rbf_status io_pick_format(const char *name, const rbf_read_options *opt,
                              rbf_format *f, rbf_io_error *err)
{
    *f = opt->format != RBF_FORMAT_AUTO ? opt->format : rbf_format_from_path(name);
    if (*f == RBF_FORMAT_AUTO)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0,
                       "unknown file extension: set the format option (xyz, pdb, lammps, "
                       "hdf5, npy, gro, lammps-data)");
    return RBF_OK;
}

rbf_status io_run_reader(io_source *src, const char *path, rbf_format f,
                         const rbf_read_options *opt, rbf_particle_data *out, rbf_io_error *err)
{
    if (opt->value_mode == RBF_VALUE_MASS_DENSITY) /* needs masses and smoothing radii */
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0,
                       "value mode mass-density is for HDF5 snapshots (Masses and radii); "
                       "this file is %s", rbf_format_name(f));
    switch (f) {
    case RBF_FORMAT_XYZ: return io_read_xyz(src, opt, out, err);
    case RBF_FORMAT_PDB: return io_read_pdb(src, opt, out, err);
    case RBF_FORMAT_LAMMPS: return io_read_lammps(src, opt, out, err);
    case RBF_FORMAT_NPY: return io_read_npy(src, path, opt, out, err);
    case RBF_FORMAT_GRO: return io_read_gro(src, opt, out, err);
    case RBF_FORMAT_LAMMPS_DATA: return io_read_lammps_data(src, opt, out, err);
    default: return io_fail(err, RBF_IO_ERR_FORMAT, 0, "format cannot be read from here");
    }
}

rbf_status io_start(const char *name, const rbf_read_options **opt,
                        rbf_read_options *defaults, rbf_particle_data *out, rbf_io_error *err)
{
    io_error_reset(err, name);
    memset(out, 0, sizeof *out);
    if (!*opt) {
        *defaults = rbf_read_options_default();
        *opt = defaults;
    }
    return io_check_options(*opt, err);
}

rbf_status rbf_read_particles(const char *path, const rbf_read_options *opt,
                              rbf_particle_data *out, rbf_io_error *err)
{
    rbf_read_options defaults;
    rbf_io_error scratch;
    io_source src;
    rbf_format f;
    rbf_status st;
    if (!err)
        err = &scratch;
    if (!path || !out) {
        io_error_reset(err, path);
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL", path ? "out" : "path");
    }
    /* A directory or a missing file is named as such before its extension matters. */
    if ((st = io_start(path, &opt, &defaults, out, err)) != RBF_OK ||
        (st = io_check_regular(path, err)) != RBF_OK ||
        (st = io_pick_format(path, opt, &f, err)) != RBF_OK)
        return st;
    if (f == RBF_FORMAT_HDF5)
        st = io_read_hdf5(path, opt, out, err);
    else if ((st = io_source_open(&src, path, err)) == RBF_OK) {
        st = io_run_reader(&src, path, f, opt, out, err);
        io_source_close(&src);
    }
    if (st != RBF_OK)
        rbf_particle_data_free(out);
    return st;
}

rbf_status rbf_read_particles_mem(const void *data, size_t size, const char *name,
                                  const rbf_read_options *opt, rbf_particle_data *out,
                                  rbf_io_error *err)
{
    rbf_read_options defaults;
    rbf_io_error scratch;
    io_source src;
    rbf_format f;
    rbf_status st;
    if (!err)
        err = &scratch;
    if ((!data && size) || !out) {
        io_error_reset(err, name);
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL", out ? "data" : "out");
    }
    if ((st = io_start(name, &opt, &defaults, out, err)) != RBF_OK ||
        (st = io_pick_format(name, opt, &f, err)) != RBF_OK)
        return st;
    if (f == RBF_FORMAT_HDF5)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "HDF5 is read from files only");
    io_source_mem(&src, data, size);
    st = io_run_reader(&src, NULL, f, opt, out, err);
    io_source_close(&src); /* frees the decompressor of gzip/bzip2 data */
    if (st != RBF_OK)
        rbf_particle_data_free(out);
    return st;
}
