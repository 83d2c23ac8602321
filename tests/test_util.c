#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

double tu_rand(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

tu_cloud tu_cloud_random(size_t n, uint64_t seed, double extent, const double offset[3],
                         float rmin, float rmax, float vmin, float vmax, uint32_t num_fields)
{
    tu_cloud c = {n, malloc(n * 3 * sizeof(float)), NULL, malloc(n * sizeof(float)), NULL,
                  num_fields, rmin};
    assert_non_null(c.xyz);
    assert_non_null(c.values);
    if (rmin != rmax) {
        c.radii = malloc(n * sizeof(float));
        assert_non_null(c.radii);
    }
    if (num_fields > 1) {
        c.fields = malloc(n * sizeof(uint32_t));
        assert_non_null(c.fields);
    }
    for (size_t i = 0; i < n; ++i) {
        for (int a = 0; a < 3; ++a)
            c.xyz[3 * i + a] = (float)((offset ? offset[a] : 0.0) + extent * (2.0 * tu_rand(&seed) - 1.0));
        if (c.radii)
            c.radii[i] = (float)(rmin + (rmax - rmin) * tu_rand(&seed));
        c.values[i] = (float)(vmin + (vmax - vmin) * tu_rand(&seed));
        if (c.fields)
            c.fields[i] = (uint32_t)(tu_rand(&seed) * num_fields) % num_fields;
    }
    c.radius_const = rmin;
    return c;
}

void tu_cloud_free(tu_cloud *c)
{
    free(c->xyz);
    free(c->radii);
    free(c->values);
    free(c->fields);
}

rbf_scene *tu_scene(const tu_cloud *c)
{
    rbf_scene *s = NULL;
    TU_EXPECT(rbf_scene_create(&s), RBF_OK);
    TU_EXPECT(rbf_scene_set_positions(s, c->xyz, c->n), RBF_OK);
    if (c->radii)
        TU_EXPECT(rbf_scene_set_radii(s, c->radii, c->n), RBF_OK);
    else
        TU_EXPECT(rbf_scene_set_radius(s, c->radius_const), RBF_OK);
    TU_EXPECT(rbf_scene_set_values(s, c->values, c->n), RBF_OK);
    if (c->fields)
        TU_EXPECT(rbf_scene_set_fields(s, c->fields, c->n, c->num_fields), RBF_OK);
    TU_EXPECT(rbf_scene_commit(s), RBF_OK);
    return s;
}

rbf_scene *tu_one_particle(void)
{
    const float xyz[3] = {0, 0, 0};
    rbf_scene *s = NULL;
    TU_EXPECT(rbf_scene_create(&s), RBF_OK);
    TU_EXPECT(rbf_scene_set_positions(s, xyz, 1), RBF_OK);
    TU_EXPECT(rbf_scene_commit(s), RBF_OK);
    return s;
}

rbf_tfn tu_tfn_ramp(rbf_tfn_point pts[4], float vmax, float amax)
{
    const rbf_tfn_point p[4] = {
        {0.0f, {0.0f, 0.0f, 0.0f, 0.0f}},
        {vmax / 3, {0.9f, 0.3f, 0.05f, amax / 4}},
        {2 * vmax / 3, {1.0f, 0.8f, 0.2f, amax / 2}},
        {vmax, {1.0f, 1.0f, 1.0f, amax}},
    };
    for (int i = 0; i < 4; ++i)
        pts[i] = p[i];
    rbf_tfn t = {pts, 4};
    return t;
}

tu_diff tu_compare(const rbf_framebuffer *a, const rbf_framebuffer *b)
{
    int wa, ha, wb, hb;
    rbf_framebuffer_size(a, &wa, &ha);
    rbf_framebuffer_size(b, &wb, &hb);
    assert_int_equal(wa, wb);
    assert_int_equal(ha, hb);
    const float *pa = rbf_framebuffer_pixels(a), *pb = rbf_framebuffer_pixels(b);
    tu_diff d = {0, 0, 0, 0};
    const size_t n = (size_t)wa * ha * 4;
    for (size_t i = 0; i < n; ++i) {
        double e = fabs((double)pa[i] - pb[i]);
        d.rmse += e * e;
        d.max_abs = e > d.max_abs ? e : d.max_abs;
        d.mean_a += pa[i];
        d.mean_b += pb[i];
    }
    d.rmse = sqrt(d.rmse / n);
    d.mean_a /= n;
    d.mean_b /= n;
    return d;
}

/* A per-backend run (RBFVOL_ISA set by tests/CMakeLists.txt) of a backend this
 * CPU lacks tests nothing: the whole process reports skip before any test runs
 * (exit 77, CTest's SKIP_RETURN_CODE). Skipping test by test, with CTest told
 * to call a run skipped when any "[  SKIPPED ]" line appeared, hid the
 * failures of tests that render without asking tu_backend_or_skip. */
__attribute__((constructor)) static void skip_unsupported_backend(void)
{
    const char *env = getenv("RBFVOL_ISA");
    rbf_isa isa = RBF_ISA_AUTO;
    if (!env || !env[0])
        return;
    if (rbf_isa_resolve(RBF_ISA_AUTO, &isa) == RBF_ERR_ISA_UNSUPPORTED) {
        printf("[  SKIPPED ] backend %s is not supported by this CPU/OS: %s\n", env,
               rbf_last_error());
        fflush(stdout);
        exit(77);
    }
}

rbf_isa tu_backend_or_skip(void)
{
    rbf_isa isa = RBF_ISA_AUTO;
    rbf_status st = rbf_isa_resolve(RBF_ISA_AUTO, &isa);
    if (st == RBF_ERR_ISA_UNSUPPORTED) {
        const char *env = getenv("RBFVOL_ISA");
        printf("[  SKIPPED ] backend %s is not supported by this CPU/OS: %s\n", env ? env : "?",
               rbf_last_error());
        skip();
    }
    assert_int_equal(st, RBF_OK);
    return isa;
}

rbf_camera tu_camera_close(const double centre[3], int ortho)
{
    rbf_camera cam = rbf_camera_default();
    cam.projection = ortho ? RBF_ORTHOGRAPHIC : RBF_PERSPECTIVE;
    for (int a = 0; a < 3; ++a)
        cam.look_at[a] = cam.eye[a] = centre[a];
    cam.eye[0] += 0.6;
    cam.eye[1] += 0.9;
    cam.eye[2] += 3.3;
    cam.fovy_degrees = 40.0;
    cam.height = 2.6;
    return cam;
}

rbf_render_params tu_params_close(float rmin)
{
    rbf_render_params p = rbf_render_params_default();
    p.width = 48;
    p.height = 40;
    p.dt = 0.5f * rmin;
    p.alpha_ext = 1.0f;
    p.isa = tu_backend_or_skip();
    p.count_work = 1;
    return p;
}

rbf_framebuffer *tu_render(const rbf_scene *s, const rbf_camera *cam, const rbf_tfn *tfns,
                           int num_tfns, const rbf_render_params *p, rbf_render_stats *stats)
{
    rbf_framebuffer *fb = NULL;
    TU_EXPECT(rbf_framebuffer_create(p->width, p->height, &fb), RBF_OK);
    TU_EXPECT(rbf_render(s, cam, tfns, num_tfns, p, fb, stats), RBF_OK);
    return fb;
}

rbf_framebuffer *tu_reference(const rbf_scene *s, const rbf_camera *cam, const rbf_tfn *tfns,
                              int num_tfns, const rbf_render_params *p)
{
    rbf_framebuffer *fb = NULL;
    TU_EXPECT(rbf_framebuffer_create(p->width, p->height, &fb), RBF_OK);
    TU_EXPECT(rbf_render_reference(s, cam, tfns, num_tfns, p, fb), RBF_OK);
    return fb;
}
