#include "frame/rays.h"

#include <math.h>

#include "kernel_api.h"
#include "camera/camera.h"
#include "camera/vec3.h"

int rbf_ray_box(const double o[3], const double d[3], const double lo[3], const double hi[3],
                double *t_enter, double *t_exit)
{
    double tn = 0.0, tf = INFINITY;
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0) {
            if (o[a] < lo[a] || o[a] > hi[a])
                return 0;
            continue;
        }
        double t0 = (lo[a] - o[a]) / d[a], t1 = (hi[a] - o[a]) / d[a];
        if (t0 > t1) {
            double s = t0;
            t0 = t1;
            t1 = s;
        }
        tn = t0 > tn ? t0 : tn;
        tf = t1 < tf ? t1 : tf;
    }
    *t_enter = tn;
    *t_exit = tf;
    return tn < tf;
}

double rbf_first_sample_at_or_after(double t, double dt)
{
    double k = ceil(t / dt - 0.5);
    if (k < 0.0)
        k = 0.0;
    /* t / dt rounds: settle the boundary with the defining inequality itself */
    while ((k + 0.5) * dt < t)
        k += 1.0;
    while (k > 0.0 && (k - 0.5) * dt >= t)
        k -= 1.0;
    return k;
}

/* A zero direction component would make (lo - o) / d a 0 * inf NaN in the
 * kernels' slab test; a huge finite inverse gives the same answer. */
static float safe_inverse(float d)
{
    if (fabsf(d) < 1e-30f)
        return d < 0.0f ? -1e30f : 1e30f;
    return 1.0f / d;
}

/* The first sample index of the frame no ray can take before. The rays'
 * float origins are moved there (in double, then rounded once) and their
 * indices counted from it, so that with a camera far from the data (1e6
 * radii) float t and the traversal stay as accurate as near it, and the
 * counters as small. The same for every ray of the frame, so sample
 * positions stay independent of the packet, tile and thread. */
double rbf_frame_sample_base(const rbf_frame *f)
{
    const double near = rbf_view_near(&f->view, f->box_lo, f->box_hi);
    const double k = floor(near / f->dt - 1.0);
    return k > 0.0 ? k : 0.0;
}

void rbf_ray_setup(const rbf_frame *f, int i, int j, rbf_ray *ray)
{
    double o[3], d[3];
    rbf_view_ray(&f->view, i, j, o, d);
    const double kbase = f->sample_base, shift = kbase * f->dt;
    for (int a = 0; a < 3; ++a) {
        ray->o[a] = (float)(o[a] + shift * d[a]);
        ray->d[a] = (float)d[a];
        ray->inv_d[a] = safe_inverse(ray->d[a]);
    }
    /* sample k' (index from kbase) at o + (kbase + k' + 0.5) dt d, times the
     * kernel's table scale, as a float pair for base and step (rbf_ray) */
    for (int a = 0; a < 3; ++a) {
        const double base = (o[a] + (kbase + 0.5) * f->dt * d[a]) * f->table_scale;
        const double step = f->dt * d[a] * f->table_scale;
        ray->base_hi[a] = (float)base;
        ray->base_lo[a] = (float)(base - ray->base_hi[a]);
        ray->step_hi[a] = (float)step;
        ray->step_lo[a] = (float)(step - ray->step_hi[a]);
    }
    double te, tx;
    ray->klo = ray->khi = 0.0f;
    if (i < 0 || j < 0 || i >= f->width || j >= f->height)
        return;
    if (!rbf_ray_box(o, d, f->box_lo, f->box_hi, &te, &tx))
        return;
    double klo = rbf_first_sample_at_or_after(te, f->dt);
    double khi = rbf_first_sample_at_or_after(tx, f->dt);
    ray->klo = (float)(klo - kbase);
    ray->khi = (float)(khi - kbase);
}

/* A brick's share of a ray: t in the global extent's [t_enter, t_exit) and
 * in each of the brick's slabs [t(lo), t(hi)) (reversed where d < 0; lo <=
 * o < hi where d = 0). Every brick takes its world ray from the same view
 * and a shared plane's t from the same expression (p - o) / d, monotone in
 * p, so the intervals of a k-d partition's bricks partition the extent's:
 * each sample is taken by exactly one brick. */
void rbf_ray_brick_range(const rbf_frame *f, int i, int j, float *klo, float *khi, float *tin,
                         float *tout)
{
    const rbf_brick_clip *c = f->brick;
    *klo = *khi = *tin = *tout = 0.0f;
    double o[3], d[3], te, tx;
    rbf_view_ray(&c->view, i, j, o, d);
    if (!rbf_ray_box(o, d, c->ext_lo, c->ext_hi, &te, &tx))
        return;
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0) {
            if (!(o[a] >= c->lo[a] && o[a] < c->hi[a]))
                return;
            continue;
        }
        const double t_lo = (c->lo[a] - o[a]) / d[a], t_hi = (c->hi[a] - o[a]) / d[a];
        const double t0 = d[a] > 0.0 ? t_lo : t_hi, t1 = d[a] > 0.0 ? t_hi : t_lo;
        te = t0 > te ? t0 : te;
        tx = t1 < tx ? t1 : tx;
    }
    if (!(te < tx))
        return;
    const double kbase = f->sample_base, shift = kbase * f->dt;
    *klo = (float)(rbf_first_sample_at_or_after(te, f->dt) - kbase);
    *khi = (float)(rbf_first_sample_at_or_after(tx, f->dt) - kbase);
    *tin = (float)(te - shift);
    *tout = (float)(tx - shift);
}

/* 3 x 3 determinant of the columns a, b, c */
static double det3(const double a[3], const double b[3], const double c[3])
{
    return a[0] * (b[1] * c[2] - b[2] * c[1]) - b[0] * (a[1] * c[2] - a[2] * c[1]) +
           c[0] * (a[1] * b[2] - a[2] * b[1]);
}

/* Whether no ray of a perspective view's width x height image meets the box
 * [lo, hi] because the box lies outside a plane through the eye that every
 * ray leaves forwards: with m the plane's unit normal, a ray point o + t d
 * has (x - o) . m = t (d . m) >= 0 when d . m > 0, so a box whose every
 * corner has (x - o) . m < 0 is missed. The planes are the eye's (the image
 * plane's normal du x dv) and the view's four sides, each moved outwards by
 * 1% of the image (or 1e-3 radians, if more). The margins are for rounding,
 * with room to spare:
 * - a plane is used only if each image corner's ray D has D . m >= 1e-4
 *   (|d00| + width |du| + height |dv|), so that every pixel's rounded
 *   direction (double, and the kernel's float) has d . m > 0 (for the eye's
 *   plane: the image corners within about 89.994 degrees of its normal);
 * - the box's corners have (x - o) . m < -1e-2 S, S = sum over the axes of
 *   the largest |corner - o|. Each ball lies in the box, so S >= 3 R for its
 *   radius R, and |q| (ball centre - the ray's moved origin) <= 3 S. The
 *   double box test (rbf_ray_box: relative 2^-52 per slab) and the float rays
 *   (origins and directions, relative 2^-24) move a hit off the exact ray by
 *   ~1e-6 S. The float sphere test takes a root b -+ sqrt(R^2 - h^2) at or
 *   after the eye; the rounding of h^2 puts that point within sqrt(10 eps |q|
 *   R) <= 8e-4 S (eps = 2^-24) of the ball, so at (x - o) . m < -9e-3 S,
 *   where no point at or after the eye is. */
static int box_outside_plane(const rbf_view *v, int width, int height, double extent,
                             double m[3], const double lo[3], const double hi[3])
{
    const double len = sqrt(dot3(m, m));
    if (!(len > 0.0) || !isfinite(len))
        return 0;
    double centre[3]; /* the image centre's ray: m towards it */
    for (int a = 0; a < 3; ++a)
        centre[a] = v->d00[a] + 0.5 * width * v->du[a] + 0.5 * height * v->dv[a];
    const double orient = dot3(centre, m) > 0.0 ? 1.0 : -1.0;
    for (int a = 0; a < 3; ++a)
        m[a] *= orient / len;
    for (int c = 0; c < 4; ++c) {
        const double si = c & 1 ? width : 0.0, sj = c & 2 ? height : 0.0;
        double dir[3];
        for (int a = 0; a < 3; ++a)
            dir[a] = v->d00[a] + si * v->du[a] + sj * v->dv[a];
        if (!(dot3(dir, m) >= 1e-4 * extent))
            return 0;
    }
    double front = 0.0, size = 0.0; /* the box's corner furthest inside; S */
    for (int a = 0; a < 3; ++a) {
        const double ql = lo[a] - v->o00[a], qh = hi[a] - v->o00[a];
        front += fmax(ql * m[a], qh * m[a]);
        size += fmax(fabs(ql), fabs(qh));
    }
    return isfinite(size) && front < -1e-2 * size;
}

static int box_outside_view(const rbf_view *v, int width, int height, const double lo[3],
                            const double hi[3])
{
    if (width < 1 || height < 1)
        return 0;
    const double *du = v->du, *dv = v->dv;
    const double d00 = sqrt(dot3(v->d00, v->d00)), ui = sqrt(dot3(du, du)),
                 uj = sqrt(dot3(dv, dv));
    const double extent = d00 + width * ui + height * uj;
    double m[3];
    cross3(du, dv, m); /* the eye's plane */
    if (box_outside_plane(v, width, height, extent, m, lo, hi))
        return 1;
    if (!(ui > 0.0) || !(uj > 0.0))
        return 0;
    /* the sides: through the eye and the image's edges moved out by g pixels */
    const double gi = fmax(0.01 * width, 1e-3 * d00 / ui), gj = fmax(0.01 * height, 1e-3 * d00 / uj);
    for (int side = 0; side < 4; ++side) {
        const int along_i = side < 2; /* the left/right edges: moved along du */
        const double s = side & 1 ? (along_i ? width + gi : height + gj) : -(along_i ? gi : gj);
        const double *step = along_i ? du : dv, *edge = along_i ? dv : du;
        double e[3];
        for (int a = 0; a < 3; ++a)
            e[a] = v->d00[a] + s * step[a];
        cross3(e, edge, m);
        if (box_outside_plane(v, width, height, extent, m, lo, hi))
            return 1;
    }
    return 0;
}

rbf_box_view rbf_view_box_pixels(const rbf_view *v, int width, int height, const double lo[3],
                                 const double hi[3], double rect[4])
{
    const int ortho = v->du[0] == 0.0 && v->du[1] == 0.0 && v->du[2] == 0.0 &&
                      v->dv[0] == 0.0 && v->dv[1] == 0.0 && v->dv[2] == 0.0;
    /* a point p - o00 = c0 a + c1 b + c2 d00 (Cramer): perspective a = du, b =
     * dv, on the ray of pixel centre (c0, c1) / c2 when c2 > 0; orthographic a
     * = ou, b = ov, on the ray of pixel centre (c0, c1) */
    const double *a = ortho ? v->ou : v->du, *b = ortho ? v->ov : v->dv, *d = v->d00;
    rect[0] = rect[2] = INFINITY;
    rect[1] = rect[3] = -INFINITY;
    if (!ortho && box_outside_view(v, width, height, lo, hi))
        return RBF_BOX_UNSEEN;
    const double det = det3(a, b, d);
    if (!(fabs(det) > 0.0) || !isfinite(det))
        return RBF_BOX_UNBOUNDED;
    for (int corner = 0; corner < 8; ++corner) {
        double q[3];
        for (int k = 0; k < 3; ++k)
            q[k] = ((corner >> k) & 1 ? hi[k] : lo[k]) - v->o00[k];
        double c0 = det3(q, b, d) / det, c1 = det3(a, q, d) / det;
        if (!ortho) {
            const double c2 = det3(a, b, q) / det;
            /* a corner at or behind the eye's plane (and another in front
             * of it, or too near it): no finite bound */
            if (!(c2 > 0.0))
                return RBF_BOX_UNBOUNDED;
            c0 /= c2;
            c1 /= c2;
        }
        if (!isfinite(c0) || !isfinite(c1))
            return RBF_BOX_UNBOUNDED;
        rect[0] = c0 < rect[0] ? c0 : rect[0];
        rect[1] = c0 > rect[1] ? c0 : rect[1];
        rect[2] = c1 < rect[2] ? c1 : rect[2];
        rect[3] = c1 > rect[3] ? c1 : rect[3];
    }
    return RBF_BOX_IN_RECT;
}
