/* The layering shared by rbfrender and rbfview (scene_layers.h). */
#include "scene_layers.h"

#include <stdio.h>
#include <string.h>

#include "attribute_scale.h"
#include "particle_file.h"
#include "tfn_colormap.h"

rbft_status rbft_desc_read_option(rbft_desc *d, const char *name, const char *arg,
                                  rbft_error *err)
{
    static const struct {
        const char *name;
        int items[3]; /* ending in RBFT_SET_END */
    } bits[] = {
        {"radius-mode", {RBFT_SET_RADIUS_MODE, RBFT_SET_END}},
        {"radius", {RBFT_SET_RADIUS, RBFT_SET_END}},
        {"radius-scale", {RBFT_SET_RADIUS_SCALE, RBFT_SET_END}},
        {"radius-column", {RBFT_SET_RADIUS_COLUMN, RBFT_SET_RADIUS_MODE, RBFT_SET_END}},
        {"value-mode", {RBFT_SET_VALUE_MODE, RBFT_SET_END}},
        {"value-column", {RBFT_SET_VALUE_COLUMN, RBFT_SET_VALUE_MODE, RBFT_SET_END}},
        {"field-mode", {RBFT_SET_FIELD_MODE, RBFT_SET_END}},
        {"frame", {RBFT_SET_FRAME, RBFT_SET_END}},
        {"part-type", {RBFT_SET_PART_TYPE, RBFT_SET_END}},
        {"unknown-element-ok", {RBFT_SET_UNKNOWN_OK, RBFT_SET_END}},
        {"npy-values", {RBFT_SET_NPY, RBFT_SET_VALUE_MODE, RBFT_SET_END}},
        {"npy-radii", {RBFT_SET_NPY, RBFT_SET_RADIUS_MODE, RBFT_SET_END}},
        {"npy-fields", {RBFT_SET_NPY, RBFT_SET_FIELD_MODE, RBFT_SET_END}},
        {"select", {RBFT_SET_SELECT, RBFT_SET_END}},
        {"keep-virtual-sites", {RBFT_SET_KEEP_VIRTUAL, RBFT_SET_END}},
        {"topology", {RBFT_SET_TOPOLOGY, RBFT_SET_END}},
        {"wrap", {RBFT_SET_WRAP, RBFT_SET_END}},
        {"replicate", {RBFT_SET_REPLICATE, RBFT_SET_END}},
    };
    size_t k;
    rbft_status st = rbft_read_option_apply(&d->read, name, arg, err);
    if (st != RBFT_OK)
        return st;
    for (k = 0; k < sizeof bits / sizeof bits[0]; ++k)
        if (strcmp(bits[k].name, name) == 0)
            d->set = rbft_set_union(d->set, rbft_set_of_list(bits[k].items));
    /* the option points at arg: keep a copy in d (rbft_desc_read_options points back) */
    if (d->read.radius_column) {
        if (strlen(d->read.radius_column) >= sizeof d->radius_column)
            return rbft_fail(err, RBFT_ERR_ARGUMENT, "--radius-column '%s' is too long",
                             d->read.radius_column);
        strcpy(d->radius_column, d->read.radius_column);
        d->read.radius_column = NULL;
    }
    if (d->read.value_column) {
        if (strlen(d->read.value_column) >= sizeof d->value_column)
            return rbft_fail(err, RBFT_ERR_ARGUMENT, "--value-column '%s' is too long",
                             d->read.value_column);
        strcpy(d->value_column, d->read.value_column);
        d->read.value_column = NULL;
    }
    if (d->read.select) { /* the selection likewise */
        if (strlen(d->read.select) >= sizeof d->select)
            return rbft_fail(err, RBFT_ERR_ARGUMENT, "--select '%.60s...' is too long (%zu "
                             "characters at most)", d->read.select, sizeof d->select - 1);
        strcpy(d->select, d->read.select);
        d->read.select = NULL;
    }
    if (d->read.topology) { /* the topology's path likewise */
        if (strlen(d->read.topology) >= sizeof d->topology)
            return rbft_fail(err, RBFT_ERR_ARGUMENT, "--topology '%.60s...' is too long",
                             d->read.topology);
        strcpy(d->topology, d->read.topology);
        d->read.topology = NULL;
    }
    { /* the .npy side files likewise */
        const char **src[3] = {&d->read.npy_values, &d->read.npy_radii, &d->read.npy_fields};
        char *const dst[3] = {d->npy_values, d->npy_radii, d->npy_fields};
        int k;
        for (k = 0; k < 3; ++k) {
            if (!*src[k])
                continue;
            if (strlen(*src[k]) >= RBFT_PATH_LEN)
                return rbft_fail(err, RBFT_ERR_ARGUMENT, "--%s '%s' is too long", name, *src[k]);
            strcpy(dst[k], *src[k]);
            *src[k] = NULL;
        }
    }
    return RBFT_OK;
}

void rbft_desc_stack(rbft_desc *d, const rbft_desc *const *layers, int n)
{
    int i;
    rbft_desc_init(d);
    for (i = 0; i < n; ++i)
        if (layers[i])
            rbft_desc_merge(d, layers[i]);
}

rbft_status rbft_desc_fit_spec(const rbft_desc *d, const char *view, double aspect,
                               rbf_camera_fit_spec *spec, rbft_error *err)
{
    /* an up given with both eye and look-at is theirs, not the fit's */
    int own_up = rbft_set_has(d->set, RBFT_SET_UP) &&
                 !(rbft_set_has(d->set, RBFT_SET_EYE) && rbft_set_has(d->set, RBFT_SET_LOOK_AT));
    *spec = rbf_camera_fit_spec_default();
    if (rbf_camera_fit_view(view ? view : "iso", own_up ? d->camera.up : NULL, spec) != RBF_OK)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "%s", rbf_last_error());
    if (rbft_set_has(d->set, RBFT_SET_PROJECTION))
        spec->projection = d->camera.projection;
    if (rbft_set_has(d->set, RBFT_SET_FOVY))
        spec->fovy_degrees = d->camera.fovy_degrees;
    spec->aspect = aspect;
    return RBFT_OK;
}

rbft_status rbft_desc_preset(const rbft_desc *d, const rbft_particles *p, const char *view,
                             double aspect, rbft_preset *out, size_t *outliers, rbft_error *err)
{
    size_t far = 0;
    rbft_status st = d->source == RBFT_SOURCE_GENERATOR
                         ? rbft_scene_preset(d->generator, p, out, err)
                         : rbft_particles_preset(p, out, err);
    /* a file's view is fitted to its supports (not just the centres); a
     * generator's preset is kept unless a view or an up is asked for */
    int own_up = rbft_set_has(d->set, RBFT_SET_UP) &&
                 !(rbft_set_has(d->set, RBFT_SET_EYE) && rbft_set_has(d->set, RBFT_SET_LOOK_AT));
    if (st == RBFT_OK && (d->source == RBFT_SOURCE_FILE || view || own_up)) {
        rbf_camera_fit_spec spec;
        if ((st = rbft_desc_fit_spec(d, view, aspect, &spec, err)) != RBFT_OK)
            return st;
        if (rbf_camera_fit(p->n, p->xyz, p->radii, p->radius, d->params.sigma, &spec,
                           &out->camera, &far) != RBF_OK)
            st = rbft_fail(err, RBFT_ERR_ARGUMENT, "%s", rbf_last_error());
    }
    if (outliers)
        *outliers = far;
    return st;
}

int rbft_desc_molecular(const rbft_desc *d)
{
    static const char *const molecular[] = {"xyz",    "pdb",         "mmcif",  "gro",
                                            "lammps", "lammps-data", "poscar", "xdatcar"};
    const char *fmt = strcmp(d->format, "auto") == 0 ? rbf_format_name(rbf_format_from_path(d->file))
                                                     : d->format;
    size_t k;
    if (d->source != RBFT_SOURCE_FILE || d->projection_mode || !fmt)
        return 0;
    for (k = 0; k < sizeof molecular / sizeof molecular[0]; ++k)
        if (strcmp(fmt, molecular[k]) == 0)
            return 1;
    return 0;
}

int rbft_desc_wants_elements(const rbft_desc *d)
{
    return rbft_desc_molecular(d) &&
           !rbft_set_any(d->set, RBFT_SET_OF(RBFT_SET_FIELD_MODE, RBFT_SET_COLORMAP,
                                             RBFT_SET_VALUE_COLUMN, RBFT_SET_SPHERE_COLORS));
}

double rbft_desc_aspect(const rbft_desc *d, int default_size)
{
    int w = rbft_set_has(d->set, RBFT_SET_WIDTH) ? d->params.width : default_size;
    int h = rbft_set_has(d->set, RBFT_SET_HEIGHT) ? d->params.height : default_size;
    return w > 0 && h > 0 ? (double)w / (double)h : 1.0;
}

void rbft_desc_on_preset(const rbft_desc *d, const rbft_preset *preset, int width, int height,
                         const rbft_desc *const *layers, int n, rbft_desc *out)
{
    rbft_desc base = *d;
    int i;
    base.camera = preset->camera;
    base.tfns = preset->tfns;
    base.params.dt = preset->dt;
    memcpy(base.params.background, preset->background, sizeof preset->background);
    base.params.width = width;
    base.params.height = height;
    base.set = rbft_set_intersect(
        d->set, rbft_set_union(RBFT_SET_OF(RBFT_SET_SOURCE, RBFT_SET_N, RBFT_SET_SEED,
                                           RBFT_SET_FORMAT),
                               RBFT_SET_READ_ALL));
    for (i = 0; i < n; ++i)
        if (layers[i])
            rbft_desc_merge(&base, layers[i]);
    *out = base;
}

/* One analysis option from a scene-file key; its message names the key. */
static rbft_status key_option(rbft_analysis *a, rbf_render_params *params, const char *key,
                              const char *option, const char *value, rbft_error *err)
{
    rbft_error e;
    if (rbft_analysis_option(a, params, option, value, &e) == RBFT_OK)
        return RBFT_OK;
    return rbft_fail(err, RBFT_ERR_ARGUMENT, "scene file: '%s': %s", key, e.message);
}

/* A field mask of the scene file must name fields the scene has. */
static rbft_status check_mask(const char *key, uint64_t mask, uint32_t num_fields,
                              rbft_error *err)
{
    int m;
    for (m = (int)num_fields; m < 64; ++m)
        if (mask >> m & 1)
            return rbft_fail(err, RBFT_ERR_ARGUMENT,
                             "scene file: '%s' names field %d, the scene has %u field(s)", key,
                             m, num_fields);
    return RBFT_OK;
}

rbft_status rbft_desc_analysis(const rbft_desc *d, uint32_t num_fields, rbft_analysis *a,
                               rbf_render_params *params, rbft_error *err)
{
    rbft_status st = RBFT_OK;
    int f, k;
    memset(a, 0, sizeof *a);
    params->attribute_colormap = NULL;
    params->sphere_colors = NULL;
    if ((st = check_mask("render.visible_fields", d->params.visible_fields, num_fields, err)) ||
        (st = check_mask("render.sphere_fields", d->params.sphere_fields, num_fields, err)))
        return st;
    if (d->color_by[0] &&
        (st = key_option(a, params, "attribute.source", "color-by", d->color_by, err)))
        return st;
    if (d->color_map[0]) {
        rbf_tfn_point pts[RBFT_MAX_TFN_POINTS];
        rbft_error e;
        int np = 0;
        if ((st = key_option(a, params, "attribute.colormap", "color-map", d->color_map, err)))
            return st;
        /* a bad map is found here, with the key, rather than when the scene is built */
        if ((st = rbft_colormap_entry(d->color_map, 0.0f, 1.0f, 1.0f, pts, &np, &e)))
            return rbft_fail(err, e.status, "scene file: 'attribute.colormap': %s", e.message);
    }
    if (rbft_set_has(d->set, RBFT_SET_COLOR_RANGE)) {
        char range[64]; /* %.9g reads back the same float */
        snprintf(range, sizeof range, "%.9g:%.9g", (double)d->color_range[0],
                 (double)d->color_range[1]);
        if ((st = key_option(a, params, "attribute.range", "color-range", range, err)))
            return st;
    }
    if (rbft_set_has(d->set, RBFT_SET_COLOR_SCALE) &&
        (st = key_option(a, params, "attribute.scale", "color-scale",
                         rbft_scale_name(d->color_scale), err)))
        return st;
    if (rbft_set_has(d->set, RBFT_SET_COLOR_LINTHRESH)) {
        char t[32]; /* %.9g reads back the same float */
        snprintf(t, sizeof t, "%.9g", (double)d->color_linthresh);
        if ((st = key_option(a, params, "attribute.linthresh", "color-linthresh", t, err)))
            return st;
    }
    if (d->num_sphere_colors > 0) {
        if ((uint32_t)d->num_sphere_colors != num_fields)
            return rbft_fail(err, RBFT_ERR_ARGUMENT,
                             "scene file: 'render.sphere_colors' has %d colour(s) for a scene "
                             "of %u field(s)",
                             d->num_sphere_colors, num_fields);
        for (f = 0; f < d->num_sphere_colors; ++f)
            for (k = 0; k < 3; ++k)
                a->sphere_rgb[3 * f + k] = d->sphere_colors[f][k];
        params->sphere_colors = a->sphere_rgb;
    }
    return RBFT_OK;
}

void rbft_desc_record_analysis(const rbft_analysis *a, const rbf_render_params *params,
                               uint32_t num_fields, rbft_desc *d)
{
    uint32_t f, n = num_fields < RBFT_MAX_FIELDS ? num_fields : RBFT_MAX_FIELDS;
    int k;
    snprintf(d->color_by, sizeof d->color_by, "%s", a->color_by);
    snprintf(d->color_map, sizeof d->color_map, "%s", a->color_map);
    d->set = rbft_set_union(d->set, RBFT_SET_OF(RBFT_SET_COLOR_BY, RBFT_SET_COLOR_MAP));
    d->color_scale = a->scale;
    rbft_set_add(&d->set, RBFT_SET_COLOR_SCALE);
    d->color_linthresh = a->linthresh; /* given, or the default rbft_analysis_apply chose */
    if (a->linthresh_set) {
        rbft_set_add(&d->set, RBFT_SET_COLOR_LINTHRESH);
    } else {
        rbft_set_remove(&d->set, RBFT_SET_COLOR_LINTHRESH);
    }
    if (a->range_set) {
        memcpy(d->color_range, a->range, sizeof d->color_range);
        rbft_set_add(&d->set, RBFT_SET_COLOR_RANGE);
    } else {
        rbft_set_remove(&d->set, RBFT_SET_COLOR_RANGE);
    }
    d->num_sphere_colors = params->sphere_colors ? (int)n : 0;
    for (f = 0; params->sphere_colors && f < n; ++f)
        for (k = 0; k < 3; ++k)
            d->sphere_colors[f][k] = params->sphere_colors[3 * f + k];
    rbft_set_add(&d->set, RBFT_SET_SPHERE_COLORS);
}
