#include "frame/steps.h"

#include <math.h>

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

void rbf_steps_setup(const rbf_view *view, int width, int height, double dt, float max_factor,
                     int order, double kbase, rbf_steps *out)
{
    int levels = 0, w = 1;
    while (levels < RBF_STEPS_LEVELS_MAX && (double)w * 3.0 <= (double)max_factor)
        w *= 3, ++levels;
    out->levels = levels;
    out->max_width = w;
    out->order = order == 2 ? 2 : 1;
    out->phase = (float)fmod(kbase, (double)w);
    /* perspective: a pixel spans |du| (or |dv|) per unit of the central ray's
     * unnormalised direction, i.e. an angle theta; orthographic: a constant
     * |ou| (or |ov|) */
    double centre[3];
    for (int a = 0; a < 3; ++a)
        centre[a] = view->d00[a] + 0.5 * width * view->du[a] + 0.5 * height * view->dv[a];
    const double cn = norm3(centre);
    const double ang = cn > 0.0 ? fmax(norm3(view->du), norm3(view->dv)) / cn : 0.0;
    const double ortho = fmax(norm3(view->ou), norm3(view->ov));
    out->theta = (float)ang;
    out->foot_abs0 = ortho / dt;
    out->foot0 = (float)(ortho / dt + kbase * ang);
}

int rbf_steps_width(const rbf_steps *st, double s, double k_end, double T)
{
    double foot = fmax(1.0, st->foot_abs0 + s * (double)st->theta);
    if (st->order == 2)
        foot *= foot;
    int w = 1;
    for (int j = 1; j <= st->levels; ++j) {
        const int m = w * 3;
        const double mp = st->order == 2 ? (double)m * m : (double)m;
        if (fmod(s, (double)m) != 0.0 || s + m > k_end || mp * T > foot)
            break;
        w = m;
    }
    return w;
}
