/* AMBER NetCDF trajectories (.nc, .ncdf; the AMBER convention of cpptraj, sander,
 * pmemd, OpenMM, MDAnalysis): global attribute Conventions naming AMBER, dimensions
 * frame (unlimited), atom and spatial (3), variable coordinates(frame, atom, spatial)
 * in angstrom (times its scale_factor attribute when it has one), and optionally
 * cell_lengths(frame, cell_spatial) and cell_angles(frame, cell_angular) in angstrom
 * and degrees. Read through libnetcdf (classic, 64-bit offset and NetCDF-4 files),
 * from a file or from memory (nc_open_mem). Coordinates only, like a DCD: names and
 * elements come from a topology (options.topology, e.g. a PRMTOP). A build without
 * libnetcdf says so. */
#include "io_internal.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

#ifdef RBFVOL_HAVE_NETCDF
#include <netcdf.h>
#include <netcdf_mem.h>

/* Fails naming the libnetcdf error of status s (what: the step). */
static rbf_status nc_failed(rbf_io_error *err, int s, const char *what)
{
    return io_fail(err, s == NC_ENOMEM ? RBF_ERR_OUT_OF_MEMORY : RBF_IO_ERR_FORMAT, 0,
                   "not an AMBER NetCDF trajectory (%s: %s)", what, nc_strerror(s));
}

/* The length of dimension name into *len. */
static rbf_status dim_len(int nc, const char *name, size_t *len, rbf_io_error *err)
{
    int id, s;
    if ((s = nc_inq_dimid(nc, name, &id)) != NC_NOERR || (s = nc_inq_dimlen(nc, id, len)) != NC_NOERR)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "not an AMBER NetCDF trajectory: no "
                       "dimension '%s' (%s)", name, nc_strerror(s));
    return RBF_OK;
}

/* Opens data (size bytes) or path and checks the convention; *frames, *atoms. */
static rbf_status open_amber(const char *path, const void *data, size_t size, int *nc,
                             size_t *frames, size_t *atoms, rbf_io_error *err)
{
    char conv[128];
    size_t len = 0, spatial = 0;
    rbf_status st;
    int s = data ? nc_open_mem(path ? path : "memory", NC_NOWRITE, size, (void *)(uintptr_t)data, nc)
                 : nc_open(path, NC_NOWRITE, nc);
    if (s != NC_NOERR)
        return nc_failed(err, s, "open");
    memset(conv, 0, sizeof conv);
    if (nc_inq_attlen(*nc, NC_GLOBAL, "Conventions", &len) != NC_NOERR || len >= sizeof conv ||
        nc_get_att_text(*nc, NC_GLOBAL, "Conventions", conv) != NC_NOERR ||
        !strstr(conv, "AMBER")) {
        nc_close(*nc);
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "a NetCDF file without the AMBER convention "
                       "(its Conventions attribute is '%.60s'): only AMBER trajectories are "
                       "read", conv);
    }
    if ((st = dim_len(*nc, "frame", frames, err)) != RBF_OK ||
        (st = dim_len(*nc, "atom", atoms, err)) != RBF_OK ||
        (st = dim_len(*nc, "spatial", &spatial, err)) != RBF_OK) {
        nc_close(*nc);
        return st;
    }
    if (spatial != 3 || *atoms == 0) {
        nc_close(*nc);
        return io_fail(err, spatial != 3 ? RBF_IO_ERR_FORMAT : RBF_ERR_NO_PARTICLES, 0,
                       "AMBER NetCDF with %zu spatial dimensions and %zu atoms (3 and at "
                       "least 1 are read)", spatial, *atoms);
    }
    return RBF_OK;
}

/* The 3-value row `frame` of variable name (cell_lengths, cell_angles); 0 if absent. */
static int get_row(int nc, const char *name, size_t frame, double v[3])
{
    size_t start[2] = {frame, 0}, count[2] = {1, 3};
    int id;
    return nc_inq_varid(nc, name, &id) == NC_NOERR &&
           nc_get_vara_double(nc, id, start, count, v) == NC_NOERR;
}

static rbf_status read_frame(int nc, size_t frame, size_t n, const rbf_read_options *opt,
                             rbf_particle_data *out, rbf_io_error *err)
{
    size_t start[3] = {frame, 0, 0}, count[3] = {1, n, 3}, i;
    double scale = 1.0, len[3], ang[3];
    float *xyz;
    io_builder b;
    rbf_status st = RBF_OK;
    int id, s, ndims = 0;
    if ((s = nc_inq_varid(nc, "coordinates", &id)) != NC_NOERR ||
        (s = nc_inq_varndims(nc, id, &ndims)) != NC_NOERR || ndims != 3)
        return io_fail(err, RBF_IO_ERR_MISSING, 0, "AMBER NetCDF without a variable "
                       "coordinates(frame, atom, spatial)%s", s ? "" : " of 3 dimensions");
    if (nc_get_att_double(nc, id, "scale_factor", &scale) != NC_NOERR)
        scale = 1.0;
    if (n > opt->max_particles)
        return io_fail(err, RBF_IO_ERR_TOO_LARGE, 0, "%zu atoms exceed max_particles (%zu)", n,
                       opt->max_particles);
    if (!(xyz = (float *)malloc(3 * n * sizeof *xyz)))
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for %zu atoms", n);
    if ((s = nc_get_vara_float(nc, id, start, count, xyz)) != NC_NOERR) {
        free(xyz);
        return io_fail(err, RBF_IO_ERR_TRUNCATED, 0, "frame %zu: the coordinates cannot be "
                       "read (%s)", frame, nc_strerror(s));
    }
    io_builder_init(&b, opt, err, RBF_RADIUS_CONSTANT, 0, IO_KEY_NONE);
    st = io_builder_reserve(&b, n);
    for (i = 0; st == RBF_OK && i < n; i++) {
        io_atom a;
        memset(&a, 0, sizeof a);
        a.xyz[0] = xyz[3 * i] * scale;
        a.xyz[1] = xyz[3 * i + 1] * scale;
        a.xyz[2] = xyz[3 * i + 2] * scale;
        st = io_builder_add(&b, &a, (unsigned long long)i + 1);
    }
    free(xyz);
    if (st == RBF_OK)
        st = io_builder_finish(&b, RBF_FORMAT_NETCDF, out);
    io_builder_free(&b);
    if (st == RBF_OK && get_row(nc, "cell_lengths", frame, len) &&
        get_row(nc, "cell_angles", frame, ang) && len[0] > 0 && len[1] > 0 && len[2] > 0) {
        io_cell_from_lengths(out->cell, len[0], len[1], len[2], ang[0], ang[1], ang[2]);
        out->has_cell = 1;
    }
    return st;
}

rbf_status io_read_netcdf(const char *path, const void *data, size_t size,
                          const rbf_read_options *opt, rbf_particle_data *out,
                          rbf_io_error *err)
{
    size_t frames = 0, atoms = 0;
    rbf_status st;
    int nc;
    if ((st = io_coordinates_only(opt, "an AMBER NetCDF trajectory", err)) != RBF_OK ||
        (st = open_amber(path, data, size, &nc, &frames, &atoms, err)) != RBF_OK)
        return st;
    if (opt->frame >= frames)
        st = io_fail_frame(err, opt->frame, frames > UINT_MAX ? UINT_MAX : (unsigned)frames,
                           "frame");
    else
        st = read_frame(nc, opt->frame, atoms, opt, out, err);
    nc_close(nc);
    return st;
}

rbf_status io_netcdf_frames(const char *path, size_t *frames, rbf_io_error *err)
{
    size_t atoms;
    rbf_status st;
    int nc;
    if ((st = open_amber(path, NULL, 0, &nc, frames, &atoms, err)) != RBF_OK)
        return st;
    nc_close(nc);
    return *frames ? RBF_OK : io_fail(err, RBF_IO_ERR_MISSING, 0, "the trajectory has no frames");
}

#else /* built without libnetcdf */

#define NO_NETCDF "this build of rbfvol_io reads no AMBER NetCDF: libnetcdf (Debian's " \
                  "libnetcdf-dev, installed by tools/scripts/setup.sh) was not found when it was built"

rbf_status io_read_netcdf(const char *path, const void *data, size_t size,
                          const rbf_read_options *opt, rbf_particle_data *out,
                          rbf_io_error *err)
{
    (void)path, (void)data, (void)size, (void)opt, (void)out;
    return io_fail(err, RBF_IO_ERR_FORMAT, 0, NO_NETCDF);
}

rbf_status io_netcdf_frames(const char *path, size_t *frames, rbf_io_error *err)
{
    (void)path;
    *frames = 0;
    return io_fail(err, RBF_IO_ERR_FORMAT, 0, NO_NETCDF);
}
#endif
