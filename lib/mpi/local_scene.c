/* The local scene of rbf_mpi_decompose: the received particles, owned ones
 * first then the ghosts (each group in arrival order: by source rank, then the
 * source's order, so the same inputs give the same scene), committed. */
#include "mpi_internal.h"

#include <stdlib.h>

rbf_status rbf_mpi_local_scene(rbf_mpi_record *recv, size_t count, const rbf_mpi_global *g,
                               const rbf_mpi_decompose_options *opt, rbf_scene **out,
                               size_t *owned)
{
    *out = NULL;
    *owned = 0;
    for (size_t i = 0; i < count; i++)
        *owned += !recv[i].ghost;
    if (count == 0)
        return RBF_OK;
    double *xyz = malloc(3 * count * sizeof *xyz);
    float *radii = g->per_particle_radius ? malloc(count * sizeof *radii) : NULL;
    float *values = g->per_particle_value ? malloc(count * sizeof *values) : NULL;
    uint32_t *fields = g->num_fields > 1 ? malloc(count * sizeof *fields) : NULL;
    float *attribute = g->has_attribute ? malloc(count * sizeof *attribute) : NULL;
    rbf_status st = RBF_OK;
    if (!xyz || (g->per_particle_radius && !radii) || (g->per_particle_value && !values) ||
        (g->num_fields > 1 && !fields) || (g->has_attribute && !attribute))
        st = rbf_set_error(RBF_ERR_OUT_OF_MEMORY, "rbf_mpi_decompose: out of memory for %zu local "
                           "particles", count);
    size_t next[2] = {0, *owned}; /* owned, ghosts */
    for (size_t i = 0; st == RBF_OK && i < count; i++) {
        const rbf_mpi_record *r = &recv[i];
        size_t j = next[r->ghost ? 1 : 0]++;
        for (int a = 0; a < 3; a++)
            xyz[3 * j + a] = r->xyz[a];
        if (radii)
            radii[j] = r->radius;
        if (values)
            values[j] = r->value;
        if (fields)
            fields[j] = r->field;
        if (attribute)
            attribute[j] = r->attribute;
    }
    rbf_scene *s = NULL;
    if (st == RBF_OK)
        st = rbf_scene_create(&s);
    if (st == RBF_OK)
        st = rbf_scene_set_positions_d(s, xyz, count);
    if (st == RBF_OK)
        st = radii ? rbf_scene_set_radii(s, radii, count) : rbf_scene_set_radius(s, g->radius);
    if (st == RBF_OK)
        st = values ? rbf_scene_set_values(s, values, count) : rbf_scene_set_value(s, g->value);
    if (st == RBF_OK && fields)
        st = rbf_scene_set_fields(s, fields, count, g->num_fields);
    if (st == RBF_OK && attribute)
        st = rbf_scene_set_attribute(s, attribute, count);
    /* the whole scene's centre on every rank: particles and samples round as in
     * one process, so the bricks' images are rbf_render's to the summation order */
    double centre[3];
    for (int a = 0; a < 3; a++)
        centre[a] = 0.5 * (g->bounds.lo[a] + g->bounds.hi[a]);
    if (st == RBF_OK)
        st = rbf_scene_set_center(s, centre);
    if (st == RBF_OK)
        st = rbf_scene_set_bvh_options(s, opt->bvh_quality, opt->max_leaf_size);
    if (st == RBF_OK)
        st = rbf_scene_set_build_threads(s, opt->build_threads);
    if (st == RBF_OK) /* the caller cannot address the local order anyway: halve the memory */
        st = rbf_scene_set_keep_staged(s, 0);
    if (st == RBF_OK)
        st = rbf_scene_commit(s);
    free(xyz);
    free(radii);
    free(values);
    free(fields);
    free(attribute);
    if (st != RBF_OK) {
        rbf_scene_release(s);
        return st;
    }
    *out = s;
    return RBF_OK;
}
