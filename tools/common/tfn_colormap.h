/* rbftools: transfer functions from colour maps, by name or from ParaView JSON.
 *
 * A colour-map entry is
 *   - a name: rbfvol_io's built-ins "viridis", "inferno", "heat" (alias "hot"),
 *     "grey" (alias "gray"), "cool", "rainbow" and "diverging" (alias
 *     "coolwarm": blue, grey, red, for signed fields) (rbf_colormap_builtin,
 *     through rbft_tfn_ramp in scenes.h);
 *   - or "PATH.json" / "PATH.json:MAP": the first map (or the one named MAP) of a
 *     ParaView colour-map file, its x range rescaled onto [x0, x1].
 * Colours are linear RGB: every table (built-in, the tools' ramps, JSON) is sRGB
 * and decoded when loaded (docs/conventions.md, "Colour spaces").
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

/* Colour and opacity of the control points pts[0..n) at x: linear between
 * points, the end points' values beyond them. */
void rbft_tfn_eval(const rbf_tfn_point *pts, int n, float x, float rgba[4]);

/* Jmol's CPK colour of an element symbol ("C", "Fe"; deep pink for unknown
 * ones, then returns 0), as linear RGB: Jmol's sRGB table decoded
 * (rbf_srgb_to_linear), ready for the renderer. */
int rbft_element_rgb(const char *symbol, float rgb[3]);

/* Field f's colour of the "category" entry: Tableau 10 for fields 0..9, then
 * golden-angle hues (no two of 64 fields alike); linear RGB (decoded from sRGB). */
void rbft_category_rgb(int field, float rgb[3]);

/* Transfer functions for every field of p from a colour-map list (entries as
 * above, plus "cpk": the solid colour of the field's element, from
 * p->field_names (RBFT_ERR_ARGUMENT for a field that is not an element, such
 * as "all" or "type 2"), and "category": a distinct solid colour per field),
 * over the value range [lo, hi] with peak extinction a_max:
 *   linear (default): as rbft_colormap_list, opacity rising from 0 at lo;
 *   log_scale (lo > 0): 64 points at geometric x, colour and opacity linear in
 *     log(Phi);
 *   signed (lo < 0 < hi, not log): colours over [lo, hi], opacity a_max |x| /
 *     max(|lo|, |hi|), so negative values are as visible as positive ones.
 * The last entry repeats; more entries than fields is RBFT_ERR_ARGUMENT. */
rbft_status rbft_classify(const char *list, const rbft_particles *p, float lo, float hi,
                          float a_max, int log_scale, rbft_tfns *out, rbft_error *err);
/* The same with field f's transfer function over its own range ranges[f]
 * (p->num_fields entries). */
rbft_status rbft_classify_fields(const char *list, const rbft_particles *p,
                                 const float (*ranges)[2], float a_max, int log_scale,
                                 rbft_tfns *out, rbft_error *err);

#ifdef __cplusplus
}
#endif
#endif
