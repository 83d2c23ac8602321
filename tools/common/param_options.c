/* The tools' names for the library's render parameters; see param_options.h. */
#include "param_options.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_parse.h"

static const rbft_param_option options[] = {
    {RBFT_SET_WIDTH, "width", "--width"},
    {RBFT_SET_HEIGHT, "height", "--height"},
    {RBFT_SET_DT, "dt", "--dt"},
    {RBFT_SET_SIGMA, "sigma", "--sigma"},
    {RBFT_SET_KAPPA, "kappa", "--kappa"},
    {RBFT_SET_OPACITY, "opacity_scale", "--opacity"},
    {RBFT_SET_ALPHA_EXT, "alpha_ext", "--alpha-ext"},
    {RBFT_SET_BUFFER_LEN, "buffer_len", "--buffer-len"},
    {RBFT_SET_TILE, "tile_size", "--tile"},
    {RBFT_SET_THREADS, "threads", "--threads"},
    {RBFT_SET_TARGET_ERROR, "target_error", "--target-error"},
    {RBFT_SET_ADAPTIVE_STEPS, "adaptive_steps", "--adaptive-steps"},
    {RBFT_SET_AMPLITUDE_TOLERANCE, "amplitude_tolerance", "--amplitude-tolerance"},
    {RBFT_SET_AMBIENT, "ambient", "--ambient"},
    {RBFT_SET_DIFFUSE, "diffuse", "--diffuse"},
    {RBFT_SET_SPECULAR, "specular", "--specular"},
    {RBFT_SET_SHININESS, "shininess", "--shininess"},
    {RBFT_SET_SPHERE_SCALE, "sphere_scale", "--spheres"},
};

const rbft_param_option *rbft_param_options(int *n)
{
    *n = (int)(sizeof options / sizeof options[0]);
    return options;
}

rbft_status rbft_check_param(const char *key, double value, const char *option, rbft_error *err)
{
    const rbf_param_info *info = rbf_param_find(key);
    char range[160];
    if (!info || rbf_param_check_value(info, value, option) == RBF_OK)
        return RBFT_OK;
    rbf_param_range_text(info, range, sizeof range);
    /* The doc's first clause says what the number is: "kernel truncation in radii". */
    const size_t what = strcspn(info->doc, ",;:(");
    char text[32]; /* %g unless it reads back as another number (9.99999884e-7 is not 1e-06) */
    snprintf(text, sizeof text, "%g", value);
    if (strtod(text, NULL) != value)
        snprintf(text, sizeof text, "%.9g", value);
    return rbft_fail(err, RBFT_ERR_ARGUMENT, "%s %s: must be %s (%.*s)", option, text, range,
                     (int)(what > 0 && info->doc[what - 1] == ' ' ? what - 1 : what), info->doc);
}

double rbft_param_value(const rbf_render_params *p, const char *key)
{
    double v = 0.0;
    return rbf_params_get(p, key, 0, &v) == RBF_OK ? v : 0.0;
}

rbft_status rbft_parse_param(rbf_render_params *p, const char *key, const char *option,
                             const char *text, rbft_error *err)
{
    const rbf_param_info *info = rbf_param_find(key);
    double v = 0.0;
    rbft_status st;
    if (!info)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "%s: no parameter \"%s\" in the library", option, key);
    if (!rbft_parse_double(text, &v)) {
        char range[160];
        rbf_param_range_text(info, range, sizeof range);
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "%s '%s': must be a number, %s", option, text, range);
    }
    if ((st = rbft_check_param(key, v, option, err)) != RBFT_OK)
        return st;
    if (rbf_params_set_number(p, key, v) != RBF_OK)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "%s %s: %s", option, text, rbf_last_error());
    return RBFT_OK;
}

rbft_status rbft_check_param_items(const rbft_desc *d, int scene_file, rbft_error *err)
{
    for (size_t i = 0; i < sizeof options / sizeof options[0]; ++i) {
        const rbft_param_option *o = &options[i];
        if (!rbft_set_has(d->set, o->bit))
            continue;
        const double v = rbft_param_value(&d->params, o->key);
        const rbf_param_info *info = rbf_param_find(o->key);
        if (!info || rbf_param_check_value(info, v, o->key) == RBF_OK)
            continue;
        if (!scene_file)
            return rbft_check_param(o->key, v, o->option, err);
        char range[160];
        rbf_param_range_text(info, range, sizeof range);
        return rbft_fail(err, RBFT_ERR_FORMAT, "scene file: 'render.%s' must be %s (got %g)",
                         o->key, range, v);
    }
    return RBFT_OK;
}

void rbft_param_options_help(FILE *f, int (*takes)(const char *option))
{
    for (size_t i = 0; i < sizeof options / sizeof options[0]; ++i) {
        const rbf_param_info *info = rbf_param_find(options[i].key);
        char range[160];
        if (!info || (takes && !takes(options[i].option)))
            continue;
        rbf_param_range_text(info, range, sizeof range);
        fprintf(f, "  %-22s %s (default %g)\n  %-22s %s\n", options[i].option, range,
                info->default_value, "", info->doc);
    }
}

static const char *type_name(rbf_param_type t)
{
    static const char *const names[] = {"int", "float", "bool", "enum", "float[3]", "field set"};
    return (unsigned)t < sizeof names / sizeof names[0] ? names[t] : "?";
}

void rbft_param_table_markdown(FILE *f)
{
    fprintf(f, "| key | type | default | accepted | read by | meaning |\n"
               "|---|---|---|---|---|---|\n");
    for (int i = 0; i < rbf_param_count(); ++i) {
        const rbf_param_info *info = rbf_param_at(i);
        char range[160], def[64];
        rbf_param_range_text(info, range, sizeof range);
        if (info->type == RBF_PARAM_ENUM)
            snprintf(def, sizeof def, "%s", info->names[(int)info->default_value]);
        else if (info->type == RBF_PARAM_FLOAT3)
            snprintf(def, sizeof def, "%g, %g, %g", info->default_value, info->default_value,
                     info->default_value);
        else
            snprintf(def, sizeof def, "%g", info->default_value);
        fprintf(f, "| `%s` | %s | %s | %s | %s | %s |\n", info->key, type_name(info->type), def,
                range,
                info->modes & RBF_PARAM_SCENE ? "scene (rbf_scene_set_bvh_options)"
                : info->modes & RBF_PARAM_PROJECTION ? "volume, projection" : "volume",
                info->doc);
    }
}
