/* Turns per-particle keys (atomic numbers or LAMMPS types) into dense field ids
 * ordered by key, so "Si" is field 0 and "O" field 1... in every file that holds
 * both: ordering by first appearance would make transfer functions file-dependent. */
#include "io_internal.h"

#include <stdlib.h>
#include <string.h>

#define IO_MAX_FIELDS 65536u /* beyond this a "type" column is surely not a type */

static char *dup_name(const char *s)
{
    char *d = (char *)malloc(strlen(s) + 1);
    if (d)
        strcpy(d, s);
    return d;
}

static size_t lower_bound(const uint32_t *a, size_t n, uint32_t v)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (a[mid] < v)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* Sorted distinct keys into *out (caller frees). */
static rbf_status distinct_keys(io_builder *b, uint32_t **out, size_t *count)
{
    uint32_t *set = NULL;
    size_t n = 0, cap = 0, i;
    for (i = 0; i < b->n; i++) {
        uint32_t v = b->key[i];
        size_t at = lower_bound(set, n, v);
        if (at < n && set[at] == v)
            continue;
        if (n == IO_MAX_FIELDS) {
            free(set);
            return io_fail(b->err, RBF_IO_ERR_TOO_LARGE, 0,
                           "more than %u distinct types: use one field", IO_MAX_FIELDS);
        }
        if (n == cap) {
            uint32_t *g = (uint32_t *)realloc(set, (cap ? 2 * cap : 16) * sizeof *set);
            if (!g) {
                free(set);
                return io_fail(b->err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
            }
            set = g;
            cap = cap ? 2 * cap : 16;
        }
        memmove(set + at + 1, set + at, (n - at) * sizeof *set);
        set[at] = v;
        n++;
    }
    *out = set;
    *count = n;
    return RBF_OK;
}

static rbf_status name_fields(io_builder *b, const uint32_t *keys, size_t count,
                              rbf_particle_data *out)
{
    size_t f;
    out->field_names = (char **)calloc(count, sizeof(char *));
    if (!out->field_names)
        return io_fail(b->err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
    out->num_fields = (uint32_t)count;
    for (f = 0; f < count; f++) {
        char buf[32];
        if (b->key_kind == IO_KEY_ELEMENT)
            snprintf(buf, sizeof buf, "%s", rbf_element_symbol((int)keys[f]));
        else if (b->key_kind == IO_KEY_TYPE)
            snprintf(buf, sizeof buf, "type %lu", (unsigned long)keys[f]);
        else if (b->key_kind == IO_KEY_INDEX)
            snprintf(buf, sizeof buf, "field %lu", (unsigned long)f);
        else
            snprintf(buf, sizeof buf, "all");
        if (!(out->field_names[f] = dup_name(buf)))
            return io_fail(b->err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
    }
    return RBF_OK;
}

static void shrink(void **p, size_t bytes)
{
    void *q;
    if (*p && bytes && (q = realloc(*p, bytes)) != NULL)
        *p = q;
}

rbf_status io_builder_finish(io_builder *b, rbf_format format, rbf_particle_data *out)
{
    uint32_t *keys = NULL, all = 0;
    size_t count = 1, i;
    rbf_status st;
    memset(out, 0, sizeof *out);
    if (b->n == 0)
        return io_fail(b->err, RBF_ERR_NO_PARTICLES, 0, "no particles found");
    shrink((void **)&b->xyz, b->n * 3 * sizeof(float));
    shrink((void **)&b->xyz64, b->n * 3 * sizeof(double));
    shrink((void **)&b->radius, b->n * sizeof(float));
    shrink((void **)&b->value, b->n * sizeof(float));
    shrink((void **)&b->attribute, b->n * sizeof(float));
    shrink((void **)&b->key, b->n * sizeof(uint32_t));
    shrink((void **)&b->labels, b->n * sizeof(rbf_atom_label));
    if (b->key_kind == IO_KEY_INDEX) { /* ids as given: fields 0 .. the largest */
        for (i = 0; i < b->n; i++)
            count = b->key[i] >= count ? (size_t)b->key[i] + 1 : count;
        if (count > IO_MAX_FIELDS)
            return io_fail(b->err, RBF_IO_ERR_TOO_LARGE, 0, "field id %zu: ids must be below %u",
                           count - 1, IO_MAX_FIELDS);
    } else if (b->key_kind != IO_KEY_NONE) {
        if ((st = distinct_keys(b, &keys, &count)) != RBF_OK)
            return st;
        for (i = 0; i < b->n; i++)
            b->key[i] = (uint32_t)lower_bound(keys, count, b->key[i]);
    }
    st = name_fields(b, keys ? keys : &all, count, out);
    free(keys);
    if (st != RBF_OK) {
        rbf_particle_data_free(out);
        return st;
    }
    if (count == 1) { /* one field needs no ids */
        free(b->key);
        b->key = NULL;
    }
    out->n = b->n;
    out->xyz = b->xyz;
    out->xyz64 = b->xyz64;
    out->radius = b->radius;
    out->value = b->value;
    out->attribute = b->attribute;
    out->field = b->key;
    out->labels = b->labels;
    out->virtual_sites = b->virtual_sites;
    out->const_radius = b->opt->radius * b->opt->radius_scale;
    out->const_value = b->opt->value;
    out->format = format;
    b->xyz = b->radius = b->value = b->attribute = NULL;
    b->xyz64 = NULL;
    b->key = NULL;
    b->labels = NULL;
    b->n = b->cap = 0;
    return RBF_OK;
}
