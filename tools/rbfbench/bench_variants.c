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
    const char *name, *key; /* key: its name in --variant-cases */
    int scene, lit, attribute, fast;
} bench_case;

static const bench_case cases[] = {
    {"lean (scene as given)", "lean", SCENE_BASE, 0, 0, 0},
    {"lighting", "lighting", SCENE_BASE, 1, 0, 0},
    {"attribute", "attribute", SCENE_BASE, 0, 1, 0},
    {"lighting + attribute", "lighting+attribute", SCENE_BASE, 1, 1, 0},
    {"exp fast", "exp-fast", SCENE_BASE, 0, 0, 1},
    {"other radius kind", "other-radius", SCENE_OTHER_RADIUS, 0, 0, 0},
    {"other radius kind + lighting", "other-radius+lighting", SCENE_OTHER_RADIUS, 1, 0, 0},
    {"two fields", "two-fields", SCENE_TWO_FIELDS, 0, 0, 0},
    {"two fields, other radius kind, lighting + attribute", "all", SCENE_ALL, 1, 1, 0},
};
#define NUM_CASES ((int)(sizeof cases / sizeof *cases))

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double now_ms(clockid_t clock)
{
    struct timespec ts;
    clock_gettime(clock, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

unsigned rbft_variant_cases_parse(const char *list)
{
    unsigned mask = 0;
    const char *p = list;
    if (!list || !*list)
        return 0;
    while (*p) {
        const char *end = strchr(p, ',');
        const size_t len = end ? (size_t)(end - p) : strlen(p);
        int k, found = 0;
        for (k = 0; k < NUM_CASES; ++k)
            if (strlen(cases[k].key) == len && strncmp(cases[k].key, p, len) == 0) {
                mask |= 1u << k;
                found = 1;
            }
        if (!found)
            return 0;
        p += len + (end != NULL);
    }
    return mask;
}

const char *rbft_variant_case_keys(void)
{
    return "lean, lighting, attribute, lighting+attribute, exp-fast, other-radius, "
           "other-radius+lighting, two-fields, all";
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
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
                        const rbf_tfn *tfn, const rbf_render_params *base, const rbf_isa *isas,
                        int num_isas, unsigned case_mask, int frames, FILE *out)
{
    rbf_scene *scenes[NUM_SCENES] = {NULL};
    float *radii = malloc(parts->n * sizeof *radii), *attr = malloc(parts->n * sizeof *attr);
    uint32_t *fields = malloc(parts->n * sizeof *fields);
    const size_t runs = (size_t)num_isas * NUM_CASES;
    double *ms = calloc(runs * (size_t)frames, sizeof *ms),
           *cpu = calloc(runs * (size_t)frames, sizeof *cpu);
    rbf_framebuffer *fb = NULL;
    int rc = 1, k, f, b;
    if (case_mask == 0)
        case_mask = (1u << NUM_CASES) - 1u;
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
    if (!radii || !attr || !fields || !ms || !cpu) {
        fprintf(stderr, "rbfbench: out of memory\n");
        goto done;
    }
    for (k = 0; k < NUM_CASES; ++k) /* only the scenes the chosen cases render */
        if ((case_mask >> k & 1u) && !scenes[cases[k].scene] &&
            build(parts, cases[k].scene, radii, fields, attr, &scenes[cases[k].scene]))
            goto done;
    if (rbf_framebuffer_create(base->width, base->height, &fb) != RBF_OK) {
        fail("framebuffer");
        goto done;
    }
    for (f = -1; f < frames; ++f) /* f = -1: warm-up */
        for (b = 0; b < num_isas; ++b)
            for (k = 0; k < NUM_CASES; ++k) {
                const bench_case *c = &cases[k];
                const int two = c->scene == SCENE_TWO_FIELDS || c->scene == SCENE_ALL;
                if (!(case_mask >> k & 1u))
                    continue;
                rbf_render_params p = *base;
                p.isa = isas[b];
                p.lighting = c->lit;
                p.attribute_colormap = c->attribute ? &map : NULL;
                if (c->fast)
                    p.exp_mode = RBF_EXP_FAST;
                const double t0 = now_ms(CLOCK_MONOTONIC), c0 = now_ms(CLOCK_PROCESS_CPUTIME_ID);
                if (rbf_render(scenes[c->scene], camera, tfns, two ? 2 : 1, &p, fb, NULL) != RBF_OK) {
                    fail(c->name);
                    goto done;
                }
                if (f >= 0) {
                    const size_t at = ((size_t)b * NUM_CASES + (size_t)k) * (size_t)frames + (size_t)f;
                    cpu[at] = now_ms(CLOCK_PROCESS_CPUTIME_ID) - c0;
                    ms[at] = now_ms(CLOCK_MONOTONIC) - t0;
                }
            }
    fprintf(out, "variants  %d timed frames each after 1 warm-up, alternated round-robin over "
                 "backends and variants; cpu = process CPU time per frame (all threads)\n",
            frames);
    fprintf(out, "%-8s %-52s %10s %10s %9s %10s %9s\n", "backend", "variant", "median ms",
            "min ms", "x lean", "cpu ms", "cpu x");
    for (b = 0; b < num_isas; ++b) {
        double lean = 0.0, lean_cpu = 0.0;
        for (k = 0; k < NUM_CASES; ++k) {
            if (!(case_mask >> k & 1u))
                continue;
            double *v = ms + ((size_t)b * NUM_CASES + (size_t)k) * (size_t)frames;
            double *u = cpu + ((size_t)b * NUM_CASES + (size_t)k) * (size_t)frames;
            const double med = median(v, frames), med_cpu = median(u, frames);
            if (lean == 0.0) /* the first case shown: lean unless left out */
                lean = med, lean_cpu = med_cpu;
            fprintf(out, "%-8s %-52s %10.1f %10.1f %9.3f %10.1f %9.3f\n", rbf_isa_name(isas[b]),
                    cases[k].name, med, v[0], med / lean, med_cpu, med_cpu / lean_cpu);
        }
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
    free(cpu);
    return rc;
}
