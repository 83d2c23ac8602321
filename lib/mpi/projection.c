/* rbf_mpi_render_projection: projection mode over the ranks. A column density
 * is a sum over particles, so each rank projects the particles it owns (no
 * ghosts: a ghost would be counted twice) and MPI_Reduce with MPI_SUM adds the
 * ranks' images; no order is needed. */
#include "mpi_internal.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

rbf_status rbf_mpi_render_projection(MPI_Comm comm, rbf_mpi_domain *d, const rbf_scene *scene,
                                     const rbf_camera *camera, uint32_t num_fields,
                                     const rbf_render_params *p, int root, float *out)
{
    rbf_status st = RBF_OK;
    int same = MPI_UNEQUAL, rank;
    MPI_Comm_rank(comm, &rank);
    if (!d)
        st = rbf_set_error(RBF_ERR_NULL_ARGUMENT, "rbf_mpi_render_projection: domain is NULL");
    else if (MPI_Comm_compare(comm, d->comm, &same), same != MPI_CONGRUENT && same != MPI_IDENT)
        st = rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_render_projection: comm is not the "
                           "communicator the domain was made on");
    else if (!camera || !p)
        st = rbf_set_error(RBF_ERR_NULL_ARGUMENT, "rbf_mpi_render_projection: %s is NULL",
                           !camera ? "camera" : "params");
    else if (d->sigma != 0.0f)
        st = rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_render_projection: the domain's scenes "
                           "hold ghosts, which would be counted twice: decompose with "
                           "options.ghosts = 0");
    else if (root < 0 || root >= d->size)
        st = rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_render_projection: root = %d is not a "
                           "rank of the communicator (0..%d)", root, d->size - 1);
    else if ((st = rbf_params_check(p, RBF_PARAM_PROJECTION)) != RBF_OK)
        ;
    else if (num_fields < 1 ||
             (double)p->width * p->height * num_fields > (double)INT_MAX)
        st = rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_render_projection: %d x %d pixels of "
                           "%u fields: MPI counts stop at %d values", p->width, p->height,
                           num_fields, INT_MAX);
    else if (rank == root && !out)
        st = rbf_set_error(RBF_ERR_NULL_ARGUMENT, "rbf_mpi_render_projection: out is NULL on the root");
    if (st == RBF_OK && scene) {
        rbf_scene_info info;
        if ((st = rbf_scene_get_info(scene, &info)) == RBF_OK && info.num_fields != num_fields)
            st = rbf_set_error(RBF_ERR_BAD_FIELD_ID, "rbf_mpi_render_projection: num_fields = %u, "
                               "but the local scene has %u", num_fields, info.num_fields);
    }
    if ((st = rbf_mpi_agree(comm, st)) != RBF_OK)
        return st;

    unsigned long long hashes[RBF_MPI_PARAM_PARTS];
    const char *names[RBF_MPI_PARAM_PARTS] = {"camera", "root or num_fields"};
    hashes[0] = rbf_mpi_hash_camera(camera);
    hashes[1] = (unsigned long long)num_fields | ((unsigned long long)(unsigned)root << 32);
    int parts = 2 + rbf_mpi_hash_param_parts(p, num_fields, hashes + 2, names + 2);
    int differs = rbf_mpi_hashes_differ(d->comm, hashes, parts);
    if (differs)
        return rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_render_projection: the ranks passed "
                             "different %s%s; every rank must pass the same", names[differs - 1],
                             differs > 2 ? " (a render parameter)" : "");

    size_t count = (size_t)p->width * (size_t)p->height * num_fields;
    float *mine = malloc(count * sizeof *mine);
    if (!mine)
        st = rbf_set_error(RBF_ERR_OUT_OF_MEMORY, "rbf_mpi_render_projection: out of memory for "
                           "%zu values", count);
    else if (scene)
        st = rbf_render_projection(scene, camera, p, mine, NULL);
    else
        memset(mine, 0, count * sizeof *mine); /* no particle: adds nothing */
    if ((st = rbf_mpi_agree(d->comm, st)) == RBF_OK)
        MPI_Reduce(mine, d->rank == root ? out : NULL, (int)count, MPI_FLOAT, MPI_SUM, root, d->comm);
    free(mine);
    return st;
}
