/* rbf_mpi_render: one frame over the ranks. Every step that can fail on one
 * rank only is followed by rbf_mpi_agree, so the ranks leave together:
 *   1. the arguments, checked locally;
 *   2. camera, transfer functions and parameters hashed and compared;
 *   3. the ray extent: the union of the local scenes' (an allreduce);
 *   4. the visibility order (rbf_kdtree_visibility_order, no communication)
 *      and the communicator in that order (cached);
 *   5. rbf_render_brick of this rank's brick;
 *   6. the composite on the ordered communicator, into fb on the root. */
#include "mpi_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_ms(clockid_t clock)
{
    struct timespec t;
    clock_gettime(clock, &t);
    return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}

static rbf_status check_args(const rbf_mpi_domain *d, const rbf_scene *scene, const rbf_camera *camera,
                             const rbf_tfn *tfns, int num_tfns, const rbf_render_params *p,
                             rbf_compositor how, int root, const rbf_framebuffer *fb)
{
    if (!camera || !tfns || !p)
        return rbf_set_error(RBF_ERR_NULL_ARGUMENT, "rbf_mpi_render: %s is NULL",
                             !camera ? "camera" : !tfns ? "tfns" : "params");
    if (how != RBF_COMPOSITE_REDUCE && how != RBF_COMPOSITE_REDUCE_SCATTER)
        return rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_render: compositor = %d is neither "
                             "RBF_COMPOSITE_REDUCE nor RBF_COMPOSITE_REDUCE_SCATTER", (int)how);
    if (root < 0 || root >= d->size)
        return rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_render: root = %d is not a rank of "
                             "the communicator (0..%d)", root, d->size - 1);
    if (p->target_error > 0.0f)
        return rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_render: target_error is refused: its "
                             "pilot renders would plan on each rank's part of the scene and choose "
                             "different settings per rank; plan once with rbf_plan_target_error "
                             "on a representative scene and pass its sigma, dt, alpha_ext and "
                             "exp_mode with target_error = 0");
    if (d->sigma == 0.0f)
        return rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_render: the domain has no ghosts "
                             "(options.ghosts = 0 in rbf_mpi_decompose): it is for "
                             "rbf_mpi_render_projection only");
    if (!(p->sigma <= d->sigma))
        return rbf_set_error(RBF_ERR_BAD_SIGMA, "rbf_mpi_render: sigma = %g is above the %g the "
                             "decomposition's ghosts were chosen for (options.sigma of "
                             "rbf_mpi_decompose): particles would be missing at the bricks' faces",
                             (double)p->sigma, (double)d->sigma);
    rbf_status st = rbf_params_check(p, RBF_PARAM_VOLUME);
    if (st != RBF_OK)
        return st;
    if (scene) {
        rbf_scene_info info;
        if ((st = rbf_scene_get_info(scene, &info)) != RBF_OK)
            return st;
        if ((int)info.num_fields != num_tfns)
            return rbf_set_error(RBF_ERR_BAD_TRANSFER_FUNCTION, "rbf_mpi_render: num_tfns = %d, "
                                 "but the local scene has %u fields", num_tfns, info.num_fields);
    }
    if (d->rank == root) {
        if (!fb)
            return rbf_set_error(RBF_ERR_NULL_ARGUMENT, "rbf_mpi_render: fb is NULL on the root");
        int w, h;
        rbf_framebuffer_size(fb, &w, &h);
        if (w != p->width || h != p->height)
            return rbf_set_error(RBF_ERR_BAD_IMAGE_SIZE, "rbf_mpi_render: fb is %d x %d, params "
                                 "ask for %d x %d", w, h, p->width, p->height);
    }
    return RBF_OK;
}

/* The union of the local scenes' extents (an empty rank adds nothing). */
static rbf_status global_extent(const rbf_mpi_domain *d, const rbf_scene *scene, float sigma,
                                rbf_box *out, int *ok)
{
    double mine[6], all[6];
    rbf_status st = RBF_OK;
    for (int a = 0; a < 6; a++)
        mine[a] = INFINITY;
    if (scene) {
        rbf_box b;
        if ((st = rbf_scene_extent(scene, sigma, &b)) == RBF_OK)
            for (int a = 0; a < 3; a++)
                mine[a] = b.lo[a], mine[a + 3] = -b.hi[a];
    }
    MPI_Allreduce(mine, all, 6, MPI_DOUBLE, MPI_MIN, d->comm);
    for (int a = 0; a < 3; a++)
        out->lo[a] = all[a], out->hi[a] = -all[a + 3];
    *ok = all[0] <= -all[3];
    return st;
}

/* The ranks' times and work, their maxima and means: always, stats or not,
 * since a rank passing NULL must not skip a collective. */
static void report(const rbf_mpi_domain *d, const rbf_render_stats *local, double render_ms,
                   double cpu_ms, double composite_ms, int changed, rbf_mpi_stats *stats)
{
    double mx[3] = {render_ms, cpu_ms, (double)local->evaluations}, sum[3], big[3];
    MPI_Allreduce(mx, big, 3, MPI_DOUBLE, MPI_MAX, d->comm);
    MPI_Allreduce(mx, sum, 3, MPI_DOUBLE, MPI_SUM, d->comm);
    if (stats) {
        stats->local = *local;
        stats->render_ms = render_ms;
        stats->render_ms_max = big[0];
        stats->render_ms_mean = sum[0] / d->size;
        stats->render_cpu_ms = cpu_ms;
        stats->render_cpu_ms_max = big[1];
        stats->render_cpu_ms_mean = sum[1] / d->size;
        stats->composite_ms = composite_ms;
        stats->evaluations_max = (unsigned long long)big[2];
        stats->evaluations_sum = (unsigned long long)sum[2];
        stats->order_changed = changed;
    }
}

rbf_status rbf_mpi_render(MPI_Comm comm, rbf_mpi_domain *d, const rbf_scene *scene,
                          const rbf_camera *camera, const rbf_tfn *tfns, int num_tfns,
                          const rbf_render_params *p, rbf_compositor how, int root,
                          rbf_framebuffer *fb, rbf_mpi_stats *stats)
{
    /* The first agreement is on the caller's comm: a rank whose domain is NULL
     * or made on other ranks cannot reach the domain's communicator. */
    rbf_status st = RBF_OK;
    int same = MPI_UNEQUAL;
    if (!d)
        st = rbf_set_error(RBF_ERR_NULL_ARGUMENT, "rbf_mpi_render: domain is NULL");
    else if (MPI_Comm_compare(comm, d->comm, &same), same != MPI_CONGRUENT && same != MPI_IDENT)
        st = rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_render: comm is not the communicator "
                           "the domain was made on (not the same ranks in the same order)");
    if (stats)
        memset(stats, 0, sizeof *stats);
    if (st == RBF_OK)
        st = check_args(d, scene, camera, tfns, num_tfns, p, how, root, fb);
    if ((st = rbf_mpi_agree(comm, st)) != RBF_OK)
        return st;

    /* everything that must agree, in one allreduce: camera, tfns, root and
     * compositor, then the parameters part by part so that the message names one */
    unsigned long long hashes[RBF_MPI_PARAM_PARTS];
    const char *names[RBF_MPI_PARAM_PARTS] = {"camera", "transfer functions",
                                              "root or compositor"};
    hashes[0] = rbf_mpi_hash_camera(camera);
    hashes[1] = rbf_mpi_hash_tfns(tfns, num_tfns);
    hashes[2] = (unsigned long long)(unsigned)how | ((unsigned long long)(unsigned)root << 32);
    int parts = 3 + rbf_mpi_hash_param_parts(p, (uint32_t)num_tfns, hashes + 3, names + 3);
    int differs = rbf_mpi_hashes_differ(d->comm, hashes, parts);
    if (differs)
        return rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_render: the ranks passed different "
                             "%s%s; every rank must pass the same", names[differs - 1],
                             differs > 3 ? " (a render parameter)" : "");

    rbf_box extent;
    int any;
    st = global_extent(d, scene, p->sigma, &extent, &any);
    int *order = malloc((size_t)d->size * sizeof *order);
    if (st == RBF_OK && !order)
        st = rbf_set_error(RBF_ERR_OUT_OF_MEMORY, "rbf_mpi_render: out of memory");
    if (st == RBF_OK && !any)
        st = rbf_set_error(RBF_ERR_NO_PARTICLES, "rbf_mpi_render: no rank has a scene");
    if (st == RBF_OK)
        st = rbf_kdtree_visibility_order(d->tree, camera, order);
    if ((st = rbf_mpi_agree(d->comm, st)) != RBF_OK) {
        free(order);
        return st;
    }
    int changed = 0;
    st = rbf_mpi_ordered_comm(d, order, &changed);
    int ordered_root = 0;
    for (int i = 0; i < d->size; i++)
        if (order[i] == root)
            ordered_root = i;
    free(order);
    if (st != RBF_OK)
        return st;

    /* this rank's image: fb itself on the root (reduced in place), a cached one elsewhere */
    rbf_framebuffer *mine = fb;
    if (d->rank != root) {
        int w = -1, h = -1;
        if (d->image)
            rbf_framebuffer_size(d->image, &w, &h);
        if (w != p->width || h != p->height) {
            rbf_framebuffer_release(d->image);
            d->image = NULL;
            st = rbf_framebuffer_create(p->width, p->height, &d->image);
        }
        mine = d->image;
    }
    size_t pixels = (size_t)p->width * (size_t)p->height;
    /* the library owns the buffer and writes it itself; we overwrite it with the composite */
    float *px = mine ? (float *)(uintptr_t)rbf_framebuffer_pixels(mine) : NULL;
    rbf_render_stats local;
    memset(&local, 0, sizeof local);
    double t0 = now_ms(CLOCK_MONOTONIC), c0 = now_ms(CLOCK_PROCESS_CPUTIME_ID);
    /* The bricks partition the box of the particle centres; the rays reach
     * sigma radii further (the extent). Faces on the outside of that box are
     * pushed out to the extent, so that the bricks partition the extent and no
     * sample near the surface is lost. */
    rbf_box brick = d->box;
    for (int a = 0; a < 3; a++) {
        if (brick.lo[a] <= d->bounds.lo[a])
            brick.lo[a] = fmin(brick.lo[a], extent.lo[a]);
        if (brick.hi[a] >= d->bounds.hi[a])
            brick.hi[a] = fmax(brick.hi[a], extent.hi[a]);
    }
    if (st == RBF_OK && scene)
        st = rbf_render_brick(scene, &brick, &extent, camera, tfns, num_tfns, p, mine, &local);
    else if (st == RBF_OK)
        memset(px, 0, pixels * 4 * sizeof(float)); /* an empty brick: transparent */
    double render_ms = now_ms(CLOCK_MONOTONIC) - t0, cpu_ms = now_ms(CLOCK_PROCESS_CPUTIME_ID) - c0;
    if ((st = rbf_mpi_agree(d->comm, st)) != RBF_OK)
        return st;

    t0 = now_ms(CLOCK_MONOTONIC);
    float *out = d->rank == root ? (float *)(uintptr_t)rbf_framebuffer_pixels(fb) : NULL;
    st = rbf_mpi_composite(d, how, ordered_root, px, pixels, out);
    double composite_ms = now_ms(CLOCK_MONOTONIC) - t0;
    if (st != RBF_OK)
        return st;
    report(d, &local, render_ms, cpu_ms, composite_ms, changed, stats);
    return RBF_OK;
}
