/* The scene file's sections on how a scene looks (scene_file_reader.h):
 * classification (colour maps and ranges), render (the library's parameters,
 * the image mode, the analysis features) and attribute (colour by a column). */
#include "scene_file_reader.h"

#include "attribute_scale.h"
#include "param_options.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* classification: how the transfer functions were made (colour maps by name). */
rbft_status rbft_sf_read_classification(rbft_sf_reader *r, const cJSON *o, rbft_desc *d)
{
    static const char *const keys[] = {"colormap", "range", "field_ranges", "log", "legend",
                                       NULL};
    const char *cm;
    const cJSON *flag, *fr;
    double v[2];
    int present, k;
    rbft_status st;
    if (!cJSON_IsObject(o))
        return rbft_sf_bad_type(r, "", "classification", "an object");
    if ((st = rbft_sf_check_keys(r, o, "classification", keys)) != RBFT_OK ||
        (st = rbft_sf_get_str(r, o, "classification", "colormap", &cm)) != RBFT_OK)
        return st;
    if (cm) {
        if ((st = rbft_sf_take_colormap(r, "classification.colormap", cm, d->colormap,
                                        sizeof d->colormap)))
            return st;
        rbft_set_add(&d->set, RBFT_SET_COLORMAP);
    }
    if ((st = rbft_sf_get_vec(r, o, "classification", "range", 2, v, &present)) != RBFT_OK)
        return st;
    if (present) {
        d->range[0] = (float)v[0];
        d->range[1] = (float)v[1];
        rbft_set_add(&d->set, RBFT_SET_RANGE);
    }
    if ((fr = rbft_sf_member(o, "field_ranges")) != NULL) { /* [[lo, hi], ...], one per field */
        const cJSON *e;
        int n = 0;
        if (!cJSON_IsArray(fr) || cJSON_GetArraySize(fr) > RBFT_MAX_FIELDS)
            return rbft_sf_bad_type(r, "classification", "field_ranges",
                                    "an array of at most 64 [lo, hi] pairs");
        for (e = fr->child; e; e = e->next, ++n) {
            const cJSON *lo = cJSON_IsArray(e) && cJSON_GetArraySize(e) == 2 ? e->child : NULL;
            if (!lo || !cJSON_IsNumber(lo) || !cJSON_IsNumber(lo->next) ||
                !(fabs(lo->valuedouble) <= FLT_MAX) || !(fabs(lo->next->valuedouble) <= FLT_MAX))
                return rbft_sf_bad_type(r, "classification", "field_ranges",
                                        "an array of at most 64 [lo, hi] pairs");
            d->field_ranges[n][0] = (float)lo->valuedouble;
            d->field_ranges[n][1] = (float)lo->next->valuedouble;
        }
        d->num_field_ranges = n;
        rbft_set_add(&d->set, RBFT_SET_FIELD_RANGES);
    }
    for (k = 0; k < 2; ++k) {
        const char *key = k ? "legend" : "log";
        flag = rbft_sf_member(o, key);
        if (!flag)
            continue;
        if (!cJSON_IsBool(flag))
            return rbft_sf_bad_type(r, "classification", key, "true or false");
        if (k) {
            d->legend = cJSON_IsTrue(flag) ? 1 : 0;
            rbft_set_add(&d->set, RBFT_SET_LEGEND);
        } else {
            d->log_scale = cJSON_IsTrue(flag) ? 1 : 0;
            rbft_set_add(&d->set, RBFT_SET_LOG);
        }
    }
    return RBFT_OK;
}

/* render.KEY for every numeric parameter of the library's table
 * (tools/common/param_options.c): the number, checked against the library's row. */
static rbft_status get_params(rbft_sf_reader *r, const cJSON *o, rbft_desc *d)
{
    int n = 0;
    const rbft_param_option *opts = rbft_param_options(&n);
    for (int i = 0; i < n; ++i) {
        const cJSON *it = rbft_sf_member(o, opts[i].key);
        const rbf_param_info *info = rbf_param_find(opts[i].key);
        char range[160];
        if (!it)
            continue;
        rbf_param_range_text(info, range, sizeof range);
        if (!cJSON_IsNumber(it)) {
            char what[192];
            snprintf(what, sizeof what, "a number, %s", range);
            return rbft_sf_bad_type(r, "render", opts[i].key, what);
        }
        if (rbf_param_check_value(info, it->valuedouble, NULL) != RBF_OK)
            return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: 'render.%s' must be %s (got %g)",
                             opts[i].key, range, it->valuedouble);
        rbf_params_set_number(&d->params, opts[i].key, it->valuedouble);
        rbft_set_add(&d->set, opts[i].bit);
    }
    return RBFT_OK;
}

/* render: the image mode and the analysis features (docs/analysis.md). */
static rbft_status read_render_features(rbft_sf_reader *r, const cJSON *o, rbft_desc *d)
{
    rbf_render_params *p = &d->params;
    const char *mode, *scale;
    const cJSON *cols;
    double v[3];
    int present, k;
    rbft_status st;
    if ((st = rbft_sf_get_str(r, o, "render", "mode", &mode)) ||
        (st = rbft_sf_get_str(r, o, "render", "projection_scale", &scale)) ||
        (st = rbft_sf_get_bool(r, o, "render", "lighting", &p->lighting, RBFT_SET_LIGHTING,
                               &d->set)) ||
        (st = rbft_sf_get_fields(r, o, "render", "visible_fields", &p->visible_fields,
                                 RBFT_SET_VISIBLE_FIELDS, &d->set)) ||
        (st = rbft_sf_get_fields(r, o, "render", "sphere_fields", &p->sphere_fields,
                                 RBFT_SET_SPHERE_FIELDS, &d->set)) ||
        (st = rbft_sf_get_vec(r, o, "render", "light_dir", 3, v, &present)))
        return st;
    if (mode) {
        if (strcmp(mode, "volume") != 0 && strcmp(mode, "projection") != 0)
            return rbft_sf_bad_type(r, "render", "mode", "\"volume\" or \"projection\"");
        d->projection_mode = mode[0] == 'p';
        rbft_set_add(&d->set, RBFT_SET_MODE);
    }
    if (scale) {
        if (strcmp(scale, "log") != 0 && strcmp(scale, "linear") != 0)
            return rbft_sf_bad_type(r, "render", "projection_scale", "\"log\" or \"linear\"");
        d->projection_linear = scale[1] == 'i';
        rbft_set_add(&d->set, RBFT_SET_PROJECTION_SCALE);
    }
    if (present) {
        for (k = 0; k < 3; ++k)
            p->light_dir[k] = (float)v[k];
        rbft_set_add(&d->set, RBFT_SET_LIGHT_DIR);
    }
    /* null (each field's transfer-function colour) or one [r, g, b] per field */
    cols = rbft_sf_member(o, "sphere_colors");
    if (cols) {
        static const char what[] = "null or an array of 1 to 16 [r, g, b] (each >= 0), one per "
                                   "field";
        const cJSON *c;
        int n = 0;
        if (cJSON_IsNull(cols)) {
            d->num_sphere_colors = 0;
        } else {
            if (!cJSON_IsArray(cols) || cJSON_GetArraySize(cols) < 1 ||
                cJSON_GetArraySize(cols) > RBFT_MAX_FIELDS)
                return rbft_sf_bad_type(r, "render", "sphere_colors", what);
            for (c = cols->child; c; c = c->next, ++n) {
                const cJSON *x;
                if (!cJSON_IsArray(c) || cJSON_GetArraySize(c) != 3)
                    return rbft_sf_bad_type(r, "render", "sphere_colors", what);
                for (x = c->child, k = 0; x; x = x->next, ++k) {
                    if (!cJSON_IsNumber(x) || !(x->valuedouble >= 0.0) ||
                        !(x->valuedouble <= FLT_MAX))
                        return rbft_sf_bad_type(r, "render", "sphere_colors", what);
                    d->sphere_colors[n][k] = (float)x->valuedouble;
                }
            }
            d->num_sphere_colors = n;
        }
        rbft_set_add(&d->set, RBFT_SET_SPHERE_COLORS);
    }
    return RBFT_OK;
}

/* attribute: colour by a per-particle quantity (docs/analysis.md). */
rbft_status rbft_sf_read_attribute(rbft_sf_reader *r, const cJSON *o, rbft_desc *d)
{
    static const char *const keys[] = {"source", "colormap", "range", "scale", "linthresh",
                                       NULL};
    const char *src, *cm, *scale;
    double lt;
    int lt_present;
    double v[2];
    int present;
    rbft_status st;
    if (!cJSON_IsObject(o))
        return rbft_sf_bad_type(r, "", "attribute", "an object");
    if ((st = rbft_sf_check_keys(r, o, "attribute", keys)) ||
        (st = rbft_sf_get_str(r, o, "attribute", "source", &src)) ||
        (st = rbft_sf_get_str(r, o, "attribute", "colormap", &cm)) ||
        (st = rbft_sf_get_vec(r, o, "attribute", "range", 2, v, &present)) ||
        (st = rbft_sf_get_str(r, o, "attribute", "scale", &scale)) ||
        (st = rbft_sf_get_num(r, o, "attribute", "linthresh", &lt, &lt_present)))
        return st;
    if (scale) {
        if (rbft_scale_from_name(scale) < 0)
            return rbft_sf_bad_type(r, "attribute", "scale", "linear, log or symlog");
        d->color_scale = rbft_scale_from_name(scale);
        rbft_set_add(&d->set, RBFT_SET_COLOR_SCALE);
    }
    if (lt_present) {
        if (!((float)lt > 0.0f) || !isfinite((float)lt))
            return rbft_sf_bad_type(r, "attribute", "linthresh", "a finite number > 0");
        d->color_linthresh = (float)lt;
        rbft_set_add(&d->set, RBFT_SET_COLOR_LINTHRESH);
    }
    if (src) {
        if ((st = rbft_sf_copy_str(r, "attribute", "source", src, d->color_by, sizeof d->color_by)))
            return st;
        rbft_set_add(&d->set, RBFT_SET_COLOR_BY);
    }
    if (cm) {
        if ((st = rbft_sf_take_colormap(r, "attribute.colormap", cm, d->color_map,
                                        sizeof d->color_map)))
            return st;
        rbft_set_add(&d->set, RBFT_SET_COLOR_MAP);
    }
    if (present) {
        if (!((float)v[0] < (float)v[1]))
            return rbft_sf_bad_type(r, "attribute", "range", "[lo, hi] with lo < hi");
        d->color_range[0] = (float)v[0];
        d->color_range[1] = (float)v[1];
        rbft_set_add(&d->set, RBFT_SET_COLOR_RANGE);
    }
    return RBFT_OK;
}

rbft_status rbft_sf_read_render(rbft_sf_reader *r, const cJSON *o, rbft_desc *d)
{
    static const char *const keys[] = {"width",     "height",   "dt",         "sigma",
                                       "kappa",     "opacity_scale", "alpha_ext", "buffer_len",
                                       "tile_size", "threads",  "isa",        "exp",
                                       "background", "reference", "kernel", "target_error",
                                       "mode", "projection_scale", "lighting", "light_dir",
                                       "ambient", "diffuse", "specular", "shininess",
                                       "visible_fields", "sphere_scale", "sphere_fields",
                                       "sphere_colors", "adaptive_steps", "amplitude_tolerance",
                                       NULL};
    rbf_render_params *p = &d->params;
    const char *isa, *ex, *kn;
    const cJSON *ref;
    double bg[4];
    int present, c;
    rbft_status st;
    if (!cJSON_IsObject(o))
        return rbft_sf_bad_type(r, "", "render", "an object");
    if ((st = rbft_sf_check_keys(r, o, "render", keys)) != RBFT_OK ||
        (st = get_params(r, o, d)) ||
        (st = rbft_sf_get_str(r, o, "render", "isa", &isa)) ||
        (st = rbft_sf_get_str(r, o, "render", "exp", &ex)) ||
        (st = rbft_sf_get_str(r, o, "render", "kernel", &kn)))
        return st;
    if (kn) {
        if (rbf_kernel_from_name(kn, &p->kernel) != RBF_OK)
            return rbft_fail(r->err, RBFT_ERR_FORMAT,
                             "scene file: 'render.kernel': unknown kernel '%s' (expected gaussian "
                             "or smooth)", kn);
        rbft_set_add(&d->set, RBFT_SET_KERNEL);
    }
    if (isa) {
        if (rbf_isa_from_name(isa, &p->isa) != RBF_OK)
            return rbft_fail(r->err, RBFT_ERR_FORMAT,
                             "scene file: 'render.isa': unknown backend '%s' (expected scalar, "
                             "sse, avx2, avx512 or auto)",
                             isa);
        rbft_set_add(&d->set, RBFT_SET_ISA);
    }
    if (ex) {
        rbft_error e;
        if (rbft_exp_mode_from_name(ex, &p->exp_mode, &e) != RBFT_OK)
            return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: 'render.exp': %s", e.message);
        rbft_set_add(&d->set, RBFT_SET_EXP);
    }
    if ((st = rbft_sf_get_vec(r, o, "render", "background", 4, bg, &present)) != RBFT_OK)
        return st;
    if (present) {
        for (c = 0; c < 4; ++c)
            p->background[c] = (float)bg[c];
        rbft_set_add(&d->set, RBFT_SET_BACKGROUND);
    }
    ref = rbft_sf_member(o, "reference");
    if (ref) {
        if (!cJSON_IsBool(ref))
            return rbft_sf_bad_type(r, "render", "reference", "true or false");
        d->reference = cJSON_IsTrue(ref) ? 1 : 0;
        rbft_set_add(&d->set, RBFT_SET_REFERENCE);
    }
    if ((st = read_render_features(r, o, d)) != RBFT_OK)
        return st;
    return rbft_check_param_items(d, 1, r->err); /* the library's ranges (lib/params/params.c) */
}
