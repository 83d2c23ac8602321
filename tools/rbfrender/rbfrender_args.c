/* rbfrender's command line (rbfrender.h): the --help text, the option table
 * and its parsing into options; each group of options is applied by its own
 * function. Values are checked here in option terms; what needs the loaded
 * scene is checked later (rbfrender_checks.c). */
#include "rbfrender.h"

#include "camera_orbit.h"
#include "cli_parse.h"
#include "legend.h"
#include "overlay_scale.h"
#include "param_options.h"
#include "scene_layers.h"
#include "tfn_colormap.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_FRAMES 10000
#define NOT_MINE (-1) /* an apply_*_option group: the option is another group's */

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
        "  --cell              draw the edges of the file's periodic cell\n"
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
    fprintf(f, "\nRender parameters (the library's table: its ranges, and the library's defaults\n"
               "where the lines above name none of this program's or the scene's preset):\n");
    rbft_param_options_help(f, NULL);
}

int usage_error(const char *fmt, const char *a, const char *b)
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
    O_AMPLITUDE_TOLERANCE, O_VIEW, O_NO_LIGHT, O_NO_SPHERES, O_SCALE_BAR, O_AXES, O_CELL,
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
    {"scale-bar", O_SCALE_BAR, 0},   {"axes", O_AXES, 0},              {"cell", O_CELL, 0},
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

#define BAD() usage_error("bad value '%s' for --%s", arg, def->name)
/* The scene: generator or file, how it is read, its BVH. */
static int apply_scene_option(options *o, const opt_def *def, const char *arg)
{
    rbft_desc *d = &o->d;
    rbft_error e;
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
    case O_READ:
        if (rbft_desc_read_option(d, def->name, arg, &e) != RBFT_OK) /* scene_layers.h */
            return usage_error("%s%s", e.message, "");
        return 0;
    default:
        return NOT_MINE;
    }
    return 0;
}

/* The camera, the orbit around its look-at and the fitted view. */
static int apply_camera_option(options *o, const opt_def *def, const char *arg)
{
    rbft_desc *d = &o->d;
    rbft_error e;
    double v[4];
    int a;
    switch (def->id) {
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
    case O_VIEW: {
        rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
        if (rbf_camera_fit_view(arg, NULL, &spec) != RBF_OK)
            return usage_error("--view: %s%s", rbf_last_error(), "");
        o->view = arg;
        break;
    }
    default:
        return NOT_MINE;
    }
    return 0;
}

/* The render parameters and modes. */
static int apply_render_option(options *o, const opt_def *def, const char *arg)
{
    rbft_desc *d = &o->d;
    rbft_error e;
    double v[4];
    int a;
    switch (def->id) {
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
    case O_REFERENCE:
        d->reference = 1;
        rbft_set_add(&d->set, RBFT_SET_REFERENCE);
        break;
    default:
        return NOT_MINE;
    }
    return 0;
}

/* The colour maps, their range and what is drawn over the image. */
static int apply_look_option(options *o, const opt_def *def, const char *arg)
{
    rbft_desc *d = &o->d;
    switch (def->id) {
    case O_TF:
        if (!copy_path(d->colormap, sizeof d->colormap, arg))
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_COLORMAP);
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
    case O_SCALE_BAR:
    case O_AXES:
    case O_CELL:
        if (!rbft_overlays_available())
            return usage_error("--%s needs cairo, and this rbfrender was built without it "
                               "(libcairo2-dev, RBFVOL_LEGEND_CAIRO=ON)%s", def->name, "");
        d->axes |= def->id == O_AXES;
        d->cell |= def->id == O_CELL;
        d->scale_bar |= def->id == O_SCALE_BAR;
        break;
    case O_LEGEND:
        d->legend = 1;
        rbft_set_add(&d->set, RBFT_SET_LEGEND);
        break;
    case O_LOG:
        d->log_scale = 1;
        rbft_set_add(&d->set, RBFT_SET_LOG);
        break;
    default:
        return NOT_MINE;
    }
    return 0;
}

/* What to write and how many frames, the defaults turned off, --help. */
static int apply_run_option(options *o, const opt_def *def, const char *arg)
{
    rbft_desc *d = &o->d;
    switch (def->id) {
    case O_FRAMES:
        if (!rbft_parse_int(arg, 1, MAX_FRAMES, &o->frames))
            return BAD();
        break;
    case O_OUTPUT:
        if (!copy_path(d->output, sizeof d->output, arg))
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_OUTPUT);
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
    case O_DEMO: o->demo = 1; break;
    case O_NO_LIGHT: o->no_light = 1; break;
    case O_NO_SPHERES: o->no_spheres = 1; break;
    case O_QUIET: o->quiet = 1; break;
    case O_HELP: usage(stdout); exit(0);
    case O_LIST_PARAMS: rbft_param_table_markdown(stdout); exit(0);
    default:
        return NOT_MINE;
    }
    return 0;
}
#undef BAD

/* Applies one option; returns 0 or EXIT_USAGE. */
static int apply_option(options *o, const opt_def *def, const char *arg)
{
    static int (*const groups[])(options *, const opt_def *, const char *) = {
        apply_scene_option, apply_camera_option, apply_render_option, apply_look_option,
        apply_run_option};
    size_t k;
    for (k = 0; k < sizeof groups / sizeof groups[0]; ++k) {
        int rc = groups[k](o, def, arg);
        if (rc != NOT_MINE)
            return rc;
    }
    return 0;
}

int parse_args(int argc, char **argv, options *o)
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
