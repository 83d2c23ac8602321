/* rbfrender-mpi's command line: rbfrender's options for a single-frame volume
 * render, spelt and checked as rbfrender does (the library's table for the
 * numeric render parameters, the tools' read options and names); the options
 * that cannot work over ranks are refused by name, with the reason. */
#define _POSIX_C_SOURCE 200809L
#include "rbfrender_mpi.h"

#include <stdio.h>
#include <string.h>

#include "analysis_options.h"
#include "cli_parse.h"
#include "param_options.h"
#include "particle_file.h"
#include "rbfvol.h"
#include "scene_layers.h"

#define NOT_MINE (-2) /* an option group's answer for a name it does not take */

static int this_rank; /* messages: rank 0 only */

/* Messages come from rank 0 only when every rank would print the same one. */
static int usage_error(const char *fmt, const char *a)
{
    if (this_rank == 0) {
        fprintf(stderr, "rbfrender-mpi: ");
        fprintf(stderr, fmt, a);
        fprintf(stderr, "\nTry 'rbfrender-mpi --help'.\n");
    }
    return EXIT_USAGE;
}

/* rbfrender's options that cannot work here, and why. */
static const struct {
    const char *name, *why;
} refused[] = {
    {"target-error", "its pilot renders would plan per rank; plan once with rbfrender and pass "
                     "--sigma, --dt, --alpha-ext and --exp"},
    {"adaptive-steps", "adaptive steps are not implemented by the brick renderer"},
    {"all-frames", "trajectories are not implemented in rbfrender-mpi"},
    {"frame-range", "trajectories are not implemented in rbfrender-mpi"},
    {"mp4", "trajectories are not implemented in rbfrender-mpi"},
    {"frames", "repeated frames (timings) are rbfrender's"},
    {"reference", "the double-precision reference is single-process (rbfrender --reference)"},
    {"mode", "projection mode is not implemented in rbfrender-mpi (volume only)"},
    {"projection-scale", "projection mode is not implemented in rbfrender-mpi"},
    {"scene-file", "scene files are not read by rbfrender-mpi"},
    {"save-scene", "scene files are not written by rbfrender-mpi"},
    {"write-raw", "use rbfrender --write-raw"},
    {"legend", "the legend is not drawn by rbfrender-mpi"},
    {"demo", "the demo is rbfrender's"},
    {"amplitude-tolerance", "not carried over to rbfrender-mpi"},
    {"spheres", "balls are not carried over to rbfrender-mpi"},
    {"light", "lighting is not carried over to rbfrender-mpi"},
    {"color-by", "colour by attribute is not carried over to rbfrender-mpi"},
};

static void usage(void)
{
    printf("usage: mpirun -np N rbfrender-mpi [options] -o IMAGE\n"
           "rbfrender's volume render of one frame, spread over the ranks of an MPI job;\n"
           "the same options give the same image (docs/distributed.md).\n"
           "  --file PATH | --scene NAME --n N --seed S   the particles (each rank reads its slice\n"
           "             of a .rbfp, .npy or HDF5 file; rank 0 reads other formats)\n"
           "%s"
           "  --projection --eye --look-at --up --fovy --ortho-height --view\n"
           "  --azimuth --elevation --roll --zoom       the camera, as rbfrender\n"
           "  --colormap LIST --tf LIST --range LO:HI|auto --log   classification\n"
           "  --isa I --exp M --kernel K --background R,G,B,A --bvh-quality Q --leaf-size N\n"
           "  --no-light --no-spheres   (required for molecular files: rbfrender's balls\n"
           "                            and lighting are not carried over)\n"
           "  --quiet   -o, --output PATH (.png | .exr | .pfm | .raw)\n"
           "  --verbose   each rank says which particles it read (stderr)\n",
           rbft_read_options_help());
    printf("Numeric render parameters (the library's ranges):\n");
    rbft_param_options_help(stdout, NULL);
    printf("Refused (the message says why):");
    for (size_t i = 0; i < sizeof refused / sizeof refused[0]; ++i)
        printf(" --%s", refused[i].name);
    printf("\nExit status: 0 ok, 1 library or I/O error, 2 bad options (on every rank).\n");
}

/* The particles: --file, --format, --scene, --n, --seed. */
static int source_option(rbft_desc *d, const char *name, const char *arg)
{
    rbft_error e;
    if (strcmp(name, "file") == 0) {
        if (strlen(arg) >= sizeof d->file)
            return usage_error("--file: path too long: '%s'", arg);
        strcpy(d->file, arg);
        d->source = RBFT_SOURCE_FILE;
        rbft_set_add(&d->set, RBFT_SET_SOURCE);
    } else if (strcmp(name, "format") == 0) {
        if (rbft_format_check(arg, &e) != RBFT_OK || strlen(arg) >= sizeof d->format)
            return usage_error("unknown --format '%s'", arg);
        strcpy(d->format, arg);
        rbft_set_add(&d->set, RBFT_SET_FORMAT);
    } else if (strcmp(name, "scene") == 0) {
        if (rbft_scene_from_name(arg, &d->generator, &e) != RBFT_OK)
            return usage_error("%s", e.message);
        d->source = RBFT_SOURCE_GENERATOR;
        rbft_set_add(&d->set, RBFT_SET_SOURCE);
    } else if (strcmp(name, "n") == 0 || strcmp(name, "seed") == 0) {
        if (!rbft_parse_count(arg, name[0] == 'n' ? &d->n : &d->seed))
            return usage_error("bad value '%s'", arg);
        rbft_set_add(&d->set, name[0] == 'n' ? RBFT_SET_N : RBFT_SET_SEED);
    } else {
        return NOT_MINE;
    }
    return 0;
}

/* The camera: --projection --eye --look-at --up --fovy --ortho-height --view,
 * and the orbit --azimuth --elevation --roll --zoom. */
static int camera_option(rbfrm_options *o, const char *name, const char *arg)
{
    rbft_desc *d = &o->d;
    rbft_error e;
    double v[3];
    if (strcmp(name, "projection") == 0) {
        if (rbft_projection_from_name(arg, &d->camera.projection, &e) != RBFT_OK)
            return usage_error("%s", e.message);
        rbft_set_add(&d->set, RBFT_SET_PROJECTION);
    } else if (strcmp(name, "eye") == 0 || strcmp(name, "look-at") == 0 ||
               strcmp(name, "up") == 0) {
        double *dst = name[0] == 'e' ? d->camera.eye : name[0] == 'l' ? d->camera.look_at
                                                                      : d->camera.up;
        if (!rbft_parse_vec(arg, 3, v))
            return usage_error("camera vectors need X,Y,Z, got '%s'", arg);
        memcpy(dst, v, 3 * sizeof *v);
        rbft_set_add(&d->set, name[0] == 'e' ? RBFT_SET_EYE
                              : name[0] == 'l' ? RBFT_SET_LOOK_AT : RBFT_SET_UP);
    } else if (strcmp(name, "fovy") == 0) {
        if (!rbft_parse_double(arg, &d->camera.fovy_degrees))
            return usage_error("bad value '%s' for --fovy", arg);
        rbft_set_add(&d->set, RBFT_SET_FOVY);
    } else if (strcmp(name, "ortho-height") == 0) {
        if (!rbft_parse_double(arg, &d->camera.height))
            return usage_error("bad value '%s' for --ortho-height", arg);
        rbft_set_add(&d->set, RBFT_SET_ORTHO_HEIGHT);
    } else if (strcmp(name, "view") == 0) {
        rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
        if (rbf_camera_fit_view(arg, NULL, &spec) != RBF_OK)
            return usage_error("--view: %s", rbf_last_error());
        o->view = arg;
    } else if (strcmp(name, "azimuth") == 0 || strcmp(name, "elevation") == 0 ||
               strcmp(name, "roll") == 0 || strcmp(name, "zoom") == 0) {
        int i = name[0] == 'a' ? 0 : name[0] == 'e' ? 1 : name[0] == 'r' ? 2 : 3;
        if (!rbft_parse_double(arg, &o->orbit[i]) || (i == 3 && !(o->orbit[3] >= 1e-6)))
            return usage_error("bad camera orbit value '%s'", arg);
    } else {
        return NOT_MINE;
    }
    return 0;
}

/* Classification: --colormap (--tf), --range LO:HI | auto, --log. */
static int classify_option(rbfrm_options *o, const char *name, const char *arg)
{
    rbft_desc *d = &o->d;
    if (strcmp(name, "colormap") == 0 || strcmp(name, "tf") == 0) {
        if (strlen(arg) >= sizeof d->colormap)
            return usage_error("--colormap too long: '%s'", arg);
        strcpy(d->colormap, arg);
        rbft_set_add(&d->set, RBFT_SET_COLORMAP);
    } else if (strcmp(name, "range") == 0) {
        char buf[128];
        const char *colon = strchr(arg, ':');
        if (strcmp(arg, "auto") == 0) {
            o->range_auto = 1;
            rbft_set_remove(&d->set, RBFT_SET_RANGE);
            return 0;
        }
        if (!colon || (size_t)(colon - arg) >= sizeof buf)
            return usage_error("--range needs LO:HI or auto, got '%s'", arg);
        memcpy(buf, arg, (size_t)(colon - arg));
        buf[colon - arg] = '\0';
        if (!rbft_parse_float(buf, &d->range[0]) || !rbft_parse_float(colon + 1, &d->range[1]) ||
            !(d->range[0] < d->range[1]))
            return usage_error("--range needs LO:HI (finite, LO < HI) or auto, got '%s'", arg);
        o->range_auto = 0;
        rbft_set_add(&d->set, RBFT_SET_RANGE);
    } else if (strcmp(name, "log") == 0) {
        d->log_scale = 1;
        rbft_set_add(&d->set, RBFT_SET_LOG);
    } else {
        return NOT_MINE;
    }
    return 0;
}

/* The renderer's named settings and the BVH: --isa --exp --kernel --background
 * --bvh-quality --leaf-size. */
static int render_option(rbft_desc *d, const char *name, const char *arg)
{
    rbft_error e;
    double v[4];
    if (strcmp(name, "isa") == 0) {
        if (rbf_isa_from_name(arg, &d->params.isa) != RBF_OK)
            return usage_error("unknown --isa '%s'", arg);
        rbft_set_add(&d->set, RBFT_SET_ISA);
    } else if (strcmp(name, "exp") == 0) {
        if (rbft_exp_mode_from_name(arg, &d->params.exp_mode, &e) != RBFT_OK)
            return usage_error("%s", e.message);
        rbft_set_add(&d->set, RBFT_SET_EXP);
    } else if (strcmp(name, "kernel") == 0) {
        if (rbf_kernel_from_name(arg, &d->params.kernel) != RBF_OK)
            return usage_error("unknown --kernel '%s'", arg);
        rbft_set_add(&d->set, RBFT_SET_KERNEL);
    } else if (strcmp(name, "background") == 0) {
        if (!rbft_parse_vec(arg, 4, v))
            return usage_error("--background needs R,G,B,A, got '%s'", arg);
        for (int k = 0; k < 4; ++k)
            d->params.background[k] = (float)v[k];
        rbft_set_add(&d->set, RBFT_SET_BACKGROUND);
    } else if (strcmp(name, "bvh-quality") == 0) {
        if (rbft_bvh_quality_from_name(arg, &d->bvh_quality, &e) != RBFT_OK)
            return usage_error("%s", e.message);
        rbft_set_add(&d->set, RBFT_SET_BVH_QUALITY);
    } else if (strcmp(name, "leaf-size") == 0) {
        if (!rbft_parse_int(arg, 1, 32, &d->leaf_size))
            return usage_error("--leaf-size needs 1..32, got '%s'", arg);
        rbft_set_add(&d->set, RBFT_SET_LEAF_SIZE);
    } else {
        return NOT_MINE;
    }
    return 0;
}

/* One option; returns 0 or EXIT_USAGE. */
static int apply_option(rbfrm_options *o, const char *name, const char *arg)
{
    rbft_desc *d = &o->d;
    rbft_error e;
    int n, k, rc;
    const rbft_param_option *po = rbft_param_options(&n);
    char opt[80];
    snprintf(opt, sizeof opt, "--%s", name);
    for (k = 0; k < n; ++k) /* numbers: the library's row checks them */
        if (strcmp(po[k].option, opt) == 0) {
            if (rbft_parse_param(&d->params, po[k].key, opt, arg, &e) != RBFT_OK)
                return usage_error("%s", e.message);
            rbft_set_add(&d->set, po[k].bit);
            return 0;
        }
    if ((rc = source_option(d, name, arg)) != NOT_MINE ||
        (rc = camera_option(o, name, arg)) != NOT_MINE ||
        (rc = classify_option(o, name, arg)) != NOT_MINE ||
        (rc = render_option(d, name, arg)) != NOT_MINE)
        return rc;
    if (strcmp(name, "output") == 0) {
        if (strlen(arg) >= sizeof d->output)
            return usage_error("-o: path too long: '%s'", arg);
        strcpy(d->output, arg);
        rbft_set_add(&d->set, RBFT_SET_OUTPUT);
    } else if (strcmp(name, "no-light") == 0) {
        o->no_light = 1;
    } else if (strcmp(name, "no-spheres") == 0) {
        o->no_spheres = 1;
    } else if (strcmp(name, "quiet") == 0) {
        o->quiet = 1;
    } else if (strcmp(name, "verbose") == 0) {
        o->verbose = 1;
    } else if (rbft_read_option_arity(name) >= 0) {
        if (rbft_desc_read_option(d, name, arg, &e) != RBFT_OK)
            return usage_error("%s", e.message);
    } else {
        return usage_error("unknown option '--%s'", name);
    }
    return 0;
}

static int takes_no_value(const char *name)
{
    static const char *const flags[] = {"log",   "no-light", "no-spheres",
                                        "quiet", "verbose",  "help"};
    for (size_t i = 0; i < sizeof flags / sizeof flags[0]; ++i)
        if (strcmp(name, flags[i]) == 0)
            return 1;
    return rbft_read_option_arity(name) == 0;
}

/* 1 (message printed) if name is one of rbfrender's options that rbfrender-mpi
 * refuses: the list above, and rbfrender's analysis options (--fields,
 * --sphere-color, ...) that are not numeric render parameters. */
static int is_refused(const char *name)
{
    int has_arg, n, j, numeric = 0;
    const rbft_param_option *po = rbft_param_options(&n);
    for (size_t k = 0; k < sizeof refused / sizeof refused[0]; ++k)
        if (strcmp(name, refused[k].name) == 0) {
            if (this_rank == 0)
                fprintf(stderr, "rbfrender-mpi: --%s is refused in parallel: %s\n", name,
                        refused[k].why);
            return 1;
        }
    for (j = 0; j < n; ++j)
        numeric |= strcmp(po[j].option + 2, name) == 0;
    if (!numeric && rbft_analysis_is_option(name, &has_arg)) {
        if (this_rank == 0)
            fprintf(stderr, "rbfrender-mpi: --%s is refused in parallel: rbfrender's "
                            "analysis options are not carried over to rbfrender-mpi\n",
                    name);
        return 1;
    }
    return 0;
}

int rbfrm_parse_args(int argc, char **argv, int rank, rbfrm_options *o)
{
    int i;
    this_rank = rank;
    memset(o, 0, sizeof *o);
    rbft_desc_init(&o->d);
    o->orbit[3] = 1.0;
    for (i = 1; i < argc; ++i) {
        char name[64];
        const char *arg = argv[i], *val = NULL, *eq;
        size_t k;
        if (strcmp(arg, "-o") == 0)
            arg = "--output";
        else if (strcmp(arg, "-h") == 0)
            arg = "--help";
        if (strncmp(arg, "--", 2) != 0 || !arg[2] || strlen(arg) >= sizeof name + 2)
            return usage_error("unexpected argument '%s'", arg);
        eq = strchr(arg + 2, '=');
        k = eq ? (size_t)(eq - arg - 2) : strlen(arg + 2);
        if (k >= sizeof name)
            return usage_error("unexpected argument '%s'", arg);
        memcpy(name, arg + 2, k);
        name[k] = '\0';
        if (eq)
            val = eq + 1;
        if (is_refused(name))
            return EXIT_USAGE;
        if (strcmp(name, "help") == 0) {
            if (this_rank == 0)
                usage();
            return -1;
        }
        if (!takes_no_value(name) && !val) {
            if (i + 1 >= argc)
                return usage_error("option '%s' needs a value", arg);
            val = argv[++i];
        }
        if (apply_option(o, name, val))
            return EXIT_USAGE;
    }
    return 0;
}
