/* Trajectories: one pass over a text file records where each frame starts (the
 * format's own reader runs with every frame skipped and marks the frame heads),
 * then frame i is read by seeking there and reading one frame. A numbered series
 * of snapshot files (snap_000.hdf5, snap_001.hdf5, ...) is a trajectory too. */

#include "io_internal.h"

#include <limits.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <string.h>

struct rbf_trajectory {
    char *path;
    rbf_read_options opt;   /* the caller's options; frame is set per read */
    rbf_read_options coord; /* what the format's reader gets (under a topology: the
                               coordinate options), else opt */
    io_topology topo;       /* options.topology's atoms, read once; n 0 without */
    rbf_format format;
    io_frame_pos *pos;      /* frame starts (text formats), or NULL */
    char **files;           /* one file per frame (a series), or NULL */
    size_t count;
    int head_has_cell;       /* PDB: a CRYST1 before the first atom, for every model */
    double head_cell[3][3];
    char warning[sizeof ((rbf_io_error *)0)->message + 160]; /* frames dropped, or "" */
};

static char *dup_string(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = (char *)malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

/* stat, not fopen: opening a FIFO named like a series member would wait for a
 * writer (a member that is no regular file is refused when its frame is read) */
static int file_exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

/* The series that starts at path: its last run of digits counts up (same width,
 * zero-padded) while the files exist. A name without digits is one file. */
static rbf_status find_series(rbf_trajectory *t, rbf_io_error *err)
{
    const char *base = strrchr(t->path, '/'), *p, *digits = NULL, *ext;
    size_t len = strlen(t->path), width = 0, cap = 0, k;
    unsigned long long first = 0;
    base = base ? base + 1 : t->path;
    ext = strchr(base, '.'); /* "snap_000.h5": digits of the extension do not count */
    if (!ext)
        ext = base + strlen(base);
    for (p = base; p < ext; p++)
        if (*p >= '0' && *p <= '9' && (p == base || p[-1] < '0' || p[-1] > '9'))
            digits = p;
    if (digits)
        for (p = digits; *p >= '0' && *p <= '9' && width < 18; p++, width++)
            first = first * 10 + (unsigned long long)(*p - '0');
    for (k = 0;; k++) {
        char *name = (char *)malloc(len + 24);
        if (!name)
            return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
        if (!digits) {
            strcpy(name, t->path);
        } else {
            size_t head = (size_t)(digits - t->path);
            memcpy(name, t->path, head);
            sprintf(name + head, "%0*llu%s", (int)width, first + k, digits + width);
        }
        if (k > 0 && (!digits || !file_exists(name))) {
            free(name);
            break;
        }
        if (t->count == cap) {
            char **grown;
            cap = cap ? 2 * cap : 16;
            grown = (char **)realloc(t->files, cap * sizeof *grown);
            if (!grown) {
                free(name);
                return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
            }
            t->files = grown;
        }
        t->files[t->count++] = name;
    }
    return RBF_OK;
}

/* A one-frame file (.npy, LAMMPS data): frame 0 starts at byte 0. */
static rbf_status find_single(rbf_trajectory *t, rbf_io_error *err)
{
    t->pos = (io_frame_pos *)calloc(1, sizeof *t->pos);
    if (!t->pos)
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
    t->count = 1;
    return RBF_OK;
}

/* The warning of a trajectory cut "inside" or "after" frame, keeping kept frames. */
static void say_cut(rbf_trajectory *t, const char *where, size_t frame, unsigned long long line,
                    const char *why, size_t kept)
{
    snprintf(t->warning, sizeof t->warning,
             "%s: the file ends %s frame %zu (line %llu: %s): kept the %zu complete frame%s",
             t->path, where, frame, line, why, kept, kept == 1 ? "" : "s");
}

/* A file whose last line has no end of line may have been cut inside the last
 * row of its last frame, which the index (it counts rows, not columns) cannot
 * see: that frame is read once here, and dropped, with the warning, if it is
 * cut (a legitimate file without a final newline reads fine). */
static void check_last_frame(rbf_trajectory *t)
{
    rbf_particle_data last;
    rbf_io_error probe;
    rbf_status st;
    if (t->count < 2)
        return; /* the only frame: its read reports the cut as an error */
    memset(&probe, 0, sizeof probe);
    st = rbf_trajectory_read(t, t->count - 1, &last, &probe);
    if (st == RBF_OK) {
        rbf_particle_data_free(&last);
        return;
    }
    if (st != RBF_IO_ERR_PARSE && st != RBF_IO_ERR_TRUNCATED)
        return; /* not a cut: reported when the frame is read */
    t->count--;
    say_cut(t, "inside", t->count, probe.line, probe.message, t->count);
}

/* Runs the format's reader with every frame skipped; it marks each frame head. */
static rbf_status index_frames(rbf_trajectory *t, rbf_io_error *err)
{
    io_frame_list list;
    io_source src;
    rbf_particle_data scratch;
    rbf_read_options o = t->coord;
    rbf_status st;
    int cut;
    memset(&list, 0, sizeof list);
    if ((st = io_source_open(&src, t->path, err)) != RBF_OK)
        return st;
    src.frames = &list;
    o.frame = UINT_MAX;
    memset(&scratch, 0, sizeof scratch);
    st = io_run_reader(&src, t->path, t->format, &o, &scratch, err);
    cut = st == RBF_IO_ERR_TRUNCATED || src.ended_early;
    io_source_close(&src);
    rbf_particle_data_free(&scratch);
    if (list.failed) {
        free(list.pos);
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for the frame index");
    }
    /* A file cut inside its last frame (a killed simulation leaves that): the
     * frames read to their end are kept, and the trajectory says so. */
    if (st != RBF_OK && cut && list.says_complete && list.complete > 0) {
        if (list.count > list.complete)
            say_cut(t, "inside", list.complete, err->line, err->message, list.complete);
        else
            say_cut(t, "after", list.complete - 1, err->line, err->message, list.complete);
        list.count = list.complete;
        st = RBF_OK;
    }
    /* Skipping every frame ends in "frame ... requested": that is the success case. */
    if (st != RBF_OK && !(st == RBF_IO_ERR_MISSING && strncmp(err->message, "frame ", 6) == 0)) {
        free(list.pos);
        return st;
    }
    if (list.count == 0) { /* PDB without MODEL records: the whole file is frame 0 */
        free(list.pos);
        list.pos = (io_frame_pos *)calloc(1, sizeof *list.pos);
        if (!list.pos)
            return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
        list.count = 1;
    }
    io_error_reset(err, t->path);
    t->pos = list.pos;
    t->count = list.count;
    if (list.unterminated && !t->warning[0])
        check_last_frame(t);
    return RBF_OK;
}

/* A PDB's CRYST1 before its first atom: the cell of every model without its own. */
static rbf_status header_cell(rbf_trajectory *t, rbf_io_error *err)
{
    io_source src;
    rbf_status st = io_source_open(&src, t->path, err);
    if (st != RBF_OK)
        return st;
    t->head_has_cell = io_pdb_header_cell(&src, t->head_cell);
    io_source_close(&src);
    return RBF_OK;
}

static rbf_status do_trajectory_open(const char *path, const rbf_read_options *opt,
                                     rbf_trajectory **out, rbf_io_error *err)
{
    rbf_read_options defaults;
    rbf_particle_data none;
    rbf_io_error scratch;
    rbf_trajectory *t;
    rbf_status st;
    char first[4096];
    if (!err)
        err = &scratch;
    if (!path || !out) {
        io_error_reset(err, path);
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL", path ? "out" : "path");
    }
    *out = NULL;
    if (io_hdf5_first_piece(path, first, sizeof first))
        path = first; /* the STEM of a multi-file snapshot: frames are its series */
    if ((st = io_start(path, &opt, &defaults, &none, err)) != RBF_OK)
        return st;
    t = (rbf_trajectory *)calloc(1, sizeof *t);
    if (!t || !(t->path = dup_string(path))) {
        free(t);
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
    }
    t->opt = *opt;
    t->coord = *opt;
    if (opt->topology) {
        if ((st = io_topology_read(opt->topology, opt, &t->topo, err)) != RBF_OK) {
            rbf_trajectory_close(t);
            return st;
        }
        io_error_reset(err, path);
        t->coord = io_topology_coordinate_options(opt);
    }
    if ((st = io_check_regular(path, err)) == RBF_OK &&
        (st = io_pick_format(path, opt, &t->format, err)) == RBF_OK) {
        if (t->format == RBF_FORMAT_HDF5)
            st = find_series(t, err);
        else if (t->format == RBF_FORMAT_NPY || t->format == RBF_FORMAT_LAMMPS_DATA ||
                 t->format == RBF_FORMAT_RAW)
            st = find_single(t, err);
        else if (t->format == RBF_FORMAT_NETCDF && (st = find_single(t, err)) == RBF_OK)
            st = io_netcdf_frames(path, &t->count, err); /* read by frame number */
        else if (t->format == RBF_FORMAT_MMCIF && (st = find_single(t, err)) == RBF_OK)
            st = io_mmcif_frames(path, &t->count, err); /* a model is read by its number:
                                                           its rows need the loop's header */
        else
            st = index_frames(t, err);
    }
    if (st == RBF_OK && t->format == RBF_FORMAT_PDB)
        st = header_cell(t, err);
    if (st != RBF_OK) {
        rbf_trajectory_close(t);
        return st;
    }
    *out = t;
    return RBF_OK;
}

size_t rbf_trajectory_frames(const rbf_trajectory *t)
{
    return t ? t->count : 0;
}

const char *rbf_trajectory_warning(const rbf_trajectory *t)
{
    return t && t->warning[0] ? t->warning : NULL;
}

const char *rbf_trajectory_frame_path(const rbf_trajectory *t, size_t frame)
{
    if (!t || frame >= t->count)
        return NULL;
    return t->files ? t->files[frame] : t->path;
}

static rbf_status do_trajectory_read(rbf_trajectory *t, size_t frame, rbf_particle_data *out,
                                     rbf_io_error *err)
{
    rbf_read_options o;
    rbf_io_error scratch;
    io_source src;
    rbf_status st;
    if (!err)
        err = &scratch;
    if (!t || !out) {
        io_error_reset(err, NULL);
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL", t ? "out" : "trajectory");
    }
    memset(out, 0, sizeof *out);
    if (frame >= t->count) {
        io_error_reset(err, t->path);
        return io_fail(err, RBF_IO_ERR_MISSING, 0,
                       "frame %zu requested, the trajectory has %zu (frames count from 0: "
                       "0 to %zu)", frame, t->count, t->count - 1);
    }
    o = t->coord;
    o.frame = 0;
    o.wrap = 0; /* after the topology, below */
    memset(o.replicate, 0, sizeof o.replicate);
    if (t->files || t->format == RBF_FORMAT_NETCDF || t->format == RBF_FORMAT_MMCIF) {
        o.frame = t->files ? 0 : (unsigned)frame;
        st = rbf_read_particles(t->files ? t->files[frame] : t->path, &o, out, err);
    } else {
        io_error_reset(err, t->path);
        if ((st = io_source_open(&src, t->path, err)) != RBF_OK)
            return st;
        if ((st = io_source_seek(&src, t->pos[frame].offset, err)) == RBF_OK) {
            src.line_base = t->pos[frame].line ? t->pos[frame].line - 1 : 0;
            src.frame_base = (unsigned)frame;
            st = io_run_reader(&src, t->path, t->format, &o, out, err);
        }
        io_source_close(&src);
    }
    if (st == RBF_OK && !out->has_cell && t->head_has_cell) { /* a model without a CRYST1 */
        memcpy(out->cell, t->head_cell, sizeof out->cell);
        out->has_cell = 1;
    }
    if (st == RBF_OK && t->opt.topology)
        st = io_topology_apply(&t->topo, t->opt.topology, rbf_trajectory_frame_path(t, frame),
                               &t->opt, out, err);
    if (st == RBF_OK)
        st = io_apply_periodic(&t->opt, out, err);
    if (st != RBF_OK)
        rbf_particle_data_free(out);
    return st;
}

void rbf_trajectory_close(rbf_trajectory *t)
{
    size_t i;
    if (!t)
        return;
    if (t->files)
        for (i = 0; i < t->count; i++)
            free(t->files[i]);
    free(t->files);
    io_topology_free(&t->topo);
    free(t->pos);
    free(t->path);
    free(t);
}

static rbf_status do_count_frames(const char *path, const rbf_read_options *opt, size_t *count,
                                  rbf_io_error *err)
{
    rbf_trajectory *t;
    rbf_status st;
    if (count)
        *count = 0;
    if (!count) {
        rbf_io_error scratch;
        if (!err)
            err = &scratch;
        io_error_reset(err, path);
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "count is NULL");
    }
    if ((st = rbf_trajectory_open(path, opt, &t, err)) != RBF_OK)
        return st;
    *count = t->count;
    rbf_trajectory_close(t);
    return RBF_OK;
}

/* The public entry points: each failure also becomes the thread's last error
 * (rbf_last_error), worded as err says it (io_report, lib/io/io_error.c). */

rbf_status rbf_trajectory_open(const char *path, const rbf_read_options *opt,
                               rbf_trajectory **out, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err, do_trajectory_open(path, opt, out, err), "rbf_trajectory_open");
}

rbf_status rbf_trajectory_read(rbf_trajectory *t, size_t frame, rbf_particle_data *out,
                               rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err, do_trajectory_read(t, frame, out, err), "rbf_trajectory_read");
}

rbf_status rbf_count_frames(const char *path, const rbf_read_options *opt, size_t *count,
                            rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err, do_count_frames(path, opt, count, err), "rbf_count_frames");
}
