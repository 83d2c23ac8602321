/* rbfrender-mpi: rbfrender's single-frame volume render of a particle file (or
 * a built-in scene) over the ranks of an MPI job (docs/distributed.md, "The
 * command line"). `mpirun -np N rbfrender-mpi --file F ... -o out.png`.
 *
 * Rank 0 reads the whole file through the tools' loader (any format it reads),
 * chooses the camera (the library's fit, rbft_desc_preset) and the transfer
 * functions (rbft_classify_from_data) exactly as rbfrender does, broadcasts
 * them and scatters contiguous slices of the particles; rbf_mpi_decompose
 * redistributes them into bricks, rbf_mpi_render composites the image on rank
 * 0, which writes it through rbfvol_image (all or nothing). Options that would
 * differ per rank or that this program does not carry over are refused by name.
 * Every stage ends with an agreement (MPI_Allreduce of the exit code), so a
 * failure on any rank makes every rank exit non-zero; rank 0 prints the
 * message (other ranks print theirs too when the failure was their own).
 * Exit codes as rbfrender: 0 ok, 1 library or I/O error, 2 bad options. */
#define _POSIX_C_SOURCE 200809L

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mpi.h>

#include "analysis_options.h"
#include "camera_orbit.h"
#include "cli_parse.h"
#include "param_options.h"
#include "particle_file.h"
#include "paths.h"
#include "rbfvol.h"
#include "rbfvol_image.h"
#include "rbfvol_mpi.h"
#include "scene_layers.h"
#include "scenes.h"
#include "tfn_from_data.h"

#define EXIT_LIB 1
#define EXIT_USAGE 2
#define DEFAULT_SIZE 1024 /* rbfrender's default image side */

typedef struct options {
    rbft_desc d;       /* items given on the command line (set bits) */
    double orbit[4];   /* --azimuth --elevation --roll, --zoom */
    const char *view;  /* --view */
    int range_auto, quiet, no_light, no_spheres;
} options;

static int rank;

/* Messages come from rank 0 only when every rank would print the same one. */
static int usage_error(const char *fmt, const char *a)
{
    if (rank == 0) {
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
           "  --file PATH | --scene NAME --n N --seed S   the particles (rank 0 reads them)\n"
           "%s"
           "  --projection --eye --look-at --up --fovy --ortho-height --view\n"
           "  --azimuth --elevation --roll --zoom       the camera, as rbfrender\n"
           "  --colormap LIST --tf LIST --range LO:HI|auto --log   classification\n"
           "  --isa I --exp M --kernel K --background R,G,B,A --bvh-quality Q --leaf-size N\n"
           "  --no-light --no-spheres   (required for molecular files: rbfrender's balls\n"
           "                            and lighting are not carried over)\n"
           "  --quiet   -o, --output PATH (.png | .exr | .pfm | .raw)\n",
           rbft_read_options_help());
    printf("Numeric render parameters (the library's ranges):\n");
    rbft_param_options_help(stdout);
    printf("Refused (the message says why):");
    for (size_t i = 0; i < sizeof refused / sizeof refused[0]; ++i)
        printf(" --%s", refused[i].name);
    printf("\nExit status: 0 ok, 1 library or I/O error, 2 bad options (on every rank).\n");
}

/* One option; returns 0 or EXIT_USAGE. */
static int apply_option(options *o, const char *name, const char *arg)
{
    rbft_desc *d = &o->d;
    rbft_error e;
    double v[4];
    int n, k;
    const rbft_param_option *po = rbft_param_options(&n);
    char opt[80];
    snprintf(opt, sizeof opt, "--%s", name);
    for (k = 0; k < n; ++k)
        if (strcmp(po[k].option, opt) == 0) {
            if (rbft_parse_param(&d->params, po[k].key, opt, arg, &e) != RBFT_OK)
                return usage_error("%s", e.message);
            rbft_set_add(&d->set, po[k].bit);
            return 0;
        }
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
    } else if (strcmp(name, "projection") == 0) {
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
    } else if (strcmp(name, "colormap") == 0 || strcmp(name, "tf") == 0) {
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
    } else if (strcmp(name, "isa") == 0) {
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
        for (k = 0; k < 4; ++k)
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
    } else if (strcmp(name, "output") == 0) {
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
    static const char *const flags[] = {"log", "no-light", "no-spheres", "quiet", "help"};
    for (size_t i = 0; i < sizeof flags / sizeof flags[0]; ++i)
        if (strcmp(name, flags[i]) == 0)
            return 1;
    return rbft_read_option_arity(name) == 0;
}

static int parse_args(int argc, char **argv, options *o)
{
    int i;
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
        for (k = 0; k < sizeof refused / sizeof refused[0]; ++k)
            if (strcmp(name, refused[k].name) == 0) {
                if (rank == 0)
                    fprintf(stderr, "rbfrender-mpi: --%s is refused in parallel: %s\n", name,
                            refused[k].why);
                return EXIT_USAGE;
            }
        { /* the rest of rbfrender's analysis options (--fields, --sphere-color, ...) */
            int has_arg, n, j, numeric = 0;
            const rbft_param_option *po = rbft_param_options(&n);
            for (j = 0; j < n; ++j)
                numeric |= strcmp(po[j].option + 2, name) == 0;
            if (!numeric && rbft_analysis_is_option(name, &has_arg)) {
                if (rank == 0)
                    fprintf(stderr, "rbfrender-mpi: --%s is refused in parallel: rbfrender's "
                                    "analysis options are not carried over to rbfrender-mpi\n",
                            name);
                return EXIT_USAGE;
            }
        }
        if (strcmp(name, "help") == 0) {
            if (rank == 0)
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

/* The worst exit code over the ranks: every rank stops together. */
static int agree(int rc)
{
    int worst = rc;
    MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return worst;
}

static int fail(const char *msg, int rc)
{
    fprintf(stderr, "rbfrender-mpi: rank %d: %s\n", rank, msg);
    return rc;
}

/* What rank 0 decided, broadcast as one block so every rank renders with the
 * same parameters (rbf_mpi_render checks it again by hashing). */
typedef struct shared {
    rbf_camera camera;
    rbf_render_params params; /* pointers NULL: no analysis features here */
    rbf_bvh_quality bvh_quality;
    int leaf_size, num_tfns, tfn_points[RBFT_MAX_FIELDS];
    unsigned long long n;
    uint32_t num_fields;
    int has_radii, has_values, has_fields;
    float radius, value;
} shared;

/* rbfrender's HDF5 rule: a snapshot read without --value-mode takes its Density
 * when it has one (a constant value shows no contrast). */
static rbft_status load(rbft_desc *d, rbft_particles *p, rbft_error *e)
{
    rbf_read_options ro = rbft_desc_read_options(d);
    if (d->source == RBFT_SOURCE_GENERATOR)
        return rbft_scene_generate(d->generator, d->n, d->seed, p, e);
    if (!rbft_set_has(d->set, RBFT_SET_VALUE_MODE) &&
        (strcmp(d->format, "hdf5") == 0 ||
         (strcmp(d->format, "auto") == 0 && rbf_format_from_path(d->file) == RBF_FORMAT_HDF5))) {
        rbf_read_options dens = ro;
        dens.value_mode = RBF_VALUE_DENSITY;
        if (rbft_load_particles(d->file, d->format, &dens, p, e) == RBFT_OK)
            return RBFT_OK;
    }
    return rbft_load_particles(d->file, d->format, &ro, p, e);
}

/* Rank 0: read, fit the camera, classify, exactly as rbfrender. */
static int prepare(options *o, rbft_desc *d, rbft_particles *l)
{
    const rbft_desc *layers[1];
    rbft_preset preset;
    rbft_classify_request req;
    rbft_classify_report rep;
    rbft_error e;
    size_t outliers = 0;
    const char *src;
    rbft_desc none; /* no scene file: its layer is empty, as in rbfrender */
    rbft_desc_init(&none);
    layers[0] = &o->d;
    rbft_desc_stack(d, layers, 1);
    if (d->output[0] && rbft_check_image_output(d->output, "-o", &e) != RBFT_OK)
        return fail(e.message, e.status == RBFT_ERR_IO ? EXIT_LIB : EXIT_USAGE);
    if (!d->output[0])
        return fail("no output image: give -o PATH", EXIT_USAGE);
    if (rbft_desc_molecular(d) && !(o->no_light && o->no_spheres))
        return fail("a molecular file gets balls and lighting in rbfrender, which rbfrender-mpi "
                    "does not carry over: give --no-spheres --no-light (to both programs)",
                    EXIT_USAGE);
    if (load(d, l, &e) != RBFT_OK)
        return fail(e.message, e.status == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB);
    src = d->source == RBFT_SOURCE_FILE ? d->file : "scene";
    if (rbft_particles_check(l, src, &e) != RBFT_OK)
        return fail(e.message, EXIT_LIB);
    if (l->attribute) { /* read for --color-by only, which is refused */
        free(l->attribute);
        l->attribute = NULL;
    }
    if (rbft_desc_preset(d, l, o->view, rbft_desc_aspect(d, DEFAULT_SIZE), &preset, &outliers,
                         &e) != RBFT_OK)
        return fail(e.message, EXIT_LIB);
    rbft_desc_on_preset(d, &preset, DEFAULT_SIZE, DEFAULT_SIZE, layers, 1, d);
    if ((o->orbit[0] != 0.0 || o->orbit[1] != 0.0 || o->orbit[2] != 0.0 || o->orbit[3] != 1.0) &&
        !rbft_camera_orbit(&d->camera, o->orbit[0], o->orbit[1], o->orbit[2], o->orbit[3]))
        return fail("cannot orbit: the camera eye equals its look-at point", EXIT_USAGE);
    if (rbft_particles_check_kappa(l, d->params.kappa, src, &e) != RBFT_OK)
        return fail(e.message, EXIT_LIB);
    req.given = o->d.set;
    req.range_auto = o->range_auto;
    if (rbft_classify_from_data(&req, none.set, &preset, l, d, &rep, &e) != RBFT_OK)
        return fail(e.message, e.status == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB);
    if ((uint32_t)d->tfns.count != l->num_fields)
        return fail("the transfer functions do not match the fields", EXIT_USAGE);
    if (!o->quiet && rep.sampled)
        printf("classify    range %g:%g\n", (double)rep.range[0], (double)rep.range[1]);
    return 0;
}

/* Slice [begin, end) of rank r among size ranks of n particles. */
static size_t slice_begin(unsigned long long n, int r, int size)
{
    return (size_t)(n / (unsigned long long)size * (unsigned long long)r +
                    (unsigned long long)(r < (int)(n % (unsigned long long)size)
                                             ? r : (int)(n % (unsigned long long)size)));
}

/* Scatters `per` items of `type` per particle of `all` (rank 0) into `mine`. */
static int scatter(const void *all, int per, MPI_Datatype type, void *mine, unsigned long long n,
                   int size)
{
    int *counts = NULL, *displs = NULL, r, rc = MPI_SUCCESS;
    if (rank == 0) {
        counts = (int *)malloc((size_t)size * sizeof *counts);
        displs = (int *)malloc((size_t)size * sizeof *displs);
        if (!counts || !displs) {
            free(counts);
            free(displs);
            return 0;
        }
        for (r = 0; r < size; ++r) {
            displs[r] = (int)(slice_begin(n, r, size) * (size_t)per);
            counts[r] = (int)((slice_begin(n, r + 1, size) - slice_begin(n, r, size)) *
                              (size_t)per);
        }
    }
    {
        int mine_count = (int)((slice_begin(n, rank + 1, size) - slice_begin(n, rank, size)) *
                               (size_t)per);
        rc = MPI_Scatterv(all, counts, displs, type, mine, mine_count, type, 0,
                          MPI_COMM_WORLD);
    }
    free(counts);
    free(displs);
    return rc == MPI_SUCCESS;
}

int main(int argc, char **argv)
{
    options o;
    rbft_desc d;
    rbft_particles l;
    shared s;
    rbf_tfn_point *points = NULL;
    rbf_tfn tfns[RBFT_MAX_FIELDS];
    float *xyz_f = NULL, *radii = NULL, *values = NULL;
    double *xyz = NULL;
    uint32_t *fields = NULL;
    rbf_scene *scene = NULL;
    rbf_mpi_domain *domain = NULL;
    rbf_framebuffer *fb = NULL;
    rbf_mpi_stats stats;
    int size, rc = 0, k, total_points = 0;
    size_t mine = 0, i;

    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    memset(&o, 0, sizeof o);
    memset(&l, 0, sizeof l);
    memset(&s, 0, sizeof s);
    rbft_desc_init(&o.d);
    rbft_desc_init(&d);
    o.orbit[3] = 1.0;
    rc = agree(parse_args(argc, argv, &o)); /* the same argv on every rank */
    if (rc) {
        MPI_Finalize();
        return rc < 0 ? 0 : rc;
    }

    /* Rank 0 reads and decides; the others wait for the verdict. */
    if (rank == 0)
        rc = prepare(&o, &d, &l);
    rc = agree(rc);
    if (rc)
        goto out;
    if (rank == 0) {
        s.camera = d.camera;
        s.params = d.params;
        s.params.sphere_colors = NULL;
        s.params.attribute_colormap = NULL;
        s.bvh_quality = d.bvh_quality;
        s.leaf_size = rbft_set_has(d.set, RBFT_SET_LEAF_SIZE) ? d.leaf_size : 0;
        s.num_tfns = rbft_tfns_view(&d.tfns, tfns);
        for (k = 0; k < s.num_tfns; ++k)
            s.tfn_points[k] = tfns[k].num_points;
        s.n = l.n;
        s.num_fields = l.num_fields;
        s.has_radii = l.radii != NULL;
        s.has_values = l.values != NULL;
        s.has_fields = l.fields != NULL;
        s.radius = l.radius;
        s.value = l.value;
    }
    MPI_Bcast(&s, (int)sizeof s, MPI_BYTE, 0, MPI_COMM_WORLD);
    for (k = 0; k < s.num_tfns; ++k)
        total_points += s.tfn_points[k];
    points = (rbf_tfn_point *)malloc((size_t)total_points * sizeof *points);
    if (points && rank == 0)
        for (k = 0, total_points = 0; k < s.num_tfns; total_points += tfns[k++].num_points)
            memcpy(points + total_points, tfns[k].points,
                   (size_t)tfns[k].num_points * sizeof *points);
    rc = agree(points ? 0 : fail("out of memory for the transfer functions", EXIT_LIB));
    if (rc)
        goto out;
    MPI_Bcast(points, (int)((size_t)total_points * sizeof *points), MPI_BYTE, 0, MPI_COMM_WORLD);
    for (k = 0, total_points = 0; k < s.num_tfns; total_points += s.tfn_points[k++]) {
        tfns[k].points = points + total_points;
        tfns[k].num_points = s.tfn_points[k];
    }

    /* Contiguous slices; MPI counts are ints, so a slice is limited to 2^31 / 3. */
    if (s.n / (unsigned long long)size + 1 > (unsigned long long)INT_MAX / 3) {
        rc = fail("too many particles per rank for MPI_Scatterv's int counts: use more ranks",
                  EXIT_LIB);
        goto out;
    }
    mine = slice_begin(s.n, rank + 1, size) - slice_begin(s.n, rank, size);
    xyz_f = (float *)malloc((3 * mine + 1) * sizeof *xyz_f);
    xyz = (double *)malloc((3 * mine + 1) * sizeof *xyz);
    radii = s.has_radii ? (float *)malloc((mine + 1) * sizeof *radii) : NULL;
    values = s.has_values ? (float *)malloc((mine + 1) * sizeof *values) : NULL;
    fields = s.has_fields ? (uint32_t *)malloc((mine + 1) * sizeof *fields) : NULL;
    rc = agree(!xyz_f || !xyz || (s.has_radii && !radii) || (s.has_values && !values) ||
                       (s.has_fields && !fields)
                   ? fail("out of memory for the particle slice", EXIT_LIB)
                   : 0);
    if (rc)
        goto out;
    if (!scatter(l.xyz, 3, MPI_FLOAT, xyz_f, s.n, size) ||
        (s.has_radii && !scatter(l.radii, 1, MPI_FLOAT, radii, s.n, size)) ||
        (s.has_values && !scatter(l.values, 1, MPI_FLOAT, values, s.n, size)) ||
        (s.has_fields && !scatter(l.fields, 1, MPI_UINT32_T, fields, s.n, size)))
        rc = fail("scattering the particles failed", EXIT_LIB);
    rc = agree(rc);
    if (rc)
        goto out;
    rbft_particles_free(&l); /* rank 0 drops the whole file before the decomposition */
    for (i = 0; i < 3 * mine; ++i)
        xyz[i] = xyz_f[i];
    free(xyz_f);
    xyz_f = NULL;

    {
        rbf_mpi_particles mp = rbf_mpi_particles_default();
        rbf_mpi_decompose_options dopt = rbf_mpi_decompose_options_default();
        rbf_status st;
        mp.n = mine;
        mp.xyz = xyz;
        mp.radii = radii;
        mp.radius = s.radius;
        mp.values = values;
        mp.value = s.value;
        mp.field_ids = fields;
        mp.num_fields = s.num_fields;
        dopt.sigma = s.params.sigma;
        dopt.bvh_quality = s.bvh_quality;
        if (s.leaf_size)
            dopt.max_leaf_size = s.leaf_size;
        st = rbf_mpi_decompose(MPI_COMM_WORLD, &mp, &dopt, &scene, &domain);
        if (st != RBF_OK) { /* every rank has the same status and message */
            if (rank == 0)
                fprintf(stderr, "rbfrender-mpi: decomposition failed: %s\n", rbf_last_error());
            rc = EXIT_LIB;
            goto out;
        }
        free(xyz);
        xyz = NULL;
        if (rank == 0 && rbf_framebuffer_create(s.params.width, s.params.height, &fb) != RBF_OK)
            rc = fail(rbf_last_error(), EXIT_LIB);
        rc = agree(rc);
        if (rc)
            goto out;
        st = rbf_mpi_render(MPI_COMM_WORLD, domain, scene, &s.camera, tfns, s.num_tfns,
                            &s.params, RBF_COMPOSITE_REDUCE, 0, fb, &stats);
        if (st != RBF_OK) {
            if (rank == 0)
                fprintf(stderr, "rbfrender-mpi: rbf_mpi_render failed: %s\n", rbf_last_error());
            rc = EXIT_LIB;
            goto out;
        }
    }
    if (rank == 0) {
        rbf_image_options io = rbf_image_options_default();
        memcpy(io.background, s.params.background, sizeof io.background);
        if (rbf_image_write(d.output, rbf_framebuffer_pixels(fb), s.params.width,
                            s.params.height, &io) != RBF_OK)
            rc = fail(rbf_last_error(), EXIT_LIB);
        else if (!o.quiet)
            printf("ranks       %d, particles %llu, render %.2f ms max / %.2f mean, "
                   "composite %.2f ms\nwrote       %s\n",
                   size, s.n, stats.render_ms_max, stats.render_ms_mean, stats.composite_ms,
                   d.output);
    }
    rc = agree(rc);
out:
    rbft_particles_free(&l);
    rbf_framebuffer_release(fb);
    rbf_scene_release(scene);
    rbf_mpi_domain_release(domain);
    free(points);
    free(xyz_f);
    free(xyz);
    free(radii);
    free(values);
    free(fields);
    MPI_Finalize();
    return rc;
}
