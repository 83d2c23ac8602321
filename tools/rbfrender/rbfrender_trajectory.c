/* rbfrender --all-frames (rbfrender.h): every frame of a file, each read, built
 * and rendered on its own, to numbered images, then the MP4 made of them. */
#define _POSIX_C_SOURCE 200809L

#include "rbfrender.h"

#include "frame_sequence.h"
#include "mp4_check.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* What every frame of one run shares. */
typedef struct trajectory_run {
    const rbft_desc *d;
    rbft_analysis *a;
    rbf_render_params params;
    rbft_trajectory *t;
    rbf_framebuffer *fb;
    rbf_tfn views[RBFT_MAX_FIELDS];
    int num_tfns, digits, bar;
    rbf_bvh_quality quality;
    size_t first, count;
    double *bvh_ms, *render_ms;
    /* --target-error: the plan the frames render while it holds (planned again when not) */
    rbf_error_plan plan;
    int has_plan;
    size_t plans;
} trajectory_run;

/* The settings of frame f: with a target, the plan's while
 * rbf_error_plan_still_valid says it holds for this frame, else a new plan's. */
static rbf_status frame_params(trajectory_run *run, const rbf_scene *scene, size_t f,
                               rbf_render_params *p)
{
    const rbft_desc *d = run->d;
    rbf_status st = RBF_OK;
    const char *why = NULL;
    int valid = 0;
    *p = run->params;
    if (run->params.target_error <= 0.0f)
        return RBF_OK;
    if (run->has_plan)
        st = rbf_error_plan_still_valid(&run->plan, scene, &d->camera, run->views, run->num_tfns,
                                        &run->params, &valid, &why);
    if (st == RBF_OK && !valid) {
        rbf_render_params chosen;
        st = rbf_plan_target_error(scene, &d->camera, run->views, run->num_tfns, &run->params,
                                   &chosen, &run->plan);
        if (st == RBF_OK) {
            if (run->has_plan && !run->bar)
                say("plan        frame %zu: planned again (%s)\n", f, why);
            run->has_plan = 1;
            ++run->plans;
        }
    }
    p->dt = run->plan.dt; /* what rbf_plan_target_error's out holds */
    p->sigma = run->plan.sigma;
    p->alpha_ext = run->plan.alpha_ext;
    p->exp_mode = run->plan.exp_mode;
    p->target_error = 0.0f;
    return st;
}

/* Frame f: read, checked, built, rendered and written. Returns 0 or an exit code. */
static int render_one_frame(trajectory_run *run, size_t f)
{
    const rbft_desc *d = run->d;
    rbft_analysis *a = run->a;
    rbft_particles p;
    rbf_scene *scene = NULL;
    rbf_scene_info info;
    rbf_render_stats stats;
    rbf_render_params params;
    rbft_error e;
    rbf_status st;
    char path[RBFT_PATH_LEN + 64];
    if (rbft_trajectory_read(run->t, f, &p, &e) != RBFT_OK ||
        rbft_particles_check(&p, d->file, &e) != RBFT_OK) {
        if (run->bar)
            fputc('\n', stderr);
        fprintf(stderr, "rbfrender: frame %zu: %s\n", f, e.message);
        rbft_particles_free(&p);
        return EXIT_LIB;
    }
    if ((uint32_t)run->num_tfns != p.num_fields) {
        fprintf(stderr, "rbfrender: frame %zu has %u field(s), frame 0 had %d\n", f,
                p.num_fields, run->num_tfns);
        rbft_particles_free(&p);
        return EXIT_LIB;
    }
    st = rbf_scene_create(&scene);
    if (st == RBF_OK)
        st = rbft_particles_apply(&p, scene);
    if (st == RBF_OK && a->color_by[0] &&
        rbft_analysis_apply(a, &p, scene, &run->params, &e) != RBFT_OK) {
        fprintf(stderr, "rbfrender: frame %zu: %s\n", f, e.message);
        rbf_scene_release(scene);
        rbft_particles_free(&p);
        return EXIT_LIB;
    }
    if (st == RBF_OK)
        st = rbf_scene_set_bvh_options(scene, run->quality, d->leaf_size);
    if (st == RBF_OK)
        st = rbf_scene_commit(scene);
    if (st == RBF_OK)
        st = rbf_scene_get_info(scene, &info);
    if (st == RBF_OK)
        st = frame_params(run, scene, f, &params);
    if (st == RBF_OK)
        st = rbf_render(scene, &d->camera, run->views, run->num_tfns, &params, run->fb, &stats);
    rbf_scene_release(scene);
    if (st == RBF_OK && run->params.target_error > 0.0f) {
        char which[48];
        snprintf(which, sizeof which, "frame %zu: ", f);
        warn_missed_target(run->params.target_error, run->plan.predicted, which);
    }
    if (st != RBF_OK) {
        rbft_particles_free(&p);
        return lib_error("frame", st);
    }
    run->bvh_ms[f] = info.build_ms;
    run->render_ms[f] = stats.ms;
    if (d->output[0]) {
        if (!rbft_frame_path(d->output, f, run->digits, 0, path, sizeof path) ||
            write_image(d, &p, run->fb, path, &e) != RBFT_OK) {
            fprintf(stderr, "rbfrender: %s\n", e.message);
            rbft_particles_free(&p);
            return EXIT_LIB;
        }
    }
    if (run->bar)
        rbft_progress(stderr, f - run->first + 1, run->count);
    else
        say("frame %-5zu %zu particles, bvh %.2f ms, render %.2f ms%s%s\n", f, p.n,
            run->bvh_ms[f], run->render_ms[f], d->output[0] ? ", wrote " : "",
            d->output[0] ? path : "");
    rbft_particles_free(&p);
    return 0;
}

/* Every frame of d's file with d's camera and transfer functions (fixed, from
 * the first frame, so a movie does not shake), rebuilding the BVH per frame
 * (quality low unless --bvh-quality says otherwise), to numbered images. */
int render_trajectory(const options *o, const rbft_desc *d, rbft_analysis *a)
{
    trajectory_run run;
    size_t first = d->frame_first, last, count;
    rbf_read_options ro = rbft_desc_read_options(d);
    rbft_trajectory *t = NULL;
    rbft_error e;
    size_t frames = 0, f;
    double t0 = now_ms();
    int digits, rc = 0;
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
        memcpy(a->range, a->shown_range, sizeof a->range);
        a->range_set = 1;
    }
    run.d = d;
    run.a = a;
    run.params = d->params;
    run.t = t;
    run.fb = NULL;
    run.digits = digits;
    run.bar = !o->quiet && isatty(2);
    run.quality = quality;
    run.first = first;
    run.count = count;
    run.has_plan = 0;
    run.plans = 0;
    run.bvh_ms = (double *)calloc(frames, sizeof *run.bvh_ms);
    run.render_ms = (double *)calloc(frames, sizeof *run.render_ms);
    st = rbf_framebuffer_create(d->params.width, d->params.height, &run.fb);
    if (!run.bvh_ms || !run.render_ms || st != RBF_OK) {
        rc = st != RBF_OK ? lib_error("rbf_framebuffer_create", st) : EXIT_LIB;
        goto done;
    }
    run.num_tfns = rbft_tfns_view(&d->tfns, run.views);
    for (f = first; f <= last; ++f)
        if ((rc = render_one_frame(&run, f)) != 0)
            goto done;
    {
        double total = now_ms() - t0;
        say("frames      %zu: bvh median %.2f ms, render median %.2f ms, %.1f s in all "
            "(reading included)\n",
            count, median(run.bvh_ms + first, count), median(run.render_ms + first, count),
            total * 1e-3);
        if (run.params.target_error > 0.0f)
            say("plans       %zu for %zu frames (a plan is kept while "
                "rbf_error_plan_still_valid holds)\n", run.plans, count);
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
    free(run.bvh_ms);
    free(run.render_ms);
    rbf_framebuffer_release(run.fb);
    rbft_trajectory_close(t);
    return rc;
}
