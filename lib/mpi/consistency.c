/* What must be the same on every rank (camera, transfer functions, render
 * parameters), hashed, and the allreduce that compares the hashes. The render
 * parameters are walked through the library's table (rbf_param_at), so a new
 * parameter is covered without a line here; threads, tile_size, isa and
 * count_work may differ (the image does not depend on them; nodes may differ in
 * their widest backend). */
#include "mpi_internal.h"

#include <string.h>

typedef unsigned long long u64;

static u64 fnv(u64 h, const void *data, size_t bytes) /* FNV-1a */
{
    const unsigned char *p = data;
    for (size_t i = 0; i < bytes; i++)
        h = (h ^ p[i]) * 1099511628211ull;
    return h;
}
#define SEED 14695981039346656037ull

static u64 fnv_double(u64 h, double v) { return fnv(h, &v, sizeof v); }

u64 rbf_mpi_hash_camera(const rbf_camera *c)
{
    u64 h = fnv_double(SEED, (double)c->projection);
    for (int a = 0; a < 3; a++) {
        h = fnv_double(h, c->eye[a]);
        h = fnv_double(h, c->look_at[a]);
        h = fnv_double(h, c->up[a]);
    }
    return fnv_double(fnv_double(h, c->fovy_degrees), c->height);
}

static u64 hash_tfn(u64 h, const rbf_tfn *t)
{
    h = fnv_double(h, (double)t->num_points);
    for (int i = 0; t->points && i < t->num_points; i++) {
        h = fnv_double(h, t->points[i].x);
        for (int c = 0; c < 4; c++)
            h = fnv_double(h, t->points[i].rgba[c]);
    }
    return h;
}

u64 rbf_mpi_hash_tfns(const rbf_tfn *tfns, int num_tfns)
{
    u64 h = fnv_double(SEED, (double)num_tfns);
    for (int m = 0; tfns && m < num_tfns; m++)
        h = hash_tfn(h, &tfns[m]);
    return h;
}

static int may_differ(const char *key)
{
    static const char *const keys[] = {"threads", "tile_size", "isa", "count_work"};
    for (size_t i = 0; i < sizeof keys / sizeof *keys; i++)
        if (strcmp(key, keys[i]) == 0)
            return 1;
    return 0;
}

/* The parameters, one hash per part that must agree; names[i] says which.
 * Returns the number of parts (at most RBF_MPI_PARAM_PARTS). */
int rbf_mpi_hash_param_parts(const rbf_render_params *p, uint32_t num_fields, u64 *parts,
                             const char **names)
{
    int k = 0;
    for (int i = 0; i < rbf_param_count() && k < RBF_MPI_PARAM_PARTS - 5; i++) {
        const rbf_param_info *row = rbf_param_at(i);
        if ((row->modes & RBF_PARAM_SCENE) || may_differ(row->key))
            continue;
        u64 h = SEED;
        for (int c = 0; c < (row->type == RBF_PARAM_FLOAT3 ? 3 : 1); c++) {
            double v = 0;
            rbf_params_get(p, row->key, c, &v);
            h = fnv_double(h, v);
        }
        names[k] = row->key;
        parts[k++] = h;
    }
    /* what the table does not hold, or holds as a double */
    names[k] = "visible_fields, sphere_fields";
    parts[k] = fnv(fnv(SEED, &p->visible_fields, sizeof p->visible_fields), &p->sphere_fields,
                   sizeof p->sphere_fields);
    k++;
    u64 h = SEED;
    for (int c = 0; c < 4; c++)
        h = fnv_double(h, p->background[c]);
    names[k] = "background";
    parts[k++] = h;
    h = fnv_double(SEED, p->attribute_colormap != NULL);
    if (p->attribute_colormap)
        h = hash_tfn(h, p->attribute_colormap);
    names[k] = "attribute_colormap";
    parts[k++] = h;
    h = fnv_double(SEED, p->sphere_colors != NULL);
    for (uint32_t i = 0; p->sphere_colors && i < 3 * num_fields; i++)
        h = fnv_double(h, p->sphere_colors[i]);
    names[k] = "sphere_colors";
    parts[k++] = h;
    return k;
}

int rbf_mpi_hashes_differ(MPI_Comm comm, const u64 *hashes, int count)
{
    u64 mine[2 * RBF_MPI_PARAM_PARTS] = {0}, all[2 * RBF_MPI_PARAM_PARTS];
    if (count > RBF_MPI_PARAM_PARTS)
        count = RBF_MPI_PARAM_PARTS;
    for (int i = 0; i < count; i++) { /* max of h and of ~h: both ends in one allreduce */
        mine[2 * i] = hashes[i];
        mine[2 * i + 1] = ~hashes[i];
    }
    MPI_Allreduce(mine, all, 2 * count, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm);
    for (int i = 0; i < count; i++)
        if (all[2 * i] != ~all[2 * i + 1])
            return i + 1;
    return 0;
}
