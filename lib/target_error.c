/* Error-targeted settings (docs/accuracy.md "Target error"): given a target
 * for the max abs error of the premultiplied RGBA image against the converged
 * rendering (fine step, practically untruncated Gaussian, no early
 * termination), choose alpha_ext, exp mode, sigma and dt, and predict the
 * error they leave. Early termination has an exact bound (1 - alpha_ext per
 * channel); sigma and dt are chosen from pilot renders of the same camera at
 * a small resolution:
 *   sigma: the smallest candidate whose pilot differs from the sigma = 6
 *          pilot by at most a third of the target (the truncation bound is
 *          checked against the scene, not assumed);
 *   dt:    start from the smallest radius and the transfer function's
 *          steepness, then halve until the step error estimated from the
 *          pilots at dt and dt/2 (twice their difference: first order, the
 *          safe assumption) is at most a third of the target.
 * A pilot cannot see every pixel, so each part is held to a third of the
 * target and the prediction is their sum. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "frame.h"
#include "framebuffer.h"
#include "render_internal.h"
#include "scene.h"

#define PILOT_SIDE 96
#define SIGMA_CONVERGED 6.0f
#define MAX_HALVINGS 10

static const float sigma_candidates[] = {2.0f, 2.5f, 3.0f, 3.5f, 4.0f, 5.0f, 6.0f};

typedef struct pilot {
    const rbf_scene *scene;
    const rbf_camera *camera;
    const rbf_tfn *tfns;
    int num_tfns;
    rbf_framebuffer *a, *b;
    int renders;
} pilot;

static rbf_status pilot_render(pilot *pl, const rbf_render_params *p, rbf_framebuffer *fb)
{
    rbf_render_params q = *p;
    q.target_error = 0.0f;
    q.count_work = 0;
    ++pl->renders;
    return rbf_render(pl->scene, pl->camera, pl->tfns, pl->num_tfns, &q, fb, NULL);
}

static double max_abs_diff(const rbf_framebuffer *a, const rbf_framebuffer *b)
{
    const size_t n = (size_t)a->width * a->height * 4;
    double m = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const double d = fabs((double)a->rgba[i] - b->rgba[i]);
        m = d > m ? d : m;
    }
    return m;
}

/* Largest extinction and steepest slope of any channel, over all fields. */
static void tfn_scales(const rbf_tfn *tfns, int num_tfns, float opacity, double *tau_max,
                       double *slope_max)
{
    *tau_max = 0.0;
    *slope_max = 0.0;
    for (int m = 0; m < num_tfns; ++m)
        for (int i = 0; i < tfns[m].num_points; ++i) {
            const rbf_tfn_point *pt = &tfns[m].points[i];
            *tau_max = fmax(*tau_max, (double)pt->rgba[3] * opacity);
            if (i == 0)
                continue;
            const double w = (double)pt->x - tfns[m].points[i - 1].x;
            const double dA = fabs(pt->rgba[3] - tfns[m].points[i - 1].rgba[3]) * opacity;
            *slope_max = fmax(*slope_max, dA / w);
        }
}

static double min_radius(const rbf_particles *p)
{
    if (!p->radius)
        return p->radius_const;
    double r = INFINITY;
    for (size_t i = 0; i < p->n; ++i)
        r = p->radius[i] < r ? p->radius[i] : r;
    return r;
}

rbf_status rbf_plan_target_error(const rbf_scene *scene, const rbf_camera *camera,
                                 const rbf_tfn *tfns, int num_tfns, const rbf_render_params *in,
                                 rbf_render_params *out, rbf_error_plan *plan)
{
    if (!out) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "out is NULL");
    if (!plan) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "plan is NULL");
    if (!in) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "params is NULL");
    const double target = in->target_error;
    if (!(isfinite(target) && target >= 1e-6 && target <= 1.0))
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "target_error = %g must be in [1e-6, 1]", target);
    /* the arguments as the pilots will see them (target_error off) */
    rbf_render_params p = *in;
    p.target_error = 0.0f;
    rbf_framebuffer probe = {1, 1, NULL};
    float px[4];
    probe.rgba = px;
    {
        rbf_render_params c = p;
        c.width = c.height = 1;
        rbf_status st = rbf_check_render_args(scene, camera, tfns, num_tfns, &c, &probe);
        if (st)
            return st;
    }
    memset(plan, 0, sizeof *plan);
    plan->target = target;

    /* early termination: exact bound; exp: the fast polynomial's 1e-4
     * relative error is negligible only against coarse targets */
    p.alpha_ext = (float)(1.0 - target / 3.0);
    if (p.alpha_ext > 1.0f - 1e-6f)
        p.alpha_ext = 1.0f;
    p.exp_mode = target >= 0.99e-2 ? RBF_EXP_FAST : RBF_EXP_ACCURATE; /* 1e-2 as a float */

    /* pilot resolution: the longer side PILOT_SIDE, the same aspect */
    const int W = in->width, H = in->height;
    p.width = W >= H ? (W < PILOT_SIDE ? W : PILOT_SIDE) : (int)fmax(1.0, floor((double)PILOT_SIDE * W / H + 0.5));
    p.height = H > W ? (H < PILOT_SIDE ? H : PILOT_SIDE) : (int)fmax(1.0, floor((double)p.width * H / W + 0.5));
    pilot pl = {scene, camera, tfns, num_tfns, NULL, NULL, 0};
    rbf_status st = rbf_framebuffer_create(p.width, p.height, &pl.a);
    if (!st)
        st = rbf_framebuffer_create(p.width, p.height, &pl.b);
    if (st) {
        rbf_framebuffer_release(pl.a);
        return st;
    }

    /* first step: a fraction of the smallest radius, shorter where the
     * transfer function is steep or opaque (tau dt <= 1/2) */
    double tau_max, slope_max;
    tfn_scales(tfns, num_tfns, p.opacity_scale, &tau_max, &slope_max);
    const double rmin = min_radius(&scene->p);
    double dt = 0.5 * rmin;
    if (tau_max > 0.0)
        dt = fmin(dt, 0.5 / tau_max);
    (void)slope_max;

    /* sigma against the sigma = 6 pilot at the first step */
    p.dt = (float)(0.5 * dt);
    p.sigma = SIGMA_CONVERGED;
    rbf_render_params conv = p;
    conv.alpha_ext = 1.0f;
    conv.kernel = RBF_KERNEL_GAUSSIAN;
    if ((st = pilot_render(&pl, &conv, pl.a)))
        goto done;
    const int ncand = (int)(sizeof sigma_candidates / sizeof *sigma_candidates);
    for (int c = 0; c < ncand; ++c) {
        rbf_render_params q = p;
        q.alpha_ext = 1.0f;
        q.sigma = sigma_candidates[c];
        if ((st = pilot_render(&pl, &q, pl.b)))
            goto done;
        plan->truncation = max_abs_diff(pl.a, pl.b);
        p.sigma = q.sigma;
        if (plan->truncation <= target / 3.0)
            break;
    }

    /* dt: halve until twice the dt - dt/2 pilot difference is <= target / 3 */
    p.dt = (float)dt;
    rbf_render_params q = p;
    q.alpha_ext = 1.0f;
    if ((st = pilot_render(&pl, &q, pl.a)))
        goto done;
    for (int h = 0; h < MAX_HALVINGS; ++h) {
        q.dt = (float)(0.5 * dt);
        if ((st = pilot_render(&pl, &q, pl.b)))
            goto done;
        plan->step = 2.0 * max_abs_diff(pl.a, pl.b);
        if (plan->step <= target / 3.0)
            break;
        dt *= 0.5;
        rbf_framebuffer *t = pl.a;
        pl.a = pl.b;
        pl.b = t;
    }
    p.dt = (float)dt;
    plan->termination = 1.0 - p.alpha_ext;
    plan->predicted = plan->truncation + plan->step + plan->termination;
    plan->pilot_renders = pl.renders;
    plan->pilot_width = p.width;
    plan->pilot_height = p.height;
    *out = *in;
    out->dt = p.dt;
    out->sigma = p.sigma;
    out->alpha_ext = p.alpha_ext;
    out->exp_mode = p.exp_mode;
    out->target_error = 0.0f; /* the chosen settings render as they are */
    plan->dt = out->dt;
    plan->sigma = out->sigma;
    plan->alpha_ext = out->alpha_ext;
    plan->exp_mode = out->exp_mode;
    st = rbf_ok();
done:
    rbf_framebuffer_release(pl.a);
    rbf_framebuffer_release(pl.b);
    return st;
}
