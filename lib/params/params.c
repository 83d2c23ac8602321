/* The parameter table: every render parameter and BVH option as one row (key,
 * type, default, range, the modes that read it, one line of doc). The library's
 * defaults (rbf_render_params_default) and range checks (rbf_params_check) are
 * built from it, and the front ends read names, defaults and ranges from it
 * (rbf_param_count / rbf_param_at / rbf_param_find / rbf_params_set) instead of
 * restating them. */
#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "params/enum_names.h"
#include "runtime/error.h"
#include "rbfvol.h"

#define NO_FIELD ((size_t)-1)
#define V RBF_PARAM_VOLUME
#define P RBF_PARAM_PROJECTION
#define S RBF_PARAM_SCENE

typedef struct param_row {
    rbf_param_info info;
    size_t offset;     /* in rbf_render_params; NO_FIELD for the scene's BVH options */
    rbf_status code;   /* what a refused value returns */
    int enum_kind;     /* rbf_enum_kind of an RBF_PARAM_ENUM row, else -1 */
    int shading;       /* checked only when lighting or balls are on (they read it) */
} param_row;

/* key, type, default, min, max, min exclusive, max exclusive, 0 = off, modes, doc */
#define ROW(key, type, def, lo, hi, lo_x, hi_x, off, modes, code, kind, doc)                 \
    {{#key, type, def, lo, hi, lo_x, hi_x, off, modes, NULL, 0, doc},                          \
     offsetof(rbf_render_params, key), code, kind, 0}
/* A shading coefficient: read (and checked) only with lighting or balls on. */
#define SHADING_ROW(key, type, def, lo, hi, lo_x, hi_x, off, modes, code, kind, doc)         \
    {{#key, type, def, lo, hi, lo_x, hi_x, off, modes, NULL, 0, doc},                         \
     offsetof(rbf_render_params, key), code, kind, 1}
#define SCENE_ROW(key, type, def, lo, hi, kind, doc)                                          \
    {{key, type, def, lo, hi, 0, 0, 0, S, NULL, 0, doc}, NO_FIELD, RBF_ERR_BAD_PARAMETER, kind, 0}
#define E RBF_ERR_BAD_PARAMETER

static param_row rows[] = {
    ROW(width, RBF_PARAM_INT, 512, 1, 65536, 0, 0, 0, V | P, RBF_ERR_BAD_IMAGE_SIZE, -1,
        "image width in pixels (at most 2^28 pixels in all)"),
    ROW(height, RBF_PARAM_INT, 512, 1, 65536, 0, 0, 0, V | P, RBF_ERR_BAD_IMAGE_SIZE, -1,
        "image height in pixels"),
    ROW(dt, RBF_PARAM_FLOAT, 0.5, 0, INFINITY, 1, 0, 0, V, RBF_ERR_BAD_DT, -1,
        "sample spacing along rays (world units); sample k is at t = (k + 1/2) dt"),
    ROW(sigma, RBF_PARAM_FLOAT, 2, 0, 1000, 1, 0, 0, V | P, RBF_ERR_BAD_SIGMA, -1,
        "kernel truncation in radii (no rebuild)"),
    ROW(kappa, RBF_PARAM_FLOAT, 1, 0, INFINITY, 1, 0, 0, V | P, RBF_ERR_BAD_KAPPA, -1,
        "global value scale"),
    ROW(opacity_scale, RBF_PARAM_FLOAT, 1, 0, INFINITY, 0, 0, 0, V, E, -1,
        "multiplies the transfer functions' extinction A"),
    ROW(alpha_ext, RBF_PARAM_FLOAT, 0.99, 0, 1, 1, 0, 0, V, E, -1,
        "early-termination opacity; 1 disables it"),
    ROW(buffer_len, RBF_PARAM_INT, 128, 1, 4096, 0, 0, 0, V, E, -1,
        "samples per ray per pass (the window K)"),
    ROW(threads, RBF_PARAM_INT, 0, 0, 1024, 0, 0, 0, V | P, E, -1,
        "worker threads, 0 = one per core; images are bit-identical for any count"),
    ROW(tile_size, RBF_PARAM_INT, 32, 1, 4096, 0, 0, 0, V | P, E, -1,
        "tile edge in pixels; images are identical for any tile size"),
    ROW(isa, RBF_PARAM_ENUM, RBF_ISA_AUTO, 0, RBF_ISA_COUNT - 1, 0, 0, 0, V | P, E,
        RBF_ENUM_ISA, "backend; auto picks the widest the CPU supports (RBFVOL_ISA overrides)"),
    ROW(exp_mode, RBF_PARAM_ENUM, RBF_EXP_ACCURATE, 0, 1, 0, 0, 0, V, E, RBF_ENUM_EXP_MODE,
        "exp2 per sample: accurate (<= 2 ulp) or fast (1.02e-4 relative)"),
    ROW(count_work, RBF_PARAM_BOOL, 0, 0, 1, 0, 0, 0, V, E, -1,
        "count kernel evaluations into the stats (costs 5-10% of a frame)"),
    ROW(kernel, RBF_PARAM_ENUM, RBF_KERNEL_GAUSSIAN, 0, 1, 0, 0, 0, V | P, E, RBF_ENUM_KERNEL,
        "kernel shape: gaussian (truncated at sigma r) or smooth (continuous at sigma r)"),
    ROW(lighting, RBF_PARAM_BOOL, 0, 0, 1, 0, 0, 0, V, E, -1,
        "Blinn-Phong shading from the analytic gradient of the field"),
    ROW(light_dir, RBF_PARAM_FLOAT3, 0, -INFINITY, INFINITY, 0, 0, 0, V, E, -1,
        "direction towards the light; 0,0,0 = a headlight from the eye"),
    SHADING_ROW(ambient, RBF_PARAM_FLOAT, 0.25, 0, INFINITY, 0, 0, 0, V, E, -1, "ambient coefficient"),
    SHADING_ROW(diffuse, RBF_PARAM_FLOAT, 0.75, 0, INFINITY, 0, 0, 0, V, E, -1, "diffuse coefficient"),
    SHADING_ROW(specular, RBF_PARAM_FLOAT, 0.3, 0, INFINITY, 0, 0, 0, V, E, -1, "specular coefficient"),
    SHADING_ROW(shininess, RBF_PARAM_INT, 24, 1, 1024, 0, 0, 0, V, E, -1, "Blinn-Phong exponent"),
    ROW(visible_fields, RBF_PARAM_MASK, 0, 0, 63, 0, 0, 0, V, E, -1,
        "fields shown (bit m shows field m); 0 shows every field"),
    ROW(sphere_scale, RBF_PARAM_FLOAT, 0, 0, 1000, 1, 0, 1, V, E, -1,
        "opaque balls of this many radii, at most sigma; 0 = no balls"),
    ROW(sphere_fields, RBF_PARAM_MASK, 0, 0, 63, 0, 0, 0, V, E, -1,
        "fields whose particles are balls (bit m); 0 = every field"),
    /* 1e-6: RBF_TARGET_ERROR_MIN (a float; rows compare in float) */
    ROW(target_error, RBF_PARAM_FLOAT, 0, 1e-6, 1, 0, 0, 1, V, E, -1,
        "max abs image error to reach: sigma, dt, alpha_ext and the exp mode are chosen for it; 0 = off"),
    ROW(adaptive_steps, RBF_PARAM_FLOAT, 0, 1, 10000, 0, 0, 1, V, E, -1,
        "steps grow with the pixel footprint and opacity, to at most this many dt; 0 = off"),
    ROW(amplitude_tolerance, RBF_PARAM_FLOAT, 0, 0, 1, 1, 1, 1, V, E, -1,
        "supports end where a particle falls below this share of its field's range; 0 = off"),
    SCENE_ROW("bvh_quality", RBF_PARAM_ENUM, RBF_BVH_MEDIUM, 0, 2, RBF_ENUM_BVH_QUALITY,
              "BVH builder: low (Morton), medium (Morton cells, SAH above), high (SAH)"),
    SCENE_ROW("leaf_size", RBF_PARAM_INT, 32, 1, 32, -1, "largest number of particles in a leaf"),
};
#undef ROW
#undef SHADING_ROW
#undef SCENE_ROW
#undef E
#undef V
#undef P
#undef S

enum { NUM_ROWS = (int)(sizeof rows / sizeof rows[0]) };

/* The enum rows' name tables, filled once (they point at lib/params/enum_names.c's). */
static void fill_names(void)
{
    for (int i = 0; i < NUM_ROWS; ++i)
        if (rows[i].enum_kind >= 0) {
            const rbf_enum_names *t = rbf_enum_names_of((rbf_enum_kind)rows[i].enum_kind);
            rows[i].info.names = t->names;
            rows[i].info.num_names = t->count;
        }
}

static const param_row *table(void)
{
    static pthread_once_t once = PTHREAD_ONCE_INIT;
    pthread_once(&once, fill_names);
    return rows;
}

int rbf_param_count(void) { return NUM_ROWS; }

const rbf_param_info *rbf_param_at(int index)
{
    return index >= 0 && index < NUM_ROWS ? &table()[index].info : NULL;
}

static const param_row *find_row(const char *key)
{
    const param_row *t = table();
    for (int i = 0; key && i < NUM_ROWS; ++i)
        if (strcmp(t[i].info.key, key) == 0)
            return &t[i];
    return NULL;
}

const rbf_param_info *rbf_param_find(const char *key)
{
    const param_row *r = find_row(key);
    return r ? &r->info : NULL;
}

/* The accepted values in words: "in (0, 1000]", "0 (off) or in [1e-06, 1]". */
int rbf_param_range_text(const rbf_param_info *info, char *buf, size_t size)
{
    if (!info || !buf || size == 0)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s is NULL", !info ? "info" : "buf");
    const char *off = info->zero_is_off ? "0 (off) or " : "";
    switch (info->type) {
    case RBF_PARAM_BOOL:
        return snprintf(buf, size, "0 or 1");
    case RBF_PARAM_ENUM: {
        size_t used = 0;
        for (int i = 0; i < info->num_names && used < size; ++i) {
            int n = snprintf(buf + used, size - used, "%s%s",
                             i == 0 ? "" : i == info->num_names - 1 ? " or " : ", ", info->names[i]);
            used += n > 0 ? (size_t)n : 0;
        }
        return (int)used;
    }
    case RBF_PARAM_MASK:
        return snprintf(buf, size, "field ids in [0, 63]");
    case RBF_PARAM_FLOAT3:
        return snprintf(buf, size, "three finite numbers");
    case RBF_PARAM_INT:
        return snprintf(buf, size, "%san integer in [%.0f, %.0f]", off, info->min, info->max);
    case RBF_PARAM_FLOAT:
        if (isinf(info->max))
            return snprintf(buf, size, "%sfinite and %s %g", off, info->min_exclusive ? ">" : ">=",
                            info->min);
        return snprintf(buf, size, "%sin %c%g, %g%c", off, info->min_exclusive ? '(' : '[',
                        info->min, info->max, info->max_exclusive ? ')' : ']');
    }
    return snprintf(buf, size, "?");
}

/* Floats compare in float: the bound 1e-6 is the float nearest 1e-6, so the
 * value a user typed as 1e-6 is accepted. */
static int in_range(const rbf_param_info *info, double v)
{
    if (info->zero_is_off && v == 0.0)
        return 1;
    if (info->type == RBF_PARAM_FLOAT3)
        return isfinite(v);
    double lo = info->min, hi = info->max;
    if (info->type == RBF_PARAM_FLOAT) {
        if (!isfinite(v) || fabs(v) > FLT_MAX)
            return 0;
        float f = (float)v, flo = (float)lo, fhi = isinf(hi) ? INFINITY : (float)hi;
        return (info->min_exclusive ? f > flo : f >= flo) && (info->max_exclusive ? f < fhi : f <= fhi);
    }
    if (!(v == floor(v)))
        return 0;
    return v >= lo && v <= hi;
}

/* A value as the user typed it: %g, unless that reads back as another number
 * (9.99999884e-7 is not "1e-06", which the range's bound prints as). */
static const char *value_text(double v, char buf[32])
{
    snprintf(buf, 32, "%g", v);
    if (strtod(buf, NULL) != v)
        snprintf(buf, 32, "%.9g", v);
    return buf;
}

rbf_status rbf_param_check_value(const rbf_param_info *info, double value, const char *name)
{
    if (!info)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "info is NULL");
    if (in_range(info, value))
        return RBF_OK;
    const param_row *row = find_row(info->key);
    char range[160];
    rbf_param_range_text(info, range, sizeof range);
    char text[32];
    return rbf_fail(row ? row->code : RBF_ERR_BAD_PARAMETER, "%s = %s must be %s",
                    name ? name : info->key, value_text(value, text), range);
}

static void store(const param_row *r, rbf_render_params *p, const double *v)
{
    char *at = (char *)p + r->offset;
    switch (r->info.type) {
    case RBF_PARAM_INT:
    case RBF_PARAM_BOOL:
    case RBF_PARAM_ENUM: { int i = (int)v[0]; memcpy(at, &i, sizeof i); break; }
    case RBF_PARAM_FLOAT: { float f = (float)v[0]; memcpy(at, &f, sizeof f); break; }
    case RBF_PARAM_FLOAT3:
        for (int c = 0; c < 3; ++c) {
            float f = (float)v[c];
            memcpy(at + c * sizeof f, &f, sizeof f);
        }
        break;
    case RBF_PARAM_MASK: { uint64_t m = (uint64_t)v[0]; memcpy(at, &m, sizeof m); break; }
    }
}

static double load(const param_row *r, const rbf_render_params *p, int component)
{
    const char *at = (const char *)p + r->offset;
    switch (r->info.type) {
    case RBF_PARAM_INT:
    case RBF_PARAM_BOOL:
    case RBF_PARAM_ENUM: { int i; memcpy(&i, at, sizeof i); return i; }
    case RBF_PARAM_FLOAT: { float f; memcpy(&f, at, sizeof f); return f; }
    case RBF_PARAM_FLOAT3: { float f; memcpy(&f, at + component * sizeof f, sizeof f); return f; }
    case RBF_PARAM_MASK: { uint64_t m; memcpy(&m, at, sizeof m); return (double)m; }
    }
    return 0.0;
}

rbf_render_params rbf_render_params_default(void)
{
    rbf_render_params p;
    memset(&p, 0, sizeof p); /* pointers NULL, background transparent black */
    const param_row *t = table();
    for (int i = 0; i < NUM_ROWS; ++i)
        if (t[i].offset != NO_FIELD) {
            const double v[3] = {t[i].info.default_value, t[i].info.default_value,
                                 t[i].info.default_value};
            store(&t[i], &p, v);
        }
    return p;
}

rbf_status rbf_params_check(const rbf_render_params *p, unsigned modes)
{
    if (!p)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "params is NULL");
    const param_row *t = table();
    for (int i = 0; i < NUM_ROWS; ++i) {
        const param_row *r = &t[i];
        if (r->offset == NO_FIELD || !(r->info.modes & modes) || r->info.type == RBF_PARAM_MASK)
            continue;
        if (r->shading && !(p->lighting || p->sphere_scale > 0.0f))
            continue;
        const int n = r->info.type == RBF_PARAM_FLOAT3 ? 3 : 1;
        for (int c = 0; c < n; ++c) {
            char name[48];
            snprintf(name, sizeof name, n == 3 ? "%s[%d]" : "%s", r->info.key, c);
            rbf_status st = rbf_param_check_value(&r->info, load(r, p, c), name);
            if (st)
                return st;
        }
    }
    return RBF_OK;
}

/* A field-id list "0,2,5" (or "all" / "") as a bit mask. */
static int parse_mask(const char *text, double *out)
{
    uint64_t m = 0;
    const char *s = text;
    if (strcmp(s, "all") == 0 || *s == '\0') {
        *out = 0.0;
        return 1;
    }
    while (*s) {
        char *end;
        long id = strtol(s, &end, 10);
        if (end == s || id < 0 || id > 63)
            return 0;
        m |= (uint64_t)1 << id;
        s = *end == ',' ? end + 1 : end;
        if (*end != ',' && *end != '\0')
            return 0;
    }
    *out = (double)m;
    return 1;
}

rbf_status rbf_params_set(rbf_render_params *p, const char *key, const char *text)
{
    if (!p || !key || !text)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s is NULL", !p ? "params" : !key ? "key" : "value");
    const param_row *r = find_row(key);
    if (!r)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "unknown parameter \"%s\"", key);
    if (r->offset == NO_FIELD)
        return rbf_fail(RBF_ERR_BAD_PARAMETER,
                        "%s is a scene option: set it with rbf_scene_set_bvh_options", key);
    double v[3] = {0, 0, 0};
    char *end = NULL;
    int ok = 1;
    switch (r->info.type) {
    case RBF_PARAM_ENUM: {
        int e = 0;
        rbf_status st = rbf_enum_from_name((rbf_enum_kind)r->enum_kind, text, &e);
        if (st) {
            char why[256];
            snprintf(why, sizeof why, "%s", rbf_last_error());
            return rbf_fail(st, "%s: %s", key, why);
        }
        v[0] = e;
        break;
    }
    case RBF_PARAM_BOOL:
        if (!strcmp(text, "1") || !strcmp(text, "true") || !strcmp(text, "on"))
            v[0] = 1;
        else if (!strcmp(text, "0") || !strcmp(text, "false") || !strcmp(text, "off"))
            v[0] = 0;
        else
            ok = 0;
        break;
    case RBF_PARAM_MASK:
        ok = parse_mask(text, &v[0]);
        break;
    case RBF_PARAM_FLOAT3: {
        const char *at = text; /* text itself stays whole for the message */
        for (int c = 0; c < 3 && ok; ++c) {
            v[c] = strtod(at, &end);
            ok = end != at && (c < 2 ? *end == ',' : *end == '\0');
            at = end + (ok && c < 2);
        }
        break;
    }
    default:
        v[0] = strtod(text, &end);
        ok = end != text && *end == '\0';
    }
    char range[160];
    rbf_param_range_text(&r->info, range, sizeof range);
    if (!ok)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "%s = \"%s\" must be %s", key, text, range);
    for (int c = 0; c < (r->info.type == RBF_PARAM_FLOAT3 ? 3 : 1); ++c) {
        rbf_status st = rbf_param_check_value(&r->info, v[c], key);
        if (st)
            return st;
    }
    store(r, p, v);
    return rbf_ok();
}

/* A render row by key, or a refusal naming it (unknown or a scene option). */
static rbf_status render_row(const char *key, const param_row **out)
{
    const param_row *r = find_row(key);
    if (!r)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "unknown parameter \"%s\"", key);
    if (r->offset == NO_FIELD)
        return rbf_fail(RBF_ERR_BAD_PARAMETER,
                        "%s is a scene option: set it with rbf_scene_set_bvh_options", key);
    *out = r;
    return RBF_OK;
}

rbf_status rbf_params_set_number(rbf_render_params *p, const char *key, double value)
{
    if (!p || !key)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s is NULL", !p ? "params" : "key");
    const param_row *r = NULL;
    rbf_status st = render_row(key, &r);
    if (st)
        return st;
    if (r->info.type == RBF_PARAM_MASK && !(value >= 0 && value == floor(value) && value < 0x1p64))
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "%s = %g must be a field-id bit set", key, value);
    if (r->info.type != RBF_PARAM_MASK && (st = rbf_param_check_value(&r->info, value, key)))
        return st;
    const double v[3] = {value, value, value};
    store(r, p, v);
    return rbf_ok();
}

rbf_status rbf_params_get(const rbf_render_params *p, const char *key, int component, double *out)
{
    if (!p || !key || !out)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s is NULL", !p ? "params" : !key ? "key" : "out");
    const param_row *r = NULL;
    rbf_status st = render_row(key, &r);
    if (st)
        return st;
    if (component < 0 || component >= (r->info.type == RBF_PARAM_FLOAT3 ? 3 : 1))
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "%s has no component %d", key, component);
    *out = load(r, p, component);
    return rbf_ok();
}

rbf_status rbf_params_copy(rbf_render_params *dst, const rbf_render_params *src, const char *key)
{
    if (!dst || !src || !key)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s is NULL", !dst ? "dst" : !src ? "src" : "key");
    const param_row *r = NULL;
    rbf_status st = render_row(key, &r);
    if (st)
        return st;
    static const size_t size_of[] = {
        [RBF_PARAM_INT] = sizeof(int),     [RBF_PARAM_FLOAT] = sizeof(float),
        [RBF_PARAM_BOOL] = sizeof(int),    [RBF_PARAM_ENUM] = sizeof(int),
        [RBF_PARAM_FLOAT3] = 3 * sizeof(float), [RBF_PARAM_MASK] = sizeof(uint64_t)};
    memcpy((char *)dst + r->offset, (const char *)src + r->offset, size_of[r->info.type]);
    return rbf_ok();
}
