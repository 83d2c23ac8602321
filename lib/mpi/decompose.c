/* rbf_mpi_decompose: checks every rank's particles, agrees on what must be
 * global (field count, radius and value modes, bounds), then cuts the bricks
 * (split_bricks.c), moves the particles (exchange.c) and commits each rank's
 * scene (local_scene.c). */
#include "mpi_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

rbf_mpi_particles rbf_mpi_particles_default(void)
{
    rbf_mpi_particles p;
    memset(&p, 0, sizeof p);
    p.radius = 1.0f;
    p.value = 1.0f;
    p.num_fields = 1;
    return p;
}

rbf_mpi_decompose_options rbf_mpi_decompose_options_default(void)
{
    rbf_mpi_decompose_options o;
    memset(&o, 0, sizeof o);
    o.weighting = RBF_MPI_WEIGHT_COST;
    o.sigma = 2.0f;
    o.sample_size = (size_t)1 << 20;
    o.build_threads = 0;
    o.bvh_quality = RBF_BVH_MEDIUM;
    o.max_leaf_size = 32;
    o.ghosts = 1;
    return o;
}

#define SAMPLE_MAX ((size_t)1 << 28) /* 3 doubles each must count in an int */

static rbf_status check_options(const rbf_mpi_decompose_options *o)
{
    if (o->weighting != RBF_MPI_WEIGHT_COST && o->weighting != RBF_MPI_WEIGHT_COUNT)
        return rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_decompose: options.weighting = %d "
                             "is neither RBF_MPI_WEIGHT_COST nor RBF_MPI_WEIGHT_COUNT", (int)o->weighting);
    if (!(o->sigma > 0.0f) || !isfinite(o->sigma))
        return rbf_set_error(RBF_ERR_BAD_SIGMA, "rbf_mpi_decompose: options.sigma = %g must be "
                             "finite and > 0", (double)o->sigma);
    if (o->sample_size < 1 || o->sample_size > SAMPLE_MAX)
        return rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_decompose: options.sample_size = %zu "
                             "must be in [1, %zu]", o->sample_size, SAMPLE_MAX);
    if (o->ghosts != 0 && o->ghosts != 1)
        return rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_decompose: options.ghosts = %d must "
                             "be 0 or 1", o->ghosts);
    if (o->build_threads < 0)
        return rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_decompose: options.build_threads = %d "
                             "must be >= 0", o->build_threads);
    return RBF_OK;
}

static rbf_status check_particles(const rbf_mpi_particles *p)
{
    if (p->num_fields < 1)
        return rbf_set_error(RBF_ERR_BAD_FIELD_ID, "rbf_mpi_decompose: num_fields = 0 (at least 1)");
    if (p->n == 0)
        return RBF_OK;
    if (!p->xyz)
        return rbf_set_error(RBF_ERR_NULL_ARGUMENT, "rbf_mpi_decompose: xyz is NULL for n = %zu", p->n);
    if (!p->radii && (!(p->radius >= RBF_RADIUS_MIN) || !(p->radius <= RBF_RADIUS_MAX)))
        return rbf_set_error(RBF_ERR_BAD_RADIUS, "rbf_mpi_decompose: radius = %g must be in [%g, %g]",
                             (double)p->radius, RBF_RADIUS_MIN, RBF_RADIUS_MAX);
    if (!p->values && !isfinite(p->value))
        return rbf_set_error(RBF_ERR_NONFINITE_VALUE, "rbf_mpi_decompose: value = %g is not finite",
                             (double)p->value);
    for (size_t i = 0; i < p->n; i++) {
        const double *x = p->xyz + 3 * i;
        for (int a = 0; a < 3; a++)
            if (!isfinite(x[a]) || fabs(x[a]) > RBF_COORD_MAX)
                return rbf_set_error(RBF_ERR_NONFINITE_POSITION, "rbf_mpi_decompose: particle %zu's "
                                     "position (%g, %g, %g) is not finite or beyond %g", i, x[0], x[1],
                                     x[2], RBF_COORD_MAX);
        if (p->radii && (!(p->radii[i] >= RBF_RADIUS_MIN) || !(p->radii[i] <= RBF_RADIUS_MAX)))
            return rbf_set_error(RBF_ERR_BAD_RADIUS, "rbf_mpi_decompose: particle %zu's radius %g "
                                 "must be in [%g, %g]", i, (double)p->radii[i], RBF_RADIUS_MIN,
                                 RBF_RADIUS_MAX);
        if (p->values && !isfinite(p->values[i]))
            return rbf_set_error(RBF_ERR_NONFINITE_VALUE, "rbf_mpi_decompose: particle %zu's value "
                                 "%g is not finite", i, (double)p->values[i]);
        if (p->field_ids && p->field_ids[i] >= p->num_fields)
            return rbf_set_error(RBF_ERR_BAD_FIELD_ID, "rbf_mpi_decompose: particle %zu's field id %u "
                                 "is not below num_fields = %u", i, p->field_ids[i], p->num_fields);
        if (p->attribute && !isfinite(p->attribute[i]))
            return rbf_set_error(RBF_ERR_NONFINITE_VALUE, "rbf_mpi_decompose: particle %zu's "
                                 "attribute %g is not finite", i, (double)p->attribute[i]);
    }
    return RBF_OK;
}

/* max over ranks of v[2i] and of -v[2i+1]: both ends of each quantity in one allreduce */
enum { G_FIELDS, G_ATTR, G_RADII, G_RADIUS, G_VALUES, G_VALUE, G_SIGMA, G_WEIGHT, G_SAMPLE, G_GHOSTS,
       G_COUNT };

static rbf_status agree_global(MPI_Comm comm, const rbf_mpi_particles *p,
                               const rbf_mpi_decompose_options *o, rbf_mpi_global *g)
{
    double mine[2 * G_COUNT], all[2 * G_COUNT];
    const double none = -INFINITY; /* an empty rank has no say in the radius and the value */
    double q[G_COUNT] = {p->num_fields, p->attribute != NULL, p->radii != NULL, p->radius,
                         p->values != NULL, p->value, o->sigma, o->weighting, (double)o->sample_size,
                         o->ghosts};
    for (int i = 0; i < G_COUNT; i++) {
        int neutral = p->n == 0 && i != G_FIELDS && i != G_SIGMA && i != G_WEIGHT && i != G_SAMPLE &&
                      i != G_GHOSTS;
        mine[2 * i] = neutral ? none : q[i];
        mine[2 * i + 1] = neutral ? none : -q[i];
    }
    MPI_Allreduce(mine, all, 2 * G_COUNT, MPI_DOUBLE, MPI_MAX, comm);
#define SAME(i) (all[2 * (i)] == -all[2 * (i) + 1])
    static const char *const names[] = {"num_fields", "attribute (given or not)", NULL, NULL, NULL,
                                        NULL, "options.sigma", "options.weighting",
                                        "options.sample_size", "options.ghosts"};
    for (int i = 0; i < G_COUNT; i++)
        if (names[i] && !SAME(i))
            return rbf_set_error(RBF_ERR_BAD_PARAMETER, "rbf_mpi_decompose: %s differs between ranks",
                                 names[i]);
    g->num_fields = (uint32_t)all[2 * G_FIELDS];
    g->has_attribute = all[2 * G_ATTR] > 0;
    /* one radius (value) for the whole scene only when no rank has an array and the
     * constants agree: then the local scenes render with rbf_render's one-radius path */
    g->per_particle_radius = all[2 * G_RADII] > 0 || !SAME(G_RADIUS);
    g->radius = (float)all[2 * G_RADIUS];
    g->per_particle_value = all[2 * G_VALUES] > 0 || !SAME(G_VALUE);
    g->value = (float)all[2 * G_VALUE];
#undef SAME
    unsigned long long n = p->n;
    MPI_Allreduce(&n, &g->total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
    if (g->total == 0)
        return rbf_set_error(RBF_ERR_NO_PARTICLES, "rbf_mpi_decompose: no rank has particles");
    double lo_negHi[6], bounds[6];
    for (int a = 0; a < 3; a++)
        lo_negHi[a] = lo_negHi[a + 3] = INFINITY;
    for (size_t i = 0; i < p->n; i++)
        for (int a = 0; a < 3; a++) {
            lo_negHi[a] = fmin(lo_negHi[a], p->xyz[3 * i + a]);
            lo_negHi[a + 3] = fmin(lo_negHi[a + 3], -p->xyz[3 * i + a]);
        }
    MPI_Allreduce(lo_negHi, bounds, 6, MPI_DOUBLE, MPI_MIN, comm);
    for (int a = 0; a < 3; a++) {
        g->bounds.lo[a] = bounds[a];
        g->bounds.hi[a] = -bounds[a + 3];
    }
    return RBF_OK;
}

rbf_status rbf_mpi_decompose(MPI_Comm comm, const rbf_mpi_particles *local,
                             const rbf_mpi_decompose_options *opt, rbf_scene **local_scene,
                             rbf_mpi_domain **domain)
{
    rbf_mpi_decompose_options o = opt ? *opt : rbf_mpi_decompose_options_default();
    rbf_status st = RBF_OK;
    if (local_scene)
        *local_scene = NULL;
    if (domain)
        *domain = NULL;
    if (!local || !local_scene || !domain)
        st = rbf_set_error(RBF_ERR_NULL_ARGUMENT, "rbf_mpi_decompose: %s is NULL",
                           !local ? "local" : !local_scene ? "local_scene" : "domain");
    if (st == RBF_OK)
        st = check_options(&o);
    if (st == RBF_OK)
        st = check_particles(local);
    if ((st = rbf_mpi_agree(comm, st)) != RBF_OK)
        return st;
    rbf_mpi_global g;
    memset(&g, 0, sizeof g);
    /* the same inputs of the allreduces on every rank: the same verdict, no agreement needed */
    if ((st = agree_global(comm, local, &o, &g)) != RBF_OK)
        return st;

    rbf_kdtree *tree = NULL;
    if ((st = rbf_mpi_split_bricks(comm, local, &o, &g, &tree)) != RBF_OK)
        return st;
    rbf_mpi_record *recv = NULL;
    size_t count = 0;
    if ((st = rbf_mpi_exchange(comm, local, &g, tree, o.ghosts ? o.sigma : 0.0f, &recv, &count)) !=
        RBF_OK) {
        rbf_kdtree_release(tree);
        return st;
    }
    rbf_scene *scene = NULL;
    size_t owned = 0;
    st = rbf_mpi_local_scene(recv, count, &g, &o, &scene, &owned);
    free(recv);
    /* collective (it duplicates comm): every rank takes it, failed or not */
    rbf_mpi_domain *d = rbf_mpi_domain_new(comm, tree);
    if (d)
        tree = NULL;
    else if (st == RBF_OK)
        st = RBF_ERR_OUT_OF_MEMORY;
    if ((st = rbf_mpi_agree(comm, st)) != RBF_OK) {
        rbf_scene_release(scene);
        rbf_mpi_domain_release(d);
        rbf_kdtree_release(tree);
        return st;
    }
    d->owned = owned;
    d->ghosts = count - owned;
    d->total = g.total;
    d->sigma = o.ghosts ? o.sigma : 0.0f; /* no ghosts: rbf_mpi_render refuses every sigma */
    d->bounds = g.bounds;
    *local_scene = scene;
    *domain = d;
    return RBF_OK;
}
