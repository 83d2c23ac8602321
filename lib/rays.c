#include "rays.h"

#include <math.h>

#include "kernel_api.h"
#include "camera.h"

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

/* The first sample index of the frame no ray can take before: the rays'
 * origins are moved to it (in double, then rounded once), so that a camera
 * far from the data (1e6 radii) keeps the float sample positions o + t d
 * small, instead of cancelling two large floats at every sample. The same
 * for every ray of the frame, so sample positions stay independent of the
 * packet, tile and thread. */
/* Moved origins spread along the rays, which widens the packets' bounding
 * cylinders (their row bounds cost 8-12% of a frame with the camera near the
 * data): so rays start at the eye unless it is this many samples away, where
 * float t from the eye still resolves a sample to 1/32768 of dt. */
#define RBF_SHIFT_MIN 512.0

double rbf_frame_sample_base(const rbf_frame *f)
{
    const double near = rbf_view_near(&f->view, f->box_lo, f->box_hi);
    const double k = floor(near / f->dt - 1.0);
    return k > RBF_SHIFT_MIN ? k : 0.0;
}

void rbf_ray_setup(const rbf_frame *f, int i, int j, rbf_ray *ray)
{
    double o[3], d[3];
    rbf_view_ray(&f->view, i, j, o, d);
    const double kbase = rbf_frame_sample_base(f), shift = kbase * f->dt;
    for (int a = 0; a < 3; ++a) {
        ray->o[a] = (float)(o[a] + shift * d[a]);
        ray->d[a] = (float)d[a];
        ray->inv_d[a] = safe_inverse(ray->d[a]);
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
