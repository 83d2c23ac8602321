/* rbftools: transfer-function ranges and opacity chosen from the data (a quick
 * low-resolution look at Phi, field_sample.h), so that the first image of a
 * real file is readable: neither empty nor a saturated block.
 *
 *   range    linear: [0, the 99.5th percentile of the nonzero Phi];
 *            log: [the 2nd percentile of the positive Phi, the 99.5th];
 *            signed fields (particle values of both signs, or at least 2% of
 *            the Phi values negative reaching 1% of the positive extent):
 *            symmetric [-m, m], m the larger 99.5th percentile of Phi > 0 and
 *            of -Phi > 0 (tfn_colormap.h then uses a V-shaped opacity, 0 at 0).
 *   opacity  the peak extinction for which the median ray that meets a
 *            support reaches opacity 1 - exp(-RBFT_AUTO_TAU). */
#ifndef RBFT_TFN_AUTO_H
#define RBFT_TFN_AUTO_H

#include "field_sample.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RBFT_AUTO_TAU 1.5f /* median ray opacity 0.78 */

/* 1 if p has per-particle values of both signs (a signed quantity such as a charge). */
int rbft_values_signed(const rbft_particles *p);

/* Range from the samples; *is_signed set for signed fields (values_signed: the
 * particle values take both signs). RBFT_ERR_ARGUMENT if there is nothing to
 * measure (no nonzero Phi, or no positive Phi for log). */
rbft_status rbft_auto_range(const rbft_phi_samples *s, int values_signed, int log_scale,
                            float range[2], int *is_signed, rbft_error *err);

/* The same over the samples of one field (field >= 0), or of all (-1): each
 * field's transfer function over its own range, the default for files. */
rbft_status rbft_auto_range_field(const rbft_phi_samples *s, int field, int values_signed,
                                  int log_scale, float range[2], int *is_signed,
                                  rbft_error *err);

/* The range of all fields (rbft_auto_range) and each field's own over its own
 * samples, into ranges[0 .. num_fields) (num_fields <= RBFT_MAX_FIELDS; a
 * field the camera does not see keeps the range of all; with one field
 * ranges[0] is the range of all). RBFT_ERR_ARGUMENT if nothing to measure. */
rbft_status rbft_auto_ranges(const rbft_phi_samples *s, int num_fields, int values_signed,
                             int log_scale, float range[2], float (*ranges)[2], int *is_signed,
                             rbft_error *err);

/* The opacity ramp's shape over [lo, hi] at peak 1, at value v: linear
 * (v - lo) / (hi - lo), log in log(v / lo) / log(hi / lo), or |v| / max(|lo|, |hi|)
 * when lo < 0 < hi; clamped to [0, 1]. */
float rbft_opacity_shape(float v, float lo, float hi, int log_scale);

/* Peak extinction a_max such that the median ray with any opacity reaches
 * optical depth RBFT_AUTO_TAU. 1 / step if no ray has any. */
float rbft_auto_peak(const rbft_phi_samples *s, float lo, float hi, int log_scale);
/* The same with each sample's opacity over its own field's range ranges[field]
 * (num_ranges entries; samples of other fields use the last). */
float rbft_auto_peak_fields(const rbft_phi_samples *s, const float (*ranges)[2], int num_ranges,
                            int log_scale);

#ifdef __cplusplus
}
#endif
#endif
