/* JSON scene files (cJSON). Schema in docs/tools.md. */
#include "scene_file.h"

#include "commit_file.h"
#include "rbfvol_io.h"

#include "particle_file.h"
#include "param_options.h"
#include "paths.h"

#include <cJSON.h>

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------ names */
/* The names are the library's (lib/enum_names.c); these keep the tools' error type. */
const char *rbft_bvh_quality_name(rbf_bvh_quality q) { return rbf_bvh_quality_name(q); }
const char *rbft_exp_mode_name(rbf_exp_mode m) { return rbf_exp_mode_name(m); }
const char *rbft_projection_name(rbf_projection p) { return rbf_projection_name(p); }

static rbft_status from_library(rbf_status st, rbft_error *err)
{
    return st == RBF_OK ? RBFT_OK : rbft_fail(err, RBFT_ERR_ARGUMENT, "%s", rbf_last_error());
}
rbft_status rbft_bvh_quality_from_name(const char *s, rbf_bvh_quality *out, rbft_error *err)
{
    return from_library(rbf_bvh_quality_from_name(s ? s : "", out), err);
}
rbft_status rbft_exp_mode_from_name(const char *s, rbf_exp_mode *out, rbft_error *err)
{
    return from_library(rbf_exp_mode_from_name(s ? s : "", out), err);
}
rbft_status rbft_projection_from_name(const char *s, rbf_projection *out, rbft_error *err)
{
    return from_library(rbf_projection_from_name(s ? s : "", out), err);
}

/* ------------------------------------------------------------ desc basics */
void rbft_desc_init(rbft_desc *d)
{
    memset(d, 0, sizeof *d);
    d->source = RBFT_SOURCE_GENERATOR;
    d->generator = RBFT_SCENE_CLUSTERED;
    d->n = 200000;
    d->seed = 1;
    strcpy(d->format, "auto");
    d->bvh_quality = RBF_BVH_MEDIUM;
    d->leaf_size = (int)rbf_param_find("leaf_size")->default_value; /* the library's */
    d->camera = rbf_camera_default();
    d->params = rbf_render_params_default();
    d->read = rbf_read_options_default();
    d->range[0] = 0.0f;
    d->range[1] = 1.0f;
    d->frame_last = UINT32_MAX;
    d->fps = 24;
}

rbf_read_options rbft_desc_read_options(const rbft_desc *d)
{
    rbf_read_options o = d->read;
    o.radius_column = d->radius_column[0] ? d->radius_column : NULL;
    o.value_column = d->value_column[0] ? d->value_column : NULL;
    o.npy_values = d->npy_values[0] ? d->npy_values : NULL;
    o.npy_radii = d->npy_radii[0] ? d->npy_radii : NULL;
    o.npy_fields = d->npy_fields[0] ? d->npy_fields : NULL;
    o.select = d->select[0] ? d->select : NULL;
    o.topology = d->topology[0] ? d->topology : NULL;
    return o;
}

void rbft_desc_merge(rbft_desc *dst, const rbft_desc *src)
{
    const rbft_set s = src->set;
    int a;
#define HAS(item) rbft_set_has(s, item)
    if (HAS(RBFT_SET_SOURCE)) {
        dst->source = src->source;
        dst->generator = src->generator;
        memcpy(dst->file, src->file, sizeof dst->file);
    }
    if (HAS(RBFT_SET_N)) dst->n = src->n;
    if (HAS(RBFT_SET_SEED)) dst->seed = src->seed;
    if (HAS(RBFT_SET_FORMAT)) memcpy(dst->format, src->format, sizeof dst->format);
    if (HAS(RBFT_SET_BVH_QUALITY)) dst->bvh_quality = src->bvh_quality;
    if (HAS(RBFT_SET_LEAF_SIZE)) dst->leaf_size = src->leaf_size;
    if (HAS(RBFT_SET_PROJECTION)) dst->camera.projection = src->camera.projection;
    for (a = 0; a < 3; ++a) {
        if (HAS(RBFT_SET_EYE)) dst->camera.eye[a] = src->camera.eye[a];
        if (HAS(RBFT_SET_LOOK_AT)) dst->camera.look_at[a] = src->camera.look_at[a];
        if (HAS(RBFT_SET_UP)) dst->camera.up[a] = src->camera.up[a];
    }
    if (HAS(RBFT_SET_FOVY)) dst->camera.fovy_degrees = src->camera.fovy_degrees;
    if (HAS(RBFT_SET_ORTHO_HEIGHT)) dst->camera.height = src->camera.height;
    if (HAS(RBFT_SET_TFNS)) dst->tfns = src->tfns;
    if (HAS(RBFT_SET_DT)) dst->params.dt = src->params.dt;
    if (HAS(RBFT_SET_SIGMA)) dst->params.sigma = src->params.sigma;
    if (HAS(RBFT_SET_KAPPA)) dst->params.kappa = src->params.kappa;
    if (HAS(RBFT_SET_OPACITY)) dst->params.opacity_scale = src->params.opacity_scale;
    if (HAS(RBFT_SET_ALPHA_EXT)) dst->params.alpha_ext = src->params.alpha_ext;
    if (HAS(RBFT_SET_BUFFER_LEN)) dst->params.buffer_len = src->params.buffer_len;
    if (HAS(RBFT_SET_TILE)) dst->params.tile_size = src->params.tile_size;
    if (HAS(RBFT_SET_THREADS)) dst->params.threads = src->params.threads;
    if (HAS(RBFT_SET_ISA)) dst->params.isa = src->params.isa;
    if (HAS(RBFT_SET_EXP)) dst->params.exp_mode = src->params.exp_mode;
    if (HAS(RBFT_SET_KERNEL)) dst->params.kernel = src->params.kernel;
    if (HAS(RBFT_SET_TARGET_ERROR)) dst->params.target_error = src->params.target_error;
    if (HAS(RBFT_SET_ADAPTIVE_STEPS))
        dst->params.adaptive_steps = src->params.adaptive_steps;
    if (HAS(RBFT_SET_AMPLITUDE_TOLERANCE))
        dst->params.amplitude_tolerance = src->params.amplitude_tolerance;
    if (HAS(RBFT_SET_WIDTH)) dst->params.width = src->params.width;
    if (HAS(RBFT_SET_HEIGHT)) dst->params.height = src->params.height;
    if (HAS(RBFT_SET_BACKGROUND))
        memcpy(dst->params.background, src->params.background, sizeof dst->params.background);
    if (HAS(RBFT_SET_REFERENCE)) dst->reference = src->reference;
    if (HAS(RBFT_SET_OUTPUT)) memcpy(dst->output, src->output, sizeof dst->output);
    if (HAS(RBFT_SET_RADIUS_MODE)) dst->read.radius_mode = src->read.radius_mode;
    if (HAS(RBFT_SET_RADIUS)) dst->read.radius = src->read.radius;
    if (HAS(RBFT_SET_RADIUS_SCALE)) dst->read.radius_scale = src->read.radius_scale;
    if (HAS(RBFT_SET_RADIUS_COLUMN))
        memcpy(dst->radius_column, src->radius_column, sizeof dst->radius_column);
    if (HAS(RBFT_SET_VALUE_MODE)) dst->read.value_mode = src->read.value_mode;
    if (HAS(RBFT_SET_VALUE_COLUMN))
        memcpy(dst->value_column, src->value_column, sizeof dst->value_column);
    if (HAS(RBFT_SET_FIELD_MODE)) dst->read.field_mode = src->read.field_mode;
    if (HAS(RBFT_SET_FRAME)) dst->read.frame = src->read.frame;
    if (HAS(RBFT_SET_PART_TYPE)) dst->read.hdf5_part_type = src->read.hdf5_part_type;
    if (HAS(RBFT_SET_UNKNOWN_OK)) dst->read.unknown_element_ok = src->read.unknown_element_ok;
    if (HAS(RBFT_SET_SELECT)) memcpy(dst->select, src->select, sizeof dst->select);
    if (HAS(RBFT_SET_TOPOLOGY)) memcpy(dst->topology, src->topology, sizeof dst->topology);
    if (HAS(RBFT_SET_KEEP_VIRTUAL))
        dst->read.keep_virtual_sites = src->read.keep_virtual_sites;
    if (HAS(RBFT_SET_NPY)) { /* .npy side files beside .npy positions */
        memcpy(dst->npy_values, src->npy_values, sizeof dst->npy_values);
        memcpy(dst->npy_radii, src->npy_radii, sizeof dst->npy_radii);
        memcpy(dst->npy_fields, src->npy_fields, sizeof dst->npy_fields);
    }
    if (HAS(RBFT_SET_TRAJECTORY)) {
        dst->all_frames = src->all_frames;
        dst->frame_first = src->frame_first;
        dst->frame_last = src->frame_last;
    }
    if (HAS(RBFT_SET_MP4)) memcpy(dst->mp4, src->mp4, sizeof dst->mp4);
    if (HAS(RBFT_SET_FPS)) dst->fps = src->fps;
    if (HAS(RBFT_SET_COLORMAP)) memcpy(dst->colormap, src->colormap, sizeof dst->colormap);
    if (HAS(RBFT_SET_RANGE)) memcpy(dst->range, src->range, sizeof dst->range);
    if (HAS(RBFT_SET_FIELD_RANGES)) {
        memcpy(dst->field_ranges, src->field_ranges, sizeof dst->field_ranges);
        dst->num_field_ranges = src->num_field_ranges;
    }
    if (HAS(RBFT_SET_LOG)) dst->log_scale = src->log_scale;
    if (HAS(RBFT_SET_LEGEND)) dst->legend = src->legend;
    /* the overlays are on only when asked (never saved, so no set bit) */
    dst->scale_bar |= src->scale_bar;
    dst->axes |= src->axes;
    if (HAS(RBFT_SET_LIGHTING)) dst->params.lighting = src->params.lighting;
    if (HAS(RBFT_SET_LIGHT_DIR))
        memcpy(dst->params.light_dir, src->params.light_dir, sizeof dst->params.light_dir);
    if (HAS(RBFT_SET_AMBIENT)) dst->params.ambient = src->params.ambient;
    if (HAS(RBFT_SET_DIFFUSE)) dst->params.diffuse = src->params.diffuse;
    if (HAS(RBFT_SET_SPECULAR)) dst->params.specular = src->params.specular;
    if (HAS(RBFT_SET_SHININESS)) dst->params.shininess = src->params.shininess;
    if (HAS(RBFT_SET_VISIBLE_FIELDS)) dst->params.visible_fields = src->params.visible_fields;
    if (HAS(RBFT_SET_SPHERE_SCALE)) dst->params.sphere_scale = src->params.sphere_scale;
    if (HAS(RBFT_SET_SPHERE_FIELDS)) dst->params.sphere_fields = src->params.sphere_fields;
    if (HAS(RBFT_SET_SPHERE_COLORS)) {
        memcpy(dst->sphere_colors, src->sphere_colors, sizeof dst->sphere_colors);
        dst->num_sphere_colors = src->num_sphere_colors;
    }
    if (HAS(RBFT_SET_COLOR_BY)) memcpy(dst->color_by, src->color_by, sizeof dst->color_by);
    if (HAS(RBFT_SET_COLOR_MAP)) memcpy(dst->color_map, src->color_map, sizeof dst->color_map);
    if (HAS(RBFT_SET_COLOR_RANGE))
        memcpy(dst->color_range, src->color_range, sizeof dst->color_range);
    if (HAS(RBFT_SET_MODE)) dst->projection_mode = src->projection_mode;
    if (HAS(RBFT_SET_PROJECTION_SCALE)) dst->projection_linear = src->projection_linear;
#undef HAS
    dst->set = rbft_set_union(dst->set, s);
}

/* ---------------------------------------------------------------- reading */
typedef struct reader {
    rbft_error *err;
    const char *base_dir; /* relative paths in the file are relative to it (NULL: as is) */
} reader;

/* Applies fn(entry path) to each PATH.json entry of a comma-separated colour-map
 * list: paths made relative to (to_relative) or resolved against base_dir. */
static int map_colormap_paths(const char *list, const char *base_dir, int to_relative,
                              char *out, size_t cap)
{
    const char *p = list;
    size_t len = 0;
    out[0] = '\0';
    while (p) {
        const char *comma = strchr(p, ','), *json;
        size_t n = comma ? (size_t)(comma - p) : strlen(p), k;
        char entry[RBFT_PATH_LEN], path[RBFT_PATH_LEN], mapped[RBFT_PATH_LEN];
        if (n >= sizeof entry)
            return 0;
        memcpy(entry, p, n);
        entry[n] = '\0';
        json = strstr(entry, ".json");
        if (json && (json[5] == '\0' || json[5] == ':')) {
            k = (size_t)(json + 5 - entry);
            memcpy(path, entry, k);
            path[k] = '\0';
            if (!(to_relative ? rbft_path_relative(path, base_dir, mapped, sizeof mapped)
                              : rbft_path_resolve(path, base_dir, mapped, sizeof mapped)))
                return 0;
            if (strlen(mapped) + strlen(entry + k) >= sizeof path)
                return 0;
            strcpy(path, mapped);
            strcat(path, entry + k);
        } else {
            strcpy(path, entry);
        }
        if (len + strlen(path) + 2 > cap)
            return 0;
        if (len)
            out[len++] = ',';
        strcpy(out + len, path);
        len += strlen(path);
        p = comma ? comma + 1 : NULL;
    }
    return 1;
}

/* A path read from the file, resolved against r->base_dir into dst. */
static rbft_status take_path(reader *r, const char *key, const char *s, char *dst, size_t cap)
{
    if (!*s)
        return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: '%s' is an empty path", key);
    if (!(r->base_dir ? rbft_path_resolve(s, r->base_dir, dst, cap) : strlen(s) < cap))
        return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: '%s' is too long", key);
    if (!r->base_dir)
        strcpy(dst, s);
    return RBFT_OK;
}

/* A colour-map list read from the file: its PATH.json entries resolved against r->base_dir. */
static rbft_status take_colormap(reader *r, const char *key, const char *list, char *dst,
                                 size_t cap)
{
    if (!(r->base_dir ? map_colormap_paths(list, r->base_dir, 0, dst, cap) : strlen(list) < cap))
        return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: '%s' is too long", key);
    if (!r->base_dir)
        strcpy(dst, list);
    return RBFT_OK;
}

static rbft_status bad_type(reader *r, const char *sec, const char *key, const char *what)
{
    return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: '%s%s%s' must be %s", sec,
                     *sec ? "." : "", key, what);
}

/* Every member of obj must be one of names[]. */
static rbft_status check_keys(reader *r, const cJSON *obj, const char *sec,
                              const char *const *names)
{
    const cJSON *it;
    for (it = obj->child; it; it = it->next) {
        const char *const *n;
        int ok = 0;
        for (n = names; *n; ++n)
            if (it->string && strcmp(it->string, *n) == 0)
                ok = 1;
        if (!ok)
            return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: unknown key '%s%s%s'", sec,
                             *sec ? "." : "", it->string ? it->string : "");
    }
    return RBFT_OK;
}

static const cJSON *member(const cJSON *obj, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(obj, key);
}

static rbft_status get_num(reader *r, const cJSON *obj, const char *sec, const char *key,
                           double *out, int *present)
{
    const cJSON *it = member(obj, key);
    *present = it != NULL;
    if (!it)
        return RBFT_OK;
    /* Items are stored in float: a larger number would become inf and not write back. */
    if (!cJSON_IsNumber(it) || !(fabs(it->valuedouble) <= FLT_MAX))
        return bad_type(r, sec, key, "a number (|x| <= 3.4e38)");
    *out = it->valuedouble;
    return RBFT_OK;
}

static rbft_status get_float(reader *r, const cJSON *obj, const char *sec, const char *key,
                             float *out, int bit, rbft_set *set)
{
    double v = 0.0;
    int present;
    rbft_status st = get_num(r, obj, sec, key, &v, &present);
    if (st == RBFT_OK && present) {
        *out = (float)v;
        rbft_set_add(set, bit);
    }
    return st;
}

static rbft_status get_int(reader *r, const cJSON *obj, const char *sec, const char *key,
                           double lo, double hi, int *out, int bit, rbft_set *set)
{
    double v = 0.0;
    int present;
    rbft_status st = get_num(r, obj, sec, key, &v, &present);
    if (st != RBFT_OK || !present)
        return st;
    if (v != floor(v) || v < lo || v > hi) {
        char what[96];
        snprintf(what, sizeof what, "an integer in [%.0f, %.0f]", lo, hi);
        return bad_type(r, sec, key, what);
    }
    *out = (int)v;
    rbft_set_add(set, bit);
    return RBFT_OK;
}

static rbft_status get_str(reader *r, const cJSON *obj, const char *sec, const char *key,
                           const char **out)
{
    const cJSON *it = member(obj, key);
    *out = NULL;
    if (!it)
        return RBFT_OK;
    if (!cJSON_IsString(it) || !it->valuestring)
        return bad_type(r, sec, key, "a string");
    *out = it->valuestring;
    return RBFT_OK;
}

static rbft_status copy_str(reader *r, const char *sec, const char *key, const char *s,
                            char *dst, size_t cap)
{
    if (strlen(s) >= cap)
        return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: '%s.%s' is too long (max %zu)",
                         sec, key, cap - 1);
    strcpy(dst, s);
    return RBFT_OK;
}

/* An array of exactly n numbers. */
static rbft_status get_vec(reader *r, const cJSON *obj, const char *sec, const char *key,
                           int n, double *out, int *present)
{
    const cJSON *it = member(obj, key), *e;
    char what[64];
    int i = 0;
    *present = it != NULL;
    if (!it)
        return RBFT_OK;
    snprintf(what, sizeof what, "an array of %d numbers", n);
    if (!cJSON_IsArray(it) || cJSON_GetArraySize(it) != n)
        return bad_type(r, sec, key, what);
    for (e = it->child; e; e = e->next, ++i) {
        if (!cJSON_IsNumber(e) || !(fabs(e->valuedouble) <= FLT_MAX))
            return bad_type(r, sec, key, what);
        out[i] = e->valuedouble;
    }
    return RBFT_OK;
}

/* An integer >= 0 up to 2^53 as a number, or any uint64 as a decimal string. */
static rbft_status get_u64(reader *r, const cJSON *obj, const char *sec, const char *key,
                           uint64_t lo, uint64_t hi, uint64_t *out, int bit, rbft_set *set)
{
    const cJSON *it = member(obj, key);
    char what[128];
    uint64_t v;
    if (!it)
        return RBFT_OK;
    snprintf(what, sizeof what, "an integer in [%llu, %llu] (a number or a decimal string)",
             (unsigned long long)lo, (unsigned long long)hi);
    if (cJSON_IsNumber(it)) {
        double d = it->valuedouble;
        if (d != floor(d) || d < 0.0 || d > 9007199254740992.0)
            return bad_type(r, sec, key, what);
        v = (uint64_t)d;
    } else if (cJSON_IsString(it) && it->valuestring && it->valuestring[0]) {
        const char *s = it->valuestring;
        char *end = NULL;
        unsigned long long u;
        if (strspn(s, "0123456789") != strlen(s))
            return bad_type(r, sec, key, what);
        errno = 0;
        u = strtoull(s, &end, 10);
        if (errno || *end)
            return bad_type(r, sec, key, what);
        v = (uint64_t)u;
    } else {
        return bad_type(r, sec, key, what);
    }
    if (v < lo || v > hi)
        return bad_type(r, sec, key, what);
    *out = v;
    rbft_set_add(set, bit);
    return RBFT_OK;
}

/* A mode name through from_name (one of the rbft_*_mode_from_name). */
#define GET_MODE(KEY, FROM_NAME, FIELD, BIT, EXPECTED)                                       \
    do {                                                                                     \
        const char *v_;                                                                      \
        if ((st = get_str(r, o, "scene.read", KEY, &v_)) != RBFT_OK)                         \
            return st;                                                                       \
        if (v_) {                                                                            \
            if (!FROM_NAME(v_, &d->read.FIELD))                                              \
                return bad_type(r, "scene.read", KEY, EXPECTED);                             \
            rbft_set_add(&d->set, BIT);                                                      \
        }                                                                                    \
    } while (0)

/* scene.read: how the file is read (rbfvol_io options). */
static rbft_status read_read(reader *r, const cJSON *o, rbft_desc *d)
{
    static const char *const keys[] = {"radius_mode", "radius",     "radius_scale",
                                       "radius_column", "value_mode", "value_column",
                                       "field_mode",  "frame",      "part_type",
                                       "unknown_element_ok", "npy_values", "npy_radii",
                                       "npy_fields", "select", "keep_virtual_sites",
                                       "topology", NULL};
    const char *col;
    const cJSON *flag;
    uint64_t frame = 0;
    rbft_set set = rbft_set_none();
    rbft_status st;
    if (!cJSON_IsObject(o))
        return bad_type(r, "scene", "read", "an object");
    if ((st = check_keys(r, o, "scene.read", keys)) != RBFT_OK)
        return st;
    GET_MODE("radius_mode", rbft_radius_mode_from_name, radius_mode, RBFT_SET_RADIUS_MODE,
             "one of auto, covalent, vdw, constant, column, smoothing");
    GET_MODE("value_mode", rbft_value_mode_from_name, value_mode, RBFT_SET_VALUE_MODE,
             "one of constant, column, mass, density, mass-density");
    GET_MODE("field_mode", rbft_field_mode_from_name, field_mode, RBFT_SET_FIELD_MODE,
             "one of one, element, type");
    if ((st = get_float(r, o, "scene.read", "radius", &d->read.radius, RBFT_SET_RADIUS, &set)) ||
        (st = get_float(r, o, "scene.read", "radius_scale", &d->read.radius_scale,
                        RBFT_SET_RADIUS_SCALE, &set)) ||
        (st = get_u64(r, o, "scene.read", "frame", 0, 4294967295u, &frame, RBFT_SET_FRAME,
                      &set)) ||
        (st = get_int(r, o, "scene.read", "part_type", 0, 99, &d->read.hdf5_part_type,
                      RBFT_SET_PART_TYPE, &set)))
        return st;
    if (rbft_set_has(set, RBFT_SET_FRAME))
        d->read.frame = (unsigned)frame;
    if ((st = get_str(r, o, "scene.read", "radius_column", &col)) != RBFT_OK)
        return st;
    if (col) {
        if ((st = copy_str(r, "scene.read", "radius_column", col, d->radius_column,
                           sizeof d->radius_column)) != RBFT_OK)
            return st;
        rbft_set_add(&set, RBFT_SET_RADIUS_COLUMN);
    }
    if ((st = get_str(r, o, "scene.read", "select", &col)) != RBFT_OK)
        return st;
    if (col) { /* "" selects every atom; the text is checked when the file is read */
        if ((st = copy_str(r, "scene.read", "select", col, d->select, sizeof d->select)) !=
            RBFT_OK)
            return st;
        rbft_set_add(&set, RBFT_SET_SELECT);
    }
    if ((st = get_str(r, o, "scene.read", "value_column", &col)) != RBFT_OK)
        return st;
    if (col) {
        if ((st = copy_str(r, "scene.read", "value_column", col, d->value_column,
                           sizeof d->value_column)) != RBFT_OK)
            return st;
        rbft_set_add(&set, RBFT_SET_VALUE_COLUMN);
    }
    if ((st = get_str(r, o, "scene.read", "topology", &col)) != RBFT_OK)
        return st;
    if (col) { /* relative to the scene file; "" is none */
        d->topology[0] = '\0';
        if (col[0] && (st = take_path(r, "scene.read.topology", col, d->topology,
                                      sizeof d->topology)) != RBFT_OK)
            return st;
        rbft_set_add(&set, RBFT_SET_TOPOLOGY);
    }
    { /* .npy side files: paths relative to the scene file */
        static const char *const npy_keys[3] = {"npy_values", "npy_radii", "npy_fields"};
        char *const dst[3] = {d->npy_values, d->npy_radii, d->npy_fields};
        int k;
        for (k = 0; k < 3; ++k) {
            char key[32];
            if ((st = get_str(r, o, "scene.read", npy_keys[k], &col)) != RBFT_OK)
                return st;
            if (!col)
                continue;
            snprintf(key, sizeof key, "scene.read.%s", npy_keys[k]);
            if (col[0] && (st = take_path(r, key, col, dst[k], RBFT_PATH_LEN)) != RBFT_OK)
                return st;
            if (!col[0])
                dst[k][0] = '\0';
            rbft_set_add(&set, RBFT_SET_NPY);
        }
    }
    flag = member(o, "unknown_element_ok");
    if (flag) {
        if (!cJSON_IsBool(flag))
            return bad_type(r, "scene.read", "unknown_element_ok", "true or false");
        d->read.unknown_element_ok = cJSON_IsTrue(flag) ? 1 : 0;
        rbft_set_add(&set, RBFT_SET_UNKNOWN_OK);
    }
    flag = member(o, "keep_virtual_sites");
    if (flag) {
        if (!cJSON_IsBool(flag))
            return bad_type(r, "scene.read", "keep_virtual_sites", "true or false");
        d->read.keep_virtual_sites = cJSON_IsTrue(flag) ? 1 : 0;
        rbft_set_add(&set, RBFT_SET_KEEP_VIRTUAL);
    }
    d->set = rbft_set_union(d->set, set);
    return RBFT_OK;
}
#undef GET_MODE

/* trajectory: every frame from first to last (absent: to the end) to numbered
 * images, and the MP4 made of them. */
static rbft_status read_trajectory(reader *r, const cJSON *o, rbft_desc *d)
{
    static const char *const keys[] = {"first", "last", "mp4", "fps", NULL};
    uint64_t first = 0, last = UINT32_MAX;
    rbft_set s = rbft_set_none(); /* fps is kept; first and last are the trajectory item */
    const char *mp4;
    rbft_status st;
    if (!cJSON_IsObject(o))
        return bad_type(r, "", "trajectory", "an object");
    if ((st = check_keys(r, o, "trajectory", keys)) != RBFT_OK ||
        (st = get_u64(r, o, "trajectory", "first", 0, 4294967294u, &first, RBFT_SET_TRAJECTORY,
                      &s)) ||
        (st = get_u64(r, o, "trajectory", "last", 0, 4294967294u, &last, RBFT_SET_TRAJECTORY,
                      &s)) ||
        (st = get_int(r, o, "trajectory", "fps", 1, 240, &d->fps, RBFT_SET_FPS, &s)) ||
        (st = get_str(r, o, "trajectory", "mp4", &mp4)) != RBFT_OK)
        return st;
    if (last < first)
        return bad_type(r, "trajectory", "last", "a frame at or after 'first'");
    d->all_frames = 1;
    d->frame_first = (uint32_t)first;
    d->frame_last = (uint32_t)last;
    rbft_set_add(&d->set, RBFT_SET_TRAJECTORY);
    if (mp4 && mp4[0] &&
        (st = take_path(r, "trajectory.mp4", mp4, d->mp4, sizeof d->mp4)) != RBFT_OK)
        return st;
    if (mp4)
        rbft_set_add(&d->set, RBFT_SET_MP4);
    if (rbft_set_has(s, RBFT_SET_FPS))
        rbft_set_add(&d->set, RBFT_SET_FPS);
    return RBFT_OK;
}

/* classification: how the transfer functions were made (colour maps by name). */
static rbft_status read_classification(reader *r, const cJSON *o, rbft_desc *d)
{
    static const char *const keys[] = {"colormap", "range", "field_ranges", "log", "legend",
                                       NULL};
    const char *cm;
    const cJSON *flag, *fr;
    double v[2];
    int present, k;
    rbft_status st;
    if (!cJSON_IsObject(o))
        return bad_type(r, "", "classification", "an object");
    if ((st = check_keys(r, o, "classification", keys)) != RBFT_OK ||
        (st = get_str(r, o, "classification", "colormap", &cm)) != RBFT_OK)
        return st;
    if (cm) {
        if ((st = take_colormap(r, "classification.colormap", cm, d->colormap,
                                sizeof d->colormap)))
            return st;
        rbft_set_add(&d->set, RBFT_SET_COLORMAP);
    }
    if ((st = get_vec(r, o, "classification", "range", 2, v, &present)) != RBFT_OK)
        return st;
    if (present) {
        d->range[0] = (float)v[0];
        d->range[1] = (float)v[1];
        rbft_set_add(&d->set, RBFT_SET_RANGE);
    }
    if ((fr = member(o, "field_ranges")) != NULL) { /* [[lo, hi], ...], one per field */
        const cJSON *e;
        int n = 0;
        if (!cJSON_IsArray(fr) || cJSON_GetArraySize(fr) > RBFT_MAX_FIELDS)
            return bad_type(r, "classification", "field_ranges",
                            "an array of at most 16 [lo, hi] pairs");
        for (e = fr->child; e; e = e->next, ++n) {
            const cJSON *lo = cJSON_IsArray(e) && cJSON_GetArraySize(e) == 2 ? e->child : NULL;
            if (!lo || !cJSON_IsNumber(lo) || !cJSON_IsNumber(lo->next) ||
                !(fabs(lo->valuedouble) <= FLT_MAX) || !(fabs(lo->next->valuedouble) <= FLT_MAX))
                return bad_type(r, "classification", "field_ranges",
                                "an array of at most 16 [lo, hi] pairs");
            d->field_ranges[n][0] = (float)lo->valuedouble;
            d->field_ranges[n][1] = (float)lo->next->valuedouble;
        }
        d->num_field_ranges = n;
        rbft_set_add(&d->set, RBFT_SET_FIELD_RANGES);
    }
    for (k = 0; k < 2; ++k) {
        const char *key = k ? "legend" : "log";
        flag = member(o, key);
        if (!flag)
            continue;
        if (!cJSON_IsBool(flag))
            return bad_type(r, "classification", key, "true or false");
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

static rbft_status read_scene(reader *r, const cJSON *o, rbft_desc *d)
{
    static const char *const keys[] = {"generator",   "n",         "seed", "file", "format",
                                       "bvh_quality", "leaf_size", "read", NULL};
    const char *gen, *file, *fmt, *q;
    rbft_status st;
    if (!cJSON_IsObject(o))
        return bad_type(r, "", "scene", "an object");
    if ((st = check_keys(r, o, "scene", keys)) != RBFT_OK ||
        (st = get_str(r, o, "scene", "generator", &gen)) != RBFT_OK ||
        (st = get_str(r, o, "scene", "file", &file)) != RBFT_OK ||
        (st = get_str(r, o, "scene", "format", &fmt)) != RBFT_OK ||
        (st = get_str(r, o, "scene", "bvh_quality", &q)) != RBFT_OK)
        return st;
    if (gen && file)
        return rbft_fail(r->err, RBFT_ERR_FORMAT,
                         "scene file: 'scene.generator' and 'scene.file' are exclusive");
    if (gen) {
        rbft_error e;
        if (rbft_scene_from_name(gen, &d->generator, &e) != RBFT_OK)
            return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: 'scene.generator': %s",
                             e.message);
        d->source = RBFT_SOURCE_GENERATOR;
        rbft_set_add(&d->set, RBFT_SET_SOURCE);
    }
    if (file) {
        if ((st = take_path(r, "scene.file", file, d->file, sizeof d->file)) != RBFT_OK)
            return st;
        d->source = RBFT_SOURCE_FILE;
        rbft_set_add(&d->set, RBFT_SET_SOURCE);
    }
    if (fmt) {
        if ((st = copy_str(r, "scene", "format", fmt, d->format, sizeof d->format)) != RBFT_OK)
            return st;
        rbft_set_add(&d->set, RBFT_SET_FORMAT);
    }
    if (q) {
        rbft_error e;
        if (rbft_bvh_quality_from_name(q, &d->bvh_quality, &e) != RBFT_OK)
            return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: 'scene.bvh_quality': %s",
                             e.message);
        rbft_set_add(&d->set, RBFT_SET_BVH_QUALITY);
    }
    if ((st = get_u64(r, o, "scene", "n", 1, RBFT_MAX_PARTICLES, &d->n, RBFT_SET_N, &d->set)) !=
            RBFT_OK ||
        (st = get_u64(r, o, "scene", "seed", 0, UINT64_MAX, &d->seed, RBFT_SET_SEED,
                      &d->set)) != RBFT_OK ||
        (st = get_int(r, o, "scene", "leaf_size", rbf_param_find("leaf_size")->min,
                      rbf_param_find("leaf_size")->max, &d->leaf_size, RBFT_SET_LEAF_SIZE,
                      &d->set)) != RBFT_OK)
        return st;
    if (member(o, "read"))
        return read_read(r, member(o, "read"), d);
    return RBFT_OK;
}

static rbft_status read_camera(reader *r, const cJSON *o, rbft_desc *d)
{
    static const char *const keys[] = {"projection", "eye",  "look_at", "up",
                                       "fovy",       "height", NULL};
    const char *proj;
    double v[3] = {0.0, 0.0, 0.0}, x = 0.0;
    int present, a;
    rbft_status st;
    if (!cJSON_IsObject(o))
        return bad_type(r, "", "camera", "an object");
    if ((st = check_keys(r, o, "camera", keys)) != RBFT_OK ||
        (st = get_str(r, o, "camera", "projection", &proj)) != RBFT_OK)
        return st;
    if (proj) {
        rbft_error e;
        if (rbft_projection_from_name(proj, &d->camera.projection, &e) != RBFT_OK)
            return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: 'camera.projection': %s",
                             e.message);
        rbft_set_add(&d->set, RBFT_SET_PROJECTION);
    }
    if ((st = get_vec(r, o, "camera", "eye", 3, v, &present)) != RBFT_OK)
        return st;
    if (present) {
        for (a = 0; a < 3; ++a)
            d->camera.eye[a] = v[a];
        rbft_set_add(&d->set, RBFT_SET_EYE);
    }
    if ((st = get_vec(r, o, "camera", "look_at", 3, v, &present)) != RBFT_OK)
        return st;
    if (present) {
        for (a = 0; a < 3; ++a)
            d->camera.look_at[a] = v[a];
        rbft_set_add(&d->set, RBFT_SET_LOOK_AT);
    }
    if ((st = get_vec(r, o, "camera", "up", 3, v, &present)) != RBFT_OK)
        return st;
    if (present) {
        for (a = 0; a < 3; ++a)
            d->camera.up[a] = v[a];
        rbft_set_add(&d->set, RBFT_SET_UP);
    }
    if ((st = get_num(r, o, "camera", "fovy", &x, &present)) != RBFT_OK)
        return st;
    if (present) {
        d->camera.fovy_degrees = x;
        rbft_set_add(&d->set, RBFT_SET_FOVY);
    }
    if ((st = get_num(r, o, "camera", "height", &x, &present)) != RBFT_OK)
        return st;
    if (present) {
        d->camera.height = x;
        rbft_set_add(&d->set, RBFT_SET_ORTHO_HEIGHT);
    }
    return RBFT_OK;
}

static rbft_status read_tfns(reader *r, const cJSON *arr, rbft_desc *d)
{
    static const char *const tf_keys[] = {"points", NULL};
    static const char *const pt_keys[] = {"x", "rgba", NULL};
    const cJSON *tf;
    rbft_tfns set;
    int f = 0;
    rbft_status st;
    if (!cJSON_IsArray(arr) || cJSON_GetArraySize(arr) < 1 ||
        cJSON_GetArraySize(arr) > RBFT_MAX_FIELDS)
        return rbft_fail(r->err, RBFT_ERR_FORMAT,
                         "scene file: 'transfer_functions' must be an array of 1 to %d objects",
                         RBFT_MAX_FIELDS);
    memset(&set, 0, sizeof set);
    for (tf = arr->child; tf; tf = tf->next, ++f) {
        char sec[64];
        const cJSON *pts, *pt;
        int i = 0;
        snprintf(sec, sizeof sec, "transfer_functions[%d]", f);
        if (!cJSON_IsObject(tf))
            return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: '%s' must be an object", sec);
        if ((st = check_keys(r, tf, sec, tf_keys)) != RBFT_OK)
            return st;
        pts = member(tf, "points");
        if (!cJSON_IsArray(pts) || cJSON_GetArraySize(pts) < 2 ||
            cJSON_GetArraySize(pts) > RBFT_MAX_TFN_POINTS)
            return rbft_fail(r->err, RBFT_ERR_FORMAT,
                             "scene file: '%s.points' must be an array of 2 to %d points", sec,
                             RBFT_MAX_TFN_POINTS);
        for (pt = pts->child; pt; pt = pt->next, ++i) {
            char psec[96];
            double x = 0.0, rgba[4];
            int present, c;
            snprintf(psec, sizeof psec, "%s.points[%d]", sec, i);
            if (!cJSON_IsObject(pt))
                return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: '%s' must be an object",
                                 psec);
            if ((st = check_keys(r, pt, psec, pt_keys)) != RBFT_OK ||
                (st = get_num(r, pt, psec, "x", &x, &present)) != RBFT_OK)
                return st;
            if (!present)
                return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: '%s.x' is missing", psec);
            if ((st = get_vec(r, pt, psec, "rgba", 4, rgba, &present)) != RBFT_OK)
                return st;
            if (!present)
                return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: '%s.rgba' is missing",
                                 psec);
            set.points[f][i].x = (float)x;
            for (c = 0; c < 4; ++c)
                set.points[f][i].rgba[c] = (float)rgba[c];
        }
        set.num_points[f] = i;
    }
    set.count = f;
    d->tfns = set;
    rbft_set_add(&d->set, RBFT_SET_TFNS);
    return RBFT_OK;
}

/* true / false into *out (0/1), with bit in d->set when present. */
static rbft_status get_bool(reader *r, const cJSON *obj, const char *sec, const char *key,
                            int *out, int bit, rbft_set *set)
{
    const cJSON *it = member(obj, key);
    if (!it)
        return RBFT_OK;
    if (!cJSON_IsBool(it))
        return bad_type(r, sec, key, "true or false");
    *out = cJSON_IsTrue(it) ? 1 : 0;
    rbft_set_add(set, bit);
    return RBFT_OK;
}

/* An array of field ids (integers 0..63) as a bit mask; [] = 0 (every field). */
static rbft_status get_fields(reader *r, const cJSON *obj, const char *sec, const char *key,
                              uint64_t *mask, int bit, rbft_set *set)
{
    const cJSON *it = member(obj, key), *e;
    uint64_t m = 0;
    if (!it)
        return RBFT_OK;
    if (!cJSON_IsArray(it))
        return bad_type(r, sec, key, "an array of field ids (integers in [0, 63]; [] = all)");
    for (e = it->child; e; e = e->next) {
        if (!cJSON_IsNumber(e) || e->valuedouble != floor(e->valuedouble) ||
            e->valuedouble < 0.0 || e->valuedouble > 63.0)
            return bad_type(r, sec, key, "an array of field ids (integers in [0, 63]; [] = all)");
        m |= (uint64_t)1 << (int)e->valuedouble;
    }
    *mask = m;
    rbft_set_add(set, bit);
    return RBFT_OK;
}

/* A number >= 0 (shading coefficients, the ball scale). */
/* render.KEY for every numeric parameter of the library's table
 * (tools/param_options.c): the number, checked against the library's row. */
static rbft_status get_params(reader *r, const cJSON *o, rbft_desc *d)
{
    int n = 0;
    const rbft_param_option *opts = rbft_param_options(&n);
    for (int i = 0; i < n; ++i) {
        const cJSON *it = member(o, opts[i].key);
        const rbf_param_info *info = rbf_param_find(opts[i].key);
        char range[160];
        if (!it)
            continue;
        rbf_param_range_text(info, range, sizeof range);
        if (!cJSON_IsNumber(it)) {
            char what[192];
            snprintf(what, sizeof what, "a number, %s", range);
            return bad_type(r, "render", opts[i].key, what);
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
static rbft_status read_render_features(reader *r, const cJSON *o, rbft_desc *d)
{
    rbf_render_params *p = &d->params;
    const char *mode, *scale;
    const cJSON *cols;
    double v[3];
    int present, k;
    rbft_status st;
    if ((st = get_str(r, o, "render", "mode", &mode)) ||
        (st = get_str(r, o, "render", "projection_scale", &scale)) ||
        (st = get_bool(r, o, "render", "lighting", &p->lighting, RBFT_SET_LIGHTING, &d->set)) ||
        (st = get_fields(r, o, "render", "visible_fields", &p->visible_fields,
                         RBFT_SET_VISIBLE_FIELDS, &d->set)) ||
        (st = get_fields(r, o, "render", "sphere_fields", &p->sphere_fields,
                         RBFT_SET_SPHERE_FIELDS, &d->set)) ||
        (st = get_vec(r, o, "render", "light_dir", 3, v, &present)))
        return st;
    if (mode) {
        if (strcmp(mode, "volume") != 0 && strcmp(mode, "projection") != 0)
            return bad_type(r, "render", "mode", "\"volume\" or \"projection\"");
        d->projection_mode = mode[0] == 'p';
        rbft_set_add(&d->set, RBFT_SET_MODE);
    }
    if (scale) {
        if (strcmp(scale, "log") != 0 && strcmp(scale, "linear") != 0)
            return bad_type(r, "render", "projection_scale", "\"log\" or \"linear\"");
        d->projection_linear = scale[1] == 'i';
        rbft_set_add(&d->set, RBFT_SET_PROJECTION_SCALE);
    }
    if (present) {
        for (k = 0; k < 3; ++k)
            p->light_dir[k] = (float)v[k];
        rbft_set_add(&d->set, RBFT_SET_LIGHT_DIR);
    }
    /* null (each field's transfer-function colour) or one [r, g, b] per field */
    cols = member(o, "sphere_colors");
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
                return bad_type(r, "render", "sphere_colors", what);
            for (c = cols->child; c; c = c->next, ++n) {
                const cJSON *x;
                if (!cJSON_IsArray(c) || cJSON_GetArraySize(c) != 3)
                    return bad_type(r, "render", "sphere_colors", what);
                for (x = c->child, k = 0; x; x = x->next, ++k) {
                    if (!cJSON_IsNumber(x) || !(x->valuedouble >= 0.0) ||
                        !(x->valuedouble <= FLT_MAX))
                        return bad_type(r, "render", "sphere_colors", what);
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
static rbft_status read_attribute(reader *r, const cJSON *o, rbft_desc *d)
{
    static const char *const keys[] = {"source", "colormap", "range", NULL};
    const char *src, *cm;
    double v[2];
    int present;
    rbft_status st;
    if (!cJSON_IsObject(o))
        return bad_type(r, "", "attribute", "an object");
    if ((st = check_keys(r, o, "attribute", keys)) ||
        (st = get_str(r, o, "attribute", "source", &src)) ||
        (st = get_str(r, o, "attribute", "colormap", &cm)) ||
        (st = get_vec(r, o, "attribute", "range", 2, v, &present)))
        return st;
    if (src) {
        if ((st = copy_str(r, "attribute", "source", src, d->color_by, sizeof d->color_by)))
            return st;
        rbft_set_add(&d->set, RBFT_SET_COLOR_BY);
    }
    if (cm) {
        if ((st = take_colormap(r, "attribute.colormap", cm, d->color_map, sizeof d->color_map)))
            return st;
        rbft_set_add(&d->set, RBFT_SET_COLOR_MAP);
    }
    if (present) {
        if (!((float)v[0] < (float)v[1]))
            return bad_type(r, "attribute", "range", "[lo, hi] with lo < hi");
        d->color_range[0] = (float)v[0];
        d->color_range[1] = (float)v[1];
        rbft_set_add(&d->set, RBFT_SET_COLOR_RANGE);
    }
    return RBFT_OK;
}

static rbft_status read_render(reader *r, const cJSON *o, rbft_desc *d)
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
        return bad_type(r, "", "render", "an object");
    if ((st = check_keys(r, o, "render", keys)) != RBFT_OK ||
        (st = get_params(r, o, d)) ||
        (st = get_str(r, o, "render", "isa", &isa)) ||
        (st = get_str(r, o, "render", "exp", &ex)) ||
        (st = get_str(r, o, "render", "kernel", &kn)))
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
    if ((st = get_vec(r, o, "render", "background", 4, bg, &present)) != RBFT_OK)
        return st;
    if (present) {
        for (c = 0; c < 4; ++c)
            p->background[c] = (float)bg[c];
        rbft_set_add(&d->set, RBFT_SET_BACKGROUND);
    }
    ref = member(o, "reference");
    if (ref) {
        if (!cJSON_IsBool(ref))
            return bad_type(r, "render", "reference", "true or false");
        d->reference = cJSON_IsTrue(ref) ? 1 : 0;
        rbft_set_add(&d->set, RBFT_SET_REFERENCE);
    }
    if ((st = read_render_features(r, o, d)) != RBFT_OK)
        return st;
    return rbft_check_param_items(d, 1, r->err); /* the library's ranges (lib/params.c) */
}

static rbft_status parse_in(const char *json, const char *base_dir, rbft_desc *d,
                            rbft_error *err);

rbft_status rbft_desc_parse(const char *json, rbft_desc *d, rbft_error *err)
{
    return parse_in(json, NULL, d, err);
}

static rbft_status parse_in(const char *json, const char *base_dir, rbft_desc *d,
                            rbft_error *err)
{
    static const char *const keys[] = {"version", "scene",  "camera", "classification",
                                       "transfer_functions", "attribute", "render",  "output",
                                       "trajectory", NULL};
    reader r;
    cJSON *root;
    const cJSON *it;
    rbft_status st = RBFT_OK;
    if (!json || !d)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "scene file: NULL argument");
    r.err = err;
    r.base_dir = base_dir;
    root = cJSON_Parse(json);
    if (!root) {
        const char *where = cJSON_GetErrorPtr();
        long line = 1;
        const char *c;
        for (c = json; where && c < where && *c; ++c)
            line += *c == '\n';
        return rbft_fail(err, RBFT_ERR_FORMAT, "scene file: invalid JSON near line %ld", line);
    }
    if (!cJSON_IsObject(root)) {
        st = rbft_fail(err, RBFT_ERR_FORMAT, "scene file: the top level must be an object");
        goto done;
    }
    if ((st = check_keys(&r, root, "", keys)) != RBFT_OK)
        goto done;
    if ((it = member(root, "version")) != NULL) {
        if (!cJSON_IsNumber(it) || it->valuedouble != RBFT_SCENE_FILE_VERSION) {
            st = rbft_fail(err, RBFT_ERR_FORMAT, "scene file: 'version' must be %d",
                           RBFT_SCENE_FILE_VERSION);
            goto done;
        }
    }
    if ((it = member(root, "scene")) && (st = read_scene(&r, it, d)) != RBFT_OK)
        goto done;
    if ((it = member(root, "camera")) && (st = read_camera(&r, it, d)) != RBFT_OK)
        goto done;
    if ((it = member(root, "classification")) &&
        (st = read_classification(&r, it, d)) != RBFT_OK)
        goto done;
    if ((it = member(root, "transfer_functions")) && (st = read_tfns(&r, it, d)) != RBFT_OK)
        goto done;
    if ((it = member(root, "attribute")) && (st = read_attribute(&r, it, d)) != RBFT_OK)
        goto done;
    if ((it = member(root, "render")) && (st = read_render(&r, it, d)) != RBFT_OK)
        goto done;
    if ((it = member(root, "trajectory")) && (st = read_trajectory(&r, it, d)) != RBFT_OK)
        goto done;
    if ((it = member(root, "output")) != NULL) {
        if (!cJSON_IsString(it) || !it->valuestring) {
            st = bad_type(&r, "", "output", "a string");
            goto done;
        }
        if (!it->valuestring[0]) /* "": no output named (what a viewer's scene file holds) */
            d->output[0] = '\0';
        else if ((st = take_path(&r, "output", it->valuestring, d->output, sizeof d->output)) !=
                 RBFT_OK)
            goto done;
        rbft_set_add(&d->set, RBFT_SET_OUTPUT);
    }
done:
    cJSON_Delete(root);
    return st;
}

rbft_status rbft_desc_read(const char *path, rbft_desc *d, rbft_error *err)
{
    FILE *f;
    char *text;
    long len;
    size_t got;
    rbft_status st;
    if (!path || !d)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "scene file: NULL argument");
    {
        rbf_io_error ioe;
        f = rbf_io_open_regular(path, &ioe); /* a FIFO or device refused, not waited on */
        if (!f)
            return rbft_fail(err, RBFT_ERR_IO, "cannot open scene file '%s': %s", path,
                             ioe.message);
    }
    if (fseek(f, 0, SEEK_END) != 0 || (len = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0 ||
        len > (64L << 20)) {
        fclose(f);
        return rbft_fail(err, RBFT_ERR_IO, "scene file '%s': cannot read (or larger than 64 MiB)",
                         path);
    }
    text = (char *)malloc((size_t)len + 1);
    if (!text) {
        fclose(f);
        return rbft_fail(err, RBFT_ERR_MEMORY, "scene file '%s': out of memory", path);
    }
    got = fread(text, 1, (size_t)len, f);
    fclose(f);
    if (got != (size_t)len) {
        free(text);
        return rbft_fail(err, RBFT_ERR_IO, "scene file '%s': read error", path);
    }
    text[len] = '\0';
    {
        char dir[RBFT_PATH_LEN];
        st = rbft_path_dirname(path, dir, sizeof dir) ? parse_in(text, dir, d, err)
                                                       : rbft_desc_parse(text, d, err);
    }
    free(text);
    if (st != RBFT_OK && err) {
        /* Prefix the path: "scene file 'x.json': unknown key ..." */
        char msg[2 * RBFT_ERROR_LEN];
        const char *rest = strncmp(err->message, "scene file: ", 12) == 0 ? err->message + 12
                                                                          : err->message;
        snprintf(msg, sizeof msg, "scene file '%s': %s", path, rest);
        memcpy(err->message, msg, RBFT_ERROR_LEN - 1);
        err->message[RBFT_ERROR_LEN - 1] = '\0';
    }
    return st;
}

/* ---------------------------------------------------------------- writing */
/* A JSON array of n numbers (NULL: out of memory). */
static cJSON *vec_item(const double *v, int n)
{
    cJSON *arr = cJSON_CreateArray();
    int i;
    for (i = 0; arr && i < n; ++i) {
        cJSON *x = cJSON_CreateNumber(v[i]);
        if (!x || !cJSON_AddItemToArray(arr, x)) {
            cJSON_Delete(x);
            cJSON_Delete(arr);
            return NULL;
        }
    }
    return arr;
}

static int add_vec(cJSON *obj, const char *key, const double *v, int n)
{
    cJSON *arr = vec_item(v, n);
    if (arr && cJSON_AddItemToObject(obj, key, arr))
        return 1;
    cJSON_Delete(arr);
    return 0;
}

static int add_fvec(cJSON *obj, const char *key, const float *v, int n)
{
    double d[4];
    int i;
    for (i = 0; i < n; ++i)
        d[i] = v[i];
    return add_vec(obj, key, d, n);
}

static int add_u64(cJSON *obj, const char *key, uint64_t v)
{
    if (v <= 9007199254740992ull)
        return cJSON_AddNumberToObject(obj, key, (double)v) != NULL;
    {
        char buf[32];
        snprintf(buf, sizeof buf, "%llu", (unsigned long long)v);
        return cJSON_AddStringToObject(obj, key, buf) != NULL;
    }
}

/* path as written into a scene file in base_dir (relative), or as is. */
static int add_path(cJSON *obj, const char *key, const char *path, const char *base_dir)
{
    char rel[RBFT_PATH_LEN];
    if (base_dir && path[0] && rbft_path_relative(path, base_dir, rel, sizeof rel))
        return cJSON_AddStringToObject(obj, key, rel) != NULL;
    return cJSON_AddStringToObject(obj, key, path) != NULL;
}

static int add_read(cJSON *scene, const rbft_desc *d, const char *base_dir)
{
    const rbf_read_options *r = &d->read;
    cJSON *o = cJSON_AddObjectToObject(scene, "read");
    return o && cJSON_AddStringToObject(o, "radius_mode", rbft_radius_mode_name(r->radius_mode)) &&
           add_path(o, "npy_values", d->npy_values, base_dir) &&
           add_path(o, "npy_radii", d->npy_radii, base_dir) &&
           add_path(o, "npy_fields", d->npy_fields, base_dir) &&
           add_path(o, "topology", d->topology, base_dir) &&
           cJSON_AddNumberToObject(o, "radius", r->radius) &&
           cJSON_AddNumberToObject(o, "radius_scale", r->radius_scale) &&
           cJSON_AddStringToObject(o, "radius_column", d->radius_column) &&
           cJSON_AddStringToObject(o, "value_mode", rbft_value_mode_name(r->value_mode)) &&
           cJSON_AddStringToObject(o, "value_column", d->value_column) &&
           cJSON_AddStringToObject(o, "select", d->select) &&
           cJSON_AddStringToObject(o, "field_mode", rbft_field_mode_name(r->field_mode)) &&
           cJSON_AddNumberToObject(o, "frame", r->frame) &&
           cJSON_AddNumberToObject(o, "part_type", r->hdf5_part_type) &&
           cJSON_AddBoolToObject(o, "unknown_element_ok", r->unknown_element_ok != 0) &&
           cJSON_AddBoolToObject(o, "keep_virtual_sites", r->keep_virtual_sites != 0);
}

static int add_classification(cJSON *root, const rbft_desc *d, const char *base_dir)
{
    cJSON *o = cJSON_AddObjectToObject(root, "classification");
    char cm[RBFT_PATH_LEN];
    double range[2];
    range[0] = d->range[0];
    range[1] = d->range[1];
    if (!base_dir || !map_colormap_paths(d->colormap, base_dir, 1, cm, sizeof cm))
        strcpy(cm, d->colormap);
    if (!o || !cJSON_AddStringToObject(o, "colormap", cm) || !add_vec(o, "range", range, 2))
        return 0;
    if (d->num_field_ranges > 0) {
        cJSON *fr = cJSON_AddArrayToObject(o, "field_ranges");
        int f;
        for (f = 0; fr && f < d->num_field_ranges && f < RBFT_MAX_FIELDS; ++f) {
            cJSON *pair;
            range[0] = d->field_ranges[f][0];
            range[1] = d->field_ranges[f][1];
            if (!(pair = vec_item(range, 2)))
                return 0;
            if (!cJSON_AddItemToArray(fr, pair)) {
                cJSON_Delete(pair);
                return 0;
            }
        }
        if (!fr)
            return 0;
    }
    return cJSON_AddBoolToObject(o, "log", d->log_scale != 0) &&
           cJSON_AddBoolToObject(o, "legend", d->legend != 0);
}

/* A field mask as the array of its field ids ([] = every field). */
static int add_fields(cJSON *obj, const char *key, uint64_t mask)
{
    cJSON *arr = cJSON_AddArrayToObject(obj, key);
    int m;
    if (!arr)
        return 0;
    for (m = 0; m < 64; ++m) {
        cJSON *x;
        if (!(mask >> m & 1))
            continue;
        x = cJSON_CreateNumber(m);
        if (!x || !cJSON_AddItemToArray(arr, x)) {
            cJSON_Delete(x);
            return 0;
        }
    }
    return 1;
}

static int add_render_features(cJSON *o, const rbft_desc *d)
{
    const rbf_render_params *p = &d->params;
    int ok = cJSON_AddStringToObject(o, "mode", d->projection_mode ? "projection" : "volume") &&
             cJSON_AddStringToObject(o, "projection_scale",
                                     d->projection_linear ? "linear" : "log") &&
             cJSON_AddBoolToObject(o, "lighting", p->lighting != 0) &&
             add_fvec(o, "light_dir", p->light_dir, 3) &&
             cJSON_AddNumberToObject(o, "ambient", p->ambient) &&
             cJSON_AddNumberToObject(o, "diffuse", p->diffuse) &&
             cJSON_AddNumberToObject(o, "specular", p->specular) &&
             cJSON_AddNumberToObject(o, "shininess", p->shininess) &&
             add_fields(o, "visible_fields", p->visible_fields) &&
             cJSON_AddNumberToObject(o, "sphere_scale", p->sphere_scale) &&
             add_fields(o, "sphere_fields", p->sphere_fields);
    cJSON *cols;
    int f;
    if (!ok)
        return 0;
    if (d->num_sphere_colors <= 0)
        return cJSON_AddNullToObject(o, "sphere_colors") != NULL;
    if (!(cols = cJSON_AddArrayToObject(o, "sphere_colors")))
        return 0;
    for (f = 0; f < d->num_sphere_colors && f < RBFT_MAX_FIELDS; ++f) {
        double rgb[3];
        cJSON *c;
        int k;
        for (k = 0; k < 3; ++k)
            rgb[k] = d->sphere_colors[f][k];
        if (!(c = vec_item(rgb, 3)) || !cJSON_AddItemToArray(cols, c)) {
            cJSON_Delete(c);
            return 0;
        }
    }
    return 1;
}

static int add_attribute(cJSON *root, const rbft_desc *d, const char *base_dir)
{
    cJSON *o = cJSON_AddObjectToObject(root, "attribute");
    char cm[RBFT_PATH_LEN];
    double range[2];
    if (!base_dir || !map_colormap_paths(d->color_map, base_dir, 1, cm, sizeof cm))
        strcpy(cm, d->color_map);
    range[0] = d->color_range[0];
    range[1] = d->color_range[1];
    return o && cJSON_AddStringToObject(o, "source", d->color_by) &&
           cJSON_AddStringToObject(o, "colormap", cm) &&
           (!rbft_set_has(d->set, RBFT_SET_COLOR_RANGE) || add_vec(o, "range", range, 2));
}

static cJSON *build_json(const rbft_desc *d, const char *base_dir)
{
    cJSON *root = cJSON_CreateObject(), *o, *tfs = NULL;
    const rbf_render_params *p = &d->params;
    int ok = root != NULL, f, i;
    if (!ok)
        return NULL;
    ok = ok && cJSON_AddNumberToObject(root, "version", RBFT_SCENE_FILE_VERSION);

    ok = ok && (o = cJSON_AddObjectToObject(root, "scene")) != NULL;
    if (ok && d->source == RBFT_SOURCE_GENERATOR) {
        ok = ok && cJSON_AddStringToObject(o, "generator", rbft_scene_name(d->generator));
        ok = ok && add_u64(o, "n", d->n) && add_u64(o, "seed", d->seed);
    } else if (ok) {
        ok = ok && add_path(o, "file", d->file, base_dir);
        ok = ok && cJSON_AddStringToObject(o, "format", d->format);
        ok = ok && add_read(o, d, base_dir);
    }
    if (ok && rbft_set_has(d->set, RBFT_SET_BVH_QUALITY))
        ok = cJSON_AddStringToObject(o, "bvh_quality", rbft_bvh_quality_name(d->bvh_quality)) !=
             NULL;
    if (ok && rbft_set_has(d->set, RBFT_SET_LEAF_SIZE))
        ok = cJSON_AddNumberToObject(o, "leaf_size", d->leaf_size) != NULL;

    ok = ok && (o = cJSON_AddObjectToObject(root, "camera")) != NULL;
    ok = ok && cJSON_AddStringToObject(o, "projection", rbft_projection_name(d->camera.projection));
    ok = ok && add_vec(o, "eye", d->camera.eye, 3) && add_vec(o, "look_at", d->camera.look_at, 3) &&
         add_vec(o, "up", d->camera.up, 3);
    ok = ok && cJSON_AddNumberToObject(o, "fovy", d->camera.fovy_degrees);
    ok = ok && cJSON_AddNumberToObject(o, "height", d->camera.height);

    ok = ok && add_classification(root, d, base_dir);
    if (d->tfns.count > 0) /* an empty list would not read back (1 to 16): omit it */
        ok = ok && (tfs = cJSON_AddArrayToObject(root, "transfer_functions")) != NULL;
    for (f = 0; ok && f < d->tfns.count; ++f) {
        cJSON *tf = cJSON_CreateObject(), *pts;
        ok = tf && cJSON_AddItemToArray(tfs, tf);
        if (!ok) {
            cJSON_Delete(tf);
            break;
        }
        ok = (pts = cJSON_AddArrayToObject(tf, "points")) != NULL;
        for (i = 0; ok && i < d->tfns.num_points[f]; ++i) {
            const rbf_tfn_point *pt = &d->tfns.points[f][i];
            cJSON *po = cJSON_CreateObject();
            ok = po && cJSON_AddItemToArray(pts, po);
            if (!ok) {
                cJSON_Delete(po);
                break;
            }
            ok = cJSON_AddNumberToObject(po, "x", pt->x) && add_fvec(po, "rgba", pt->rgba, 4);
        }
    }

    ok = ok && (o = cJSON_AddObjectToObject(root, "render")) != NULL;
    ok = ok && cJSON_AddNumberToObject(o, "width", p->width) &&
         cJSON_AddNumberToObject(o, "height", p->height) &&
         cJSON_AddNumberToObject(o, "dt", p->dt) && cJSON_AddNumberToObject(o, "sigma", p->sigma) &&
         cJSON_AddNumberToObject(o, "kappa", p->kappa) &&
         cJSON_AddNumberToObject(o, "opacity_scale", p->opacity_scale) &&
         cJSON_AddNumberToObject(o, "alpha_ext", p->alpha_ext) &&
         cJSON_AddNumberToObject(o, "buffer_len", p->buffer_len) &&
         cJSON_AddNumberToObject(o, "tile_size", p->tile_size) &&
         cJSON_AddNumberToObject(o, "threads", p->threads) &&
         cJSON_AddStringToObject(o, "isa", rbf_isa_name(p->isa)) &&
         cJSON_AddStringToObject(o, "exp", rbft_exp_mode_name(p->exp_mode)) &&
         cJSON_AddStringToObject(o, "kernel", rbf_kernel_name(p->kernel)) &&
         cJSON_AddNumberToObject(o, "target_error", p->target_error) &&
         cJSON_AddNumberToObject(o, "adaptive_steps", p->adaptive_steps) &&
         cJSON_AddNumberToObject(o, "amplitude_tolerance", p->amplitude_tolerance) &&
         add_fvec(o, "background", p->background, 4) &&
         cJSON_AddBoolToObject(o, "reference", d->reference != 0);
    ok = ok && add_render_features(o, d);
    ok = ok && add_attribute(root, d, base_dir);
    ok = ok && add_path(root, "output", d->output, base_dir);
    if (ok && d->all_frames) { /* the frames rendered, and the movie made of them */
        cJSON *t = cJSON_AddObjectToObject(root, "trajectory");
        ok = t && cJSON_AddNumberToObject(t, "first", d->frame_first) &&
             (d->frame_last == UINT32_MAX || cJSON_AddNumberToObject(t, "last", d->frame_last)) &&
             add_path(t, "mp4", d->mp4, base_dir) && cJSON_AddNumberToObject(t, "fps", d->fps);
    }
    if (!ok) {
        cJSON_Delete(root);
        return NULL;
    }
    return root;
}

static rbft_status to_json_in(const rbft_desc *d, const char *base_dir, char **json,
                             rbft_error *err);
rbft_status rbft_desc_to_json(const rbft_desc *d, char **json, rbft_error *err)
{
    return to_json_in(d, NULL, json, err);
}

static rbft_status to_json_in(const rbft_desc *d, const char *base_dir, char **json,
                             rbft_error *err)
{
    cJSON *root;
    if (!d || !json)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "scene file: NULL argument");
    *json = NULL;
    root = build_json(d, base_dir);
    if (root) {
        *json = cJSON_Print(root);
        cJSON_Delete(root);
    }
    if (!*json)
        return rbft_fail(err, RBFT_ERR_MEMORY, "scene file: out of memory");
    return RBFT_OK;
}

rbft_status rbft_desc_write(const char *path, const rbft_desc *d, rbft_error *err)
{
    char *json = NULL;
    int ok;
    rbft_status st;
    if (!path)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "scene file: NULL path");
    {
        char dir[RBFT_PATH_LEN];
        st = rbft_path_dirname(path, dir, sizeof dir) ? to_json_in(d, dir, &json, err)
                                                       : rbft_desc_to_json(d, &json, err);
    }
    if (st != RBFT_OK)
        return st;
    {
        /* all or nothing (commit_file.h): a failed or killed write keeps the old file */
        rbf_commit c;
        ok = rbf_commit_begin(&c, "scene file", path) == 0;
        if (ok) {
            rbf_commit_write(&c, json, strlen(json));
            rbf_commit_write(&c, "\n", 1);
            ok = rbf_commit_finish(&c) == 0; /* the writes' failures are reported here */
        }
        cJSON_free(json);
        if (!ok)
            return rbft_fail(err, RBFT_ERR_IO, "%s", c.message);
    }
    return RBFT_OK;
}
