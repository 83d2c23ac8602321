/* rbftools: a render description's transfer functions chosen from the data
 * where nothing else chose them, shared by rbfrender and rbfview (so a file's
 * first image is the same in both). The rules (docs/tools.md, "Defaults for
 * particle files"):
 *   - a file whose scene file gives no transfer functions, or any render given
 *     --colormap / --range / --log / --range auto, is classified here;
 *   - the value range is found from the data (rbfvol_io.h: rbf_auto_ranges) unless a range is
 *     given; with several fields each field gets its own range over its own
 *     samples (a field the camera does not see keeps the range of all);
 *   - the colour maps: the given list, else diverging for a signed field,
 *     cpk for element fields, category for type fields, viridis otherwise;
 *   - the peak extinction: the median ray that meets a support reaches
 *     opacity 1 - exp(-RBF_AUTO_TAU) (rbf_auto_peak).
 * Otherwise the preset's (or the scene file's) transfer functions stay. */
#ifndef RBFT_TFN_FROM_DATA_H
#define RBFT_TFN_FROM_DATA_H

#include <stddef.h>

#include "scene_file.h"
#include "scenes.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What the caller's own layer (the command line) asked for. */
typedef struct rbft_classify_request {
    rbft_set given;  /* the items the command line gave (colormap, range, log, tfns) */
    int range_auto;  /* --range auto: a range from the data even for a generated scene */
} rbft_classify_request;

/* What was done, for the tool's log. */
typedef struct rbft_classify_report {
    int classified;  /* 0: the preset's or scene file's transfer functions stayed */
    int sampled;     /* 1: Phi was sampled; the figures below are filled */
    float range[2];  /* the range of all fields */
    int is_signed;
    float a_max;     /* peak extinction */
    size_t samples;  /* nonzero samples of Phi */
    int per_field;   /* 1: field f spans field_ranges[f] (d->field_ranges) */
} rbft_classify_report;

/* Classifies d (the layered description: preset < scene file < command line)
 * for particles p: sets d->tfns and records the colour-map list, range, field
 * ranges and their set items, or leaves them when nothing asks for it.
 * scene_file_set: the items the scene file gave. RBFT_ERR_ARGUMENT for a bad
 * range or colour-map list (the message names it), others for I/O or memory. */
rbft_status rbft_classify_from_data(const rbft_classify_request *req, rbft_set scene_file_set,
                                    const rbft_preset *preset, const rbft_particles *p,
                                    rbft_desc *d, rbft_classify_report *report, rbft_error *err);

/* rbft_classify_from_data with Phi already sampled from all particles
 * (samples: rbf_phi_sample's through d's camera, e.g. summed over the ranks of
 * an MPI job; values_signed: rbf_particle_values_signed of all particles); p
 * gives only the number of fields and their names (any rows of the file). */
rbft_status rbft_classify_from_samples(const rbft_classify_request *req,
                                       rbft_set scene_file_set, const rbft_preset *preset,
                                       const rbft_particles *p, const rbf_phi_samples *samples,
                                       int values_signed, rbft_desc *d,
                                       rbft_classify_report *rep, rbft_error *err);

#ifdef __cplusplus
}
#endif
#endif
