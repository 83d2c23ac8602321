/* The two compositors, on the communicator in visibility order. Both use the
 * over operator (over_op.c); MPI applies it in rank order, front to back.
 *   REDUCE: MPI_Reduce of the whole image to the root.
 *   REDUCE_SCATTER: MPI_Reduce_scatter_block leaves band i of the composited
 *   image (pixels padded to a multiple of P) on rank i, MPI_Gather collects the
 *   bands on the root. MPI libraries run better algorithms for it at many
 *   ranks (docs/distributed.md). */
#include "mpi_internal.h"

#include <stdlib.h>
#include <string.h>

static rbf_status reduce(rbf_mpi_domain *d, int root, float *image, size_t pixels, float *out)
{
    MPI_Op op;
    MPI_Datatype pixel;
    rbf_mpi_over_op(&op, &pixel);
    int me;
    MPI_Comm_rank(d->ordered, &me);
    if (me == root && image == out)
        MPI_Reduce(MPI_IN_PLACE, out, (int)pixels, pixel, op, root, d->ordered);
    else
        MPI_Reduce(image, out, (int)pixels, pixel, op, root, d->ordered);
    return RBF_OK;
}

static rbf_status reduce_scatter(rbf_mpi_domain *d, int root, float *image, size_t pixels,
                                 float *out)
{
    MPI_Op op;
    MPI_Datatype pixel;
    rbf_mpi_over_op(&op, &pixel);
    int me, size = d->size;
    MPI_Comm_rank(d->ordered, &me);
    size_t band = (pixels + (size_t)size - 1) / (size_t)size, padded = band * (size_t)size;
    /* padded copy of the image, then this rank's band; on the root the gathered image too */
    size_t need = padded + band + (me == root ? padded : 0);
    rbf_status st = RBF_OK;
    if (d->bands_pixels < need) {
        free(d->bands);
        d->bands_pixels = 0;
        if ((d->bands = malloc(need * 4 * sizeof(float))))
            d->bands_pixels = need;
        else
            st = rbf_set_error(RBF_ERR_OUT_OF_MEMORY, "rbf_mpi_render: out of memory for %zu "
                               "pixels of bands", need);
    }
    if ((st = rbf_mpi_agree(d->comm, st)) != RBF_OK)
        return st;
    float *full = d->bands, *mine = full + 4 * padded, *gathered = mine + 4 * band;
    memcpy(full, image, pixels * 4 * sizeof(float));
    memset(full + 4 * pixels, 0, (padded - pixels) * 4 * sizeof(float)); /* transparent */
    MPI_Reduce_scatter_block(full, mine, (int)band, pixel, op, d->ordered);
    MPI_Gather(mine, (int)band, pixel, gathered, (int)band, pixel, root, d->ordered);
    if (me == root)
        memcpy(out, gathered, pixels * 4 * sizeof(float));
    return RBF_OK;
}

rbf_status rbf_mpi_composite(rbf_mpi_domain *d, rbf_compositor how, int ordered_root,
                             float *image, size_t pixels, float *out)
{
    if (how == RBF_COMPOSITE_REDUCE_SCATTER)
        return reduce_scatter(d, ordered_root, image, pixels, out);
    return reduce(d, ordered_root, image, pixels, out);
}
