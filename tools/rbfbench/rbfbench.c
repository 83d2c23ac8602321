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
 * This file is the route of a run; rbfbench.h maps the other parts.
 * Exit codes: 0 ok, 1 library or I/O error, 2 bad options. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench_variants.h"
#include "rbfbench.h"

/* Everything a run holds, released together at its end. */
typedef struct bench_run {
    rbf_scene *scenes[MAX_VALUES + 1];
    int num_scenes;
    rbf_isa isas[RBF_ISA_COUNT];
    int num_isas;
    char skipped[64];
    variant *v;
    int nv;
    double *frames_ms;
    ref_cache *refs;
    grid_result *grid;
} bench_run;

/* Backends: the ones asked for (default all; sweeps the widest) that run here. */
static int choose_backends(options *o, bench_run *r)
{
    int i;
    if (!o->set_backends) {
        if (o->sweep != SWEEP_NONE) {
            rbf_isa best;
            if (rbf_isa_resolve(RBF_ISA_AUTO, &best) != RBF_OK)
                return lib_error("rbf_isa_resolve");
            o->backends = 1u << best;
        } else {
            o->backends = (1u << RBF_ISA_COUNT) - 2u;
        }
    }
    for (i = RBF_ISA_SCALAR; i < RBF_ISA_COUNT; ++i) {
        if (!(o->backends & (1u << i)))
            continue;
        if (rbf_isa_supported((rbf_isa)i)) {
            r->isas[r->num_isas++] = (rbf_isa)i;
        } else if (o->set_backends) {
            size_t l = strlen(r->skipped);
            snprintf(r->skipped + l, sizeof r->skipped - l, "%s%s", l ? ", " : "",
                     rbf_isa_name((rbf_isa)i));
        }
    }
    if (r->num_isas == 0) {
        fprintf(stderr, "rbfbench: none of the requested backends is supported here\n");
        return EXIT_LIB;
    }
    return 0;
}

/* --variants: every kernel variant on the scene (bench_variants.c). */
static int time_kernel_variants(const options *o, bench_scene *s, bench_run *r)
{
    printf("rbfbench  --variants: %s, N = %zu, %dx%d, dt %g, sigma %g; load average %.2f\n",
           s->name, s->parts.n, s->params.width, s->params.height, (double)s->params.dt,
           (double)s->params.sigma, load_average());
    rbf_isa widest = RBF_ISA_AUTO;
    if (!o->set_backends) { /* the library's own choice */
        if (rbf_isa_resolve(RBF_ISA_AUTO, &widest) != RBF_OK)
            return lib_error("rbf_isa_resolve");
        r->isas[0] = widest, r->num_isas = 1;
    }
    return rbft_bench_variants(&s->parts, &s->camera, &s->views[0], &s->params, r->isas,
                               r->num_isas, o->variant_cases, o->frames, stdout)
               ? EXIT_LIB
               : 0;
}

/* The run's facts for the outputs: machine, load, command line. */
static void start_info(run_info *ri, const options *o, const bench_scene *s,
                       const bench_run *r, int argc, char **argv)
{
    size_t len = 0;
    int i;
    memset(ri, 0, sizeof *ri);
    ri->o = o;
    ri->s = s;
    cpu_model(ri->cpu, sizeof ri->cpu);
    ri->cpus = online_cpus();
    ri->load_start = load_average();
    ri->skipped = r->skipped;
    for (i = 0; i < argc; ++i) {
        const char *a = i ? argv[i] : "rbfbench";
        if (len + strlen(a) + 2 >= sizeof ri->command)
            break;
        len += (size_t)sprintf(ri->command + len, "%s%s", i ? " " : "", a);
    }
}

/* Scenes: one, or one per leaf size for the leaf-size sweep. */
static int build_scenes(const options *o, bench_scene *s, bench_run *r)
{
    int i, rc = 0;
    if (o->sweep == SWEEP_LEAF_SIZE) {
        for (i = 0; i < o->num_values && rc == 0; ++i) {
            progress("building BVH %d/%d (leaf size %d)", i + 1, o->num_values,
                     (int)o->values[i]);
            rc = commit_scene(s, s->quality, (int)o->values[i], 0, &r->scenes[r->num_scenes]);
            if (rc == 0)
                ++r->num_scenes;
        }
        return rc;
    }
    progress("building BVH (N = %zu)", s->parts.n);
    rc = commit_scene(s, s->quality, s->leaf_size, 1, &r->scenes[0]);
    if (rc == 0)
        r->num_scenes = 1;
    return rc;
}

/* --target-error: the library chooses the settings once; the frames render them. */
static int plan_target(options *o, bench_scene *s, const rbf_scene *scene)
{
    rbf_render_params want = s->params, chosen;
    want.target_error = (float)s->target_error;
    want.count_work = 1; /* the pilots' work, reported against a frame's */
    progress("planning settings for max abs error %g", s->target_error);
    const double c0 = cpu_ms(), t0 = now_ms();
    if (rbf_plan_target_error(scene, &s->camera, s->views, s->num_tfns, &want, &chosen,
                              &s->plan) != RBF_OK)
        return lib_error("rbf_plan_target_error");
    s->plan_ms = now_ms() - t0;
    s->plan_cpu_ms = cpu_ms() - c0;
    s->params = chosen;
    { /* one frame at the chosen settings, for the planning's CPU time against a frame's */
        rbf_framebuffer *fb = NULL;
        if (rbf_framebuffer_create(chosen.width, chosen.height, &fb) != RBF_OK)
            return lib_error("rbf_framebuffer_create");
        const double c1 = cpu_ms();
        const rbf_status st = rbf_render(scene, &s->camera, s->views, s->num_tfns, &chosen, fb,
                                         NULL);
        s->plan_frame_cpu_ms = cpu_ms() - c1;
        rbf_framebuffer_release(fb);
        if (st != RBF_OK)
            return lib_error("rbf_render");
    }
    snprintf(s->dt_note, sizeof s->dt_note, "--target-error %g", s->target_error);
    if (!o->set_conv) { /* the converged image the target is defined against */
        o->set_conv = 1;
        o->conv_dt = chosen.dt / 8.0;
        o->conv_sigma = 6.0;
    }
    return 0;
}

/* Variants: backends, or values x backends. */
static int make_variants(const options *o, const bench_scene *s, bench_run *r)
{
    const int nval = o->sweep == SWEEP_NONE ? 1 : o->num_values;
    int i, j;
    r->v = calloc((size_t)nval * (size_t)r->num_isas, sizeof *r->v);
    r->frames_ms = calloc((size_t)nval * (size_t)r->num_isas * (size_t)o->frames,
                          sizeof *r->frames_ms);
    r->refs = calloc(1, sizeof *r->refs);
    if (!r->v || !r->frames_ms || !r->refs) {
        fprintf(stderr, "rbfbench: out of memory\n");
        return EXIT_LIB;
    }
    for (j = 0; j < nval; ++j)
        for (i = 0; i < r->num_isas; ++i) {
            variant *x = &r->v[r->nv];
            rbf_scene_info inf;
            x->scene = r->scenes[o->sweep == SWEEP_LEAF_SIZE ? j : 0];
            x->params = s->params;
            x->params.isa = r->isas[i];
            x->ms = r->frames_ms + (size_t)r->nv * (size_t)o->frames;
            if (o->sweep != SWEEP_NONE) {
                x->value = o->values[j];
                apply_value(o->sweep, x->value, &x->params);
            }
            rbf_isa_packet_shape(r->isas[i], &x->lanes, &x->pw, &x->ph);
            if (rbf_scene_get_info(x->scene, &inf) == RBF_OK) {
                x->build_ms = inf.build_ms;
                x->bytes = inf.bytes;
            }
            ++r->nv;
        }
    return 0;
}

/* The timed frames, kernel rates, errors and grid baseline, into r and ri. */
static int measure(const options *o, const bench_scene *s, bench_run *r, run_info *ri)
{
    rbf_framebuffer *fb = NULL;
    int rc;
    if (rbf_framebuffer_create(s->params.width, s->params.height, &fb) != RBF_OK)
        return lib_error("rbf_framebuffer_create");
    rc = time_variants(r->v, r->nv, o->frames, s, fb);
    rbf_framebuffer_release(fb);
    if (rc)
        return rc;
    ri->threads = r->v[0].stats.threads;
    if ((rc = measure_kernel_rates(r->v, r->nv, o->kernel_seconds)) != 0)
        return rc;
    ri->conv = converged_params(o, &s->params);
    if (!o->no_error && (rc = measure_errors(r->v, r->nv, o, s, r->refs, &ri->conv)) != 0)
        return rc;
    if (o->baseline_grid) {
        r->grid = calloc((size_t)o->num_spacings, sizeof *r->grid);
        if (!r->grid)
            return EXIT_LIB;
        if ((rc = run_grid_baseline(o, s, r->scenes[0], r->refs, &ri->conv, r->grid)) != 0)
            return rc;
        ri->grid = r->grid;
        ri->num_grid = o->num_spacings;
    }
    ri->ref_ms = r->refs->total_ms;
    ri->ref_count = r->refs->count;
    progress_done();
    ri->rss_kb = peak_rss_kb();
    ri->load_end = load_average();
    return 0;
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

/* The text table (to stderr when a file goes to stdout), JSON and CSV. */
static int write_outputs(const options *o, const run_info *ri, const bench_run *r)
{
    int rc;
    FILE *text = ((o->json && strcmp(o->json, "-") == 0) || (o->csv && strcmp(o->csv, "-") == 0))
                     ? stderr
                     : stdout;
    if (!o->quiet) {
        print_table(text, ri, r->v, r->nv);
        fflush(text);
    }
    if (o->json && (rc = write_to(o->json, write_json, ri, r->v, r->nv)) != 0)
        return rc;
    if (o->csv && (rc = write_to(o->csv, write_csv, ri, r->v, r->nv)) != 0)
        return rc;
    if (text == stdout && fflush(stdout))
        return EXIT_LIB;
    return 0;
}

static void release_run(bench_run *r)
{
    int i;
    if (r->refs)
        free_references(r->refs);
    free(r->refs);
    free(r->grid);
    for (i = 0; i < r->num_scenes; ++i)
        rbf_scene_release(r->scenes[i]);
    free(r->frames_ms);
    free(r->v);
}

/* After the scene is made: the BVH, the plan, the variants, the measurements
 * and the outputs (or --build-only's table). */
static int run(options *o, bench_scene *s, bench_run *r, int argc, char **argv)
{
    run_info ri;
    int rc;
    start_info(&ri, o, s, r, argc, argv);
    if (o->build_only && o->sweep != SWEEP_LEAF_SIZE)
        return build_table(o, s);
    if ((rc = build_scenes(o, s, r)) != 0)
        return rc;
    if (s->target_error > 0.0 && (rc = plan_target(o, s, r->scenes[0])) != 0)
        return rc;
    /* The particle arrays are copied into the scenes; free them early. */
    rbft_particles_free(&s->parts);
    if (rbf_scene_get_info(r->scenes[0], &ri.info) != RBF_OK)
        return lib_error("rbf_scene_get_info");
    if ((rc = make_variants(o, s, r)) != 0)
        return rc;
    if (o->sweep == SWEEP_LEAF_SIZE)
        s->leaf_size = (int)o->values[0];
    if ((rc = measure(o, s, r, &ri)) != 0)
        return rc;
    return write_outputs(o, &ri, r);
}

int main(int argc, char **argv)
{
    static options o; /* holds a render description: off the stack */
    static bench_scene s;
    bench_run r;
    int rc, bad;

    rc = parse_args(argc, argv, &o);
    if (rc)
        return rc < 0 ? 0 : rc;
    progress_enable(o.progress < 0 ? isatty(STDERR_FILENO) : o.progress);
    memset(&r, 0, sizeof r);
    if ((rc = choose_backends(&o, &r)) != 0)
        return rc;
    if ((rc = make_scene(&o, &s)) != 0)
        return rc;
    s.drop_staged = o.drop_staged;
    default_values(&o, &s.params);
    if ((bad = check_values(&o)) >= 0) {
        rbft_particles_free(&s.parts);
        return usage_error("sweep value %g out of range for --sweep %s", o.values[bad],
                           sweep_names[o.sweep]);
    }
    if (o.variants) {
        rc = time_kernel_variants(&o, &s, &r);
        rbft_particles_free(&s.parts);
        return rc;
    }
    rc = run(&o, &s, &r, argc, argv);
    progress_done();
    release_run(&r);
    rbft_particles_free(&s.parts);
    return rc;
}
