/* The particles' move to their bricks in one MPI_Alltoallv: each goes to the
 * rank of the brick holding its centre and, as a ghost, to every other brick
 * its support sigma * r_i reaches (rbf_brick_reaches), so that every sample of
 * a brick sees every particle whose support holds it. Each particle is tested
 * against every brick: O(n P) box distances per rank. */
#include "mpi_internal.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

static void record_of(const rbf_mpi_particles *p, size_t i, uint32_t ghost, rbf_mpi_record *r)
{
    memset(r, 0, sizeof *r); /* padding too: the bytes go over the wire */
    for (int a = 0; a < 3; a++)
        r->xyz[a] = p->xyz[3 * i + a];
    r->radius = p->radii ? p->radii[i] : p->radius;
    r->value = p->values ? p->values[i] : p->value;
    r->attribute = p->attribute ? p->attribute[i] : 0.0f;
    r->field = p->field_ids ? p->field_ids[i] : 0;
    r->ghost = ghost;
}

/* Runs BODY for every brick b particle i goes to, with ghost = 0 for its owner. */
#define FOR_EACH_DESTINATION(p, i, boxes, size, tree, sigma, BODY)                               \
    do {                                                                                         \
        const double *x_ = (p)->xyz + 3 * (i);                                                   \
        int owner_ = rbf_kdtree_locate((tree), x_);                                              \
        double support_ = (double)(sigma) * ((p)->radii ? (p)->radii[i] : (p)->radius);          \
        for (int b = 0; b < (size); b++) {                                                       \
            int ghost = b != owner_;                                                             \
            if (ghost && !rbf_brick_reaches(&(boxes)[b], x_, support_))                          \
                continue;                                                                        \
            BODY;                                                                                \
        }                                                                                        \
    } while (0)

rbf_status rbf_mpi_exchange(MPI_Comm comm, const rbf_mpi_particles *local, const rbf_mpi_global *g,
                            const rbf_kdtree *tree, float sigma, rbf_mpi_record **recv,
                            size_t *count)
{
    (void)g;
    int rank, size;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    *recv = NULL;
    *count = 0;
    rbf_status st = RBF_OK;
    rbf_box *boxes = malloc((size_t)size * sizeof *boxes);
    size_t *n_to = calloc((size_t)size, sizeof *n_to);
    int *counts = malloc(4 * (size_t)size * sizeof *counts);
    if (!boxes || !n_to || !counts)
        st = rbf_set_error(RBF_ERR_OUT_OF_MEMORY, "rbf_mpi_decompose: out of memory");
    for (int b = 0; st == RBF_OK && b < size; b++)
        rbf_kdtree_brick(tree, b, &boxes[b]);
    size_t sent = 0;
    for (size_t i = 0; st == RBF_OK && i < local->n; i++)
        FOR_EACH_DESTINATION(local, i, boxes, size, tree, sigma, (n_to[b]++, sent++, (void)ghost));
    size_t displ = 0;
    for (int b = 0; st == RBF_OK && b < size; b++) {
        if (n_to[b] > INT_MAX || displ > INT_MAX)
            st = rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_decompose: %zu particles for rank %d "
                               "from this rank: MPI counts stop at %d", n_to[b], b, INT_MAX);
        displ += n_to[b];
    }
    rbf_mpi_record *out = NULL;
    if (st == RBF_OK && !(out = malloc(sent * sizeof *out + 1)))
        st = rbf_set_error(RBF_ERR_OUT_OF_MEMORY, "rbf_mpi_decompose: out of memory for %zu "
                           "particles to send", sent);
    if (st == RBF_OK) {
        int *sendcounts = counts, *sdispls = counts + size;
        size_t at = 0;
        for (int b = 0; b < size; b++) {
            sendcounts[b] = (int)n_to[b];
            sdispls[b] = (int)at;
            n_to[b] = at; /* now: where brick b's next record goes */
            at += (size_t)sendcounts[b];
        }
        for (size_t i = 0; i < local->n; i++)
            FOR_EACH_DESTINATION(local, i, boxes, size, tree, sigma,
                                 record_of(local, i, (uint32_t)ghost, &out[n_to[b]++]));
    }
    if ((st = rbf_mpi_agree(comm, st)) != RBF_OK)
        goto done;
    int *sendcounts = counts, *sdispls = counts + size, *recvcounts = counts + 2 * size,
        *rdispls = counts + 3 * size;
    MPI_Alltoall(sendcounts, 1, MPI_INT, recvcounts, 1, MPI_INT, comm);
    size_t total = 0;
    for (int b = 0; b < size; b++) {
        if (total > INT_MAX)
            break;
        rdispls[b] = (int)total;
        total += (size_t)recvcounts[b];
    }
    rbf_mpi_record *in = NULL;
    if (total > INT_MAX)
        st = rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_decompose: this rank would receive %zu "
                           "particles: MPI counts stop at %d; use more ranks", total, INT_MAX);
    else if (!(in = malloc(total * sizeof *in + 1)))
        st = rbf_set_error(RBF_ERR_OUT_OF_MEMORY, "rbf_mpi_decompose: out of memory for %zu "
                           "received particles", total);
    if ((st = rbf_mpi_agree(comm, st)) != RBF_OK) {
        free(in);
        goto done;
    }
    MPI_Datatype record;
    MPI_Type_contiguous((int)sizeof(rbf_mpi_record), MPI_BYTE, &record);
    MPI_Type_commit(&record);
    MPI_Alltoallv(out, sendcounts, sdispls, record, in, recvcounts, rdispls, record, comm);
    MPI_Type_free(&record);
    *recv = in;
    *count = total;
done:
    free(out);
    free(boxes);
    free(n_to);
    free(counts);
    return st;
}
