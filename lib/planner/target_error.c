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
 *   dt:    start from the smallest radius on screen (of the particles some
 *          pixel's ray of the final image passes through: a particle between
 *          the rays is in neither this image nor the converged one) and the
 *          transfer function's opacity, then halve until the step error
 *          estimated from the pilots at 2 dt and dt (their difference: first
 *          order, the safe assumption) is at most a third of the target.
 * The sigma pilots are at the first dt, so the chosen sigma's pilot is the dt
 * search's first too (each pilot is rendered once).  * A pilot cannot see every pixel, so each part is held to a third of the
 * target and the prediction is their sum. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "camera/camera.h"
#include "runtime/error.h"
#include "frame/frame.h"
#include "frame/framebuffer.h"
#include "render/frame_render.h"
#include "planner/plan_reuse.h"
#include "planner/screen_radius.h"
#include "scene/scene.h"

#define PILOT_SIDE 96
#define SIGMA_CONVERGED 6.0f
#define MAX_HALVINGS 10
/* the sigma candidates and the convergent one, the steps from 2 dt0 down */
#define MAX_PILOTS (8 + MAX_HALVINGS + 2)

static const float sigma_candidates[] = {2.0f, 2.5f, 3.0f, 3.5f, 4.0f, 5.0f, 6.0f};

/* One pilot image and the settings that made it (the rest are the planner's). */
typedef struct pilot_image {
    float sigma, dt, amplitude_tolerance;
    rbf_kernel kernel;
    rbf_framebuffer *fb;
} pilot_image;

typedef struct pilot {
    const rbf_scene *scene;
    const rbf_camera *camera;
    const rbf_tfn *tfns;
    int num_tfns;
    int width, height;                     /* the pilots' size */
    pilot_image cache[MAX_PILOTS];         /* every pilot rendered, for reuse */
    int renders;
    int count_work;                        /* the caller's params.count_work */
    uint64_t evaluations, kernel_slots, samples; /* summed over the pilots */
} pilot;

static rbf_status pilot_render(pilot *pl, const rbf_render_params *p, rbf_framebuffer *fb)
{
    rbf_render_params q = *p;
    q.target_error = 0.0f;
    q.count_work = pl->count_work; /* the pilots' work, for a caller comparing it with a frame's */
    ++pl->renders;
    rbf_frame_view fv; /* what rbf_render would check, and render below any planning */
    rbf_status st = rbf_check_render_args(pl->scene, pl->camera, pl->tfns, pl->num_tfns, &q, fb, &fv);
    if (st)
        return st;
    rbf_render_stats stats;
    if ((st = rbf_frame_render(pl->scene, pl->camera, pl->tfns, pl->num_tfns, &q, &fv, fb, &stats,
                               NULL, NULL)))
        return st;
    pl->evaluations += stats.evaluations;
    pl->kernel_slots += stats.kernel_slots;
    pl->samples += stats.samples;
    return RBF_OK;
}

/* The pilot at p's settings (alpha_ext 1): rendered once, then reused (the
 * sigma search and the step halving meet at the same settings). */
static rbf_status pilot_get(pilot *pl, const rbf_render_params *p, const rbf_framebuffer **out)
{
    int i = 0;
    for (; i < MAX_PILOTS && pl->cache[i].fb; ++i) {
        const pilot_image *c = &pl->cache[i];
        if (c->sigma == p->sigma && c->dt == p->dt && c->kernel == p->kernel &&
            c->amplitude_tolerance == p->amplitude_tolerance) {
            *out = c->fb;
            return RBF_OK;
        }
    }
    if (i == MAX_PILOTS)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "the planner needed more than %d pilot images", MAX_PILOTS);
    rbf_framebuffer *fb = NULL;
    rbf_status st = rbf_framebuffer_create(pl->width, pl->height, &fb);
    if (!st)
        st = pilot_render(pl, p, fb);
    if (st) {
        rbf_framebuffer_release(fb);
        return st;
    }
    pilot_image c = {p->sigma, p->dt, p->amplitude_tolerance, p->kernel, fb};
    pl->cache[i] = c;
    *out = fb;
    return RBF_OK;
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

/* The planner's own arguments, and the render's as the pilots will see them. */
static rbf_status check_plan_args(const rbf_scene *scene, const rbf_camera *camera,
                                  const rbf_tfn *tfns, int num_tfns,
                                  const rbf_render_params *in, const rbf_render_params *out,
                                  const rbf_error_plan *plan)
{
    if (!out) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "out is NULL");
    if (!plan) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "plan is NULL");
    return rbf_check_planned_render(scene, camera, tfns, num_tfns, in);
}

static double pilot_diff(pilot *pl, const rbf_render_params *p, const rbf_render_params *q,
                         rbf_status *st)
{
    const rbf_framebuffer *a = NULL, *b = NULL;
    if ((*st = pilot_get(pl, p, &a)) || (*st = pilot_get(pl, q, &b)))
        return INFINITY;
    return max_abs_diff(a, b);
}

/* sigma: the smallest candidate whose pilot differs from the sigma = 6 pilot
 * by at most a third of the target, at half the smallest radius the pilot's
 * own rays reach at sigma = 6 (or the opaque step tau_dt): the step the dt
 * search starts from, so that the chosen sigma's pilot is its first. */
static rbf_status choose_sigma(pilot *pl, const rbf_render_params *in, double tau_dt,
                               double target, rbf_render_params *p, rbf_error_plan *plan)
{
    double rmin = rbf_min_radius_on_screen(pl->scene, pl->camera, in, pl->width, pl->height,
                                           SIGMA_CONVERGED, INFINITY);
    if (!(rmin < INFINITY)) /* no particle is on screen: any step gives the background */
        rmin = rbf_min_radius(&pl->scene->p);
    p->dt = (float)fmin(0.5 * rmin, tau_dt);
    rbf_render_params base = *p;
    base.alpha_ext = 1.0f; /* every pilot's: termination has its own exact share */
    rbf_render_params conv = base;
    conv.sigma = SIGMA_CONVERGED;
    conv.kernel = RBF_KERNEL_GAUSSIAN;
    conv.amplitude_tolerance = 0.0f; /* its truncation counts as sigma's */
    rbf_status st = RBF_OK;
    const int ncand = (int)(sizeof sigma_candidates / sizeof *sigma_candidates);
    for (int c = 0; c < ncand; ++c) {
        rbf_render_params q = base;
        q.sigma = sigma_candidates[c];
        plan->truncation = pilot_diff(pl, &conv, &q, &st);
        if (st)
            return st;
        p->sigma = q.sigma;
        if (plan->truncation <= target / 3.0)
            break;
    }
    return RBF_OK;
}

/* dt: from dt0, half the smallest radius the image's own rays reach at the
 * chosen sigma (a particle no ray passes through is in neither this image
 * nor the converged one: its size does not matter), halve until the step
 * error of dt, estimated from the difference d between the pilots at 2 dt
 * and dt as d / (rho - 1), is <= target / 3: rho the ratio of consecutive
 * differences (the observed order, 2^p) clamped to [2, 4], 2 (first order,
 * the safe assumption) until there are two. (2 dt0 only serves to measure
 * dt0.) When d grows as dt halves, float32 rounding over the longer sum of
 * samples has overtaken the step error (the floor): halving more only errs
 * more, so dt goes back to the previous one, which ended the pair with the
 * smallest difference, its error taken as d rho / (rho - 1) of that pair (the
 * coarser end's estimate, conservative), and early termination, if its share
 * is needed, is turned off. */
static rbf_status choose_dt(pilot *pl, const rbf_render_params *in, double tau_dt, double target,
                            rbf_render_params *p, rbf_error_plan *plan)
{
    double rmin = rbf_min_radius_on_screen(pl->scene, pl->camera, in, in->width, in->height,
                                           p->sigma, INFINITY);
    if (!(rmin < INFINITY))
        rmin = rbf_min_radius(&pl->scene->p);
    plan->min_radius = rmin;
    const double dt0 = fmin(0.5 * rmin, tau_dt);
    double d_prev = INFINITY, rho_prev = 2.0;
    int at_floor = 0, k = 0;
    rbf_render_params coarse = *p, fine = *p;
    coarse.alpha_ext = fine.alpha_ext = 1.0f;
    rbf_status st = RBF_OK;
    for (; k <= MAX_HALVINGS; ++k) {
        coarse.dt = (float)(dt0 * pow(2.0, 1 - k));
        fine.dt = (float)(dt0 * pow(2.0, -k));
        const double d = pilot_diff(pl, &coarse, &fine, &st);
        if (st)
            return st;
        if (k > 0 && d >= d_prev) { /* the floor: the previous dt was the best */
            plan->step = d_prev * rho_prev / (rho_prev - 1.0);
            at_floor = 1;
            --k;
            break;
        }
        const double rho = k > 0 ? fmin(4.0, fmax(2.0, d_prev / d)) : 2.0;
        plan->step = d / (rho - 1.0);
        if (plan->step <= target / 3.0)
            break;
        d_prev = d;
        rho_prev = rho;
    }
    if (k > MAX_HALVINGS)
        k = MAX_HALVINGS; /* its estimate stands as the prediction */
    p->dt = (float)(dt0 * pow(2.0, -k));
    if (at_floor && plan->truncation + plan->step + (1.0 - p->alpha_ext) > target)
        p->alpha_ext = 1.0f; /* exact: termination's share goes to the step */
    return RBF_OK;
}

rbf_status rbf_plan_target_error(const rbf_scene *scene, const rbf_camera *camera,
                                 const rbf_tfn *tfns, int num_tfns, const rbf_render_params *in,
                                 rbf_render_params *out, rbf_error_plan *plan)
{
    rbf_status st = check_plan_args(scene, camera, tfns, num_tfns, in, out, plan);
    if (st)
        return st;
    const double target = in->target_error;
    rbf_render_params p = *in;
    p.target_error = 0.0f;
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
    pilot pl;
    memset(&pl, 0, sizeof pl);
    pl.scene = scene;
    pl.camera = camera;
    pl.tfns = tfns;
    pl.num_tfns = num_tfns;
    pl.width = p.width;
    pl.height = p.height;
    pl.count_work = in->count_work != 0;

    /* steps: a fraction of the smallest radius on screen, shorter where the
     * transfer function is opaque (tau dt <= 1/2); its steepness is left to
     * the pilots (a step in opacity makes the step error first order, which
     * the halving assumes anyway) */
    double tau_max, slope_max;
    tfn_scales(tfns, num_tfns, p.opacity_scale, &tau_max, &slope_max);
    (void)slope_max;
    const double tau_dt = tau_max > 0.0 ? 0.5 / tau_max : INFINITY;
    if ((st = choose_sigma(&pl, in, tau_dt, target, &p, plan)) ||
        (st = choose_dt(&pl, in, tau_dt, target, &p, plan)))
        goto done;

    plan->termination = 1.0 - p.alpha_ext;
    plan->predicted = plan->truncation + plan->step + plan->termination;
    plan->pilot_renders = pl.renders;
    plan->pilot_evaluations = pl.evaluations;
    plan->pilot_kernel_slots = pl.kernel_slots;
    plan->pilot_samples = pl.samples;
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
    rbf_plan_record_context(plan, scene, camera, tfns, num_tfns, in);
    st = rbf_ok();
done:
    for (int i = 0; i < MAX_PILOTS; ++i)
        rbf_framebuffer_release(pl.cache[i].fb);
    return st;
}
