/* rbftools: transfer functions from colour maps, by name or from ParaView JSON.
 *
 * A colour-map entry is
 *   - a name: rbfvol_io's built-ins "viridis", "inferno", "heat" (alias "hot"),
 *     "grey" (alias "gray"), or the tools' own "cool" and "rainbow"
 *     (rbft_tfn_ramp in scenes.h);
 *   - or "PATH.json" / "PATH.json:MAP": the first map (or the one named MAP) of a
 *     ParaView colour-map file, its x range rescaled onto [x0, x1].
 * Opacity rises linearly from 0 at x0 to a_max at x1, unless the JSON map has
 * "Points": then its opacities (ParaView's 0..1) are multiplied by a_max.
 * Maps with more than RBFT_MAX_TFN_POINTS points are resampled evenly. */
#ifndef RBFT_TFN_COLORMAP_H
#define RBFT_TFN_COLORMAP_H

#include "scenes.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One entry into pts[0..*num_points). Errors: RBFT_ERR_ARGUMENT (unknown name, no
 * such map in the file, bad range), RBFT_ERR_IO (cannot open the file),
 * RBFT_ERR_FORMAT (bad JSON), RBFT_ERR_MEMORY; the message names the entry. */
rbft_status rbft_colormap_entry(const char *spec, float x0, float x1, float a_max,
                                rbf_tfn_point pts[RBFT_MAX_TFN_POINTS], int *num_points,
                                rbft_error *err);

/* A comma-separated list, one entry per field; the last entry repeats for the
 * remaining fields. Fills out->count = num_fields (1..RBFT_MAX_FIELDS) transfer
 * functions. More entries than fields is RBFT_ERR_ARGUMENT. */
rbft_status rbft_colormap_list(const char *list, int num_fields, float x0, float x1,
                               float a_max, rbft_tfns *out, rbft_error *err);

#ifdef __cplusplus
}
#endif
#endif
