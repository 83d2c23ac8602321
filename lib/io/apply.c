/* Hands a particle container to a scene. Kept apart from the readers so they
 * build and fuzz without the core library. */
#include "rbfvol_io.h"

rbf_status rbf_particle_data_apply(const rbf_particle_data *d, rbf_scene *scene)
{
    rbf_status st;
    if (!d || !scene)
        return rbf_set_error(RBF_ERR_NULL_ARGUMENT,
                             "RBF_ERR_NULL_ARGUMENT: rbf_particle_data_apply: %s is NULL",
                             d ? "scene" : "data");
    if (!d->xyz && !d->xyz64)
        return rbf_set_error(RBF_ERR_NULL_ARGUMENT,
                             "RBF_ERR_NULL_ARGUMENT: rbf_particle_data_apply: data has no "
                             "positions (xyz and xyz64 are NULL)");
    if (d->n == 0)
        return rbf_set_error(RBF_ERR_NO_PARTICLES,
                             "RBF_ERR_NO_PARTICLES: rbf_particle_data_apply: data holds no "
                             "particles (n = 0)");
    if (d->num_fields > 1 && !d->field)
        return rbf_set_error(RBF_ERR_BAD_FIELD_ID,
                             "RBF_ERR_BAD_FIELD_ID: rbf_particle_data_apply: data has %u "
                             "fields but no field ids (field is NULL)", (unsigned)d->num_fields);
    if ((st = d->xyz64 ? rbf_scene_set_positions_d(scene, d->xyz64, d->n)
                       : rbf_scene_set_positions(scene, d->xyz, d->n)) != RBF_OK)
        return st;
    st = d->radius ? rbf_scene_set_radii(scene, d->radius, d->n)
                   : rbf_scene_set_radius(scene, d->const_radius);
    if (st != RBF_OK)
        return st;
    st = d->value ? rbf_scene_set_values(scene, d->value, d->n)
                  : rbf_scene_set_value(scene, d->const_value);
    if (st != RBF_OK)
        return st;
    return d->num_fields > 1 ? rbf_scene_set_fields(scene, d->field, d->n, d->num_fields)
                             : rbf_scene_set_fields(scene, NULL, d->n, 1);
}
