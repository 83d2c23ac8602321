/* The domain: the bricks of a decomposition and rbf_mpi_render's caches; and
 * rbf_mpi_domain_from_boxes for applications with their own k-d bricks. */
#include "mpi_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

rbf_mpi_domain *rbf_mpi_domain_new(MPI_Comm comm, rbf_kdtree *tree)
{
    MPI_Comm dup; /* collective: before anything that can fail on one rank only */
    MPI_Comm_dup(comm, &dup);
    rbf_mpi_domain *d = calloc(1, sizeof *d);
    if (!d) {
        MPI_Comm_free(&dup);
        rbf_set_error(RBF_ERR_OUT_OF_MEMORY, "rbf_mpi: out of memory for the domain");
        return NULL;
    }
    d->comm = dup;
    MPI_Comm_rank(d->comm, &d->rank);
    MPI_Comm_size(d->comm, &d->size);
    d->tree = tree;
    d->ordered = MPI_COMM_NULL;
    d->sigma = INFINITY;
    rbf_kdtree_brick(tree, d->rank, &d->box);
    d->bounds = d->box;
    for (int b = 0; b < d->size; b++) {
        rbf_box box;
        rbf_kdtree_brick(tree, b, &box);
        for (int a = 0; a < 3; a++) {
            d->bounds.lo[a] = fmin(d->bounds.lo[a], box.lo[a]);
            d->bounds.hi[a] = fmax(d->bounds.hi[a], box.hi[a]);
        }
    }
    return d;
}

void rbf_mpi_domain_release(rbf_mpi_domain *d)
{
    if (!d)
        return;
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) { /* MPI_Comm_free is local: no other rank needs to take part */
        if (d->ordered != MPI_COMM_NULL)
            MPI_Comm_free(&d->ordered);
        MPI_Comm_free(&d->comm);
    }
    rbf_kdtree_release(d->tree);
    rbf_framebuffer_release(d->image);
    free(d->bands);
    free(d->order);
    free(d);
}

rbf_status rbf_mpi_domain_get_info(const rbf_mpi_domain *d, rbf_mpi_domain_info *info)
{
    if (!d || !info)
        return rbf_set_error(RBF_ERR_NULL_ARGUMENT, "rbf_mpi_domain_get_info: %s is NULL",
                             d ? "info" : "domain");
    memset(info, 0, sizeof *info);
    info->num_bricks = d->size;
    info->brick = d->rank;
    info->box = d->box;
    info->bounds = d->bounds;
    info->owned = d->owned;
    info->ghosts = d->ghosts;
    info->total = d->total;
    info->sigma = d->sigma;
    return RBF_OK;
}

rbf_status rbf_mpi_domain_from_boxes(MPI_Comm comm, const rbf_box *my_brick, rbf_mpi_domain **out)
{
    int size;
    MPI_Comm_size(comm, &size);
    rbf_status st = RBF_OK;
    if (out)
        *out = NULL;
    if (!my_brick || !out)
        st = rbf_set_error(RBF_ERR_NULL_ARGUMENT, "rbf_mpi_domain_from_boxes: %s is NULL",
                           my_brick ? "domain" : "my_brick");
    rbf_box *boxes = malloc((size_t)size * sizeof *boxes);
    if (st == RBF_OK && !boxes)
        st = rbf_set_error(RBF_ERR_OUT_OF_MEMORY, "rbf_mpi_domain_from_boxes: out of memory");
    st = rbf_mpi_agree(comm, st);
    if (st != RBF_OK) {
        free(boxes);
        return st;
    }
    MPI_Allgather(my_brick, 6, MPI_DOUBLE, boxes, 6, MPI_DOUBLE, comm);
    /* Every rank checks the same boxes: every rank gets the core's verdict. */
    rbf_kdtree *tree = NULL;
    st = rbf_kdtree_from_boxes(boxes, size, &tree);
    free(boxes);
    if (st != RBF_OK)
        return st;
    rbf_mpi_domain *d = rbf_mpi_domain_new(comm, tree);
    st = rbf_mpi_agree(comm, d ? RBF_OK : RBF_ERR_OUT_OF_MEMORY);
    if (st != RBF_OK) {
        if (d)
            rbf_mpi_domain_release(d);
        else
            rbf_kdtree_release(tree);
        return st;
    }
    *out = d;
    return RBF_OK;
}
