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
 *          estimated from the pilots at dt and dt/2 (twice their difference:
 *          first order, the safe assumption) is at most a third of the target.
 * A pilot cannot see every pixel, so each part is held to a third of the
 * target and the prediction is their sum. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "camera/camera.h"
#include "runtime/error.h"
#include "frame/frame.h"
#include "frame/framebuffer.h"
#include "render/frame_render.h"
#include "scene/scene.h"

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
    rbf_frame_view fv; /* what rbf_render would check, and render below any planning */
    rbf_status st = rbf_check_render_args(pl->scene, pl->camera, pl->tfns, pl->num_tfns, &q, fb, &fv);
    if (st)
        return st;
    return rbf_frame_render(pl->scene, pl->camera, pl->tfns, pl->num_tfns, &q, &fv, fb, NULL, NULL,
                            NULL);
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

/* The view of the final image relative to the scene centre (the particles'
 * frame), and the view axis. */
static rbf_status relative_view(const rbf_scene *scene, const rbf_camera *camera, int W, int H,
                                rbf_view *v, double axis[3])
{
    rbf_camera rel = *camera;
    for (int a = 0; a < 3; ++a) {
        rel.eye[a] -= scene->p.center[a];
        rel.look_at[a] -= scene->p.center[a];
    }
    rbf_status st = rbf_view_setup(&rel, W, H, v);
    if (st)
        return st;
    const int persp = v->du[0] != 0.0 || v->du[1] != 0.0 || v->du[2] != 0.0;
    /* the centre of the image plane: corner + W/2 steps + H/2 steps is on the axis */
    double n2 = 0.0;
    for (int a = 0; a < 3; ++a) {
        axis[a] = persp ? v->d00[a] + 0.5 * W * v->du[a] + 0.5 * H * v->dv[a] : v->d00[a];
        n2 += axis[a] * axis[a];
    }
    for (int a = 0; a < 3; ++a)
        axis[a] /= sqrt(n2);
    return rbf_ok();
}

/* Does some pixel ray of the view pass within reach (support radius) of c,
 * at t >= 0? Exact for particles under a few pixels wide; a larger one
 * counts when its disc of reach meets the image (conservative). */
static int reached_by_a_ray(const rbf_view *v, const double axis[3], int W, int H,
                            const double c[3], double reach)
{
    const int persp = v->du[0] != 0.0 || v->du[1] != 0.0 || v->du[2] != 0.0;
    const double *su = persp ? v->du : v->ou, *sv = persp ? v->dv : v->ov;
    const double su2 = su[0] * su[0] + su[1] * su[1] + su[2] * su[2];
    const double sv2 = sv[0] * sv[0] + sv[1] * sv[1] + sv[2] * sv[2];
    double rel[3], depth = 0.0;
    for (int a = 0; a < 3; ++a) {
        rel[a] = c[a] - v->o00[a];
        depth += rel[a] * axis[a];
    }
    if (depth <= reach) /* at or behind the eye (plane): count it */
        return 1;
    /* image-plane coordinates (u, v) in pixels, and the pixel spacing there */
    /* perspective: rel = depth (d00 + u du + v dv), d00 = axis + corner;
     * orthographic: rel = u ou + v ov + depth d00 from the corner o00 */
    double q[3], u = 0.0, w = 0.0, spacing;
    for (int a = 0; a < 3; ++a)
        q[a] = persp ? rel[a] / depth - v->d00[a] : rel[a] - depth * v->d00[a];
    for (int a = 0; a < 3; ++a) {
        u += q[a] * su[a] / su2;
        w += q[a] * sv[a] / sv2;
    }
    spacing = (persp ? depth : 1.0) * sqrt(su2 < sv2 ? su2 : sv2);
    /* reach in pixels of the plane through c: a ray at angle theta to the
     * axis passes at distance >= (plane offset) cos(theta), so a ray within
     * reach is within reach / cos(theta) in the plane (theta: c's own
     * direction, the nearby pixels' being about the same; one pixel of margin) */
    const double dist = sqrt(rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2]);
    const double R = reach / spacing * (persp ? dist / depth : 1.0);
    if (u + R + 1.0 < 0.0 || u - R - 1.0 > W || w + R + 1.0 < 0.0 || w - R - 1.0 > H)
        return 0;
    if (R > 3.0)
        return 1;
    const int i0 = (int)fmax(0.0, floor(u - R - 1.5)), i1 = (int)fmin(W - 1.0, ceil(u + R + 0.5));
    const int j0 = (int)fmax(0.0, floor(w - R - 1.5)), j1 = (int)fmin(H - 1.0, ceil(w + R + 0.5));
    for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
            double o[3], d[3], t = 0.0, b2 = 0.0;
            rbf_view_ray(v, i, j, o, d);
            for (int a = 0; a < 3; ++a)
                t += (c[a] - o[a]) * d[a];
            for (int a = 0; a < 3; ++a) {
                const double e = c[a] - o[a] - t * d[a];
                b2 += e * e;
            }
            if (b2 < reach * reach && t + sqrt(reach * reach - b2) > 0.0)
                return 1;
        }
    return 0;
}

/* The smallest radius of a shown, non-zero particle that some ray of the
 * final W x H image passes within sigma radii of; INFINITY if none does. */
static double min_radius_on_screen(const rbf_scene *scene, const rbf_camera *camera,
                                   const rbf_render_params *p, int W, int H, double sigma)
{
    const rbf_particles *q = &scene->p;
    rbf_view v;
    double axis[3], best = INFINITY;
    if (relative_view(scene, camera, W, H, &v, axis))
        return INFINITY;
    for (size_t i = 0; i < q->n; ++i) {
        const double r = q->radius ? q->radius[i] : q->radius_const;
        if (!(r < best))
            continue; /* cannot lower the minimum */
        if ((q->value ? q->value[i] : q->value_const) == 0.0f ||
            !rbf_field_shown(p, q->field ? q->field[i] : 0u))
            continue; /* contributes nothing */
        const double c[3] = {q->x[i], q->y[i], q->z[i]};
        if (reached_by_a_ray(&v, axis, W, H, c, sigma * r))
            best = r;
    }
    return best;
}

/* The planner's own arguments, and the render's as the pilots will see them
 * (target_error off; checked at 1 x 1, the pilots' size being the planner's). */
static rbf_status check_plan_args(const rbf_scene *scene, const rbf_camera *camera,
                                  const rbf_tfn *tfns, int num_tfns,
                                  const rbf_render_params *in, const rbf_render_params *out,
                                  const rbf_error_plan *plan)
{
    if (!out) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "out is NULL");
    if (!plan) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "plan is NULL");
    if (!in) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "params is NULL");
    const double target = in->target_error;
    /* in float, as the field is: the double 1e-6 is above the float 1e-6 */
    if (!(in->target_error >= RBF_TARGET_ERROR_MIN && in->target_error <= 1.0f))
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "target_error = %.9g must be in [1e-6, 1]", target);
    rbf_render_params c = *in;
    c.target_error = 0.0f;
    c.width = c.height = 1;
    rbf_framebuffer probe = {1, 1, NULL};
    float px[4];
    probe.rgba = px;
    return rbf_check_render_args(scene, camera, tfns, num_tfns, &c, &probe, NULL);
}

/* sigma: the smallest candidate whose pilot differs from the sigma = 6 pilot
 * by at most a third of the target, at a quarter of the smallest radius the
 * pilot's own rays reach at sigma = 6 (or half the opaque step tau_dt). */
static rbf_status choose_sigma(pilot *pl, const rbf_render_params *in, double tau_dt,
                               double target, rbf_render_params *p, rbf_error_plan *plan)
{
    double rmin = min_radius_on_screen(pl->scene, pl->camera, in, p->width, p->height,
                                       SIGMA_CONVERGED);
    if (!(rmin < INFINITY)) /* no particle is on screen: any step gives the background */
        rmin = min_radius(&pl->scene->p);
    p->dt = (float)fmin(0.25 * rmin, 0.5 * tau_dt);
    p->sigma = SIGMA_CONVERGED;
    rbf_render_params conv = *p;
    conv.alpha_ext = 1.0f;
    conv.kernel = RBF_KERNEL_GAUSSIAN;
    conv.amplitude_tolerance = 0.0f; /* its truncation counts as sigma's */
    rbf_status st = pilot_render(pl, &conv, pl->a);
    if (st)
        return st;
    const int ncand = (int)(sizeof sigma_candidates / sizeof *sigma_candidates);
    for (int c = 0; c < ncand; ++c) {
        rbf_render_params q = *p;
        q.alpha_ext = 1.0f;
        q.sigma = sigma_candidates[c];
        if ((st = pilot_render(pl, &q, pl->b)))
            return st;
        plan->truncation = max_abs_diff(pl->a, pl->b);
        p->sigma = q.sigma;
        if (plan->truncation <= target / 3.0)
            break;
    }
    return RBF_OK;
}

/* dt: start at half the smallest radius the image's own rays reach at the
 * chosen sigma (a particle no ray passes through is in neither this image
 * nor the converged one: its size does not matter), then halve until the
 * step error estimated from the dt - dt/2 pilot difference d is <= target /
 * 3: d rho / (rho - 1), rho the ratio of consecutive differences (the
 * observed order, 2^p), clamped to [2, 4], 2 (first order, the safe
 * assumption) until there are two. When d grows as dt halves, float32
 * rounding over the longer sum of samples has overtaken the step error (the
 * floor): halving more only errs more, so dt goes back to the previous one
 * (the smallest difference), and early termination, if its share is needed,
 * is turned off. */
static rbf_status choose_dt(pilot *pl, const rbf_render_params *in, double tau_dt, double target,
                            rbf_render_params *p, rbf_error_plan *plan)
{
    double rmin = min_radius_on_screen(pl->scene, pl->camera, in, in->width, in->height, p->sigma);
    if (!(rmin < INFINITY))
        rmin = min_radius(&pl->scene->p);
    plan->min_radius = rmin;
    double dt = fmin(0.5 * rmin, tau_dt), d_prev = INFINITY, step_prev = INFINITY;
    int at_floor = 0;
    p->dt = (float)dt;
    rbf_render_params q = *p;
    q.alpha_ext = 1.0f;
    rbf_status st = pilot_render(pl, &q, pl->a);
    if (st)
        return st;
    for (int h = 0; h < MAX_HALVINGS; ++h) {
        q.dt = (float)(0.5 * dt);
        if ((st = pilot_render(pl, &q, pl->b)))
            return st;
        const double d = max_abs_diff(pl->a, pl->b);
        if (h > 0 && d >= d_prev) { /* the floor: the previous dt was the best */
            dt *= 2.0;
            plan->step = step_prev;
            at_floor = 1;
            break;
        }
        const double rho = h > 0 ? fmin(4.0, fmax(2.0, d_prev / d)) : 2.0;
        plan->step = d * rho / (rho - 1.0);
        if (plan->step <= target / 3.0)
            break;
        d_prev = d;
        step_prev = plan->step;
        dt *= 0.5;
        rbf_framebuffer *t = pl->a;
        pl->a = pl->b;
        pl->b = t;
    }
    if (at_floor && plan->truncation + plan->step + (1.0 - p->alpha_ext) > target)
        p->alpha_ext = 1.0f; /* exact: termination's share goes to the step */
    p->dt = (float)dt;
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
    pilot pl = {scene, camera, tfns, num_tfns, NULL, NULL, 0};
    st = rbf_framebuffer_create(p.width, p.height, &pl.a);
    if (!st)
        st = rbf_framebuffer_create(p.width, p.height, &pl.b);
    if (st) {
        rbf_framebuffer_release(pl.a);
        return st;
    }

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
