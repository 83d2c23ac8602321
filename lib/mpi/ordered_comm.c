/* The communicator in visibility order: its rank i is the rank whose brick is
 * i-th from the front, so MPI's non-commutative reductions, applied in rank
 * order, composite front to back. Every rank knows the whole order (same tree,
 * same camera), so MPI_Group_incl + MPI_Comm_create make it without the
 * all-gather of keys MPI_Comm_split would do. Kept while the order holds: for
 * an eye outside the data it changes only when the eye crosses a split plane. */
#include "mpi_internal.h"

#include <stdlib.h>
#include <string.h>

rbf_status rbf_mpi_ordered_comm(rbf_mpi_domain *d, const int *order, int *changed)
{
    *changed = 0;
    if (d->ordered != MPI_COMM_NULL && memcmp(order, d->order, (size_t)d->size * sizeof *order) == 0)
        return RBF_OK;
    /* order is the same on every rank, so every rank takes this branch together */
    rbf_status st = RBF_OK;
    if (!d->order && !(d->order = malloc((size_t)d->size * sizeof *d->order)))
        st = rbf_set_error(RBF_ERR_OUT_OF_MEMORY, "rbf_mpi_render: out of memory");
    if ((st = rbf_mpi_agree(d->comm, st)) != RBF_OK)
        return st;
    if (d->ordered != MPI_COMM_NULL)
        MPI_Comm_free(&d->ordered);
    MPI_Group all, front_to_back;
    MPI_Comm_group(d->comm, &all);
    MPI_Group_incl(all, d->size, order, &front_to_back);
    MPI_Comm_create(d->comm, front_to_back, &d->ordered);
    MPI_Group_free(&front_to_back);
    MPI_Group_free(&all);
    memcpy(d->order, order, (size_t)d->size * sizeof *order);
    *changed = 1;
    return RBF_OK;
}
