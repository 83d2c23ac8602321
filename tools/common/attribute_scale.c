/* Colour-by-attribute scales (attribute_scale.h). symlog is matplotlib's
 * SymmetricalLogTransform with linscale 1 and base 10:
 * T(a) = a L inside |a| <= t, sign(a) t (L + log10(|a| / t)) outside, L = 1 / (1 - 1/10). */
#include "attribute_scale.h"

#include <math.h>
#include <string.h>

static const char *const scale_names[] = {"linear", "log", "symlog"};
static const double linscale_adj = 1.0 / (1.0 - 0.1);

int rbft_scale_from_name(const char *s)
{
    int k;
    for (k = 0; s && k < 3; ++k)
        if (strcmp(s, scale_names[k]) == 0)
            return k;
    return -1;
}

const char *rbft_scale_name(int scale)
{
    return scale >= 0 && scale < 3 ? scale_names[scale] : "linear";
}

double rbft_scale_forward(int scale, double linthresh, double a)
{
    if (scale == RBFT_SCALE_LOG)
        return log10(a);
    if (scale == RBFT_SCALE_SYMLOG) {
        if (fabs(a) <= linthresh)
            return a * linscale_adj;
        return (a < 0.0 ? -1.0 : 1.0) * linthresh * (linscale_adj + log10(fabs(a) / linthresh));
    }
    return a;
}

double rbft_scale_inverse(int scale, double linthresh, double t)
{
    if (scale == RBFT_SCALE_LOG)
        return pow(10.0, t);
    if (scale == RBFT_SCALE_SYMLOG) {
        if (fabs(t) <= linthresh * linscale_adj)
            return t / linscale_adj;
        return (t < 0.0 ? -1.0 : 1.0) * linthresh * pow(10.0, fabs(t) / linthresh - linscale_adj);
    }
    return t;
}
