/* Colour maps as transfer functions: rbfvol_io's built-ins and ParaView JSON,
 * plus the two ramps rbfvol_io lacks ("cool", "rainbow"). */
#include "tfn_colormap.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbfvol_io.h"

typedef struct ramp {
    const char *name;
    int n;
    float rgb[5][3];
} ramp;

/* Only maps rbfvol_io does not have; every other colour table lives there. */
static const ramp tool_ramps[] = {
    {"cool", 2, {{0.0f, 1.0f, 1.0f}, {1.0f, 0.0f, 1.0f}}},
    {"rainbow", 5,
     {{0.1f, 0.2f, 1.0f}, {0.0f, 0.9f, 1.0f}, {0.2f, 1.0f, 0.2f}, {1.0f, 0.9f, 0.0f},
      {1.0f, 0.15f, 0.05f}}},
};

const char *rbft_tfn_ramp_names(void) { return "viridis inferno heat grey cool rainbow"; }

/* Point 0 transparent black, points 1..n the colours, opacity linear to a_max. */
static void tool_ramp(const ramp *rp, float x0, float x1, float a_max, rbf_tfn_point *pts,
                      int *num_points)
{
    int i, c;
    pts[0].x = x0;
    for (c = 0; c < 4; ++c)
        pts[0].rgba[c] = 0.0f;
    for (i = 0; i < rp->n; ++i) {
        float t = (float)(i + 1) / (float)rp->n;
        pts[i + 1].x = i + 1 == rp->n ? x1 : x0 + (x1 - x0) * t;
        for (c = 0; c < 3; ++c)
            pts[i + 1].rgba[c] = rp->rgb[i][c];
        pts[i + 1].rgba[3] = a_max * t;
    }
    *num_points = rp->n + 1;
}

/* Copies map (opacity times a_scale) into pts, resampling evenly if it is long. */
static void store(const rbf_colormap *map, float a_scale, rbf_tfn_point *pts, int *num_points)
{
    int n = map->num_points, i, c;
    if (n <= RBFT_MAX_TFN_POINTS) {
        memcpy(pts, map->points, (size_t)n * sizeof *pts);
    } else {
        const rbf_tfn_point *p = map->points;
        float x0 = p[0].x, x1 = p[n - 1].x;
        int j = 1;
        n = RBFT_MAX_TFN_POINTS;
        for (i = 0; i < n; ++i) {
            float x = i == n - 1 ? x1 : x0 + (x1 - x0) * (float)i / (float)(n - 1), t;
            while (j < map->num_points - 1 && p[j].x < x)
                ++j;
            t = (x - p[j - 1].x) / (p[j].x - p[j - 1].x);
            t = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
            pts[i].x = x;
            for (c = 0; c < 4; ++c)
                pts[i].rgba[c] = p[j - 1].rgba[c] + t * (p[j].rgba[c] - p[j - 1].rgba[c]);
        }
    }
    for (i = 0; i < n; ++i)
        pts[i].rgba[3] *= a_scale;
    *num_points = n;
}

static rbft_status from_io(rbf_status st, const rbf_io_error *ioe, const char *spec,
                           rbft_error *err)
{
    char buf[600];
    rbft_status ts = (int)st == RBF_IO_ERR_OPEN          ? RBFT_ERR_IO
                     : st == RBF_ERR_OUT_OF_MEMORY         ? RBFT_ERR_MEMORY
                     : (int)st == RBF_IO_ERR_MISSING ||
                               st == RBF_ERR_BAD_PARAMETER ? RBFT_ERR_ARGUMENT
                                                           : RBFT_ERR_FORMAT;
    return rbft_fail(err, ts, "colour map '%s': %s", spec,
                     rbf_io_error_format(ioe, buf, sizeof buf));
}

rbft_status rbft_tfn_ramp(const char *name, float x0, float x1, float a_max,
                          rbf_tfn_point points[RBFT_MAX_TFN_POINTS], int *num_points,
                          rbft_error *err)
{
    rbf_colormap map;
    rbf_io_error ioe;
    rbf_status st;
    size_t r;
    if (!name || !points || !num_points)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "tf ramp: NULL argument");
    if (!(x1 > x0) || !isfinite(x0) || !isfinite(x1) || !isfinite(x1 - x0))
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "colour map '%s': the value range [%g, %g] must be finite with lo < hi",
                         name, (double)x0, (double)x1);
    if (!(a_max >= 0.0f) || !isfinite(a_max))
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "colour map '%s': the peak opacity %g must be finite and >= 0", name,
                         (double)a_max);
    for (r = 0; r < sizeof tool_ramps / sizeof tool_ramps[0]; ++r)
        if (strcmp(tool_ramps[r].name, name) == 0) {
            tool_ramp(&tool_ramps[r], x0, x1, a_max, points, num_points);
            return RBFT_OK;
        }
    memset(&ioe, 0, sizeof ioe);
    st = rbf_colormap_builtin(strcmp(name, "hot") == 0 ? "heat" : name, x0, x1, 0.0f, a_max,
                              &map, &ioe);
    if (st == RBF_ERR_BAD_PARAMETER)
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "unknown colour map '%s' (expected %s, or FILE.json[:MAP])", name,
                         rbft_tfn_ramp_names());
    if (st != RBF_OK)
        return from_io(st, &ioe, name, err);
    store(&map, 1.0f, points, num_points);
    rbf_colormap_free(&map);
    return RBFT_OK;
}

/* "PATH.json[:MAP]": splits into path and map name (NULL: the first map). */
static int split_json(const char *spec, char *path, size_t cap, const char **map)
{
    const char *at = strstr(spec, ".json");
    size_t len;
    if (!at || (at[5] != '\0' && at[5] != ':'))
        return 0;
    len = (size_t)(at + 5 - spec);
    if (len >= cap)
        return 0;
    memcpy(path, spec, len);
    path[len] = '\0';
    *map = at[5] == ':' && at[6] ? at + 6 : NULL;
    return 1;
}

rbft_status rbft_colormap_entry(const char *spec, float x0, float x1, float a_max,
                                rbf_tfn_point pts[RBFT_MAX_TFN_POINTS], int *num_points,
                                rbft_error *err)
{
    char path[4096];
    const char *map_name;
    rbf_colormap map;
    rbf_io_error ioe;
    rbf_status st;
    if (!spec || !pts || !num_points)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "colour map: NULL argument");
    if (!split_json(spec, path, sizeof path, &map_name))
        return rbft_tfn_ramp(spec, x0, x1, a_max, pts, num_points, err);
    if (!(x1 > x0) || !isfinite(x0) || !isfinite(x1) || !isfinite(x1 - x0))
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "colour map '%s': the value range [%g, %g] must be finite with lo < hi",
                         spec, (double)x0, (double)x1);
    if (!(a_max >= 0.0f) || !isfinite(a_max))
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "colour map '%s': the peak opacity %g must be finite and >= 0", spec,
                         (double)a_max);
    memset(&ioe, 0, sizeof ioe);
    st = rbf_colormap_read_paraview(path, map_name, x0, x1, 0.0f, 1.0f, &map, &ioe);
    if (st != RBF_OK)
        return from_io(st, &ioe, spec, err);
    store(&map, a_max, pts, num_points);
    rbf_colormap_free(&map);
    return RBFT_OK;
}

rbft_status rbft_colormap_list(const char *list, int num_fields, float x0, float x1,
                               float a_max, rbft_tfns *out, rbft_error *err)
{
    char entry[4096 + 256];
    const char *p;
    int f;
    rbft_status st;
    if (!list || !out || num_fields < 1 || num_fields > RBFT_MAX_FIELDS)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "colour maps: bad argument (%d fields)",
                         num_fields);
    memset(out, 0, sizeof *out);
    for (p = list, f = 0; p && f < num_fields; ++f) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        if (len == 0 || len >= sizeof entry)
            return rbft_fail(err, RBFT_ERR_ARGUMENT, "colour maps '%s': empty or too long entry",
                             list);
        memcpy(entry, p, len);
        entry[len] = '\0';
        st = rbft_colormap_entry(entry, x0, x1, a_max, out->points[f], &out->num_points[f], err);
        if (st != RBFT_OK)
            return st;
        p = comma ? comma + 1 : NULL;
    }
    if (p)
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "colour maps '%s': more entries than the scene's %d field(s)", list,
                         num_fields);
    for (; f < num_fields; ++f) { /* the last entry repeats */
        memcpy(out->points[f], out->points[f - 1], sizeof out->points[f]);
        out->num_points[f] = out->num_points[f - 1];
    }
    out->count = num_fields;
    return RBFT_OK;
}
