/* Projection mode against independent truth: the closed form of one
 * particle written out here, a fine midpoint-rule integration of the field
 * along each ray (brute force over particles, this file's own kernel code),
 * and the BVH fast path against the all-particles double reference. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

static const double SQRT_2PI = 2.5066282746310002;

/* One particle (origin, r 1, value 1), orthographic view down -z, 5 x 5 px
 * over a height of 5: pixel (2 + q, 2) passes at impact parameter |q|. */
static void one_particle_case(rbf_kernel kernel, float sigma)
{
    rbf_scene *s = tu_one_particle();
    rbf_camera cam = rbf_camera_default();
    cam.projection = RBF_ORTHOGRAPHIC;
    cam.eye[0] = 0; cam.eye[1] = 0; cam.eye[2] = 10;
    cam.look_at[0] = cam.look_at[1] = cam.look_at[2] = 0;
    cam.height = 5.0;
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 5;
    p.sigma = sigma;
    p.kernel = kernel;
    float out[25];
    double ref[25];
    rbf_render_stats st;
    TU_EXPECT(rbf_render_projection(s, &cam, &p, out, &st), RBF_OK);
    TU_EXPECT(rbf_render_projection_reference(s, &cam, &p, ref), RBF_OK);
    assert_int_equal(st.kernel, kernel);
    assert_true(st.dt == 0.0f && st.sigma == sigma);
    const double c = kernel == RBF_KERNEL_SMOOTH ? exp(-0.5 * sigma * sigma) : 0.0;
    for (int q = 0; q <= 2; ++q) {
        const double b = q, h2 = sigma * sigma - b * b;
        double want = 0.0;
        if (h2 > 0.0)
            want = (exp(-0.5 * b * b) * SQRT_2PI * erf(sqrt(h2 / 2.0)) - c * 2.0 * sqrt(h2)) /
                   (1.0 - c);
        assert_true(fabs(out[2 * 5 + 2 + q] - want) <= 1e-6 * (1.0 + want));
        assert_true(fabs(ref[2 * 5 + 2 + q] - want) <= 1e-12 * (1.0 + want));
        assert_true(fabs(out[2 * 5 + 2 - q] - want) <= 1e-6 * (1.0 + want));
    }
    rbf_scene_release(s);
}

static void test_one_particle_gaussian(void **state)
{
    (void)state;
    one_particle_case(RBF_KERNEL_GAUSSIAN, 2.0f);
    one_particle_case(RBF_KERNEL_GAUSSIAN, 3.0f);
    one_particle_case(RBF_KERNEL_GAUSSIAN, 1.5f); /* pixel at b = 2 is outside */
}

static void test_one_particle_smooth(void **state)
{
    (void)state;
    one_particle_case(RBF_KERNEL_SMOOTH, 2.0f);
    one_particle_case(RBF_KERNEL_SMOOTH, 2.5f);
}

/* The field along a ray, by this file's own kernel code. */
static double field_at(const tu_cloud *c, rbf_kernel kernel, double sigma, const double x[3],
                       uint32_t m)
{
    const double off = kernel == RBF_KERNEL_SMOOTH ? exp(-0.5 * sigma * sigma) : 0.0;
    double phi = 0.0;
    for (size_t i = 0; i < c->n; ++i) {
        if ((c->fields ? c->fields[i] : 0) != m)
            continue;
        const double r = c->radii ? c->radii[i] : c->radius_const;
        double d2 = 0.0;
        for (int a = 0; a < 3; ++a) {
            const double e = x[a] - c->xyz[3 * i + a];
            d2 += e * e;
        }
        if (d2 <= sigma * sigma * r * r)
            phi += c->values[i] * (exp(-d2 / (2 * r * r)) - off) / (1.0 - off);
    }
    return phi;
}

/* Random cloud, two fields, perspective camera INSIDE the cloud (supports
 * hold the ray start): the fast path against the reference, and both against
 * the midpoint rule with steps of 1/4000 of the smallest radius. */
static void cloud_case(rbf_kernel kernel, float sigma, double quad_tol)
{
    const double offset[3] = {0, 0, 0};
    tu_cloud cloud = tu_cloud_random(60, 11, 1.0, offset, 0.15f, 0.3f, 0.5f, 2.0f, 2);
    rbf_scene *s = tu_scene(&cloud);
    rbf_camera cam = rbf_camera_default();
    cam.eye[0] = 0.1; cam.eye[1] = -0.05; cam.eye[2] = 0.2;
    cam.look_at[0] = 0.3; cam.look_at[1] = 0.2; cam.look_at[2] = -2.0;
    cam.fovy_degrees = 70.0;
    rbf_render_params p = rbf_render_params_default();
    p.width = 9;
    p.height = 7;
    p.sigma = sigma;
    p.kernel = kernel;
    p.threads = 2;
    const size_t n = (size_t)p.width * p.height * 2;
    float *fast = malloc(n * sizeof *fast);
    double *ref = malloc(n * sizeof *ref);
    TU_EXPECT(rbf_render_projection(s, &cam, &p, fast, NULL), RBF_OK);
    TU_EXPECT(rbf_render_projection_reference(s, &cam, &p, ref), RBF_OK);
    double peak = 0.0;
    for (size_t q = 0; q < n; ++q)
        peak = fmax(peak, ref[q]);
    assert_true(peak > 0.1);
    for (size_t q = 0; q < n; ++q)
        assert_true(fabs(fast[q] - ref[q]) <= 2e-6 * peak);
    /* the midpoint rule on a few pixels, rays from the eye (t >= 0) */
    const double dt = 0.15 / 4000.0, tmax = 6.0;
    const double fwd[3] = {cam.look_at[0] - cam.eye[0], cam.look_at[1] - cam.eye[1],
                           cam.look_at[2] - cam.eye[2]};
    const double len = sqrt(fwd[0] * fwd[0] + fwd[1] * fwd[1] + fwd[2] * fwd[2]);
    /* the centre pixel of an odd-sized image looks straight at look_at */
    int i = p.width / 2, j = p.height / 2;
    double d[3] = {fwd[0] / len, fwd[1] / len, fwd[2] / len};
    for (uint32_t m = 0; m < 2; ++m) {
        double sum = 0.0;
        for (double t = 0.5 * dt; t < tmax; t += dt) {
            const double x[3] = {cam.eye[0] + t * d[0], cam.eye[1] + t * d[1], cam.eye[2] + t * d[2]};
            sum += field_at(&cloud, kernel, sigma, x, m) * dt;
        }
        const double got = ref[((size_t)j * p.width + i) * 2 + m];
        assert_true(sum > 0.01);
        assert_true(fabs(got - sum) <= quad_tol * (1.0 + sum));
    }
    free(fast);
    free(ref);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

/* Truncated Gaussian: the jump at each support crossing costs the midpoint
 * rule up to 0.135 k dt per crossing; smooth: second order. */
static void test_cloud_gaussian(void **state) { (void)state; cloud_case(RBF_KERNEL_GAUSSIAN, 2.0f, 2e-4); }
static void test_cloud_smooth(void **state) { (void)state; cloud_case(RBF_KERNEL_SMOOTH, 2.0f, 1e-6); }

static void test_colorize_log(void **state)
{
    (void)state;
    rbf_tfn_point pts[2] = {{-2.0f, {0, 0, 0, 1}}, {2.0f, {1, 0.5f, 0, 1}}};
    rbf_tfn map = {pts, 2};
    rbf_framebuffer *fb;
    TU_EXPECT(rbf_framebuffer_create(4, 1, &fb), RBF_OK);
    const float v[4] = {1.0f, 100.0f, 1e-5f, 0.0f}; /* log10: 0, 2, below, none */
    TU_EXPECT(rbf_projection_colorize(v, 1, 0, &map, 1, fb), RBF_OK);
    const float *px = rbf_framebuffer_pixels(fb);
    assert_true(fabsf(px[0] - 0.5f) < 1e-6f && fabsf(px[1] - 0.25f) < 1e-6f && px[3] == 1.0f);
    assert_true(fabsf(px[4] - 1.0f) < 1e-6f);
    assert_true(px[8] == 0.0f && px[12] == 0.0f && px[15] == 1.0f);
    TU_EXPECT(rbf_projection_colorize(v, 1, 1, &map, 1, fb), RBF_ERR_BAD_FIELD_ID);
    TU_EXPECT(rbf_projection_colorize(v, 1, 0, &map, 2, fb), RBF_ERR_BAD_PARAMETER);
    rbf_framebuffer_release(fb);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    rbf_scene *s = tu_one_particle();
    rbf_camera cam = rbf_camera_default();
    cam.eye[2] = 5;
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 4;
    float out[16];
    TU_EXPECT(rbf_render_projection(s, &cam, &p, NULL, NULL), RBF_ERR_NULL_ARGUMENT);
    TU_EXPECT(rbf_render_projection(NULL, &cam, &p, out, NULL), RBF_ERR_NULL_ARGUMENT);
    p.kernel = (rbf_kernel)7;
    TU_EXPECT(rbf_render_projection(s, &cam, &p, out, NULL), RBF_ERR_BAD_PARAMETER);
    p.kernel = RBF_KERNEL_GAUSSIAN;
    p.sigma = -1.0f;
    TU_EXPECT(rbf_render_projection(s, &cam, &p, out, NULL), RBF_ERR_BAD_SIGMA);
    p.sigma = 2.0f;
    p.width = 0;
    TU_EXPECT(rbf_render_projection(s, &cam, &p, out, NULL), RBF_ERR_BAD_IMAGE_SIZE);
    p.width = 4;
    cam.look_at[0] = cam.eye[0]; cam.look_at[1] = cam.eye[1]; cam.look_at[2] = cam.eye[2];
    TU_EXPECT(rbf_render_projection(s, &cam, &p, out, NULL), RBF_ERR_BAD_CAMERA);
    rbf_scene_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_particle_gaussian), cmocka_unit_test(test_one_particle_smooth),
        cmocka_unit_test(test_cloud_gaussian),        cmocka_unit_test(test_cloud_smooth),
        cmocka_unit_test(test_colorize_log),          cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
