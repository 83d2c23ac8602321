/* rbftools: a quick low-resolution look at the field Phi as the renderer will
 * see it, to choose transfer functions from the data.
 *
 * Rays of a res x res grid through the camera are marched across the box of
 * the supports; at each step every field's Phi_m (docs/tools.md: kappa times
 * the sum of k exp(-d^2 / 2 r^2) over the particles of field m within sigma r)
 * is evaluated exactly, with a uniform grid to find the particles. The nonzero
 * values are kept with the ray they came from: their percentiles give a value
 * range, and the sums along rays an opacity that leaves the image readable. */
#ifndef RBFT_FIELD_SAMPLE_H
#define RBFT_FIELD_SAMPLE_H

#include <stddef.h>
#include <stdint.h>

#include "rbfvol.h"
#include "scenes.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The look the tools take to choose transfer functions (tfn_from_data.h, and
 * the Python package's Scene.auto_range). */
#define RBFT_CLASSIFY_RAYS 64   /* rays per side */
#define RBFT_CLASSIFY_STEPS 192 /* samples per ray across the supports */

typedef struct rbft_phi_samples {
    size_t count;    /* nonzero (sample, field) values */
    float *phi;      /* count values of Phi_m */
    uint32_t *ray;   /* count ray indices, in [0, num_rays) */
    uint8_t *field;  /* count field ids (< RBFT_MAX_FIELDS), or NULL: all field 0 */
    int num_rays;
    float step;      /* spacing of the samples along a ray (world units) */
} rbft_phi_samples;

/* Samples Phi on res x res rays of cam (aspect width : height), at most
 * max_steps steps per ray across the support box. res in [1, 1024]. */
rbft_status rbft_phi_sample(const rbft_particles *p, const rbf_camera *cam, int width,
                            int height, float sigma, float kappa, int res, int max_steps,
                            rbft_phi_samples *out, rbft_error *err);
void rbft_phi_samples_free(rbft_phi_samples *s); /* NULL ok */

/* The value at fraction q in [0, 1] of the sorted values v[0..n) (n >= 1);
 * v is reordered. */
float rbft_quantile(float *v, size_t n, double q);

#ifdef __cplusplus
}
#endif
#endif
