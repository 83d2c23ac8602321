/* Which format a file is: every format's option name and extensions, VASP's
 * fixed file names, the names of formats no reader reads, and the choice of one
 * for a path (the format option, else the extension). The readers' entry points
 * (read_particles.c) and the messages of every file use these. */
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
    {"mmcif", "cif mmcif mcif"},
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
