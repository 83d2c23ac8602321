/* rbfbench's command line: the options table, their parsing into `options`
 * (the render description's items into its command-line layer, o->cli, with
 * their set bits), and the sweep's default values (--help: rbfbench_report.c). */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_variants.h"
#include "cli_parse.h"
#include "param_options.h"
#include "particle_file.h"
#include "rbfbench.h"
#include "scene_layers.h"
#include "tfn_colormap.h"

const char *const sweep_names[SWEEP_COUNT] = {"none", "dt", "sigma", "alpha-ext", "exp",
                                              "buffer-len", "leaf-size", "kernel",
                                              "adaptive-steps", "amplitude-tolerance"};

int usage_error(const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "rbfbench: ");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n");
    print_usage(stderr);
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

static int parse_exp(const char *s, rbf_exp_mode *out)
{
    return rbf_exp_mode_from_name(s, out) == RBF_OK;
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

static int copy_text(char *dst, size_t cap, const char *src)
{
    return strlen(src) < cap && snprintf(dst, cap, "%s", src) >= 0;
}

enum opt_id {
    O_PRESET, O_SCENE, O_N, O_SEED, O_FILE, O_BVH_QUALITY, O_LEAF_SIZE, O_PARAM, O_EXP,
    O_BACKENDS, O_FRAMES, O_KERNEL_SECONDS, O_ERROR_SIZE, O_NO_ERROR, O_SWEEP, O_VALUES, O_JSON,
    O_CSV, O_PROGRESS, O_NO_PROGRESS, O_QUIET, O_DROP_STAGED, O_BUILD_ONLY, O_HELP, O_FORMAT,
    O_COLORMAP, O_READ, O_VARIANTS, O_KERNEL, O_CONVERGED, O_BASELINE, O_GRID_SPACING,
    O_VARIANT_CASES, O_SUBSET, O_SCENE_FILE
};

typedef struct opt_def {
    const char *name;
    int id, has_arg;
} opt_def;

static const opt_def opt_defs[] = {
    {"preset", O_PRESET, 1},       {"scene", O_SCENE, 1},
    {"n", O_N, 1},                 {"seed", O_SEED, 1},
    {"file", O_FILE, 1},           {"bvh-quality", O_BVH_QUALITY, 1},
    {"leaf-size", O_LEAF_SIZE, 1}, {"exp", O_EXP, 1},
    {"backends", O_BACKENDS, 1},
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
    {"subset", O_SUBSET, 1},       {"scene-file", O_SCENE_FILE, 1},
}; /* and param_opts' names, and particle_file.h's read options */

/* The render parameters taken as plain numbers: the option, the library's key,
 * the description's item and the field of rbf_render_params it sets. */
typedef struct param_opt {
    const char *name, *key;
    int bit;
    size_t offset;
    int is_int;
} param_opt;

#define P_INT(name, key, bit, field) {name, key, bit, offsetof(rbf_render_params, field), 1}
#define P_FLOAT(name, key, bit, field) {name, key, bit, offsetof(rbf_render_params, field), 0}
static const param_opt param_opts[] = {
    P_INT("width", "width", RBFT_SET_WIDTH, width),
    P_INT("height", "height", RBFT_SET_HEIGHT, height),
    P_FLOAT("dt", "dt", RBFT_SET_DT, dt),
    P_FLOAT("sigma", "sigma", RBFT_SET_SIGMA, sigma),
    P_FLOAT("kappa", "kappa", RBFT_SET_KAPPA, kappa),
    P_FLOAT("alpha-ext", "alpha_ext", RBFT_SET_ALPHA_EXT, alpha_ext),
    P_INT("buffer-len", "buffer_len", RBFT_SET_BUFFER_LEN, buffer_len),
    P_INT("tile", "tile_size", RBFT_SET_TILE, tile_size),
    P_INT("threads", "threads", RBFT_SET_THREADS, threads),
    P_FLOAT("target-error", "target_error", RBFT_SET_TARGET_ERROR, target_error),
    P_FLOAT("adaptive-steps", "adaptive_steps", RBFT_SET_ADAPTIVE_STEPS, adaptive_steps),
    P_FLOAT("amplitude-tolerance", "amplitude_tolerance", RBFT_SET_AMPLITUDE_TOLERANCE,
            amplitude_tolerance),
};
#undef P_INT
#undef P_FLOAT

int takes_param_option(const char *option)
{
    for (size_t k = 0; k < sizeof param_opts / sizeof *param_opts; ++k)
        if (strcmp(param_opts[k].name, option + 2) == 0) /* "--dt" without its dashes */
            return 1;
    return 0;
}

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

/* A render parameter into the command line's layer. */
static int apply_param(options *o, const char *name, const char *arg)
{
    size_t k;
    double v = 0.0;
    int rc;
    for (k = 0; k < sizeof param_opts / sizeof *param_opts; ++k) {
        const param_opt *p = &param_opts[k];
        char *field = (char *)&o->cli.params + p->offset;
        if (strcmp(p->name, name) != 0)
            continue;
        if ((rc = param_arg(p->key, arg, name, &v)) != 0)
            return rc;
        if (p->is_int)
            *(int *)(void *)field = (int)v;
        else
            *(float *)(void *)field = (float)v;
        rbft_set_add(&o->cli.set, p->bit);
        if (p->bit == RBFT_SET_TARGET_ERROR)
            o->target_error = v; /* the number as given, for the report and the verdict */
        return 0;
    }
    return usage_error("unknown option '--%s'", name);
}

#define NOT_MINE (-1)
#define BAD() usage_error("bad value '%s' for --%s", arg, def->name)

/* The scene's source, how it is read and the BVH options. */
static int apply_scene_option(options *o, const opt_def *def, const char *arg)
{
    rbft_desc *d = &o->cli;
    rbft_error e;
    double v = 0.0;
    int rc;
    switch (def->id) {
    case O_PRESET:
        if (strcmp(arg, "peer") == 0)
            o->preset = PRESET_PEER;
        else if (strcmp(arg, "clustered1m") == 0)
            o->preset = PRESET_CLUSTERED1M;
        else
            return usage_error("unknown preset '%s' (peer | clustered1m)", arg);
        return 0;
    case O_SCENE_FILE: o->scene_file = arg; return 0;
    case O_SCENE:
        if (rbft_scene_from_name(arg, &d->generator, &e) != RBFT_OK)
            return usage_error("%s", e.message);
        d->source = RBFT_SOURCE_GENERATOR;
        rbft_set_add(&d->set, RBFT_SET_SOURCE);
        o->scene_given = 1;
        return 0;
    case O_N:
        if (!rbft_parse_count(arg, &d->n) || d->n < 1 || d->n > RBFT_MAX_PARTICLES)
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_N);
        return 0;
    case O_SEED:
        if (!rbft_parse_count(arg, &d->seed))
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_SEED);
        return 0;
    case O_FILE:
        if (!copy_text(d->file, sizeof d->file, arg))
            return BAD();
        d->source = RBFT_SOURCE_FILE;
        rbft_set_add(&d->set, RBFT_SET_SOURCE);
        o->file_given = 1;
        return 0;
    case O_SUBSET:
        if (!rbft_parse_count(arg, &o->subset) || o->subset < 1 ||
            o->subset > RBFT_MAX_PARTICLES)
            return usage_error("--subset needs a particle count in [1, %llu], got '%s'",
                               (unsigned long long)RBFT_MAX_PARTICLES, arg);
        return 0;
    case O_FORMAT:
        if (rbft_format_check(arg, &e) != RBFT_OK)
            return usage_error("%s", e.message);
        if (!copy_text(d->format, sizeof d->format, arg))
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_FORMAT);
        return 0;
    case O_COLORMAP:
        if (!copy_text(d->colormap, sizeof d->colormap, arg))
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_COLORMAP);
        return 0;
    case O_READ: /* scene_layers.h: the option and the items it gives */
        if (rbft_desc_read_option(d, def->name, arg, &e) != RBFT_OK)
            return usage_error("%s", e.message);
        return 0;
    case O_BVH_QUALITY:
        if (strcmp(arg, "low") == 0)
            d->bvh_quality = RBF_BVH_LOW;
        else if (strcmp(arg, "medium") == 0)
            d->bvh_quality = RBF_BVH_MEDIUM;
        else if (strcmp(arg, "high") == 0)
            d->bvh_quality = RBF_BVH_HIGH;
        else
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_BVH_QUALITY);
        return 0;
    case O_LEAF_SIZE:
        if ((rc = param_arg("leaf_size", arg, def->name, &v)) != 0)
            return rc;
        d->leaf_size = (int)v;
        rbft_set_add(&d->set, RBFT_SET_LEAF_SIZE);
        return 0;
    default: return NOT_MINE;
    }
}

/* The render parameters that are not plain numbers. */
static int apply_render_option(options *o, const opt_def *def, const char *arg)
{
    rbft_desc *d = &o->cli;
    switch (def->id) {
    case O_PARAM: return apply_param(o, def->name, arg);
    case O_EXP:
        if (!parse_exp(arg, &d->params.exp_mode))
            return BAD();
        rbft_set_add(&d->set, RBFT_SET_EXP);
        return 0;
    case O_KERNEL:
        if (rbf_kernel_from_name(arg, &d->params.kernel) != RBF_OK)
            return usage_error("unknown --kernel '%s' (gaussian | smooth)", arg);
        rbft_set_add(&d->set, RBFT_SET_KERNEL);
        return 0;
    default: return NOT_MINE;
    }
}

/* A comma list of positive grid spacings. */
static int parse_spacings(const char *arg, options *o)
{
    char buf[512], *tok, *save = NULL;
    if (strlen(arg) >= sizeof buf)
        return 0;
    strcpy(buf, arg);
    o->num_spacings = 0;
    for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save))
        if (o->num_spacings == MAX_VALUES ||
            !rbft_parse_double(tok, &o->spacings[o->num_spacings++]) ||
            !(o->spacings[o->num_spacings - 1] > 0.0))
            return 0;
    return 1;
}

/* What is measured and how. */
static int apply_measure_option(options *o, const opt_def *def, const char *arg)
{
    int i;
    switch (def->id) {
    case O_BACKENDS:
        if (!parse_backends(arg, &o->backends))
            return BAD();
        o->set_backends = 1;
        return 0;
    case O_FRAMES:
        if (!rbft_parse_int(arg, 1, MAX_FRAMES, &o->frames))
            return BAD();
        return 0;
    case O_KERNEL_SECONDS:
        if (!rbft_parse_double(arg, &o->kernel_seconds) ||
            !(o->kernel_seconds > 0.0 && o->kernel_seconds <= 60.0))
            return BAD();
        return 0;
    case O_ERROR_SIZE:
        if (!parse_size(arg, &o->err_w, &o->err_h))
            return BAD();
        o->set_err = 1;
        return 0;
    case O_NO_ERROR: o->no_error = 1; return 0;
    case O_VARIANTS: o->variants = 1; return 0;
    case O_VARIANT_CASES:
        if ((o->variant_cases = rbft_variant_cases_parse(arg)) == 0)
            return usage_error("bad value '%s' for --%s (comma list of: %s)", arg, def->name,
                               rbft_variant_case_keys());
        o->variants = 1;
        return 0;
    case O_SWEEP:
        for (i = 1; i < SWEEP_COUNT; ++i)
            if (strcmp(arg, sweep_names[i]) == 0)
                o->sweep = (sweep_id)i;
        if (o->sweep == SWEEP_NONE)
            return BAD();
        return 0;
    case O_VALUES:
        if (!parse_values(arg, o))
            return BAD();
        return 0;
    case O_CONVERGED: {
        double v[2];
        if (rbft_parse_double(arg, &v[0]))
            v[1] = 0.0; /* DT alone */
        else if (!rbft_parse_vec(arg, 2, v) || !(v[1] > 0.0 && v[1] <= 1000.0))
            return usage_error("--converged needs DT or DT,SIGMA (> 0), got '%s'", arg);
        if (!(v[0] > 0.0))
            return usage_error("--converged needs DT > 0, got '%s'", arg);
        o->conv_dt = v[0], o->conv_sigma = v[1], o->set_conv = 1;
        return 0;
    }
    case O_BASELINE:
        if (strcmp(arg, "grid") != 0)
            return usage_error("unknown --baseline '%s' (grid)", arg);
        o->baseline_grid = 1;
        return 0;
    case O_GRID_SPACING:
        if (!parse_spacings(arg, o))
            return BAD();
        return 0;
    default: return NOT_MINE;
    }
}

/* Where the results go. */
static int apply_output_option(options *o, const opt_def *def, const char *arg)
{
    switch (def->id) {
    case O_JSON: o->json = arg; return 0;
    case O_CSV: o->csv = arg; return 0;
    case O_PROGRESS: o->progress = 1; return 0;
    case O_NO_PROGRESS: o->progress = 0; return 0;
    case O_QUIET: o->quiet = 1; return 0;
    case O_DROP_STAGED: o->drop_staged = 1; return 0;
    case O_BUILD_ONLY: o->build_only = 1; return 0;
    default: return NOT_MINE;
    }
}
#undef BAD

static int apply_option(options *o, const opt_def *def, const char *arg)
{
    int rc = apply_scene_option(o, def, arg);
    if (rc == NOT_MINE)
        rc = apply_render_option(o, def, arg);
    if (rc == NOT_MINE)
        rc = apply_measure_option(o, def, arg);
    if (rc == NOT_MINE)
        rc = apply_output_option(o, def, arg);
    return rc == NOT_MINE ? 0 : rc;
}

/* The option named by argv[*i] ("--name", "--name=value"; -h is --help) and its
 * value, which may be the next argument. 0, -1 after --help, or EXIT_USAGE. */
static int next_option(int argc, char **argv, int *i, options *o)
{
    const char *a = argv[*i], *arg = NULL, *eq;
    char name[64];
    size_t k, len;
    const opt_def *def = NULL;
    opt_def other = {NULL, 0, 0}; /* a render parameter or a read option */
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
    for (k = 0; k < sizeof param_opts / sizeof *param_opts; ++k)
        if (strcmp(param_opts[k].name, name) == 0)
            other.name = name, other.id = O_PARAM, other.has_arg = 1;
    if (!def && !other.name && rbft_read_option_arity(name) >= 0)
        other.name = name, other.id = O_READ, other.has_arg = rbft_read_option_arity(name);
    if (!def && other.name)
        def = &other;
    if (!def)
        return usage_error("unknown option '--%s'", name);
    if (def->id == O_HELP) {
        print_usage(stdout);
        return -1;
    }
    if (def->has_arg) {
        if (eq)
            arg = eq + 1;
        else if (*i + 1 < argc)
            arg = argv[++*i];
        else
            return usage_error("--%s needs a value", name);
    } else if (eq) {
        return usage_error("--%s takes no value", name);
    }
    return apply_option(o, def, arg) ? EXIT_USAGE : 0;
}

/* Options that do not go together. 0 or EXIT_USAGE. */
static int check_combinations(const options *o)
{
    int i;
    if (o->file_given && (o->scene_given || rbft_set_has(o->cli.set, RBFT_SET_N)))
        return usage_error("--file cannot be combined with --scene or --n");
    if (o->file_given && o->preset != PRESET_NONE)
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

int parse_args(int argc, char **argv, options *o)
{
    int i, rc;
    memset(o, 0, sizeof *o);
    rbft_desc_init(&o->cli); /* nothing set: the layers below give the defaults */
    o->err_w = o->err_h = 128;
    o->frames = 7;
    o->kernel_seconds = 0.3;
    o->progress = -1;
    for (i = 1; i < argc; ++i)
        if ((rc = next_option(argc, argv, &i, o)) != 0)
            return rc;
    return check_combinations(o);
}
