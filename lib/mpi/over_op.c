/* rbf_mpi_over_op: the premultiplied over operator as an MPI reduction. The
 * standard applies a non-commutative operator in rank order with invec the
 * lower-ranked operand, so on a communicator ordered front to back invec is the
 * front: inoutvec = invec over inoutvec, which is rbf_composite_over. */
#include "mpi_internal.h"

static MPI_Op over_op = MPI_OP_NULL;
static MPI_Datatype pixel_type = MPI_DATATYPE_NULL;

static void over(void *invec, void *inoutvec, int *len, MPI_Datatype *type)
{
    (void)type;
    rbf_composite_over((const float *)invec, (float *)inoutvec, (size_t)*len);
}

/* Frees the operator and the type when MPI_Finalize deletes MPI_COMM_SELF's
 * attributes (the standard's hook for cleaning up before finalize completes). */
static int free_at_finalize(MPI_Comm comm, int keyval, void *value, void *extra)
{
    (void)comm, (void)keyval, (void)value, (void)extra;
    if (over_op != MPI_OP_NULL)
        MPI_Op_free(&over_op);
    if (pixel_type != MPI_DATATYPE_NULL)
        MPI_Type_free(&pixel_type);
    return MPI_SUCCESS;
}

rbf_status rbf_mpi_over_op(MPI_Op *op, MPI_Datatype *pixel)
{
    if (!op || !pixel)
        return rbf_set_error(RBF_ERR_NULL_ARGUMENT, "rbf_mpi_over_op: %s is NULL", op ? "pixel" : "op");
    if (over_op == MPI_OP_NULL) {
        int keyval;
        MPI_Type_contiguous(4, MPI_FLOAT, &pixel_type);
        MPI_Type_commit(&pixel_type);
        MPI_Op_create(over, 0 /* not commutative: the order is the visibility order */, &over_op);
        MPI_Comm_create_keyval(MPI_COMM_NULL_COPY_FN, free_at_finalize, &keyval, NULL);
        MPI_Comm_set_attr(MPI_COMM_SELF, keyval, NULL);
    }
    *op = over_op;
    *pixel = pixel_type;
    return RBF_OK;
}
