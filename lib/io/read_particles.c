/* Entry points: pick the format (option or extension), open the source, run the
 * reader, and guarantee that *out is either complete or empty. */
#include "io_internal.h"

#include <string.h>

static rbf_status run_format(io_source *src, const char *path, rbf_format f,
                             const rbf_read_options *opt, rbf_particle_data *out,
                             rbf_io_error *err)
{
    if (opt->value_mode == RBF_VALUE_MASS_DENSITY) /* needs masses and smoothing radii */
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0,
                       "value mode mass-density is for HDF5 snapshots (Masses and radii); "
                       "this file is %s", rbf_format_name(f));
    switch (f) {
    case RBF_FORMAT_XYZ: return io_read_xyz(src, opt, out, err);
    case RBF_FORMAT_PDB: return io_read_pdb(src, opt, out, err);
    case RBF_FORMAT_MMCIF: return io_read_mmcif(src, opt, out, err);
    case RBF_FORMAT_LAMMPS: return io_read_lammps(src, opt, out, err);
    case RBF_FORMAT_NPY: return io_read_npy(src, path, opt, out, err);
    case RBF_FORMAT_GRO: return io_read_gro(src, opt, out, err);
    case RBF_FORMAT_LAMMPS_DATA: return io_read_lammps_data(src, opt, out, err);
    case RBF_FORMAT_DCD: return io_read_dcd(src, opt, out, err);
    case RBF_FORMAT_POSCAR: return io_read_poscar(src, opt, out, err);
    case RBF_FORMAT_XDATCAR: return io_read_xdatcar(src, opt, out, err);
    case RBF_FORMAT_TRR: return io_read_trr(src, opt, out, err);
    case RBF_FORMAT_XTC: return io_read_xtc(src, opt, out, err);
    case RBF_FORMAT_RAW: return io_read_rbfp(src, opt, out, err);
    default: return io_fail(err, RBF_IO_ERR_FORMAT, 0, "format cannot be read from here");
    }
}

rbf_status io_run_reader(io_source *src, const char *path, rbf_format f,
                         const rbf_read_options *opt, rbf_particle_data *out, rbf_io_error *err)
{
    rbf_status st = run_format(src, path, f, opt, out, err);
    return st == RBF_OK ? io_apply_select(opt, out, err) : st;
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

/* options.topology: the topology, then the coordinates (a file, or data of size
 * bytes when mem is 1) read with the coordinate options, then both together. */
static rbf_status read_with_topology(const char *path, int mem, const void *data, size_t size,
                                     const rbf_read_options *opt, rbf_particle_data *out,
                                     rbf_io_error *err)
{
    rbf_read_options defaults, coord;
    rbf_particle_data none;
    io_topology t;
    rbf_status st;
    memset(out, 0, sizeof *out);
    if ((st = io_start(path, &opt, &defaults, &none, err)) != RBF_OK ||
        (st = io_topology_read(opt->topology, opt, &t, err)) != RBF_OK)
        return st;
    coord = io_topology_coordinate_options(opt);
    st = mem ? rbf_read_particles_mem(data, size, path, &coord, out, err)
              : rbf_read_particles(path, &coord, out, err);
    if (st == RBF_OK && (st = io_topology_apply(&t, opt->topology, path, opt, out, err)) != RBF_OK)
        rbf_particle_data_free(out);
    io_topology_free(&t);
    return st;
}

static rbf_status do_read_particles(const char *path, const rbf_read_options *opt,
                                    rbf_particle_data *out, rbf_io_error *err)
{
    rbf_read_options defaults;
    rbf_io_error scratch;
    io_source src;
    rbf_format f;
    rbf_status st;
    char first[4096];
    if (!err)
        err = &scratch;
    if (!path || !out) {
        io_error_reset(err, path);
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL", path ? "out" : "path");
    }
    if (io_hdf5_first_piece(path, first, sizeof first))
        path = first; /* the STEM of a multi-file snapshot: all its pieces are read */
    if (opt && opt->topology)
        return read_with_topology(path, 0, NULL, 0, opt, out, err);
    /* A directory or a missing file is named as such before its extension matters. */
    if ((st = io_start(path, &opt, &defaults, out, err)) != RBF_OK ||
        (st = io_check_regular(path, err)) != RBF_OK ||
        (st = io_pick_format(path, opt, &f, err)) != RBF_OK)
        return st;
    if (f == RBF_FORMAT_HDF5 || f == RBF_FORMAT_NETCDF) { /* libraries that open files */
        if ((st = f == RBF_FORMAT_HDF5 ? io_read_hdf5(path, opt, out, err)
                                       : io_read_netcdf(path, NULL, 0, opt, out, err)) == RBF_OK)
            st = io_apply_select(opt, out, err);
    } else if ((st = io_source_open(&src, path, err)) == RBF_OK) {
        st = io_run_reader(&src, path, f, opt, out, err);
        io_source_close(&src);
    }
    if (st != RBF_OK)
        rbf_particle_data_free(out);
    return st;
}

static rbf_status do_read_particles_mem(const void *data, size_t size, const char *name,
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
    if (opt && opt->topology)
        return read_with_topology(name, 1, data, size, opt, out, err);
    if ((st = io_start(name, &opt, &defaults, out, err)) != RBF_OK ||
        (st = io_pick_format(name, opt, &f, err)) != RBF_OK)
        return st;
    if (f == RBF_FORMAT_HDF5)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "HDF5 is read from files only");
    if (f == RBF_FORMAT_NETCDF) {
        if ((st = io_read_netcdf(name, data, size, opt, out, err)) == RBF_OK)
            st = io_apply_select(opt, out, err);
        if (st != RBF_OK)
            rbf_particle_data_free(out);
        return st;
    }
    io_source_mem(&src, data, size);
    st = io_run_reader(&src, NULL, f, opt, out, err);
    io_source_close(&src); /* frees the decompressor of gzip/bzip2 data */
    if (st != RBF_OK)
        rbf_particle_data_free(out);
    return st;
}

/* The read options' wrap and replicate, last (after the selection and a topology),
 * on a frame read whole; out is emptied when they fail. */
static rbf_status periodic(const rbf_read_options *opt, rbf_particle_data *out,
                           rbf_io_error *err, rbf_status st)
{
    if (st == RBF_OK && opt && (st = io_apply_periodic(opt, out, err)) != RBF_OK)
        rbf_particle_data_free(out);
    return st;
}

/* The public entry points: each failure also becomes the thread's last error
 * (rbf_last_error), worded as err says it (io_report, lib/io/io_error.c). */

rbf_status rbf_read_particles(const char *path, const rbf_read_options *opt,
                              rbf_particle_data *out, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err, periodic(opt, out, err, do_read_particles(path, opt, out, err)),
                     "rbf_read_particles");
}

rbf_status rbf_read_particles_mem(const void *data, size_t size, const char *name,
                                  const rbf_read_options *opt, rbf_particle_data *out,
                                  rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err,
                     periodic(opt, out, err, do_read_particles_mem(data, size, name, opt, out, err)),
                     "rbf_read_particles_mem");
}
