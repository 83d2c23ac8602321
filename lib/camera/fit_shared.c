/* The camera fit and the support box of particles spread over several holders
 * (rbfvol.h, "rbf_fit_..."): the steps of camera_fit.c run on each holder's rows,
 * their minima, maxima and counts combined, so the result is the one-call fit's
 * bit for bit. */
#include <math.h>
#include <stdlib.h>

#include "runtime/error.h"
#include "camera/fit_stages.h"

/* A holder's rows: n may be 0 (xyz then may be NULL); otherwise checked as
 * rbf_camera_fit checks its arrays. */
static rbf_status check_rows(const char *what, const rbf_fit_cut *cut, size_t n,
                             const float *xyz, const float *radii, float radius, float sigma)
{
    if (!cut)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s: cut is NULL", what);
    if (n == 0)
        return RBF_OK;
    if (!xyz)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s: xyz is NULL", what);
    return fit_check_spheres(what, n, xyz, radii, radius, sigma);
}

rbf_status rbf_fit_cut_from_sample(size_t n_total, size_t m, const float *centres,
                                   int keep_outliers, rbf_fit_cut *cut)
{
    size_t stride = rbf_fit_sample_stride(n_total), i;
    double *c;
    rbf_status st;
    if (!cut || (!centres && m))
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "fit cut: %s is NULL", !cut ? "cut" : "centres");
    if (n_total == 0)
        return rbf_fail(RBF_ERR_NO_PARTICLES, "fit cut: n_total = 0: no particles to frame");
    if (m != (n_total + stride - 1) / stride)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "fit cut: m = %zu centres, but the sample of "
                        "n_total = %zu particles has %zu (every %zu-th)", m, n_total,
                        (n_total + stride - 1) / stride, stride);
    for (i = 0; i < 3 * m; ++i)
        if (!isfinite(centres[i]))
            return rbf_fail(RBF_ERR_NONFINITE_POSITION, "fit cut: centre %zu is not finite",
                            i / 3);
    if (keep_outliers) {
        cut->center[0] = cut->center[1] = cut->center[2] = 0.0;
        cut->cut2 = INFINITY;
        return rbf_ok();
    }
    if (!(c = (double *)malloc((3 * m + 1) * sizeof *c)))
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "fit cut: no memory for the sample");
    for (i = 0; i < 3 * m; ++i)
        c[i] = centres[i];
    st = fit_cut_of_sample(n_total, m, c, cut);
    free(c);
    return st ? st : rbf_ok();
}

void rbf_fit_extent_merge(rbf_fit_extent *into, const rbf_fit_extent *other)
{
    if (!into || !other)
        return;
    for (int a = 0; a < 3; ++a) {
        into->lo[a] = other->lo[a] < into->lo[a] ? other->lo[a] : into->lo[a];
        into->hi[a] = other->hi[a] > into->hi[a] ? other->hi[a] : into->hi[a];
    }
    for (int k = 0; k < 4; ++k)
        into->wedge[k] = other->wedge[k] > into->wedge[k] ? other->wedge[k] : into->wedge[k];
    into->left += other->left;
}

rbf_status rbf_fit_extent_of(const rbf_fit_cut *cut, const rbf_camera_fit_spec *spec, size_t n,
                             const float *xyz, const float *radii, float radius, float sigma,
                             rbf_fit_extent *ext)
{
    spheres s = {n, xyz, radii, radius, NULL, sigma};
    fit_basis b;
    rbf_status st;
    if (!ext)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "fit extent: ext is NULL");
    *ext = rbf_fit_extent_empty();
    if ((st = check_rows("fit extent", cut, n, xyz, radii, radius, sigma)) ||
        (spec && (st = fit_setup(spec, &b))))
        return st;
    fit_extent(&s, cut, spec ? &b : NULL, ext);
    return rbf_ok();
}

rbf_status rbf_fit_wedge_of(const rbf_fit_cut *cut, const rbf_camera_fit_spec *spec,
                            const rbf_fit_extent *all, size_t n, const float *xyz,
                            const float *radii, float radius, float sigma, rbf_fit_extent *ext)
{
    spheres s = {n, xyz, radii, radius, NULL, sigma};
    fit_basis b;
    rbf_status st;
    if (!spec || !all || !ext)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "fit wedge: %s is NULL",
                        !spec ? "spec" : !all ? "all" : "ext");
    if ((st = check_rows("fit wedge", cut, n, xyz, radii, radius, sigma)) ||
        (st = fit_setup(spec, &b)))
        return st;
    for (int k = 0; k < 4; ++k)
        ext->wedge[k] = -INFINITY;
    fit_wedge(&s, cut, &b, spec, all, ext);
    return rbf_ok();
}

rbf_status rbf_fit_finish(const rbf_camera_fit_spec *spec, const rbf_fit_extent *all,
                          rbf_camera *camera, size_t *outliers)
{
    fit_basis b;
    rbf_status st;
    if (!spec || !all || !camera)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "fit finish: %s is NULL",
                        !spec ? "spec" : !all ? "all" : "camera");
    if ((st = fit_setup(spec, &b)))
        return st;
    return fit_finish(spec, &b, all, camera, outliers);
}
