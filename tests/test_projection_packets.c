/* The projection mode's packet kernel (simd/kernel/projection_tpl.h) on the
 * backend RBFVOL_ISA names: every projection variant (one or several fields,
 * one radius or one per particle) against the double all-particles reference
 * and against the scalar backend, both kernels, the camera inside the cloud
 * (supports holding the ray's start) and far from it, data far from the
 * origin; one particle against the closed form; a pixel of 20000 terms
 * (the compensated float sum against the double one); and bit-identical
 * images on 1, 2 and 3 threads and any tile size. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "backend/dispatch.h"
#include "render/render_internal.h"
#include "test_util.h"

static const double SQRT_2PI = 2.5066282746310002;

/* The documented bound (docs/accuracy.md "Projection mode"): every pixel
 * within this fraction of the image's largest value of the double
 * reference. */
#define PACKET_TOL 1e-6

typedef struct proj_case {
    int fields, per_radius;
    rbf_kernel kernel;
    float sigma;
    double extent, offset, eye_distance; /* eye_distance 0: inside the cloud */
} proj_case;

static rbf_camera case_camera(const proj_case *c)
{
    rbf_camera cam = rbf_camera_default();
    if (c->eye_distance > 0.0) {
        cam.eye[0] = c->offset + 0.3 * c->extent;
        cam.eye[1] = c->offset - 0.2 * c->extent;
        cam.eye[2] = c->offset + c->eye_distance;
        cam.fovy_degrees = 2.0 * atan(1.2 * c->extent / c->eye_distance) * 180.0 / 3.14159265358979;
    } else {
        cam.eye[0] = c->offset + 0.1 * c->extent;
        cam.eye[1] = c->offset - 0.05 * c->extent;
        cam.eye[2] = c->offset + 0.2 * c->extent;
        cam.fovy_degrees = 70.0;
    }
    cam.look_at[0] = c->offset;
    cam.look_at[1] = c->offset + 0.1 * c->extent;
    cam.look_at[2] = c->offset - 0.5 * c->extent;
    return cam;
}

/* Renders the case with `isa` (threads, tile) into out; returns the variant's run count. */
static void project(const rbf_scene *s, const rbf_camera *cam, const proj_case *c, rbf_isa isa,
                    int threads, int tile, int w, int h, float *out, rbf_render_stats *st)
{
    rbf_render_params p = rbf_render_params_default();
    p.width = w;
    p.height = h;
    p.sigma = c->sigma;
    p.kernel = c->kernel;
    p.isa = isa;
    p.threads = threads;
    p.tile_size = tile;
    TU_EXPECT(rbf_render_projection(s, cam, &p, out, st), RBF_OK);
}

static void check_case(const proj_case *c)
{
    const rbf_isa isa = tu_backend_or_skip();
    const double off[3] = {c->offset, c->offset, c->offset};
    const float rmin = 0.15f * (float)c->extent, rmax = c->per_radius ? 0.3f * (float)c->extent : rmin;
    tu_cloud cloud = tu_cloud_random(300, 7 + (uint64_t)c->fields, c->extent, off, rmin, rmax, 0.5f,
                                     2.0f, (uint32_t)c->fields);
    rbf_scene *s = tu_scene(&cloud);
    const rbf_camera cam = case_camera(c);
    const int w = 37, h = 29; /* not multiples of any packet shape */
    const size_t n = (size_t)w * h * (size_t)c->fields;
    float *fast = malloc(n * sizeof *fast), *scalar = malloc(n * sizeof *scalar);
    double *ref = malloc(n * sizeof *ref);
    assert_non_null(fast);
    assert_non_null(scalar);
    assert_non_null(ref);
    const unsigned v = (c->fields > 1 ? RBF_VARIANT_MULTI_FIELD : 0u) |
                       (c->per_radius ? RBF_VARIANT_PER_RADIUS : 0u);
    const uint64_t before = rbf_projection_runs(isa, v);
    rbf_render_stats st;
    project(s, &cam, c, isa, 2, 32, w, h, fast, &st);
    assert_true(rbf_projection_runs(isa, v) == before + 1); /* this entry point ran */
    assert_int_equal(st.isa, isa);
    assert_true(st.dt == 0.0f && st.evaluations > 0);
    project(s, &cam, c, RBF_ISA_SCALAR, 1, 32, w, h, scalar, NULL);
    rbf_render_params p = rbf_render_params_default();
    p.width = w;
    p.height = h;
    p.sigma = c->sigma;
    p.kernel = c->kernel;
    TU_EXPECT(rbf_render_projection_reference(s, &cam, &p, ref), RBF_OK);
    double peak = 0.0, worst = 0.0, worst_scalar = 0.0;
    for (size_t q = 0; q < n; ++q)
        peak = fmax(peak, ref[q]);
    for (size_t q = 0; q < n; ++q) {
        worst = fmax(worst, fabs(fast[q] - ref[q]));
        worst_scalar = fmax(worst_scalar, fabs((double)fast[q] - scalar[q]));
    }
    char name[64];
    printf("  %s %s fields %d%s sigma %g%s%s: peak %.4g, max |packet - reference| %.2e of it,"
           " |packet - scalar| %.2e\n",
           rbf_isa_name(isa), rbf_variant_name(v, name, sizeof name), c->fields,
           c->kernel == RBF_KERNEL_SMOOTH ? " smooth" : "", (double)c->sigma,
           c->eye_distance > 0.0 ? " far eye" : " eye inside", c->offset != 0.0 ? " offset" : "",
           peak, worst / peak, worst_scalar / peak);
    assert_true(peak > 0.1 * c->extent);
    assert_true(worst <= PACKET_TOL * peak);
    assert_true(worst_scalar <= PACKET_TOL * peak);
    free(fast);
    free(scalar);
    free(ref);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

static void variants_gaussian(void **state)
{
    (void)state;
    for (int fields = 1; fields <= 2; ++fields)
        for (int per_radius = 0; per_radius <= 1; ++per_radius) {
            const proj_case c = {fields, per_radius, RBF_KERNEL_GAUSSIAN, 2.0f, 1.0, 0.0, 0.0};
            check_case(&c);
        }
}

static void variants_smooth(void **state)
{
    (void)state;
    for (int fields = 1; fields <= 2; ++fields) {
        const proj_case c = {fields, 1, RBF_KERNEL_SMOOTH, 2.5f, 1.0, 0.0, 0.0};
        check_case(&c);
    }
}

/* The eye 1e4 cloud sizes (about 5e4 radii) away, and the cloud 1e6 from
 * the origin: the origins moved near the data keep float accurate. */
static void far_eye_and_offset(void **state)
{
    (void)state;
    const proj_case far = {1, 1, RBF_KERNEL_GAUSSIAN, 3.0f, 1.0, 0.0, 1e4};
    check_case(&far);
    const proj_case offset = {2, 0, RBF_KERNEL_GAUSSIAN, 2.0f, 1.0, 1e6, 30.0};
    check_case(&offset);
}

/* One particle (origin, r 1, k 1), orthographic view down -z: pixel (2 + q,
 * 2) passes at impact parameter |q|; the closed form written out here. */
static void one_particle_closed_form(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    rbf_scene *s = tu_one_particle();
    rbf_camera cam = rbf_camera_default();
    cam.projection = RBF_ORTHOGRAPHIC;
    cam.eye[0] = 0; cam.eye[1] = 0; cam.eye[2] = 10;
    cam.look_at[0] = cam.look_at[1] = cam.look_at[2] = 0;
    cam.height = 5.0;
    for (int kernel = 0; kernel <= 1; ++kernel) {
        rbf_render_params p = rbf_render_params_default();
        p.width = p.height = 5;
        p.sigma = 2.5f;
        p.kernel = (rbf_kernel)kernel;
        p.isa = isa;
        float out[25];
        TU_EXPECT(rbf_render_projection(s, &cam, &p, out, NULL), RBF_OK);
        const double sg = p.sigma, c = kernel ? exp(-0.5 * sg * sg) : 0.0;
        for (int q = -2; q <= 2; ++q) {
            const double b = q, h2 = sg * sg - b * b;
            const double want =
                (exp(-0.5 * b * b) * SQRT_2PI * erf(sqrt(h2 / 2.0)) - c * 2.0 * sqrt(h2)) / (1.0 - c);
            assert_true(fabs(out[2 * 5 + 2 + q] - want) <= 1e-6 * (1.0 + want));
        }
    }
    rbf_scene_release(s);
}

/* 20000 particles on the view axis, values spanning 1e-3..1: one pixel sums
 * them all. The compensated float sum stays within a few float ulps of the
 * double one (a plain float sum drifts by about sqrt(n) ulps and more). */
static void many_terms_compensated(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    enum { N = 20000 };
    float *xyz = malloc(3 * N * sizeof(float)), *val = malloc(N * sizeof(float));
    assert_non_null(xyz);
    assert_non_null(val);
    for (int i = 0; i < N; ++i) {
        xyz[3 * i] = 0.0f;
        xyz[3 * i + 1] = 0.0f;
        xyz[3 * i + 2] = -(float)i * 0.37f;
        val[i] = (float)pow(10.0, -3.0 * (double)((i * 7919) % N) / N);
    }
    rbf_scene *s = NULL;
    TU_EXPECT(rbf_scene_create(&s), RBF_OK);
    TU_EXPECT(rbf_scene_set_positions(s, xyz, N), RBF_OK);
    TU_EXPECT(rbf_scene_set_values(s, val, N), RBF_OK);
    TU_EXPECT(rbf_scene_commit(s), RBF_OK);
    rbf_camera cam = rbf_camera_default();
    cam.projection = RBF_ORTHOGRAPHIC;
    cam.eye[0] = 0.3; cam.eye[1] = 0.2; cam.eye[2] = 10;
    cam.look_at[0] = 0.3; cam.look_at[1] = 0.2; cam.look_at[2] = 0;
    cam.height = 1.5; /* pixels 0.5 apart: every one within the supports */
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 3;
    p.isa = isa;
    float out[9];
    double ref[9];
    TU_EXPECT(rbf_render_projection(s, &cam, &p, out, NULL), RBF_OK);
    TU_EXPECT(rbf_render_projection_reference(s, &cam, &p, ref), RBF_OK);
    for (int q = 0; q < 9; ++q) {
        printf("  %s pixel %d: %.9g (reference %.9g, relative %.2e)\n", rbf_isa_name(isa), q,
               (double)out[q], ref[q], fabs(out[q] - ref[q]) / ref[q]);
        assert_true(ref[q] > 100.0);
        assert_true(fabs(out[q] - ref[q]) <= 1e-6 * ref[q]);
    }
    free(xyz);
    free(val);
    rbf_scene_release(s);
}

/* The same image bit for bit on 1, 2 and 3 threads and tiles of 1, 5, 32 and
 * 4096 pixels. */
static void identical_threads_tiles(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    const double off[3] = {0, 0, 0};
    tu_cloud cloud = tu_cloud_random(400, 3, 1.0, off, 0.1f, 0.25f, 0.5f, 2.0f, 2);
    rbf_scene *s = tu_scene(&cloud);
    const proj_case c = {2, 1, RBF_KERNEL_GAUSSIAN, 2.0f, 1.0, 0.0, 0.0};
    const rbf_camera cam = case_camera(&c);
    const int w = 41, h = 23;
    const size_t n = (size_t)w * h * 2;
    float *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    assert_non_null(a);
    assert_non_null(b);
    project(s, &cam, &c, isa, 1, 32, w, h, a, NULL);
    const int threads[3] = {1, 2, 3}, tiles[4] = {1, 5, 32, 4096};
    for (int t = 0; t < 3; ++t)
        for (int k = 0; k < 4; ++k) {
            memset(b, 0xff, n * sizeof *b);
            project(s, &cam, &c, isa, threads[t], tiles[k], w, h, b, NULL);
            assert_memory_equal(a, b, n * sizeof *a);
        }
    free(a);
    free(b);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

static void bad_tile_and_isa(void **state)
{
    (void)state;
    rbf_scene *s = tu_one_particle();
    rbf_camera cam = rbf_camera_default();
    cam.eye[2] = 5;
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 4;
    float out[16];
    p.tile_size = 0;
    TU_EXPECT(rbf_render_projection(s, &cam, &p, out, NULL), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "tile_size"));
    p.tile_size = 32;
    p.isa = (rbf_isa)99;
    TU_EXPECT(rbf_render_projection(s, &cam, &p, out, NULL), RBF_ERR_BAD_PARAMETER);
    rbf_scene_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(variants_gaussian),
        cmocka_unit_test(variants_smooth),
        cmocka_unit_test(far_eye_and_offset),
        cmocka_unit_test(one_particle_closed_form),
        cmocka_unit_test(many_terms_compensated),
        cmocka_unit_test(identical_threads_tiles),
        cmocka_unit_test(bad_tile_and_isa),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
