/* The steps of the camera fit and the support box (camera_fit.c), shared by the
 * one-call fit and the fit of particles spread over holders (fit_shared.c,
 * rbfvol.h "rbf_fit_..."), so that both take the same numbers through the same
 * code. */
#ifndef RBF_FIT_STAGES_H
#define RBF_FIT_STAGES_H

#include "rbfvol.h"
#include "scene/particles.h"

/* The spheres to frame: caller's floats, or a committed scene's particles. */
typedef struct spheres {
    size_t n;
    const float *xyz, *radii; /* caller's arrays (xyz NULL: the scene's) */
    float radius;
    const rbf_particles *p;
    double sigma;
} spheres;

/* The view's right, up and back (towards the eye). */
typedef struct fit_basis {
    double right[3], up[3], back[3];
} fit_basis;

/* The checks of the caller's arrays (what = "camera fit", ...); n = 0 refused. */
rbf_status fit_check_spheres(const char *what, size_t n, const float *xyz, const float *radii,
                             float radius, float sigma);
/* spec's fields, then its basis. */
rbf_status fit_setup(const rbf_camera_fit_spec *spec, fit_basis *b);
/* The outlier rule from the sample's m centres (3m doubles, in sample order) of
 * n_total spheres. */
rbf_status fit_cut_of_sample(size_t n_total, size_t m, const double *centres, rbf_fit_cut *cut);
/* Adds the kept spheres of s to e: lo, hi along b's axes (NULL: x, y, z), left. */
void fit_extent(const spheres *s, const rbf_fit_cut *cut, const fit_basis *b, rbf_fit_extent *e);
/* Adds the kept spheres of s to e's wedge maxima (perspective), the combined
 * extent all giving the floor radius of a lone point. */
void fit_wedge(const spheres *s, const rbf_fit_cut *cut, const fit_basis *b,
               const rbf_camera_fit_spec *spec, const rbf_fit_extent *all, rbf_fit_extent *e);
rbf_status fit_finish(const rbf_camera_fit_spec *spec, const fit_basis *b, const rbf_fit_extent *e,
                      rbf_camera *camera, size_t *outliers);

#endif
