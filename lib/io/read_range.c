/* A slice of a file's particles (rbfvol_io.h: rbf_read_count, rbf_read_range),
 * for programs whose processes each read their own share (rbfrender-mpi). Only
 * formats whose particle i lies at a place computable from the header are read
 * by range: .rbfp (sections of fixed-size words), .npy (C-order rows, and the
 * side files of radii and values alike) and HDF5 (hyperslabs of every N-row
 * dataset). The readers are the plain ones given an io_range, so a range reads
 * exactly what the whole read holds at those rows (the range itself: range.c). */
#include "io_internal.h"

#include <string.h>

int rbf_format_reads_ranges(rbf_format format)
{
    return format == RBF_FORMAT_RAW || format == RBF_FORMAT_NPY || format == RBF_FORMAT_HDF5;
}

/* The options a range cannot honour, and the format's reader run on range r. */
static rbf_status run_range(const char *path, const rbf_read_options *opt, io_range *r,
                            rbf_particle_data *out, rbf_io_error *err)
{
    rbf_read_options defaults;
    io_source src;
    rbf_format f;
    rbf_status st;
    if ((st = io_start(path, &opt, &defaults, out, err)) != RBF_OK)
        return st;
    if (opt->select || opt->topology)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "options.%s: a range is read as the file "
                       "holds it (select after reading, rbf_selection_apply)",
                       opt->select ? "select" : "topology");
    if ((st = io_check_regular(path, err)) != RBF_OK ||
        (st = io_pick_format(path, opt, &f, err)) != RBF_OK)
        return st;
    if (!rbf_format_reads_ranges(f))
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "format %s is not read by range (particle i "
                       "is found only by reading those before it; formats read by range: raw, "
                       "npy, hdf5): read it whole with rbf_read_particles", rbf_format_name(f));
    if (f == RBF_FORMAT_HDF5) {
        const long long pieces = io_hdf5_pieces(path, opt->hdf5_part_type);
        if (pieces > 1) /* a range of one piece is not that range of the snapshot */
            return io_fail(err, RBF_IO_ERR_FORMAT, 0, "a snapshot in %lld files is not read by "
                           "range: give each process whole pieces (rbf_read_particles of "
                           "STEM.K.hdf5 with its own NumFilesPerSnapshot), or join them first",
                           pieces);
        return io_read_hdf5_range(path, opt, r, out, err);
    }
    if (opt->value_mode == RBF_VALUE_MASS_DENSITY) /* as rbf_read_particles says it */
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0,
                       "value mode mass-density is for HDF5 snapshots (Masses and radii); "
                       "this file is %s", rbf_format_name(f));
    if ((st = io_source_open(&src, path, err)) != RBF_OK)
        return st;
    st = f == RBF_FORMAT_RAW ? io_read_rbfp_range(&src, opt, r, out, err)
                             : io_read_npy_range(&src, path, opt, r, out, err);
    io_source_close(&src);
    return st;
}

static rbf_status do_read_range(const char *path, const rbf_read_options *opt, size_t first,
                                size_t count, rbf_particle_data *out, rbf_io_error *err)
{
    io_range r;
    rbf_status st;
    if (!path || !out) {
        io_error_reset(err, path);
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL", path ? "out" : "path");
    }
    memset(&r, 0, sizeof r);
    r.first = first;
    r.count = count;
    /* count 0: the file and first are checked as for any range, nothing is read */
    r.count_only = count == 0;
    st = run_range(path, opt, &r, out, err);
    if (st == RBF_OK && count == 0) {
        rbf_particle_data_free(out);
        if (first > r.total)
            st = io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "range: first = %zu, count = 0 lies "
                         "past the file's %llu particles", first, r.total);
    }
    if (st != RBF_OK)
        rbf_particle_data_free(out);
    return st;
}

static rbf_status do_read_count(const char *path, const rbf_read_options *opt, size_t *count,
                                rbf_io_error *err)
{
    rbf_particle_data none;
    io_range r;
    rbf_status st;
    if (!path || !count) {
        io_error_reset(err, path);
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL", path ? "count" : "path");
    }
    *count = 0;
    memset(&r, 0, sizeof r);
    r.count_only = 1;
    st = run_range(path, opt, &r, &none, err);
    rbf_particle_data_free(&none);
    if (st == RBF_OK && r.total > (unsigned long long)(size_t)-1)
        st = io_fail(err, RBF_IO_ERR_TOO_LARGE, 0, "%llu particles do not fit a size_t",
                     r.total);
    if (st == RBF_OK)
        *count = (size_t)r.total;
    return st;
}

rbf_status rbf_read_count(const char *path, const rbf_read_options *opt, size_t *count,
                          rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err, do_read_count(path, opt, count, err), "rbf_read_count");
}

rbf_status rbf_read_range(const char *path, const rbf_read_options *opt, size_t first,
                          size_t count, rbf_particle_data *out, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err, do_read_range(path, opt, first, count, out, err), "rbf_read_range");
}
