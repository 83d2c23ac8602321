/* Built-in scene generators and demo presets (colour maps: tfn_colormap.c). */
#include "scenes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI_D 3.14159265358979323846

/* ------------------------------------------------------------------ PRNG */
static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

void rbft_rng_seed(rbft_rng *rng, uint64_t seed)
{
    uint64_t x = seed;
    int i;
    for (i = 0; i < 4; ++i)
        rng->s[i] = splitmix64(&x);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

uint64_t rbft_rng_next(rbft_rng *rng)
{
    uint64_t *s = rng->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double rbft_rng_uniform(rbft_rng *rng)
{
    return (double)(rbft_rng_next(rng) >> 11) * (1.0 / 9007199254740992.0);
}

/* [0, 1) as a float with 24 random bits: never rounds up to 1. */
static float uniform_f(rbft_rng *rng)
{
    return (float)(rbft_rng_next(rng) >> 40) * (1.0f / 16777216.0f);
}

/* Standard normal (Box-Muller, one value per call; deterministic). */
static double normal(rbft_rng *rng)
{
    double u1 = 1.0 - rbft_rng_uniform(rng); /* (0, 1] */
    double u2 = rbft_rng_uniform(rng);
    return sqrt(-2.0 * log(u1)) * cos(2.0 * PI_D * u2);
}

static double clampd(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

/* ------------------------------------------------------------- particles */
static const char *const scene_names[RBFT_SCENE_COUNT] = {"uniform", "clustered",
                                                           "nanosphere"};

const char *rbft_scene_name(rbft_scene_kind kind)
{
    return (unsigned)kind < RBFT_SCENE_COUNT ? scene_names[kind] : "unknown";
}

rbft_status rbft_scene_from_name(const char *name, rbft_scene_kind *out, rbft_error *err)
{
    int i;
    if (!name || !out)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "scene name: NULL argument");
    for (i = 0; i < RBFT_SCENE_COUNT; ++i) {
        if (strcmp(name, scene_names[i]) == 0) {
            *out = (rbft_scene_kind)i;
            return RBFT_OK;
        }
    }
    return rbft_fail(err, RBFT_ERR_ARGUMENT,
                     "unknown scene '%s' (expected uniform, clustered or nanosphere)", name);
}

static void *alloc_array(size_t n, size_t elem)
{
    if (n == 0 || n > (size_t)-1 / elem)
        return NULL;
    return malloc(n * elem);
}

rbft_status rbft_particles_alloc(rbft_particles *out, size_t n, int with_radii,
                                 int with_values, int with_fields, rbft_error *err)
{
    if (!out)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "particles: NULL output");
    memset(out, 0, sizeof *out);
    if (n == 0 || (uint64_t)n > RBFT_MAX_PARTICLES)
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "particle count %zu out of range [1, %llu]", n,
                         (unsigned long long)RBFT_MAX_PARTICLES);
    out->n = n;
    out->radius = 1.0f;
    out->value = 1.0f;
    out->num_fields = 1;
    out->xyz = (float *)alloc_array(n, 3 * sizeof(float));
    if (with_radii)
        out->radii = (float *)alloc_array(n, sizeof(float));
    if (with_values)
        out->values = (float *)alloc_array(n, sizeof(float));
    if (with_fields)
        out->fields = (uint32_t *)alloc_array(n, sizeof(uint32_t));
    if (!out->xyz || (with_radii && !out->radii) || (with_values && !out->values) ||
        (with_fields && !out->fields)) {
        rbft_particles_free(out);
        return rbft_fail(err, RBFT_ERR_MEMORY, "out of memory for %zu particles", n);
    }
    return RBFT_OK;
}

void rbft_particles_free(rbft_particles *p)
{
    if (!p)
        return;
    free(p->xyz);
    free(p->radii);
    free(p->values);
    free(p->fields);
    free(p->attribute);
    memset(p, 0, sizeof *p);
}

/* --------------------------------------------------------------- uniform */
static rbft_status gen_uniform(size_t n, rbft_rng *rng, rbft_particles *out, rbft_error *err)
{
    size_t i;
    rbft_status st = rbft_particles_alloc(out, n, 0, 0, 0, err);
    if (st != RBFT_OK)
        return st;
    for (i = 0; i < 3 * n; ++i)
        out->xyz[i] = uniform_f(rng);
    out->radius = (float)(0.5 / cbrt((double)n));
    out->value = 1.0f;
    return RBFT_OK;
}

/* ------------------------------------------------------------- clustered */
#define CLUSTER_BLOBS 24

static rbft_status gen_clustered(size_t n, rbft_rng *rng, rbft_particles *out,
                                 rbft_error *err)
{
    double centre[CLUSTER_BLOBS][3], spread[CLUSTER_BLOBS], weight[CLUSTER_BLOBS],
        bvalue[CLUSTER_BLOBS], total = 0.0, cum = 0.0;
    size_t start = 0, i;
    int nb = (int)(n / 64 < CLUSTER_BLOBS ? n / 64 : CLUSTER_BLOBS), b, a;
    rbft_status st;
    if (nb < 1)
        nb = 1;
    st = rbft_particles_alloc(out, n, 1, 1, 0, err);
    if (st != RBFT_OK)
        return st;
    for (b = 0; b < nb; ++b) {
        for (a = 0; a < 3; ++a)
            centre[b][a] = 0.12 + 0.76 * rbft_rng_uniform(rng);
        spread[b] = 0.03 + 0.06 * rbft_rng_uniform(rng);
        weight[b] = 0.25 + 0.75 * rbft_rng_uniform(rng);
        bvalue[b] = 0.25 + 0.75 * rbft_rng_uniform(rng);
        total += weight[b];
    }
    for (b = 0; b < nb; ++b) {
        size_t end, count;
        double s, h, r, k;
        cum += weight[b];
        end = (b == nb - 1) ? n : (size_t)((double)n * (cum / total));
        if (end > n)
            end = n;
        if (end < start)
            end = start;
        count = end - start;
        if (count == 0)
            continue;
        /* Particle spacing at the blob centre: density count / ((2 pi)^1.5 s^3). */
        s = spread[b];
        h = s * cbrt(pow(2.0 * PI_D, 1.5) / (double)count);
        r = 0.7 * h;
        if (r > s)
            r = s;
        /* Field at the blob centre = count * k * (r^2 / (r^2 + s^2))^1.5: pick k
         * so that it is the blob value. */
        k = bvalue[b] / ((double)count * pow(r * r / (r * r + s * s), 1.5));
        for (i = start; i < end; ++i) {
            int tries;
            for (a = 0; a < 3; ++a) {
                double x = centre[b][a] + s * normal(rng);
                for (tries = 0; tries < 8 && (x < 0.0 || x > 1.0); ++tries)
                    x = centre[b][a] + s * normal(rng);
                out->xyz[3 * i + (size_t)a] = (float)clampd(x, 0.0, 1.0);
            }
            out->radii[i] = (float)(r * clampd(exp(0.25 * normal(rng)), 0.5, 2.0));
            out->values[i] = (float)(k * clampd(1.0 + 0.15 * normal(rng), 0.5, 1.5));
        }
        start = end;
    }
    return RBFT_OK;
}

/* ------------------------------------------------------------ nanosphere */
/* Rotation matrix from a uniformly random unit quaternion (Shoemake). */
static void random_rotation(rbft_rng *rng, double m[3][3])
{
    double u1 = rbft_rng_uniform(rng), u2 = rbft_rng_uniform(rng),
           u3 = rbft_rng_uniform(rng);
    double a = sqrt(1.0 - u1), c = sqrt(u1);
    double w = a * sin(2 * PI_D * u2), x = a * cos(2 * PI_D * u2),
           y = c * sin(2 * PI_D * u3), z = c * cos(2 * PI_D * u3);
    m[0][0] = 1 - 2 * (y * y + z * z);
    m[0][1] = 2 * (x * y - z * w);
    m[0][2] = 2 * (x * z + y * w);
    m[1][0] = 2 * (x * y + z * w);
    m[1][1] = 1 - 2 * (x * x + z * z);
    m[1][2] = 2 * (y * z - x * w);
    m[2][0] = 2 * (x * z - y * w);
    m[2][1] = 2 * (y * z + x * w);
    m[2][2] = 1 - 2 * (x * x + y * y);
}

static rbft_status gen_nanosphere(size_t n, rbft_rng *rng, rbft_particles *out,
                                  rbft_error *err)
{
    /* Lattice sites (i,j,k) at unit nearest-neighbour distance; species
     * (i+j+k) & 1. Take every site with i^2+j^2+k^2 < S and the first ones, in
     * scan order, of the shell S that completes n. */
    int64_t L = (int64_t)ceil(cbrt(3.0 * (double)n / (4.0 * PI_D))) + 2;
    uint64_t *shell = NULL, cum = 0, need_in_shell;
    int64_t S = 0, i, j, k, maxd2;
    double rot[3][3], scale, rmax, jitter, jclamp;
    size_t idx = 0;
    rbft_status st;

    for (;;) {
        maxd2 = L * L;
        shell = (uint64_t *)calloc((size_t)maxd2 + 1, sizeof *shell);
        if (!shell)
            return rbft_fail(err, RBFT_ERR_MEMORY, "nanosphere: out of memory");
        for (i = -L; i <= L; ++i)
            for (j = -L; j <= L; ++j)
                for (k = -L; k <= L; ++k) {
                    int64_t d2 = i * i + j * j + k * k;
                    if (d2 <= maxd2)
                        shell[d2]++;
                }
        cum = 0;
        for (S = 0; S <= maxd2; ++S) {
            if (cum + shell[S] >= (uint64_t)n)
                break;
            cum += shell[S];
        }
        if (S <= maxd2)
            break;
        free(shell);
        L += L / 4 + 1;
    }
    need_in_shell = (uint64_t)n - cum;
    free(shell);

    st = rbft_particles_alloc(out, n, 1, 0, 1, err);
    if (st != RBFT_OK)
        return st;
    out->num_fields = 2;
    out->value = 1.0f;
    random_rotation(rng, rot);
    rmax = S > 0 ? sqrt((double)S) : 1.0;
    scale = 0.45 / rmax; /* world size of the nearest-neighbour distance */
    jitter = 0.04 * scale;
    jclamp = 0.15 * scale;
    for (i = -L; i <= L; ++i)
        for (j = -L; j <= L; ++j)
            for (k = -L; k <= L; ++k) {
                int64_t d2 = i * i + j * j + k * k;
                double l[3];
                int a;
                uint32_t species;
                if (d2 > S)
                    continue;
                if (d2 == S) {
                    if (need_in_shell == 0)
                        continue;
                    need_in_shell--;
                }
                l[0] = (double)i;
                l[1] = (double)j;
                l[2] = (double)k;
                for (a = 0; a < 3; ++a) {
                    double x = rot[a][0] * l[0] + rot[a][1] * l[1] + rot[a][2] * l[2];
                    x = 0.5 + scale * x + clampd(jitter * normal(rng), -jclamp, jclamp);
                    out->xyz[3 * idx + (size_t)a] = (float)clampd(x, 0.0, 1.0);
                }
                species = (uint32_t)((i + j + k) & 1);
                out->fields[idx] = species;
                out->radii[idx] = (float)((species ? 0.45 : 0.30) * scale);
                idx++;
            }
    /* idx == n by construction of S and need_in_shell. */
    return RBFT_OK;
}

rbft_status rbft_scene_generate(rbft_scene_kind kind, uint64_t n, uint64_t seed,
                                rbft_particles *out, rbft_error *err)
{
    rbft_rng rng;
    if (!out)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "scene: NULL output");
    memset(out, 0, sizeof *out);
    if (n == 0 || n > RBFT_MAX_PARTICLES || n > (uint64_t)((size_t)-1 / 16))
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "scene '%s': n = %llu out of range [1, %llu]",
                         rbft_scene_name(kind), (unsigned long long)n,
                         (unsigned long long)RBFT_MAX_PARTICLES);
    /* Decorrelate the scenes' streams for the same seed. */
    rbft_rng_seed(&rng, seed ^ ((uint64_t)kind * 0xD1B54A32D192ED03ull));
    switch (kind) {
    case RBFT_SCENE_UNIFORM: return gen_uniform((size_t)n, &rng, out, err);
    case RBFT_SCENE_CLUSTERED: return gen_clustered((size_t)n, &rng, out, err);
    case RBFT_SCENE_NANOSPHERE: return gen_nanosphere((size_t)n, &rng, out, err);
    default: break;
    }
    return rbft_fail(err, RBFT_ERR_ARGUMENT, "scene: unknown kind %d", (int)kind);
}

/* ------------------------------------------------------ transfer functions */
int rbft_tfns_view(const rbft_tfns *set, rbf_tfn views[RBFT_MAX_FIELDS])
{
    int f, count;
    if (!set || !views)
        return 0;
    count = set->count < RBFT_MAX_FIELDS ? set->count : RBFT_MAX_FIELDS;
    for (f = 0; f < count; ++f) {
        views[f].points = set->points[f];
        views[f].num_points = set->num_points[f];
    }
    return count;
}

/* ----------------------------------------------------------------- presets */
static void set_point(rbf_tfn_point *p, float x, float r, float g, float b, float a)
{
    p->x = x;
    p->rgba[0] = r;
    p->rgba[1] = g;
    p->rgba[2] = b;
    p->rgba[3] = a;
}

static void bounds_of(const rbft_particles *p, double lo[3], double hi[3])
{
    size_t i;
    int a;
    for (a = 0; a < 3; ++a) {
        lo[a] = 1e300;
        hi[a] = -1e300;
    }
    for (i = 0; i < p->n; ++i)
        for (a = 0; a < 3; ++a) {
            double x = p->xyz[3 * i + (size_t)a];
            if (x < lo[a])
                lo[a] = x;
            if (x > hi[a])
                hi[a] = x;
        }
}

/* Perspective camera looking at the box centre from an oblique direction, far
 * enough that the box's bounding sphere (times `margin`) fits the view. */
static rbf_camera frame_box(const double lo[3], const double hi[3], double margin)
{
    static const double dir[3] = {0.50, 0.38, 0.78}; /* normalised below */
    rbf_camera cam = rbf_camera_default();
    double len = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    double rad = 0.0, dist;
    int a;
    for (a = 0; a < 3; ++a) {
        double e = 0.5 * (hi[a] - lo[a]);
        rad += e * e;
    }
    rad = sqrt(rad) * margin;
    if (!(rad > 0.0))
        rad = 1.0;
    cam.projection = RBF_PERSPECTIVE;
    cam.fovy_degrees = 40.0;
    cam.height = 2.0 * rad;
    dist = rad / sin(0.5 * cam.fovy_degrees * PI_D / 180.0);
    for (a = 0; a < 3; ++a) {
        cam.look_at[a] = 0.5 * (lo[a] + hi[a]);
        cam.eye[a] = cam.look_at[a] + dist * dir[a] / len;
        cam.up[a] = a == 1 ? 1.0 : 0.0;
    }
    return cam;
}

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

/* Median of up to 1001 evenly spaced entries (or the constant). */
static float sampled_median(const float *arr, float constant, size_t n, int absval)
{
    float buf[1001];
    size_t m, i;
    if (!arr)
        return absval ? fabsf(constant) : constant;
    m = n < 1001 ? n : 1001;
    for (i = 0; i < m; ++i) {
        float v = arr[(size_t)((double)i * (double)n / (double)m)];
        buf[i] = absval ? fabsf(v) : v;
    }
    qsort(buf, m, sizeof buf[0], cmp_float);
    return buf[m / 2];
}

rbft_status rbft_scene_preset(rbft_scene_kind kind, const rbft_particles *p,
                              rbft_preset *out, rbft_error *err)
{
    double lo[3], hi[3];
    rbf_tfn_point *t;
    if (!p || !out || !p->xyz || p->n == 0)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "preset: NULL or empty particles");
    memset(out, 0, sizeof *out);
    bounds_of(p, lo, hi);
    out->background[0] = 0.015f;
    out->background[1] = 0.017f;
    out->background[2] = 0.025f;
    out->background[3] = 1.0f;
    switch (kind) {
    case RBFT_SCENE_UNIFORM:
        /* The field averages about 1.46 at sigma 2; show its fluctuations. */
        out->camera = frame_box(lo, hi, 1.02);
        out->dt = p->radius;
        out->tf_x0 = 0.8f;
        out->tf_x1 = 2.6f;
        out->tf_amax = 6.0f;
        out->tfns.count = 1;
        out->tfns.num_points[0] = 5;
        t = out->tfns.points[0];
        set_point(&t[0], 0.8f, 0.05f, 0.10f, 0.40f, 0.0f);
        set_point(&t[1], 1.3f, 0.10f, 0.45f, 0.90f, 0.8f);
        set_point(&t[2], 1.8f, 0.20f, 0.90f, 0.55f, 2.0f);
        set_point(&t[3], 2.2f, 1.00f, 0.80f, 0.15f, 4.0f);
        set_point(&t[4], 2.6f, 1.00f, 0.25f, 0.10f, 6.0f);
        return RBFT_OK;
    case RBFT_SCENE_CLUSTERED:
        /* Blob fields peak near their blob values in [0.25, 1]. */
        out->camera = frame_box(lo, hi, 0.85);
        out->dt = sampled_median(p->radii, p->radius, p->n, 0);
        out->tf_x0 = 0.02f;
        out->tf_x1 = 1.0f;
        out->tf_amax = 40.0f;
        out->tfns.count = 1;
        out->tfns.num_points[0] = 7;
        t = out->tfns.points[0];
        set_point(&t[0], 0.02f, 0.05f, 0.05f, 0.30f, 0.0f);
        set_point(&t[1], 0.10f, 0.10f, 0.25f, 0.90f, 1.5f);
        set_point(&t[2], 0.30f, 0.05f, 0.80f, 0.95f, 5.0f);
        set_point(&t[3], 0.50f, 0.30f, 0.95f, 0.30f, 10.0f);
        set_point(&t[4], 0.70f, 1.00f, 0.85f, 0.10f, 18.0f);
        set_point(&t[5], 0.85f, 1.00f, 0.35f, 0.05f, 28.0f);
        set_point(&t[6], 1.00f, 1.00f, 0.20f, 0.45f, 40.0f);
        return RBFT_OK;
    case RBFT_SCENE_NANOSPHERE: {
        /* Per-species fields peak at 1 on each atom. Only the atom cores
         * (field > 0.5) are coloured, so atoms show as distinct dots; opacity
         * scales with 1/h so an atom's optical depth is the same at any N. */
        float h = p->radius / 0.30f, amax;
        if (p->radii) { /* species alternate: the smallest radius is 0.30 h */
            size_t i;
            float rmin = p->radii[0];
            for (i = 1; i < p->n && i < 4096; ++i)
                if (p->radii[i] < rmin)
                    rmin = p->radii[i];
            h = rmin / 0.30f;
        }
        amax = 3.0f / h;
        out->camera = frame_box(lo, hi, 0.72); /* frames the sphere, not its box */
        out->dt = 0.3f * h;
        out->tf_x0 = 0.5f;
        out->tf_x1 = 1.0f;
        out->tf_amax = amax;
        out->tfns.count = 2;
        out->tfns.num_points[0] = 4;
        t = out->tfns.points[0]; /* cation: warm */
        set_point(&t[0], 0.50f, 1.0f, 0.35f, 0.05f, 0.0f);
        set_point(&t[1], 0.60f, 1.0f, 0.45f, 0.08f, 0.3f * amax);
        set_point(&t[2], 0.85f, 1.0f, 0.70f, 0.20f, 0.8f * amax);
        set_point(&t[3], 1.00f, 1.0f, 0.90f, 0.60f, amax);
        out->tfns.num_points[1] = 4;
        t = out->tfns.points[1]; /* anion: cool, larger, so a little less opaque */
        set_point(&t[0], 0.50f, 0.05f, 0.35f, 0.90f, 0.0f);
        set_point(&t[1], 0.60f, 0.10f, 0.45f, 1.00f, 0.2f * amax);
        set_point(&t[2], 0.85f, 0.25f, 0.70f, 1.00f, 0.5f * amax);
        set_point(&t[3], 1.00f, 0.60f, 0.90f, 1.00f, 0.7f * amax);
        return RBFT_OK;
    }
    default: break;
    }
    return rbft_fail(err, RBFT_ERR_ARGUMENT, "preset: unknown scene kind %d", (int)kind);
}

rbft_status rbft_particles_preset(const rbft_particles *p, rbft_preset *out, rbft_error *err)
{
    double lo[3], hi[3];
    float kmed, x1;
    uint32_t f, nf;
    rbft_status st;
    if (!p || !out || !p->xyz || p->n == 0)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "preset: NULL or empty particles");
    memset(out, 0, sizeof *out);
    bounds_of(p, lo, hi);
    out->camera = frame_box(lo, hi, 1.0);
    out->dt = sampled_median(p->radii, p->radius, p->n, 0);
    if (!(out->dt > 0.0f))
        out->dt = 1.0f;
    out->background[0] = 0.015f;
    out->background[1] = 0.017f;
    out->background[2] = 0.025f;
    out->background[3] = 1.0f;
    /* Overlapping kernels sum: show [0, 2 * median |value|]. */
    kmed = sampled_median(p->values, p->value, p->n, 1);
    x1 = kmed > 0.0f ? 2.0f * kmed : 1.0f;
    out->tf_x0 = 0.0f;
    out->tf_x1 = x1;
    out->tf_amax = 1.0f / out->dt;
    nf = p->num_fields < RBFT_MAX_FIELDS ? p->num_fields : RBFT_MAX_FIELDS;
    out->tfns.count = (int)nf;
    for (f = 0; f < nf; ++f) {
        st = rbft_tfn_ramp("viridis", 0.0f, x1, out->tf_amax, out->tfns.points[f],
                           &out->tfns.num_points[f], err);
        if (st != RBFT_OK)
            return st;
    }
    return RBFT_OK;
}
