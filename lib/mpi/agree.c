/* rbf_mpi_agree: one rank's failure becomes every rank's, so that no rank
 * enters a collective the others have left (the "no hang" rule). */
#include "mpi_internal.h"

#include <stdio.h>
#include <string.h>

rbf_status rbf_mpi_agree(MPI_Comm comm, rbf_status local)
{
    int rank, size;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    /* The lowest failing rank speaks for all: one allreduce when all went well. */
    int mine = local == RBF_OK ? size : rank, first;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
    if (first == size)
        return RBF_OK;
    char message[1024];
    int status = (int)local;
    if (rank == first) {
        /* the failing rank's own message, unless it was already prefixed by a
         * nested agreement */
        snprintf(message, sizeof message, "%s", rbf_last_error());
    }
    MPI_Bcast(&status, 1, MPI_INT, first, comm);
    MPI_Bcast(message, (int)sizeof message, MPI_CHAR, first, comm);
    message[sizeof message - 1] = '\0';
    if (strncmp(message, "rank ", 5) == 0)
        return rbf_set_error((rbf_status)status, "%s", message);
    return rbf_set_error((rbf_status)status, "rank %d: %s", first, message);
}
