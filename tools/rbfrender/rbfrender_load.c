/* rbfrender's particles and a file's first picture (rbfrender.h): generated or
 * read, an HDF5 snapshot's Density, a molecule's default balls and lighting,
 * one field per element for CPK ball colours, and the transfer functions from
 * the data. */
#include "rbfrender.h"

#include "scene_layers.h"
#include "tfn_from_data.h"

#include <stdio.h>
#include <string.h>

/* An HDF5 snapshot read without --value-mode: its Density when it has one (a
 * constant value shows no contrast), recorded in d for --save-scene; 1 if so. */
static int hdf5_density(rbft_desc *d, rbft_particles *p)
{
    rbf_read_options ro;
    rbft_error e;
    if (d->source != RBFT_SOURCE_FILE || rbft_set_has(d->set, RBFT_SET_VALUE_MODE) ||
        !(strcmp(d->format, "hdf5") == 0 ||
          (strcmp(d->format, "auto") == 0 && rbf_format_from_path(d->file) == RBF_FORMAT_HDF5)))
        return 0;
    ro = rbft_desc_read_options(d);
    ro.value_mode = RBF_VALUE_DENSITY;
    if (rbft_load_particles(d->file, d->format, &ro, p, &e) != RBFT_OK)
        return 0; /* no Density (or another error, which the plain read reports) */
    d->read.value_mode = RBF_VALUE_DENSITY;
    rbft_set_add(&d->set, RBFT_SET_VALUE_MODE);
    say("values      the snapshot's Density (--value-mode mass-density: Phi ~ mass density; "
        "constant: the old default)\n");
    return 1;
}

/* Generates or reads the particles. Returns 0, EXIT_USAGE or EXIT_LIB. */
int load_particles(rbft_desc *d, rbft_particles *p)
{
    rbft_error e;
    rbf_read_options ro = rbft_desc_read_options(d);
    rbft_status st = hdf5_density(d, p) ? RBFT_OK
                     : d->source == RBFT_SOURCE_GENERATOR
                         ? rbft_scene_generate(d->generator, d->n, d->seed, p, &e)
                         : rbft_load_particles(d->file, d->format, &ro, p, &e);
    if (st != RBFT_OK) {
        fprintf(stderr, "rbfrender: %s\n", e.message);
        return st == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB;
    }
    return 0;
}

static int has_analysis(const options *o, const char *name)
{
    int i;
    for (i = 0; i < o->num_analysis; ++i)
        if (strcmp(o->analysis_name[i], name) == 0)
            return 1;
    return 0;
}

/* A molecule's first picture: balls (then CPK element colours, cpk_fields) and
 * lighting unless the user, or the scene file, says otherwise (--no-spheres,
 * --no-light, --spheres, --light, render.sphere_scale, render.lighting). With
 * --color-by no default balls: CPK balls would hide the attribute's colours. */
void molecular_defaults(options *o, const rbft_desc *d)
{
    int balls = 0, light = 0;
    if (!rbft_desc_molecular(d) || o->num_analysis > 30)
        return;
    if (!o->no_spheres && !has_analysis(o, "spheres") && !has_analysis(o, "color-by") &&
        !d->color_by[0] && !rbft_set_has(d->set, RBFT_SET_SPHERE_SCALE)) {
        /* half the radius: the balls sit inside the glow (0 < S <= sigma) */
        float sigma = d->params.sigma;
        snprintf(o->default_spheres, sizeof o->default_spheres, "%.9g",
                 (double)(sigma < 0.5f ? sigma : 0.5f));
        o->analysis_name[o->num_analysis] = "spheres";
        o->analysis_arg[o->num_analysis++] = o->default_spheres;
        balls = 1;
    }
    if (!o->no_light && !has_analysis(o, "light") && !has_analysis(o, "light-dir") &&
        !rbft_set_has(d->set, RBFT_SET_LIGHTING)) {
        o->analysis_name[o->num_analysis] = "light";
        o->analysis_arg[o->num_analysis++] = NULL;
        light = 1;
    }
    if (balls || light)
        say("molecule    %s%s%s by default (%s%s%s to turn off)\n", balls ? "balls" : "",
            balls && light ? " and " : "", light ? "lighting" : "", balls ? "--no-spheres" : "",
            balls && light ? ", " : "", light ? "--no-light" : "");
}

/* Balls on a molecular file, no --sphere-color, no --field-mode: CPK ball
 * colours need each atom's element, so the fields become one per element
 * (docs/tools.md). Loads into *p and returns 0 when that works; -1 to load as
 * asked (not molecular, a field mode given, or the file names no elements). */
int cpk_fields(const options *o, rbft_desc *d, rbft_particles *p)
{
    rbf_read_options ro;
    rbft_error e;
    int colored;
    if (d->source != RBFT_SOURCE_FILE || rbft_set_has(d->set, RBFT_SET_FIELD_MODE) ||
        !rbft_analysis_wants_balls(o->analysis_name, o->analysis_arg, o->num_analysis, &colored) ||
        colored)
        return -1;
    if (!rbft_desc_wants_elements(d))
        return -1;
    ro = rbft_desc_read_options(d);
    ro.field_mode = RBF_FIELD_ELEMENT;
    if (rbft_load_particles(d->file, d->format, &ro, p, &e) != RBFT_OK)
        return -1; /* e.g. a LAMMPS dump without an element column */
    d->read.field_mode = RBF_FIELD_ELEMENT;
    rbft_set_add(&d->set, RBFT_SET_FIELD_MODE);
    say("fields      one per element, for CPK ball colours (--field-mode one keeps one "
        "field, --sphere-color sets the colour)\n");
    return 0;
}

/* The transfer functions (tfn_from_data.h: the same rules as rbfview), with a
 * log of what was chosen. Returns 0 or an exit code. */
int classify(const options *o, const rbft_desc *file_d, const rbft_particles *l,
                    const rbft_preset *preset, rbft_desc *d)
{
    rbft_classify_request req;
    rbft_classify_report rep;
    rbft_error e;
    const double t0 = now_ms();
    int f;
    req.given = o->d.set;
    req.range_auto = o->range_auto;
    if (rbft_classify_from_data(&req, file_d->set, preset, l, d, &rep, &e) != RBFT_OK) {
        fprintf(stderr, "rbfrender: %s\n", e.message);
        return e.status == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB;
    }
    if (!rep.sampled)
        return 0;
    say("classify    range %g:%g%s%s, peak extinction %g (from %zu samples of %d x %d "
        "rays, %.1f ms)\n",
        (double)rep.range[0], (double)rep.range[1], d->log_scale ? " log" : "",
        rep.is_signed ? " signed" : "", (double)rep.a_max, rep.samples, RBF_PHI_RAYS,
        RBF_PHI_RAYS, now_ms() - t0);
    for (f = 0; rep.per_field && f < (int)l->num_fields; ++f)
        say("            field %d (%s): range %g:%g\n", f,
            l->field_names[f][0] ? l->field_names[f] : "-", (double)d->field_ranges[f][0],
            (double)d->field_ranges[f][1]);
    return 0;
}
