/* Reading a JSON scene file into a render description (scene_file.h; schema in
 * docs/tools.md): the document, and its scene (source and read options),
 * camera, transfer functions and trajectory; the render, classification and
 * attribute sections are scene_file_read_render.c's. */
#include "scene_file_reader.h"

#include "particle_file.h"
#include "paths.h"
#include "rbfvol_io.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A mode name through from_name (one of the rbft_*_mode_from_name). */
#define GET_MODE(KEY, FROM_NAME, FIELD, BIT, EXPECTED)                                       \
    do {                                                                                     \
        const char *v_;                                                                      \
        if ((st = rbft_sf_get_str(r, o, "scene.read", KEY, &v_)) != RBFT_OK)                 \
            return st;                                                                       \
        if (v_) {                                                                            \
            if (!FROM_NAME(v_, &d->read.FIELD))                                              \
                return rbft_sf_bad_type(r, "scene.read", KEY, EXPECTED);                     \
            rbft_set_add(&d->set, BIT);                                                      \
        }                                                                                    \
    } while (0)

/* scene.read.replicate: [NA, NB, NC], whole numbers 1 .. 1000 (--replicate's). */
static rbft_status read_replicate(rbft_sf_reader *r, const cJSON *o, rbft_desc *d, rbft_set *set)
{
    double v[3];
    int present = 0, k;
    rbft_status st = rbft_sf_get_vec(r, o, "scene.read", "replicate", 3, v, &present);
    if (st != RBFT_OK || !present)
        return st;
    for (k = 0; k < 3; k++)
        if (!(v[k] >= 1.0 && v[k] <= 1000.0) || v[k] != (double)(unsigned)v[k])
            return rbft_sf_bad_type(r, "scene.read", "replicate",
                                    "[NA, NB, NC], three whole numbers from 1 to 1000");
    for (k = 0; k < 3; k++)
        d->read.replicate[k] = (unsigned)v[k];
    rbft_set_add(set, RBFT_SET_REPLICATE);
    return RBFT_OK;
}

/* scene.read: how the file is read (rbfvol_io options). */
static rbft_status read_read(rbft_sf_reader *r, const cJSON *o, rbft_desc *d)
{
    static const char *const keys[] = {"radius_mode", "radius",     "radius_scale",
                                       "radius_column", "value_mode", "value_column",
                                       "field_mode",  "frame",      "part_type",
                                       "unknown_element_ok", "npy_values", "npy_radii",
                                       "npy_fields", "select", "keep_virtual_sites",
                                       "topology", "wrap", "replicate", NULL};
    const char *col;
    const cJSON *flag;
    uint64_t frame = 0;
    rbft_set set = rbft_set_none();
    rbft_status st;
    if (!cJSON_IsObject(o))
        return rbft_sf_bad_type(r, "scene", "read", "an object");
    if ((st = rbft_sf_check_keys(r, o, "scene.read", keys)) != RBFT_OK)
        return st;
    GET_MODE("radius_mode", rbft_radius_mode_from_name, radius_mode, RBFT_SET_RADIUS_MODE,
             "one of auto, covalent, vdw, constant, column, smoothing");
    GET_MODE("value_mode", rbft_value_mode_from_name, value_mode, RBFT_SET_VALUE_MODE,
             "one of constant, column, mass, density, mass-density");
    GET_MODE("field_mode", rbft_field_mode_from_name, field_mode, RBFT_SET_FIELD_MODE,
             "one of one, element, type");
    if ((st = rbft_sf_get_float(r, o, "scene.read", "radius", &d->read.radius, RBFT_SET_RADIUS,
                                &set)) ||
        (st = rbft_sf_get_float(r, o, "scene.read", "radius_scale", &d->read.radius_scale,
                                RBFT_SET_RADIUS_SCALE, &set)) ||
        (st = rbft_sf_get_u64(r, o, "scene.read", "frame", 0, 4294967295u, &frame, RBFT_SET_FRAME,
                              &set)) ||
        (st = rbft_sf_get_int(r, o, "scene.read", "part_type", 0, 99, &d->read.hdf5_part_type,
                              RBFT_SET_PART_TYPE, &set)))
        return st;
    if (rbft_set_has(set, RBFT_SET_FRAME))
        d->read.frame = (unsigned)frame;
    if ((st = rbft_sf_get_str(r, o, "scene.read", "radius_column", &col)) != RBFT_OK)
        return st;
    if (col) {
        if ((st = rbft_sf_copy_str(r, "scene.read", "radius_column", col, d->radius_column,
                                   sizeof d->radius_column)) != RBFT_OK)
            return st;
        rbft_set_add(&set, RBFT_SET_RADIUS_COLUMN);
    }
    if ((st = rbft_sf_get_str(r, o, "scene.read", "select", &col)) != RBFT_OK)
        return st;
    if (col) { /* "" selects every atom; the text is checked when the file is read */
        if ((st = rbft_sf_copy_str(r, "scene.read", "select", col, d->select, sizeof d->select)) !=
            RBFT_OK)
            return st;
        rbft_set_add(&set, RBFT_SET_SELECT);
    }
    if ((st = rbft_sf_get_str(r, o, "scene.read", "value_column", &col)) != RBFT_OK)
        return st;
    if (col) {
        if ((st = rbft_sf_copy_str(r, "scene.read", "value_column", col, d->value_column,
                                   sizeof d->value_column)) != RBFT_OK)
            return st;
        rbft_set_add(&set, RBFT_SET_VALUE_COLUMN);
    }
    if ((st = rbft_sf_get_str(r, o, "scene.read", "topology", &col)) != RBFT_OK)
        return st;
    if (col) { /* relative to the scene file; "" is none */
        d->topology[0] = '\0';
        if (col[0] && (st = rbft_sf_take_path(r, "scene.read.topology", col, d->topology,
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
            if ((st = rbft_sf_get_str(r, o, "scene.read", npy_keys[k], &col)) != RBFT_OK)
                return st;
            if (!col)
                continue;
            snprintf(key, sizeof key, "scene.read.%s", npy_keys[k]);
            if (col[0] && (st = rbft_sf_take_path(r, key, col, dst[k], RBFT_PATH_LEN)) != RBFT_OK)
                return st;
            if (!col[0])
                dst[k][0] = '\0';
            rbft_set_add(&set, RBFT_SET_NPY);
        }
    }
    flag = rbft_sf_member(o, "unknown_element_ok");
    if (flag) {
        if (!cJSON_IsBool(flag))
            return rbft_sf_bad_type(r, "scene.read", "unknown_element_ok", "true or false");
        d->read.unknown_element_ok = cJSON_IsTrue(flag) ? 1 : 0;
        rbft_set_add(&set, RBFT_SET_UNKNOWN_OK);
    }
    flag = rbft_sf_member(o, "keep_virtual_sites");
    if (flag) {
        if (!cJSON_IsBool(flag))
            return rbft_sf_bad_type(r, "scene.read", "keep_virtual_sites", "true or false");
        d->read.keep_virtual_sites = cJSON_IsTrue(flag) ? 1 : 0;
        rbft_set_add(&set, RBFT_SET_KEEP_VIRTUAL);
    }
    if ((st = rbft_sf_get_bool(r, o, "scene.read", "wrap", &d->read.wrap, RBFT_SET_WRAP,
                               &set)) != RBFT_OK ||
        (st = read_replicate(r, o, d, &set)) != RBFT_OK)
        return st;
    d->set = rbft_set_union(d->set, set);
    return RBFT_OK;
}
#undef GET_MODE

/* trajectory: every frame from first to last (absent: to the end) to numbered
 * images, and the MP4 made of them. */
static rbft_status read_trajectory(rbft_sf_reader *r, const cJSON *o, rbft_desc *d)
{
    static const char *const keys[] = {"first", "last", "mp4", "fps", NULL};
    uint64_t first = 0, last = UINT32_MAX;
    rbft_set s = rbft_set_none(); /* fps is kept; first and last are the trajectory item */
    const char *mp4;
    rbft_status st;
    if (!cJSON_IsObject(o))
        return rbft_sf_bad_type(r, "", "trajectory", "an object");
    if ((st = rbft_sf_check_keys(r, o, "trajectory", keys)) != RBFT_OK ||
        (st = rbft_sf_get_u64(r, o, "trajectory", "first", 0, 4294967294u, &first,
                              RBFT_SET_TRAJECTORY, &s)) ||
        (st = rbft_sf_get_u64(r, o, "trajectory", "last", 0, 4294967294u, &last,
                              RBFT_SET_TRAJECTORY, &s)) ||
        (st = rbft_sf_get_int(r, o, "trajectory", "fps", 1, 240, &d->fps, RBFT_SET_FPS, &s)) ||
        (st = rbft_sf_get_str(r, o, "trajectory", "mp4", &mp4)) != RBFT_OK)
        return st;
    if (last < first)
        return rbft_sf_bad_type(r, "trajectory", "last", "a frame at or after 'first'");
    d->all_frames = 1;
    d->frame_first = (uint32_t)first;
    d->frame_last = (uint32_t)last;
    rbft_set_add(&d->set, RBFT_SET_TRAJECTORY);
    if (mp4 && mp4[0] &&
        (st = rbft_sf_take_path(r, "trajectory.mp4", mp4, d->mp4, sizeof d->mp4)) != RBFT_OK)
        return st;
    if (mp4)
        rbft_set_add(&d->set, RBFT_SET_MP4);
    if (rbft_set_has(s, RBFT_SET_FPS))
        rbft_set_add(&d->set, RBFT_SET_FPS);
    return RBFT_OK;
}

static rbft_status read_scene(rbft_sf_reader *r, const cJSON *o, rbft_desc *d)
{
    static const char *const keys[] = {"generator",   "n",         "seed", "file", "format",
                                       "bvh_quality", "leaf_size", "read", NULL};
    const char *gen, *file, *fmt, *q;
    rbft_status st;
    if (!cJSON_IsObject(o))
        return rbft_sf_bad_type(r, "", "scene", "an object");
    if ((st = rbft_sf_check_keys(r, o, "scene", keys)) != RBFT_OK ||
        (st = rbft_sf_get_str(r, o, "scene", "generator", &gen)) != RBFT_OK ||
        (st = rbft_sf_get_str(r, o, "scene", "file", &file)) != RBFT_OK ||
        (st = rbft_sf_get_str(r, o, "scene", "format", &fmt)) != RBFT_OK ||
        (st = rbft_sf_get_str(r, o, "scene", "bvh_quality", &q)) != RBFT_OK)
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
        if ((st = rbft_sf_take_path(r, "scene.file", file, d->file, sizeof d->file)) != RBFT_OK)
            return st;
        d->source = RBFT_SOURCE_FILE;
        rbft_set_add(&d->set, RBFT_SET_SOURCE);
    }
    if (fmt) {
        if ((st = rbft_sf_copy_str(r, "scene", "format", fmt, d->format, sizeof d->format)) !=
            RBFT_OK)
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
    if ((st = rbft_sf_get_u64(r, o, "scene", "n", 1, RBFT_MAX_PARTICLES, &d->n, RBFT_SET_N,
                              &d->set)) != RBFT_OK ||
        (st = rbft_sf_get_u64(r, o, "scene", "seed", 0, UINT64_MAX, &d->seed, RBFT_SET_SEED,
                              &d->set)) != RBFT_OK ||
        (st = rbft_sf_get_int(r, o, "scene", "leaf_size", rbf_param_find("leaf_size")->min,
                              rbf_param_find("leaf_size")->max, &d->leaf_size, RBFT_SET_LEAF_SIZE,
                              &d->set)) != RBFT_OK)
        return st;
    if (rbft_sf_member(o, "read"))
        return read_read(r, rbft_sf_member(o, "read"), d);
    return RBFT_OK;
}

static rbft_status read_camera(rbft_sf_reader *r, const cJSON *o, rbft_desc *d)
{
    static const char *const keys[] = {"projection", "eye",  "look_at", "up",
                                       "fovy",       "height", NULL};
    const char *proj;
    double v[3] = {0.0, 0.0, 0.0}, x = 0.0;
    int present, a;
    rbft_status st;
    if (!cJSON_IsObject(o))
        return rbft_sf_bad_type(r, "", "camera", "an object");
    if ((st = rbft_sf_check_keys(r, o, "camera", keys)) != RBFT_OK ||
        (st = rbft_sf_get_str(r, o, "camera", "projection", &proj)) != RBFT_OK)
        return st;
    if (proj) {
        rbft_error e;
        if (rbft_projection_from_name(proj, &d->camera.projection, &e) != RBFT_OK)
            return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: 'camera.projection': %s",
                             e.message);
        rbft_set_add(&d->set, RBFT_SET_PROJECTION);
    }
    if ((st = rbft_sf_get_vec(r, o, "camera", "eye", 3, v, &present)) != RBFT_OK)
        return st;
    if (present) {
        for (a = 0; a < 3; ++a)
            d->camera.eye[a] = v[a];
        rbft_set_add(&d->set, RBFT_SET_EYE);
    }
    if ((st = rbft_sf_get_vec(r, o, "camera", "look_at", 3, v, &present)) != RBFT_OK)
        return st;
    if (present) {
        for (a = 0; a < 3; ++a)
            d->camera.look_at[a] = v[a];
        rbft_set_add(&d->set, RBFT_SET_LOOK_AT);
    }
    if ((st = rbft_sf_get_vec(r, o, "camera", "up", 3, v, &present)) != RBFT_OK)
        return st;
    if (present) {
        for (a = 0; a < 3; ++a)
            d->camera.up[a] = v[a];
        rbft_set_add(&d->set, RBFT_SET_UP);
    }
    if ((st = rbft_sf_get_num(r, o, "camera", "fovy", &x, &present)) != RBFT_OK)
        return st;
    if (present) {
        d->camera.fovy_degrees = x;
        rbft_set_add(&d->set, RBFT_SET_FOVY);
    }
    if ((st = rbft_sf_get_num(r, o, "camera", "height", &x, &present)) != RBFT_OK)
        return st;
    if (present) {
        d->camera.height = x;
        rbft_set_add(&d->set, RBFT_SET_ORTHO_HEIGHT);
    }
    return RBFT_OK;
}

static rbft_status read_tfns(rbft_sf_reader *r, const cJSON *arr, rbft_desc *d)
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
        if ((st = rbft_sf_check_keys(r, tf, sec, tf_keys)) != RBFT_OK)
            return st;
        pts = rbft_sf_member(tf, "points");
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
            if ((st = rbft_sf_check_keys(r, pt, psec, pt_keys)) != RBFT_OK ||
                (st = rbft_sf_get_num(r, pt, psec, "x", &x, &present)) != RBFT_OK)
                return st;
            if (!present)
                return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: '%s.x' is missing", psec);
            if ((st = rbft_sf_get_vec(r, pt, psec, "rgba", 4, rgba, &present)) != RBFT_OK)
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

static rbft_status parse_in(const char *json, const char *base_dir, rbft_desc *d,
                            rbft_error *err); rbft_status rbft_desc_parse(const char *json,
                            rbft_desc *d, rbft_error *err)
{
    return parse_in(json, NULL, d, err);
}

static rbft_status parse_in(const char *json, const char *base_dir, rbft_desc *d, rbft_error *err)
{
    static const char *const keys[] = {"version", "scene",  "camera", "classification",
                                       "transfer_functions", "attribute", "render",  "output",
                                       "trajectory", NULL};
    rbft_sf_reader r;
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
    if ((st = rbft_sf_check_keys(&r, root, "", keys)) != RBFT_OK)
        goto done;
    if ((it = rbft_sf_member(root, "version")) != NULL) {
        if (!cJSON_IsNumber(it) || it->valuedouble != RBFT_SCENE_FILE_VERSION) {
            st = rbft_fail(err, RBFT_ERR_FORMAT, "scene file: 'version' must be %d",
                           RBFT_SCENE_FILE_VERSION);
            goto done;
        }
    }
    if ((it = rbft_sf_member(root, "scene")) && (st = read_scene(&r, it, d)) != RBFT_OK)
        goto done;
    if ((it = rbft_sf_member(root, "camera")) && (st = read_camera(&r, it, d)) != RBFT_OK)
        goto done;
    if ((it = rbft_sf_member(root, "classification")) &&
        (st = rbft_sf_read_classification(&r, it, d)) != RBFT_OK)
        goto done;
    if ((it = rbft_sf_member(root, "transfer_functions")) && (st = read_tfns(&r, it, d)) != RBFT_OK)
        goto done;
    if ((it = rbft_sf_member(root, "attribute")) &&
        (st = rbft_sf_read_attribute(&r, it, d)) != RBFT_OK)
        goto done;
    if ((it = rbft_sf_member(root, "render")) && (st = rbft_sf_read_render(&r, it, d)) != RBFT_OK)
        goto done;
    if ((it = rbft_sf_member(root, "trajectory")) && (st = read_trajectory(&r, it, d)) != RBFT_OK)
        goto done;
    if ((it = rbft_sf_member(root, "output")) != NULL) {
        if (!cJSON_IsString(it) || !it->valuestring) {
            st = rbft_sf_bad_type(&r, "", "output", "a string");
            goto done;
        }
        if (!it->valuestring[0]) /* "": no output named (what a viewer's scene file holds) */
            d->output[0] = '\0';
        else if ((st = rbft_sf_take_path(&r, "output", it->valuestring, d->output,
                                         sizeof d->output)) != RBFT_OK)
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
