/* rbfrender: render a built-in scene, a particle file or a JSON scene file to
 * PNG/EXR/PFM and print timings. `rbfrender --help` lists the options;
 * docs/tools.md documents them, the scene-file schema and the raw layout.
 *
 * Layering: scene preset (camera, transfer functions, dt, background chosen
 * for the scene) < --scene-file < command-line options.
 * Exit codes: 0 ok, 1 library or I/O error, 2 bad options or scene file. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdarg.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "camera_orbit.h"
#include "analysis_options.h"
#include "cli_parse.h"
#include "frame_sequence.h"
#include "legend.h"
#include "overlay_axes.h"
#include "overlay_scale.h"
#include "option_checks.h"
#include "param_options.h"
#include "rbfvol_image.h"
#include "particle_file.h"
#include "paths.h"
#include "raw_particles.h"
#include "rbfvol.h"
#include "scene_file.h"
#include "scene_layers.h"
#include "scenes.h"
#include "tfn_from_data.h"
#include "tfn_colormap.h"
#include "projection_image.h"

#define EXIT_LIB 1
#define EXIT_USAGE 2
#define MAX_FRAMES 10000

/* The demo: a scene that looks good and renders 1 MP in well under a second. */
#define DEMO_SCENE RBFT_SCENE_CLUSTERED
#define DEMO_N 200000
#define DEMO_SIZE 1024
#define DEMO_FRAMES 3
#define DEMO_OUTPUT "demo.png"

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

static void usage(FILE *f)
{
    fprintf(f,
        "usage: rbfrender [options]\n"
        "Renders particles as Gaussian RBF volumes (rbfvol) and prints timings.\n"
        "\n"
        "Scene (default: --scene clustered --n 200000 --seed 1):\n"
        "  --scene NAME        built-in scene: uniform | clustered | nanosphere\n"
        "  --n N               number of particles (1 .. 268435456)\n"
        "  --seed S            generator seed (unsigned 64-bit)\n"
        "  --file PATH         particle file instead of a built-in scene\n"
        "%s"
        "  --scene-file F.json render description (docs/tools.md); options override it\n"
        "  --save-scene F.json write what is rendered, to repeat the render exactly\n"
        "  --write-raw PATH    write the particles as a raw .rbfp file (then exit\n"
        "                      unless -o or --demo is given)\n"
        "  --bvh-quality Q     low | medium | high   --leaf-size N   (1..32)\n"
        "\n"
        "Camera (default: the scene's preset; files: the library's fit to the supports,\n"
        "sigma r around each centre, leaving out a few far outliers):\n"
        "  --projection P      perspective | orthographic\n"
        "  --eye X,Y,Z  --look-at X,Y,Z  --up X,Y,Z\n"
        "  --fovy DEG          perspective vertical field of view\n"
        "  --ortho-height H    orthographic view height (world units)\n"
        "  --azimuth DEG --elevation DEG --roll DEG   orbit the camera around its look-at\n"
        "                      (about up, then right, then the view direction)\n"
        "  --zoom Z            move Z times closer (orthographic: Z times smaller view)\n"
        "  --view V            the fitted view: iso (default, perspective) | x | -x | y |\n"
        "                      -y | z | -z (orthographic, from that side); the fit\n"
        "                      fills 85%% of the frame and follows --up, --projection, --fovy\n"
        "\n"
        "Classification and rendering:\n"
        "  --colormap LIST     one colour map per field, comma-separated (the last\n"
        "                      repeats): %s,\n"
        "                      or PATH.json[:MAP] (ParaView), over the preset's range\n"
        "  --tf LIST           alias of --colormap\n"
        "  --range LO:HI       value range of the colour maps; 'auto' (default for\n"
        "                      files): from percentiles of the field seen by a quick\n"
        "                      low-resolution pass; signed fields get a diverging map\n"
        "                      centred at 0 whose opacity grows with |value|\n"
        "  --log               colour maps linear in log(value) (LO > 0)\n"
        "  --legend            draw a colour bar with the range into the image\n"
        "  --scale-bar         draw a scale bar (bottom left) in the data's units (A for\n"
        "                      molecular files): exact for orthographic views, true at\n"
        "                      the look-at distance for perspective ones\n"
        "  --axes              draw the world x, y, z axes as the camera sees them (top left)\n"
        "  --dt DT             sample spacing (default: the scene's preset)\n"
        "  --sigma S --kappa K --opacity SCALE --alpha-ext A\n"
        "  --buffer-len K      samples per ray per pass\n"
        "  --tile T            tile edge in pixels\n"
        "  --threads N         worker threads (0 = one per core)\n"
        "  --isa I             scalar | sse | avx2 | avx512 | auto\n"
        "  --exp M             accurate | fast\n"
        "  --kernel K          gaussian | smooth (docs/accuracy.md)\n"
        "  --target-error E    choose sigma, dt, alpha-ext and exp for this max abs\n"
        "                      image error (1e-6 .. 1; docs/accuracy.md); pilot renders\n"
        "                      make each frame many times slower than the default\n"
        "  --adaptive-steps F  the step grows with the pixel footprint and as the ray's\n"
        "                      transmittance falls, up to F dt (3, 9, 27, ...; 1 .. 10000;\n"
        "                      0: every step, the default; docs/accuracy.md)\n"
        "  --amplitude-tolerance E  a particle's support ends where its term falls\n"
        "                      below E times its transfer function's range (0 .. 1;\n"
        "                      0: off, the default; docs/accuracy.md)\n"
        "  --mode M            volume (default) | projection: column density, exact\n"
        "                      (no dt), all fields summed, own colour map\n"
        "  --projection-scale S  log (default: 4 decades below the maximum) | linear\n"
        "  --width W --height H   image size (default 1024 x 1024)\n"
        "  --background R,G,B,A   premultiplied background for the writers\n"
        "  --frames N          render N frames; prints each, the median and min\n"
        "  --all-frames        render every frame of the file (PDB models, LAMMPS\n"
        "                      timesteps, XYZ frames, HDF5 series) to NAME_0000.png ...\n"
        "                      ... with the first frame's camera and transfer functions\n"
        "  --frame-range A:B   with --all-frames: frames A to B only (A: to the end)\n"
        "  --mp4 PATH          with --all-frames and -o NAME.png: encode the frames\n"
        "                      with ffmpeg   --fps N  frames per second (24)\n"
        "  --reference         use rbf_render_reference (double precision, slow)\n"
        "  --list-params       print the library's parameter table (Markdown) and exit\n"
        "  -o, --output PATH   write the image: .png (8-bit sRGB) | .exr | .pfm | .raw\n"
        "                      (float RGBA, no header)\n"
        "\n"
        "%s"
        "\n"
        "Other:\n"
        "  --demo              render the built-in demo (clustered, 200k particles,\n"
        "                      1024 x 1024, 3 frames) to demo.png unless -o is given\n"
        "  --quiet             print nothing but errors\n"
        "  -h, --help          this text\n"
        "\n"
        "Exit status: 0 ok, 1 library or I/O error, 2 bad options or scene file.\n",
        rbft_read_options_help(), rbft_tfn_ramp_names(), rbft_analysis_usage);
    fprintf(f, "\nRender parameters (ranges and defaults: the library's table):\n");
    rbft_param_options_help(f);
}

static int usage_error(const char *fmt, const char *a, const char *b)
{
    fprintf(stderr, "rbfrender: ");
    fprintf(stderr, fmt, a, b);
    fprintf(stderr, "\nTry 'rbfrender --help'.\n");
    return EXIT_USAGE;
}

static int copy_path(char *dst, size_t cap, const char *src)
{
    if (strlen(src) >= cap)
        return 0;
    strcpy(dst, src);
    return 1;
}

enum opt_id {
    O_SCENE, O_N, O_SEED, O_FILE, O_FORMAT, O_SCENE_FILE, O_SAVE_SCENE, O_WRITE_RAW,
    O_BVH_QUALITY, O_LEAF_SIZE, O_PROJECTION, O_EYE, O_LOOK_AT, O_UP, O_FOVY, O_ORTHO_HEIGHT,
    O_TF, O_DT, O_SIGMA, O_KAPPA, O_OPACITY, O_ALPHA_EXT, O_BUFFER_LEN, O_TILE, O_THREADS,
    O_ISA, O_EXP, O_WIDTH, O_HEIGHT, O_BACKGROUND, O_FRAMES, O_REFERENCE, O_OUTPUT, O_DEMO,
    O_QUIET, O_HELP, O_LIST_PARAMS, O_AZIMUTH, O_ELEVATION, O_ROLL, O_ZOOM, O_RANGE, O_LOG, O_ALL_FRAMES, O_MP4, O_FPS, O_LEGEND,
    O_FRAME_RANGE,
    O_KERNEL, O_TARGET_ERROR, O_MODE, O_PROJECTION_SCALE, O_ADAPTIVE_STEPS,
    O_AMPLITUDE_TOLERANCE, O_VIEW, O_NO_LIGHT, O_NO_SPHERES, O_SCALE_BAR, O_AXES,
    O_READ /* a read option of particle_file.h */
};

typedef struct opt_def {
    const char *name;
    int id, has_arg;
} opt_def;

static const opt_def opt_defs[] = {
    {"scene", O_SCENE, 1},           {"n", O_N, 1},
    {"seed", O_SEED, 1},             {"file", O_FILE, 1},
    {"format", O_FORMAT, 1},         {"scene-file", O_SCENE_FILE, 1},
    {"save-scene", O_SAVE_SCENE, 1}, {"write-raw", O_WRITE_RAW, 1},
    {"bvh-quality", O_BVH_QUALITY, 1}, {"leaf-size", O_LEAF_SIZE, 1},
    {"projection", O_PROJECTION, 1}, {"eye", O_EYE, 1},
    {"look-at", O_LOOK_AT, 1},       {"up", O_UP, 1},
    {"fovy", O_FOVY, 1},             {"ortho-height", O_ORTHO_HEIGHT, 1},
    {"tf", O_TF, 1},                 {"colormap", O_TF, 1},
    {"dt", O_DT, 1},
    {"sigma", O_SIGMA, 1},           {"kappa", O_KAPPA, 1},
    {"opacity", O_OPACITY, 1},       {"alpha-ext", O_ALPHA_EXT, 1},
    {"buffer-len", O_BUFFER_LEN, 1}, {"tile", O_TILE, 1},
    {"threads", O_THREADS, 1},       {"isa", O_ISA, 1},
    {"exp", O_EXP, 1},               {"width", O_WIDTH, 1},
    {"kernel", O_KERNEL, 1},         {"target-error", O_TARGET_ERROR, 1},
    {"mode", O_MODE, 1},             {"projection-scale", O_PROJECTION_SCALE, 1},
    {"adaptive-steps", O_ADAPTIVE_STEPS, 1}, {"amplitude-tolerance", O_AMPLITUDE_TOLERANCE, 1},
    {"height", O_HEIGHT, 1},         {"background", O_BACKGROUND, 1},
    {"frames", O_FRAMES, 1},         {"reference", O_REFERENCE, 0},
    {"output", O_OUTPUT, 1},         {"demo", O_DEMO, 0},
    {"quiet", O_QUIET, 0},           {"help", O_HELP, 0}, {"list-params", O_LIST_PARAMS, 0},
    {"azimuth", O_AZIMUTH, 1},       {"elevation", O_ELEVATION, 1},
    {"roll", O_ROLL, 1},             {"zoom", O_ZOOM, 1},
    {"range", O_RANGE, 1},           {"log", O_LOG, 0},
    {"all-frames", O_ALL_FRAMES, 0}, {"mp4", O_MP4, 1},
    {"fps", O_FPS, 1},               {"legend", O_LEGEND, 0},
    {"frame-range", O_FRAME_RANGE, 1},
    {"view", O_VIEW, 1},             {"no-light", O_NO_LIGHT, 0},
    {"no-spheres", O_NO_SPHERES, 0},
    {"scale-bar", O_SCALE_BAR, 0},   {"axes", O_AXES, 0},
};

/* "LO:HI" with finite floats LO < HI. */
static int parse_range(const char *arg, float range[2])
{
    char buf[128];
    const char *colon = strchr(arg, ':');
    size_t len = colon ? (size_t)(colon - arg) : 0;
    if (!colon || len >= sizeof buf)
        return 0;
    memcpy(buf, arg, len);
    buf[len] = '\0';
    return rbft_parse_float(buf, &range[0]) && rbft_parse_float(colon + 1, &range[1]) &&
           range[0] < range[1] && isfinite(range[1] - range[0]);
}

/* Applies one option; returns 0 or EXIT_USAGE. */
static int apply_option(options *o, const opt_def *def, const char *arg)
{
    rbft_desc *d = &o->d;
    rbft_error e;
    double v[4];
    int a;
#define BAD() usage_error("bad value '%s' for --%s", arg, def->name)
    switch (def->id) {
    case O_SCENE:
        if (rbft_scene_from_name(arg, &d->generator, &e) != RBFT_OK)
            return usage_error("%s%s", e.message, "");
        d->source = RBFT_SOURCE_GENERATOR;
        rbft_set_add(&d->set, RBFT_SET_SOURCE);
        break;
    case O_N:
        if (!rbft_parse_count(arg, &d->n))
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_N);
        break;
    case O_SEED:
        if (!rbft_parse_count(arg, &d->seed))
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_SEED);
        break;
    case O_FILE:
        if (!copy_path(d->file, sizeof d->file, arg))
            return BAD();
        d->source = RBFT_SOURCE_FILE;
        rbft_set_add(&d->set, RBFT_SET_SOURCE);
        break;
    case O_FORMAT:
        if (rbft_format_check(arg, &e) != RBFT_OK)
            return usage_error("%s%s", e.message, "");
        if (!copy_path(d->format, sizeof d->format, arg))
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_FORMAT);
        break;
    case O_SCENE_FILE: o->scene_file = arg; break;
    case O_SAVE_SCENE: o->save_scene = arg; break;
    case O_WRITE_RAW: o->write_raw = arg; break;
    case O_BVH_QUALITY:
        if (rbft_bvh_quality_from_name(arg, &d->bvh_quality, &e) != RBFT_OK)
            return usage_error("%s%s", e.message, "");
        rbft_set_add(&d->set, RBFT_SET_BVH_QUALITY);
        break;
    case O_LEAF_SIZE:
        if (!rbft_parse_int(arg, INT_MIN, INT_MAX, &d->leaf_size))
            return BAD();
        if (rbft_check_param("leaf_size", d->leaf_size, "--leaf-size", &e) != RBFT_OK)
            return usage_error("%s%s", e.message, "");
        rbft_set_add(&d->set, RBFT_SET_LEAF_SIZE);
        break;
    case O_PROJECTION:
        if (rbft_projection_from_name(arg, &d->camera.projection, &e) != RBFT_OK)
            return usage_error("%s%s", e.message, "");
        rbft_set_add(&d->set, RBFT_SET_PROJECTION);
        break;
    case O_EYE:
    case O_LOOK_AT:
    case O_UP: {
        double *dst = def->id == O_EYE ? d->camera.eye
                      : def->id == O_LOOK_AT ? d->camera.look_at : d->camera.up;
        if (!rbft_parse_vec(arg, 3, v))
            return usage_error("--%s needs X,Y,Z, got '%s'", def->name, arg);
        for (a = 0; a < 3; ++a)
            dst[a] = v[a];
        rbft_set_add(&d->set, def->id == O_EYE ? RBFT_SET_EYE
                  : def->id == O_LOOK_AT ? RBFT_SET_LOOK_AT : RBFT_SET_UP);
        break;
    }
    case O_FOVY:
        if (!rbft_parse_double(arg, &d->camera.fovy_degrees))
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_FOVY);
        break;
    case O_ORTHO_HEIGHT:
        if (!rbft_parse_double(arg, &d->camera.height))
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_ORTHO_HEIGHT);
        break;
    case O_TF:
        if (!copy_path(d->colormap, sizeof d->colormap, arg))
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_COLORMAP);
        break;
    case O_READ:
        if (rbft_desc_read_option(d, def->name, arg, &e) != RBFT_OK) /* scene_layers.h */
            return usage_error("%s%s", e.message, "");
        return 0;
#define PARAM_OPT(ID, KEY, BIT)                                                  \
    case ID: {                                                                   \
        char opt[64];                                                            \
        snprintf(opt, sizeof opt, "--%s", def->name);                            \
        if (rbft_parse_param(&d->params, KEY, opt, arg, &e) != RBFT_OK)          \
            return usage_error("%s%s", e.message, "");                           \
        rbft_set_add(&d->set, BIT);                                              \
        break;                                                                   \
    }
    PARAM_OPT(O_DT, "dt", RBFT_SET_DT)
    PARAM_OPT(O_SIGMA, "sigma", RBFT_SET_SIGMA)
    PARAM_OPT(O_KAPPA, "kappa", RBFT_SET_KAPPA)
    PARAM_OPT(O_OPACITY, "opacity_scale", RBFT_SET_OPACITY)
    PARAM_OPT(O_ALPHA_EXT, "alpha_ext", RBFT_SET_ALPHA_EXT)
    PARAM_OPT(O_BUFFER_LEN, "buffer_len", RBFT_SET_BUFFER_LEN)
    PARAM_OPT(O_TILE, "tile_size", RBFT_SET_TILE)
    PARAM_OPT(O_THREADS, "threads", RBFT_SET_THREADS)
    PARAM_OPT(O_WIDTH, "width", RBFT_SET_WIDTH)
    PARAM_OPT(O_HEIGHT, "height", RBFT_SET_HEIGHT)
    case O_ISA:
        if (rbf_isa_from_name(arg, &d->params.isa) != RBF_OK)
            return usage_error("unknown --isa '%s'%s (expected scalar, sse, avx2, avx512, auto)",
                               arg, "");
        rbft_set_add(&d->set, RBFT_SET_ISA);
        break;
    case O_EXP:
        if (rbft_exp_mode_from_name(arg, &d->params.exp_mode, &e) != RBFT_OK)
            return usage_error("%s%s", e.message, "");
        rbft_set_add(&d->set, RBFT_SET_EXP);
        break;
    case O_KERNEL:
        if (rbf_kernel_from_name(arg, &d->params.kernel) != RBF_OK)
            return usage_error("unknown --kernel '%s'%s (expected gaussian or smooth)", arg, "");
        rbft_set_add(&d->set, RBFT_SET_KERNEL);
        break;
    PARAM_OPT(O_TARGET_ERROR, "target_error", RBFT_SET_TARGET_ERROR)
    PARAM_OPT(O_ADAPTIVE_STEPS, "adaptive_steps", RBFT_SET_ADAPTIVE_STEPS)
    PARAM_OPT(O_AMPLITUDE_TOLERANCE, "amplitude_tolerance", RBFT_SET_AMPLITUDE_TOLERANCE)
#undef PARAM_OPT
    case O_MODE:
        if (strcmp(arg, "volume") != 0 && strcmp(arg, "projection") != 0)
            return usage_error("unknown --mode '%s'%s (expected volume or projection)", arg, "");
        d->projection_mode = strcmp(arg, "projection") == 0;
        rbft_set_add(&d->set, RBFT_SET_MODE);
        break;
    case O_PROJECTION_SCALE:
        if (strcmp(arg, "log") != 0 && strcmp(arg, "linear") != 0)
            return usage_error("unknown --projection-scale '%s'%s (expected log or linear)", arg,
                               "");
        d->projection_linear = strcmp(arg, "linear") == 0;
        rbft_set_add(&d->set, RBFT_SET_PROJECTION_SCALE);
        break;
    case O_BACKGROUND:
        if (!rbft_parse_vec(arg, 4, v))
            return usage_error("--%s needs R,G,B,A, got '%s'", def->name, arg);
        for (a = 0; a < 4; ++a)
            d->params.background[a] = (float)v[a];
        rbft_set_add(&d->set, RBFT_SET_BACKGROUND);
        break;
    case O_FRAMES:
        if (!rbft_parse_int(arg, 1, MAX_FRAMES, &o->frames))
            return BAD();
        break;
    case O_REFERENCE:
        d->reference = 1;
        rbft_set_add(&d->set, RBFT_SET_REFERENCE);
        break;
    case O_OUTPUT:
        if (!copy_path(d->output, sizeof d->output, arg))
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_OUTPUT);
        break;
    case O_AZIMUTH:
    case O_ELEVATION:
    case O_ROLL:
        if (!rbft_parse_double(arg, &o->orbit[def->id - O_AZIMUTH]) ||
            fabs(o->orbit[def->id - O_AZIMUTH]) > 36000.0)
            return usage_error("--%s needs an angle in degrees, got '%s'", def->name, arg);
        break;
    case O_ZOOM:
        if (!rbft_parse_double(arg, &o->orbit[3]) || !(o->orbit[3] >= 1e-6) ||
            o->orbit[3] > 1e6)
            return usage_error("--zoom needs a factor in [1e-6, 1e6] (2 = twice as close), "
                               "got '%s'%s", arg, "");
        break;
    case O_RANGE:
        if (strcmp(arg, "auto") == 0) {
            o->range_auto = 1;
            rbft_set_remove(&d->set, RBFT_SET_RANGE);
            break;
        }
        if (!parse_range(arg, d->range))
            return usage_error("--range needs LO:HI (finite, LO < HI) or auto, got '%s'%s", arg,
                               "");
        o->range_auto = 0;
        rbft_set_add(&d->set, RBFT_SET_RANGE);
        break;
    case O_ALL_FRAMES: /* recorded by --save-scene (trajectory) */
        o->all_frames = d->all_frames = 1;
        rbft_set_add(&d->set, RBFT_SET_TRAJECTORY);
        break;
    case O_FRAME_RANGE: { /* A:B or A: (to the end), 0-based; implies --all-frames */
        char *end = NULL;
        unsigned long a0 = strtoul(arg, &end, 10), b0 = 0xFFFFFFFFul;
        if (end == arg || *end != ':' || arg[0] == '-' || a0 >= 0xFFFFFFFFul ||
            (end[1] && (end[1] == '-' || (b0 = strtoul(end + 1, &end, 10)) < a0 || *end ||
                        b0 >= 0xFFFFFFFFul)))
            return usage_error("--frame-range needs FIRST:LAST or FIRST: (0-based frames, "
                               "FIRST <= LAST), got '%s'%s", arg, "");
        d->frame_first = (uint32_t)a0;
        d->frame_last = (uint32_t)b0;
        o->all_frames = d->all_frames = 1;
        rbft_set_add(&d->set, RBFT_SET_TRAJECTORY);
        break;
    }
    case O_SCALE_BAR:
    case O_AXES:
        if (!rbft_overlays_available())
            return usage_error("--%s needs cairo, and this rbfrender was built without it "
                               "(libcairo2-dev, RBFVOL_LEGEND_CAIRO=ON)%s",
                               def->id == O_AXES ? "axes" : "scale-bar", "");
        if (def->id == O_AXES)
            d->axes = 1;
        else
            d->scale_bar = 1;
        break;
    case O_LEGEND:
        d->legend = 1;
        rbft_set_add(&d->set, RBFT_SET_LEGEND);
        break;
    case O_MP4:
        if (!*arg) /* not "no MP4": a name that was meant and got lost */
            return usage_error("--mp4 needs a file name, got '%s'%s", arg, "");
        o->mp4 = arg;
        if (!copy_path(d->mp4, sizeof d->mp4, arg))
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_MP4);
        break;
    case O_FPS:
        if (!rbft_parse_int(arg, 1, 240, &o->fps))
            return BAD();
        d->fps = o->fps;
        rbft_set_add(&d->set, RBFT_SET_FPS);
        break;
    case O_LOG:
        d->log_scale = 1;
        rbft_set_add(&d->set, RBFT_SET_LOG);
        break;
    case O_DEMO: o->demo = 1; break;
    case O_VIEW: {
        rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
        if (rbf_camera_fit_view(arg, NULL, &spec) != RBF_OK)
            return usage_error("--view: %s%s", rbf_last_error(), "");
        o->view = arg;
        break;
    }
    case O_NO_LIGHT: o->no_light = 1; break;
    case O_NO_SPHERES: o->no_spheres = 1; break;
    case O_QUIET: o->quiet = 1; break;
    case O_HELP: usage(stdout); exit(0);
    case O_LIST_PARAMS: rbft_param_table_markdown(stdout); exit(0);
    }
#undef BAD
    return 0;
}

static int parse_args(int argc, char **argv, options *o)
{
    int i;
    for (i = 1; i < argc; ++i) {
        const char *arg = argv[i], *name, *val = NULL;
        size_t len, k;
        const opt_def *def = NULL;
        opt_def read_def;
        char read_name[64];
        int rc;
        if (strcmp(arg, "-o") == 0) {
            name = "output";
            len = strlen(name);
        } else if (strcmp(arg, "-h") == 0) {
            name = "help";
            len = strlen(name);
        } else if (strncmp(arg, "--", 2) == 0 && arg[2]) {
            const char *eq = strchr(arg + 2, '=');
            name = arg + 2;
            len = eq ? (size_t)(eq - name) : strlen(name);
            if (eq)
                val = eq + 1;
        } else {
            return usage_error("unexpected argument '%s'%s", arg, "");
        }
        for (k = 0; k < sizeof opt_defs / sizeof opt_defs[0]; ++k)
            if (strlen(opt_defs[k].name) == len && strncmp(opt_defs[k].name, name, len) == 0)
                def = &opt_defs[k];
        if (!def && len < sizeof read_name) {
            memcpy(read_name, name, len);
            read_name[len] = '\0';
            read_def.name = read_name;
            read_def.id = O_READ;
            read_def.has_arg = rbft_read_option_arity(read_name);
            if (read_def.has_arg >= 0)
                def = &read_def;
        }
        if (!def && len < sizeof read_name) {
            int has_arg;
            memcpy(read_name, name, len);
            read_name[len] = '\0';
            if (rbft_analysis_is_option(read_name, &has_arg)) {
                if (has_arg && !val) {
                    if (i + 1 >= argc)
                        return usage_error("option '%s' needs a value%s", arg, "");
                    val = argv[++i];
                }
                if (o->num_analysis == 32)
                    return usage_error("too many analysis options%s%s", "", "");
                o->analysis_name[o->num_analysis] = strncmp(arg, "--", 2) == 0 ? arg + 2 : arg;
                o->analysis_arg[o->num_analysis++] = val;
                continue;
            }
        }
        if (!def)
            return usage_error("unknown option '%s'%s", arg, "");
        if (def->has_arg && !val) {
            if (i + 1 >= argc)
                return usage_error("option '%s' needs a value%s", arg, "");
            val = argv[++i];
        } else if (!def->has_arg && val) {
            return usage_error("option '--%s' takes no value%s", def->name, "");
        }
        rc = apply_option(o, def, val);
        if (rc)
            return rc;
    }
    return 0;
}

/* ---------------------------------------------------------------- helpers */
static int quiet; /* --quiet: nothing on stdout; errors still go to stderr */

static void say(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
static void say(const char *fmt, ...)
{
    va_list ap;
    if (quiet)
        return;
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
}

/* The planner's best settings predict more than --target-error: the image is
 * rendered, but the user asked for an accuracy it does not promise. Once per
 * run, on stderr (a warning, not a result: even with --quiet). */
static void warn_missed_target(float target, double predicted, const char *frame)
{
    static int warned;
    if (!(target > 0.0f && predicted > (double)target) || warned)
        return;
    warned = 1;
    fprintf(stderr,
            "rbfrender: warning: %s--target-error %g cannot be reached: the planner's best "
            "settings predict a max abs error of %.3g\n",
            frame, (double)target, predicted);
}

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int lib_error(const char *what, rbf_status st)
{
    fprintf(stderr, "rbfrender: %s failed: %s (%s)\n", what, rbf_last_error(),
            rbf_status_name(st));
    return EXIT_LIB;
}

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
static int load_particles(rbft_desc *d, rbft_particles *p)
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

/* Balls on a molecular file, no --sphere-color, no --field-mode: CPK ball
 * colours need each atom's element, so the fields become one per element
 * (docs/tools.md). Loads into *p and returns 0 when that works; -1 to load as
 * asked (not molecular, a field mode given, or the file names no elements). */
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
static void molecular_defaults(options *o, const rbft_desc *d)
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

static int cpk_fields(const options *o, rbft_desc *d, rbft_particles *p)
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

/* Every file we will write, checked before the work: name, extension, directory. */
static int check_outputs(const options *o, const rbft_desc *d)
{
    rbft_error e;
    if ((d->output[0] && rbft_check_image_output(d->output, "-o", &e) != RBFT_OK) ||
        (o->save_scene && rbft_check_writable(o->save_scene, "--save-scene", &e) != RBFT_OK) ||
        (o->write_raw && rbft_check_writable(o->write_raw, "--write-raw", &e) != RBFT_OK) ||
        (o->mp4 && rbft_check_writable(o->mp4, "--mp4", &e) != RBFT_OK)) {
        fprintf(stderr, "rbfrender: %s\n", e.message);
        return e.status == RBFT_ERR_IO ? EXIT_LIB : EXIT_USAGE;
    }
    return 0;
}

/* --all-frames and --mp4 need a file, and --mp4 numbered PNGs and ffmpeg. */
static int check_trajectory_options(const options *o, const rbft_desc *d)
{
    if (!o->all_frames && !o->mp4)
        return 0;
    if (d->source != RBFT_SOURCE_FILE)
        return usage_error("--all-frames and --mp4 need a particle file (--file)%s%s", "", "");
    if (o->mp4 && !o->all_frames)
        return usage_error("--mp4 needs --all-frames%s%s", "", "");
    if (o->mp4 && (rbft_image_kind_of(d->output) != RBFT_IMAGE_PNG))
        return usage_error("--mp4 encodes the numbered PNG frames: give -o NAME.png%s%s", "", "");
    if (o->mp4 && !rbft_have_ffmpeg()) {
        fprintf(stderr, "rbfrender: --mp4: ffmpeg is not installed (Debian package ffmpeg); "
                        "the PNG frames can be rendered without --mp4\n");
        return EXIT_LIB;
    }
    return 0;
}

/* Render values, mode-ignored options and (after loading, p != NULL) field
 * ids, refused in option terms (option_checks.h). Returns 0 or EXIT_USAGE. */
static int check_render_options(const options *o, const rbft_desc *d, const rbft_particles *p)
{
    const rbft_cli_analysis an = {o->analysis_name, o->analysis_arg, o->num_analysis};
    rbft_error e;
    if ((p ? rbft_check_field_ids(&an, p, &e)
           : rbft_check_render_options(&o->d, d, &an, &e)) == RBFT_OK)
        return 0;
    fprintf(stderr, "rbfrender: %s\nTry 'rbfrender --help'.\n", e.message);
    return EXIT_USAGE;
}

/* Camera coordinates beyond RBFT_MAX_COORD make eye - look_at overflow (the
 * library would then say "eye equals look_at"): say what is wrong instead. */
#define RBFT_MAX_COORD RBF_COORD_MAX
static int check_camera(const rbf_camera *c)
{
    static const char *const names[3] = {"eye", "look_at", "up"};
    const double *v[3];
    int k, a;
    v[0] = c->eye;
    v[1] = c->look_at;
    v[2] = c->up;
    for (k = 0; k < 3; ++k)
        for (a = 0; a < 3; ++a)
            if (!(fabs(v[k][a]) <= RBFT_MAX_COORD)) {
                fprintf(stderr,
                        "rbfrender: camera %s (%g, %g, %g) is out of range: coordinates must "
                        "lie within +-%g\n",
                        names[k], v[k][0], v[k][1], v[k][2], RBFT_MAX_COORD);
                return EXIT_USAGE;
            }
    return 0;
}

static void print_scene(const rbft_desc *d, const rbft_particles *p, const rbf_scene_info *info)
{
    if (d->source == RBFT_SOURCE_GENERATOR)
        say("scene       %s, n %llu, seed %llu\n", rbft_scene_name(d->generator),
               (unsigned long long)d->n, (unsigned long long)d->seed);
    else
        say("scene       file %s (%s)\n", d->file, d->format);
    say("particles   %zu, fields %u, radius %s, value %s\n", info->num_particles,
           info->num_fields, p->radii ? "per particle" : "constant",
           p->values ? "per particle" : "constant");
    if (p->num_fields > 1 || p->field_names[0][0]) { /* the ids --fields takes */
        uint32_t f;
        say("field ids  ");
        for (f = 0; f < p->num_fields; ++f)
            say(" %u %s%s", f, p->field_names[f][0] ? p->field_names[f] : "-",
                f + 1 < p->num_fields ? "," : "\n");
    }
    say("bvh         %.2f ms build, %zu nodes, %zu leaves, depth %zu, %.1f MB (%.1f B/particle)\n",
           info->build_ms, info->bvh_nodes, info->bvh_leaves, info->bvh_depth,
           (double)info->bytes / 1e6,
           info->num_particles ? (double)info->bytes / (double)info->num_particles : 0.0);
}

static void print_params(const rbft_desc *d)
{
    const rbf_render_params *p = &d->params;
    char chosen[128]; /* --target-error chooses sigma, dt, alpha_ext and exp: not shown here */
    if (p->target_error > 0.0f)
        snprintf(chosen, sizeof chosen, "sigma, dt, alpha_ext, exp chosen (below)");
    else
        snprintf(chosen, sizeof chosen, "dt %g, sigma %g, alpha_ext %g, exp %s", (double)p->dt,
                 (double)p->sigma, (double)p->alpha_ext, rbft_exp_mode_name(p->exp_mode));
    say("render      %dx%d, %s, kappa %g, opacity %g, K %d, tile %d, kernel %s%s\n", p->width,
        p->height, chosen, (double)p->kappa, (double)p->opacity_scale, p->buffer_len,
        p->tile_size, rbf_kernel_name(p->kernel), d->reference ? ", reference" : "");
    if (p->target_error > 0.0f)
        say("target      max abs error %g: sigma, dt, alpha_ext and exp are chosen per frame\n",
            (double)p->target_error);
    if (p->adaptive_steps > 1.0f || p->amplitude_tolerance > 0.0f)
        say("trade       adaptive steps %g, amplitude tolerance %g\n",
            (double)p->adaptive_steps, (double)p->amplitude_tolerance);
}

/* The transfer functions (tfn_from_data.h: the same rules as rbfview), with a
 * log of what was chosen. Returns 0 or an exit code. */
static int classify(const options *o, const rbft_desc *file_d, const rbft_particles *l,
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

/* Writes the framebuffer to path, with the colour bar when d asks for it. */
/* rbfvol_image reports through rbf_last_error(); the tools through rbft_error. */
static rbft_status image_status(rbf_status s, rbft_error *e)
{
    return s == RBF_OK ? RBFT_OK : rbft_fail(e, RBFT_ERR_IO, "%s", rbf_last_error());
}

static rbft_status write_image(const rbft_desc *d, const rbft_particles *p,
                               const rbf_framebuffer *fb, const char *path, rbft_error *e)
{
    const int w = d->params.width, h = d->params.height;
    const float *px = rbf_framebuffer_pixels(fb);
    float *copy;
    rbft_status st;
    rbf_image_options io = rbf_image_options_default();
    memcpy(io.background, d->params.background, sizeof io.background);
    if (!d->legend && !d->scale_bar && !d->axes)
        return image_status(rbf_image_write(path, px, w, h, &io), e);
    copy = (float *)malloc((size_t)w * (size_t)h * 4 * sizeof *copy);
    if (!copy)
        return rbft_fail(e, RBFT_ERR_MEMORY, "image '%s': out of memory for the overlays", path);
    memcpy(copy, px, (size_t)w * (size_t)h * 4 * sizeof *copy);
    if (d->scale_bar) { /* molecular files are in angstrom */
        const char *unit = rbft_desc_molecular(d) ? "\xc3\x85" : "units";
        rbft_scale_bar bar;
        if (rbft_draw_scale_bar(copy, w, h, &d->camera, unit, &bar) == 0)
            say("scale bar   %g %s = %d px%s\n", bar.length, unit, bar.length_px,
                d->camera.projection == RBF_ORTHOGRAPHIC ? "" : " at the look-at distance");
        else
            say("scale bar   none: the image is too small for one\n");
    }
    if (d->axes)
        rbft_draw_axes(copy, w, h, &d->camera, NULL);
    if (d->legend) { /* what the image shows: the attribute's map and range, or the shown fields' */
        rbft_legend legend;
        rbft_legend_of_desc(d, (int)p->num_fields, (const char (*)[16])p->field_names, &legend);
        rbft_draw_legend_spec(copy, w, h, &legend);
    }
    st = image_status(rbf_image_write(path, copy, w, h, &io), e);
    free(copy);
    return st;
}

static double median(double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Every frame of d's file with d's camera and transfer functions (fixed, from
 * the first frame, so a movie does not shake), rebuilding the BVH per frame
 * (quality low unless --bvh-quality says otherwise), to numbered images. */
static int render_trajectory(const options *o, const rbft_desc *d, rbft_analysis *a)
{
    rbf_render_params params = d->params;
    size_t first = d->frame_first, last, count;
    rbf_read_options ro = rbft_desc_read_options(d);
    rbft_trajectory *t = NULL;
    rbf_framebuffer *fb = NULL;
    rbf_tfn views[RBFT_MAX_FIELDS];
    rbft_error e;
    size_t frames = 0, f;
    double *bvh_ms = NULL, *render_ms = NULL, t0 = now_ms();
    int digits, num_tfns, rc = 0, bar = !quiet && isatty(2);
    rbf_bvh_quality quality =
        rbft_set_has(d->set, RBFT_SET_BVH_QUALITY) ? d->bvh_quality : RBF_BVH_LOW;
    rbf_status st;
    if (rbft_trajectory_open(d->file, d->format, &ro, &t, &frames, &e) != RBFT_OK) {
        fprintf(stderr, "rbfrender: %s\n", e.message);
        return e.status == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB;
    }
    if (rbft_trajectory_warning(t)) /* frames are missing: said even with --quiet */
        fprintf(stderr, "rbfrender: warning: %s\n", rbft_trajectory_warning(t));
    digits = rbft_frame_digits(frames);
    if (first >= frames) {
        fprintf(stderr, "rbfrender: --frame-range starts at frame %zu, %s has %zu frame(s) "
                "(frames count from 0)\n", first, d->file, frames);
        rbft_trajectory_close(t);
        return EXIT_USAGE;
    }
    last = d->frame_last < frames ? d->frame_last : frames - 1;
    count = last - first + 1;
    say("trajectory  frames %zu-%zu of %zu of %s, one camera and transfer function, bvh "
        "quality %s\n",
        first, last, frames, d->file, rbft_bvh_quality_name(quality));
    /* colour by attribute: every frame over the first one's range */
    if (a->color_by[0] && !a->range_set && a->map.num_points >= 2) {
        a->range[0] = a->map_pts[0].x;
        a->range[1] = a->map_pts[a->map.num_points - 1].x;
        a->range_set = 1;
    }
    bvh_ms = (double *)calloc(frames, sizeof *bvh_ms);
    render_ms = (double *)calloc(frames, sizeof *render_ms);
    st = rbf_framebuffer_create(d->params.width, d->params.height, &fb);
    if (!bvh_ms || !render_ms || st != RBF_OK) {
        rc = st != RBF_OK ? lib_error("rbf_framebuffer_create", st) : EXIT_LIB;
        goto done;
    }
    num_tfns = rbft_tfns_view(&d->tfns, views);
    for (f = first; f <= last; ++f) {
        rbft_particles p;
        rbf_scene *scene = NULL;
        rbf_scene_info info;
        rbf_render_stats stats;
        char path[RBFT_PATH_LEN + 64];
        if (rbft_trajectory_read(t, f, &p, &e) != RBFT_OK ||
            rbft_particles_check(&p, d->file, &e) != RBFT_OK) {
            if (bar)
                fputc('\n', stderr);
            fprintf(stderr, "rbfrender: frame %zu: %s\n", f, e.message);
            rbft_particles_free(&p);
            rc = EXIT_LIB;
            goto done;
        }
        if ((uint32_t)num_tfns != p.num_fields) {
            fprintf(stderr, "rbfrender: frame %zu has %u field(s), frame 0 had %d\n", f,
                    p.num_fields, num_tfns);
            rbft_particles_free(&p);
            rc = EXIT_LIB;
            goto done;
        }
        st = rbf_scene_create(&scene);
        if (st == RBF_OK)
            st = rbft_particles_apply(&p, scene);
        if (st == RBF_OK && a->color_by[0] &&
            rbft_analysis_apply(a, &p, scene, &params, &e) != RBFT_OK) {
            fprintf(stderr, "rbfrender: frame %zu: %s\n", f, e.message);
            rbf_scene_release(scene);
            rbft_particles_free(&p);
            rc = EXIT_LIB;
            goto done;
        }
        if (st == RBF_OK)
            st = rbf_scene_set_bvh_options(scene, quality, d->leaf_size);
        if (st == RBF_OK)
            st = rbf_scene_commit(scene);
        if (st == RBF_OK)
            st = rbf_scene_get_info(scene, &info);
        if (st == RBF_OK)
            st = rbf_render(scene, &d->camera, views, num_tfns, &params, fb, &stats);
        rbf_scene_release(scene);
        if (st == RBF_OK) {
            char which[48];
            snprintf(which, sizeof which, "frame %zu: ", f);
            warn_missed_target(params.target_error, stats.predicted_error, which);
        }
        if (st != RBF_OK) {
            rbft_particles_free(&p);
            rc = lib_error("frame", st);
            goto done;
        }
        bvh_ms[f] = info.build_ms;
        render_ms[f] = stats.ms;
        if (d->output[0]) {
            if (!rbft_frame_path(d->output, f, digits, 0, path, sizeof path) ||
                write_image(d, &p, fb, path, &e) != RBFT_OK) {
                fprintf(stderr, "rbfrender: %s\n", e.message);
                rbft_particles_free(&p);
                rc = EXIT_LIB;
                goto done;
            }
        }
        if (bar)
            rbft_progress(stderr, f - first + 1, count);
        else
            say("frame %-5zu %zu particles, bvh %.2f ms, render %.2f ms%s%s\n", f, p.n,
                bvh_ms[f], render_ms[f], d->output[0] ? ", wrote " : "",
                d->output[0] ? path : "");
        rbft_particles_free(&p);
    }
    {
        double total = now_ms() - t0;
        say("frames      %zu: bvh median %.2f ms, render median %.2f ms, %.1f s in all "
            "(reading included)\n",
            count, median(bvh_ms + first, count), median(render_ms + first, count),
            total * 1e-3);
    }
    if (d->output[0]) {
        char pattern[RBFT_PATH_LEN + 64];
        rbft_frame_path(d->output, 0, digits, 1, pattern, sizeof pattern);
        say("wrote       %zu images %s (frames %zu-%zu)\n", count, pattern, first, last);
    }
    if (o->mp4) {
        if (rbft_encode_mp4(d->output, digits, first, o->fps, o->mp4, &e) != RBFT_OK) {
            fprintf(stderr, "rbfrender: %s\n", e.message);
            rc = EXIT_LIB;
            goto done;
        }
        say("wrote       %s (%d frames/s)\n", o->mp4, o->fps);
    }
done:
    free(bvh_ms);
    free(render_ms);
    rbf_framebuffer_release(fb);
    rbft_trajectory_close(t);
    return rc;
}

/* ------------------------------------------------------------------- main */
int main(int argc, char **argv)
{
    options o;
    rbft_desc file_d, d;
    const rbft_desc *layers[2];
    rbft_particles l;
    rbft_preset preset;
    rbft_error e;
    rbf_scene *scene = NULL;
    rbf_scene_info info;
    rbf_framebuffer *fb = NULL;
    rbf_render_stats stats;
    rbf_tfn views[RBFT_MAX_FIELDS];
    double *frame_ms = NULL;
    rbf_status st;
    int rc, num_tfns, frames, i, want_render;
    rbft_analysis analysis;

    memset(&o, 0, sizeof o);
    memset(&analysis, 0, sizeof analysis);
    rbft_desc_init(&o.d);
    o.orbit[3] = 1.0;
    o.fps = 24;
    rc = parse_args(argc, argv, &o);
    if (rc)
        return rc;
    quiet = o.quiet;

    /* Scene file, then the command line on top. */
    rbft_desc_init(&file_d);
    layers[0] = &file_d;
    layers[1] = &o.d;
    if (o.scene_file && rbft_desc_read(o.scene_file, &file_d, &e) != RBFT_OK) {
        fprintf(stderr, "rbfrender: %s\n", e.message);
        return e.status == RBFT_ERR_IO ? EXIT_LIB : EXIT_USAGE;
    }
    if (o.demo) {
        rbft_desc demo;
        rbft_desc_init(&demo);
        demo.source = RBFT_SOURCE_GENERATOR;
        demo.generator = DEMO_SCENE;
        demo.n = DEMO_N;
        demo.seed = 1;
        demo.params.width = demo.params.height = DEMO_SIZE;
        strcpy(demo.output, DEMO_OUTPUT);
        demo.set = RBFT_SET_OF(RBFT_SET_SOURCE, RBFT_SET_N, RBFT_SET_SEED, RBFT_SET_WIDTH,
                               RBFT_SET_HEIGHT, RBFT_SET_OUTPUT);
        rbft_desc_merge(&demo, &o.d); /* the command line still wins */
        o.d = demo;
        if (!o.frames)
            o.frames = DEMO_FRAMES;
    }
    rbft_desc_stack(&d, layers, 2);
    /* a trajectory, from the scene file or the command line: its first frame gives
     * the camera and the colours unless a frame is named */
    o.all_frames = d.all_frames;
    o.mp4 = d.mp4[0] ? d.mp4 : NULL;
    o.fps = d.fps;
    if (rbft_set_has(o.d.set, RBFT_SET_FRAME) && !rbft_set_has(o.d.set, RBFT_SET_TRAJECTORY))
        o.all_frames = d.all_frames = 0; /* --frame N: that frame alone, even from a
                                           trajectory's scene file */
    if (d.all_frames && !rbft_set_has(d.set, RBFT_SET_FRAME))
        d.read.frame = d.frame_first;

    rc = check_outputs(&o, &d);
    if (!rc)
        rc = check_trajectory_options(&o, &d);
    if (!rc)
        rc = check_render_options(&o, &d, NULL);
    if (rc)
        return rc;
    /* --color-by COLUMN (or the scene file's attribute.source): the reader keeps
     * that column as the attribute */
    d.read.attribute_column = rbft_analysis_column(d.color_by);
    for (i = 0; i < o.num_analysis; ++i)
        if (strcmp(o.analysis_name[i], "color-by") == 0)
            d.read.attribute_column = rbft_analysis_column(o.analysis_arg[i]);
    if (o.view || (rbft_set_has(d.set, RBFT_SET_UP) && !(rbft_set_has(d.set, RBFT_SET_EYE) &&
                                                         rbft_set_has(d.set, RBFT_SET_LOOK_AT)))) {
        /* a view the fit cannot take (scene_layers.h: the fit's up) */
        rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
        int own_up = rbft_set_has(d.set, RBFT_SET_UP) &&
                     !(rbft_set_has(d.set, RBFT_SET_EYE) && rbft_set_has(d.set, RBFT_SET_LOOK_AT));
        if (rbf_camera_fit_view(o.view ? o.view : "iso", own_up ? d.camera.up : NULL, &spec) !=
            RBF_OK)
            return usage_error("%s%s", rbf_last_error(), "");
    }
    molecular_defaults(&o, &d);
    rc = cpk_fields(&o, &d, &l);
    if (rc < 0)
        rc = load_particles(&d, &l);
    if (rc)
        return rc;
    if (rbft_particles_check(&l, d.source == RBFT_SOURCE_FILE ? d.file : "scene", &e) !=
        RBFT_OK) {
        fprintf(stderr, "rbfrender: %s\n", e.message);
        rbft_particles_free(&l);
        return EXIT_LIB;
    }
    rc = check_render_options(&o, &d, &l);
    if (rc) {
        rbft_particles_free(&l);
        return rc;
    }

    /* Preset < scene file < command line (scene_layers.h, as in rbfview). */
    {
        size_t outliers = 0;
        if (rbft_desc_preset(&d, &l, o.view, rbft_desc_aspect(&d, DEMO_SIZE), &preset, &outliers,
                             &e) != RBFT_OK) {
            fprintf(stderr, "rbfrender: %s\n", e.message);
            rbft_particles_free(&l);
            return EXIT_LIB;
        }
        if (outliers)
            say("camera      fitted, %zu far outlier(s) left out of the view\n", outliers);
        rbft_desc_on_preset(&d, &preset, DEMO_SIZE, DEMO_SIZE, layers, 2, &d);
    }
    if ((o.orbit[0] != 0.0 || o.orbit[1] != 0.0 || o.orbit[2] != 0.0 || o.orbit[3] != 1.0) &&
        !rbft_camera_orbit(&d.camera, o.orbit[0], o.orbit[1], o.orbit[2], o.orbit[3])) {
        fprintf(stderr, "rbfrender: cannot orbit: the camera eye equals its look-at point\n");
        rbft_particles_free(&l);
        return EXIT_USAGE;
    }
    rc = check_camera(&d.camera);
    if (rc) {
        rbft_particles_free(&l);
        return rc;
    }
    /* before the auto range samples a field that overflows */
    if (rbft_particles_check_kappa(&l, d.params.kappa,
                                   d.source == RBFT_SOURCE_FILE ? d.file : "scene", &e) != RBFT_OK) {
        fprintf(stderr, "rbfrender: %s\n", e.message);
        rbft_particles_free(&l);
        return EXIT_LIB;
    }
    rc = classify(&o, &file_d, &l, &preset, &d);
    if (rc) {
        rbft_particles_free(&l);
        return rc;
    }
    /* the scene file's analysis features, the command line's on top */
    if (rbft_desc_analysis(&d, l.num_fields, &analysis, &d.params, &e) != RBFT_OK) {
        fprintf(stderr, "rbfrender: %s\n", e.message);
        rbft_particles_free(&l);
        return e.status == RBFT_ERR_IO ? EXIT_LIB : EXIT_USAGE;
    }
    for (i = 0; i < o.num_analysis; ++i)
        if (rbft_analysis_option(&analysis, &d.params, o.analysis_name[i], o.analysis_arg[i], &e) !=
            RBFT_OK) {
            rbft_particles_free(&l);
            fprintf(stderr, "rbfrender: %s\n", e.message);
            return EXIT_USAGE;
        }
    if (d.source == RBFT_SOURCE_FILE && rbft_analysis_cpk_balls(&analysis, &d.params, &l))
        say("balls       CPK colours of the fields' elements\n");
    rbft_desc_record_analysis(&analysis, &d.params, l.num_fields, &d);
    if ((uint32_t)d.tfns.count != l.num_fields) {
        fprintf(stderr, "rbfrender: %d transfer function(s) for a scene with %u field(s)\n",
                d.tfns.count, l.num_fields);
        rbft_particles_free(&l);
        return EXIT_USAGE;
    }

    if (o.write_raw) {
        if (rbft_raw_write(o.write_raw, &l, &e) != RBFT_OK) {
            fprintf(stderr, "rbfrender: %s\n", e.message);
            rbft_particles_free(&l);
            return EXIT_LIB;
        }
        say("wrote       %s (%zu particles, raw)\n", o.write_raw, l.n);
    }
    want_render = !o.write_raw || d.output[0] || o.demo;
    if (!want_render) {
        rbft_particles_free(&l);
        return 0;
    }

    /* Build the scene. */
    st = rbf_scene_create(&scene);
    if (st != RBF_OK) {
        rbft_particles_free(&l);
        return lib_error("rbf_scene_create", st);
    }
    st = rbft_particles_apply(&l, scene);
    if (st == RBF_OK && rbft_analysis_apply(&analysis, &l, scene, &d.params, &e) != RBFT_OK) {
        fprintf(stderr, "rbfrender: %s\n", e.message);
        rc = e.status == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB;
        goto out;
    }
    /* a trajectory colours every frame over the first one's attribute range: fixed
     * here, so that --save-scene records it and one frame replays alike */
    if (st == RBF_OK && o.all_frames && analysis.color_by[0] && !analysis.range_set &&
        analysis.map.num_points >= 2) {
        analysis.range[0] = analysis.map_pts[0].x;
        analysis.range[1] = analysis.map_pts[analysis.map.num_points - 1].x;
        analysis.range_set = 1;
        rbft_desc_record_analysis(&analysis, &d.params, l.num_fields, &d);
    }
    if (st == RBF_OK && rbft_set_any(d.set, RBFT_SET_OF(RBFT_SET_BVH_QUALITY, RBFT_SET_LEAF_SIZE)))
        st = rbf_scene_set_bvh_options(scene, d.bvh_quality, d.leaf_size);
    if (st == RBF_OK)
        st = rbf_scene_commit(scene);
    if (st == RBF_OK)
        st = rbf_scene_get_info(scene, &info);
    if (st != RBF_OK) {
        rc = lib_error("scene set-up", st);
        goto out;
    }
    print_scene(&d, &l, &info);
    say("tfns        %d (%s)\n", d.tfns.count,
        d.colormap[0] ? d.colormap : "preset or scene file");

    /* Record exactly what will be rendered, with the backend resolved. */
    if (o.save_scene) {
        rbft_desc rec = d;
        rbf_isa isa;
        if (!d.reference && rbf_isa_resolve(d.params.isa, &isa) == RBF_OK)
            rec.params.isa = isa;
        if (rbft_desc_write(o.save_scene, &rec, &e) != RBFT_OK) {
            fprintf(stderr, "rbfrender: %s\n", e.message);
            rc = EXIT_LIB;
            goto out;
        }
        say("saved       %s\n", o.save_scene);
    }
    if (o.all_frames) {
        rc = render_trajectory(&o, &d, &analysis);
        goto out;
    }

    st = rbf_framebuffer_create(d.params.width, d.params.height, &fb);
    if (st != RBF_OK) {
        rc = lib_error("rbf_framebuffer_create", st);
        goto out;
    }
    num_tfns = rbft_tfns_view(&d.tfns, views);
    frames = o.frames > 0 ? o.frames : 1;
    frame_ms = (double *)malloc((size_t)frames * sizeof *frame_ms);
    if (!frame_ms) {
        fprintf(stderr, "rbfrender: out of memory\n");
        rc = EXIT_LIB;
        goto out;
    }
    print_params(&d);
    memset(&stats, 0, sizeof stats);
    for (i = 0; i < frames; ++i) {
        if (d.projection_mode) {
            double lo, hi;
            st = rbft_projection_image(scene, &d.camera, &d.params, (int)l.num_fields,
                                       !d.projection_linear, fb, &stats, &lo, &hi);
            frame_ms[i] = stats.ms;
            if (st == RBF_OK && i == 0)
                say("projection  column density, exact (no dt), %s colour map over [%.4g, %.4g]\n",
                    d.projection_linear ? "linear" : "log", lo, hi);
            if (st == RBF_OK && d.legend) { /* the legend shows this map, not the fields' */
                rbft_projection_legend(lo, hi, !d.projection_linear, &d.tfns);
                d.range[0] = (float)lo;
                d.range[1] = (float)hi;
                d.log_scale = !d.projection_linear;
                d.num_field_ranges = 0; /* one map, not the fields' ranges */
            }
        } else if (d.reference) {
            double t0 = now_ms();
            st = rbf_render_reference(scene, &d.camera, views, num_tfns, &d.params, fb);
            frame_ms[i] = now_ms() - t0;
        } else {
            /* frame 1 counts the work for the summary (5-10% slower), the
             * others do not (the counts are the same for every frame) */
            rbf_render_params p = d.params;
            rbf_render_stats frame_stats;
            p.count_work = i == 0;
            st = rbf_render(scene, &d.camera, views, num_tfns, &p, fb, &frame_stats);
            frame_ms[i] = frame_stats.ms;
            if (i == 0) {
                stats = frame_stats;
                warn_missed_target(p.target_error, stats.predicted_error, "");
            }
        }
        if (st != RBF_OK) {
            rc = lib_error(d.projection_mode ? "rbf_render_projection"
                           : d.reference   ? "rbf_render_reference"
                                           : "rbf_render", st);
            goto out;
        }
        say("frame %-5d %.2f ms\n", i + 1, frame_ms[i]);
    }
    {
        double med, mn, *sorted = (double *)malloc((size_t)frames * sizeof *sorted);
        if (!sorted) {
            fprintf(stderr, "rbfrender: out of memory\n");
            rc = EXIT_LIB;
            goto out;
        }
        memcpy(sorted, frame_ms, (size_t)frames * sizeof *sorted);
        qsort(sorted, (size_t)frames, sizeof *sorted, cmp_double);
        mn = sorted[0];
        med = frames % 2 ? sorted[frames / 2]
                         : 0.5 * (sorted[frames / 2 - 1] + sorted[frames / 2]);
        free(sorted);
        if (frames > 1)
            say("frames      %d: median %.2f ms, min %.2f ms\n", frames, med, mn);
        if (d.reference) {
            say("reference   %.2f ms/frame (no sample counts)\n", med);
        } else {
            double sec = med * 1e-3;
            say("samples     %llu (%.3g /s)\n", (unsigned long long)stats.samples,
                   sec > 0 ? (double)stats.samples / sec : 0.0);
            say("evaluations %llu, counted in frame 1 (%.3g /s = %.3f G/s)\n",
                   (unsigned long long)stats.evaluations,
                   sec > 0 ? (double)stats.evaluations / sec : 0.0,
                   sec > 0 ? (double)stats.evaluations / sec * 1e-9 : 0.0);
            say("backend     %s, threads %d\n", rbf_isa_name(stats.isa), stats.threads);
            if (d.params.target_error > 0.0f)
                say("chosen      sigma %g, dt %g, alpha_ext %g, exp %s: predicted max abs "
                    "error %.3g (target %g)\n",
                    (double)stats.sigma, (double)stats.dt, (double)stats.alpha_ext,
                    rbft_exp_mode_name(stats.exp_mode), stats.predicted_error,
                    (double)d.params.target_error);
        }
    }
    if (d.output[0]) {
        if (write_image(&d, &l, fb, d.output, &e) != RBFT_OK) {
            fprintf(stderr, "rbfrender: %s\n", e.message);
            rc = EXIT_LIB;
            goto out;
        }
        say("wrote       %s\n", d.output);
    }
    rc = 0;
out:
    rbft_analysis_free(&analysis);
    free(frame_ms);
    rbf_framebuffer_release(fb);
    rbf_scene_release(scene);
    rbft_particles_free(&l);
    return rc;
}
