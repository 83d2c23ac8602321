/* NumPy .npy (format versions 1-3): little-endian float32/float64 in C order;
 * positions N x 3 from the main file, optional N values and N radii from files
 * named in the options. Data is converted in 64 KiB chunks, so float64 input
 * costs no double-size copy. */
#include "io_internal.h"

#include <stdlib.h>
#include <string.h>

typedef struct npy_array {
    char kind;                  /* 'f' float, 'i' signed, 'u' unsigned integer */
    int elsize;                 /* 4 or 8 (floats), 1, 2, 4 or 8 (integers) */
    int ndim;
    unsigned long long shape[2];
} npy_array;

/* Finds 'key': in the header dict and returns the text after the colon. */
static const char *dict_value(const char *h, const char *key)
{
    const char *p = h;
    size_t k = strlen(key);
    while ((p = strstr(p, key)) != NULL) {
        if (p > h && (p[-1] == '\'' || p[-1] == '"') && (p[k] == '\'' || p[k] == '"')) {
            const char *q = p + k + 1;
            while (*q == ' ')
                q++;
            if (*q == ':') {
                q++;
                while (*q == ' ')
                    q++;
                return q;
            }
        }
        p += k; /* still inside the string: the whole key matched there */
    }
    return NULL;
}

static rbf_status parse_dict(const char *h, npy_array *a, rbf_io_error *err)
{
    const char *d = dict_value(h, "descr"), *f = dict_value(h, "fortran_order"),
               *s = dict_value(h, "shape");
    if (!d || !f || !s || (*d != '\'' && *d != '"') || *s != '(')
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "npy header lacks descr, fortran_order or shape");
    /* the descr string itself, up to its closing quote: '<f4x' is not '<f4' */
    char dtype[16];
    size_t len = 0;
    while (d[1 + len] && d[1 + len] != d[0] && len < sizeof dtype - 1) {
        dtype[len] = d[1 + len];
        len++;
    }
    dtype[len] = '\0';
    if (d[1 + len] != d[0])
        return io_fail(err, RBF_IO_ERR_FORMAT, 0,
                       "npy descr is not a dtype string of at most %zu characters",
                       sizeof dtype - 2);
    if (strcmp(dtype, "<f4") == 0 || strcmp(dtype, "<f8") == 0) {
        a->kind = 'f';
        a->elsize = dtype[2] - '0';
    } else if (len == 3 && (dtype[0] == '<' || dtype[0] == '|') &&
               (dtype[1] == 'i' || dtype[1] == 'u') &&
               (dtype[2] == '1' || dtype[2] == '2' || dtype[2] == '4' || dtype[2] == '8')) {
        a->kind = dtype[1]; /* integers: field ids only (checked by the caller) */
        a->elsize = dtype[2] - '0';
    } else if (dtype[0] == '>' && dtype[1] == 'f') {
        return io_fail(err, RBF_IO_ERR_FORMAT, 0,
                       "big-endian array (dtype '%s'): save it with arr.astype('<f4')", dtype);
    } else {
        for (size_t i = 0; i < len; ++i) /* the message stays printable */
            if (dtype[i] < ' ' || dtype[i] > '~')
                dtype[i] = '?';
        return io_fail(err, RBF_IO_ERR_FORMAT, 0,
                       "dtype '%s' is not float32 or float64 (use arr.astype('float32'))", dtype);
    }
    if (strncmp(f, "False", 5) != 0)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0,
                       "Fortran-order array: save np.ascontiguousarray(arr) instead");
    a->ndim = 0;
    for (s++;;) {
        char *end;
        unsigned long long v;
        while (*s == ' ')
            s++;
        if (*s == ')')
            break;
        if (*s < '0' || *s > '9' || a->ndim == 2)
            return io_fail(err, RBF_IO_ERR_FORMAT, 0, "shape must be (N,) or (N, k)");
        v = strtoull(s, &end, 10);
        a->shape[a->ndim++] = v;
        s = end;
        while (*s == ' ')
            s++;
        if (*s == ',')
            s++;
    }
    if (a->ndim == 0)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "scalar array: need (N,) or (N, k)");
    if (a->ndim == 1)
        a->shape[1] = 1;
    return RBF_OK;
}

static unsigned long long le(const unsigned char *p, int n)
{
    unsigned long long v = 0;
    while (n--)
        v = (v << 8) | p[n];
    return v;
}

/* The header; a range read (whole 0) leaves max_particles to its own count. */
static rbf_status read_header(io_source *src, const rbf_read_options *opt, int whole,
                              npy_array *a, rbf_io_error *err)
{
    unsigned char pre[12];
    unsigned long long hlen;
    int lenbytes;
    char *h;
    rbf_status st;
    if (io_source_read(src, pre, 8) != 8 || memcmp(pre, "\x93NUMPY", 6) != 0)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "not a .npy file (wrong magic)");
    if (pre[6] < 1 || pre[6] > 3)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "npy format version %d is not 1, 2 or 3",
                       pre[6]);
    lenbytes = pre[6] == 1 ? 2 : 4;
    if (io_source_read(src, pre + 8, (size_t)lenbytes) != (size_t)lenbytes)
        return io_fail(err, RBF_IO_ERR_TRUNCATED, 0, "file ends inside the npy header");
    hlen = le(pre + 8, lenbytes);
    if (hlen > (1u << 20))
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "npy header of %llu bytes is implausible",
                       hlen);
    if (!(h = (char *)malloc((size_t)hlen + 1)))
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory");
    if (io_source_read(src, h, (size_t)hlen) != hlen) {
        free(h);
        return io_fail(err, RBF_IO_ERR_TRUNCATED, 0, "file ends inside the npy header");
    }
    h[hlen] = '\0';
    st = parse_dict(h, a, err);
    free(h);
    if (st != RBF_OK)
        return st;
    if ((whole && a->shape[0] > opt->max_particles) || a->shape[1] > 3)
        return io_fail(err, RBF_IO_ERR_TOO_LARGE, 0, "shape (%llu, %llu) is too large",
                       a->shape[0], a->shape[1]);
    if (src->size_known &&
        src->size - src->consumed < a->shape[0] * a->shape[1] * (unsigned)a->elsize)
        return io_fail(err, RBF_IO_ERR_TRUNCATED, 0,
                       "shape (%llu, %llu) needs %llu data bytes, the file has %llu",
                       a->shape[0], a->shape[1], a->shape[0] * a->shape[1] * a->elsize,
                       src->size - src->consumed);
    return RBF_OK;
}

/* Reads count numbers into dst as float, or into dst64 as double when it is set. */
static rbf_status read_numbers(io_source *src, const npy_array *a, float *dst, double *dst64,
                               size_t count, rbf_io_error *err)
{
    unsigned char buf[1 << 16];
    size_t per = sizeof buf / (size_t)a->elsize, done = 0;
    while (done < count) {
        size_t n = count - done < per ? count - done : per, i;
        if (io_source_read(src, buf, n * (size_t)a->elsize) != n * (size_t)a->elsize)
            return io_fail(err, RBF_IO_ERR_TRUNCATED, done / (a->shape[1] ? a->shape[1] : 1) + 1,
                           "file ends inside the array data");
        for (i = 0; i < n; i++) {
            unsigned long long bits = le(buf + i * (size_t)a->elsize, a->elsize);
            double d;
            if (a->kind == 'u') {
                d = (double)bits;
            } else if (a->kind == 'i') { /* sign-extend from elsize bytes */
                int shift = 64 - 8 * a->elsize;
                d = (double)((long long)(bits << shift) >> shift);
            } else if (a->elsize == 4) {
                uint32_t u = (uint32_t)bits;
                float f;
                memcpy(&f, &u, 4);
                d = f;
            } else {
                memcpy(&d, &bits, 8);
            }
            if (dst64)
                dst64[done + i] = d;
            else
                dst[done + i] = (float)d;
        }
        done += n;
    }
    return RBF_OK;
}

/* Rows [first, first + count) of an array of `cols` numbers per row, from the
 * source standing at its data: a seek there unless the whole array is read. */
static rbf_status read_rows(io_source *src, const npy_array *a, const io_range *r, int cols,
                            float *dst, double *dst64, rbf_io_error *err)
{
    rbf_status st;
    if (!r->whole &&
        (st = io_source_seek(src, src->consumed + r->first * (unsigned long long)cols *
                                                      (unsigned)a->elsize, err)) != RBF_OK)
        return st;
    return read_numbers(src, a, dst, dst64, (size_t)r->count * (size_t)cols, err);
}

/* Reads rows r of an N-vector (N = r->total) from a second .npy file (values,
 * radii, field ids: ints ok); errors name it. */
static rbf_status read_vector(const char *path, const rbf_read_options *opt, const io_range *r,
                              int ints_ok, float *dst, rbf_io_error *err)
{
    const size_t n = (size_t)r->total;
    rbf_io_error e;
    io_source src;
    npy_array a;
    rbf_status st;
    io_error_reset(&e, path);
    if ((st = io_source_open(&src, path, &e)) == RBF_OK) {
        if ((st = read_header(&src, opt, r->whole, &a, &e)) == RBF_OK) {
            if (a.kind != 'f' && !ints_ok)
                st = io_fail(&e, RBF_IO_ERR_FORMAT, 0, "an integer dtype, not float32 or "
                             "float64: save values and radii as arr.astype('float32')");
            else if (a.shape[1] != 1 || a.shape[0] != n)
                st = io_fail(&e, RBF_ERR_SIZE_MISMATCH, 0,
                             "shape (%llu, %llu) does not match %zu positions", a.shape[0],
                             a.shape[1], n);
            else
                st = read_rows(&src, &a, r, 1, dst, NULL, &e);
        }
        io_source_close(&src);
    }
    if (st != RBF_OK)
        *err = e;
    return st;
}

/* Field ids from a side file: integers (any integer dtype, or floats with
 * integral values) in [0, 65536). The ids land in keys as they are. */
static rbf_status read_field_ids(const char *path, const rbf_read_options *opt,
                                 const io_range *r, uint32_t *keys, rbf_io_error *err)
{
    const size_t n = (size_t)r->count;
    float *v = (float *)malloc(n * sizeof *v + 1);
    rbf_status st;
    size_t i;
    if (!v)
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for %zu field ids", n);
    st = read_vector(path, opt, r, 1, v, err);
    for (i = 0; st == RBF_OK && i < n; i++) {
        if (!(v[i] >= 0.0f && v[i] < 65536.0f && v[i] == (float)(uint32_t)v[i])) {
            io_error_reset(err, path);
            st = io_fail(err, RBF_ERR_BAD_PARAMETER, (unsigned long long)i + 1,
                         "field id %g is not an integer in [0, 65535]", (double)v[i]);
        } else {
            keys[i] = (uint32_t)v[i];
        }
    }
    free(v);
    return st;
}

rbf_status io_read_npy_range(io_source *src, const char *path, const rbf_read_options *opt,
                             io_range *r, rbf_particle_data *out, rbf_io_error *err)
{
    io_builder b;
    npy_array a;
    rbf_radius_mode rm = opt->radius_mode;
    rbf_status st;
    size_t i, n;
    if (rm == RBF_RADIUS_AUTO)
        rm = opt->npy_radii ? RBF_RADIUS_COLUMN : RBF_RADIUS_CONSTANT;
    if (rm != RBF_RADIUS_CONSTANT && (rm != RBF_RADIUS_COLUMN || !opt->npy_radii))
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0,
                       "npy radii come from options.npy_radii (or a constant)");
    if (opt->value_mode != RBF_VALUE_CONSTANT && !opt->npy_values)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "npy values come from options.npy_values");
    if (opt->field_mode != RBF_FIELD_ONE && !(opt->field_mode == RBF_FIELD_TYPE && opt->npy_fields))
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "npy input has no elements or types "
                       "(per-particle field ids come from options.npy_fields)");
    if (opt->attribute_column)
        return io_fail_attribute(err, 0, opt->attribute_column, "no named columns (.npy)");
    if (!path && (opt->npy_radii || opt->npy_values || opt->npy_fields))
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "npy_radii/npy_values/npy_fields need files");
    if (src->compression)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "compressed .npy is not read: decompress "
                       "it (or save with np.save, uncompressed)");
    /* field ids name num_fields = the largest id + 1 of the whole file */
    if (!r->whole && opt->npy_fields)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "options.npy_fields: per-particle field "
                       "ids are not read by range (their count of fields needs every id)");
    if ((st = read_header(src, opt, r->whole, &a, err)) != RBF_OK)
        return st;
    if (a.kind != 'f')
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "positions of an integer dtype, not "
                       "float32 or float64: save arr.astype('float32')");
    if (a.shape[1] != 3)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "positions must have shape (N, 3), not "
                       "(%llu, %llu)", a.shape[0], a.shape[1]);
    if ((st = io_range_apply(r, a.shape[0], opt, err)) != RBF_OK || r->count_only)
        return st;
    n = (size_t)r->count;
    io_builder_init(&b, opt, err, rm, opt->value_mode != RBF_VALUE_CONSTANT,
                    opt->npy_fields ? IO_KEY_INDEX : IO_KEY_NONE);
    if ((st = io_builder_reserve(&b, n)) == RBF_OK &&
        (st = read_rows(src, &a, r, 3, b.xyz, b.xyz64, err)) == RBF_OK && b.per_radius)
        st = read_vector(opt->npy_radii, opt, r, 0, b.radius, err);
    if (st == RBF_OK && b.per_value)
        st = read_vector(opt->npy_values, opt, r, 0, b.value, err);
    if (st == RBF_OK && opt->npy_fields)
        st = read_field_ids(opt->npy_fields, opt, r, b.key, err);
    for (i = 0; st == RBF_OK && i < n; i++) {
        if (b.per_radius)
            b.radius[i] *= opt->radius_scale;
        st = io_check_particle(&b, i, r->first + i + 1);
        if (st == RBF_ERR_BAD_RADIUS || st == RBF_ERR_NONFINITE_VALUE) {
            rbf_io_error e = *err; /* name the file that holds the bad number */
            io_error_reset(err, st == RBF_ERR_BAD_RADIUS ? opt->npy_radii : opt->npy_values);
            io_fail(err, st, e.line, "%s", e.message);
        }
    }
    b.n = n;
    if (st == RBF_OK)
        st = io_builder_finish(&b, RBF_FORMAT_NPY, out);
    io_builder_free(&b);
    return st;
}

rbf_status io_read_npy(io_source *src, const char *path, const rbf_read_options *opt,
                       rbf_particle_data *out, rbf_io_error *err)
{
    io_range whole = io_range_whole();
    return io_read_npy_range(src, path, opt, &whole, out, err);
}
