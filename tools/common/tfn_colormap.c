/* Colour maps as transfer functions: rbfvol_io's built-ins and ParaView JSON,
 * in lists per field, plus the tools' solid per-field colours (cpk, category). */
#include "tfn_colormap.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbfvol_io.h"
#include "particle_file.h"

const char *rbft_tfn_ramp_names(void)
{
    return "viridis inferno heat grey cool rainbow diverging, cpk (per-element colours), "
           "category (a distinct colour per field)";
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
    memset(&ioe, 0, sizeof ioe);
    st = rbf_colormap_builtin(name, x0, x1, 0.0f, a_max, &map, &ioe);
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

/* ------------------------------------------------------------ classification */
/* Jmol's CPK colours (0xRRGGBB, sRGB) by atomic number; 0 = none in the table
 * (jmol.sourceforge.net/jscolors). */
static const unsigned cpk[] = {
    0xFF1493, /* X: unknown, deep pink */
    0xFFFFFF, 0xD9FFFF, 0xCC80FF, 0xC2FF00, 0xFFB5B5, 0x909090, 0x3050F8, 0xFF0D0D, 0x90E050,
    0xB3E3F5, 0xAB5CF2, 0x8AFF00, 0xBFA6A6, 0xF0C8A0, 0xFF8000, 0xFFFF30, 0x1FF01F, 0x80D1E3,
    0x8F40D4, 0x3DFF00, 0xE6E6E6, 0xBFC2C7, 0xA6A6AB, 0x8A99C7, 0x9C7AC7, 0xE06633, 0xF090A0,
    0x50D050, 0xC88033, 0x7D80B0, 0xC28F8F, 0x668F8F, 0xBD80E3, 0xFFA100, 0xA62929, 0x5CB8D1,
    0x702EB0, 0x00FF00, 0x94FFFF, 0x94E0E0, 0x73C2C9, 0x54B5B5, 0x3B9E9E, 0x248F8F, 0x0A7D8C,
    0x006985, 0xC0C0C0, 0xFFD98F, 0xA67573, 0x668080, 0x9E63B5, 0xD47A00, 0x940094, 0x429EB0,
    0x57178F, 0x00C900, 0x70D4FF, 0xFFFFC7, 0xD9FFC7, 0xC7FFC7, 0xA3FFC7, 0x8FFFC7, 0x61FFC7,
    0x45FFC7, 0x30FFC7, 0x1FFFC7, 0x00FF9C, 0x00E675, 0x00D452, 0x00BF38, 0x00AB24, 0x4DC2FF,
    0x4DA6FF, 0x2194D6, 0x267DAB, 0x266696, 0x175487, 0xD0D0E0, 0xFFD123, 0xB8B8D0, 0xA6544D,
    0x575961, 0x9E4FB5, 0xAB5C00, 0x754F45, 0x428296, 0x420066, 0x007D00, 0x70ABFA, 0x00BAFF,
    0x00A1FF, 0x008FFF};

int rbft_element_rgb(const char *symbol, float rgb[3])
{
    int z = symbol ? rbf_element_from_symbol(symbol, strlen(symbol)) : 0, c;
    unsigned v;
    if (z < 0 || z >= (int)(sizeof cpk / sizeof cpk[0]))
        z = 0;
    v = cpk[z];
    for (c = 0; c < 3; ++c)
        rgb[c] = rbf_srgb_to_linear((float)((v >> (16 - 8 * c)) & 0xFFu) / 255.0f);
    return z != 0;
}

void rbft_tfn_eval(const rbf_tfn_point *pts, int n, float x, float rgba[4])
{
    int i = 1, c;
    float t;
    if (x <= pts[0].x) {
        memcpy(rgba, pts[0].rgba, 4 * sizeof(float));
        return;
    }
    while (i < n - 1 && x > pts[i].x)
        ++i;
    if (x >= pts[n - 1].x) {
        memcpy(rgba, pts[n - 1].rgba, 4 * sizeof(float));
        return;
    }
    t = (x - pts[i - 1].x) / (pts[i].x - pts[i - 1].x);
    for (c = 0; c < 4; ++c)
        rgba[c] = pts[i - 1].rgba[c] + t * (pts[i].rgba[c] - pts[i - 1].rgba[c]);
}

/* Distinct colours for fields without a colour of their own (field-mode type):
 * Tableau 10 (sRGB) for the first 10 fields; then hues stepped by the golden
 * angle at two saturations and brightnesses, so that no two of the 64 fields a
 * scene can hold share a colour (though past 20 or so, near ones look alike). */
static const unsigned category[10] = {0x4E79A7, 0xF28E2B, 0xE15759, 0x76B7B2, 0x59A14F,
                                      0xEDC948, 0xB07AA1, 0xFF9DA7, 0x9C755F, 0xBAB0AC};

/* HSV (each in [0, 1]) to sRGB-encoded RGB */
static void hsv_rgb(double h, double s, double v, float out[3])
{
    const double f6 = 6.0 * (h - floor(h));
    const int i = (int)f6 % 6;
    const double f = f6 - floor(f6), p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    const double rgb[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
    for (int c = 0; c < 3; ++c)
        out[c] = (float)rgb[i][c];
}

void rbft_category_rgb(int field, float rgb[3])
{
    field = field < 0 ? 0 : field;
    if (field < 10) {
        const unsigned v = category[field];
        for (int c = 0; c < 3; ++c)
            rgb[c] = rbf_srgb_to_linear((float)((v >> (16 - 8 * c)) & 0xFFu) / 255.0f);
        return;
    }
    const int k = field - 10;
    hsv_rgb(0.07 + 0.6180339887498949 * k, k % 2 ? 0.45 : 0.75, (k / 2) % 2 ? 0.70 : 0.95, rgb);
    for (int c = 0; c < 3; ++c)
        rgb[c] = rbf_srgb_to_linear(rgb[c]);
}

static int is_cpk(const char *spec) { return strcmp(spec, "cpk") == 0 || strcmp(spec, "element") == 0; }

static int is_solid(const char *spec) { return is_cpk(spec) || strcmp(spec, "category") == 0; }

/* cpk colours elements: a field that is not one ("all", "type 2", a built-in
 * scene's "") has none; any other name is a symbol (an unknown one is pink). */
static rbft_status check_cpk_field(const rbft_particles *p, int f, rbft_error *err)
{
    const char *name = p->field_names[f];
    if (name[0] && strcmp(name, "all") != 0 && strncmp(name, "type ", 5) != 0)
        return RBFT_OK;
    return rbft_fail(err, RBFT_ERR_ARGUMENT,
                     "colour map 'cpk' colours fields by element, but field %d is '%s', not an "
                     "element: read element fields with --field-mode element (or use "
                     "'category' for distinct colours per field)",
                     f, name);
}

/* One entry over the unit range: a name, FILE.json[:MAP], "cpk" (the solid
 * colour of field f's element) or "category" (field f's distinct colour). */
static rbft_status unit_entry(const char *spec, const char *element, int field, float a_max,
                              rbf_tfn_point *pts, int *n, rbft_error *err)
{
    if (is_solid(spec)) {
        int k, c;
        float rgb[3];
        if (is_cpk(spec))
            rbft_element_rgb(element, rgb);
        else
            rbft_category_rgb(field, rgb);
        for (k = 0; k < 2; ++k) {
            pts[k].x = (float)k;
            for (c = 0; c < 3; ++c)
                pts[k].rgba[c] = rgb[c];
            pts[k].rgba[3] = a_max * (float)k;
        }
        *n = 2;
        return RBFT_OK;
    }
    return rbft_colormap_entry(spec, 0.0f, 1.0f, a_max, pts, n, err);
}

/* Field f's transfer function from a unit-range entry u[0..nu). */
static void place(const rbf_tfn_point *u, int nu, float lo, float hi, float a_max,
                  int log_scale, rbf_tfn_point *pts, int *num_points)
{
    int k, n = RBFT_MAX_TFN_POINTS, c;
    if (log_scale) { /* geometric x: the map is linear in log(Phi) */
        double ratio = (double)hi / lo;
        for (k = 0; k < n; ++k) {
            double t = (double)k / (n - 1);
            pts[k].x = k == n - 1 ? hi : (float)(lo * pow(ratio, t));
            rbft_tfn_eval(u, nu, (float)t, pts[k].rgba);
        }
    } else { /* signed: colours over [lo, hi], opacity |x| / max(|lo|, |hi|), a point at 0 */
        int m = 0;
        for (k = 0; k < n - 1; ++k) {
            float x = k == n - 2 ? hi : lo + (hi - lo) * (float)k / (float)(n - 2);
            if (m > 0 && pts[m - 1].x < 0.0f && x > 0.0f)
                pts[m++].x = 0.0f;
            pts[m++].x = x;
        }
        if (m < n && pts[m - 1].x < 0.0f) /* cannot happen with hi > 0; keeps m <= n */
            pts[m++].x = 0.0f;
        n = m;
        for (k = 0; k < n; ++k) {
            rbft_tfn_eval(u, nu, (pts[k].x - lo) / (hi - lo), pts[k].rgba);
            pts[k].rgba[3] = a_max * rbf_opacity_shape(pts[k].x, lo, hi, 0);
        }
    }
    for (k = 1; k < n; ++k) /* rounding must not break the strict order */
        if (!(pts[k].x > pts[k - 1].x))
            pts[k].x = nextafterf(pts[k - 1].x, INFINITY);
    (void)c;
    *num_points = n;
}

rbft_status rbft_classify(const char *list, const rbft_particles *p, float lo, float hi,
                          float a_max, int log_scale, rbft_tfns *out, rbft_error *err)
{
    float ranges[RBFT_MAX_FIELDS][2];
    int f;
    for (f = 0; f < RBFT_MAX_FIELDS; ++f) {
        ranges[f][0] = lo;
        ranges[f][1] = hi;
    }
    return rbft_classify_fields(list, p, (const float (*)[2])ranges, a_max, log_scale, out, err);
}

rbft_status rbft_classify_fields(const char *list, const rbft_particles *p,
                                 const float (*ranges)[2], float a_max, int log_scale,
                                 rbft_tfns *out, rbft_error *err)
{
    char entry[4096 + 256];
    const char *q = list;
    int f, nf, is_signed;
    rbft_status st;
    if (!list || !p || !out || !ranges)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "classification: NULL argument");
    nf = (int)p->num_fields;
    if (nf < 1 || nf > RBFT_MAX_FIELDS)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "classification: %d fields", nf);
    for (f = 0; f < nf; ++f) {
        const float lo = ranges[f][0], hi = ranges[f][1];
        if (!(hi > lo) || !isfinite(lo) || !isfinite(hi) || !isfinite(hi - lo))
            return rbft_fail(err, RBFT_ERR_ARGUMENT,
                             "--range %g:%g: need finite LO < HI", (double)lo, (double)hi);
        if (log_scale && !(lo > 0.0f))
            return rbft_fail(err, RBFT_ERR_ARGUMENT,
                             "--log needs a range above 0, got %g:%g", (double)lo, (double)hi);
    }
    if (!(a_max >= 0.0f) || !isfinite(a_max))
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "classification: peak opacity %g",
                         (double)a_max);
    memset(out, 0, sizeof *out);
    for (f = 0; f < nf; ++f) {
        const float lo = ranges[f][0], hi = ranges[f][1];
        const char *comma;
        size_t len;
        is_signed = !log_scale && lo < 0.0f && hi > 0.0f;
        if (q) { /* the next entry; the last one repeats */
            comma = strchr(q, ',');
            len = comma ? (size_t)(comma - q) : strlen(q);
            if (len == 0 || len >= sizeof entry)
                return rbft_fail(err, RBFT_ERR_ARGUMENT,
                                 "colour maps '%s': empty or too long entry", list);
            memcpy(entry, q, len);
            entry[len] = '\0';
            q = comma ? comma + 1 : NULL;
        }
        if (is_cpk(entry) && (st = check_cpk_field(p, f, err)) != RBFT_OK)
            return st;
        if (!is_signed && !log_scale) {
            if (is_solid(entry)) {
                rbf_tfn_point u[2];
                int nu, k;
                st = unit_entry(entry, p->field_names[f], f, a_max, u, &nu, err);
                for (k = 0; k < nu; ++k)
                    u[k].x = k ? hi : lo;
                memcpy(out->points[f], u, sizeof u);
                out->num_points[f] = nu;
            } else {
                st = rbft_colormap_entry(entry, lo, hi, a_max, out->points[f],
                                         &out->num_points[f], err);
            }
        } else {
            rbf_tfn_point u[RBFT_MAX_TFN_POINTS];
            int nu;
            st = unit_entry(entry, p->field_names[f], f, a_max, u, &nu, err);
            if (st == RBFT_OK)
                place(u, nu, lo, hi, a_max, log_scale, out->points[f], &out->num_points[f]);
        }
        if (st != RBFT_OK)
            return st;
    }
    if (q)
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "colour maps '%s': more entries than the scene's %d field(s)", list, nf);
    out->count = nf;
    return RBFT_OK;
}
