/* Colour maps as rbf_tfn control points: built-ins (matplotlib's viridis,
 * inferno, heat, grey as tables; the ramps cool, rainbow, diverging) and
 * ParaView's colour-map JSON (File > Export of the colour map editor):
 *   [{"Name": "...", "RGBPoints": [x, r, g, b, ...], "Points": [x, a, mid, sharp, ...]}]
 * Midpoint/sharpness are ignored (opacity is linear between points). Both are
 * sRGB tables; the points they give are linear (rbf_srgb_to_linear). */
#include "io_internal.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "colormap_tables.h"

#define IO_MAX_JSON (16u << 20)


void rbf_colormap_free(rbf_colormap *map)
{
    if (!map)
        return;
    free(map->points);
    memset(map, 0, sizeof *map);
}

rbf_tfn rbf_colormap_tfn(const rbf_colormap *map)
{
    rbf_tfn t;
    t.points = map ? map->points : NULL;
    t.num_points = map ? map->num_points : 0;
    return t;
}

static rbf_status alloc_points(rbf_colormap *out, int n, rbf_io_error *err)
{
    out->points = (rbf_tfn_point *)calloc((size_t)n, sizeof(rbf_tfn_point));
    if (!out->points)
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
    out->num_points = n;
    return RBF_OK;
}

/* The ramps given by a few sRGB colours, evenly spaced (after a transparent
 * black point if from_black). "diverging" is Moreland's cool-warm (blue, grey,
 * red) for signed fields. */
typedef struct ramp {
    const char *name;
    int n;
    int from_black;
    float rgb[5][3];
} ramp;

static const ramp ramps[] = {
    {"cool", 2, 1, {{0.0f, 1.0f, 1.0f}, {1.0f, 0.0f, 1.0f}}},
    {"rainbow", 5, 1,
     {{0.1f, 0.2f, 1.0f}, {0.0f, 0.9f, 1.0f}, {0.2f, 1.0f, 0.2f}, {1.0f, 0.9f, 0.0f},
      {1.0f, 0.15f, 0.05f}}},
    {"diverging", 5, 0,
     {{0.230f, 0.299f, 0.754f}, {0.552f, 0.690f, 0.996f}, {0.866f, 0.866f, 0.866f},
      {0.956f, 0.604f, 0.486f}, {0.706f, 0.016f, 0.150f}}},
};
#define RAMP_SAMPLES 33

/* Other spellings of the built-in names (matplotlib's, ParaView's). */
static const struct {
    const char *alias, *name;
} aliases[] = {{"hot", "heat"}, {"gray", "grey"}, {"coolwarm", "diverging"}};

const char *rbf_colormap_names(void)
{
    return "viridis, inferno, heat, grey, cool, rainbow, diverging";
}

/* A ramp sampled at RAMP_SAMPLES points: its sRGB colours interpolated in sRGB,
 * as their authors meant, each sample decoded to linear light, where the
 * renderer interpolates on. */
static rbf_status ramp_points(const ramp *rp, float v0, float v1, float a0, float a1,
                              rbf_colormap *out, rbf_io_error *err)
{
    int i, c, k = rp->from_black, n = rp->n + k;
    rbf_status st;
    if ((st = alloc_points(out, RAMP_SAMPLES, err)) != RBF_OK)
        return st;
    for (i = 0; i < RAMP_SAMPLES; ++i) {
        float t = (float)i / (float)(RAMP_SAMPLES - 1), at = t * (float)(n - 1), f;
        int j = (int)at < n - 1 ? (int)at : n - 2;
        f = at - (float)j;
        out->points[i].x = i == RAMP_SAMPLES - 1 ? v1 : v0 + t * (v1 - v0);
        for (c = 0; c < 3; ++c) {
            float a = j - k < 0 ? 0.0f : rp->rgb[j - k][c], b = rp->rgb[j + 1 - k][c];
            out->points[i].rgba[c] = rbf_srgb_to_linear(a + f * (b - a));
        }
        out->points[i].rgba[3] = a0 + t * (a1 - a0);
    }
    return RBF_OK;
}

static int range_ok(float v0, float v1, float a0, float a1)
{
    return isfinite(v0) && isfinite(v1) && v0 < v1 && isfinite(a0) && isfinite(a1) &&
           a0 >= 0 && a1 >= 0;
}

static rbf_status do_colormap_builtin(const char *name, float v0, float v1, float a0, float a1,
                                      rbf_colormap *out, rbf_io_error *err)
{
    rbf_io_error scratch;
    const float(*rows)[4];
    int n, i, c;
    rbf_status st;
    if (!err)
        err = &scratch;
    io_error_reset(err, "colormap");
    if (!name || !out)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL", name ? "out" : "name");
    memset(out, 0, sizeof *out);
    if (!range_ok(v0, v1, a0, a1))
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0,
                       "need v0 < v1 and finite opacities >= 0");
    snprintf(out->name, sizeof out->name, "%s", name);
    for (i = 0; i < (int)(sizeof aliases / sizeof aliases[0]); i++)
        if (io_streq_nocase(name, aliases[i].alias))
            name = aliases[i].name;
    for (i = 0; i < (int)(sizeof ramps / sizeof ramps[0]); i++)
        if (io_streq_nocase(name, ramps[i].name))
            return ramp_points(&ramps[i], v0, v1, a0, a1, out, err);
    if (io_streq_nocase(name, "viridis")) { rows = rbf_cmap_viridis; n = RBF_CMAP_VIRIDIS_POINTS; }
    else if (io_streq_nocase(name, "inferno")) { rows = rbf_cmap_inferno; n = RBF_CMAP_INFERNO_POINTS; }
    else if (io_streq_nocase(name, "heat")) { rows = rbf_cmap_heat; n = RBF_CMAP_HEAT_POINTS; }
    else if (io_streq_nocase(name, "grey")) { rows = rbf_cmap_grey; n = RBF_CMAP_GREY_POINTS; }
    else
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "unknown colour map '%.32s' (%s)", name,
                       rbf_colormap_names());
    if ((st = alloc_points(out, n, err)) != RBF_OK)
        return st;
    for (i = 0; i < n; i++) {
        float t = rows[i][0];
        out->points[i].x = v0 + t * (v1 - v0);
        for (c = 0; c < 3; c++)
            out->points[i].rgba[c] = rbf_srgb_to_linear(rows[i][c + 1]);
        out->points[i].rgba[3] = a0 + t * (a1 - a0);
    }
    out->points[n - 1].x = v1; /* exact end despite rounding */
    return RBF_OK;
}

/* Flattens a JSON number array with a multiple of `stride` entries. */
static rbf_status number_array(const cJSON *arr, int stride, const char *what, float **vals,
                               int *count, rbf_io_error *err)
{
    int n = cJSON_GetArraySize(arr), i = 0;
    const cJSON *it;
    if (!cJSON_IsArray(arr) || n < 2 * stride || n % stride != 0)
        return io_fail(err, RBF_ERR_BAD_TRANSFER_FUNCTION, 0,
                       "%s must hold at least 2 groups of %d numbers", what, stride);
    if (!(*vals = (float *)malloc((size_t)n * sizeof(float))))
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
    cJSON_ArrayForEach(it, arr) {
        /* finite as a float too: 1e60 would become inf and break the ordering */
        if (!cJSON_IsNumber(it) || !isfinite((float)it->valuedouble)) {
            free(*vals);
            *vals = NULL;
            return io_fail(err, RBF_ERR_BAD_TRANSFER_FUNCTION, 0,
                           "%s entry %d is not a finite number", what, i);
        }
        (*vals)[i++] = (float)it->valuedouble;
    }
    /* x must not decrease (checked on the values as written); equal x (a step,
     * or several points at one x) are nudged up one ulp each so x strictly increases. */
    {
        float prev_written = (*vals)[0];
        for (i = stride; i < n; i += stride) {
            float written = (*vals)[i];
            if (written < prev_written) {
                free(*vals);
                *vals = NULL;
                return io_fail(err, RBF_ERR_BAD_TRANSFER_FUNCTION, 0,
                               "%s x values decrease at entry %d (%g after %g)", what, i,
                               (double)written, (double)prev_written);
            }
            prev_written = written;
            if (!((*vals)[i] > (*vals)[i - stride]))
                (*vals)[i] = nextafterf((*vals)[i - stride], INFINITY);
        }
    }
    if (!isfinite((*vals)[n - stride] - (*vals)[0])) {
        free(*vals);
        *vals = NULL;
        return io_fail(err, RBF_ERR_BAD_TRANSFER_FUNCTION, 0, "%s x range is too wide", what);
    }
    *count = n / stride;
    return RBF_OK;
}

/* Linear interpolation of channel c (offset in a group of `stride`) at x. The
 * caller asks for increasing x, so *cursor (the last segment used) only moves
 * forward: a whole map costs O(points), not O(points^2). */
static float interp(const float *v, int count, int stride, int c, float x, int *cursor)
{
    int i = *cursor < 1 ? 1 : *cursor;
    if (x <= v[0])
        return v[c];
    while (i < count && x > v[i * stride])
        i++;
    *cursor = i;
    if (i >= count)
        return v[(count - 1) * stride + c];
    {
        const float *a = v + (i - 1) * stride, *b = v + i * stride;
        return a[c] + (b[c] - a[c]) * (x - a[0]) / (b[0] - a[0]);
    }
}

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

static rbf_status build(const float *rgb, int nrgb, const float *op, int nop, float v0, float v1,
                        float a0, float a1, rbf_colormap *out, rbf_io_error *err)
{
    float *xs = (float *)malloc((size_t)(nrgb + nop) * sizeof(float));
    float lo = rgb[0], hi = rgb[(nrgb - 1) * 4];
    int n = 0, i, rgb_cursor = 1, op_cursor = 1;
    rbf_status st;
    if (!xs)
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
    for (i = 0; i < nrgb; i++)
        xs[n++] = rgb[4 * i];
    for (i = 0; i < nop; i++)
        xs[n++] = op[4 * i];
    qsort(xs, (size_t)n, sizeof(float), cmp_float);
    if (n > 0) { /* unique, in one pass */
        int w = 1;
        for (i = 1; i < n; i++)
            if (xs[i] != xs[w - 1])
                xs[w++] = xs[i];
        n = w;
    }
    if (op) {
        lo = lo < op[0] ? lo : op[0];
        hi = hi > op[(nop - 1) * 4] ? hi : op[(nop - 1) * 4];
    }
    if ((st = alloc_points(out, n, err)) != RBF_OK) {
        free(xs);
        return st;
    }
    for (i = 0; i < n; i++) {
        rbf_tfn_point *p = &out->points[i];
        float t = hi > lo ? (xs[i] - lo) / (hi - lo) : 0.0f;
        int c;
        for (c = 0; c < 3; c++)
            p->rgba[c] = rbf_srgb_to_linear(interp(rgb, nrgb, 4, c + 1, xs[i], &rgb_cursor));
        p->rgba[3] = op ? interp(op, nop, 4, 1, xs[i], &op_cursor) : a0 + t * (a1 - a0);
        p->x = v0 < v1 ? v0 + t * (v1 - v0) : xs[i];
        if (p->rgba[3] < 0)
            p->rgba[3] = 0;
    }
    free(xs);
    for (i = 1; i < n; i++) /* rescaling can merge near-equal x: keep them ordered */
        if (!(out->points[i].x > out->points[i - 1].x))
            out->points[i].x = nextafterf(out->points[i - 1].x, INFINITY);
    return RBF_OK;
}

static unsigned long long line_of(const char *json, const char *at)
{
    unsigned long long line = 1;
    for (; json < at; json++)
        line += *json == '\n';
    return line;
}

static rbf_status do_colormap_parse_paraview(const char *json, size_t len, const char *name,
                                             float v0, float v1, float a0, float a1,
                                             rbf_colormap *out, rbf_io_error *err)
{
    rbf_io_error scratch;
    cJSON *root, *map = NULL;
    float *rgb = NULL, *op = NULL;
    int nrgb = 0, nop = 0;
    rbf_status st;
    if (!err)
        err = &scratch;
    if (err->file[0] == '\0')
        io_error_reset(err, "colormap json");
    if (!json || !out)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL", json ? "out" : "json");
    memset(out, 0, sizeof *out);
    if (!(isfinite(v0) && isfinite(v1)) || !range_ok(0, 1, a0, a1))
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "v0, v1 and opacities must be finite");
    if (!(root = cJSON_ParseWithLength(json, len))) {
        const char *at = cJSON_GetErrorPtr();
        unsigned long long line = at && at >= json && at <= json + len ? line_of(json, at) : 0;
        return io_fail(err, RBF_IO_ERR_PARSE, line, "not valid JSON");
    }
    if (cJSON_IsArray(root)) {
        cJSON *it;
        cJSON_ArrayForEach(it, root) {
            const cJSON *nm = cJSON_GetObjectItemCaseSensitive(it, "Name");
            if (cJSON_IsObject(it) && (!name || (cJSON_IsString(nm) && strcmp(nm->valuestring, name) == 0))) {
                map = it;
                break;
            }
        }
    } else if (cJSON_IsObject(root)) {
        map = root;
    }
    if (!map) {
        st = io_fail(err, RBF_IO_ERR_MISSING, 0, "no colour map%s%.64s%s in the file",
                     name ? " named '" : "", name ? name : "", name ? "'" : "");
    } else if (!cJSON_GetObjectItemCaseSensitive(map, "RGBPoints")) {
        st = io_fail(err, RBF_IO_ERR_MISSING, 0, "colour map has no RGBPoints");
    } else if ((st = number_array(cJSON_GetObjectItemCaseSensitive(map, "RGBPoints"), 4,
                                  "RGBPoints", &rgb, &nrgb, err)) == RBF_OK &&
               (!cJSON_GetObjectItemCaseSensitive(map, "Points") ||
                (st = number_array(cJSON_GetObjectItemCaseSensitive(map, "Points"), 4, "Points",
                                   &op, &nop, err)) == RBF_OK)) {
        st = build(rgb, nrgb, op, nop, v0, v1, a0, a1, out, err);
        if (st == RBF_OK) {
            const cJSON *nm = cJSON_GetObjectItemCaseSensitive(map, "Name");
            snprintf(out->name, sizeof out->name, "%s",
                     cJSON_IsString(nm) ? nm->valuestring : "paraview");
        }
    }
    free(rgb);
    free(op);
    cJSON_Delete(root);
    return st;
}

static rbf_status do_colormap_read_paraview(const char *path, const char *name, float v0, float v1,
                                            float a0, float a1, rbf_colormap *out, rbf_io_error *err)
{
    rbf_io_error scratch;
    io_source src;
    char *buf;
    size_t len;
    rbf_status st;
    if (!err)
        err = &scratch;
    io_error_reset(err, path);
    if (!path || !out)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL", path ? "out" : "path");
    memset(out, 0, sizeof *out);
    if ((st = io_source_open(&src, path, err)) != RBF_OK)
        return st;
    if (src.size_known && src.size > IO_MAX_JSON) {
        io_source_close(&src);
        return io_fail(err, RBF_IO_ERR_TOO_LARGE, 0, "colour-map file over 16 MiB");
    }
    if (!(buf = (char *)malloc(IO_MAX_JSON + 1))) {
        io_source_close(&src);
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
    }
    len = io_source_read(&src, buf, IO_MAX_JSON + 1);
    io_source_close(&src);
    st = len > IO_MAX_JSON ? io_fail(err, RBF_IO_ERR_TOO_LARGE, 0, "colour-map file over 16 MiB")
                           : rbf_colormap_parse_paraview(buf, len, name, v0, v1, a0, a1, out, err);
    free(buf);
    return st;
}

/* The public entry points: each failure also becomes the thread's last error
 * (rbf_last_error), worded as err says it (io_report, lib/io/io_error.c). */

rbf_status rbf_colormap_builtin(const char *name, float v0, float v1, float a0, float a1,
                                rbf_colormap *out, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err, do_colormap_builtin(name, v0, v1, a0, a1, out, err), "rbf_colormap_builtin");
}

rbf_status rbf_colormap_parse_paraview(const char *json, size_t len, const char *name,
                                       float v0, float v1, float a0, float a1,
                                       rbf_colormap *out, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err, do_colormap_parse_paraview(json, len, name, v0, v1, a0, a1, out, err), "rbf_colormap_parse_paraview");
}

rbf_status rbf_colormap_read_paraview(const char *path, const char *name, float v0, float v1,
                                      float a0, float a1, rbf_colormap *out, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err) {
        io_error_reset(&scratch, NULL);
        err = &scratch;
    }
    return io_report(err, do_colormap_read_paraview(path, name, v0, v1, a0, a1, out, err), "rbf_colormap_read_paraview");
}
