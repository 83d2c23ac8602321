/* The particle container: defaults, freeing, and handing it to a scene. */
#include "io_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

rbf_read_options rbf_read_options_default(void)
{
    rbf_read_options o;
    memset(&o, 0, sizeof o);
    o.format = RBF_FORMAT_AUTO;
    o.radius_mode = RBF_RADIUS_AUTO;
    o.radius = 1.0f;
    o.radius_scale = 1.0f;
    o.value_mode = RBF_VALUE_CONSTANT;
    o.value = 1.0f;
    o.field_mode = RBF_FIELD_ONE;
    o.max_particles = 2147483647u; /* scene indices are 32-bit in the BVH */
    return o;
}

rbf_status io_check_options(const rbf_read_options *o, rbf_io_error *err)
{
    const char *bad = NULL;
    if (strcmp(rbf_format_name(o->format), "unknown") == 0)
        bad = "format";
    else if ((unsigned)o->radius_mode > RBF_RADIUS_SMOOTHING)
        bad = "radius_mode";
    else if (!(isfinite(o->radius) && o->radius > 0.0f))
        bad = "radius (must be > 0)";
    else if (!(isfinite(o->radius_scale) && o->radius_scale > 0.0f))
        bad = "radius_scale (must be > 0)";
    else if (!(isfinite(o->smoothing_factor) && o->smoothing_factor >= 0.0f))
        bad = "smoothing_factor (must be >= 0)";
    else if ((unsigned)o->value_mode > RBF_VALUE_MASS_DENSITY)
        bad = "value_mode";
    else if (!isfinite(o->value))
        bad = "value (must be finite)";
    else if (o->value_mode == RBF_VALUE_COLUMN && !o->value_column && !o->npy_values)
        bad = "value_column (RBF_VALUE_COLUMN needs a column name)";
    else if ((unsigned)o->field_mode > RBF_FIELD_TYPE)
        bad = "field_mode";
    else if (o->hdf5_part_type < 0 || o->hdf5_part_type > 99)
        bad = "hdf5_part_type (0..99)";
    else if (o->max_particles == 0)
        bad = "max_particles";
    else if (o->attribute_column && !o->attribute_column[0])
        bad = "attribute_column (empty name: use NULL for none)";
    else if (o->npy_fields && o->field_mode != RBF_FIELD_TYPE)
        bad = "npy_fields (needs field_mode RBF_FIELD_TYPE: the ids are the types)";
    if (bad)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "bad read option: %s", bad);
    if (o->select) { /* a malformed selection is reported before the file is read */
        rbf_selection *sel;
        rbf_status st = io_selection_compile(o->select, &sel, err);
        rbf_selection_free(sel);
        return st;
    }
    return RBF_OK;
}

const char *io_radius_column(const rbf_read_options *opt)
{
    return opt->radius_column ? opt->radius_column : "radius";
}

void rbf_particle_data_free(rbf_particle_data *d)
{
    uint32_t f;
    if (!d)
        return;
    free(d->xyz);
    free(d->xyz64);
    free(d->radius);
    free(d->value);
    free(d->field);
    free(d->attribute);
    free(d->labels);
    if (d->field_names)
        for (f = 0; f < d->num_fields; f++)
            free(d->field_names[f]);
    free(d->field_names);
    memset(d, 0, sizeof *d);
}
