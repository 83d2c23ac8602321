/* rbfrender-mpi's agreement over the ranks (rbfrender_mpi.h): every stage
 * ends with the worst exit code of all ranks, so that they stop together. */
#include <stdio.h>

#include <mpi.h>

#include "rbfrender_mpi.h"

int rbfrm_agree(int rc)
{
    int worst = rc;
    MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return worst;
}

int rbfrm_fail(const char *msg, int rc)
{
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    fprintf(stderr, "rbfrender-mpi: rank %d: %s\n", rank, msg);
    return rc;
}
