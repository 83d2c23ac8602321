/* rbfrender's render of one scene (rbfrender.h): --frames N frames (volume,
 * projection or the reference), each timed, the summary of the timings and of
 * the first frame's work, then the image. */
#include "rbfrender.h"

#include "projection_image.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The median and minimum frame time, and the first frame's samples, evaluations
 * and backend (what --target-error chose too). Returns 0 or EXIT_LIB. */
static int print_timings(const rbft_desc *d, const double *frame_ms, int frames,
                         const rbf_render_stats *s)
{
    const rbf_render_stats stats = *s;
    double med, mn, *sorted = (double *)malloc((size_t)frames * sizeof *sorted);
    if (!sorted) {
        fprintf(stderr, "rbfrender: out of memory\n");
        return EXIT_LIB;
    }
    memcpy(sorted, frame_ms, (size_t)frames * sizeof *sorted);
    qsort(sorted, (size_t)frames, sizeof *sorted, cmp_double);
    mn = sorted[0];
    med = frames % 2 ? sorted[frames / 2]
                     : 0.5 * (sorted[frames / 2 - 1] + sorted[frames / 2]);
    free(sorted);
    if (frames > 1)
        say("frames      %d: median %.2f ms, min %.2f ms\n", frames, med, mn);
    if (d->reference) {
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
        if (d->params.target_error > 0.0f)
            say("chosen      sigma %g, dt %g, alpha_ext %g, exp %s: predicted max abs "
                "error %.3g (target %g)\n",
                (double)stats.sigma, (double)stats.dt, (double)stats.alpha_ext,
                rbft_exp_mode_name(stats.exp_mode), stats.predicted_error,
                (double)d->params.target_error);
    }
    return 0;
}

int render_frames(const options *o, rbft_desc *d, const rbft_particles *l, const rbf_scene *scene)
{
    rbf_framebuffer *fb = NULL;
    rbf_render_stats stats;
    rbf_tfn views[RBFT_MAX_FIELDS];
    double *frame_ms = NULL;
    rbft_error e;
    rbf_status st;
    int rc, num_tfns, frames, i;

    st = rbf_framebuffer_create(d->params.width, d->params.height, &fb);
    if (st != RBF_OK) {
        rc = lib_error("rbf_framebuffer_create", st);
        goto done;
    }
    num_tfns = rbft_tfns_view(&d->tfns, views);
    frames = o->frames > 0 ? o->frames : 1;
    frame_ms = (double *)malloc((size_t)frames * sizeof *frame_ms);
    if (!frame_ms) {
        fprintf(stderr, "rbfrender: out of memory\n");
        rc = EXIT_LIB;
        goto done;
    }
    print_params(d);
    memset(&stats, 0, sizeof stats);
    for (i = 0; i < frames; ++i) {
        if (d->projection_mode) {
            double lo, hi;
            st = rbft_projection_image(scene, &d->camera, &d->params, (int)l->num_fields,
                                       !d->projection_linear, fb, &stats, &lo, &hi);
            frame_ms[i] = stats.ms;
            if (st == RBF_OK && i == 0)
                say("projection  column density, exact (no dt), %s colour map over [%.4g, %.4g]\n",
                    d->projection_linear ? "linear" : "log", lo, hi);
            if (st == RBF_OK && d->legend) { /* the legend shows this map, not the fields' */
                rbft_projection_legend(lo, hi, !d->projection_linear, &d->tfns);
                d->range[0] = (float)lo;
                d->range[1] = (float)hi;
                d->log_scale = !d->projection_linear;
                d->num_field_ranges = 0; /* one map, not the fields' ranges */
            }
        } else if (d->reference) {
            double t0 = now_ms();
            st = rbf_render_reference(scene, &d->camera, views, num_tfns, &d->params, fb);
            frame_ms[i] = now_ms() - t0;
        } else {
            /* frame 1 counts the work for the summary (5-10% slower), the
             * others do not (the counts are the same for every frame) */
            rbf_render_params p = d->params;
            rbf_render_stats frame_stats;
            p.count_work = i == 0;
            st = rbf_render(scene, &d->camera, views, num_tfns, &p, fb, &frame_stats);
            frame_ms[i] = frame_stats.ms;
            if (i == 0) {
                stats = frame_stats;
                warn_missed_target(p.target_error, stats.predicted_error, "");
            }
        }
        if (st != RBF_OK) {
            rc = lib_error(d->projection_mode ? "rbf_render_projection"
                           : d->reference   ? "rbf_render_reference"
                                           : "rbf_render", st);
            goto done;
        }
        say("frame %-5d %.2f ms\n", i + 1, frame_ms[i]);
    }
    rc = print_timings(d, frame_ms, frames, &stats);
    if (rc)
        goto done;
    if (d->output[0]) {
        if (write_image(d, l, fb, d->output, &e) != RBFT_OK) {
            fprintf(stderr, "rbfrender: %s\n", e.message);
            rc = EXIT_LIB;
            goto done;
        }
        say("wrote       %s\n", d->output);
    }
done:
    free(frame_ms);
    rbf_framebuffer_release(fb);
    return rc;
}
