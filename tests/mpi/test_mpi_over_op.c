/* The over operator under MPI: each rank holds a random premultiplied image;
 * MPI_Reduce and MPI_Reduce_scatter_block with rbf_mpi_over_op on a
 * communicator in a scrambled order must equal the images composited front to
 * back in that order, here in double on rank 0 (independent of
 * rbf_composite_over). With distinct colours per rank, a reduction in any other
 * order (or a commutative treatment) differs by far more than the bound. */
#include "mpi_check.h"

#define W 37
#define H 23 /* 851 pixels: not a multiple of 2, 3 or 4, so the bands are padded */

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    int rank, size;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    const size_t pixels = W * H;

    /* front-to-back order: a scramble of the ranks, the same on all */
    int *order = malloc((size_t)size * sizeof *order);
    for (int i = 0; i < size; i++)
        order[i] = (i * 5 + 2) % size;
    if (size % 5 == 0) /* keep it a permutation */
        for (int i = 0; i < size; i++)
            order[i] = size - 1 - i;
    MPI_Group world, ordered_group;
    MPI_Comm ordered;
    MPI_Comm_group(MPI_COMM_WORLD, &world);
    MPI_Group_incl(world, size, order, &ordered_group);
    MPI_Comm_create(MPI_COMM_WORLD, ordered_group, &ordered);

    /* this rank's image: a colour of its own, alpha in [0.1, 0.9], premultiplied */
    float *img = malloc(4 * pixels * sizeof *img);
    uint64_t seed = 1000 + (uint64_t)rank;
    for (size_t i = 0; i < pixels; i++) {
        float a = 0.1f + 0.8f * (float)mc_rand(&seed);
        img[4 * i + 0] = a * (float)((rank % 3) == 0);
        img[4 * i + 1] = a * (float)((rank % 3) == 1) * (float)mc_rand(&seed);
        img[4 * i + 2] = a * (float)((rank % 3) == 2 || rank == 3);
        img[4 * i + 3] = a;
    }
    float *all = rank == 0 ? malloc((size_t)size * 4 * pixels * sizeof *all) : NULL;
    MPI_Gather(img, (int)(4 * pixels), MPI_FLOAT, all, (int)(4 * pixels), MPI_FLOAT, 0, MPI_COMM_WORLD);

    MPI_Op op;
    MPI_Datatype pixel;
    CHECK(rbf_mpi_over_op(&op, &pixel) == RBF_OK, "%s", rbf_last_error());
    int ordered_rank_of_0 = 0;
    for (int i = 0; i < size; i++)
        if (order[i] == 0)
            ordered_rank_of_0 = i;

    float *reduced = malloc(4 * pixels * sizeof *reduced);
    MPI_Reduce(img, reduced, (int)pixels, pixel, op, ordered_rank_of_0, ordered);

    size_t band = (pixels + (size_t)size - 1) / (size_t)size;
    float *padded = calloc(4 * band * (size_t)size, sizeof *padded);
    float *mine = malloc(4 * band * sizeof *mine);
    float *gathered = malloc(4 * band * (size_t)size * sizeof *gathered);
    memcpy(padded, img, 4 * pixels * sizeof *img);
    MPI_Reduce_scatter_block(padded, mine, (int)band, pixel, op, ordered);
    MPI_Gather(mine, (int)band, pixel, gathered, (int)band, pixel, ordered_rank_of_0, ordered);

    if (rank == 0) {
        double worst_reduce = 0, worst_rs = 0, worst_reversed = 0;
        for (size_t i = 0; i < pixels; i++) {
            double c[4] = {0, 0, 0, 0}, r[4] = {0, 0, 0, 0};
            /* back to front: c = src + (1 - src.a) c, front rank last */
            for (int k = size - 1; k >= 0; k--) {
                const float *s = all + (size_t)order[k] * 4 * pixels + 4 * i;
                double t = 1.0 - s[3];
                for (int ch = 0; ch < 4; ch++)
                    c[ch] = s[ch] + t * c[ch];
                const float *s2 = all + (size_t)order[size - 1 - k] * 4 * pixels + 4 * i;
                double t2 = 1.0 - s2[3];
                for (int ch = 0; ch < 4; ch++)
                    r[ch] = s2[ch] + t2 * r[ch];
            }
            for (int ch = 0; ch < 4; ch++) {
                worst_reduce = fmax(worst_reduce, fabs(reduced[4 * i + ch] - c[ch]));
                worst_rs = fmax(worst_rs, fabs(gathered[4 * i + ch] - c[ch]));
                worst_reversed = fmax(worst_reversed, fabs(r[ch] - c[ch]));
            }
        }
        printf("P = %d: MPI_Reduce max |diff| %.3g, Reduce_scatter_block + Gather %.3g "
               "(the reversed order would differ by %.3g)\n", size, worst_reduce, worst_rs,
               worst_reversed);
        CHECK(worst_reduce <= 1e-6, "MPI_Reduce differs from the serial composite by %g", worst_reduce);
        CHECK(worst_rs <= 1e-6, "Reduce_scatter differs from the serial composite by %g", worst_rs);
        if (size > 1)
            CHECK(worst_reversed > 1e-2, "the test cannot tell orders apart (%g)", worst_reversed);
    }
    MPI_Comm_free(&ordered);
    MPI_Group_free(&ordered_group);
    MPI_Group_free(&world);
    free(order), free(img), free(all), free(reduced), free(padded), free(mine), free(gathered);
    return mc_finish("mpi_over_op");
}
