/* Scene life cycle: validating setters (copy the caller's arrays, leave the
 * scene untouched on error), info, and the range checks of a committed
 * scene; the commit itself is lib/scene/scene_commit.c. */
#include "scene/scene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/error.h"

void *rbf_scene_alloc_array(size_t n, size_t elem)
{
    if (n == 0 || n > SIZE_MAX / elem)
        return NULL;
    return malloc(n * elem);
}

rbf_status rbf_scene_create(rbf_scene **out)
{
    if (!out)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "out is NULL");
    rbf_scene *s = calloc(1, sizeof *s);
    if (!s)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate a scene");
    s->radius_const = 1.0f;
    s->value_const = 1.0f;
    s->num_fields = 1;
    s->quality = (rbf_bvh_quality)rbf_param_find("bvh_quality")->default_value; /* lib/params/params.c */
    s->max_leaf_size = (int)rbf_param_find("leaf_size")->default_value;
    s->keep_staged = 1;
    *out = s;
    return rbf_ok();
}

void rbf_scene_free_committed(rbf_scene *s)
{
    free(s->p.x);
    free(s->p.y);
    free(s->p.z);
    free(s->p.radius);
    free(s->p.value);
    free(s->p.field);
    free(s->p.attribute);
    memset(&s->p, 0, sizeof s->p);
    rbf_bvh_free(&s->bvh);
    s->committed = 0;
}

void rbf_scene_release(rbf_scene *s)
{
    if (!s)
        return;
    rbf_scene_free_committed(s);
    rbf_bvh_device_release(&s->device);
    free(s->xyz);
    free(s->xyz_d);
    free(s->radii);
    free(s->values);
    free(s->fields);
    free(s->attribute);
    free(s);
}

/* Copies n elements, or reports why it cannot. */
static rbf_status copy_array(const void *src, size_t n, size_t elem, void **dst, const char *what)
{
    void *p = rbf_scene_alloc_array(n, elem);
    if (!p)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate %zu %s", n, what);
    memcpy(p, src, n * elem);
    *dst = p;
    return RBF_OK;
}

/* Checks and copies positions given as floats (xf) or doubles (xd). */
static rbf_status stage_positions(rbf_scene *s, const float *xf, const double *xd, size_t n)
{
    if (!s)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (!xf && !xd)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "xyz is NULL");
    if (n == 0)
        return rbf_fail(RBF_ERR_NO_PARTICLES, "n = 0: a scene needs at least one particle");
    if (n > UINT32_MAX / 2 || n > SIZE_MAX / (3 * sizeof(double)))
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "n = %zu particles exceeds the limit of %u", n,
                        (unsigned)(UINT32_MAX / 2));
    for (size_t i = 0; i < 3 * n; ++i) {
        const double v = xf ? (double)xf[i] : xd[i];
        if (!isfinite(v))
            return rbf_fail(RBF_ERR_NONFINITE_POSITION, "xyz[%zu] (particle %zu, %c) is %g",
                            i, i / 3, "xyz"[i % 3], v);
        if (fabs(v) > RBF_COORD_MAX)
            return rbf_fail(RBF_ERR_BAD_PARAMETER,
                            "xyz[%zu] (particle %zu, %c) = %g is outside the representable "
                            "range |coordinate| <= %g",
                            i, i / 3, "xyz"[i % 3], v, RBF_COORD_MAX);
    }
    void *copy = NULL;
    const void *src = xf ? (const void *)xf : (const void *)xd;
    rbf_status st = copy_array(src, 3 * n, xf ? sizeof(float) : sizeof(double), &copy,
                               "position coordinates");
    if (st)
        return st;
    free(s->xyz);
    free(s->xyz_d);
    s->xyz = xf ? copy : NULL;
    s->xyz_d = xf ? NULL : copy;
    s->n = n;
    s->dropped &= ~(unsigned)DROPPED_POSITIONS;
    s->committed = 0;
    return rbf_ok();
}

rbf_status rbf_scene_set_positions(rbf_scene *s, const float *xyz, size_t n)
{
    return stage_positions(s, xyz, NULL, n);
}

rbf_status rbf_scene_set_positions_d(rbf_scene *s, const double *xyz, size_t n)
{
    return stage_positions(s, NULL, xyz, n);
}


static rbf_status check_radius(float r, size_t i, int per_particle)
{
    char name[48];
    if (per_particle)
        snprintf(name, sizeof name, "radii[%zu]", i);
    else
        snprintf(name, sizeof name, "radius");
    if (!(isfinite(r) && r > 0.0f))
        return rbf_fail(RBF_ERR_BAD_RADIUS, "%s = %g must be finite and > 0", name, (double)r);
    /* below: 1/r^2 overflows float (denormal radii would be silently wrong);
     * above: (sigma r)^2 does */
    if (r < RBF_RADIUS_MIN || r > RBF_RADIUS_MAX)
        return rbf_fail(RBF_ERR_BAD_RADIUS,
                        "%s = %g is %s the representable range [%g, %g] of radii", name,
                        (double)r, r < RBF_RADIUS_MIN ? "below" : "above", RBF_RADIUS_MIN,
                        RBF_RADIUS_MAX);
    return RBF_OK;
}

rbf_status rbf_scene_set_radius(rbf_scene *s, float radius)
{
    if (!s)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    rbf_status st = check_radius(radius, 0, 0);
    if (st)
        return st;
    free(s->radii);
    s->radii = NULL;
    s->radii_n = 0;
    s->radius_const = radius;
    s->dropped &= ~(unsigned)DROPPED_RADII;
    s->committed = 0;
    return rbf_ok();
}

rbf_status rbf_scene_set_radii(rbf_scene *s, const float *radii, size_t n)
{
    if (!s)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (!radii)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "radii is NULL");
    if (n == 0)
        return rbf_fail(RBF_ERR_NO_PARTICLES, "n = 0 radii");
    for (size_t i = 0; i < n; ++i) {
        rbf_status st = check_radius(radii[i], i, 1);
        if (st)
            return st;
    }
    void *copy = NULL;
    rbf_status st = copy_array(radii, n, sizeof(float), &copy, "radii");
    if (st)
        return st;
    free(s->radii);
    s->radii = copy;
    s->radii_n = n;
    s->dropped &= ~(unsigned)DROPPED_RADII;
    s->committed = 0;
    return rbf_ok();
}

rbf_status rbf_scene_set_value(rbf_scene *s, float value)
{
    if (!s)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (!isfinite(value))
        return rbf_fail(RBF_ERR_NONFINITE_VALUE, "value = %g must be finite", (double)value);
    free(s->values);
    s->values = NULL;
    s->values_n = 0;
    s->value_const = value;
    s->dropped &= ~(unsigned)DROPPED_VALUES;
    s->committed = 0;
    return rbf_ok();
}

rbf_status rbf_scene_set_values(rbf_scene *s, const float *values, size_t n)
{
    if (!s)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (!values)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "values is NULL");
    if (n == 0)
        return rbf_fail(RBF_ERR_NO_PARTICLES, "n = 0 values");
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(values[i]))
            return rbf_fail(RBF_ERR_NONFINITE_VALUE, "values[%zu] = %g must be finite", i,
                            (double)values[i]);
    void *copy = NULL;
    rbf_status st = copy_array(values, n, sizeof(float), &copy, "values");
    if (st)
        return st;
    free(s->values);
    s->values = copy;
    s->values_n = n;
    s->dropped &= ~(unsigned)DROPPED_VALUES;
    s->committed = 0;
    return rbf_ok();
}

rbf_status rbf_scene_set_attribute(rbf_scene *s, const float *attribute, size_t n)
{
    if (!s)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (!attribute && n != 0)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "attribute is NULL with n = %zu", n);
    if (attribute && n == 0)
        return rbf_fail(RBF_ERR_NO_PARTICLES, "n = 0 attribute values");
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(attribute[i]))
            return rbf_fail(RBF_ERR_NONFINITE_VALUE, "attribute[%zu] = %g must be finite", i,
                            (double)attribute[i]);
    void *copy = NULL;
    if (attribute) {
        rbf_status st = copy_array(attribute, n, sizeof(float), &copy, "attribute");
        if (st)
            return st;
    }
    free(s->attribute);
    s->attribute = copy;
    s->attribute_n = n;
    s->committed = 0;
    return rbf_ok();
}

rbf_status rbf_scene_set_fields(rbf_scene *s, const uint32_t *ids, size_t n, uint32_t num_fields)
{
    if (!s)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (num_fields == 0 || num_fields > 64)
        return rbf_fail(RBF_ERR_BAD_FIELD_ID, "num_fields = %u must be in [1, 64]", num_fields);
    if (!ids) {
        if (num_fields != 1)
            return rbf_fail(RBF_ERR_NULL_ARGUMENT, "ids is NULL with num_fields = %u", num_fields);
        free(s->fields);
        s->fields = NULL;
        s->fields_n = 0;
        s->num_fields = 1;
        s->dropped &= ~(unsigned)DROPPED_FIELDS;
        s->committed = 0;
        return rbf_ok();
    }
    if (n == 0)
        return rbf_fail(RBF_ERR_NO_PARTICLES, "n = 0 field ids");
    for (size_t i = 0; i < n; ++i)
        if (ids[i] >= num_fields)
            return rbf_fail(RBF_ERR_BAD_FIELD_ID, "ids[%zu] = %u is not below num_fields = %u", i,
                            ids[i], num_fields);
    void *copy = NULL;
    rbf_status st = copy_array(ids, n, sizeof(uint32_t), &copy, "field ids");
    if (st)
        return st;
    free(s->fields);
    s->fields = copy;
    s->fields_n = n;
    s->num_fields = num_fields;
    s->dropped &= ~(unsigned)DROPPED_FIELDS;
    s->committed = 0;
    return rbf_ok();
}

rbf_status rbf_scene_set_bvh_options(rbf_scene *s, rbf_bvh_quality quality, int max_leaf_size)
{
    if (!s)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if ((int)quality < RBF_BVH_LOW || quality > RBF_BVH_HIGH)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "quality = %d is not an rbf_bvh_quality", (int)quality);
    rbf_status st = rbf_param_check_value(rbf_param_find("leaf_size"), max_leaf_size, "max_leaf_size");
    if (st)
        return st;
    s->quality = quality;
    s->max_leaf_size = max_leaf_size;
    s->committed = 0;
    return rbf_ok();
}

rbf_status rbf_scene_set_build_threads(rbf_scene *s, int threads)
{
    if (!s)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (threads < 0 || threads > 1024)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "threads = %d must be in [0, 1024] (0: one per core)",
                        threads);
    s->build_threads = threads;
    return rbf_ok();
}

rbf_status rbf_scene_set_center(rbf_scene *s, const double center[3])
{
    if (!s)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (center)
        for (int a = 0; a < 3; ++a)
            if (!isfinite(center[a]) || fabs(center[a]) > RBF_COORD_MAX)
                return rbf_fail(RBF_ERR_NONFINITE_POSITION, "center[%d] = %g must be finite and "
                                "within %g", a, center[a], RBF_COORD_MAX);
    s->fixed_center = center != NULL;
    for (int a = 0; a < 3; ++a)
        s->center[a] = center ? center[a] : 0.0;
    s->committed = 0;
    return rbf_ok();
}

rbf_status rbf_scene_set_keep_staged(rbf_scene *s, int keep)
{
    if (!s)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (keep != 0 && keep != 1)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "keep = %d must be 0 or 1", keep);
    s->keep_staged = keep;
    return rbf_ok();
}

rbf_status rbf_scene_get_info(const rbf_scene *s, rbf_scene_info *info)
{
    if (!s || !info)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s is NULL", s ? "info" : "scene");
    memset(info, 0, sizeof *info);
    info->num_particles = s->n;
    info->num_fields = s->num_fields;
    /* staged arrays may have been dropped: the committed ones then tell */
    info->per_particle_radius = s->radii != NULL || (s->committed && s->p.radius);
    info->per_particle_value = s->values != NULL || (s->committed && s->p.value);
    info->builds = s->builds;
    info->staged_bytes = (s->xyz ? 3 * s->n * sizeof(float) : 0) +
                         (s->xyz_d ? 3 * s->n * sizeof(double) : 0) + s->radii_n * sizeof(float) +
                         s->values_n * sizeof(float) + s->fields_n * sizeof(uint32_t) +
                         s->attribute_n * sizeof(float);
    info->build_ms = s->build_ms;
    if (!s->committed)
        return rbf_ok();
    const rbf_particles *p = &s->p;
    for (int a = 0; a < 3; ++a) {
        info->center[a] = p->center[a];
        info->bounds_lo[a] = (float)(p->lo[a] + p->center[a]);
        info->bounds_hi[a] = (float)(p->hi[a] + p->center[a]);
    }
    info->max_radius = p->max_radius;
    info->bvh_nodes = s->bvh.num_nodes;
    info->bvh_leaves = s->bvh.num_leaves;
    info->bvh_depth = s->bvh.depth;
    size_t per = 3 * sizeof(float) + (p->radius ? sizeof(float) : 0) +
                 (p->value ? sizeof(float) : 0) + (p->field ? sizeof(uint32_t) : 0) +
                 (p->attribute ? sizeof(float) : 0);
    info->bytes = p->n * per + s->bvh.num_nodes * sizeof(rbf_bvh_node);
    return rbf_ok();
}

rbf_status rbf_scene_check_kappa(const rbf_scene *s, float kappa)
{
    const double bound = (double)kappa * s->abs_value_sum;
    if (bound > RBF_FIELD_MAX)
        return rbf_fail(RBF_ERR_BAD_KAPPA,
                        "kappa = %g times the sum of |values| (%g) is %g: field sums could overflow "
                        "float (representable range: kappa * sum |k_i| <= %g); scale kappa or the "
                        "values down",
                        (double)kappa, s->abs_value_sum, bound, RBF_FIELD_MAX);
    return RBF_OK;
}

rbf_status rbf_scene_check_column(const rbf_scene *s, float kappa, double kernel_scale)
{
    /* amp = kappa * scale * k_i is a float in the packet kernel */
    const double field = (double)kappa * kernel_scale * s->abs_value_sum;
    const char *smooth = kernel_scale != 1.0 ? " times the smooth kernel's scale" : "";
    if (field > RBF_FIELD_MAX)
        return rbf_fail(RBF_ERR_BAD_KAPPA,
                        "kappa = %g%s times the sum of |values| (%g) is %g: projection sums could "
                        "overflow float (representable range: kappa * sum |k_i| <= %g); scale "
                        "kappa or the values down",
                        (double)kappa, smooth, s->abs_value_sum, field, RBF_FIELD_MAX);
    /* one particle's column is at most kappa scale |k_i| r_i sqrt(2 pi) (the
     * untruncated Gaussian's line integral through its centre), so no pixel
     * and no partial sum of the float columns exceeds this bound */
    const double column = (double)kappa * kernel_scale * 2.5066282746310002 * s->abs_column_sum;
    if (column > RBF_COLUMN_MAX)
        return rbf_fail(RBF_ERR_BAD_KAPPA,
                        "kappa = %g%s times sqrt(2 pi) times the sum of |values| times radii (%g) "
                        "is %g: column densities could overflow float (representable range of "
                        "the projection: kappa * sqrt(2 pi) * sum |k_i| r_i <= %g); scale kappa, "
                        "the values or the radii down",
                        (double)kappa, smooth, s->abs_column_sum, column, RBF_COLUMN_MAX);
    return RBF_OK;
}
