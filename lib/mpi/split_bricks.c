/* The bricks of rbf_mpi_decompose. The core's weighted bisection
 * (rbf_kdtree_build) runs once, on rank 0, over a sample of at most
 * options.sample_size particles gathered from all ranks (every k-th by global
 * index); the boxes are broadcast and every rank rebuilds the same tree from
 * them. One gather and one broadcast, against log2(P) rounds of histogram
 * allreduces for a distributed median, and the cut rule is the one the core
 * tests in one process. The price is sampling: each brick's weight is estimated
 * from sample_size / P particles (about 3% at 1024 ranks with 2^20). */
#include "mpi_internal.h"

#include <stdlib.h>

rbf_status rbf_mpi_split_bricks(MPI_Comm comm, const rbf_mpi_particles *local,
                                const rbf_mpi_decompose_options *opt, const rbf_mpi_global *g,
                                rbf_kdtree **tree)
{
    int rank, size;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    *tree = NULL;
    unsigned long long n = local->n, offset = 0;
    MPI_Exscan(&n, &offset, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
    if (rank == 0)
        offset = 0; /* MPI_Exscan leaves rank 0's undefined */
    unsigned long long k = (g->total + opt->sample_size - 1) / opt->sample_size;
    unsigned long long first = (k - offset % k) % k; /* first local index with (offset+i) % k == 0 */
    int m = first < n ? (int)((n - 1 - first) / k + 1) : 0;

    rbf_status st = RBF_OK;
    double *xyz = malloc(3 * (size_t)m * sizeof *xyz + 1), *w = malloc((size_t)m * sizeof *w + 1);
    if (!xyz || !w)
        st = rbf_set_error(RBF_ERR_OUT_OF_MEMORY, "rbf_mpi_decompose: out of memory for %d samples", m);
    for (int j = 0; st == RBF_OK && j < m; j++) {
        size_t i = (size_t)(first + (unsigned long long)j * k);
        for (int a = 0; a < 3; a++)
            xyz[3 * j + a] = local->xyz[3 * i + a];
        double r = local->radii ? local->radii[i] : local->radius;
        w[j] = opt->weighting == RBF_MPI_WEIGHT_COST ? r * r * r : 1.0;
    }
    int *counts = NULL, *displs = NULL, total = 0;
    double *all_xyz = NULL, *all_w = NULL;
    if (rank == 0) {
        counts = malloc(2 * (size_t)size * sizeof *counts);
        if (!counts)
            st = rbf_set_error(RBF_ERR_OUT_OF_MEMORY, "rbf_mpi_decompose: out of memory");
    }
    int gather_ok = rank != 0 || counts;
    MPI_Allreduce(MPI_IN_PLACE, &gather_ok, 1, MPI_INT, MPI_MIN, comm);
    if (gather_ok)
        MPI_Gather(&m, 1, MPI_INT, counts, 1, MPI_INT, 0, comm);
    if (rank == 0 && counts) {
        displs = counts + size;
        for (int r = 0; r < size; r++) {
            displs[r] = total;
            total += counts[r];
        }
        all_xyz = malloc(3 * (size_t)total * sizeof *all_xyz + 1);
        all_w = malloc((size_t)total * sizeof *all_w + 1);
        if (!all_xyz || !all_w)
            st = rbf_set_error(RBF_ERR_OUT_OF_MEMORY, "rbf_mpi_decompose: out of memory for %d "
                               "samples on rank 0", total);
    }
    if ((st = rbf_mpi_agree(comm, st)) == RBF_OK) {
        MPI_Gatherv(w, m, MPI_DOUBLE, all_w, counts, displs, MPI_DOUBLE, 0, comm);
        if (rank == 0)
            for (int r = 0; r < size; r++)
                counts[r] *= 3, displs[r] *= 3;
        MPI_Gatherv(xyz, 3 * m, MPI_DOUBLE, all_xyz, counts, displs, MPI_DOUBLE, 0, comm);
    }
    free(xyz);
    free(w);
    free(counts);
    if (st != RBF_OK) {
        free(all_xyz);
        free(all_w);
        return st;
    }

    rbf_box *boxes = malloc((size_t)size * sizeof *boxes);
    if (!boxes)
        st = rbf_set_error(RBF_ERR_OUT_OF_MEMORY, "rbf_mpi_decompose: out of memory");
    if (rank == 0 && st == RBF_OK) {
        rbf_kdtree *t = NULL;
        st = rbf_kdtree_build(all_xyz, all_w, (size_t)total, size, &g->bounds, &t);
        for (int b = 0; st == RBF_OK && b < size; b++)
            st = rbf_kdtree_brick(t, b, &boxes[b]);
        rbf_kdtree_release(t);
    }
    free(all_xyz);
    free(all_w);
    if ((st = rbf_mpi_agree(comm, st)) == RBF_OK) {
        MPI_Bcast(boxes, 6 * size, MPI_DOUBLE, 0, comm);
        st = rbf_kdtree_from_boxes(boxes, size, tree);
    }
    free(boxes);
    if ((st = rbf_mpi_agree(comm, st)) != RBF_OK) {
        rbf_kdtree_release(*tree);
        *tree = NULL;
    }
    return st;
}
