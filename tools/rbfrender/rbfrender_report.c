/* What rbfrender prints (rbfrender.h): say() on stdout unless --quiet, the
 * warnings and library errors on stderr, the scene and parameter summaries,
 * and the timing helpers the summaries use. */
#define _POSIX_C_SOURCE 200809L

#include "rbfrender.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static int quiet; /* --quiet: nothing on stdout; errors still go to stderr */

void say_set_quiet(int q) { quiet = q; }

void say(const char *fmt, ...)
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
void warn_missed_target(float target, double predicted, const char *frame)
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

double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int lib_error(const char *what, rbf_status st)
{
    fprintf(stderr, "rbfrender: %s failed: %s (%s)\n", what, rbf_last_error(),
            rbf_status_name(st));
    return EXIT_LIB;
}

double median(double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void print_scene(const rbft_desc *d, const rbft_particles *p, const rbf_scene_info *info)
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

void print_params(const rbft_desc *d)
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
