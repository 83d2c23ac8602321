/* Periodic cells: positions wrapped into a frame's cell, and images of the cell
 * (rbf_particle_data_wrap, rbf_particle_data_replicate; the read options wrap and
 * replicate apply them to every frame read). Geometry in double precision. */
#include "io_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The cell a frame needs: one, finite, of nonzero volume; inv gets the inverse of
 * the matrix whose rows are a, b, c (fractional s = (x - origin) inv). */
static rbf_status check_cell(const rbf_particle_data *d, const char *what, double inv[3][3],
                             rbf_io_error *err)
{
    const double(*m)[3] = d->cell;
    double det;
    int i, j;
    if (!d->has_cell)
        return io_fail(err, RBF_IO_ERR_MISSING, 0,
                       "%s needs a periodic cell and this %s frame has none (cells come from "
                       "PDB CRYST1, GRO box lines, extended XYZ Lattice=, LAMMPS boxes, DCD, "
                       "TRR, XTC, NetCDF, POSCAR and XDATCAR)", what, rbf_format_name(d->format));
    for (i = 0; i < 9; i++)
        if (!isfinite(m[i / 3][i % 3]) || !isfinite(d->cell_origin[i % 3]))
            return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "%s: the cell is not finite", what);
    inv[0][0] = m[1][1] * m[2][2] - m[1][2] * m[2][1];
    inv[0][1] = m[0][2] * m[2][1] - m[0][1] * m[2][2];
    inv[0][2] = m[0][1] * m[1][2] - m[0][2] * m[1][1];
    inv[1][0] = m[1][2] * m[2][0] - m[1][0] * m[2][2];
    inv[1][1] = m[0][0] * m[2][2] - m[0][2] * m[2][0];
    inv[1][2] = m[0][2] * m[1][0] - m[0][0] * m[1][2];
    inv[2][0] = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    inv[2][1] = m[0][1] * m[2][0] - m[0][0] * m[2][1];
    inv[2][2] = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    det = m[0][0] * inv[0][0] + m[0][1] * inv[1][0] + m[0][2] * inv[2][0];
    if (!(fabs(det) > 0.0) || !isfinite(det))
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0,
                       "%s: the cell has zero volume (its edge vectors are coplanar)", what);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            inv[i][j] /= det;
    return RBF_OK;
}

/* what names the caller's option in messages */
static rbf_status wrap(rbf_particle_data *d, const char *what, rbf_io_error *err)
{
    double inv[3][3];
    size_t i;
    rbf_status st;
    if (!d)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "data is NULL");
    if ((st = check_cell(d, what, inv, err)) != RBF_OK)
        return st;
    for (i = 0; i < d->n; i++) {
        double x[3], s[3];
        int k;
        for (k = 0; k < 3; k++)
            x[k] = (d->xyz64 ? d->xyz64[3 * i + k] : (double)d->xyz[3 * i + k]) -
                   d->cell_origin[k];
        for (k = 0; k < 3; k++) {
            s[k] = x[0] * inv[0][k] + x[1] * inv[1][k] + x[2] * inv[2][k];
            s[k] -= floor(s[k]);
            if (s[k] >= 1.0) /* -1e-17 - floor gives 1 in double */
                s[k] = 0.0;
        }
        for (k = 0; k < 3; k++) {
            const double v = d->cell_origin[k] + s[0] * d->cell[0][k] + s[1] * d->cell[1][k] +
                             s[2] * d->cell[2][k];
            if (d->xyz64)
                d->xyz64[3 * i + k] = v;
            else
                d->xyz[3 * i + k] = (float)v;
        }
    }
    return RBF_OK;
}

/* A copy of n elements of size bytes, repeated `times` times (NULL stays NULL). */
static int repeat(void **p, size_t size, size_t n, size_t times)
{
    unsigned char *out;
    size_t k;
    if (!*p)
        return 1;
    if (!(out = (unsigned char *)malloc(size * n * times)))
        return 0;
    for (k = 0; k < times; k++)
        memcpy(out + k * size * n, *p, size * n);
    *p = out; /* the caller frees the old array once every copy succeeded */
    return 1;
}

static rbf_status replicate(rbf_particle_data *d, const unsigned counts[3], size_t max_particles,
                            const char *what, rbf_io_error *err)
{
    void *arr[7], *old[7];
    const size_t size[7] = {3 * sizeof(float), 3 * sizeof(double), sizeof(float), sizeof(float),
                            sizeof(uint32_t), sizeof(float), sizeof(rbf_atom_label)};
    double inv[3][3];
    size_t times, i, n, a;
    unsigned c0, c1, c2;
    rbf_status st;
    int k;
    if (!d || !counts)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "%s is NULL", d ? "counts" : "data");
    for (k = 0; k < 3; k++)
        if (counts[k] == 0)
            return io_fail(err, RBF_ERR_BAD_PARAMETER, 0,
                           "%s: counts[%d] is 0 (at least 1 image along each vector)", what, k);
    if ((st = check_cell(d, what, inv, err)) != RBF_OK)
        return st;
    n = d->n;
    times = (size_t)counts[0] * counts[1];
    if (times > SIZE_MAX / counts[2] || (times *= counts[2]) > max_particles / (n ? n : 1) ||
        n * times > SIZE_MAX / sizeof(rbf_atom_label))
        return io_fail(err, RBF_IO_ERR_TOO_LARGE, 0,
                       "%s %u,%u,%u of %zu particles exceeds max_particles (%zu)", what,
                       counts[0], counts[1], counts[2], n, max_particles);
    arr[0] = d->xyz, arr[1] = d->xyz64, arr[2] = d->radius, arr[3] = d->value;
    arr[4] = d->field, arr[5] = d->attribute, arr[6] = d->labels;
    memcpy(old, arr, sizeof old);
    for (k = 0; k < 7; k++)
        if (!repeat(&arr[k], size[k], n, times)) {
            while (k-- > 0)
                if (arr[k] != old[k])
                    free(arr[k]);
            return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0,
                           "out of memory for %zu images of %zu particles", times, n);
        }
    for (k = 0; k < 7; k++)
        free(old[k]);
    d->xyz = (float *)arr[0], d->xyz64 = (double *)arr[1], d->radius = (float *)arr[2];
    d->value = (float *)arr[3], d->field = (uint32_t *)arr[4], d->attribute = (float *)arr[5];
    d->labels = (rbf_atom_label *)arr[6];
    /* image (c0, c1, c2) is block (c0 counts[1] + c1) counts[2] + c2, as ASE orders them */
    for (a = 0, c0 = 0; c0 < counts[0]; c0++)
        for (c1 = 0; c1 < counts[1]; c1++)
            for (c2 = 0; c2 < counts[2]; c2++, a++)
                for (i = a * n; a > 0 && i < (a + 1) * n; i++)
                    for (k = 0; k < 3; k++) {
                        const double t = c0 * d->cell[0][k] + c1 * d->cell[1][k] +
                                         c2 * d->cell[2][k];
                        if (d->xyz64)
                            d->xyz64[3 * i + k] += t;
                        else
                            d->xyz[3 * i + k] = (float)((double)d->xyz[3 * i + k] + t);
                    }
    d->n = n * times;
    for (k = 0; k < 3; k++) {
        d->cell[0][k] *= counts[0];
        d->cell[1][k] *= counts[1];
        d->cell[2][k] *= counts[2];
    }
    return RBF_OK;
}

rbf_status io_apply_periodic(const rbf_read_options *opt, rbf_particle_data *out,
                             rbf_io_error *err)
{
    unsigned counts[3];
    rbf_status st = RBF_OK;
    int k, images = 0;
    for (k = 0; k < 3; k++) {
        counts[k] = opt->replicate[k] ? opt->replicate[k] : 1;
        images |= counts[k] > 1;
    }
    if (opt->wrap)
        st = wrap(out, "wrap (--wrap in the tools)", err);
    if (st == RBF_OK && images)
        st = replicate(out, counts, opt->max_particles, "replicate (--replicate in the tools)",
                       err);
    return st;
}

rbf_status rbf_particle_data_wrap(rbf_particle_data *data, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err)
        err = &scratch;
    io_error_reset(err, NULL);
    return io_report(err, wrap(data, "rbf_particle_data_wrap", err), "rbf_particle_data_wrap");
}

rbf_status rbf_particle_data_replicate(rbf_particle_data *data, const unsigned counts[3],
                                       size_t max_particles, rbf_io_error *err)
{
    rbf_io_error scratch;
    if (!err)
        err = &scratch;
    io_error_reset(err, NULL);
    return io_report(err, replicate(data, counts, max_particles, "rbf_particle_data_replicate", err),
                     "rbf_particle_data_replicate");
}
