/* Writing a render description as a JSON scene file (scene_file.h; schema in
 * docs/tools.md): every item, paths relative to the scene file's directory. */
#include "scene_file.h"

#include "commit_file.h"
#include "particle_file.h"
#include "attribute_scale.h"
#include "paths.h"

#include <cJSON.h>

#include <stdio.h>
#include <string.h>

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

/* wrap and replicate (1 for a count of 0: no images) */
static int add_periodic(cJSON *o, const rbf_read_options *r)
{
    cJSON *rep;
    int k;
    if (!cJSON_AddBoolToObject(o, "wrap", r->wrap != 0) ||
        !(rep = cJSON_AddArrayToObject(o, "replicate")))
        return 0;
    for (k = 0; k < 3; k++) {
        cJSON *n = cJSON_CreateNumber(r->replicate[k] ? r->replicate[k] : 1);
        if (!n)
            return 0;
        cJSON_AddItemToArray(rep, n);
    }
    return 1;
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
           cJSON_AddBoolToObject(o, "keep_virtual_sites", r->keep_virtual_sites != 0) &&
           add_periodic(o, r);
}

static int add_classification(cJSON *root, const rbft_desc *d, const char *base_dir)
{
    cJSON *o = cJSON_AddObjectToObject(root, "classification");
    char cm[RBFT_PATH_LEN];
    double range[2];
    range[0] = d->range[0];
    range[1] = d->range[1];
    if (!base_dir || !rbft_path_map_colormaps(d->colormap, base_dir, 1, cm, sizeof cm))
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
    if (!base_dir || !rbft_path_map_colormaps(d->color_map, base_dir, 1, cm, sizeof cm))
        strcpy(cm, d->color_map);
    range[0] = d->color_range[0];
    range[1] = d->color_range[1];
    return o && cJSON_AddStringToObject(o, "source", d->color_by) &&
           cJSON_AddStringToObject(o, "colormap", cm) &&
           (!rbft_set_has(d->set, RBFT_SET_COLOR_RANGE) || add_vec(o, "range", range, 2)) &&
           (d->color_scale == RBFT_SCALE_LINEAR ||
            cJSON_AddStringToObject(o, "scale", rbft_scale_name(d->color_scale))) &&
           (!rbft_set_has(d->set, RBFT_SET_COLOR_LINTHRESH) ||
            cJSON_AddNumberToObject(o, "linthresh", (double)d->color_linthresh));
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
