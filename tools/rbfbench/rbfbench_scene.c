/* rbfbench's scene, built from the render description the other tools use
 * (scene_file.h, scene_layers.h), in layers, lowest first:
 *   the bench's defaults (the library's parameters at 1024 x 1024),
 *   --preset (peer, clustered1m: source, size, sigma, camera, transfer
 *   function, dt), or else the scene's own preset (generator or particle file),
 *   --scene-file, the command line (o->cli).
 * Then --subset, the BVH commits, and --build-only's timed commits. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_subset.h"
#include "particle_file.h"
#include "rbfbench.h"
#include "scene_layers.h"
#include "tfn_colormap.h"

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

/* --preset's layer of the description: its source, size and sigma. */
static void preset_layer(preset_id preset, rbft_desc *l)
{
    rbft_desc_init(l);
    if (preset == PRESET_NONE)
        return;
    l->source = RBFT_SOURCE_GENERATOR;
    l->generator = preset == PRESET_PEER ? RBFT_SCENE_UNIFORM : RBFT_SCENE_CLUSTERED;
    l->n = 1000000;
    l->params.sigma = preset == PRESET_PEER ? 3.0f : 2.0f;
    l->set = RBFT_SET_OF(RBFT_SET_SOURCE, RBFT_SET_N, RBFT_SET_SIGMA);
}

/* What a scene file may say that rbfbench does not time: refused, naming the
 * key, rather than left out of the frames without a word. 0 or EXIT_USAGE. */
static int refuse_untimed(const char *path, const rbft_desc *f)
{
    const char *key = f->params.lighting               ? "render.lighting"
                      : f->params.sphere_scale > 0.0f  ? "render.sphere_scale"
                      : f->params.visible_fields       ? "render.visible_fields"
                      : f->color_by[0]                 ? "attribute.source"
                      : f->projection_mode             ? "render.mode"
                      : f->reference                   ? "render.reference"
                      : f->all_frames                  ? "trajectory"
                      : f->log_scale && !rbft_set_has(f->set, RBFT_SET_TFNS)
                          ? "classification.log"
                          : NULL;
    if (!key)
        return 0;
    fprintf(stderr, "rbfbench: scene file %s: '%s' is not timed by rbfbench (plain volume "
                    "frames; --variants times lighting, balls and attribute colour)\n",
            path, key);
    return EXIT_USAGE;
}

/* The description's layers merged into *d: the bench's defaults, --preset's,
 * --scene-file's (read into *file_d), the command line's. The scene's own
 * preset (camera, transfer functions, dt) joins once its particles are loaded. */
static int stack_layers(const options *o, rbft_desc *pre_l, rbft_desc *file_d, rbft_desc *d)
{
    rbft_error e;
    int rc;
    preset_layer(o->preset, pre_l);
    rbft_desc_init(file_d);
    if (o->scene_file) {
        if (rbft_desc_read(o->scene_file, file_d, &e) != RBFT_OK) {
            fprintf(stderr, "rbfbench: %s\n", e.message);
            return e.status == RBFT_ERR_IO ? EXIT_LIB : EXIT_USAGE;
        }
        if ((rc = refuse_untimed(o->scene_file, file_d)) != 0)
            return rc;
    }
    rbft_desc_init(d);
    d->params.width = d->params.height = 1024;
    rbft_desc_merge(d, pre_l);
    rbft_desc_merge(d, file_d);
    rbft_desc_merge(d, &o->cli);
    if (o->preset != PRESET_NONE && d->source == RBFT_SOURCE_FILE)
        return usage_error("--preset cannot be combined with a particle file (%s)", d->file);
    if (rbft_set_has(o->cli.set, RBFT_SET_N) && d->source == RBFT_SOURCE_FILE)
        return usage_error("--n cannot be combined with a particle file (%s)", d->file);
    return 0;
}

/* Generates or reads d's particles and their preset. 0, EXIT_USAGE or EXIT_LIB. */
static int load_scene(const rbft_desc *d, bench_scene *s, rbft_preset *pre)
{
    rbft_error e;
    rbft_status st;
    if (d->source == RBFT_SOURCE_FILE) {
        const char *slash = strrchr(d->file, '/');
        rbf_read_options ro = rbft_desc_read_options(d);
        progress("reading %s", d->file);
        st = rbft_load_particles(d->file, d->format, &ro, &s->parts, &e);
        if (st == RBFT_OK)
            st = rbft_particles_preset(&s->parts, pre, &e);
        snprintf(s->name, sizeof s->name, "%.63s", slash ? slash + 1 : d->file);
    } else {
        progress("generating %s scene, N = %llu", rbft_scene_name(d->generator),
                 (unsigned long long)d->n);
        st = rbft_scene_generate(d->generator, d->n, d->seed, &s->parts, &e);
        if (st == RBFT_OK)
            st = rbft_scene_preset(d->generator, &s->parts, pre, &e);
        snprintf(s->name, sizeof s->name, "%s", rbft_scene_name(d->generator));
    }
    if (st != RBFT_OK) {
        progress_done();
        rbft_particles_free(&s->parts);
        fprintf(stderr, "rbfbench: %s\n", e.message);
        return st == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB;
    }
    s->mean_radius = mean_radius(&s->parts);
    return 0;
}

/* The scene's preset with --preset's camera, transfer function and dt. */
static void bench_preset(preset_id preset, bench_scene *s, rbft_preset *pre)
{
    snprintf(s->dt_note, sizeof s->dt_note, "scene preset");
    snprintf(s->tf_note, sizeof s->tf_note, "scene preset");
    if (preset == PRESET_PEER) {
        rbf_camera c;
        memset(&c, 0, sizeof c);
        c.projection = RBF_PERSPECTIVE;
        c.eye[0] = 0.5, c.eye[1] = 0.5, c.eye[2] = 2.5;
        c.look_at[0] = c.look_at[1] = c.look_at[2] = 0.5;
        c.up[1] = 1.0;
        c.fovy_degrees = 45.0;
        pre->camera = c;
        peer_transfer_function(&pre->tfns);
        /* the peer preset's transfer function spans [0, 4] with A = value */
        pre->tf_x0 = 0.0f, pre->tf_x1 = 4.0f, pre->tf_amax = 4.0f;
        snprintf(s->tf_note, sizeof s->tf_note,
                 "peer: [0,4] black-red-yellow-white, A = value");
        pre->dt = (float)s->mean_radius;
        snprintf(s->dt_note, sizeof s->dt_note, "r (peer preset)");
    } else if (preset == PRESET_CLUSTERED1M) {
        pre->dt = (float)(0.5 * s->mean_radius);
        snprintf(s->dt_note, sizeof s->dt_note, "r/2, r = mean radius %.6g (clustered1m preset)",
                 s->mean_radius);
    }
}

/* The transfer functions: --colormap over the preset's range; else the scene
 * file's own, or its colour map over its range (or the preset's). */
static int classify(const rbft_desc *file_d, const rbft_desc *cli, const rbft_preset *pre,
                    const rbft_desc *v, bench_scene *s)
{
    const int from_cli = rbft_set_has(cli->set, RBFT_SET_COLORMAP);
    const int file_map = !rbft_set_has(file_d->set, RBFT_SET_TFNS) &&
                         rbft_set_has(file_d->set, RBFT_SET_COLORMAP) && file_d->colormap[0];
    const int nf = (int)s->parts.num_fields;
    rbft_error e;
    s->tfns = v->tfns;
    if (from_cli || file_map) {
        const int range = !from_cli && rbft_set_has(file_d->set, RBFT_SET_RANGE);
        const char *list = from_cli ? cli->colormap : file_d->colormap;
        if (rbft_colormap_list(list, nf, range ? file_d->range[0] : pre->tf_x0,
                               range ? file_d->range[1] : pre->tf_x1, pre->tf_amax, &s->tfns,
                               &e) != RBFT_OK) {
            rbft_particles_free(&s->parts);
            fprintf(stderr, "rbfbench: %s\n", e.message);
            return e.status == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB;
        }
        if (from_cli)
            snprintf(s->tf_note, sizeof s->tf_note, "--colormap %.80s", list);
        else
            snprintf(s->tf_note, sizeof s->tf_note, "scene file colormap %.70s", list);
    } else if (rbft_set_has(file_d->set, RBFT_SET_TFNS)) {
        snprintf(s->tf_note, sizeof s->tf_note, "scene file");
        if (s->tfns.count != nf) {
            fprintf(stderr, "rbfbench: %d transfer function(s) for a scene with %d field(s)\n",
                    s->tfns.count, nf);
            rbft_particles_free(&s->parts);
            return EXIT_USAGE;
        }
    }
    s->num_tfns = rbft_tfns_view(&s->tfns, s->views);
    return 0;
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
    if (rbft_particles_subset(&s->parts, (size_t)o->subset, s->seed, &e) != RBFT_OK) {
        progress_done();
        fprintf(stderr, "rbfbench: --subset: %s\n", e.message);
        rbft_particles_free(&s->parts);
        return e.status == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB;
    }
    s->full_n = full;
    return 0;
}

/* The base parameters from the layered description v. */
static void set_params(const options *o, const rbft_desc *file_d, const rbft_desc *v,
                       bench_scene *s)
{
    const rbf_render_params *p = &v->params;
    s->params = rbf_render_params_default();
    s->params.width = p->width;
    s->params.height = p->height;
    s->params.dt = p->dt;
    s->params.sigma = p->sigma;
    s->params.kappa = p->kappa;
    s->params.opacity_scale = p->opacity_scale;
    s->params.alpha_ext = p->alpha_ext;
    s->params.buffer_len = p->buffer_len;
    s->params.tile_size = p->tile_size;
    s->params.threads = p->threads;
    s->params.exp_mode = p->exp_mode;
    s->params.kernel = p->kernel;
    s->params.adaptive_steps = p->adaptive_steps;
    s->params.amplitude_tolerance = p->amplitude_tolerance;
    /* planned once (rbfbench.c), not at every frame: target_error stays 0 here */
    s->target_error = rbft_set_has(o->cli.set, RBFT_SET_TARGET_ERROR) ? o->target_error
                                                                       : (double)p->target_error;
    s->seed = v->seed;
    s->leaf_size = v->leaf_size;
    s->quality = v->bvh_quality;
    s->quality_given = rbft_set_has(v->set, RBFT_SET_BVH_QUALITY);
    if (rbft_set_has(o->cli.set, RBFT_SET_DT))
        snprintf(s->dt_note, sizeof s->dt_note, "--dt");
    else if (rbft_set_has(file_d->set, RBFT_SET_DT))
        snprintf(s->dt_note, sizeof s->dt_note, "scene file");
}

/* The error check's size: the aspect of the timed image, the longer side err_w. */
static void error_size(options *o, const rbf_render_params *p)
{
    if (!o->set_err)
        o->err_w = o->err_h = 128;
    if (o->err_h == 0 || !o->set_err) {
        const int side = o->err_w;
        if (p->width >= p->height) {
            o->err_w = side;
            o->err_h = (int)fmax(1.0, floor((double)side * p->height / p->width + 0.5));
        } else {
            o->err_h = side;
            o->err_w = (int)fmax(1.0, floor((double)side * p->width / p->height + 0.5));
        }
    }
}

int make_scene(options *o, bench_scene *s)
{
    rbft_desc pre_l, file_d, d, v;
    const rbft_desc *layers[3];
    rbft_preset pre;
    int rc;
    memset(s, 0, sizeof *s);
    if ((rc = stack_layers(o, &pre_l, &file_d, &d)) != 0 || (rc = load_scene(&d, s, &pre)) != 0)
        return rc;
    bench_preset(o->preset, s, &pre);
    /* preset < scene file < command line, as rbfrender layers (scene_layers.h) */
    layers[0] = &pre_l, layers[1] = &file_d, layers[2] = &o->cli;
    rbft_desc_on_preset(&d, &pre, d.params.width, d.params.height, layers, 3, &v);
    s->camera = v.camera;
    if ((rc = classify(&file_d, &o->cli, &pre, &v, s)) != 0)
        return rc;
    set_params(o, &file_d, &v, s);
    if (o->subset && (rc = take_subset(o, s)) != 0)
        return rc;
    error_size(o, &s->params);
    return 0;
}

/* release: free s->parts once the scene has its copies (one commit only: at
 * 82M particles the generator's arrays are 1 GB the commit's peak need not hold). */
int commit_scene(bench_scene *s, rbf_bvh_quality quality, int leaf, int release,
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

/* --build-only: commits alternate between the qualities (same-run ratios on a
 * shared machine); build = the BVH alone (rbf_scene_info.build_ms), commit =
 * the whole rbf_scene_commit (centring, BVH, reordering), CPU = the process's
 * user + sys time during the commit (all threads). */
int build_table(const options *o, const bench_scene *s)
{
    enum { MAXR = 64 };
    const char *names[] = {"low", "medium", "high"};
    double build[3][MAXR], commit[3][MAXR], cpu[3][MAXR];
    rbf_scene_info inf[3];
    const int reps = o->frames < MAXR ? o->frames : MAXR;
    const int q0 = s->quality_given ? (int)s->quality : 0, q1 = s->quality_given ? q0 : 2;
    for (int r = 0; r < reps; ++r)
        for (int q = q0; q <= q1; ++q) {
            rbf_scene *sc = NULL;
            progress("build %d/%d, quality %s", r + 1, reps, names[q]);
            if (rbf_scene_create(&sc) != RBF_OK)
                return lib_error("rbf_scene_create");
            if (rbft_particles_apply(&s->parts, sc) != RBF_OK ||
                rbf_scene_set_bvh_options(sc, (rbf_bvh_quality)q, s->leaf_size) != RBF_OK ||
                rbf_scene_set_build_threads(sc, s->params.threads) != RBF_OK ||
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
           s->parts.n, s->leaf_size, reps, s->params.threads ? s->params.threads : online_cpus(),
           online_cpus());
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
