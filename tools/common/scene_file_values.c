/* Typed values of a JSON scene file (scene_file_reader.h): each getter checks
 * the value's type and range and names the key ("render.dt") in its error. */
#include "scene_file_reader.h"

#include "paths.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A path read from the file, resolved against r->base_dir into dst. */
rbft_status rbft_sf_take_path(rbft_sf_reader *r, const char *key, const char *s, char *dst,
                              size_t cap)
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
rbft_status rbft_sf_take_colormap(rbft_sf_reader *r, const char *key, const char *list, char *dst,
                                  size_t cap)
{
    if (!(r->base_dir ? rbft_path_map_colormaps(list, r->base_dir, 0, dst, cap)
                      : strlen(list) < cap))
        return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: '%s' is too long", key);
    if (!r->base_dir)
        strcpy(dst, list);
    return RBFT_OK;
}

rbft_status rbft_sf_bad_type(rbft_sf_reader *r, const char *sec, const char *key, const char *what)
{
    return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: '%s%s%s' must be %s", sec,
                     *sec ? "." : "", key, what);
}

/* Every member of obj must be one of names[]. */
rbft_status rbft_sf_check_keys(rbft_sf_reader *r, const cJSON *obj, const char *sec,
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

const cJSON *rbft_sf_member(const cJSON *obj, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(obj, key);
}

rbft_status rbft_sf_get_num(rbft_sf_reader *r, const cJSON *obj, const char *sec, const char *key,
                            double *out, int *present)
{
    const cJSON *it = rbft_sf_member(obj, key);
    *present = it != NULL;
    if (!it)
        return RBFT_OK;
    /* Items are stored in float: a larger number would become inf and not write back. */
    if (!cJSON_IsNumber(it) || !(fabs(it->valuedouble) <= FLT_MAX))
        return rbft_sf_bad_type(r, sec, key, "a number (|x| <= 3.4e38)");
    *out = it->valuedouble;
    return RBFT_OK;
}

rbft_status rbft_sf_get_float(rbft_sf_reader *r, const cJSON *obj, const char *sec, const char *key,
                              float *out, int bit, rbft_set *set)
{
    double v = 0.0;
    int present;
    rbft_status st = rbft_sf_get_num(r, obj, sec, key, &v, &present);
    if (st == RBFT_OK && present) {
        *out = (float)v;
        rbft_set_add(set, bit);
    }
    return st;
}

rbft_status rbft_sf_get_int(rbft_sf_reader *r, const cJSON *obj, const char *sec, const char *key,
                            double lo, double hi, int *out, int bit, rbft_set *set)
{
    double v = 0.0;
    int present;
    rbft_status st = rbft_sf_get_num(r, obj, sec, key, &v, &present);
    if (st != RBFT_OK || !present)
        return st;
    if (v != floor(v) || v < lo || v > hi) {
        char what[96];
        snprintf(what, sizeof what, "an integer in [%.0f, %.0f]", lo, hi);
        return rbft_sf_bad_type(r, sec, key, what);
    }
    *out = (int)v;
    rbft_set_add(set, bit);
    return RBFT_OK;
}

rbft_status rbft_sf_get_str(rbft_sf_reader *r, const cJSON *obj, const char *sec, const char *key,
                            const char **out)
{
    const cJSON *it = rbft_sf_member(obj, key);
    *out = NULL;
    if (!it)
        return RBFT_OK;
    if (!cJSON_IsString(it) || !it->valuestring)
        return rbft_sf_bad_type(r, sec, key, "a string");
    *out = it->valuestring;
    return RBFT_OK;
}

rbft_status rbft_sf_copy_str(rbft_sf_reader *r, const char *sec, const char *key, const char *s,
                             char *dst, size_t cap)
{
    if (strlen(s) >= cap)
        return rbft_fail(r->err, RBFT_ERR_FORMAT, "scene file: '%s.%s' is too long (max %zu)",
                         sec, key, cap - 1);
    strcpy(dst, s);
    return RBFT_OK;
}

/* An array of exactly n numbers. */
rbft_status rbft_sf_get_vec(rbft_sf_reader *r, const cJSON *obj, const char *sec, const char *key,
                            int n, double *out, int *present)
{
    const cJSON *it = rbft_sf_member(obj, key), *e;
    char what[64];
    int i = 0;
    *present = it != NULL;
    if (!it)
        return RBFT_OK;
    snprintf(what, sizeof what, "an array of %d numbers", n);
    if (!cJSON_IsArray(it) || cJSON_GetArraySize(it) != n)
        return rbft_sf_bad_type(r, sec, key, what);
    for (e = it->child; e; e = e->next, ++i) {
        if (!cJSON_IsNumber(e) || !(fabs(e->valuedouble) <= FLT_MAX))
            return rbft_sf_bad_type(r, sec, key, what);
        out[i] = e->valuedouble;
    }
    return RBFT_OK;
}

/* An integer >= 0 up to 2^53 as a number, or any uint64 as a decimal string. */
rbft_status rbft_sf_get_u64(rbft_sf_reader *r, const cJSON *obj, const char *sec, const char *key,
                            uint64_t lo, uint64_t hi, uint64_t *out, int bit, rbft_set *set)
{
    const cJSON *it = rbft_sf_member(obj, key);
    char what[128];
    uint64_t v;
    if (!it)
        return RBFT_OK;
    snprintf(what, sizeof what, "an integer in [%llu, %llu] (a number or a decimal string)",
             (unsigned long long)lo, (unsigned long long)hi);
    if (cJSON_IsNumber(it)) {
        double d = it->valuedouble;
        if (d != floor(d) || d < 0.0 || d > 9007199254740992.0)
            return rbft_sf_bad_type(r, sec, key, what);
        v = (uint64_t)d;
    } else if (cJSON_IsString(it) && it->valuestring && it->valuestring[0]) {
        const char *s = it->valuestring;
        char *end = NULL;
        unsigned long long u;
        if (strspn(s, "0123456789") != strlen(s))
            return rbft_sf_bad_type(r, sec, key, what);
        errno = 0;
        u = strtoull(s, &end, 10);
        if (errno || *end)
            return rbft_sf_bad_type(r, sec, key, what);
        v = (uint64_t)u;
    } else {
        return rbft_sf_bad_type(r, sec, key, what);
    }
    if (v < lo || v > hi)
        return rbft_sf_bad_type(r, sec, key, what);
    *out = v;
    rbft_set_add(set, bit);
    return RBFT_OK;
}

/* true / false into *out (0/1), with bit in d->set when present. */
rbft_status rbft_sf_get_bool(rbft_sf_reader *r, const cJSON *obj, const char *sec, const char *key,
                             int *out, int bit, rbft_set *set)
{
    const cJSON *it = rbft_sf_member(obj, key);
    if (!it)
        return RBFT_OK;
    if (!cJSON_IsBool(it))
        return rbft_sf_bad_type(r, sec, key, "true or false");
    *out = cJSON_IsTrue(it) ? 1 : 0;
    rbft_set_add(set, bit);
    return RBFT_OK;
}

/* An array of field ids (integers 0..63) as a bit mask; [] = 0 (every field). */
rbft_status rbft_sf_get_fields(rbft_sf_reader *r, const cJSON *obj, const char *sec,
                               const char *key, uint64_t *mask, int bit, rbft_set *set)
{
    static const char what[] = "an array of field ids (integers in [0, 63]; [] = all)";
    const cJSON *it = rbft_sf_member(obj, key), *e;
    uint64_t m = 0;
    if (!it)
        return RBFT_OK;
    if (!cJSON_IsArray(it))
        return rbft_sf_bad_type(r, sec, key, what);
    for (e = it->child; e; e = e->next) {
        if (!cJSON_IsNumber(e) || e->valuedouble != floor(e->valuedouble) ||
            e->valuedouble < 0.0 || e->valuedouble > 63.0)
            return rbft_sf_bad_type(r, sec, key, what);
        m |= (uint64_t)1 << (int)e->valuedouble;
    }
    *mask = m;
    rbft_set_add(set, bit);
    return RBFT_OK;
}
