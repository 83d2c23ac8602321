/* Which particles the rays of an image reach (screen_radius.h). */
#include <math.h>

#include "camera/camera.h"
#include "frame/frame.h"
#include "planner/screen_radius.h"
#include "runtime/error.h"
#include "scene/scene.h"

double rbf_min_radius(const rbf_particles *p)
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

double rbf_min_radius_on_screen(const rbf_scene *scene, const rbf_camera *camera,
                            const rbf_render_params *p, int W, int H, double sigma, double below)
{
    const rbf_particles *q = &scene->p;
    rbf_view v;
    double axis[3], best = below;
    if (relative_view(scene, camera, W, H, &v, axis))
        return below;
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

