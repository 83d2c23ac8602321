/* The render description (scene_file.h): its defaults, its read options as
 * rbfvol_io takes them, and the names the schema uses. */
#include "scene_file.h"

#include <string.h>

/* ------------------------------------------------------------------ names */
/* The names are the library's (lib/params/enum_names.c); these keep the tools' error type. */
const char *rbft_bvh_quality_name(rbf_bvh_quality q) { return rbf_bvh_quality_name(q); }
const char *rbft_exp_mode_name(rbf_exp_mode m) { return rbf_exp_mode_name(m); }
const char *rbft_projection_name(rbf_projection p) { return rbf_projection_name(p); }

static rbft_status from_library(rbf_status st, rbft_error *err)
{
    return st == RBF_OK ? RBFT_OK : rbft_fail(err, RBFT_ERR_ARGUMENT, "%s", rbf_last_error());
}
rbft_status rbft_bvh_quality_from_name(const char *s, rbf_bvh_quality *out, rbft_error *err)
{
    return from_library(rbf_bvh_quality_from_name(s ? s : "", out), err);
}
rbft_status rbft_exp_mode_from_name(const char *s, rbf_exp_mode *out, rbft_error *err)
{
    return from_library(rbf_exp_mode_from_name(s ? s : "", out), err);
}
rbft_status rbft_projection_from_name(const char *s, rbf_projection *out, rbft_error *err)
{
    return from_library(rbf_projection_from_name(s ? s : "", out), err);
}

/* ------------------------------------------------------------ desc basics */
void rbft_desc_init(rbft_desc *d)
{
    memset(d, 0, sizeof *d);
    d->source = RBFT_SOURCE_GENERATOR;
    d->generator = RBFT_SCENE_CLUSTERED;
    d->n = 200000;
    d->seed = 1;
    strcpy(d->format, "auto");
    d->bvh_quality = RBF_BVH_MEDIUM;
    d->leaf_size = (int)rbf_param_find("leaf_size")->default_value; /* the library's */
    d->camera = rbf_camera_default();
    d->params = rbf_render_params_default();
    d->read = rbf_read_options_default();
    d->range[0] = 0.0f;
    d->range[1] = 1.0f;
    d->frame_last = UINT32_MAX;
    d->fps = 24;
}

rbf_read_options rbft_desc_read_options(const rbft_desc *d)
{
    rbf_read_options o = d->read;
    o.radius_column = d->radius_column[0] ? d->radius_column : NULL;
    o.value_column = d->value_column[0] ? d->value_column : NULL;
    o.npy_values = d->npy_values[0] ? d->npy_values : NULL;
    o.npy_radii = d->npy_radii[0] ? d->npy_radii : NULL;
    o.npy_fields = d->npy_fields[0] ? d->npy_fields : NULL;
    o.select = d->select[0] ? d->select : NULL;
    o.topology = d->topology[0] ? d->topology : NULL;
    return o;
}
