/* The raw particle file ".rbfp" (rbfvol_io.h: RBF_FORMAT_RAW; layout in
 * docs/formats.md), the tools' own dump of generated or converted particles.
 * The length the header implies is compared with the file's size before
 * anything is allocated: a 32-byte file claiming 2^28 particles costs nothing.
 * A compressed file has no known size; its reads then prove the length. */
#include "io_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RBFP_VERSION 1u
#define RBFP_HEADER 32u
#define RBFP_RADIUS 1u /* flag bits: per-particle radius, value, field id */
#define RBFP_VALUE 2u
#define RBFP_FIELD 4u
/* Far above what a scene renders (64) or a sample set tells apart (256), and
 * small enough that naming the fields costs nothing (a header claiming 2^32
 * fields used to take minutes to name them). */
#define RBFP_MAX_FIELDS 65536u

static uint32_t get_u32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static float get_f32(const unsigned char *p)
{
    uint32_t u = get_u32(p);
    float f;
    memcpy(&f, &u, 4);
    return f;
}

/* count little-endian 4-byte words into dst (floats or uint32 alike). */
static int read_words(io_source *src, void *dst, size_t count)
{
    unsigned char *b = (unsigned char *)dst;
    size_t i;
    if (io_source_read(src, dst, 4 * count) != 4 * count)
        return 0;
    for (i = 0; i < count; ++i, b += 4) { /* a no-op on little-endian hosts */
        uint32_t u = get_u32(b);
        memcpy(b, &u, 4);
    }
    return 1;
}

/* Names as the other readers give them: "all" for one field, else "field k". */
static rbf_status name_fields(rbf_particle_data *out)
{
    uint32_t f;
    out->field_names = (char **)calloc(out->num_fields, sizeof *out->field_names);
    if (!out->field_names)
        return RBF_ERR_OUT_OF_MEMORY;
    for (f = 0; f < out->num_fields; ++f) {
        char buf[24];
        snprintf(buf, sizeof buf, out->num_fields == 1 ? "all" : "field %lu", (unsigned long)f);
        if (!(out->field_names[f] = (char *)malloc(strlen(buf) + 1)))
            return RBF_ERR_OUT_OF_MEMORY;
        strcpy(out->field_names[f], buf);
    }
    return RBF_OK;
}

/* Every particle's position finite, radius > 0 and value finite, ids below
 * num_fields; particle i is number base + i of the file (a range's first). */
static rbf_status check_particles(const rbf_particle_data *d, size_t base, rbf_io_error *err)
{
    size_t i, j;
    for (i = 0; i < d->n; ++i) {
        j = base + i;
        const float *x = d->xyz + 3 * i;
        if (!(isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2])))
            return io_fail(err, RBF_ERR_NONFINITE_POSITION, j + 1, "particle %zu has a bad "
                           "position (not finite)", j);
        if (d->radius && !(isfinite(d->radius[i]) && d->radius[i] > 0))
            return io_fail(err, RBF_ERR_BAD_RADIUS, j + 1, "particle %zu has a bad radius "
                           "(must be finite and > 0)", j);
        if (d->value && !isfinite(d->value[i]))
            return io_fail(err, RBF_ERR_NONFINITE_VALUE, j + 1, "particle %zu has a bad value "
                           "(not finite)", j);
    }
    if (!d->radius && !(isfinite(d->const_radius) && d->const_radius > 0))
        return io_fail(err, RBF_ERR_BAD_RADIUS, 0, "the constant radius is %g: radii must be "
                       "finite and > 0", (double)d->const_radius);
    if (!d->value && !isfinite(d->const_value))
        return io_fail(err, RBF_ERR_NONFINITE_VALUE, 0, "the constant value is %g: values must "
                       "be finite", (double)d->const_value);
    for (i = 0; d->field && i < d->n; ++i)
        if (d->field[i] >= d->num_fields)
            return io_fail(err, RBF_IO_ERR_PARSE, base + i + 1, "field id %u of particle %zu "
                           ">= num_fields %u", d->field[i], base + i, d->num_fields);
    return RBF_OK;
}

/* The header's checks; *n and *flags out. A range read (whole 0) checks
 * max_particles against its own count, not the file's. */
static rbf_status read_header(io_source *src, const rbf_read_options *opt, int whole,
                              rbf_particle_data *out, uint64_t *n, uint32_t *flags,
                              rbf_io_error *err)
{
    unsigned char h[RBFP_HEADER];
    uint32_t version;
    uint64_t expect;
    if (io_source_read(src, h, sizeof h) != sizeof h)
        return io_fail(err, RBF_IO_ERR_TRUNCATED, 0, "truncated header (need %u bytes)",
                       RBFP_HEADER);
    if (memcmp(h, "RBFP", 4) != 0)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "bad magic (not an RBFP file)");
    version = get_u32(h + 4);
    *n = (uint64_t)get_u32(h + 8) | (uint64_t)get_u32(h + 12) << 32;
    *flags = get_u32(h + 16);
    out->num_fields = get_u32(h + 20);
    out->const_radius = get_f32(h + 24);
    out->const_value = get_f32(h + 28);
    if (version != RBFP_VERSION)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "unsupported version %u (expected %u)",
                       version, RBFP_VERSION);
    if (*flags & ~7u)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "unknown flag bits 0x%x", *flags);
    if (*n == 0 || (whole && *n > (uint64_t)opt->max_particles))
        return io_fail(err, RBF_IO_ERR_TOO_LARGE, 0, "particle count %llu out of range "
                       "[1, %llu]", (unsigned long long)*n,
                       (unsigned long long)opt->max_particles);
    if (out->num_fields == 0)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "num_fields is 0");
    if (out->num_fields > RBFP_MAX_FIELDS)
        return io_fail(err, RBF_IO_ERR_TOO_LARGE, 0, "num_fields %u is more than %u",
                       out->num_fields, RBFP_MAX_FIELDS);
    expect = RBFP_HEADER + *n * (12u + 4u * (uint64_t)(((*flags & RBFP_RADIUS) != 0) +
                                                        ((*flags & RBFP_VALUE) != 0) +
                                                        ((*flags & RBFP_FIELD) != 0)));
    if (src->size_known && src->size != expect)
        return io_fail(err, src->size < expect ? RBF_IO_ERR_TRUNCATED : RBF_IO_ERR_FORMAT, 0,
                       "%s (header says %llu particles, %llu bytes; the file has %llu)",
                       src->size < expect ? "truncated" : "trailing bytes",
                       (unsigned long long)*n, (unsigned long long)expect, src->size);
    return RBF_OK;
}

/* Reads count words of each particle's section (per words per particle; the
 * section starts at byte *at) for particles [first, first + count) of n: a
 * seek to the range unless the whole file is read in order. */
static int read_section(io_source *src, const io_range *r, uint64_t *at, uint64_t n,
                        unsigned per, void *dst, size_t first, size_t count, rbf_io_error *err)
{
    uint64_t start = *at + 4u * per * (uint64_t)first;
    *at += 4u * per * n;
    if (!r->whole && io_source_seek(src, start, err) != RBF_OK)
        return 0;
    return read_words(src, dst, (size_t)per * count);
}

rbf_status io_read_rbfp_range(io_source *src, const rbf_read_options *opt, io_range *r,
                              rbf_particle_data *out, rbf_io_error *err)
{
    uint64_t n = 0, at = RBFP_HEADER;
    uint32_t flags = 0;
    unsigned char extra;
    rbf_status st;
    size_t first, count;
    if ((st = read_header(src, opt, r->whole, out, &n, &flags, err)) != RBF_OK ||
        (st = io_range_apply(r, n, opt, err)) != RBF_OK || r->count_only)
        return st;
    first = (size_t)r->first;
    count = (size_t)r->count;
    out->format = RBF_FORMAT_RAW;
    out->xyz = (float *)malloc(3 * count * sizeof *out->xyz);
    if (flags & RBFP_RADIUS)
        out->radius = (float *)malloc(count * sizeof *out->radius);
    if (flags & RBFP_VALUE)
        out->value = (float *)malloc(count * sizeof *out->value);
    if (flags & RBFP_FIELD)
        out->field = (uint32_t *)malloc(count * sizeof *out->field);
    if (!out->xyz || (!out->radius && (flags & RBFP_RADIUS)) ||
        (!out->value && (flags & RBFP_VALUE)) || (!out->field && (flags & RBFP_FIELD)) ||
        name_fields(out) != RBF_OK)
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for %zu particles", count);
    if (!read_section(src, r, &at, n, 3, out->xyz, first, count, err) ||
        (out->radius && !read_section(src, r, &at, n, 1, out->radius, first, count, err)) ||
        (out->value && !read_section(src, r, &at, n, 1, out->value, first, count, err)) ||
        (out->field && !read_section(src, r, &at, n, 1, out->field, first, count, err)))
        return io_fail(err, RBF_IO_ERR_TRUNCATED, 0, "truncated (header says %llu particles)",
                       (unsigned long long)n);
    if (r->whole && io_source_read(src, &extra, 1) == 1)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "trailing bytes after %llu particles",
                       (unsigned long long)n);
    out->n = count;
    if (out->num_fields > 1 && !out->field) /* every particle in field 0 of several */
        out->field = (uint32_t *)calloc(count, sizeof *out->field);
    if (out->num_fields > 1 && !out->field)
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for %zu field ids", count);
    return check_particles(out, first, err);
}

rbf_status io_read_rbfp(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                        rbf_io_error *err)
{
    io_range whole = io_range_whole();
    return io_read_rbfp_range(src, opt, &whole, out, err);
}
