/* Entry points: pick the format (option or extension), open the source, run the
 * reader, and guarantee that *out is either complete or empty. */
#include "io_internal.h"

#include <string.h>

/* Every format: its option name and extensions, in rbf_format order. The names
 * and the list in messages come from here, so a new reader is one more row. */
static const struct {
    const char *name;
    const char *exts; /* space-separated, without the dot */
} formats[] = {
    {"auto", ""},
    {"xyz", "xyz extxyz"},
    {"pdb", "pdb ent"},
    {"lammps", "lammpstrj dump lammps"},
    {"hdf5", "h5 hdf5 hdf"},
    {"npy", "npy"},
    {"gro", "gro"},
    {"lammps-data", "data lmp"},
    {"dcd", "dcd"},
    {"poscar", "poscar vasp"},
    {"xdatcar", "xdatcar"},
    {"trr", "trr"},
    {"xtc", "xtc"},
    {"raw", "rbfp"},
    {"netcdf", "nc ncdf netcdf"},
};

/* VASP's files have fixed names and no extension: the name's start decides. */
static const struct {
    const char *prefix;
    rbf_format f;
} named[] = {{"POSCAR", RBF_FORMAT_POSCAR}, {"CONTCAR", RBF_FORMAT_POSCAR},
             {"XDATCAR", RBF_FORMAT_XDATCAR}};
#define FORMAT_COUNT (sizeof formats / sizeof formats[0])

/* Extensions of files users bring that no reader here reads: named in the error, so
 * that "unknown extension" does not suggest that a format option would read them. */
static const struct {
    const char *exts;
    const char *what;
} unread[] = {
    {"psf", "a PSF topology"},
    {"prmtop parm7", "an AMBER PRMTOP topology"},
    {"top tpr itp", "a GROMACS topology (no coordinates)"},
    {"cif mmcif", "a PDBx/mmCIF file"},
    {"crd cor", "a CHARMM coordinate file"},
};

const char *rbf_format_name(rbf_format f)
{
    return (unsigned)f < FORMAT_COUNT ? formats[f].name : "unknown";
}

int rbf_format_from_name(const char *name)
{
    size_t i;
    for (i = 0; name && i < FORMAT_COUNT; i++)
        if (strcmp(name, formats[i].name) == 0)
            return (int)i;
    return -1;
}

const char *rbf_format_list(void)
{
    static char list[256];
    if (!list[0]) {
        size_t i, len = 0;
        for (i = 1; i < FORMAT_COUNT && len < sizeof list; i++)
            len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", i > 1 ? ", " : "",
                                    formats[i].name);
    }
    return list;
}

/* 1 if ext (without the dot) is one of the space-separated words of exts. */
static int ext_in(const char *ext, const char *exts)
{
    size_t len = strlen(ext);
    while (*exts) {
        size_t w = strcspn(exts, " ");
        char word[16];
        if (w == len && w < sizeof word) {
            memcpy(word, exts, w);
            word[w] = '\0';
            if (io_streq_nocase(word, ext))
                return 1;
        }
        exts += w;
        while (*exts == ' ')
            exts++;
    }
    return 0;
}

/* The extension of path's file name without a compression suffix ("water.pdb.gz":
 * "pdb") into ext; "" when there is none (or it is too long to be one). */
static void path_extension(const char *path, char *ext, size_t size)
{
    const char *slash = strrchr(path, '/'), *end;
    size_t i, len;
    ext[0] = '\0';
    if (slash)
        path = slash + 1;
    end = path + strlen(path);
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
    if (i == 0 || (size_t)(end - path) - i >= size)
        return;
    len = (size_t)(end - path) - i;
    memcpy(ext, path + i, len);
    ext[len] = '\0';
}

rbf_format rbf_format_from_path(const char *path)
{
    const char *base;
    char ext[16];
    size_t i;
    if (!path)
        return RBF_FORMAT_AUTO;
    path_extension(path, ext, sizeof ext);
    for (i = 1; ext[0] && i < FORMAT_COUNT; i++)
        if (ext_in(ext, formats[i].exts))
            return (rbf_format)i;
    base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    for (i = 0; i < sizeof named / sizeof named[0]; i++)
        if (strncmp(base, named[i].prefix, strlen(named[i].prefix)) == 0)
            return named[i].f;
    return RBF_FORMAT_AUTO;
}

rbf_status io_pick_format(const char *name, const rbf_read_options *opt,
                              rbf_format *f, rbf_io_error *err)
{
    *f = opt->format != RBF_FORMAT_AUTO ? opt->format : rbf_format_from_path(name);
    if (*f == RBF_FORMAT_AUTO) {
        char ext[16];
        size_t i;
        path_extension(name ? name : "", ext, sizeof ext);
        if (ext_in(ext, "psf prmtop parm7")) /* read as options.topology */
            return io_fail(err, RBF_IO_ERR_FORMAT, 0,
                           "'.%s' is %s (no coordinates): give it as the topology option "
                           "(--topology in the tools) of a trajectory of its atoms; formats "
                           "with coordinates: %s", ext,
                           ext_in(ext, "psf") ? unread[0].what : unread[1].what,
                           rbf_format_list());
        for (i = 0; ext[0] && i < sizeof unread / sizeof unread[0]; i++)
            if (ext_in(ext, unread[i].exts))
                return io_fail(err, RBF_IO_ERR_FORMAT, 0,
                               "'.%s' is %s, which rbfvol_io does not read; it reads %s "
                               "(docs/formats.md)", ext, unread[i].what, rbf_format_list());
        return io_fail(err, RBF_IO_ERR_FORMAT, 0,
                       "%s%s%s: set the format option to one of %s (docs/formats.md lists "
                       "their extensions)", ext[0] ? "unknown file extension '." : "no file "
                       "extension", ext, ext[0] ? "'" : "", rbf_format_list());
    }
    return RBF_OK;
}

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
    if (!err)
        err = &scratch;
    if (!path || !out) {
        io_error_reset(err, path);
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL", path ? "out" : "path");
    }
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
    return io_report(err, do_read_particles(path, opt, out, err), "rbf_read_particles");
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
    return io_report(err, do_read_particles_mem(data, size, name, opt, out, err), "rbf_read_particles_mem");
}
