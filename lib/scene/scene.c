/* Scene life cycle: validating setters (copy the caller's arrays, leave the
 * scene untouched on error), commit (centre, BVH, leaf order), info. */
#include "scene/scene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/error.h"
#include "runtime/clock.h"
#include "runtime/workers.h"

/* Refuses sizes whose byte count would overflow size_t. */
static void *alloc_array(size_t n, size_t elem)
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

static void free_committed(rbf_scene *s)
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
    free_committed(s);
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
    void *p = alloc_array(n, elem);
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

/* Coordinate j (0 .. 3n) of the staged positions. */
static double staged(const rbf_scene *s, size_t j)
{
    return s->xyz ? (double)s->xyz[j] : s->xyz_d[j];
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

/* After a commit with keep_staged = 0: frees the copies, remembering which
 * per-particle arrays existed so a re-commit cannot silently fall back to
 * constants. */
static void drop_staged(rbf_scene *s)
{
    s->dropped = DROPPED_POSITIONS | (s->radii ? DROPPED_RADII : 0u) |
                 (s->values ? DROPPED_VALUES : 0u) | (s->fields ? DROPPED_FIELDS : 0u);
    free(s->xyz);
    free(s->xyz_d);
    free(s->radii);
    free(s->values);
    free(s->fields);
    s->xyz = NULL;
    s->xyz_d = NULL;
    s->radii = s->values = NULL;
    s->fields = NULL;
    s->radii_n = s->values_n = s->fields_n = 0;
}

/* The commit's loops over the particles, on a fixed split into chunks
 * (rbf_chunk_count): what each chunk finds is combined in chunk order, so
 * the result is the same on any thread count. */
enum { COMMIT_GRAIN = 16384 };
typedef struct commit_job {
    const rbf_scene *s;
    size_t n, chunks;
    double (*box)[6];         /* per chunk: lo, hi of the staged centres */
    size_t (*where)[6];       /* their first particles */
    const double *center;
    float *rel[3];
    const uint32_t *order;    /* leaf slot -> particle */
    rbf_particles *p;
    float *max_radius;        /* per chunk */
    double *abs_sum;          /* per chunk */
    double *abs_sum_r;        /* per chunk: sum |k_i| r_i (projection column bound) */
} commit_job;

static void box_chunk(void *user, int c, int worker)
{
    (void)worker;
    commit_job *j = user;
    const size_t a = rbf_chunk_begin(j->n, j->chunks, (size_t)c),
                 b = rbf_chunk_begin(j->n, j->chunks, (size_t)c + 1);
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    size_t ilo[3] = {a, a, a}, ihi[3] = {a, a, a};
    for (size_t i = a; i < b; ++i)
        for (int d = 0; d < 3; ++d) {
            const double v = staged(j->s, 3 * i + d);
            if (v < lo[d])
                lo[d] = v, ilo[d] = i;
            if (v > hi[d])
                hi[d] = v, ihi[d] = i;
        }
    for (int d = 0; d < 3; ++d) {
        j->box[c][d] = lo[d], j->box[c][3 + d] = hi[d];
        j->where[c][d] = ilo[d], j->where[c][3 + d] = ihi[d];
    }
}

static void rel_chunk(void *user, int c, int worker)
{
    (void)worker;
    commit_job *j = user;
    const size_t a = rbf_chunk_begin(j->n, j->chunks, (size_t)c),
                 b = rbf_chunk_begin(j->n, j->chunks, (size_t)c + 1);
    for (size_t i = a; i < b; ++i)
        for (int d = 0; d < 3; ++d)
            j->rel[d][i] = (float)(staged(j->s, 3 * i + d) - j->center[d]);
}

/* Gathers every per-particle array into leaf order (the kernels' arrays are
 * zero-padded by RBF_PARTICLE_PAD elements, allocated by the caller). */
static void permute_chunk(void *user, int c, int worker)
{
    (void)worker;
    commit_job *j = user;
    const rbf_scene *s = j->s;
    rbf_particles *p = j->p;
    const size_t a = rbf_chunk_begin(j->n, j->chunks, (size_t)c),
                 b = rbf_chunk_begin(j->n, j->chunks, (size_t)c + 1);
    const uint32_t *o = j->order;
    for (size_t i = a; i < b; ++i) {
        p->x[i] = j->rel[0][o[i]];
        p->y[i] = j->rel[1][o[i]];
        p->z[i] = j->rel[2][o[i]];
    }
    float max_radius = 0.0f;
    if (p->radius)
        for (size_t i = a; i < b; ++i) {
            p->radius[i] = s->radii[o[i]];
            max_radius = p->radius[i] > max_radius ? p->radius[i] : max_radius;
        }
    double abs_sum = 0.0;
    if (p->value)
        for (size_t i = a; i < b; ++i) {
            p->value[i] = s->values[o[i]];
            abs_sum += fabs(p->value[i]);
        }
    double abs_sum_r = 0.0;
    for (size_t i = a; i < b; ++i)
        abs_sum_r += fabs(p->value ? (double)p->value[i] : (double)p->value_const) *
                     (p->radius ? (double)p->radius[i] : (double)p->radius_const);
    if (p->field)
        for (size_t i = a; i < b; ++i)
            p->field[i] = s->fields[o[i]];
    if (p->attribute)
        for (size_t i = a; i < b; ++i)
            p->attribute[i] = s->attribute[o[i]];
    j->max_radius[c] = max_radius;
    j->abs_sum[c] = abs_sum;
    j->abs_sum_r[c] = abs_sum_r;
}

/* A zeroed array of n + RBF_PARTICLE_PAD elements. */
static void *padded(size_t n, size_t elem)
{
    return n > SIZE_MAX / elem - RBF_PARTICLE_PAD ? NULL : calloc(n + RBF_PARTICLE_PAD, elem);
}

rbf_status rbf_scene_commit(rbf_scene *s)
{
    if (!s)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (s->dropped) {
        const unsigned d = s->dropped;
        return rbf_fail(RBF_ERR_NO_PARTICLES,
                        "the staged %s%s%s%s were dropped by the last commit "
                        "(rbf_scene_set_keep_staged(scene, 0)): set them again before committing",
                        d & DROPPED_POSITIONS ? "positions " : "", d & DROPPED_RADII ? "radii " : "",
                        d & DROPPED_VALUES ? "values " : "", d & DROPPED_FIELDS ? "fields " : "");
    }
    if ((!s->xyz && !s->xyz_d) || s->n == 0)
        return rbf_fail(RBF_ERR_NO_PARTICLES, "commit without positions: call rbf_scene_set_positions");
    const size_t n = s->n;
    if (s->radii && s->radii_n != n)
        return rbf_fail(RBF_ERR_SIZE_MISMATCH, "%zu radii for %zu particles", s->radii_n, n);
    if (s->values && s->values_n != n)
        return rbf_fail(RBF_ERR_SIZE_MISMATCH, "%zu values for %zu particles", s->values_n, n);
    if (s->fields && s->fields_n != n)
        return rbf_fail(RBF_ERR_SIZE_MISMATCH, "%zu field ids for %zu particles", s->fields_n, n);
    if (s->attribute && s->attribute_n != n)
        return rbf_fail(RBF_ERR_SIZE_MISMATCH, "%zu attribute values for %zu particles",
                        s->attribute_n, n);

    /* Centre = middle of the box of centres, in double; relative positions are
     * then exact to float rounding of small numbers. */
    const int threads = s->build_threads;
    commit_job j;
    memset(&j, 0, sizeof j);
    j.s = s;
    j.n = n;
    j.chunks = rbf_chunk_count(n, COMMIT_GRAIN);
    j.box = malloc(j.chunks * sizeof *j.box);
    j.where = malloc(j.chunks * sizeof *j.where);
    j.max_radius = malloc(j.chunks * sizeof *j.max_radius);
    j.abs_sum = malloc(j.chunks * sizeof *j.abs_sum);
    j.abs_sum_r = malloc(j.chunks * sizeof *j.abs_sum_r);
    rbf_status st = RBF_OK;
    float **rel = j.rel;
    if (!j.box || !j.where || !j.max_radius || !j.abs_sum || !j.abs_sum_r) {
        st = rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate the commit's %zu chunks", j.chunks);
        goto fail_rel;
    }
    const int rows = (int)j.chunks;
    rbf_workers_rows(rows, threads, RBF_CALLER_MXCSR, box_chunk, &j);
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    size_t ilo[3] = {0, 0, 0}, ihi[3] = {0, 0, 0};
    for (size_t c = 0; c < j.chunks; ++c) /* in order: the first particle at the extreme */
        for (int a = 0; a < 3; ++a) {
            if (j.box[c][a] < lo[a])
                lo[a] = j.box[c][a], ilo[a] = j.where[c][a];
            if (j.box[c][3 + a] > hi[a])
                hi[a] = j.box[c][3 + a], ihi[a] = j.where[c][3 + a];
        }
    /* Relative positions are floats and get squared: a larger extent would
     * overflow the kernels' arithmetic (and Embree's binning, beyond 1.7e38). */
    for (int a = 0; a < 3; ++a)
        if (hi[a] - lo[a] > RBF_EXTENT_MAX) {
            st = rbf_fail(RBF_ERR_BAD_PARAMETER,
                          "particles %zu (%c = %g) and %zu (%c = %g) are %g apart: the scene's "
                          "extent must stay within the representable range <= %g",
                          ilo[a], "xyz"[a], lo[a], ihi[a], "xyz"[a], hi[a], hi[a] - lo[a],
                          RBF_EXTENT_MAX);
            goto fail_rel;
        }
    rbf_particles p;
    memset(&p, 0, sizeof p);
    for (int a = 0; a < 3; ++a)
        p.center[a] = s->fixed_center ? s->center[a] : 0.5 * (lo[a] + hi[a]);
    j.center = p.center;

    for (int a = 0; a < 3; ++a)
        rel[a] = alloc_array(n, sizeof(float));
    if (!rel[0] || !rel[1] || !rel[2]) {
        st = rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate %zu relative positions", n);
        goto fail_rel;
    }
    rbf_workers_rows(rows, threads, RBF_CALLER_MXCSR, rel_chunk, &j);

    rbf_bvh bvh;
    uint32_t *order = NULL;
    double t0 = rbf_now_ms();
    st = rbf_bvh_build_on(&s->device, rel[0], rel[1], rel[2], s->radii, s->radius_const, n,
                          s->quality, s->max_leaf_size, threads, &bvh, &order);
    double t1 = rbf_now_ms();
    if (st)
        goto fail_rel;

    p.n = n;
    p.num_fields = s->num_fields;
    p.radius_const = s->radius_const;
    p.value_const = s->value_const;
    p.x = padded(n, sizeof(float));
    p.y = padded(n, sizeof(float));
    p.z = padded(n, sizeof(float));
    int ok = p.x && p.y && p.z;
    if (s->radii)
        ok = ok && (p.radius = padded(n, sizeof(float)));
    if (s->values)
        ok = ok && (p.value = padded(n, sizeof(float)));
    if (s->fields)
        ok = ok && (p.field = padded(n, sizeof(uint32_t)));
    if (s->attribute)
        ok = ok && (p.attribute = padded(n, sizeof(float)));
    if (!ok) {
        free(order);
        free(p.x); free(p.y); free(p.z); free(p.radius); free(p.value); free(p.field);
        free(p.attribute);
        rbf_bvh_free(&bvh);
        st = rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate the committed particle arrays");
        goto fail_rel;
    }
    j.order = order;
    j.p = &p;
    rbf_workers_rows(rows, threads, RBF_CALLER_MXCSR, permute_chunk, &j);
    free(order);
    p.max_radius = s->radius_const;
    if (p.radius) {
        p.max_radius = 0.0f;
        for (size_t c = 0; c < j.chunks; ++c)
            p.max_radius = j.max_radius[c] > p.max_radius ? j.max_radius[c] : p.max_radius;
    }
    for (int a = 0; a < 3; ++a) {
        p.lo[a] = bvh.nodes[0].lo[a];
        p.hi[a] = bvh.nodes[0].hi[a];
    }
    double abs_sum = 0.0;
    if (p.value)
        for (size_t c = 0; c < j.chunks; ++c) /* in chunk order: any thread count */
            abs_sum += j.abs_sum[c];
    else
        abs_sum = (double)n * fabs(p.value_const);
    double abs_sum_r = 0.0;
    for (size_t c = 0; c < j.chunks; ++c)
        abs_sum_r += j.abs_sum_r[c];

    free_committed(s);
    s->p = p;
    s->bvh = bvh;
    s->abs_value_sum = abs_sum;
    s->abs_column_sum = abs_sum_r;
    s->build_ms = t1 - t0;
    s->builds++;
    s->committed = 1;
    if (!s->keep_staged)
        drop_staged(s);
fail_rel:
    free(rel[0]);
    free(rel[1]);
    free(rel[2]);
    free(j.box);
    free(j.where);
    free(j.max_radius);
    free(j.abs_sum);
    free(j.abs_sum_r);
    return st ? st : rbf_ok();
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
