/* rbfbench: times one scene through every SIMD backend the CPU supports, in
 * one process, alternating the backends frame by frame, and sets the result
 * against each backend's bare kernel rate and the double-precision reference.
 * `rbfbench --help` lists the options; docs/rbfbench.md explains the columns.
 *
 * Protocol: one warm-up frame per variant, then
 * --frames rounds in which every variant renders one frame (round-robin), so
 * that load from other tenants of the machine hits all variants alike; the
 * table reports the median and the minimum, and ratios of medians.
 *
 * Exit codes: 0 ok, 1 library or I/O error, 2 bad options. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "bench_subset.h"
#include "bench_variants.h"
#include "cli_parse.h"
#include "param_options.h"
#include "particle_file.h"
#include "rbfvol.h"
#include "scenes.h"
#include "tfn_colormap.h"

#define EXIT_LIB 1
#define EXIT_USAGE 2
#define MAX_FRAMES 1000
#define MAX_VALUES 32
#define KERNEL_REPS 3 /* kernel-rate measurements per backend, alternated; median */

/* ----------------------------------------------------------------- options */
typedef enum preset_id { PRESET_NONE = 0, PRESET_PEER, PRESET_CLUSTERED1M } preset_id;

typedef enum sweep_id {
    SWEEP_NONE = 0, SWEEP_DT, SWEEP_SIGMA, SWEEP_ALPHA_EXT, SWEEP_EXP, SWEEP_BUFFER_LEN,
    SWEEP_LEAF_SIZE, SWEEP_KERNEL, SWEEP_ADAPTIVE_STEPS, SWEEP_AMPLITUDE_TOLERANCE
} sweep_id;

static const char *const sweep_names[] = {"none", "dt", "sigma", "alpha-ext", "exp", "buffer-len",
                                          "leaf-size", "kernel", "adaptive-steps",
                                          "amplitude-tolerance"};

typedef struct options {
    preset_id preset;
    rbft_scene_kind kind;
    uint64_t n, seed;
    uint64_t subset; /* --subset: keep this many particles (0 = all) */
    const char *file, *format, *colormap;
    rbf_read_options read; /* --radius-mode etc. (particle_file.h) */
    int width, height, err_w, err_h, no_error;
    double dt, sigma, kappa, alpha_ext, kernel_seconds, adaptive_steps,
        amplitude_tolerance;
    int buffer_len, tile, threads, frames, leaf_size, drop_staged, build_only;
    rbf_bvh_quality quality;
    rbf_exp_mode exp_mode;
    unsigned backends; /* bit per rbf_isa */
    sweep_id sweep;
    double values[MAX_VALUES];
    int num_values;
    const char *json, *csv;
    int progress; /* -1 auto (stderr is a terminal), 0 off, 1 on */
    int quiet;
    int variants; /* --variants: every kernel variant on the scene (bench_variants.c) */
    unsigned variant_cases; /* --variant-cases: the variants --variants runs (0 = all) */
    /* which of the above were given (presets and scene defaults fill the rest) */
    rbf_kernel kernel;
    double target_error;          /* --target-error: plan the settings (0 = off) */
    rbf_error_plan plan;          /* what the plan chose */
    double plan_ms, plan_cpu_ms;  /* what planning took (wall, process CPU), once */
    int set_conv;                 /* --converged DT,SIGMA given */
    double conv_dt, conv_sigma;
    int baseline_grid;            /* --baseline grid */
    double spacings[MAX_VALUES];  /* --grid-spacing */
    int num_spacings;
    int set_kind, set_n, set_dt, set_sigma, set_kappa, set_alpha, set_buffer, set_tile,
        set_leaf, set_quality, set_backends, set_width, set_height, set_err;
} options;

static void usage(FILE *f)
{
    fprintf(f,
        "usage: rbfbench [options]\n"
        "Times one scene through every supported SIMD backend (alternating them\n"
        "frame by frame in one process) and reports ms/frame, speed-ups, samples/s,\n"
        "evaluations/s, efficiency against the bare kernel rate, BVH build time,\n"
        "memory, and error against the double-precision reference.\n"
        "\n"
        "Scene (default: --scene clustered --n 200000 --seed 1):\n"
        "  --preset NAME       peer | clustered1m (docs/rbfbench.md); options override it\n"
        "  --scene NAME        uniform | clustered | nanosphere\n"
        "  --n N               number of particles (suffix k or M allowed: 1M)\n"
        "  --seed S            generator seed\n"
        "  --file PATH         particle file instead of a built-in scene (any format:\n"
        "                      raw .rbfp, XYZ, PDB, LAMMPS, HDF5, .npy)\n"
        "  --subset N          keep N particles of the scene or file, a random subset\n"
        "                      seeded by --seed and nested across N (k/M suffixes); the\n"
        "                      camera, transfer function and dt stay the full set's\n"
        "%s"
        "  --bvh-quality Q     low | medium | high      --leaf-size N (1..32)\n"
        "\n"
        "Rendering (defaults: the scene's preset dt, sigma 2, kappa 1, alpha-ext 0.99):\n"
        "  --width W --height H   image size (default 1024 x 1024)\n"
        "  --dt DT --sigma S --kappa K --alpha-ext A\n"
        "  --buffer-len K --tile T\n"
        "  --threads N         worker threads, rendering and BVH build (default 0 = one per core)\n"
        "  --exp MODE          accurate | fast\n"
        "  --kernel K          gaussian | smooth (docs/accuracy.md)\n"
        "  --adaptive-steps F  steps grow with footprint and falling transmittance, up to\n"
        "                      F dt (3, 9, 27, ...; docs/accuracy.md); 0: fixed dt\n"
        "  --amplitude-tolerance E  supports end where a particle's term falls below E\n"
        "                      times the transfer function's range (docs/accuracy.md)\n"
        "  --target-error E    let the library choose sigma, dt, alpha-ext and exp for\n"
        "                      this max abs error; the error check then measures it\n"
        "                      against dt/8, sigma 6 (unless --converged is given)\n"
        "  --colormap LIST     one colour map per field, comma-separated (the last\n"
        "                      repeats): %s,\n"
        "                      or PATH.json[:MAP] (ParaView), over the preset's range\n"
        "\n"
        "Measurement:\n"
        "  --backends LIST     comma list of scalar,sse,avx2,avx512 or 'all'\n"
        "                      (default all the CPU supports; sweeps: the widest)\n"
        "  --frames N          timed frames per variant after one warm-up (default 7, >= 1)\n"
        "  --kernel-seconds S  length of each bare-kernel measurement (default 0.3)\n"
        "  --error-size W[xH]  resolution of the error check (default 128, same camera\n"
        "                      and aspect)      --no-error   skip the error check\n"
        "  --variants          time every kernel variant (lighting, attribute, exp,\n"
        "                      radius kind, fields) on the scene, widest backend\n"
        "                      (or each of --backends); wall and CPU ms per frame\n"
        "  --variant-cases LIST  only these variants (implies --variants): lean,\n"
        "                      lighting, attribute, lighting+attribute, exp-fast,\n"
        "                      other-radius, other-radius+lighting, two-fields, all\n"
        "  --sweep WHAT        dt | sigma | alpha-ext | exp | buffer-len | leaf-size |\n"
        "                      kernel | adaptive-steps | amplitude-tolerance: ms/frame\n"
        "                      and error for each value\n"
        "  --values LIST       sweep values (comma list; dt: world units)\n"
        "                      (--sweep kernel: gaussian,smooth; adaptive-steps: 1,3,9,27)\n"
        "  --converged DT[,SIGMA]  'conv' errors against a reference at this dt, no\n"
        "                      early termination, and each variant's own sigma and\n"
        "                      kernel, or the truncated Gaussian at SIGMA\n"
        "  --baseline grid     also time the structured-grid baseline (resampled,\n"
        "                      trilinear ray casting) at each --grid-spacing H[,H...]\n"
        "\n"
        "Output:\n"
        "  --json PATH|-  --csv PATH|-   machine-readable results (- = stdout; the\n"
        "                      text table then goes to stderr)\n"
        "  --progress | --no-progress    progress line on stderr (default: if a tty)\n"
        "  --quiet             no text table (with --json/--csv)\n"
        "  --drop-staged       commit with rbf_scene_set_keep_staged(scene, 0): the\n"
        "                      staged copies are freed after commit (staged_bytes 0)\n"
        "  --build-only        no rendering: commit the scene --frames times at each BVH\n"
        "                      quality (low, medium, high alternating; or --bvh-quality)\n"
        "                      and print build/commit wall ms, process CPU ms, particles/s\n"
        "  -h, --help          this text\n"
        "\n"
        "Exit status: 0 ok, 1 library or I/O error, 2 bad options.\n",
        rbft_read_options_help(), rbft_tfn_ramp_names());
}

static int usage_error(const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "rbfbench: ");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n");
    usage(stderr);
    return EXIT_USAGE;
}

static int parse_size(const char *s, int *w, int *h)
{
    char buf[64], *x;
    if (!s || strlen(s) >= sizeof buf)
        return 0;
    strcpy(buf, s);
    x = strchr(buf, 'x');
    if (!x)
        x = strchr(buf, 'X');
    if (!x) {
        *h = 0; /* follow the image's aspect */
        return rbft_parse_int(buf, 1, 65536, w);
    }
    *x = '\0';
    return rbft_parse_int(buf, 1, 65536, w) && rbft_parse_int(x + 1, 1, 65536, h);
}

static int parse_backends(const char *s, unsigned *mask)
{
    char buf[256], *tok, *save = NULL;
    if (!s || strlen(s) >= sizeof buf)
        return 0;
    strcpy(buf, s);
    *mask = 0;
    for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        rbf_isa isa;
        if (strcmp(tok, "all") == 0) {
            *mask |= (1u << RBF_ISA_COUNT) - 2u; /* every backend but auto */
            continue;
        }
        if (rbf_isa_from_name(tok, &isa) != RBF_OK || isa == RBF_ISA_AUTO)
            return 0;
        *mask |= 1u << isa;
    }
    return *mask != 0;
}

/* Exp modes by their value (rbf_exp_mode: accurate, fast). */
#define EXP_MODES 2

static const char *exp_name(rbf_exp_mode m) { return rbf_exp_mode_name(m); }

static int parse_exp(const char *s, rbf_exp_mode *out)
{
    return rbf_exp_mode_from_name(s, out) == RBF_OK;
}

/* 1 if the library accepts the mode: a kernel-rate run of a few microseconds. */
static int exp_supported(rbf_exp_mode m)
{
    double rate;
    return rbf_measure_kernel_rate(RBF_ISA_SCALAR, m, 1, 1e-6, &rate) == RBF_OK;
}

static int parse_values(const char *s, options *o)
{
    char buf[1024], *tok, *save = NULL;
    if (!s || strlen(s) >= sizeof buf)
        return 0;
    strcpy(buf, s);
    o->num_values = 0;
    for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        rbf_exp_mode m;
        double v;
        if (o->num_values == MAX_VALUES)
            return 0;
        rbf_kernel kn;
        if (parse_exp(tok, &m))
            v = (double)m;
        else if (rbf_kernel_from_name(tok, &kn) == RBF_OK)
            v = (double)kn;
        else if (!rbft_parse_double(tok, &v))
            return 0;
        o->values[o->num_values++] = v;
    }
    return o->num_values > 0;
}

enum opt_id {
    O_PRESET, O_SCENE, O_N, O_SEED, O_FILE, O_BVH_QUALITY, O_LEAF_SIZE, O_WIDTH, O_HEIGHT, O_DT,
    O_SIGMA, O_KAPPA, O_ALPHA_EXT, O_BUFFER_LEN, O_TILE, O_THREADS, O_EXP, O_BACKENDS, O_FRAMES,
    O_KERNEL_SECONDS, O_ERROR_SIZE, O_NO_ERROR, O_SWEEP, O_VALUES, O_JSON, O_CSV, O_PROGRESS,
    O_NO_PROGRESS, O_QUIET, O_DROP_STAGED, O_BUILD_ONLY, O_HELP, O_FORMAT, O_COLORMAP, O_READ,
    O_VARIANTS, O_KERNEL, O_CONVERGED, O_BASELINE, O_GRID_SPACING, O_TARGET_ERROR,
    O_ADAPTIVE_STEPS, O_AMPLITUDE_TOLERANCE, O_VARIANT_CASES, O_SUBSET
};

typedef struct opt_def {
    const char *name;
    int id, has_arg;
} opt_def;

static const opt_def opt_defs[] = {
    {"preset", O_PRESET, 1},       {"scene", O_SCENE, 1},
    {"n", O_N, 1},                 {"seed", O_SEED, 1},
    {"file", O_FILE, 1},           {"bvh-quality", O_BVH_QUALITY, 1},
    {"leaf-size", O_LEAF_SIZE, 1}, {"width", O_WIDTH, 1},
    {"height", O_HEIGHT, 1},       {"dt", O_DT, 1},
    {"sigma", O_SIGMA, 1},         {"kappa", O_KAPPA, 1},
    {"alpha-ext", O_ALPHA_EXT, 1}, {"buffer-len", O_BUFFER_LEN, 1},
    {"tile", O_TILE, 1},           {"threads", O_THREADS, 1},
    {"exp", O_EXP, 1},             {"backends", O_BACKENDS, 1},
    {"frames", O_FRAMES, 1},       {"kernel-seconds", O_KERNEL_SECONDS, 1},
    {"error-size", O_ERROR_SIZE, 1}, {"no-error", O_NO_ERROR, 0},
    {"sweep", O_SWEEP, 1},         {"values", O_VALUES, 1},
    {"json", O_JSON, 1},           {"csv", O_CSV, 1},
    {"progress", O_PROGRESS, 0},   {"no-progress", O_NO_PROGRESS, 0},
    {"quiet", O_QUIET, 0},         {"help", O_HELP, 0},
    {"drop-staged", O_DROP_STAGED, 0}, {"build-only", O_BUILD_ONLY, 0},
    {"format", O_FORMAT, 1},       {"colormap", O_COLORMAP, 1},
    {"variants", O_VARIANTS, 0},   {"variant-cases", O_VARIANT_CASES, 1},
    {"kernel", O_KERNEL, 1},       {"converged", O_CONVERGED, 1},
    {"baseline", O_BASELINE, 1},   {"grid-spacing", O_GRID_SPACING, 1},
    {"target-error", O_TARGET_ERROR, 1},
    {"adaptive-steps", O_ADAPTIVE_STEPS, 1},
    {"amplitude-tolerance", O_AMPLITUDE_TOLERANCE, 1},
    {"subset", O_SUBSET, 1},
};

/* A number for the library's parameter key, checked by its row (lib/params/params.c)
 * with the same message as rbfrender's; 0 or the usage exit code. */
static int param_arg(const char *key, const char *arg, const char *name, double *out)
{
    char opt[64];
    rbft_error e;
    snprintf(opt, sizeof opt, "--%s", name);
    if (!rbft_parse_double(arg, out))
        return usage_error("bad value '%s' for %s: expected a number", arg, opt);
    if (rbft_check_param(key, *out, opt, &e) != RBFT_OK)
        return usage_error("%s", e.message);
    return 0;
}

static int apply_option(options *o, const opt_def *def, const char *arg)
{
    rbft_error e;
    double v = 0.0;
    int i, rc;
#define BAD() usage_error("bad value '%s' for --%s", arg, def->name)
    switch (def->id) {
    case O_PRESET:
        if (strcmp(arg, "peer") == 0)
            o->preset = PRESET_PEER;
        else if (strcmp(arg, "clustered1m") == 0)
            o->preset = PRESET_CLUSTERED1M;
        else
            return usage_error("unknown preset '%s' (peer | clustered1m)", arg);
        break;
    case O_SCENE:
        if (rbft_scene_from_name(arg, &o->kind, &e) != RBFT_OK)
            return usage_error("%s", e.message);
        o->set_kind = 1;
        break;
    case O_N:
        if (!rbft_parse_count(arg, &o->n) || o->n < 1 || o->n > RBFT_MAX_PARTICLES)
            return BAD();
        o->set_n = 1;
        break;
    case O_SEED:
        if (!rbft_parse_count(arg, &o->seed))
            return BAD();
        break;
    case O_FILE: o->file = arg; break;
    case O_SUBSET:
        if (!rbft_parse_count(arg, &o->subset) || o->subset < 1 ||
            o->subset > RBFT_MAX_PARTICLES)
            return usage_error("--subset needs a particle count in [1, %llu], got '%s'",
                               (unsigned long long)RBFT_MAX_PARTICLES, arg);
        break;
    case O_FORMAT:
        if (rbft_format_check(arg, &e) != RBFT_OK)
            return usage_error("%s", e.message);
        o->format = arg;
        break;
    case O_COLORMAP: o->colormap = arg; break;
    case O_READ:
        if (rbft_read_option_apply(&o->read, def->name, arg, &e) != RBFT_OK)
            return usage_error("%s", e.message);
        break;
    case O_BVH_QUALITY:
        if (strcmp(arg, "low") == 0)
            o->quality = RBF_BVH_LOW;
        else if (strcmp(arg, "medium") == 0)
            o->quality = RBF_BVH_MEDIUM;
        else if (strcmp(arg, "high") == 0)
            o->quality = RBF_BVH_HIGH;
        else
            return BAD();
        o->set_quality = 1;
        break;
    case O_LEAF_SIZE:
        if ((rc = param_arg("leaf_size", arg, def->name, &v)) != 0)
            return rc;
        o->leaf_size = (int)v;
        o->set_leaf = 1;
        break;
    case O_WIDTH:
        if ((rc = param_arg("width", arg, def->name, &v)) != 0)
            return rc;
        o->width = (int)v;
        o->set_width = 1;
        break;
    case O_HEIGHT:
        if ((rc = param_arg("height", arg, def->name, &v)) != 0)
            return rc;
        o->height = (int)v;
        o->set_height = 1;
        break;
    case O_DT:
        if ((rc = param_arg("dt", arg, def->name, &v)) != 0)
            return rc;
        o->dt = v;
        o->set_dt = 1;
        break;
    case O_SIGMA:
        if ((rc = param_arg("sigma", arg, def->name, &v)) != 0)
            return rc;
        o->sigma = v;
        o->set_sigma = 1;
        break;
    case O_KAPPA:
        if ((rc = param_arg("kappa", arg, def->name, &v)) != 0)
            return rc;
        o->kappa = v;
        o->set_kappa = 1;
        break;
    case O_ALPHA_EXT:
        if ((rc = param_arg("alpha_ext", arg, def->name, &v)) != 0)
            return rc;
        o->alpha_ext = v;
        o->set_alpha = 1;
        break;
    case O_BUFFER_LEN:
        if ((rc = param_arg("buffer_len", arg, def->name, &v)) != 0)
            return rc;
        o->buffer_len = (int)v;
        o->set_buffer = 1;
        break;
    case O_TILE:
        if ((rc = param_arg("tile_size", arg, def->name, &v)) != 0)
            return rc;
        o->tile = (int)v;
        o->set_tile = 1;
        break;
    case O_THREADS:
        if ((rc = param_arg("threads", arg, def->name, &v)) != 0)
            return rc;
        o->threads = (int)v;
        break;
    case O_EXP:
        if (!parse_exp(arg, &o->exp_mode))
            return BAD();
        break;
    case O_BACKENDS:
        if (!parse_backends(arg, &o->backends))
            return BAD();
        o->set_backends = 1;
        break;
    case O_FRAMES:
        if (!rbft_parse_int(arg, 1, MAX_FRAMES, &o->frames))
            return BAD();
        break;
    case O_KERNEL_SECONDS:
        if (!rbft_parse_double(arg, &o->kernel_seconds) ||
            !(o->kernel_seconds > 0.0 && o->kernel_seconds <= 60.0))
            return BAD();
        break;
    case O_ERROR_SIZE:
        if (!parse_size(arg, &o->err_w, &o->err_h))
            return BAD();
        o->set_err = 1;
        break;
    case O_NO_ERROR: o->no_error = 1; break;
    case O_VARIANTS: o->variants = 1; break;
    case O_VARIANT_CASES:
        if ((o->variant_cases = rbft_variant_cases_parse(arg)) == 0)
            return usage_error("bad value '%s' for --%s (comma list of: %s)", arg, def->name,
                               rbft_variant_case_keys());
        o->variants = 1;
        break;
    case O_SWEEP:
        for (i = 1; i < (int)(sizeof sweep_names / sizeof *sweep_names); ++i)
            if (strcmp(arg, sweep_names[i]) == 0)
                o->sweep = (sweep_id)i;
        if (o->sweep == SWEEP_NONE)
            return BAD();
        break;
    case O_VALUES:
        if (!parse_values(arg, o))
            return BAD();
        break;
    case O_JSON: o->json = arg; break;
    case O_CSV: o->csv = arg; break;
    case O_PROGRESS: o->progress = 1; break;
    case O_NO_PROGRESS: o->progress = 0; break;
    case O_QUIET: o->quiet = 1; break;
    case O_DROP_STAGED: o->drop_staged = 1; break;
    case O_BUILD_ONLY: o->build_only = 1; break;
    case O_ADAPTIVE_STEPS:
        if ((rc = param_arg("adaptive_steps", arg, def->name, &v)) != 0)
            return rc;
        o->adaptive_steps = v;
        break;
    case O_AMPLITUDE_TOLERANCE:
        if ((rc = param_arg("amplitude_tolerance", arg, def->name, &v)) != 0)
            return rc;
        o->amplitude_tolerance = v;
        break;
    case O_KERNEL:
        if (rbf_kernel_from_name(arg, &o->kernel) != RBF_OK)
            return usage_error("unknown --kernel '%s' (gaussian | smooth)", arg);
        break;
    case O_CONVERGED: {
        double v[2];
        if (rbft_parse_double(arg, &v[0]))
            v[1] = 0.0; /* DT alone */
        else if (!rbft_parse_vec(arg, 2, v) || !(v[1] > 0.0 && v[1] <= 1000.0))
            return usage_error("--converged needs DT or DT,SIGMA (> 0), got '%s'", arg);
        if (!(v[0] > 0.0))
            return usage_error("--converged needs DT > 0, got '%s'", arg);
        o->conv_dt = v[0], o->conv_sigma = v[1], o->set_conv = 1;
        break;
    }
    case O_TARGET_ERROR:
        if ((rc = param_arg("target_error", arg, def->name, &v)) != 0)
            return rc;
        o->target_error = v;
        break;
    case O_BASELINE:
        if (strcmp(arg, "grid") != 0)
            return usage_error("unknown --baseline '%s' (grid)", arg);
        o->baseline_grid = 1;
        break;
    case O_GRID_SPACING: {
        char buf[512], *tok, *save = NULL;
        if (strlen(arg) >= sizeof buf)
            return BAD();
        strcpy(buf, arg);
        o->num_spacings = 0;
        for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save))
            if (o->num_spacings == MAX_VALUES ||
                !rbft_parse_double(tok, &o->spacings[o->num_spacings++]) ||
                !(o->spacings[o->num_spacings - 1] > 0.0))
                return BAD();
        break;
    }
    default: break;
    }
    return 0;
#undef BAD
}

/* Returns 0 to go on, -1 after --help, or EXIT_USAGE. */
static int parse_args(int argc, char **argv, options *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->kind = RBFT_SCENE_CLUSTERED;
    o->n = 200000;
    o->seed = 1;
    o->width = o->height = 1024;
    o->err_w = o->err_h = 128;
    o->sigma = 2.0;
    o->kappa = 1.0;
    o->alpha_ext = 0.99;
    const rbf_render_params lib = rbf_render_params_default();
    o->buffer_len = lib.buffer_len;
    o->tile = lib.tile_size;
    o->frames = 7;
    o->leaf_size = 32; /* the library's default (rbf_scene_create) */
    o->quality = RBF_BVH_MEDIUM;
    o->kernel_seconds = 0.3;
    o->progress = -1;
    o->format = "auto";
    o->read = rbf_read_options_default();
    for (i = 1; i < argc; ++i) {
        const char *a = argv[i], *arg = NULL, *eq;
        char name[64];
        size_t k, len;
        const opt_def *def = NULL;
        opt_def read_def;
        if (strcmp(a, "-h") == 0)
            a = "--help";
        if (strncmp(a, "--", 2) != 0)
            return usage_error("unexpected argument '%s'", a);
        a += 2;
        eq = strchr(a, '=');
        len = eq ? (size_t)(eq - a) : strlen(a);
        if (len >= sizeof name)
            return usage_error("unknown option '--%s'", a);
        memcpy(name, a, len);
        name[len] = '\0';
        for (k = 0; k < sizeof opt_defs / sizeof *opt_defs; ++k)
            if (strcmp(opt_defs[k].name, name) == 0)
                def = &opt_defs[k];
        read_def.name = name;
        read_def.id = O_READ;
        read_def.has_arg = rbft_read_option_arity(name);
        if (!def && read_def.has_arg >= 0)
            def = &read_def;
        if (!def)
            return usage_error("unknown option '--%s'", name);
        if (def->id == O_HELP) {
            usage(stdout);
            return -1;
        }
        if (def->has_arg) {
            if (eq)
                arg = eq + 1;
            else if (i + 1 < argc)
                arg = argv[++i];
            else
                return usage_error("--%s needs a value", name);
        } else if (eq) {
            return usage_error("--%s takes no value", name);
        }
        if (apply_option(o, def, arg))
            return EXIT_USAGE;
    }
    if (o->file && (o->set_kind || o->set_n))
        return usage_error("--file cannot be combined with --scene or --n");
    if (o->file && o->preset != PRESET_NONE)
        return usage_error("--file cannot be combined with --preset");
    if (o->json && o->csv && strcmp(o->json, "-") == 0 && strcmp(o->csv, "-") == 0)
        return usage_error("--json and --csv cannot both go to stdout");
    if (o->num_values && o->sweep == SWEEP_NONE)
        return usage_error("--values needs --sweep");
    if (o->baseline_grid != (o->num_spacings > 0))
        return usage_error("--baseline grid and --grid-spacing go together");
    if (o->sweep == SWEEP_KERNEL)
        for (i = 0; i < o->num_values; ++i)
            if (o->values[i] != floor(o->values[i]) || o->values[i] < RBF_KERNEL_GAUSSIAN ||
                o->values[i] > RBF_KERNEL_SMOOTH)
                return usage_error("--sweep kernel takes the values gaussian,smooth");
    if (o->sweep == SWEEP_EXP)
        for (i = 0; i < o->num_values; ++i)
            if (o->values[i] != floor(o->values[i]) || o->values[i] < 0 ||
                o->values[i] >= EXP_MODES)
                return usage_error("--sweep exp takes the values accurate,fast");
    return 0;
}

/* ---------------------------------------------------------------- machine */
static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static void cpu_model(char *out, size_t cap)
{
    char line[512];
    FILE *f = fopen("/proc/cpuinfo", "r");
    snprintf(out, cap, "unknown");
    if (!f)
        return;
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "model name", 10) == 0) {
            char *c = strchr(line, ':'), *e;
            if (c) {
                c += 1 + strspn(c + 1, " \t");
                e = c + strlen(c);
                while (e > c && (e[-1] == '\n' || e[-1] == ' '))
                    *--e = '\0';
                snprintf(out, cap, "%s", c);
            }
            break;
        }
    }
    fclose(f);
}

static int online_cpus(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (int)n;
}

/* The 1-minute load average when the run starts: how busy the shared machine was. */
static double load_average(void)
{
    double l = NAN;
    FILE *f = fopen("/proc/loadavg", "r");
    if (f) {
        if (fscanf(f, "%lf", &l) != 1)
            l = NAN;
        fclose(f);
    }
    return l;
}

static long peak_rss_kb(void)
{
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss : 0;
}

/* ---------------------------------------------------------------- progress */
static int g_progress;

static void progress(const char *fmt, ...)
{
    char line[160];
    va_list ap;
    if (!g_progress)
        return;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\r%-78.78s", line);
    fflush(stderr);
}

static void progress_done(void)
{
    if (g_progress) {
        fprintf(stderr, "\r%78s\r", "");
        fflush(stderr);
    }
}

/* ---------------------------------------------------------------- the scene */
typedef struct bench_scene {
    rbft_particles parts;
    rbf_camera camera;
    rbft_tfns tfns;
    rbf_tfn views[RBFT_MAX_FIELDS];
    int num_tfns;
    rbf_render_params params; /* base parameters (isa set per variant) */
    double mean_radius;
    int drop_staged;  /* --drop-staged */
    size_t full_n;    /* --subset: the particles of the whole scene (0: no subset) */
    char name[64];    /* scene kind or file name */
    char dt_note[160]; /* where dt came from */
    char tf_note[96];
} bench_scene;

static void peer_transfer_function(rbft_tfns *t)
{
    /* Over [0, 4]: black -> red -> yellow -> white, extinction A = value. */
    static const float pts[4][5] = {
        {0.0f, 0.0f, 0.0f, 0.0f, 0.0f},
        {4.0f / 3.0f, 1.0f, 0.0f, 0.0f, 4.0f / 3.0f},
        {8.0f / 3.0f, 1.0f, 1.0f, 0.0f, 8.0f / 3.0f},
        {4.0f, 1.0f, 1.0f, 1.0f, 4.0f},
    };
    int i, c;
    memset(t, 0, sizeof *t);
    t->count = 1;
    t->num_points[0] = 4;
    for (i = 0; i < 4; ++i) {
        t->points[0][i].x = pts[i][0];
        for (c = 0; c < 4; ++c)
            t->points[0][i].rgba[c] = pts[i][1 + c];
    }
}

static double mean_radius(const rbft_particles *p)
{
    double s = 0.0;
    size_t i;
    if (!p->radii)
        return p->radius;
    for (i = 0; i < p->n; ++i)
        s += p->radii[i];
    return s / (double)p->n;
}

/* --subset: after the camera, transfer functions and dt were set from the
 * whole scene, keep o->subset of its particles (bench_subset.h). On error the
 * particles are freed. Returns 0, EXIT_USAGE or EXIT_LIB. */
static int take_subset(const options *o, bench_scene *s)
{
    rbft_error e;
    const size_t full = s->parts.n;
    if (o->subset > (uint64_t)full) {
        progress_done();
        fprintf(stderr, "rbfbench: --subset %llu is more than the %zu particles of %s\n",
                (unsigned long long)o->subset, full, s->name);
        rbft_particles_free(&s->parts);
        return EXIT_USAGE;
    }
    progress("keeping %llu of %zu particles (--subset)", (unsigned long long)o->subset, full);
    if (rbft_particles_subset(&s->parts, (size_t)o->subset, o->seed, &e) != RBFT_OK) {
        progress_done();
        fprintf(stderr, "rbfbench: --subset: %s\n", e.message);
        rbft_particles_free(&s->parts);
        return e.status == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB;
    }
    s->full_n = full;
    return 0;
}

/* Builds the particles, camera, transfer functions and base parameters:
 * preset (or the scene's own preset) first, then explicit options. */
static int make_scene(options *o, bench_scene *s)
{
    rbft_error e;
    rbft_preset pre;
    rbft_status st;
    memset(s, 0, sizeof *s);
    if (o->preset == PRESET_PEER) {
        if (!o->set_kind)
            o->kind = RBFT_SCENE_UNIFORM;
        if (!o->set_n)
            o->n = 1000000;
    } else if (o->preset == PRESET_CLUSTERED1M) {
        if (!o->set_kind)
            o->kind = RBFT_SCENE_CLUSTERED;
        if (!o->set_n)
            o->n = 1000000;
    }
    if (o->file) {
        const char *slash = strrchr(o->file, '/');
        progress("reading %s", o->file);
        st = rbft_load_particles(o->file, o->format, &o->read, &s->parts, &e);
        if (st == RBFT_OK)
            st = rbft_particles_preset(&s->parts, &pre, &e);
        snprintf(s->name, sizeof s->name, "%s", slash ? slash + 1 : o->file);
    } else {
        progress("generating %s scene, N = %llu", rbft_scene_name(o->kind),
                 (unsigned long long)o->n);
        st = rbft_scene_generate(o->kind, o->n, o->seed, &s->parts, &e);
        if (st == RBFT_OK)
            st = rbft_scene_preset(o->kind, &s->parts, &pre, &e);
        snprintf(s->name, sizeof s->name, "%s", rbft_scene_name(o->kind));
    }
    if (st != RBFT_OK) {
        progress_done();
        rbft_particles_free(&s->parts);
        fprintf(stderr, "rbfbench: %s\n", e.message);
        return st == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB;
    }
    s->mean_radius = mean_radius(&s->parts);
    s->camera = pre.camera;
    s->tfns = pre.tfns;
    s->params = rbf_render_params_default();
    s->params.dt = pre.dt;
    snprintf(s->dt_note, sizeof s->dt_note, "scene preset");
    snprintf(s->tf_note, sizeof s->tf_note, "scene preset");
    if (o->preset == PRESET_PEER) {
        rbf_camera c;
        memset(&c, 0, sizeof c);
        c.projection = RBF_PERSPECTIVE;
        c.eye[0] = 0.5, c.eye[1] = 0.5, c.eye[2] = 2.5;
        c.look_at[0] = c.look_at[1] = c.look_at[2] = 0.5;
        c.up[1] = 1.0;
        c.fovy_degrees = 45.0;
        s->camera = c;
        peer_transfer_function(&s->tfns);
        snprintf(s->tf_note, sizeof s->tf_note,
                 "peer: [0,4] black-red-yellow-white, A = value");
        s->params.dt = (float)s->mean_radius;
        snprintf(s->dt_note, sizeof s->dt_note, "r (peer preset)");
        if (!o->set_sigma)
            o->sigma = 3.0;
        if (!o->set_alpha)
            o->alpha_ext = 0.99;
    } else if (o->preset == PRESET_CLUSTERED1M) {
        s->params.dt = (float)(0.5 * s->mean_radius);
        snprintf(s->dt_note, sizeof s->dt_note, "r/2, r = mean radius %.6g (clustered1m preset)",
                 s->mean_radius);
        if (!o->set_sigma)
            o->sigma = 2.0;
    }
    if (o->set_dt) {
        s->params.dt = (float)o->dt;
        snprintf(s->dt_note, sizeof s->dt_note, "--dt");
    }
    if (o->colormap) {
        /* The peer preset's transfer function spans [0, 4] with A = value. */
        int peer = o->preset == PRESET_PEER;
        if (rbft_colormap_list(o->colormap, (int)s->parts.num_fields, peer ? 0.0f : pre.tf_x0,
                               peer ? 4.0f : pre.tf_x1, peer ? 4.0f : pre.tf_amax, &s->tfns,
                               &e) != RBFT_OK) {
            rbft_particles_free(&s->parts);
            fprintf(stderr, "rbfbench: %s\n", e.message);
            return e.status == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB;
        }
        snprintf(s->tf_note, sizeof s->tf_note, "--colormap %.80s", o->colormap);
    }
    s->num_tfns = rbft_tfns_view(&s->tfns, s->views);
    if (o->subset) {
        const int rc = take_subset(o, s);
        if (rc)
            return rc;
    }
    s->params.width = o->width;
    s->params.height = o->height;
    s->params.sigma = (float)o->sigma;
    s->params.kappa = (float)o->kappa;
    s->params.alpha_ext = (float)o->alpha_ext;
    s->params.buffer_len = o->buffer_len;
    s->params.tile_size = o->tile;
    s->params.threads = o->threads;
    s->params.exp_mode = o->exp_mode;
    s->params.kernel = o->kernel;
    s->params.adaptive_steps = (float)o->adaptive_steps;
    s->params.amplitude_tolerance = (float)o->amplitude_tolerance;
    if (!o->set_err) {
        o->err_w = o->err_h = 128;
    }
    if (o->err_h == 0 || !o->set_err) {
        /* keep the aspect of the timed image, the longer side err_w */
        const int side = o->err_w;
        if (o->width >= o->height) {
            o->err_w = side;
            o->err_h = (int)fmax(1.0, floor((double)side * o->height / o->width + 0.5));
        } else {
            o->err_h = side;
            o->err_w = (int)fmax(1.0, floor((double)side * o->width / o->height + 0.5));
        }
    }
    return 0;
}

static int lib_error(const char *what)
{
    progress_done();
    fprintf(stderr, "rbfbench: %s: %s\n", what, rbf_last_error());
    return EXIT_LIB;
}

/* release: free s->parts once the scene has its copies (one commit only: at
 * 82M particles the generator's arrays are 1 GB the commit's peak need not hold). */
static int commit_scene(bench_scene *s, rbf_bvh_quality quality, int leaf, int release,
                        rbf_scene **out)
{
    rbf_scene *sc = NULL;
    *out = NULL;
    if (rbf_scene_create(&sc) != RBF_OK)
        return lib_error("rbf_scene_create");
    if (rbft_particles_apply(&s->parts, sc) != RBF_OK) {
        rbf_scene_release(sc);
        return lib_error("setting particles");
    }
    if (release)
        rbft_particles_free(&s->parts);
    if (rbf_scene_set_bvh_options(sc, quality, leaf) != RBF_OK) {
        rbf_scene_release(sc);
        return lib_error("rbf_scene_set_bvh_options");
    }
    if (s->drop_staged && rbf_scene_set_keep_staged(sc, 0) != RBF_OK) {
        rbf_scene_release(sc);
        return lib_error("rbf_scene_set_keep_staged");
    }
    if (rbf_scene_set_build_threads(sc, s->params.threads) != RBF_OK) {
        rbf_scene_release(sc);
        return lib_error("rbf_scene_set_build_threads");
    }
    if (rbf_scene_commit(sc) != RBF_OK) {
        rbf_scene_release(sc);
        return lib_error("rbf_scene_commit");
    }
    *out = sc;
    return 0;
}

static double cpu_ms(void)
{
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) != 0)
        return 0.0;
    return (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 +
           (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-3;
}

static int cmp_double(const void *a, const void *b); /* below */

/* --build-only: commits alternate between the qualities (same-run ratios on a
 * shared machine); build = the BVH alone (rbf_scene_info.build_ms), commit =
 * the whole rbf_scene_commit (centring, BVH, reordering), CPU = the process's
 * user + sys time during the commit (all threads). */
static int build_table(const options *o, const bench_scene *s)
{
    enum { MAXR = 64 };
    const char *names[] = {"low", "medium", "high"};
    double build[3][MAXR], commit[3][MAXR], cpu[3][MAXR];
    rbf_scene_info inf[3];
    const int reps = o->frames < MAXR ? o->frames : MAXR;
    const int q0 = o->set_quality ? (int)o->quality : 0, q1 = o->set_quality ? q0 : 2;
    for (int r = 0; r < reps; ++r)
        for (int q = q0; q <= q1; ++q) {
            rbf_scene *sc = NULL;
            progress("build %d/%d, quality %s", r + 1, reps, names[q]);
            if (rbf_scene_create(&sc) != RBF_OK)
                return lib_error("rbf_scene_create");
            if (rbft_particles_apply(&s->parts, sc) != RBF_OK ||
                rbf_scene_set_bvh_options(sc, (rbf_bvh_quality)q, o->leaf_size) != RBF_OK ||
                rbf_scene_set_build_threads(sc, o->threads) != RBF_OK ||
                (s->drop_staged && rbf_scene_set_keep_staged(sc, 0) != RBF_OK)) {
                rbf_scene_release(sc);
                return lib_error("setting up the scene");
            }
            const double c0 = cpu_ms(), t0 = now_ms();
            const rbf_status st = rbf_scene_commit(sc);
            const double t1 = now_ms(), c1 = cpu_ms();
            if (st != RBF_OK) {
                rbf_scene_release(sc);
                return lib_error("rbf_scene_commit");
            }
            rbf_scene_get_info(sc, &inf[q]);
            commit[q][r] = t1 - t0;
            build[q][r] = inf[q].build_ms;
            cpu[q][r] = c1 - c0;
            rbf_scene_release(sc);
        }
    progress_done();
    printf("build-only: %zu particles, leaf <= %d, %d commits per quality (medians), on %d "
           "threads of %d logical CPUs\n",
           s->parts.n, o->leaf_size, reps, o->threads ? o->threads : online_cpus(), online_cpus());
    printf("%-12s %10s %10s %11s %11s %9s %9s %9s %7s %8s\n", "quality", "build ms", "min ms",
           "commit ms", "CPU ms", "M/s wall", "M/CPU-s", "nodes", "depth", "B/part");
    for (int q = q0; q <= q1; ++q) {
        qsort(build[q], (size_t)reps, sizeof(double), cmp_double);
        qsort(commit[q], (size_t)reps, sizeof(double), cmp_double);
        qsort(cpu[q], (size_t)reps, sizeof(double), cmp_double);
        const double n = (double)s->parts.n;
        printf("build %-6s %10.1f %10.1f %11.1f %11.1f %9.2f %9.2f %9zu %7zu %8.2f\n", names[q],
               build[q][reps / 2], build[q][0], commit[q][reps / 2], cpu[q][reps / 2],
               n / (build[q][reps / 2] * 1e3), n / (cpu[q][reps / 2] * 1e3), inf[q].bvh_nodes,
               inf[q].bvh_depth, (double)(inf[q].bytes + inf[q].staged_bytes) / n);
    }
    return 0;
}

/* ---------------------------------------------------------------- variants */
typedef struct metrics {
    int valid;
    double rmse, max_abs, psnr; /* psnr = INFINITY for identical images */
} metrics;

/* One thing timed: a backend, possibly with one parameter changed (sweeps). */
typedef struct variant {
    const rbf_scene *scene;
    rbf_render_params params;
    double value;            /* swept value */
    int lanes, pw, ph;
    double *ms;              /* frames timed */
    double median, min, warmup_ms;
    rbf_render_stats stats;  /* of the last timed frame */
    double kernel_rate;      /* median bare-kernel lane-slot evaluations/s */
    metrics err_same;        /* vs the reference at the same parameters */
    metrics err_conv;        /* sweeps: vs the converged reference */
    double build_ms;
    size_t bytes;
} variant;

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median_of(const double *v, int n)
{
    double *t = malloc((size_t)n * sizeof *t), m;
    int i;
    if (!t)
        return v[0];
    for (i = 0; i < n; ++i)
        t[i] = v[i];
    qsort(t, (size_t)n, sizeof *t, cmp_double);
    m = n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
    free(t);
    return m;
}

static metrics compare(const rbf_framebuffer *a, const rbf_framebuffer *b)
{
    metrics m;
    int w, h;
    size_t i, n;
    const float *pa = rbf_framebuffer_pixels(a), *pb = rbf_framebuffer_pixels(b);
    double se = 0.0, mx = 0.0;
    rbf_framebuffer_size(a, &w, &h);
    n = (size_t)w * (size_t)h * 4u;
    for (i = 0; i < n; ++i) {
        const double d = fabs((double)pa[i] - (double)pb[i]);
        se += d * d;
        if (d > mx || d != d)
            mx = d;
    }
    m.valid = 1;
    m.rmse = sqrt(se / (double)n);
    m.max_abs = mx;
    /* peak 1: premultiplied RGBA of an emission-absorption image lies in [0, 1] */
    m.psnr = m.rmse > 0.0 ? -20.0 * log10(m.rmse) : INFINITY;
    return m;
}

/* Warm-up, then `frames` rounds over all variants. fb is width x height.
 * The warm-up frame counts the work (params.count_work: evaluations, slots,
 * particles; the counts of a frame do not depend on timing); the timed
 * frames do not, since counting costs 5-10% of a frame. */
static int time_variants(variant *v, int nv, int frames, const bench_scene *s,
                         rbf_framebuffer *fb)
{
    int f, i;
    for (i = 0; i < nv; ++i) {
        double t0;
        rbf_render_params counted = v[i].params;
        counted.count_work = 1;
        progress("warm-up %d/%d: %s", i + 1, nv, rbf_isa_name(v[i].params.isa));
        t0 = now_ms();
        if (rbf_render(v[i].scene, &s->camera, s->views, s->num_tfns, &counted, fb,
                       &v[i].stats) != RBF_OK)
            return lib_error("rbf_render");
        v[i].warmup_ms = now_ms() - t0;
    }
    for (f = 0; f < frames; ++f)
        for (i = 0; i < nv; ++i) {
            double t0;
            rbf_render_stats timed;
            rbf_render_params plain = v[i].params;
            plain.count_work = 0;
            progress("frame %d/%d: variant %d/%d (%s)", f + 1, frames, i + 1, nv,
                     rbf_isa_name(v[i].params.isa));
            t0 = now_ms();
            if (rbf_render(v[i].scene, &s->camera, s->views, s->num_tfns, &plain, fb,
                           &timed) != RBF_OK)
                return lib_error("rbf_render");
            v[i].ms[f] = now_ms() - t0;
        }
    for (i = 0; i < nv; ++i) {
        int k;
        v[i].median = median_of(v[i].ms, frames);
        v[i].min = v[i].ms[0];
        for (k = 1; k < frames; ++k)
            if (v[i].ms[k] < v[i].min)
                v[i].min = v[i].ms[k];
    }
    return 0;
}

/* Bare kernel rate per (backend, exp mode) used by the variants, measured
 * KERNEL_REPS times round-robin; the median is kept. */
static int measure_kernel_rates(variant *v, int nv, double seconds)
{
    double rates[RBF_ISA_COUNT][EXP_MODES][KERNEL_REPS];
    int need[RBF_ISA_COUNT][EXP_MODES], threads[RBF_ISA_COUNT][EXP_MODES];
    int r, a, e, i;
    memset(need, 0, sizeof need);
    for (i = 0; i < nv; ++i) {
        need[v[i].stats.isa][v[i].params.exp_mode] = 1;
        threads[v[i].stats.isa][v[i].params.exp_mode] = v[i].stats.threads;
    }
    for (r = 0; r < KERNEL_REPS; ++r)
        for (a = 0; a < RBF_ISA_COUNT; ++a)
            for (e = 0; e < EXP_MODES; ++e) {
                if (!need[a][e])
                    continue;
                progress("kernel rate %d/%d: %s, %s exp", r + 1, KERNEL_REPS,
                         rbf_isa_name((rbf_isa)a), exp_name((rbf_exp_mode)e));
                if (rbf_measure_kernel_rate((rbf_isa)a, (rbf_exp_mode)e, threads[a][e], seconds,
                                            &rates[a][e][r]) != RBF_OK)
                    return lib_error("rbf_measure_kernel_rate");
            }
    for (i = 0; i < nv; ++i)
        v[i].kernel_rate = median_of(rates[v[i].stats.isa][v[i].params.exp_mode], KERNEL_REPS);
    return 0;
}

/* References at the error resolution, cached by the parameters they depend on. */
typedef struct ref_entry {
    float dt, sigma, kappa, alpha_ext, adaptive_steps, amplitude_tolerance;
    rbf_kernel kernel;
    rbf_framebuffer *fb;
    double ms;
} ref_entry;

typedef struct ref_cache {
    ref_entry e[2 * MAX_VALUES + 2];
    int count;
    double total_ms;
} ref_cache;

static int get_reference(ref_cache *c, const bench_scene *s, const rbf_scene *scene,
                         const rbf_render_params *p, int w, int h, ref_entry **out)
{
    int i;
    rbf_render_params rp = *p;
    ref_entry *r;
    double t0;
    for (i = 0; i < c->count; ++i) {
        r = &c->e[i];
        if (r->dt == p->dt && r->sigma == p->sigma && r->kappa == p->kappa &&
            r->alpha_ext == p->alpha_ext && r->kernel == p->kernel &&
            r->adaptive_steps == p->adaptive_steps &&
            r->amplitude_tolerance == p->amplitude_tolerance) {
            *out = r;
            return 0;
        }
    }
    if (c->count == (int)(sizeof c->e / sizeof *c->e))
        return EXIT_LIB;
    r = &c->e[c->count];
    memset(r, 0, sizeof *r);
    r->dt = p->dt, r->sigma = p->sigma, r->kappa = p->kappa, r->alpha_ext = p->alpha_ext;
    r->kernel = p->kernel;
    r->adaptive_steps = p->adaptive_steps;
    r->amplitude_tolerance = p->amplitude_tolerance;
    rp.width = w, rp.height = h;
    if (rbf_framebuffer_create(w, h, &r->fb) != RBF_OK)
        return lib_error("rbf_framebuffer_create");
    progress("reference %dx%d (dt %g, sigma %g, alpha-ext %g, %s kernel) ...", w, h, p->dt,
             p->sigma, p->alpha_ext, rbf_kernel_name(p->kernel));
    t0 = now_ms();
    if (rbf_render_reference(scene, &s->camera, s->views, s->num_tfns, &rp, r->fb) != RBF_OK) {
        rbf_framebuffer_release(r->fb);
        return lib_error("rbf_render_reference");
    }
    r->ms = now_ms() - t0;
    c->total_ms += r->ms;
    ++c->count;
    *out = r;
    return 0;
}

static void free_references(ref_cache *c)
{
    int i;
    for (i = 0; i < c->count; ++i)
        rbf_framebuffer_release(c->e[i].fb);
    c->count = 0;
}

/* The setting of the swept parameter that the converged reference uses:
 * finer dt, wider support, no early termination. */
static rbf_render_params converged_params(const options *o, const rbf_render_params *p)
{
    rbf_render_params c = *p;
    int i;
    c.adaptive_steps = 0.0f; /* converged: every sample of the fixed grid */
    c.amplitude_tolerance = 0.0f; /* and every particle's whole support */
    if (o->set_conv) {
        /* DT alone: the variant's own sigma and kernel at a finer step */
        c.dt = (float)o->conv_dt;
        if (o->conv_sigma > 0.0) {
            c.sigma = (float)o->conv_sigma;
            c.kernel = RBF_KERNEL_GAUSSIAN;
        }
        c.alpha_ext = 1.0f;
    } else if (o->sweep == SWEEP_DT) {
        float lo = p->dt;
        for (i = 0; i < o->num_values; ++i)
            if ((float)o->values[i] < lo)
                lo = (float)o->values[i];
        c.dt = 0.5f * lo;
    } else if (o->sweep == SWEEP_SIGMA) {
        float hi = 4.0f;
        for (i = 0; i < o->num_values; ++i)
            if ((float)o->values[i] > hi)
                hi = (float)o->values[i];
        c.sigma = hi + 1.0f;
    } else if (o->sweep == SWEEP_ALPHA_EXT) {
        c.alpha_ext = 1.0f;
    }
    return c;
}

/* Is there a converged reference ('conv' errors) besides the same-parameter one? */
static int has_conv(const options *o)
{
    return o->set_conv || o->sweep == SWEEP_DT || o->sweep == SWEEP_SIGMA ||
           o->sweep == SWEEP_ALPHA_EXT || o->sweep == SWEEP_ADAPTIVE_STEPS ||
           o->sweep == SWEEP_AMPLITUDE_TOLERANCE;
}

static int measure_errors(variant *v, int nv, const options *o, const bench_scene *s,
                          ref_cache *refs, rbf_render_params *conv_out)
{
    rbf_framebuffer *fb = NULL;
    rbf_render_params conv;
    ref_entry *rc = NULL, *rs = NULL;
    int i, rv;
    if (rbf_framebuffer_create(o->err_w, o->err_h, &fb) != RBF_OK)
        return lib_error("rbf_framebuffer_create");
    conv = converged_params(o, &v[0].params);
    *conv_out = conv;
    for (i = 0; i < nv; ++i) {
        conv = converged_params(o, &v[i].params);
        if (has_conv(o) &&
            (rv = get_reference(refs, s, v[i].scene, &conv, o->err_w, o->err_h, &rc)) != 0) {
            rbf_framebuffer_release(fb);
            return rv;
        }
        rbf_render_params p = v[i].params;
        p.width = o->err_w;
        p.height = o->err_h;
        if ((rv = get_reference(refs, s, v[i].scene, &v[i].params, o->err_w, o->err_h, &rs)) !=
            0) {
            rbf_framebuffer_release(fb);
            return rv;
        }
        progress("error check %d/%d: %s", i + 1, nv, rbf_isa_name(p.isa));
        if (rbf_render(v[i].scene, &s->camera, s->views, s->num_tfns, &p, fb, NULL) != RBF_OK) {
            rbf_framebuffer_release(fb);
            return lib_error("rbf_render (error check)");
        }
        v[i].err_same = compare(fb, rs->fb);
        v[i].err_conv = rc ? compare(fb, rc->fb) : v[i].err_same;
    }
    rbf_framebuffer_release(fb);
    return 0;
}

/* ----------------------------------------------------------- grid baseline */
/* One grid spacing of --baseline grid: resampled once, then timed like a
 * variant (warm-up, then --frames frames; after the RBF variants, not
 * interleaved with them), and its error measured against the same references. */
typedef struct grid_result {
    double spacing;
    rbf_grid_info info;
    double median, min;
    uint64_t samples;
    metrics err_same, err_conv;
} grid_result;

static int run_grid_baseline(const options *o, const bench_scene *s, const rbf_scene *scene,
                             ref_cache *refs, const rbf_render_params *conv, grid_result *out)
{
    rbf_framebuffer *fb = NULL, *efb = NULL;
    double *ms = malloc((size_t)o->frames * sizeof *ms);
    int i, f, rv = 0;
    if (!ms)
        return EXIT_LIB;
    if (rbf_framebuffer_create(s->params.width, s->params.height, &fb) != RBF_OK ||
        rbf_framebuffer_create(o->err_w, o->err_h, &efb) != RBF_OK) {
        rv = lib_error("rbf_framebuffer_create");
        goto done;
    }
    for (i = 0; i < o->num_spacings && rv == 0; ++i) {
        grid_result *r = &out[i];
        rbf_grid *g = NULL;
        rbf_render_stats st;
        rbf_render_params p = s->params, ep;
        memset(r, 0, sizeof *r);
        r->spacing = o->spacings[i];
        progress("grid baseline %d/%d: resampling at spacing %g", i + 1, o->num_spacings,
                 r->spacing);
        if (rbf_grid_create(scene, r->spacing, &p, &g) != RBF_OK ||
            rbf_grid_get_info(g, &r->info) != RBF_OK) {
            rv = lib_error("rbf_grid_create");
            break;
        }
        for (f = -1; f < o->frames && rv == 0; ++f) {
            progress("grid baseline %d/%d: frame %d/%d", i + 1, o->num_spacings, f + 1, o->frames);
            if (rbf_render_grid(g, &s->camera, s->views, s->num_tfns, &p, fb, &st) != RBF_OK)
                rv = lib_error("rbf_render_grid");
            else if (f >= 0)
                ms[f] = st.ms;
        }
        if (rv == 0) {
            r->median = median_of(ms, o->frames);
            r->min = ms[0];
            for (f = 1; f < o->frames; ++f)
                r->min = ms[f] < r->min ? ms[f] : r->min;
            r->samples = st.samples;
        }
        if (rv == 0 && !o->no_error) {
            ref_entry *rs = NULL, *rc = NULL;
            ep = p;
            ep.width = o->err_w, ep.height = o->err_h;
            if ((rv = get_reference(refs, s, scene, &p, o->err_w, o->err_h, &rs)) == 0 &&
                has_conv(o))
                rv = get_reference(refs, s, scene, conv, o->err_w, o->err_h, &rc);
            if (rv == 0 && rbf_render_grid(g, &s->camera, s->views, s->num_tfns, &ep, efb, NULL) !=
                               RBF_OK)
                rv = lib_error("rbf_render_grid (error check)");
            if (rv == 0) {
                r->err_same = compare(efb, rs->fb);
                r->err_conv = rc ? compare(efb, rc->fb) : r->err_same;
            }
        }
        rbf_grid_release(g);
    }
done:
    rbf_framebuffer_release(fb);
    rbf_framebuffer_release(efb);
    free(ms);
    return rv;
}

/* ---------------------------------------------------------------- output */
typedef struct run_info {
    char cpu[256];
    int cpus;
    double load_start, load_end; /* 1-minute load average */
    char command[2048];
    const options *o;
    const bench_scene *s;
    rbf_scene_info info; /* of the base scene */
    int threads;         /* threads that ran */
    const char *skipped; /* backends asked for but not supported */
    double ref_ms;
    int ref_count;
    rbf_render_params conv;
    long rss_kb;
    const grid_result *grid; /* --baseline grid: one per spacing */
    int num_grid;
} run_info;

static double ratio_to(const variant *v, int nv, int i, rbf_isa base)
{
    int k;
    for (k = 0; k < nv; ++k)
        if (v[k].params.isa == base && v[k].value == v[i].value)
            return v[k].median / v[i].median;
    return NAN;
}

static double evals_per_s(const variant *v)
{
    return (double)v->stats.evaluations / (v->median * 1e-3);
}

/* The best SIMD mask efficiency the backend's packet shape allows: a kernel
 * that computed only the rows some lane needs. The efficiency figure cannot
 * exceed it while the kernel runs no faster than the bare kernel rate. */
static double mask_bound(const variant *v)
{
    int lanes, w, h;
    rbf_isa_packet_shape(v->params.isa, &lanes, &w, &h);
    return v->stats.kernel_rows_reached
               ? (double)v->stats.evaluations / ((double)v->stats.kernel_rows_reached * lanes)
               : NAN;
}

static double samples_per_s(const variant *v)
{
    return (double)v->stats.samples / (v->median * 1e-3);
}

static void fmt_num(char *buf, size_t cap, const char *fmt, double x)
{
    if (isnan(x))
        snprintf(buf, cap, "-");
    else if (isinf(x))
        snprintf(buf, cap, "inf");
    else
        snprintf(buf, cap, fmt, x);
}

static const char *value_label(const options *o, double value, char *buf, size_t cap)
{
    if (o->sweep == SWEEP_EXP)
        snprintf(buf, cap, "%s", exp_name((rbf_exp_mode)(int)value));
    else if (o->sweep == SWEEP_KERNEL)
        snprintf(buf, cap, "%s", rbf_kernel_name((rbf_kernel)(int)value));
    else if (o->sweep == SWEEP_BUFFER_LEN || o->sweep == SWEEP_LEAF_SIZE)
        snprintf(buf, cap, "%d", (int)value);
    else
        snprintf(buf, cap, "%.6g", value);
    return buf;
}

static void print_header(FILE *f, const run_info *ri)
{
    const options *o = ri->o;
    const bench_scene *s = ri->s;
    const rbf_render_params *p = &s->params;
    const rbf_camera *c = &s->camera;
    fprintf(f, "rbfbench  %s\n", ri->command);
    fprintf(f, "cpu       %s, %d logical CPUs, %d threads ran; load average %.2f at start, "
               "%.2f at end\n",
            ri->cpu, ri->cpus, ri->threads, ri->load_start, ri->load_end);
    if (o->preset != PRESET_NONE)
        fprintf(f, "preset    %s\n", o->preset == PRESET_PEER ? "peer" : "clustered1m");
    fprintf(f, "scene     %s, N = %zu, seed %llu, %u field(s), %s radius (mean %.6g, max %.6g)\n",
            s->name, ri->info.num_particles, (unsigned long long)o->seed, ri->info.num_fields,
            ri->info.per_particle_radius ? "per-particle" : "one", s->mean_radius,
            ri->info.max_radius);
    if (s->full_n)
        fprintf(f, "subset    %zu of the %zu particles (--subset, seed %llu); camera, transfer "
                   "function, dt and mean radius are the full set's\n",
                ri->info.num_particles, s->full_n, (unsigned long long)o->seed);
    fprintf(f, "bvh       %.1f ms build, %zu nodes, %zu leaves, depth %zu, leaf <= %d; "
               "scene+BVH %.1f MB = %.1f B/particle (+ %.1f MB of the setters' copies)\n",
            ri->info.build_ms, ri->info.bvh_nodes, ri->info.bvh_leaves, ri->info.bvh_depth,
            o->leaf_size, ri->info.bytes / 1048576.0,
            (double)ri->info.bytes / (double)ri->info.num_particles,
            ri->info.staged_bytes / 1048576.0);
    fprintf(f, "camera    %s eye (%g, %g, %g) look-at (%g, %g, %g) up (%g, %g, %g) fovy %g\n",
            c->projection == RBF_PERSPECTIVE ? "perspective" : "orthographic", c->eye[0],
            c->eye[1], c->eye[2], c->look_at[0], c->look_at[1], c->look_at[2], c->up[0], c->up[1],
            c->up[2], c->projection == RBF_PERSPECTIVE ? c->fovy_degrees : c->height);
    fprintf(f, "render    %dx%d, dt %.6g (%s), sigma %g, kappa %g, alpha-ext %g, buffer-len %d, "
               "tile %d, exp %s, kernel %s, no lighting\n",
            p->width, p->height, p->dt, s->dt_note, p->sigma, p->kappa, p->alpha_ext,
            p->buffer_len, p->tile_size, exp_name(p->exp_mode), rbf_kernel_name(p->kernel));
    fprintf(f, "tfn       %s\n", s->tf_note);
    if (o->target_error > 0.0)
        fprintf(f, "target    max abs error %g: chose sigma %g, dt %g, alpha-ext %g, exp %s; "
                   "predicted %.3g (truncation %.2g + step %.2g + termination %.2g; %d pilot "
                   "renders at %dx%d; first dt from the smallest radius on screen, %.3g)\n",
                o->target_error, o->plan.sigma, o->plan.dt, o->plan.alpha_ext,
                exp_name(o->plan.exp_mode), o->plan.predicted, o->plan.truncation, o->plan.step,
                o->plan.termination, o->plan.pilot_renders, o->plan.pilot_width,
                o->plan.pilot_height, o->plan.min_radius);
    if (o->target_error > 0.0)
        fprintf(f, "planning  %.1f ms wall, %.1f ms CPU, once (the frames below render the "
                   "chosen settings; rbf_render with target_error plans at every call)\n",
                o->plan_ms, o->plan_cpu_ms);
    fprintf(f, "timing    %d timed frames per variant after 1 warm-up, variants alternated "
               "round-robin; kernel rate: median of %d x %.2g s\n",
            o->frames, KERNEL_REPS, o->kernel_seconds);
    if (ri->skipped && *ri->skipped)
        fprintf(f, "skipped   %s (not supported by this CPU/OS)\n", ri->skipped);
}

static void print_table(FILE *f, const run_info *ri, const variant *v, int nv)
{
    const options *o = ri->o;
    int i;
    char a[32], b[32], c[32], d[32], e[32], g[32];
    print_header(f, ri);
    fprintf(f, "\n");
    if (o->sweep == SWEEP_NONE) {
        fprintf(f, "%-7s %5s %6s %10s %10s %9s %7s %11s %10s %10s %6s %8s %7s %6s\n", "backend",
                "lanes", "packet", "median ms", "min ms", "x scalar", "x sse", "Msamples/s",
                "Gevals/s", "kernel G/s", "eff", "BVH ms", "MB", "B/part");
        for (i = 0; i < nv; ++i) {
            char shape[16];
            snprintf(shape, sizeof shape, "%dx%d", v[i].pw, v[i].ph);
            fmt_num(a, sizeof a, "%.2f", ratio_to(v, nv, i, RBF_ISA_SCALAR));
            fmt_num(b, sizeof b, "%.2f", ratio_to(v, nv, i, RBF_ISA_SSE));
            fprintf(f, "%-7s %5d %6s %10.1f %10.1f %9s %7s %11.1f %10.4g %10.4g %5.1f%% %8.1f "
                       "%7.1f %6.1f\n",
                    rbf_isa_name(v[i].params.isa), v[i].lanes, shape, v[i].median, v[i].min, a, b,
                    samples_per_s(&v[i]) * 1e-6, evals_per_s(&v[i]) * 1e-9,
                    v[i].kernel_rate * 1e-9, 100.0 * evals_per_s(&v[i]) / v[i].kernel_rate,
                    v[i].build_ms, v[i].bytes / 1048576.0,
                    (double)v[i].bytes / (double)ri->info.num_particles);
        }
        if (o->target_error > 0.0) /* what a frame that plans costs more */
            fprintf(f, "\nplanning / median frame (%s): %.3f wall\n",
                    rbf_isa_name(v[nv - 1].params.isa), o->plan_ms / v[nv - 1].median);
        fprintf(f, "\nper frame: %llu samples, %llu evaluations (%.2f per sample), %llu "
                   "particles added, %llu nodes visited, %llu passes (%s)\n",
                (unsigned long long)v[nv - 1].stats.samples,
                (unsigned long long)v[nv - 1].stats.evaluations,
                (double)v[nv - 1].stats.evaluations / (double)v[nv - 1].stats.samples,
                (unsigned long long)v[nv - 1].stats.particles_visited,
                (unsigned long long)v[nv - 1].stats.nodes_visited,
                (unsigned long long)v[nv - 1].stats.passes, rbf_isa_name(v[nv - 1].params.isa));
        for (i = 0; i + 1 < nv; ++i)
            if (v[i].stats.evaluations != v[nv - 1].stats.evaluations ||
                v[i].stats.samples != v[nv - 1].stats.samples)
                fprintf(f, "           %s: %llu samples, %llu evaluations\n",
                        rbf_isa_name(v[i].params.isa), (unsigned long long)v[i].stats.samples,
                        (unsigned long long)v[i].stats.evaluations);
        fprintf(f, "SIMD mask efficiency (evaluations / lane-sample slots the kernel computed):");
        for (i = 0; i < nv; ++i)
            fprintf(f, " %s %.3f", rbf_isa_name(v[i].params.isa),
                    v[i].stats.kernel_slots
                        ? (double)v[i].stats.evaluations / (double)v[i].stats.kernel_slots
                        : 0.0);
        fprintf(f, "\n  best the packet shape allows (evaluations / (reached rows x lanes)):");
        for (i = 0; i < nv; ++i)
            fprintf(f, " %s %.3f", rbf_isa_name(v[i].params.isa), mask_bound(&v[i]));
        fprintf(f, "\n");
        if (!o->no_error) {
            fprintf(f, "\nerror vs rbf_render_reference (double, direct method) at %dx%d, same "
                       "camera and parameters; premultiplied RGBA (reference: %.1f s):\n",
                    o->err_w, o->err_h, ri->ref_ms * 1e-3);
            fprintf(f, "%-7s %12s %12s %9s", "backend", "RMSE", "max abs", "PSNR dB");
            if (o->set_conv)
                fprintf(f, " %12s %12s   (conv: dt %g, sigma %g, %s, alpha-ext 1)",
                        "RMSE conv", "maxabs conv", ri->conv.dt, ri->conv.sigma,
                        rbf_kernel_name(ri->conv.kernel));
            fprintf(f, "\n");
            for (i = 0; i < nv; ++i) {
                fmt_num(a, sizeof a, "%.2f", v[i].err_same.psnr);
                fprintf(f, "%-7s %12.3e %12.3e %9s", rbf_isa_name(v[i].params.isa),
                        v[i].err_same.rmse, v[i].err_same.max_abs, a);
                if (o->set_conv)
                    fprintf(f, " %12.3e %12.3e", v[i].err_conv.rmse, v[i].err_conv.max_abs);
                fprintf(f, "\n");
            }
            for (i = 0; i < nv && o->target_error > 0.0; ++i)
                fprintf(f, "target    %s: measured max abs %.3g vs target %g (predicted %.3g): %s\n",
                        rbf_isa_name(v[i].params.isa), v[i].err_conv.max_abs, o->target_error,
                        o->plan.predicted, v[i].err_conv.max_abs <= o->target_error ? "met" : "NOT met");
        }
    } else {
        const int conv = has_conv(o);
        fprintf(f, "sweep     %s over %d values", sweep_names[o->sweep], o->num_values);
        if (o->sweep == SWEEP_LEAF_SIZE)
            fprintf(f, " (one BVH per value, built up front)");
        fprintf(f, "\n");
        if (!o->no_error) {
            fprintf(f, "error     at %dx%d vs rbf_render_reference", o->err_w, o->err_h);
            if (o->set_conv && o->conv_sigma > 0.0)
                fprintf(f, " converged at dt = %g, sigma = %g, gaussian, alpha-ext 1 ('conv') "
                           "and at the same parameters ('same')",
                        ri->conv.dt, ri->conv.sigma);
            else if (o->set_conv)
                fprintf(f, " converged at dt = %g, alpha-ext 1, each variant's sigma and kernel "
                           "('conv') and at the same parameters ('same')", ri->conv.dt);
            else if (conv)
                fprintf(f, " converged at %s = %g ('conv', the answer the knob trades "
                           "against) and at the same parameters ('same', float/kernel error)",
                        sweep_names[o->sweep],
                        o->sweep == SWEEP_DT    ? ri->conv.dt
                        : o->sweep == SWEEP_SIGMA ? ri->conv.sigma
                        : o->sweep == SWEEP_ADAPTIVE_STEPS ? ri->conv.adaptive_steps
                        : o->sweep == SWEEP_AMPLITUDE_TOLERANCE ? ri->conv.amplitude_tolerance
                                                  : ri->conv.alpha_ext);
            fprintf(f, "; %d reference(s), %.1f s\n", ri->ref_count, ri->ref_ms * 1e-3);
        }
        fprintf(f, "\n%-10s %-7s %10s %10s %8s %11s %10s %6s", sweep_names[o->sweep], "backend",
                "median ms", "min ms", "x first", "Msamples/s", "Gevals/s", "eff");
        if (o->sweep == SWEEP_LEAF_SIZE)
            fprintf(f, " %8s %7s", "BVH ms", "MB");
        if (!o->no_error) {
            fprintf(f, " %12s %12s %9s", conv ? "RMSE conv" : "RMSE", conv ? "maxabs conv" : "max abs",
                    conv ? "PSNR conv" : "PSNR dB");
            if (conv)
                fprintf(f, " %12s", "RMSE same");
        }
        fprintf(f, "\n");
        for (i = 0; i < nv; ++i) {
            int k;
            double first = NAN;
            for (k = 0; k < nv; ++k)
                if (v[k].params.isa == v[i].params.isa) {
                    first = v[k].median / v[i].median;
                    break;
                }
            fmt_num(a, sizeof a, "%.2f", first);
            fprintf(f, "%-10s %-7s %10.1f %10.1f %8s %11.1f %10.4g %5.1f%%",
                    value_label(o, v[i].value, g, sizeof g), rbf_isa_name(v[i].params.isa),
                    v[i].median, v[i].min, a, samples_per_s(&v[i]) * 1e-6,
                    evals_per_s(&v[i]) * 1e-9, 100.0 * evals_per_s(&v[i]) / v[i].kernel_rate);
            if (o->sweep == SWEEP_LEAF_SIZE)
                fprintf(f, " %8.1f %7.1f", v[i].build_ms, v[i].bytes / 1048576.0);
            if (!o->no_error) {
                fmt_num(b, sizeof b, "%.2f", v[i].err_conv.psnr);
                fmt_num(c, sizeof c, "%.3e", v[i].err_conv.rmse);
                fmt_num(d, sizeof d, "%.3e", v[i].err_conv.max_abs);
                fprintf(f, " %12s %12s %9s", c, d, b);
                if (conv) {
                    fmt_num(e, sizeof e, "%.3e", v[i].err_same.rmse);
                    fprintf(f, " %12s", e);
                }
            }
            fprintf(f, "\n");
        }
    }
    if (ri->num_grid) {
        fprintf(f, "\ngrid baseline (resampled onto a regular grid, trilinear ray casting, same "
                   "dt, camera, transfer function; timed after the RBF variants)\n");
        fprintf(f, "%10s %16s %9s %12s %10s %10s %12s %12s", "spacing", "nodes", "grid MB",
                "resample ms", "median ms", "min ms", "RMSE", "max abs");
        if (has_conv(o))
            fprintf(f, " %12s", "RMSE conv");
        fprintf(f, "\n");
        for (i = 0; i < ri->num_grid; ++i) {
            const grid_result *r = &ri->grid[i];
            char dims[48];
            snprintf(dims, sizeof dims, "%dx%dx%d", r->info.dims[0], r->info.dims[1],
                     r->info.dims[2]);
            fmt_num(a, sizeof a, "%.3e", r->err_same.valid ? r->err_same.rmse : NAN);
            fmt_num(b, sizeof b, "%.3e", r->err_same.valid ? r->err_same.max_abs : NAN);
            fprintf(f, "%10.4g %16s %9.1f %12.1f %10.1f %10.1f %12s %12s", r->spacing, dims,
                    r->info.bytes / 1048576.0, r->info.resample_ms, r->median, r->min, a, b);
            if (has_conv(o)) {
                fmt_num(c, sizeof c, "%.3e", r->err_conv.valid ? r->err_conv.rmse : NAN);
                fprintf(f, " %12s", c);
            }
            fprintf(f, "\n");
        }
    }
    fprintf(f, "\npeak RSS %.1f MB\n", ri->rss_kb / 1024.0);
}

static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; ++s) {
        const unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\')
            fprintf(f, "\\%c", ch);
        else if (ch < 0x20)
            fprintf(f, "\\u%04x", ch);
        else
            fputc(ch, f);
    }
    fputc('"', f);
}

static void json_num(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "%.9g", x);
    else
        fprintf(f, "null");
}

static void json_metrics(FILE *f, const char *name, const metrics *m)
{
    fprintf(f, ", \"%s\": ", name);
    if (!m->valid) {
        fprintf(f, "null");
        return;
    }
    fprintf(f, "{\"rmse\": ");
    json_num(f, m->rmse);
    fprintf(f, ", \"max_abs\": ");
    json_num(f, m->max_abs);
    fprintf(f, ", \"psnr_db\": ");
    json_num(f, m->psnr);
    fprintf(f, "}");
}

static void write_json(FILE *f, const run_info *ri, const variant *v, int nv)
{
    const options *o = ri->o;
    const bench_scene *s = ri->s;
    const rbf_render_params *p = &s->params;
    const rbf_camera *c = &s->camera;
    int i, k;
    fprintf(f, "{\n  \"tool\": \"rbfbench\",\n  \"command\": ");
    json_string(f, ri->command);
    fprintf(f, ",\n  \"cpu\": {\"model\": ");
    json_string(f, ri->cpu);
    fprintf(f, ", \"logical_cpus\": %d, \"load_average_start\": ", ri->cpus);
    json_num(f, ri->load_start);
    fprintf(f, ", \"load_average_end\": ");
    json_num(f, ri->load_end);
    fprintf(f, "},\n  \"threads\": %d,\n", ri->threads);
    fprintf(f, "  \"preset\": ");
    if (o->preset == PRESET_NONE)
        fprintf(f, "null");
    else
        json_string(f, o->preset == PRESET_PEER ? "peer" : "clustered1m");
    fprintf(f, ",\n  \"scene\": {\"name\": ");
    json_string(f, s->name);
    fprintf(f, ", \"n\": %zu, \"seed\": %llu, \"num_fields\": %u, \"mean_radius\": ",
            ri->info.num_particles, (unsigned long long)o->seed, ri->info.num_fields);
    json_num(f, s->mean_radius);
    fprintf(f, ", \"max_radius\": ");
    json_num(f, ri->info.max_radius);
    fprintf(f, ", \"bvh_build_ms\": ");
    json_num(f, ri->info.build_ms);
    fprintf(f, ", \"bvh_nodes\": %zu, \"bvh_leaves\": %zu, \"bvh_depth\": %zu, \"leaf_size\": %d, "
               "\"bytes\": %zu, \"bytes_per_particle\": ",
            ri->info.bvh_nodes, ri->info.bvh_leaves, ri->info.bvh_depth, o->leaf_size,
            ri->info.bytes);
    json_num(f, (double)ri->info.bytes / (double)ri->info.num_particles);
    fprintf(f, ", \"staged_bytes\": %zu", ri->info.staged_bytes);
    if (s->full_n)
        fprintf(f, ", \"subset_of\": %zu", s->full_n);
    fprintf(f, "},\n  \"camera\": {\"projection\": \"%s\", \"eye\": [%g, %g, %g], \"look_at\": "
               "[%g, %g, %g], \"up\": [%g, %g, %g], \"fovy_degrees\": %g},\n",
            c->projection == RBF_PERSPECTIVE ? "perspective" : "orthographic", c->eye[0],
            c->eye[1], c->eye[2], c->look_at[0], c->look_at[1], c->look_at[2], c->up[0], c->up[1],
            c->up[2], c->fovy_degrees);
    fprintf(f, "  \"params\": {\"width\": %d, \"height\": %d, \"dt\": %.9g, \"dt_source\": ",
            p->width, p->height, p->dt);
    json_string(f, s->dt_note);
    fprintf(f, ", \"sigma\": %g, \"kappa\": %g, \"alpha_ext\": %g, \"buffer_len\": %d, "
               "\"tile\": %d, \"threads_requested\": %d, \"exp\": \"%s\", \"frames\": %d, "
               "\"kernel_seconds\": %g, \"kernel_reps\": %d, \"kernel\": \"%s\"},\n",
            p->sigma, p->kappa, p->alpha_ext, p->buffer_len, p->tile_size, p->threads,
            exp_name(p->exp_mode), o->frames, o->kernel_seconds,
            KERNEL_REPS, rbf_kernel_name(p->kernel));
    fprintf(f, "  \"sweep\": ");
    if (o->sweep == SWEEP_NONE)
        fprintf(f, "null");
    else
        json_string(f, sweep_names[o->sweep]);
    fprintf(f, ",\n  \"target\": ");
    if (o->target_error > 0.0) {
        fprintf(f, "{\"target_error\": %g, \"predicted\": ", o->target_error);
        json_num(f, o->plan.predicted);
        fprintf(f, ", \"truncation\": ");
        json_num(f, o->plan.truncation);
        fprintf(f, ", \"step\": ");
        json_num(f, o->plan.step);
        fprintf(f, ", \"termination\": ");
        json_num(f, o->plan.termination);
        fprintf(f, ", \"pilot_renders\": %d, \"plan_ms\": ", o->plan.pilot_renders);
        json_num(f, o->plan_ms);
        fprintf(f, ", \"plan_cpu_ms\": ");
        json_num(f, o->plan_cpu_ms);
        fprintf(f, "}");
    } else {
        fprintf(f, "null");
    }
    fprintf(f, ",\n  \"error\": ");
    if (o->no_error) {
        fprintf(f, "null");
    } else {
        fprintf(f, "{\"width\": %d, \"height\": %d, \"references\": %d, \"reference_ms\": ",
                o->err_w, o->err_h, ri->ref_count);
        json_num(f, ri->ref_ms);
        fprintf(f, ", \"converged\": {\"dt\": %.9g, \"sigma\": %g, \"alpha_ext\": %g, "
                   "\"kernel\": \"%s\"}}",
                ri->conv.dt, ri->conv.sigma, ri->conv.alpha_ext, rbf_kernel_name(ri->conv.kernel));
    }
    fprintf(f, ",\n  \"results\": [\n");
    for (i = 0; i < nv; ++i) {
        const variant *x = &v[i];
        fprintf(f, "    {\"backend\": \"%s\", \"lanes\": %d, \"packet\": [%d, %d], ",
                rbf_isa_name(x->params.isa), x->lanes, x->pw, x->ph);
        if (o->sweep != SWEEP_NONE) {
            fprintf(f, "\"value\": ");
            if (o->sweep == SWEEP_EXP)
                json_string(f, exp_name((rbf_exp_mode)(int)x->value));
            else if (o->sweep == SWEEP_KERNEL)
                json_string(f, rbf_kernel_name((rbf_kernel)(int)x->value));
            else
                json_num(f, x->value);
            fprintf(f, ", ");
        }
        fprintf(f, "\"median_ms\": ");
        json_num(f, x->median);
        fprintf(f, ", \"min_ms\": ");
        json_num(f, x->min);
        fprintf(f, ", \"warmup_ms\": ");
        json_num(f, x->warmup_ms);
        fprintf(f, ", \"frames_ms\": [");
        for (k = 0; k < o->frames; ++k) {
            if (k)
                fprintf(f, ", ");
            json_num(f, x->ms[k]);
        }
        fprintf(f, "], \"speedup_vs_scalar\": ");
        json_num(f, ratio_to(v, nv, i, RBF_ISA_SCALAR));
        fprintf(f, ", \"speedup_vs_sse\": ");
        json_num(f, ratio_to(v, nv, i, RBF_ISA_SSE));
        fprintf(f, ", \"samples\": %llu, \"evaluations\": %llu, \"kernel_slots\": %llu, "
                   "\"kernel_rows_reached\": %llu, \"particles_visited\": %llu, "
                   "\"nodes_visited\": %llu, \"passes\": %llu, \"samples_per_s\": ",
                (unsigned long long)x->stats.samples, (unsigned long long)x->stats.evaluations,
                (unsigned long long)x->stats.kernel_slots,
                (unsigned long long)x->stats.kernel_rows_reached,
                (unsigned long long)x->stats.particles_visited,
                (unsigned long long)x->stats.nodes_visited, (unsigned long long)x->stats.passes);
        json_num(f, samples_per_s(x));
        fprintf(f, ", \"evaluations_per_s\": ");
        json_num(f, evals_per_s(x));
        fprintf(f, ", \"kernel_rate\": ");
        json_num(f, x->kernel_rate);
        fprintf(f, ", \"efficiency\": ");
        json_num(f, evals_per_s(x) / x->kernel_rate);
        fprintf(f, ", \"mask_efficiency_bound\": ");
        json_num(f, mask_bound(x));
        fprintf(f, ", \"bvh_build_ms\": ");
        json_num(f, x->build_ms);
        fprintf(f, ", \"bytes\": %zu", x->bytes);
        json_metrics(f, "error", &x->err_same);
        fprintf(f, ", \"kernel\": \"%s\", \"dt\": %.9g, \"sigma\": %g",
                rbf_kernel_name(x->params.kernel), x->params.dt, x->params.sigma);
        if (o->sweep != SWEEP_NONE || o->set_conv)
            json_metrics(f, "error_converged", &x->err_conv);
        fprintf(f, "}%s\n", i + 1 < nv ? "," : "");
    }
    fprintf(f, "  ],\n  \"grid_baseline\": [");
    for (i = 0; i < ri->num_grid; ++i) {
        const grid_result *r = &ri->grid[i];
        fprintf(f, "%s\n    {\"spacing\": ", i ? "," : "");
        json_num(f, r->spacing);
        fprintf(f, ", \"dims\": [%d, %d, %d], \"bytes\": %zu, \"resample_ms\": ", r->info.dims[0],
                r->info.dims[1], r->info.dims[2], r->info.bytes);
        json_num(f, r->info.resample_ms);
        fprintf(f, ", \"median_ms\": ");
        json_num(f, r->median);
        fprintf(f, ", \"min_ms\": ");
        json_num(f, r->min);
        fprintf(f, ", \"samples\": %llu", (unsigned long long)r->samples);
        json_metrics(f, "error", &r->err_same);
        if (has_conv(o))
            json_metrics(f, "error_converged", &r->err_conv);
        fprintf(f, "}");
    }
    fprintf(f, "%s],\n  \"peak_rss_kb\": %ld\n}\n", ri->num_grid ? "\n  " : "", ri->rss_kb);
}

static void csv_num(FILE *f, double x)
{
    fputc(',', f);
    if (isfinite(x))
        fprintf(f, "%.9g", x);
}

static void write_csv(FILE *f, const run_info *ri, const variant *v, int nv)
{
    const options *o = ri->o;
    int i;
    fprintf(f, "scene,n,width,height,dt,sigma,alpha_ext,buffer_len,exp,threads,sweep,value,"
               "backend,lanes,packet_w,packet_h,median_ms,min_ms,speedup_vs_scalar,"
               "speedup_vs_sse,samples_per_s,evaluations_per_s,kernel_rate,efficiency,"
               "bvh_build_ms,bytes,bytes_per_particle,rmse,max_abs,psnr_db,rmse_converged,"
               "max_abs_converged,psnr_db_converged\n");
    for (i = 0; i < nv; ++i) {
        const variant *x = &v[i];
        const rbf_render_params *p = &x->params;
        char val[32] = "";
        if (o->sweep != SWEEP_NONE)
            value_label(o, x->value, val, sizeof val);
        fprintf(f, "%s,%zu,%d,%d,%.9g,%g,%g,%d,%s,%d,%s,%s,%s,%d,%d,%d", ri->s->name,
                ri->info.num_particles, p->width, p->height, p->dt, p->sigma, p->alpha_ext,
                p->buffer_len, exp_name(p->exp_mode), ri->threads,
                o->sweep == SWEEP_NONE ? "" : sweep_names[o->sweep], val, rbf_isa_name(p->isa),
                x->lanes, x->pw, x->ph);
        csv_num(f, x->median);
        csv_num(f, x->min);
        csv_num(f, ratio_to(v, nv, i, RBF_ISA_SCALAR));
        csv_num(f, ratio_to(v, nv, i, RBF_ISA_SSE));
        csv_num(f, samples_per_s(x));
        csv_num(f, evals_per_s(x));
        csv_num(f, x->kernel_rate);
        csv_num(f, evals_per_s(x) / x->kernel_rate);
        csv_num(f, x->build_ms);
        csv_num(f, (double)x->bytes);
        csv_num(f, (double)x->bytes / (double)ri->info.num_particles);
        csv_num(f, x->err_same.valid ? x->err_same.rmse : NAN);
        csv_num(f, x->err_same.valid ? x->err_same.max_abs : NAN);
        csv_num(f, x->err_same.valid ? x->err_same.psnr : NAN);
        csv_num(f, x->err_conv.valid ? x->err_conv.rmse : NAN);
        csv_num(f, x->err_conv.valid ? x->err_conv.max_abs : NAN);
        csv_num(f, x->err_conv.valid ? x->err_conv.psnr : NAN);
        fputc('\n', f);
    }
}

typedef void (*writer_fn)(FILE *, const run_info *, const variant *, int);

static int write_to(const char *path, writer_fn fn, const run_info *ri, const variant *v, int nv)
{
    FILE *f;
    int bad;
    if (strcmp(path, "-") == 0) {
        fn(stdout, ri, v, nv);
        return fflush(stdout) ? EXIT_LIB : 0;
    }
    f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "rbfbench: cannot write %s: %s\n", path, strerror(errno));
        return EXIT_LIB;
    }
    fn(f, ri, v, nv);
    bad = ferror(f);
    if (fclose(f) || bad) {
        fprintf(stderr, "rbfbench: error writing %s\n", path);
        return EXIT_LIB;
    }
    return 0;
}

/* ---------------------------------------------------------------- main */
static void default_values(options *o, const rbf_render_params *p)
{
    static const double dt_mul[] = {0.25, 0.5, 1.0, 2.0};
    static const double sigma[] = {1.5, 2.0, 2.5, 3.0, 4.0};
    static const double alpha[] = {0.9, 0.95, 0.99, 0.999, 1.0};
    static const double buf[] = {8, 16, 32, 64, 128, 256};
    static const double leaf[] = {2, 4, 8, 16, 32};
    const double *src = NULL;
    int n = 0, i;
    if (o->num_values)
        return;
    switch (o->sweep) {
    case SWEEP_DT:
        for (i = 0; i < 4; ++i)
            o->values[i] = dt_mul[i] * p->dt;
        o->num_values = 4;
        return;
    case SWEEP_SIGMA: src = sigma, n = 5; break;
    case SWEEP_ALPHA_EXT: src = alpha, n = 5; break;
    case SWEEP_EXP:
        for (i = 0; i < EXP_MODES; ++i)
            if (exp_supported((rbf_exp_mode)i))
                o->values[o->num_values++] = i;
        return;
    case SWEEP_BUFFER_LEN: src = buf, n = 6; break;
    case SWEEP_LEAF_SIZE: src = leaf, n = 5; break;
    case SWEEP_ADAPTIVE_STEPS:
        for (i = 0; i < 4; ++i)
            o->values[i] = pow(3.0, i);
        o->num_values = 4;
        return;
    case SWEEP_AMPLITUDE_TOLERANCE:
        for (i = 0; i < 4; ++i)
            o->values[i] = i == 0 ? 0.0 : pow(10.0, -5 + i); /* 0, 1e-4, 1e-3, 1e-2 */
        o->num_values = 4;
        return;
    case SWEEP_KERNEL:
        o->values[0] = RBF_KERNEL_GAUSSIAN;
        o->values[1] = RBF_KERNEL_SMOOTH;
        o->num_values = 2;
        return;
    default: return;
    }
    for (i = 0; i < n; ++i)
        o->values[i] = src[i];
    o->num_values = n;
}

/* Checks sweep values against the library's ranges; 0 or EXIT_USAGE. */
static int check_values(const options *o)
{
    int i;
    for (i = 0; i < o->num_values; ++i) {
        const double x = o->values[i];
        int ok = 1;
        switch (o->sweep) {
        case SWEEP_DT:
        case SWEEP_SIGMA: ok = x > 0.0; break;
        case SWEEP_ALPHA_EXT: ok = x > 0.0 && x <= 1.0; break;
        case SWEEP_BUFFER_LEN: ok = x >= 1 && x <= 4096 && x == floor(x); break;
        case SWEEP_LEAF_SIZE: ok = x >= 1 && x <= 32 && x == floor(x); break;
        case SWEEP_ADAPTIVE_STEPS: ok = x == 0.0 || (x >= 1.0 && x <= 1e4); break;
        case SWEEP_AMPLITUDE_TOLERANCE: ok = x >= 0.0 && x < 1.0; break;
        default: break;
        }
        if (!ok)
            return usage_error("sweep value %g out of range for --sweep %s", x,
                               sweep_names[o->sweep]);
    }
    return 0;
}

static void apply_value(sweep_id sw, double x, rbf_render_params *p)
{
    switch (sw) {
    case SWEEP_DT: p->dt = (float)x; break;
    case SWEEP_SIGMA: p->sigma = (float)x; break;
    case SWEEP_ALPHA_EXT: p->alpha_ext = (float)x; break;
    case SWEEP_EXP: p->exp_mode = (rbf_exp_mode)(int)x; break;
    case SWEEP_BUFFER_LEN: p->buffer_len = (int)x; break;
    case SWEEP_KERNEL: p->kernel = (rbf_kernel)(int)x; break;
    case SWEEP_ADAPTIVE_STEPS: p->adaptive_steps = (float)x; break;
    case SWEEP_AMPLITUDE_TOLERANCE: p->amplitude_tolerance = (float)x; break;
    default: break;
    }
}

int main(int argc, char **argv)
{
    options o;
    bench_scene s;
    run_info ri;
    rbf_scene *scenes[MAX_VALUES + 1];
    int num_scenes = 0;
    rbf_isa isas[RBF_ISA_COUNT];
    int num_isas = 0, nv = 0, i, j, rc;
    char skipped[64] = "";
    variant *v = NULL;
    double *frames_ms = NULL;
    rbf_framebuffer *fb = NULL;
    ref_cache *refs = NULL;
    grid_result *grid = NULL;
    FILE *text;
    size_t len = 0;

    rc = parse_args(argc, argv, &o);
    if (rc)
        return rc < 0 ? 0 : rc;
    g_progress = o.progress < 0 ? isatty(STDERR_FILENO) : o.progress;

    /* Backends: the ones asked for (default all; sweeps the widest) that run here. */
    if (!o.set_backends) {
        if (o.sweep != SWEEP_NONE) {
            rbf_isa best;
            if (rbf_isa_resolve(RBF_ISA_AUTO, &best) != RBF_OK)
                return lib_error("rbf_isa_resolve");
            o.backends = 1u << best;
        } else {
            o.backends = (1u << RBF_ISA_COUNT) - 2u;
        }
    }
    for (i = RBF_ISA_SCALAR; i < RBF_ISA_COUNT; ++i) {
        if (!(o.backends & (1u << i)))
            continue;
        if (rbf_isa_supported((rbf_isa)i)) {
            isas[num_isas++] = (rbf_isa)i;
        } else if (o.set_backends) {
            size_t l = strlen(skipped);
            snprintf(skipped + l, sizeof skipped - l, "%s%s", l ? ", " : "",
                     rbf_isa_name((rbf_isa)i));
        }
    }
    if (num_isas == 0) {
        fprintf(stderr, "rbfbench: none of the requested backends is supported here\n");
        return EXIT_LIB;
    }

    if ((rc = make_scene(&o, &s)) != 0)
        return rc;
    s.drop_staged = o.drop_staged;
    default_values(&o, &s.params);
    if ((rc = check_values(&o)) != 0) {
        rbft_particles_free(&s.parts);
        return rc;
    }
    if (o.variants) {
        printf("rbfbench  --variants: %s, N = %zu, %dx%d, dt %g, sigma %g; load average %.2f\n",
               s.name, s.parts.n, s.params.width, s.params.height, (double)s.params.dt,
               (double)s.params.sigma, load_average());
        rbf_isa widest = RBF_ISA_AUTO;
        if (!o.set_backends) { /* the library's own choice */
            if (rbf_isa_resolve(RBF_ISA_AUTO, &widest) != RBF_OK)
                return lib_error("rbf_isa_resolve");
            isas[0] = widest, num_isas = 1;
        }
        rc = rbft_bench_variants(&s.parts, &s.camera, &s.views[0], &s.params, isas, num_isas,
                                 o.variant_cases, o.frames, stdout);
        rbft_particles_free(&s.parts);
        return rc ? EXIT_LIB : 0;
    }

    memset(&ri, 0, sizeof ri);
    ri.o = &o;
    ri.s = &s;
    cpu_model(ri.cpu, sizeof ri.cpu);
    ri.cpus = online_cpus();
    ri.load_start = load_average();
    ri.skipped = skipped;
    for (i = 0; i < argc; ++i) {
        const char *a = i ? argv[i] : "rbfbench";
        if (len + strlen(a) + 2 >= sizeof ri.command)
            break;
        len += (size_t)sprintf(ri.command + len, "%s%s", i ? " " : "", a);
    }

    /* Scenes: one, or one per leaf size for the leaf-size sweep. */
    rc = 0;
    if (o.sweep == SWEEP_LEAF_SIZE) {
        for (i = 0; i < o.num_values && rc == 0; ++i) {
            progress("building BVH %d/%d (leaf size %d)", i + 1, o.num_values,
                     (int)o.values[i]);
            rc = commit_scene(&s, o.quality, (int)o.values[i], 0, &scenes[num_scenes]);
            if (rc == 0)
                ++num_scenes;
        }
    } else if (o.build_only) {
        rc = build_table(&o, &s);
        goto done;
    } else {
        progress("building BVH (N = %zu)", s.parts.n);
        rc = commit_scene(&s, o.quality, o.leaf_size, 1, &scenes[0]);
        if (rc == 0)
            num_scenes = 1;
    }
    if (rc)
        goto done;
    if (o.target_error > 0.0) {
        rbf_render_params want = s.params, chosen;
        want.target_error = (float)o.target_error;
        progress("planning settings for max abs error %g", o.target_error);
        const double c0 = cpu_ms(), t0 = now_ms();
        if (rbf_plan_target_error(scenes[0], &s.camera, s.views, s.num_tfns, &want, &chosen,
                                  &o.plan) != RBF_OK) {
            rc = lib_error("rbf_plan_target_error");
            goto done;
        }
        o.plan_ms = now_ms() - t0;
        o.plan_cpu_ms = cpu_ms() - c0;
        s.params = chosen;
        snprintf(s.dt_note, sizeof s.dt_note, "--target-error %g", o.target_error);
        if (!o.set_conv) { /* the converged image the target is defined against */
            o.set_conv = 1;
            o.conv_dt = chosen.dt / 8.0;
            o.conv_sigma = 6.0;
        }
    }
    /* The particle arrays are copied into the scenes; free them early. */
    rbft_particles_free(&s.parts);
    if (rbf_scene_get_info(scenes[0], &ri.info) != RBF_OK) {
        rc = lib_error("rbf_scene_get_info");
        goto done;
    }

    /* Variants: backends, or values x backends. */
    {
        const int nval = o.sweep == SWEEP_NONE ? 1 : o.num_values;
        v = calloc((size_t)nval * (size_t)num_isas, sizeof *v);
        frames_ms = calloc((size_t)nval * (size_t)num_isas * (size_t)o.frames, sizeof *frames_ms);
        refs = calloc(1, sizeof *refs);
        if (!v || !frames_ms || !refs) {
            fprintf(stderr, "rbfbench: out of memory\n");
            rc = EXIT_LIB;
            goto done;
        }
        for (j = 0; j < nval; ++j)
            for (i = 0; i < num_isas; ++i) {
                variant *x = &v[nv];
                rbf_scene_info inf;
                x->scene = scenes[o.sweep == SWEEP_LEAF_SIZE ? j : 0];
                x->params = s.params;
                x->params.isa = isas[i];
                x->ms = frames_ms + (size_t)nv * (size_t)o.frames;
                if (o.sweep != SWEEP_NONE) {
                    x->value = o.values[j];
                    apply_value(o.sweep, x->value, &x->params);
                }
                rbf_isa_packet_shape(isas[i], &x->lanes, &x->pw, &x->ph);
                if (rbf_scene_get_info(x->scene, &inf) == RBF_OK) {
                    x->build_ms = inf.build_ms;
                    x->bytes = inf.bytes;
                }
                ++nv;
            }
    }
    if (o.sweep == SWEEP_LEAF_SIZE)
        o.leaf_size = (int)o.values[0];

    if (rbf_framebuffer_create(s.params.width, s.params.height, &fb) != RBF_OK) {
        rc = lib_error("rbf_framebuffer_create");
        goto done;
    }
    if ((rc = time_variants(v, nv, o.frames, &s, fb)) != 0)
        goto done;
    rbf_framebuffer_release(fb);
    fb = NULL;
    ri.threads = v[0].stats.threads;
    if ((rc = measure_kernel_rates(v, nv, o.kernel_seconds)) != 0)
        goto done;
    ri.conv = converged_params(&o, &s.params);
    if (!o.no_error && (rc = measure_errors(v, nv, &o, &s, refs, &ri.conv)) != 0)
        goto done;
    if (o.baseline_grid) {
        grid = calloc((size_t)o.num_spacings, sizeof *grid);
        if (!grid) {
            rc = EXIT_LIB;
            goto done;
        }
        if ((rc = run_grid_baseline(&o, &s, scenes[0], refs, &ri.conv, grid)) != 0)
            goto done;
        ri.grid = grid;
        ri.num_grid = o.num_spacings;
    }
    ri.ref_ms = refs->total_ms;
    ri.ref_count = refs->count;
    progress_done();
    ri.rss_kb = peak_rss_kb();
    ri.load_end = load_average();

    text = ((o.json && strcmp(o.json, "-") == 0) || (o.csv && strcmp(o.csv, "-") == 0)) ? stderr
                                                                                      : stdout;
    if (!o.quiet) {
        print_table(text, &ri, v, nv);
        fflush(text);
    }
    if (o.json && (rc = write_to(o.json, write_json, &ri, v, nv)) != 0)
        goto done;
    if (o.csv && (rc = write_to(o.csv, write_csv, &ri, v, nv)) != 0)
        goto done;
    if (text == stdout && fflush(stdout)) {
        rc = EXIT_LIB;
        goto done;
    }

done:
    progress_done();
    if (refs)
        free_references(refs);
    free(refs);
    free(grid);
    rbf_framebuffer_release(fb);
    for (i = 0; i < num_scenes; ++i)
        rbf_scene_release(scenes[i]);
    free(frames_ms);
    free(v);
    rbft_particles_free(&s.parts);
    return rc;
}
