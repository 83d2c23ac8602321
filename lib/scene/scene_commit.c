/* rbf_scene_commit: the staged particles centred (in double), Embree's BVH
 * over their relative centres (lib/scene/bvh.c), and every per-particle array
 * gathered into leaf order; the loops run on the pool over a fixed split of
 * the particles, so the committed scene is the same on any thread count. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/clock.h"
#include "runtime/error.h"
#include "runtime/workers.h"
#include "scene/scene.h"

/* Coordinate j (0 .. 3n) of the staged positions. */
static double staged(const rbf_scene *s, size_t j)
{
    return s->xyz ? (double)s->xyz[j] : s->xyz_d[j];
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

/* What the setters left must make a scene: positions, and every
 * per-particle array as long as they are. */
static rbf_status check_staged(const rbf_scene *s)
{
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
    return RBF_OK;
}

/* The scene's centre: the middle of the box of centres, in double (relative
 * positions are then exact to float rounding of small numbers), or the one
 * rbf_scene_set_center fixed; refuses an extent the kernels' floats would
 * overflow. */
static rbf_status find_center(commit_job *j, int threads, double center[3])
{
    const rbf_scene *s = j->s;
    rbf_workers_rows((int)j->chunks, threads, RBF_CALLER_MXCSR, box_chunk, j);
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    size_t ilo[3] = {0, 0, 0}, ihi[3] = {0, 0, 0};
    for (size_t c = 0; c < j->chunks; ++c) /* in order: the first particle at the extreme */
        for (int a = 0; a < 3; ++a) {
            if (j->box[c][a] < lo[a])
                lo[a] = j->box[c][a], ilo[a] = j->where[c][a];
            if (j->box[c][3 + a] > hi[a])
                hi[a] = j->box[c][3 + a], ihi[a] = j->where[c][3 + a];
        }
    /* Relative positions are floats and get squared: a larger extent would
     * overflow the kernels' arithmetic (and Embree's binning, beyond 1.7e38). */
    for (int a = 0; a < 3; ++a)
        if (hi[a] - lo[a] > RBF_EXTENT_MAX)
            return rbf_fail(RBF_ERR_BAD_PARAMETER,
                            "particles %zu (%c = %g) and %zu (%c = %g) are %g apart: the scene's "
                            "extent must stay within the representable range <= %g",
                            ilo[a], "xyz"[a], lo[a], ihi[a], "xyz"[a], hi[a], hi[a] - lo[a],
                            RBF_EXTENT_MAX);
    for (int a = 0; a < 3; ++a)
        center[a] = s->fixed_center ? s->center[a] : 0.5 * (lo[a] + hi[a]);
    return RBF_OK;
}

/* The committed arrays, zero-padded (RBF_PARTICLE_PAD), and the constants. */
static rbf_status alloc_committed(const rbf_scene *s, rbf_particles *pp)
{
    const size_t n = s->n;
    rbf_particles p = *pp;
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
        free(p.x); free(p.y); free(p.z); free(p.radius); free(p.value); free(p.field);
        free(p.attribute);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate the committed particle arrays");
    }
    *pp = p;
    return RBF_OK;
}

rbf_status rbf_scene_commit(rbf_scene *s)
{
    if (!s)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    rbf_status st = check_staged(s);
    if (st)
        return st;
    const size_t n = s->n;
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
    float **rel = j.rel;
    if (!j.box || !j.where || !j.max_radius || !j.abs_sum || !j.abs_sum_r) {
        st = rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate the commit's %zu chunks", j.chunks);
        goto fail_rel;
    }
    const int rows = (int)j.chunks;
    rbf_particles p;
    memset(&p, 0, sizeof p);
    if ((st = find_center(&j, threads, p.center)))
        goto fail_rel;
    j.center = p.center;

    for (int a = 0; a < 3; ++a)
        rel[a] = rbf_scene_alloc_array(n, sizeof(float));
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

    if ((st = alloc_committed(s, &p))) {
        free(order);
        rbf_bvh_free(&bvh);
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

    rbf_scene_free_committed(s);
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
