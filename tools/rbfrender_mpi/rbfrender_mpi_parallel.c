/* rbfrender-mpi's parallel read (docs/distributed.md, "Reading in parallel"):
 * every rank reads only its slice [N r / P, N (r + 1) / P) of a file whose
 * format reads by range, and what rbfrender computes from all particles is
 * computed collectively with the same numbers: the preset's medians from the
 * particles at its fixed global indices (gathered), the camera fit and the
 * support box (rbf_fit_*: sample gathered, extents by MPI_Allreduce), the
 * particle checks' extent and the kappa check's sum (allreduce), whether the
 * values have both signs (counts), and Phi for the colour range (dense shares
 * summed, rbf_phi_sample_part). Rank 0 then classifies and decides as in the
 * rank 0 path. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mpi.h>

#include "camera_orbit.h"
#include "particle_file.h"
#include "particle_io.h"
#include "rbfrender_mpi.h"
#include "rbfvol.h"
#include "rbfvol_io.h"
#include "scene_layers.h"
#include "scenes.h"
#include "tfn_from_data.h"

#define PRESET_SAMPLE 1001 /* the particles the preset's medians look at (scenes.c) */

/* The format d's file is read as: its name, or by extension for "auto". */
static rbf_format file_format(const rbft_desc *d)
{
    int k = rbf_format_from_name(d->format);
    if (k <= 0)
        return rbf_format_from_path(d->file);
    return (rbf_format)k;
}

/* rbfrender's HDF5 rule: a snapshot read without --value-mode takes its
 * Density when it has one (the rank 0 path's load does the same). */
static int tries_density(const rbft_desc *d)
{
    return !rbft_set_has(d->set, RBFT_SET_VALUE_MODE) && file_format(d) == RBF_FORMAT_HDF5;
}

int rbfrm_reads_in_parallel(const rbft_desc *d)
{
    const rbf_read_options ro = rbft_desc_read_options(d);
    /* select (needs every row), the .npy field ids (their count needs every id)
     * and an attribute's magnitude (several reads) keep the rank 0 path */
    return d->source == RBFT_SOURCE_FILE && rbf_format_reads_ranges(file_format(d)) &&
           !ro.select && !ro.topology && !ro.npy_fields && !ro.attribute_column;
}

/* Reads this rank's slice of n particles into l with options ro; quiet: no
 * message on failure (a try). */
static int read_slice(const rbft_desc *d, rbf_read_options ro, size_t n, int rank, int size,
                      int quiet, rbft_particles *l, size_t *first)
{
    rbf_particle_data data;
    rbf_io_error ioe;
    rbft_error e;
    char buf[600];
    const size_t b = n * (size_t)rank / (size_t)size, end = n * (size_t)(rank + 1) / (size_t)size;
    memset(&ioe, 0, sizeof ioe);
    *first = b;
    if (rbf_read_range(d->file, &ro, b, end - b, &data, &ioe) != RBF_OK)
        return quiet ? EXIT_LIB : rbfrm_fail(rbf_io_error_format(&ioe, buf, sizeof buf), EXIT_LIB);
    if (rbft_take_data(d->file, &data, l, &e) != RBFT_OK)
        return quiet ? EXIT_USAGE : rbfrm_fail(e.message, EXIT_USAGE);
    return 0;
}

/* The file's count, then every rank's slice, the HDF5 Density tried first as
 * the rank 0 path does. *n 0 after a count below the ranks (the caller keeps
 * the rank 0 path). 0 or the agreed exit code. */
static int read_all_slices(const rbfrm_options *o, const rbft_desc *d, int rank, int size,
                           rbft_particles *l, size_t *n, size_t *first)
{
    rbf_read_options ro = rbft_desc_read_options(d);
    rbf_io_error ioe;
    char buf[600];
    size_t max = ro.max_particles;
    int rc = 0, pass;
    ro.format = (rbf_format)(rbf_format_from_name(d->format) > 0 ? rbf_format_from_name(d->format)
                                                                 : 0);
    if (max > (size_t)RBFT_MAX_PARTICLES)
        max = (size_t)RBFT_MAX_PARTICLES;
    memset(&ioe, 0, sizeof ioe);
    if (rbf_read_count(d->file, &ro, n, &ioe) != RBF_OK)
        rc = rbfrm_fail(rbf_io_error_format(&ioe, buf, sizeof buf), EXIT_LIB);
    else if (*n > max) {
        rbft_error e;
        rbft_fail(&e, RBFT_ERR_ARGUMENT, "%s: %zu particles, more than the %zu allowed "
                  "(--max-particles, or the tools' limit)", d->file, *n, max);
        rc = rbfrm_fail(e.message, EXIT_USAGE);
    }
    if ((rc = rbfrm_agree(rank == 0 ? rc : 0)) != 0 || *n < (size_t)size) {
        *n = 0;
        return rc;
    }
    for (pass = tries_density(d) ? 0 : 1; pass < 2; ++pass) {
        rbf_read_options po = ro;
        if (pass == 0) { /* a snapshot without a Density reads as it is */
            po.value_mode = RBF_VALUE_DENSITY;
            if (rbfrm_agree(read_slice(d, po, *n, rank, size, 1, l, first) ? 1 : 0) == 0)
                break;
            rbft_particles_free(l);
            memset(l, 0, sizeof *l);
            continue;
        }
        if ((rc = rbfrm_agree(read_slice(d, po, *n, rank, size, 0, l, first))) != 0)
            return rc;
    }
    if (o->verbose)
        fprintf(stderr, "rank %d: read particles [%zu, %zu) of %zu\n", rank, *first,
                *first + l->n, *n);
    return 0;
}

/* The checks of rbft_particles_check on this rank's rows, then the extent of
 * all rows against RBF_EXTENT_MAX. 0 or the agreed exit code. */
static int check_all(const rbft_desc *d, const rbft_particles *l, int rank)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    rbft_error e;
    size_t i;
    int a, rc = 0;
    if (rbft_particles_check(l, d->file, &e) != RBFT_OK)
        rc = rbfrm_fail(e.message, EXIT_LIB);
    if ((rc = rbfrm_agree(rc)) != 0)
        return rc;
    for (i = 0; i < l->n; ++i)
        for (a = 0; a < 3; ++a) {
            const double x = l->xyz[3 * i + (size_t)a];
            lo[a] = x < lo[a] ? x : lo[a];
            hi[a] = x > hi[a] ? x : hi[a];
        }
    MPI_Allreduce(MPI_IN_PLACE, lo, 3, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, hi, 3, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    for (a = 0; a < 3 && !rc; ++a)
        if (hi[a] - lo[a] > RBF_EXTENT_MAX && rank == 0) {
            rbft_fail(&e, RBFT_ERR_ARGUMENT, "%s: the particles span %c = %g to %g: the "
                      "particles' extent must stay within the representable range <= %g",
                      d->file, "xyz"[a], lo[a], hi[a], RBF_EXTENT_MAX);
            rc = rbfrm_fail(e.message, EXIT_LIB);
        }
    return rbfrm_agree(rc);
}

/* rbft_particles_preset of all particles on rank 0: its medians read only the
 * particles at the global indices i N / m (scenes.c), gathered here into m
 * rows, on which the same rule picks the same rows (i m / m = i). */
static int preset_all(const rbft_particles *l, size_t n, size_t first, int rank,
                      rbft_preset *preset)
{
    const size_t m = n < PRESET_SAMPLE ? n : PRESET_SAMPLE;
    float xyz[3 * PRESET_SAMPLE], radii[PRESET_SAMPLE], values[PRESET_SAMPLE];
    rbft_particles proxy;
    rbft_error e;
    size_t i;
    int rc = 0;
    memset(xyz, 0, sizeof xyz);
    memset(radii, 0, sizeof radii);
    memset(values, 0, sizeof values);
    for (i = 0; i < m; ++i) { /* one rank holds each: the sum of zeros and it is it */
        const size_t g = (size_t)((double)i * (double)n / (double)m);
        if (g < first || g >= first + l->n)
            continue;
        memcpy(xyz + 3 * i, l->xyz + 3 * (g - first), 3 * sizeof *xyz);
        radii[i] = l->radii ? l->radii[g - first] : 0.0f;
        values[i] = l->values ? l->values[g - first] : 0.0f;
    }
    MPI_Reduce(rank ? xyz : MPI_IN_PLACE, xyz, (int)(3 * m), MPI_FLOAT, MPI_SUM, 0,
               MPI_COMM_WORLD);
    MPI_Reduce(rank ? radii : MPI_IN_PLACE, radii, (int)m, MPI_FLOAT, MPI_SUM, 0, MPI_COMM_WORLD);
    MPI_Reduce(rank ? values : MPI_IN_PLACE, values, (int)m, MPI_FLOAT, MPI_SUM, 0,
               MPI_COMM_WORLD);
    if (rank == 0) {
        proxy = *l;
        proxy.n = m;
        proxy.xyz = xyz;
        proxy.radii = l->radii ? radii : NULL;
        proxy.values = l->values ? values : NULL;
        if (rbft_particles_preset(&proxy, preset, &e) != RBFT_OK)
            rc = rbfrm_fail(e.message, EXIT_LIB);
    }
    return rbfrm_agree(rc);
}

static void allreduce_extent(rbf_fit_extent *x)
{
    MPI_Allreduce(MPI_IN_PLACE, x->lo, 3, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, x->hi, 3, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, x->wedge, 4, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, &x->left, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
}

/* The outlier rule's cut: every stride-th centre (global index) gathered on
 * rank 0 in rank (= global) order, the cut broadcast. 0 or the exit code. */
static int collective_cut(const rbft_particles *l, size_t n, size_t first, int rank, int size,
                          rbf_fit_cut *cut)
{
    const size_t stride = rbf_fit_sample_stride(n);
    float *mine = (float *)malloc((3 * (l->n / stride + 2)) * sizeof *mine), *all = NULL;
    int *counts = (int *)malloc((size_t)size * sizeof *counts);
    int *displs = (int *)malloc((size_t)size * sizeof *displs);
    int count, rc = 0, r, total = 0;
    size_t i, k = 0;
    if (!mine || !counts || !displs)
        rc = rbfrm_fail("out of memory for the camera fit's sample", EXIT_LIB);
    if ((rc = rbfrm_agree(rc)) != 0)
        goto done;
    for (i = first; i < first + l->n; ++i)
        if (i % stride == 0)
            memcpy(mine + 3 * k++, l->xyz + 3 * (i - first), 3 * sizeof *mine);
    count = (int)(3 * k);
    MPI_Gather(&count, 1, MPI_INT, counts, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (rank == 0) {
        for (r = 0; r < size; ++r) {
            displs[r] = total;
            total += counts[r];
        }
        if (!(all = (float *)malloc(((size_t)total + 1) * sizeof *all)))
            rc = rbfrm_fail("out of memory for the camera fit's sample", EXIT_LIB);
    }
    if ((rc = rbfrm_agree(rc)) != 0)
        goto done;
    MPI_Gatherv(mine, count, MPI_FLOAT, all, counts, displs, MPI_FLOAT, 0, MPI_COMM_WORLD);
    if (rank == 0 && rbf_fit_cut_from_sample(n, (size_t)total / 3, all, 0, cut) != RBF_OK)
        rc = rbfrm_fail(rbf_last_error(), EXIT_LIB);
    if ((rc = rbfrm_agree(rc)) == 0)
        MPI_Bcast(cut, (int)sizeof *cut, MPI_BYTE, 0, MPI_COMM_WORLD);
done:
    free(mine);
    free(all);
    free(counts);
    free(displs);
    return rc;
}

/* This rank's extent (spec NULL: the support box) combined over the ranks. */
static int extent_all(const rbf_fit_cut *cut, const rbf_camera_fit_spec *spec,
                      const rbft_particles *l, float sigma, rbf_fit_extent *x)
{
    int rc = 0;
    if (rbf_fit_extent_of(cut, spec, l->n, l->xyz, l->radii, l->radius, sigma, x) != RBF_OK)
        rc = rbfrm_fail(rbf_last_error(), EXIT_LIB);
    if ((rc = rbfrm_agree(rc)) == 0)
        allreduce_extent(x);
    return rc;
}

/* rbf_camera_fit of all particles, collectively, into preset->camera. */
static int fit_all(const rbfrm_options *o, const rbft_desc *d, const rbft_particles *l,
                   const rbf_fit_cut *cut, rbft_preset *preset)
{
    rbf_camera_fit_spec spec;
    rbf_fit_extent ext, wedge;
    rbft_error e;
    size_t far = 0;
    int rc = 0;
    if (rbft_desc_fit_spec(d, o->view, rbft_desc_aspect(d, RBFRM_DEFAULT_SIZE), &spec, &e) !=
        RBFT_OK)
        rc = rbfrm_fail(e.message, EXIT_LIB);
    if ((rc = rbfrm_agree(rc)) != 0 || (rc = extent_all(cut, &spec, l, d->params.sigma, &ext)))
        return rc;
    if (rbf_fit_wedge_of(cut, &spec, &ext, l->n, l->xyz, l->radii, l->radius, d->params.sigma,
                         &wedge) != RBF_OK)
        rc = rbfrm_fail(rbf_last_error(), EXIT_LIB);
    if ((rc = rbfrm_agree(rc)) != 0)
        return rc;
    allreduce_extent(&wedge);
    memcpy(ext.wedge, wedge.wedge, sizeof ext.wedge);
    if (rbf_fit_finish(&spec, &ext, &preset->camera, &far) != RBF_OK)
        rc = rbfrm_fail(rbf_last_error(), EXIT_LIB);
    return rbfrm_agree(rc);
}

/* Phi through rank 0's camera and parameters, each rank's share summed on
 * rank 0 into *smp; *values_signed as rbf_particle_values_signed of all. */
static int phi_all(const rbft_desc *d, const rbft_particles *l, const rbf_fit_cut *cut,
                   int rank, rbf_phi_samples *smp, int *values_signed)
{
    struct {
        rbf_camera camera;
        int width, height;
        float sigma, kappa;
    } view;
    const rbf_particle_data rows = rbft_particles_view(l);
    const size_t len = rbf_phi_dense_size(RBF_PHI_RAYS, RBF_PHI_STEPS, l->num_fields);
    double *part = (double *)malloc(len * sizeof *part);
    double *sum = rank == 0 ? (double *)malloc(len * sizeof *sum) : NULL;
    rbf_fit_extent box;
    rbf_io_error ioe;
    char buf[600];
    int rc = 0, sign[2] = {0, 0};
    size_t i;
    memset(&view, 0, sizeof view);
    if (rank == 0) {
        view.camera = d->camera;
        view.width = d->params.width;
        view.height = d->params.height;
        view.sigma = d->params.sigma;
        view.kappa = d->params.kappa;
    }
    MPI_Bcast(&view, (int)sizeof view, MPI_BYTE, 0, MPI_COMM_WORLD);
    if (!part || (rank == 0 && !sum))
        rc = rbfrm_fail("out of memory for the Phi samples", EXIT_LIB);
    if ((rc = rbfrm_agree(rc)) != 0 || (rc = extent_all(cut, NULL, l, view.sigma, &box)) != 0)
        goto done;
    memset(&ioe, 0, sizeof ioe);
    if (rbf_phi_sample_part(&rows, &view.camera, view.width, view.height, view.sigma,
                            view.kappa, RBF_PHI_RAYS, RBF_PHI_STEPS, box.lo, box.hi, part,
                            &ioe) != RBF_OK)
        rc = rbfrm_fail(rbf_io_error_format(&ioe, buf, sizeof buf), EXIT_LIB);
    if ((rc = rbfrm_agree(rc)) != 0)
        goto done;
    MPI_Reduce(part, sum, (int)len, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
    for (i = 0; l->values && i < l->n; ++i) {
        sign[0] |= l->values[i] < 0.0f;
        sign[1] |= l->values[i] > 0.0f;
    }
    MPI_Allreduce(MPI_IN_PLACE, sign, 2, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    *values_signed = sign[0] && sign[1];
    if (rank == 0 && rbf_phi_samples_from_dense(sum, RBF_PHI_RAYS, RBF_PHI_STEPS, l->num_fields,
                                                box.lo, box.hi, smp, &ioe) != RBF_OK)
        rc = rbfrm_fail(rbf_io_error_format(&ioe, buf, sizeof buf), EXIT_LIB);
    rc = rbfrm_agree(rc);
done:
    free(part);
    free(sum);
    return rc;
}

int rbfrm_prepare_parallel(const rbfrm_options *o, rbft_desc *d, rbft_particles *l, int rank,
                           int size, size_t *n_total)
{
    const rbft_desc *layers[1];
    rbft_preset preset;
    rbft_classify_request req;
    rbft_classify_report rep;
    rbft_error e;
    rbft_desc none;
    rbf_phi_samples smp;
    rbf_fit_cut cut;
    size_t first = 0; /* this rank's first particle */
    double sum_abs = 0.0;
    int rc, values_signed = 0;
    rbft_desc_init(&none);
    memset(&smp, 0, sizeof smp);
    memset(&preset, 0, sizeof preset);
    layers[0] = &o->d;
    if ((rc = read_all_slices(o, d, rank, size, l, n_total, &first)) != 0 || *n_total == 0)
        return rc;
    if ((rc = check_all(d, l, rank)) != 0 || (rc = preset_all(l, *n_total, first, rank, &preset)))
        return rc;
    if ((rc = collective_cut(l, *n_total, first, rank, size, &cut)) != 0 ||
        (rc = fit_all(o, d, l, &cut, &preset)) != 0)
        return rc;
    if (rank == 0) { /* rbfrender's steps after the preset, on rank 0's description */
        rbft_desc_on_preset(d, &preset, RBFRM_DEFAULT_SIZE, RBFRM_DEFAULT_SIZE, layers, 1, d);
        if ((o->orbit[0] != 0.0 || o->orbit[1] != 0.0 || o->orbit[2] != 0.0 ||
             o->orbit[3] != 1.0) &&
            !rbft_camera_orbit(&d->camera, o->orbit[0], o->orbit[1], o->orbit[2], o->orbit[3]))
            rc = rbfrm_fail("cannot orbit: the camera eye equals its look-at point", EXIT_USAGE);
    }
    if ((rc = rbfrm_agree(rc)) != 0)
        return rc;
    /* the kappa check's sum of |values| over all particles, in another order */
    if (l->values) {
        size_t i;
        for (i = 0; i < l->n; ++i)
            sum_abs += fabs((double)l->values[i]);
    } else {
        sum_abs = (double)l->n * fabs((double)l->value);
    }
    MPI_Allreduce(MPI_IN_PLACE, &sum_abs, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    if (rank == 0) { /* one particle of value sum: the same check, the same message */
        rbft_particles one = *l;
        one.n = 1;
        one.values = NULL;
        one.value = (float)sum_abs;
        if (rbft_particles_check_kappa(&one, d->params.kappa, d->file, &e) != RBFT_OK)
            rc = rbfrm_fail(e.message, EXIT_LIB);
    }
    if ((rc = rbfrm_agree(rc)) != 0 || (rc = phi_all(d, l, &cut, rank, &smp, &values_signed)))
        return rc;
    if (rank == 0) {
        req.given = o->d.set;
        req.range_auto = o->range_auto;
        if (rbft_classify_from_samples(&req, none.set, &preset, l, &smp, values_signed, d, &rep,
                                       &e) != RBFT_OK)
            rc = rbfrm_fail(e.message, e.status == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB);
        else if ((uint32_t)d->tfns.count != l->num_fields)
            rc = rbfrm_fail("the transfer functions do not match the fields", EXIT_USAGE);
        else if (!o->quiet && rep.sampled)
            printf("classify    range %g:%g\n", (double)rep.range[0], (double)rep.range[1]);
    }
    rbf_phi_samples_free(&smp);
    return rbfrm_agree(rc);
}
