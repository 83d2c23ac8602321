/* Trajectories of every format through rbfvol_io (particle_file.h): one
 * indexing pass, then a seek per frame; a magnitude attribute ('|v|') opens
 * one reader per component. */
#include "particle_file.h"

#include <stdlib.h>
#include <string.h>

#include "attribute_magnitude.h"
#include "particle_io.h"

/* rbfvol_io's trajectories (one indexing pass, then a seek per frame); raw
 * .rbfp files are one frame. */
struct rbft_trajectory {
    const char *path;
    rbf_read_options opt;
    rbf_trajectory *io;
    size_t frames;
    /* a magnitude attribute: io reads component 0, comp_io[k] component k */
    int num_comps;
    rbf_trajectory *comp_io[RBFT_MAGNITUDE_MAX];
    char comps[RBFT_MAGNITUDE_MAX][RBFT_MAGNITUDE_NAME];
    rbf_read_options comp_opt[RBFT_MAGNITUDE_MAX];
};

/* Opens one reader of t's file with opt, or fails with the library's message. */
static rbft_status open_io(rbft_trajectory *t, const rbf_read_options *opt, rbf_trajectory **io,
                           rbft_error *err)
{
    rbf_io_error ioe;
    char buf[600];
    memset(&ioe, 0, sizeof ioe);
    if (rbf_trajectory_open(t->path, opt, io, &ioe) != RBF_OK)
        return rbft_fail(err, rbft_status_from_io(ioe.status), "%s",
                         rbf_io_error_format(&ioe, buf, sizeof buf));
    return RBFT_OK;
}

/* The component readers of a magnitude attribute ('|v|': vx, vy, vz, else
 * v[0..2]); t->io is component 0's. */
static rbft_status open_magnitude(rbft_trajectory *t, rbft_error *err)
{
    rbft_status st = RBFT_ERR_ARGUMENT;
    int alt, k;
    for (alt = 0; rbft_magnitude_components(t->opt.attribute_column, alt, t->comps,
                                            &t->num_comps); ++alt) {
        rbft_error e;
        t->comp_opt[0] = t->opt;
        t->comp_opt[0].attribute_column = t->comps[0];
        st = open_io(t, &t->comp_opt[0], &t->io, alt == 0 ? err : &e);
        if (st == RBFT_OK || st != RBFT_ERR_ARGUMENT)
            break;
    }
    for (k = 1; st == RBFT_OK && k < t->num_comps; ++k) {
        t->comp_opt[k] = t->opt;
        t->comp_opt[k].attribute_column = t->comps[k];
        st = open_io(t, &t->comp_opt[k], &t->comp_io[k], err);
    }
    return st;
}

rbft_status rbft_trajectory_open(const char *path, const char *format,
                                 const rbf_read_options *opt, rbft_trajectory **out,
                                 size_t *frames, rbft_error *err)
{
    rbft_trajectory *t;
    int k;
    rbft_status st;
    if (!path || !out || !frames)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "trajectory: NULL argument");
    *out = NULL;
    *frames = 0;
    if ((st = rbft_format_check(format ? format : "auto", err)) != RBFT_OK)
        return st;
    t = (rbft_trajectory *)calloc(1, sizeof *t);
    if (!t)
        return rbft_fail(err, RBFT_ERR_MEMORY, "trajectory: out of memory");
    t->path = path;
    t->opt = opt ? *opt : rbf_read_options_default();
    k = rbf_format_from_name(format ? format : "auto");
    t->opt.format = (rbf_format)k;
    if (t->opt.max_particles > RBFT_MAX_PARTICLES)
        t->opt.max_particles = (size_t)RBFT_MAX_PARTICLES;
    st = rbft_magnitude_parse(t->opt.attribute_column, NULL, NULL) ? open_magnitude(t, err)
                                                                   : open_io(t, &t->opt, &t->io, err);
    if (st != RBFT_OK) {
        rbft_trajectory_close(t);
        return st;
    }
    t->frames = rbf_trajectory_frames(t->io);
    *frames = t->frames;
    *out = t;
    return RBFT_OK;
}

/* d->attribute (component 0 of frame) becomes the magnitude of every component's. */
static rbft_status read_magnitude(rbft_trajectory *t, size_t frame, rbf_particle_data *d,
                                  rbft_error *err)
{
    double *acc = (double *)calloc(d->n ? d->n : 1, sizeof *acc);
    rbft_status st = RBFT_OK;
    int k;
    if (!acc)
        return rbft_fail(err, RBFT_ERR_MEMORY, "%s: cannot allocate a magnitude", t->path);
    rbft_magnitude_accumulate(acc, d->attribute, d->n);
    for (k = 1; k < t->num_comps && st == RBFT_OK; ++k) {
        rbf_particle_data c;
        rbf_io_error ioe;
        char buf[600];
        memset(&ioe, 0, sizeof ioe);
        if (rbf_trajectory_read(t->comp_io[k], frame, &c, &ioe) != RBF_OK) {
            st = rbft_fail(err, rbft_status_from_io(ioe.status), "%s",
                           rbf_io_error_format(&ioe, buf, sizeof buf));
            break;
        }
        if ((st = rbft_same_particles(t->path, t->comps[k], d->n, c.n, err)) == RBFT_OK)
            rbft_magnitude_accumulate(acc, c.attribute, c.n);
        rbf_particle_data_free(&c);
    }
    if (st == RBFT_OK)
        rbft_magnitude_finish(d->attribute, acc, d->n);
    free(acc);
    return st;
}

rbft_status rbft_trajectory_read(rbft_trajectory *t, size_t frame, rbft_particles *out,
                                 rbft_error *err)
{
    rbf_particle_data d;
    rbf_io_error ioe;
    char buf[600];
    if (!t || !out)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "trajectory: NULL argument");
    memset(out, 0, sizeof *out);
    if (frame >= t->frames)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "%s: frame %zu of %zu (frames count from 0)",
                         t->path, frame, t->frames);
    memset(&ioe, 0, sizeof ioe);
    if (rbf_trajectory_read(t->io, frame, &d, &ioe) != RBF_OK)
        return rbft_fail(err, rbft_status_from_io(ioe.status), "%s",
                         rbf_io_error_format(&ioe, buf, sizeof buf));
    if (frame > 0)
        d.virtual_sites = 0; /* said once, with frame 0 */
    if (t->num_comps > 1) {
        rbft_status st = read_magnitude(t, frame, &d, err);
        if (st != RBFT_OK) {
            rbf_particle_data_free(&d);
            return st;
        }
    }
    return rbft_take_data(t->path, &d, out, err);
}

const char *rbft_trajectory_warning(const rbft_trajectory *t)
{
    return t ? rbf_trajectory_warning(t->io) : NULL;
}

void rbft_trajectory_close(rbft_trajectory *t)
{
    if (!t)
        return;
    rbf_trajectory_close(t->io);
    for (int k = 1; k < RBFT_MAGNITUDE_MAX; ++k)
        rbf_trajectory_close(t->comp_io[k]);
    free(t);
}

