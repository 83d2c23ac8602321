/* rbfbench's parts and what each gives the others (tools/rbfbench*.c).
 *
 * Calls go one way, top to bottom, never back up:
 *   rbfbench.c           main: the route of a run, from options to output
 *   rbfbench_scene.c     the scene from the render description: preset <
 *                        --scene-file < command line; BVH commits, --build-only
 *   rbfbench_options.c   the command line into `options` (and --help)
 *   rbfbench_report.c    the text table
 *   rbfbench_json_csv.c  the JSON and CSV files
 *   rbfbench_run.c       the timing loop, kernel rates, the reference errors, the
 *                        grid baseline, sweep values, and the figures derived
 *                        from a timed variant (used by all three outputs)
 *   rbfbench_machine.c   clocks, CPU time, machine facts, the progress line
 * (bench_variants.c: --variants; bench_subset.c: --subset.) */
#ifndef RBFBENCH_H
#define RBFBENCH_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "exit_codes.h"
#include "rbfvol.h"
#include "scene_file.h"
#include "scenes.h"

#define MAX_FRAMES 1000
#define MAX_VALUES 32
#define KERNEL_REPS 3 /* kernel-rate measurements per backend, alternated; median */
#define EXP_MODES 2   /* exp modes by their value (rbf_exp_mode: accurate, fast) */

/* ----------------------------------------------------------- options */
typedef enum preset_id { PRESET_NONE = 0, PRESET_PEER, PRESET_CLUSTERED1M } preset_id;

typedef enum sweep_id {
    SWEEP_NONE = 0, SWEEP_DT, SWEEP_SIGMA, SWEEP_ALPHA_EXT, SWEEP_EXP, SWEEP_BUFFER_LEN,
    SWEEP_LEAF_SIZE, SWEEP_KERNEL, SWEEP_ADAPTIVE_STEPS, SWEEP_AMPLITUDE_TOLERANCE,
    SWEEP_COUNT
} sweep_id;

extern const char *const sweep_names[SWEEP_COUNT]; /* "none", "dt", ... */

typedef struct options {
    /* The command line's layer of the render description (scene_file.h): scene
     * source, read options, BVH options, colour maps and render parameters,
     * each with its set bit. Layered over --scene-file by rbfbench_scene.c. */
    rbft_desc cli;
    const char *scene_file;       /* --scene-file */
    int scene_given, file_given;  /* --scene / --file given (they exclude each other) */
    preset_id preset;
    uint64_t subset;              /* --subset: keep this many particles (0 = all) */
    int err_w, err_h, no_error, set_err;
    double kernel_seconds;
    int frames, drop_staged, build_only;
    unsigned backends;            /* bit per rbf_isa */
    int set_backends;
    sweep_id sweep;
    double values[MAX_VALUES];
    int num_values;
    const char *json, *csv;
    int progress;                 /* -1 auto (stderr is a terminal), 0 off, 1 on */
    int quiet;
    int variants;                 /* --variants: every kernel variant (bench_variants.c) */
    unsigned variant_cases;       /* --variant-cases: the variants --variants runs (0 = all) */
    double target_error;          /* --target-error as given (what counts: bench_scene's) */
    int set_conv;                 /* --converged DT,SIGMA given (or --target-error's) */
    double conv_dt, conv_sigma;
    int baseline_grid;            /* --baseline grid */
    double spacings[MAX_VALUES];  /* --grid-spacing */
    int num_spacings;
} options;

/* Returns 0 to go on, -1 after --help, or EXIT_USAGE (rbfbench_options.c). */
int parse_args(int argc, char **argv, options *o);
/* Prints "rbfbench: MESSAGE" and the usage to stderr; returns EXIT_USAGE. */
int usage_error(const char *fmt, ...);
/* Whether OPTION ("--dt") is one of the render parameters rbfbench takes. */
int takes_param_option(const char *option);
/* The --help text (rbfbench_report.c). */
void print_usage(FILE *f);

/* ----------------------------------------------------------- machine */
double now_ms(void);
double cpu_ms(void); /* user + sys time of the process (all threads) */
void cpu_model(char *out, size_t cap);
int online_cpus(void);
double load_average(void); /* the 1-minute load average (NAN if unknown) */
long peak_rss_kb(void);
void progress_enable(int on);
void progress(const char *fmt, ...);
void progress_done(void);
/* Prints "rbfbench: WHAT: the library's last error"; returns EXIT_LIB. */
int lib_error(const char *what);

/* ----------------------------------------------------------- the scene */
typedef struct bench_scene {
    rbft_particles parts;
    rbf_camera camera;
    rbft_tfns tfns;
    rbf_tfn views[RBFT_MAX_FIELDS];
    int num_tfns;
    rbf_render_params params;  /* base parameters (isa set per variant) */
    double mean_radius;
    uint64_t seed;             /* the generator's and --subset's */
    int leaf_size;             /* BVH options */
    rbf_bvh_quality quality;
    int quality_given;         /* --bvh-quality or scene.bvh_quality */
    double target_error;       /* --target-error: plan the settings (0 = off) */
    rbf_error_plan plan;       /* what the plan chose */
    double plan_ms, plan_cpu_ms; /* what planning took (wall, process CPU), once */
    double plan_frame_cpu_ms;    /* process CPU of one frame at the plan's settings */
    int drop_staged;           /* --drop-staged */
    size_t full_n;             /* --subset: the particles of the whole scene (0: no subset) */
    char name[64];             /* scene kind or file name */
    char dt_note[160];         /* where dt came from */
    char tf_note[96];
} bench_scene;

/* Builds the particles, camera, transfer functions and base parameters from the
 * description's layers; sets o's error size. 0, EXIT_USAGE or EXIT_LIB (the
 * particles are freed then). */
int make_scene(options *o, bench_scene *s);
/* A committed scene of s's particles; release: free them once the scene has
 * its copies. 0 or EXIT_LIB. */
int commit_scene(bench_scene *s, rbf_bvh_quality quality, int leaf, int release,
                 rbf_scene **out);
/* --build-only: timed commits at each BVH quality, and their table on stdout. */
int build_table(const options *o, const bench_scene *s);

/* ----------------------------------------------------------- the run */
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

/* One grid spacing of --baseline grid. */
typedef struct grid_result {
    double spacing;
    rbf_grid_info info;
    double median, min;
    uint64_t samples;
    metrics err_same, err_conv;
} grid_result;

int cmp_double(const void *a, const void *b);
const char *exp_name(rbf_exp_mode m);
/* The sweep's values when --values gives none (from the base parameters p);
 * the first value out of the library's range (-1: none); one value applied. */
void default_values(options *o, const rbf_render_params *p);
int check_values(const options *o);
void apply_value(sweep_id sw, double x, rbf_render_params *p);

int time_variants(variant *v, int nv, int frames, const bench_scene *s, rbf_framebuffer *fb);
int measure_kernel_rates(variant *v, int nv, double seconds);
/* The converged reference's parameters for p; has_conv: is there one besides
 * the same-parameter reference ('conv' errors)? */
rbf_render_params converged_params(const options *o, const rbf_render_params *p);
int has_conv(const options *o);
int measure_errors(variant *v, int nv, const options *o, const bench_scene *s,
                   ref_cache *refs, rbf_render_params *conv_out);
void free_references(ref_cache *c);
int run_grid_baseline(const options *o, const bench_scene *s, const rbf_scene *scene,
                      ref_cache *refs, const rbf_render_params *conv, grid_result *out);

/* Figures derived from a timed variant, the same in every output. */
double ratio_to(const variant *v, int nv, int i, rbf_isa base);
double evals_per_s(const variant *v);
double samples_per_s(const variant *v);
double mask_bound(const variant *v);
const char *value_label(const options *o, double value, char *buf, size_t cap);

/* ----------------------------------------------------------- output */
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

void print_table(FILE *f, const run_info *ri, const variant *v, int nv);
void write_json(FILE *f, const run_info *ri, const variant *v, int nv);
void write_csv(FILE *f, const run_info *ri, const variant *v, int nv);

#endif
