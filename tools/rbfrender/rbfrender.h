/* rbfrender internals shared by its files (not a library API):
 *   rbfrender.c             main: the description's layers, the particles, the
 *                           scene, then one of the two renders below
 *   rbfrender_args.c        the command line: --help, the option table, parsing
 *   rbfrender_checks.c      refusals before the work (outputs, trajectory options,
 *                           render values, camera)
 *   rbfrender_load.c        the particles and a file's first picture (HDF5
 *                           Density, molecule defaults, CPK fields, classification)
 *   rbfrender_frames.c      --frames N renders of one scene, timings, the image
 *   rbfrender_trajectory.c  --all-frames: every frame of a file to numbered images
 *   rbfrender_image.c       writing an image with its overlays
 *   rbfrender_report.c      what rbfrender prints (say, timings, the scene)
 *   projection_image.c      --mode projection's image
 * Exit codes: 0 ok, EXIT_LIB (1) library or I/O error, EXIT_USAGE (2) bad
 * options or scene file. */
#ifndef RBFRENDER_H
#define RBFRENDER_H

#include <stddef.h>
#include <stdio.h>

#include "analysis_options.h"
#include "exit_codes.h"
#include "particle_file.h"
#include "rbfvol.h"
#include "scene_file.h"
#include "scenes.h"

typedef struct options {
    rbft_desc d;            /* items given on the command line (set bits) */
    const char *scene_file; /* --scene-file */
    const char *save_scene; /* --save-scene */
    const char *write_raw;  /* --write-raw */
    int frames;             /* --frames, 0 = not given */
    double orbit[4];        /* --azimuth --elevation --roll (degrees), --zoom */
    int demo, quiet;
    int range_auto;         /* --range auto */
    int all_frames;         /* --all-frames: every frame of the file */
    const char *mp4;        /* --mp4 PATH */
    int fps;                /* --fps */
    const char *view;       /* --view: the fitted view (NULL: iso) */
    int no_light, no_spheres; /* --no-light, --no-spheres: no molecular defaults */
    char default_spheres[32]; /* the default --spheres argument */
    /* analysis options (analysis_options.c), applied to the final parameters */
    const char *analysis_name[32], *analysis_arg[32];
    int num_analysis;
} options;

/* rbfrender_args.c */
/* Parses argv into o (initialised by the caller); --help and --list-params
 * print and exit. Returns 0 or EXIT_USAGE. */
int parse_args(int argc, char **argv, options *o);
/* "rbfrender: " fmt (with a and b) and the --help hint on stderr; EXIT_USAGE. */
int usage_error(const char *fmt, const char *a, const char *b);

/* rbfrender_checks.c: each returns 0 or an exit code, with its message. */
int check_outputs(const options *o, const rbft_desc *d);
int check_trajectory_options(const options *o, const rbft_desc *d);
int check_render_options(const options *o, const rbft_desc *d, const rbft_particles *p);
int check_camera(const rbf_camera *c);

/* rbfrender_load.c */
void molecular_defaults(options *o, const rbft_desc *d);
int cpk_fields(const options *o, rbft_desc *d, rbft_particles *p);
int load_particles(rbft_desc *d, rbft_particles *p);
int classify(const options *o, const rbft_desc *file_d, const rbft_particles *l,
             const rbft_preset *preset, rbft_desc *d);

/* rbfrender_frames.c: o->frames renders of scene (at least one), the timings
 * and the image d->output. Returns 0 or an exit code. */
int render_frames(const options *o, rbft_desc *d, const rbft_particles *l,
                  const rbf_scene *scene);
/* rbfrender_trajectory.c */
int render_trajectory(const options *o, const rbft_desc *d, rbft_analysis *a);

/* rbfrender_image.c: the framebuffer to path, with the overlays d asks for. */
rbft_status write_image(const rbft_desc *d, const rbft_particles *p, const rbf_framebuffer *fb,
                        const char *path, rbft_error *e);

/* rbfrender_report.c */
void say_set_quiet(int quiet); /* --quiet: nothing on stdout; errors still go to stderr */
void say(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
void warn_missed_target(float target, double predicted, const char *frame);
int lib_error(const char *what, rbf_status st); /* the message; EXIT_LIB */
double now_ms(void);
int cmp_double(const void *a, const void *b);
double median(double *v, size_t n); /* sorts v */
void print_scene(const rbft_desc *d, const rbft_particles *p, const rbf_scene_info *info);
void print_params(const rbft_desc *d);

#endif
