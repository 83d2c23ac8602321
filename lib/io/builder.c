/* The builder every reader feeds: it checks each particle as it arrives (so the
 * error names its line), stores floats only, and grows arrays geometrically (x1.5,
 * capped at max_particles) when no count is known. Readers that know the count
 * reserve it exactly, so peak memory is the final arrays plus one line. */
#include "io_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void io_builder_init(io_builder *b, const rbf_read_options *opt, rbf_io_error *err,
                     rbf_radius_mode radius_mode, int per_value, io_key_kind key_kind)
{
    memset(b, 0, sizeof *b);
    b->opt = opt;
    b->err = err;
    b->radius_mode = radius_mode;
    b->per_radius = radius_mode != RBF_RADIUS_CONSTANT;
    b->per_value = per_value;
    b->per_attribute = opt->attribute_column != NULL;
    b->key_kind = key_kind;
}

void io_builder_keep_labels(io_builder *b, int types)
{
    b->per_labels = b->opt->keep_labels || b->opt->select != NULL;
    b->label_types = types;
}

void io_label_copy(char *dst, size_t size, const char *s, size_t len)
{
    size_t n;
    while (len > 0 && (*s == ' ' || *s == '\t'))
        s++, len--;
    while (len > 0 && (s[len - 1] == ' ' || s[len - 1] == '\t'))
        len--;
    n = len < size - 1 ? len : size - 1;
    memcpy(dst, s, n);
    dst[n] = '\0';
}

rbf_status io_fail_attribute(rbf_io_error *err, unsigned long long line, const char *name,
                             const char *have)
{
    return io_fail(err, RBF_IO_ERR_MISSING, line,
                   "no attribute column '%.64s' (attribute_column, --color-by in the tools); "
                   "the file has: %.150s", name, have && have[0] ? have : "no named columns");
}

int io_column_component(const char *name, size_t *base_len, unsigned *k)
{
    const char *open = strchr(name, '[');
    unsigned long v = 0;
    size_t i;
    *k = 0;
    *base_len = strlen(name);
    if (!open)
        return 1;
    *base_len = (size_t)(open - name);
    for (i = 1; open[i] >= '0' && open[i] <= '9' && i < 5; i++)
        v = 10 * v + (unsigned long)(open[i] - '0');
    if (i == 1 || open[i] != ']' || open[i + 1] != '\0' || *base_len == 0)
        return 0;
    *k = (unsigned)v;
    return 1;
}

void io_builder_free(io_builder *b)
{
    free(b->xyz);
    free(b->xyz64);
    b->xyz64 = NULL;
    free(b->radius);
    free(b->value);
    free(b->attribute);
    free(b->key);
    free(b->labels);
    b->xyz = b->radius = b->value = b->attribute = NULL;
    b->key = NULL;
    b->labels = NULL;
    b->n = b->cap = 0;
}

static int grow(void **p, size_t count, size_t elem)
{
    void *q = realloc(*p, count * elem);
    if (!q)
        return -1;
    *p = q;
    return 0;
}

static rbf_status resize(io_builder *b, size_t cap)
{
    if ((b->opt->positions_double ? grow((void **)&b->xyz64, cap, 3 * sizeof(double))
                                  : grow((void **)&b->xyz, cap, 3 * sizeof(float))) ||
        (b->per_radius && grow((void **)&b->radius, cap, sizeof(float))) ||
        (b->per_value && grow((void **)&b->value, cap, sizeof(float))) ||
        (b->per_attribute && grow((void **)&b->attribute, cap, sizeof(float))) ||
        (b->key_kind != IO_KEY_NONE && grow((void **)&b->key, cap, sizeof(uint32_t))) ||
        (b->per_labels && grow((void **)&b->labels, cap, sizeof(rbf_atom_label))))
        return io_fail(b->err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for %zu particles",
                       cap);
    b->cap = cap;
    return RBF_OK;
}

rbf_status io_builder_reserve(io_builder *b, size_t n)
{
    if (n > b->opt->max_particles)
        return io_fail(b->err, RBF_IO_ERR_TOO_LARGE, 0,
                       "%zu particles exceed the limit of %zu (max_particles)", n,
                       b->opt->max_particles);
    return n <= b->cap ? RBF_OK : resize(b, n ? n : 1);
}

size_t io_plausible_count(const io_source *src, unsigned long long count)
{
    return (size_t)(src->size_known || count < 65536 ? count : 65536);
}

rbf_status io_element_radius(io_builder *b, int z, const char *symbol, unsigned long long line,
                             float *r)
{
    int vdw = b->radius_mode == RBF_RADIUS_VDW;
    float t = vdw ? rbf_element_vdw_radius(z) : rbf_element_covalent_radius(z);
    if (t <= 0.0f) {
        if (!b->opt->unknown_element_ok) {
            if (z == 0)
                return io_fail(b->err, RBF_IO_ERR_UNKNOWN_ELEMENT, line,
                               "unknown element '%s'" IO_UNKNOWN_HINT, symbol ? symbol : "?");
            return io_fail(b->err, RBF_IO_ERR_UNKNOWN_ELEMENT, line,
                           "element %s has no %s radius in the tables" IO_UNKNOWN_HINT,
                           rbf_element_symbol(z),
                           vdw ? "van der Waals" : "covalent");
        }
        t = b->opt->radius;
    }
    *r = t * b->opt->radius_scale;
    return RBF_OK;
}

rbf_status io_check_particle(io_builder *b, size_t i, unsigned long long record)
{
    static const char axis[3] = {'x', 'y', 'z'};
    int k;
    for (k = 0; k < 3; k++)
        if (!isfinite(IO_POS(b, i, k)))
            return io_fail(b->err, RBF_ERR_NONFINITE_POSITION, record,
                           "coordinate %c = %g is not a finite %s", axis[k], IO_POS(b, i, k),
                           b->xyz64 ? "double" : "float");
    if (b->per_radius && !(isfinite(b->radius[i]) && b->radius[i] > 0.0f))
        return io_fail(b->err, RBF_ERR_BAD_RADIUS, record,
                       "radius %g is not positive and finite", (double)b->radius[i]);
    if (b->per_value && !isfinite(b->value[i]))
        return io_fail(b->err, RBF_ERR_NONFINITE_VALUE, record, "value %g is not finite",
                       (double)b->value[i]);
    if (b->per_attribute && !isfinite(b->attribute[i]))
        return io_fail(b->err, RBF_ERR_NONFINITE_VALUE, record,
                       "attribute '%.64s' = %g is not finite", b->opt->attribute_column,
                       (double)b->attribute[i]);
    return RBF_OK;
}

int io_builder_virtual_site(io_builder *b, io_atom *a)
{
    if (!b->opt->keep_virtual_sites) {
        b->virtual_sites++;
        return 1;
    }
    a->virtual_site = 1;
    a->z = 0; /* element X, whatever the name suggests */
    return 0;
}

rbf_status io_builder_add(io_builder *b, const io_atom *a, unsigned long long line)
{
    size_t i = b->n;
    rbf_status st;
    int k;
    if (i == b->cap) {
        size_t cap = b->cap < 4096 ? 4096 : b->cap + b->cap / 2;
        if (i >= b->opt->max_particles)
            return io_fail(b->err, RBF_IO_ERR_TOO_LARGE, line,
                           "more than %zu particles (max_particles)", b->opt->max_particles);
        if (cap > b->opt->max_particles)
            cap = b->opt->max_particles;
        if ((st = resize(b, cap)) != RBF_OK)
            return st;
    }
    for (k = 0; k < 3; k++) {
        if (b->xyz64)
            b->xyz64[3 * i + k] = a->xyz[k];
        else
            b->xyz[3 * i + k] = (float)a->xyz[k];
    }
    if (b->per_radius) {
        if (a->virtual_site) {
            b->radius[i] = b->opt->radius * b->opt->radius_scale;
        } else if (b->radius_mode == RBF_RADIUS_COVALENT || b->radius_mode == RBF_RADIUS_VDW) {
            if ((st = io_element_radius(b, a->z, NULL, line, &b->radius[i])) != RBF_OK)
                return st;
        } else {
            b->radius[i] = (float)(a->radius * b->opt->radius_scale);
        }
    }
    if (b->per_value)
        b->value[i] = (float)a->value;
    if (b->per_attribute)
        b->attribute[i] = (float)a->attribute;
    if (b->key_kind == IO_KEY_ELEMENT)
        b->key[i] = (uint32_t)a->z;
    else if (b->key_kind == IO_KEY_TYPE || b->key_kind == IO_KEY_INDEX)
        b->key[i] = a->type;
    if (b->per_labels) {
        rbf_atom_label *l = &b->labels[i];
        if (a->label) {
            *l = *a->label;
        } else {
            memset(l, 0, sizeof *l);
            l->index = (uint32_t)i;
        }
        l->z = (uint16_t)(a->z > 0 && a->z < 65536 ? a->z : 0);
        l->type = b->label_types ? a->type : 0;
    }
    if ((st = io_check_particle(b, i, line)) != RBF_OK)
        return st;
    b->n = i + 1;
    return RBF_OK;
}
