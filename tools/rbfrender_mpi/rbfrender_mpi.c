/* rbfrender-mpi: rbfrender's single-frame volume render of a particle file (or
 * a built-in scene) over the ranks of an MPI job (docs/distributed.md, "The
 * command line"). `mpirun -np N rbfrender-mpi --file F ... -o out.png`.
 *
 * A .rbfp, .npy or HDF5 file: every rank reads its own slice and the choices
 * below are made collectively with the same result (rbfrender_mpi_parallel.c).
 * Any other format: rank 0 reads the whole file through the tools' loader,
 * chooses the camera (the library's fit, rbft_desc_preset) and the transfer
 * functions (rbft_classify_from_data) exactly as rbfrender does, broadcasts
 * them and scatters contiguous slices of the particles; rbf_mpi_decompose
 * redistributes them into bricks, rbf_mpi_render composites the image on rank
 * 0, which writes it through rbfvol_image (all or nothing). Options that would
 * differ per rank or that this program does not carry over are refused by name.
 * Every stage ends with an agreement (MPI_Allreduce of the exit code), so a
 * failure on any rank makes every rank exit non-zero; rank 0 prints the
 * message (other ranks print theirs too when the failure was their own).
 * Exit codes as rbfrender: 0 ok, 1 library or I/O error, 2 bad options. */
#define _POSIX_C_SOURCE 200809L

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mpi.h>

#include "camera_orbit.h"
#include "particle_file.h"
#include "paths.h"
#include "rbfrender_mpi.h"
#include "rbfvol.h"
#include "rbfvol_image.h"
#include "rbfvol_mpi.h"
#include "scene_layers.h"
#include "scenes.h"
#include "tfn_from_data.h"

static int rank;

/* What rank 0 decided, broadcast as one block so every rank renders with the
 * same parameters (rbf_mpi_render checks it again by hashing). */
typedef struct shared {
    rbf_camera camera;
    rbf_render_params params; /* pointers NULL: no analysis features here */
    rbf_bvh_quality bvh_quality;
    int leaf_size, num_tfns, tfn_points[RBFT_MAX_FIELDS];
    unsigned long long n;
    uint32_t num_fields;
    int has_radii, has_values, has_fields;
    float radius, value;
} shared;

/* rbfrender's HDF5 rule: a snapshot read without --value-mode takes its Density
 * when it has one (a constant value shows no contrast). */
static rbft_status load(rbft_desc *d, rbft_particles *p, rbft_error *e)
{
    rbf_read_options ro = rbft_desc_read_options(d);
    if (d->source == RBFT_SOURCE_GENERATOR)
        return rbft_scene_generate(d->generator, d->n, d->seed, p, e);
    if (!rbft_set_has(d->set, RBFT_SET_VALUE_MODE) &&
        (strcmp(d->format, "hdf5") == 0 ||
         (strcmp(d->format, "auto") == 0 && rbf_format_from_path(d->file) == RBF_FORMAT_HDF5))) {
        rbf_read_options dens = ro;
        dens.value_mode = RBF_VALUE_DENSITY;
        if (rbft_load_particles(d->file, d->format, &dens, p, e) == RBFT_OK)
            return RBFT_OK;
    }
    return rbft_load_particles(d->file, d->format, &ro, p, e);
}

/* Every rank: d = the command line's description; rank 0 checks what needs
 * no particles. 0 or the agreed exit code. */
static int describe(const rbfrm_options *o, rbft_desc *d)
{
    const rbft_desc *layers[1];
    rbft_error e;
    int rc = 0;
    layers[0] = &o->d;
    rbft_desc_stack(d, layers, 1);
    if (rank != 0)
        return rbfrm_agree(0);
    if (d->output[0] && rbft_check_image_output(d->output, "-o", &e) != RBFT_OK)
        rc = rbfrm_fail(e.message, e.status == RBFT_ERR_IO ? EXIT_LIB : EXIT_USAGE);
    else if (!d->output[0])
        rc = rbfrm_fail("no output image: give -o PATH", EXIT_USAGE);
    else if (rbft_desc_molecular(d) && !(o->no_light && o->no_spheres))
        rc = rbfrm_fail("a molecular file gets balls and lighting in rbfrender, which "
                        "rbfrender-mpi does not carry over: give --no-spheres --no-light (to "
                        "both programs)", EXIT_USAGE);
    return rbfrm_agree(rc);
}

/* Rank 0: read the whole file, fit the camera, classify, exactly as rbfrender. */
static int prepare(const rbfrm_options *o, rbft_desc *d, rbft_particles *l)
{
    const rbft_desc *layers[1];
    rbft_preset preset;
    rbft_classify_request req;
    rbft_classify_report rep;
    rbft_error e;
    size_t outliers = 0;
    const char *src;
    rbft_desc none; /* no scene file: its layer is empty, as in rbfrender */
    rbft_desc_init(&none);
    layers[0] = &o->d;
    if (load(d, l, &e) != RBFT_OK)
        return rbfrm_fail(e.message, e.status == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB);
    src = d->source == RBFT_SOURCE_FILE ? d->file : "scene";
    if (rbft_particles_check(l, src, &e) != RBFT_OK)
        return rbfrm_fail(e.message, EXIT_LIB);
    if (o->verbose)
        fprintf(stderr, "rank 0: read particles [0, %zu) of %zu\n", l->n, l->n);
    if (l->attribute) { /* read for --color-by only, which is refused */
        free(l->attribute);
        l->attribute = NULL;
    }
    if (rbft_desc_preset(d, l, o->view, rbft_desc_aspect(d, RBFRM_DEFAULT_SIZE), &preset, &outliers,
                         &e) != RBFT_OK)
        return rbfrm_fail(e.message, EXIT_LIB);
    rbft_desc_on_preset(d, &preset, RBFRM_DEFAULT_SIZE, RBFRM_DEFAULT_SIZE, layers, 1, d);
    if ((o->orbit[0] != 0.0 || o->orbit[1] != 0.0 || o->orbit[2] != 0.0 || o->orbit[3] != 1.0) &&
        !rbft_camera_orbit(&d->camera, o->orbit[0], o->orbit[1], o->orbit[2], o->orbit[3]))
        return rbfrm_fail("cannot orbit: the camera eye equals its look-at point", EXIT_USAGE);
    if (rbft_particles_check_kappa(l, d->params.kappa, src, &e) != RBFT_OK)
        return rbfrm_fail(e.message, EXIT_LIB);
    req.given = o->d.set;
    req.range_auto = o->range_auto;
    if (rbft_classify_from_data(&req, none.set, &preset, l, d, &rep, &e) != RBFT_OK)
        return rbfrm_fail(e.message, e.status == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB);
    if ((uint32_t)d->tfns.count != l->num_fields)
        return rbfrm_fail("the transfer functions do not match the fields", EXIT_USAGE);
    if (!o->quiet && rep.sampled)
        printf("classify    range %g:%g\n", (double)rep.range[0], (double)rep.range[1]);
    return 0;
}

/* Slice [begin, end) of rank r among size ranks of n particles. */
static size_t slice_begin(unsigned long long n, int r, int size)
{
    return (size_t)(n / (unsigned long long)size * (unsigned long long)r +
                    (unsigned long long)(r < (int)(n % (unsigned long long)size)
                                             ? r : (int)(n % (unsigned long long)size)));
}

/* Scatters `per` items of `type` per particle of `all` (rank 0) into `mine`. */
static int scatter(const void *all, int per, MPI_Datatype type, void *mine, unsigned long long n,
                   int size)
{
    int *counts = NULL, *displs = NULL, r, rc = MPI_SUCCESS;
    if (rank == 0) {
        counts = (int *)malloc((size_t)size * sizeof *counts);
        displs = (int *)malloc((size_t)size * sizeof *displs);
        if (!counts || !displs) {
            free(counts);
            free(displs);
            return 0;
        }
        for (r = 0; r < size; ++r) {
            displs[r] = (int)(slice_begin(n, r, size) * (size_t)per);
            counts[r] = (int)((slice_begin(n, r + 1, size) - slice_begin(n, r, size)) *
                              (size_t)per);
        }
    }
    {
        int mine_count = (int)((slice_begin(n, rank + 1, size) - slice_begin(n, rank, size)) *
                               (size_t)per);
        rc = MPI_Scatterv(all, counts, displs, type, mine, mine_count, type, 0,
                          MPI_COMM_WORLD);
    }
    free(counts);
    free(displs);
    return rc == MPI_SUCCESS;
}

/* Everything the ranks build after rank 0's decision, released together. */
typedef struct job {
    shared s;
    rbf_tfn tfns[RBFT_MAX_FIELDS];
    rbf_tfn_point *points; /* every transfer function's points, one block */
    size_t mine;           /* particles of this rank's slice */
    float *xyz_f, *radii, *values;
    double *xyz;
    uint32_t *fields;
    rbf_scene *scene;
    rbf_mpi_domain *domain;
    rbf_framebuffer *fb;
    rbf_mpi_stats stats;
} job;

/* Rank 0's decision (d, l, of n_total particles) to every rank: the shared block, then the points of
 * the transfer functions. 0 or the agreed exit code. */
static int share(const rbft_desc *d, const rbft_particles *l, size_t n_total, job *j)
{
    shared *s = &j->s;
    int k, total_points = 0, rc;
    if (rank == 0) {
        s->camera = d->camera;
        s->params = d->params;
        s->params.sphere_colors = NULL;
        s->params.attribute_colormap = NULL;
        s->bvh_quality = d->bvh_quality;
        s->leaf_size = rbft_set_has(d->set, RBFT_SET_LEAF_SIZE) ? d->leaf_size : 0;
        s->num_tfns = rbft_tfns_view(&d->tfns, j->tfns);
        for (k = 0; k < s->num_tfns; ++k)
            s->tfn_points[k] = j->tfns[k].num_points;
        s->n = n_total;
        s->num_fields = l->num_fields;
        s->has_radii = l->radii != NULL;
        s->has_values = l->values != NULL;
        s->has_fields = l->fields != NULL;
        s->radius = l->radius;
        s->value = l->value;
    }
    MPI_Bcast(s, (int)sizeof *s, MPI_BYTE, 0, MPI_COMM_WORLD);
    for (k = 0; k < s->num_tfns; ++k)
        total_points += s->tfn_points[k];
    j->points = (rbf_tfn_point *)malloc((size_t)total_points * sizeof *j->points);
    if (j->points && rank == 0)
        for (k = 0, total_points = 0; k < s->num_tfns; total_points += j->tfns[k++].num_points)
            memcpy(j->points + total_points, j->tfns[k].points,
                   (size_t)j->tfns[k].num_points * sizeof *j->points);
    rc = rbfrm_agree(j->points ? 0 : rbfrm_fail("out of memory for the transfer functions", EXIT_LIB));
    if (rc)
        return rc;
    MPI_Bcast(j->points, (int)((size_t)total_points * sizeof *j->points), MPI_BYTE, 0,
              MPI_COMM_WORLD);
    for (k = 0, total_points = 0; k < s->num_tfns; total_points += s->tfn_points[k++]) {
        j->tfns[k].points = j->points + total_points;
        j->tfns[k].num_points = s->tfn_points[k];
    }
    return 0;
}

/* Contiguous slices of rank 0's particles l to every rank (l freed after);
 * positions in double for the decomposition. 0 or the exit code. */
static int scatter_slices(rbft_particles *l, int size, job *j)
{
    const shared *s = &j->s;
    int rc;
    size_t i;
    /* MPI counts are ints, so a slice is limited to 2^31 / 3 */
    if (s->n / (unsigned long long)size + 1 > (unsigned long long)INT_MAX / 3)
        return rbfrm_fail("too many particles per rank for MPI_Scatterv's int counts: use more ranks",
                    EXIT_LIB);
    j->mine = slice_begin(s->n, rank + 1, size) - slice_begin(s->n, rank, size);
    j->xyz_f = (float *)malloc((3 * j->mine + 1) * sizeof *j->xyz_f);
    j->xyz = (double *)malloc((3 * j->mine + 1) * sizeof *j->xyz);
    j->radii = s->has_radii ? (float *)malloc((j->mine + 1) * sizeof *j->radii) : NULL;
    j->values = s->has_values ? (float *)malloc((j->mine + 1) * sizeof *j->values) : NULL;
    j->fields = s->has_fields ? (uint32_t *)malloc((j->mine + 1) * sizeof *j->fields) : NULL;
    rc = rbfrm_agree(!j->xyz_f || !j->xyz || (s->has_radii && !j->radii) ||
                       (s->has_values && !j->values) || (s->has_fields && !j->fields)
                   ? rbfrm_fail("out of memory for the particle slice", EXIT_LIB)
                   : 0);
    if (rc)
        return rc;
    if (!scatter(l->xyz, 3, MPI_FLOAT, j->xyz_f, s->n, size) ||
        (s->has_radii && !scatter(l->radii, 1, MPI_FLOAT, j->radii, s->n, size)) ||
        (s->has_values && !scatter(l->values, 1, MPI_FLOAT, j->values, s->n, size)) ||
        (s->has_fields && !scatter(l->fields, 1, MPI_UINT32_T, j->fields, s->n, size)))
        rc = rbfrm_fail("scattering the particles failed", EXIT_LIB);
    rc = rbfrm_agree(rc);
    if (rc)
        return rc;
    rbft_particles_free(l); /* rank 0 drops the whole file before the decomposition */
    for (i = 0; i < 3 * j->mine; ++i)
        j->xyz[i] = j->xyz_f[i];
    free(j->xyz_f);
    j->xyz_f = NULL;
    return 0;
}

/* This rank's own slice l (read by it) as the job's: the arrays taken over,
 * positions in double for the decomposition. 0 or the exit code. */
static int own_slice(rbft_particles *l, job *j)
{
    size_t i;
    int rc;
    j->mine = l->n;
    j->xyz = (double *)malloc((3 * j->mine + 1) * sizeof *j->xyz);
    rc = rbfrm_agree(j->xyz ? 0 : rbfrm_fail("out of memory for the particle slice", EXIT_LIB));
    if (rc)
        return rc;
    for (i = 0; i < 3 * j->mine; ++i)
        j->xyz[i] = l->xyz[i];
    j->radii = l->radii;
    j->values = l->values;
    j->fields = l->fields;
    l->radii = l->values = NULL;
    l->fields = NULL;
    rbft_particles_free(l);
    return 0;
}

/* The slices into bricks (rbf_mpi_decompose), then the image composited on
 * rank 0 (rbf_mpi_render). 0 or the exit code, the same on every rank. */
static int render(job *j)
{
    const shared *s = &j->s;
    rbf_mpi_particles mp = rbf_mpi_particles_default();
    rbf_mpi_decompose_options dopt = rbf_mpi_decompose_options_default();
    rbf_status st;
    int rc = 0;
    mp.n = j->mine;
    mp.xyz = j->xyz;
    mp.radii = j->radii;
    mp.radius = s->radius;
    mp.values = j->values;
    mp.value = s->value;
    mp.field_ids = j->fields;
    mp.num_fields = s->num_fields;
    dopt.sigma = s->params.sigma;
    dopt.bvh_quality = s->bvh_quality;
    if (s->leaf_size)
        dopt.max_leaf_size = s->leaf_size;
    st = rbf_mpi_decompose(MPI_COMM_WORLD, &mp, &dopt, &j->scene, &j->domain);
    if (st != RBF_OK) { /* every rank has the same status and message */
        if (rank == 0)
            fprintf(stderr, "rbfrender-mpi: decomposition failed: %s\n", rbf_last_error());
        return EXIT_LIB;
    }
    free(j->xyz);
    j->xyz = NULL;
    if (rank == 0 && rbf_framebuffer_create(s->params.width, s->params.height, &j->fb) != RBF_OK)
        rc = rbfrm_fail(rbf_last_error(), EXIT_LIB);
    rc = rbfrm_agree(rc);
    if (rc)
        return rc;
    st = rbf_mpi_render(MPI_COMM_WORLD, j->domain, j->scene, &s->camera, j->tfns, s->num_tfns,
                        &s->params, RBF_COMPOSITE_REDUCE, 0, j->fb, &j->stats);
    if (st != RBF_OK) {
        if (rank == 0)
            fprintf(stderr, "rbfrender-mpi: rbf_mpi_render failed: %s\n", rbf_last_error());
        return EXIT_LIB;
    }
    return 0;
}

/* Rank 0: the image through rbfvol_image (all or nothing). 0 or EXIT_LIB. */
static int write_image(const rbfrm_options *o, const rbft_desc *d, const job *j, int size)
{
    rbf_image_options io = rbf_image_options_default();
    memcpy(io.background, j->s.params.background, sizeof io.background);
    if (rbf_image_write(d->output, rbf_framebuffer_pixels(j->fb), j->s.params.width,
                        j->s.params.height, &io) != RBF_OK)
        return rbfrm_fail(rbf_last_error(), EXIT_LIB);
    if (!o->quiet)
        printf("ranks       %d, particles %llu, render %.2f ms max / %.2f mean, "
               "composite %.2f ms\nwrote       %s\n",
               size, j->s.n, j->stats.render_ms_max, j->stats.render_ms_mean,
               j->stats.composite_ms, d->output);
    return 0;
}

int main(int argc, char **argv)
{
    static job j; /* large (transfer functions): not on the stack */
    rbfrm_options o;
    rbft_desc d;
    rbft_particles l;
    size_t n_total = 0;
    int size, rc;

    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    memset(&l, 0, sizeof l);
    rbft_desc_init(&d);
    rc = rbfrm_agree(rbfrm_parse_args(argc, argv, rank, &o)); /* the same argv on every rank */
    if (rc) {
        MPI_Finalize();
        return rc < 0 ? 0 : rc;
    }
    /* Every rank reads its own slice where the format allows (n_total then
     * the file's count); else rank 0 reads and decides, and scatters. */
    rc = describe(&o, &d);
    if (!rc && rbfrm_reads_in_parallel(&d))
        rc = rbfrm_prepare_parallel(&o, &d, &l, rank, size, &n_total);
    if (!rc && n_total) {
        rc = share(&d, &l, n_total, &j);
        if (!rc)
            rc = own_slice(&l, &j);
    } else if (!rc) {
        if (rank == 0)
            rc = prepare(&o, &d, &l);
        rc = rbfrm_agree(rc);
        if (!rc)
            rc = share(&d, &l, l.n, &j);
        if (!rc)
            rc = scatter_slices(&l, size, &j);
        if (!rc && rank != 0 && o.verbose)
            fprintf(stderr, "rank %d: received particles [%zu, %zu) of %llu from rank 0\n",
                    rank, slice_begin(j.s.n, rank, size), slice_begin(j.s.n, rank + 1, size),
                    j.s.n);
    }
    if (!rc)
        rc = render(&j);
    if (!rc)
        rc = rbfrm_agree(rank == 0 ? write_image(&o, &d, &j, size) : 0);
    rbft_particles_free(&l);
    rbf_framebuffer_release(j.fb);
    rbf_scene_release(j.scene);
    rbf_mpi_domain_release(j.domain);
    free(j.points);
    free(j.xyz_f);
    free(j.xyz);
    free(j.radii);
    free(j.values);
    free(j.fields);
    MPI_Finalize();
    return rc;
}
