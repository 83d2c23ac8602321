/* rbfbench --variants: one scene, every kernel variant (the library picks
 * one per frame from the scene and parameters: one field or many, one radius
 * or per particle, lighting, attribute colouring, exp mode), timed in one
 * sitting with the frames alternated, so ratios compare like with like.
 * Scene variants keep the geometry: per-particle radii all equal to the
 * constant radius (or the constant mean radius for a scene with radii), two
 * fields by alternating ids with the same transfer function, attribute =
 * the x coordinate. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include "bench_variants.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { SCENE_BASE, SCENE_OTHER_RADIUS, SCENE_TWO_FIELDS, SCENE_ALL, NUM_SCENES };

typedef struct bench_case {
    const char *name;
    int scene, lit, attribute, fast;
} bench_case;

static const bench_case cases[] = {
    {"lean (scene as given)", SCENE_BASE, 0, 0, 0},
    {"lighting", SCENE_BASE, 1, 0, 0},
    {"attribute", SCENE_BASE, 0, 1, 0},
    {"lighting + attribute", SCENE_BASE, 1, 1, 0},
    {"exp fast", SCENE_BASE, 0, 0, 1},
    {"other radius kind", SCENE_OTHER_RADIUS, 0, 0, 0},
    {"two fields", SCENE_TWO_FIELDS, 0, 0, 0},
    {"two fields, other radius kind, lighting + attribute", SCENE_ALL, 1, 1, 0},
};
#define NUM_CASES ((int)(sizeof cases / sizeof *cases))

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int fail(const char *what)
{
    fprintf(stderr, "rbfbench: %s: %s\n", what, rbf_last_error());
    return 1;
}

/* Builds scene k of the list above (attribute always set: unused unless asked). */
static int build(const rbft_particles *p, int k, float *radii, uint32_t *fields, float *attr,
                 rbf_scene **out)
{
    rbf_scene *s = NULL;
    double mean = p->radius;
    const int other = k == SCENE_OTHER_RADIUS || k == SCENE_ALL;
    const int two = k == SCENE_TWO_FIELDS || k == SCENE_ALL;
    size_t i;
    if (p->radii) {
        mean = 0.0;
        for (i = 0; i < p->n; ++i)
            mean += p->radii[i];
        mean /= (double)p->n;
    }
    for (i = 0; i < p->n; ++i) {
        radii[i] = (float)mean;
        fields[i] = (uint32_t)(i & 1u);
        attr[i] = p->xyz[3 * i];
    }
    if (rbf_scene_create(&s) != RBF_OK || rbf_scene_set_positions(s, p->xyz, p->n) != RBF_OK)
        return fail("scene");
    rbf_status st;
    if (other)
        st = p->radii ? rbf_scene_set_radius(s, (float)mean) : rbf_scene_set_radii(s, radii, p->n);
    else
        st = p->radii ? rbf_scene_set_radii(s, p->radii, p->n) : rbf_scene_set_radius(s, p->radius);
    if (st == RBF_OK)
        st = p->values ? rbf_scene_set_values(s, p->values, p->n) : rbf_scene_set_value(s, p->value);
    if (st == RBF_OK && two)
        st = rbf_scene_set_fields(s, fields, p->n, 2);
    if (st == RBF_OK)
        st = rbf_scene_set_attribute(s, attr, p->n);
    if (st == RBF_OK)
        st = rbf_scene_commit(s);
    if (st != RBF_OK) {
        rbf_scene_release(s);
        return fail("scene variant");
    }
    *out = s;
    return 0;
}

int rbft_bench_variants(const rbft_particles *parts, const rbf_camera *camera,
                        const rbf_tfn *tfn, const rbf_render_params *base, int frames, FILE *out)
{
    rbf_scene *scenes[NUM_SCENES] = {NULL};
    float *radii = malloc(parts->n * sizeof *radii), *attr = malloc(parts->n * sizeof *attr);
    uint32_t *fields = malloc(parts->n * sizeof *fields);
    double *ms = calloc((size_t)NUM_CASES * (size_t)frames, sizeof *ms);
    rbf_framebuffer *fb = NULL;
    int rc = 1, k, f;
    /* the attribute map: the x range of the scene, blue to red */
    float lo = parts->xyz[0], hi = parts->xyz[0];
    for (size_t i = 0; i < parts->n; ++i) {
        lo = parts->xyz[3 * i] < lo ? parts->xyz[3 * i] : lo;
        hi = parts->xyz[3 * i] > hi ? parts->xyz[3 * i] : hi;
    }
    const rbf_tfn_point map_pts[2] = {{lo, {0.1f, 0.3f, 1.0f, 1.0f}},
                                      {hi > lo ? hi : lo + 1.0f, {1.0f, 0.2f, 0.1f, 1.0f}}};
    const rbf_tfn map = {map_pts, 2};
    const rbf_tfn tfns[2] = {*tfn, *tfn};
    if (parts->num_fields != 1 || parts->fields) {
        fprintf(stderr, "rbfbench: --variants needs a one-field scene\n");
        goto done;
    }
    if (!radii || !attr || !fields || !ms) {
        fprintf(stderr, "rbfbench: out of memory\n");
        goto done;
    }
    for (k = 0; k < NUM_SCENES; ++k)
        if (build(parts, k, radii, fields, attr, &scenes[k]))
            goto done;
    if (rbf_framebuffer_create(base->width, base->height, &fb) != RBF_OK) {
        fail("framebuffer");
        goto done;
    }
    for (f = -1; f < frames; ++f) /* f = -1: warm-up */
        for (k = 0; k < NUM_CASES; ++k) {
            const bench_case *c = &cases[k];
            const int two = c->scene == SCENE_TWO_FIELDS || c->scene == SCENE_ALL;
            rbf_render_params p = *base;
            p.lighting = c->lit;
            p.attribute_colormap = c->attribute ? &map : NULL;
            if (c->fast)
                p.exp_mode = RBF_EXP_FAST;
            const double t0 = now_ms();
            if (rbf_render(scenes[c->scene], camera, tfns, two ? 2 : 1, &p, fb, NULL) != RBF_OK) {
                fail(c->name);
                goto done;
            }
            if (f >= 0)
                ms[k * frames + f] = now_ms() - t0;
        }
    fprintf(out, "variants  %d timed frames each after 1 warm-up, alternated round-robin\n", frames);
    fprintf(out, "%-52s %10s %10s %9s\n", "variant", "median ms", "min ms", "x lean");
    double lean = 0.0;
    for (k = 0; k < NUM_CASES; ++k) {
        double *v = ms + k * frames;
        qsort(v, (size_t)frames, sizeof *v, cmp_double);
        const double med = frames % 2 ? v[frames / 2] : 0.5 * (v[frames / 2 - 1] + v[frames / 2]);
        if (k == 0)
            lean = med;
        fprintf(out, "%-52s %10.1f %10.1f %9.3f\n", cases[k].name, med, v[0], med / lean);
    }
    rc = 0;
done:
    for (k = 0; k < NUM_SCENES; ++k)
        rbf_scene_release(scenes[k]);
    rbf_framebuffer_release(fb);
    free(radii);
    free(attr);
    free(fields);
    free(ms);
    return rc;
}
