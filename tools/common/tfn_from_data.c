/* rbftools: transfer functions from the data (tfn_from_data.h). */
#include "tfn_from_data.h"

#include <stdio.h>
#include <string.h>

#include "particle_file.h"
#include "tfn_colormap.h"

/* The default colour-map list for d's fields (tfn_from_data.h). */
static const char *default_colormap(const rbft_desc *d, int any_signed)
{
    if (any_signed && !d->log_scale)
        return "diverging";
    if (d->source == RBFT_SOURCE_FILE && d->read.field_mode == RBF_FIELD_ELEMENT)
        return "cpk";
    if (d->source == RBFT_SOURCE_FILE && d->read.field_mode == RBF_FIELD_TYPE)
        return "category"; /* a distinct colour per type */
    return "viridis";
}

/* A library failure of the look at Phi as the tools' error; nothing to measure
 * (RBF_ERR_BAD_PARAMETER) says which option helps. */
static rbft_status from_io(rbf_status st, const rbf_io_error *ioe, rbft_error *err)
{
    if (st == RBF_ERR_OUT_OF_MEMORY)
        return rbft_fail(err, RBFT_ERR_MEMORY, "%s", ioe->message);
    return rbft_fail(err, RBFT_ERR_ARGUMENT, "%s%s", ioe->message,
                     st == RBF_ERR_BAD_PARAMETER && strstr(ioe->message, "auto range")
                         ? " (give --range LO:HI, or check the camera)" : "");
}

/* Samples Phi through d's camera (or takes the caller's samples `given` of all
 * particles, whose values have both signs when given_signed) and finds the
 * range (want_auto) and the peak. */
static rbft_status from_samples(const rbft_particles *p, const rbf_phi_samples *given,
                                int given_signed, rbft_desc *d, int want_auto, float range[2],
                                float (*ranges)[2], float *a_max, rbft_classify_report *rep,
                                rbft_error *err)
{
    const rbf_particle_data view = rbft_particles_view(p);
    const int nf = (int)p->num_fields;
    const int values_signed = given ? given_signed : rbf_particle_values_signed(&view);
    rbf_phi_samples own;
    const rbf_phi_samples *smp = given ? given : &own;
    rbf_io_error ioe;
    rbf_status st = RBF_OK;
    memset(&own, 0, sizeof own);
    if (!given)
        st = rbf_phi_sample(&view, &d->camera, d->params.width, d->params.height,
                            d->params.sigma, d->params.kappa, RBF_PHI_RAYS, RBF_PHI_STEPS, &own,
                            &ioe);
    if (st != RBF_OK)
        return from_io(st, &ioe, err);
    if (want_auto) {
        st = rbf_auto_ranges(smp, nf, values_signed, d->log_scale, range, ranges,
                             &rep->is_signed, &ioe);
        if (st != RBF_OK) { /* nothing to measure: RBFT_ERR_ARGUMENT */
            rbf_phi_samples_free(&own);
            return from_io(st, &ioe, err);
        }
        rep->per_field = nf > 1;
    }
    if (!(range[1] > range[0]) || (d->log_scale && !(range[0] > 0.0f))) {
        rbf_phi_samples_free(&own);
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "--range %g:%g%s", (double)range[0],
                         (double)range[1],
                         d->log_scale ? ": --log needs 0 < LO < HI" : ": need LO < HI");
    }
    *a_max = rbf_auto_peak(smp, (const float (*)[2])ranges, nf, d->log_scale);
    rep->sampled = 1;
    rep->samples = smp->count;
    rbf_phi_samples_free(&own);
    return RBFT_OK;
}

static rbft_status classify_with(const rbft_classify_request *req, rbft_set scene_file_set,
                            const rbft_preset *preset, const rbft_particles *p,
                            const rbf_phi_samples *given, int given_signed, rbft_desc *d,
                            rbft_classify_report *rep, rbft_error *err)
{
    const int from_request =
        rbft_set_any(req->given, RBFT_SET_OF(RBFT_SET_COLORMAP, RBFT_SET_RANGE, RBFT_SET_LOG)) ||
        req->range_auto;
    const int from_data =
        d->source == RBFT_SOURCE_FILE &&
        !rbft_set_has(rbft_set_union(scene_file_set, req->given), RBFT_SET_TFNS);
    const int nf = (int)p->num_fields;
    float range[2], ranges[RBFT_MAX_FIELDS][2], a_max = preset->tf_amax;
    int f, want_auto, any_signed = 0;
    char list[RBFT_PATH_LEN];
    rbft_status st;
    memset(rep, 0, sizeof *rep);
    if (!from_request && !from_data) {
        if (!rbft_set_has(d->set, RBFT_SET_RANGE)) { /* record the range the colour maps span */
            d->range[0] = preset->tf_x0;
            d->range[1] = preset->tf_x1;
        }
        return RBFT_OK;
    }
    rep->classified = 1;
    range[0] = preset->tf_x0;
    range[1] = preset->tf_x1;
    if (rbft_set_has(d->set, RBFT_SET_RANGE))
        memcpy(range, d->range, sizeof range);
    want_auto = req->range_auto ||
                (d->source == RBFT_SOURCE_FILE && !rbft_set_has(d->set, RBFT_SET_RANGE));
    for (f = 0; f < RBFT_MAX_FIELDS; ++f)
        memcpy(ranges[f], range, sizeof range);
    /* a scene file's own per-field ranges, unless the command line gives a range */
    if (!want_auto && !rbft_set_has(req->given, RBFT_SET_RANGE) &&
        rbft_set_has(d->set, RBFT_SET_FIELD_RANGES) && d->num_field_ranges == nf) {
        memcpy(ranges, d->field_ranges, sizeof ranges);
        rep->per_field = 1;
    }
    if (want_auto || d->source == RBFT_SOURCE_FILE) {
        st = from_samples(p, given, given_signed, d, want_auto, range, ranges, &a_max, rep, err);
        if (st != RBFT_OK)
            return st;
        memcpy(rep->range, range, sizeof range);
        rep->a_max = a_max;
    }
    for (f = 0; f < nf; ++f)
        any_signed |= ranges[f][0] < 0.0f && ranges[f][1] > 0.0f;
    snprintf(list, sizeof list, "%s", d->colormap[0] ? d->colormap : default_colormap(d, any_signed));
    st = rbft_classify_fields(list, p, (const float (*)[2])ranges, a_max, d->log_scale, &d->tfns,
                              err);
    if (st != RBFT_OK)
        return st;
    snprintf(d->colormap, sizeof d->colormap, "%s", list);
    memcpy(d->range, range, sizeof range);
    d->num_field_ranges = rep->per_field ? nf : 0;
    memcpy(d->field_ranges, ranges, sizeof d->field_ranges);
    d->set = rbft_set_union(d->set, RBFT_SET_OF(RBFT_SET_TFNS, RBFT_SET_COLORMAP, RBFT_SET_RANGE,
                                                RBFT_SET_FIELD_RANGES));
    return RBFT_OK;
}

rbft_status rbft_classify_from_data(const rbft_classify_request *req, rbft_set scene_file_set,
                                    const rbft_preset *preset, const rbft_particles *p,
                                    rbft_desc *d, rbft_classify_report *rep, rbft_error *err)
{
    return classify_with(req, scene_file_set, preset, p, NULL, 0, d, rep, err);
}

rbft_status rbft_classify_from_samples(const rbft_classify_request *req,
                                       rbft_set scene_file_set, const rbft_preset *preset,
                                       const rbft_particles *p, const rbf_phi_samples *samples,
                                       int values_signed, rbft_desc *d,
                                       rbft_classify_report *rep, rbft_error *err)
{
    if (!samples)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "classification: NULL samples");
    return classify_with(req, scene_file_set, preset, p, samples, values_signed, d, rep, err);
}
