/* Opaque spheres on the backend under test (RBFVOL_ISA), against independent
 * truth: the packet traversal's first hits against brute-force ray-sphere
 * intersection in double (t within 1e-5 relative); spheres alone (a
 * transparent volume) against the classic ball rendering computed here from
 * the conventions; volume + spheres, lit and unlit, with a field subset of
 * balls, against the double reference. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camera/camera.h"
#include "backend/dispatch.h"
#include "frame/frame.h"
#include "render/render_internal.h"
#include "scene/scene.h"
#include "test_util.h"

/* Brute force in double: the first ball of ray o + t d at t >= 0 (the nearer
 * root, or the farther from inside), its index; *grazing is set when some
 * ball is within 1e-2 R^2 of tangency (float may then flip hit and miss). */
static double brute_hit(const rbf_particles *p, double s, const double o[3], const double d[3],
                        long *hit, int *grazing)
{
    double best = INFINITY;
    *hit = -1;
    *grazing = 0;
    for (size_t i = 0; i < p->n; ++i) {
        const double R = s * (p->radius ? p->radius[i] : p->radius_const);
        const double q[3] = {p->x[i] - o[0], p->y[i] - o[1], p->z[i] - o[2]};
        const double b = q[0] * d[0] + q[1] * d[1] + q[2] * d[2];
        const double e[3] = {q[0] - b * d[0], q[1] - b * d[1], q[2] - b * d[2]};
        const double disc = R * R - (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
        if (fabs(disc) < 1e-2 * R * R)
            *grazing = 1;
        if (disc < 0.0)
            continue;
        const double t = b - sqrt(disc) >= 0.0 ? b - sqrt(disc) : b + sqrt(disc);
        if (t >= 0.0 && t < best)
            best = t, *hit = (long)i;
    }
    return best;
}

static rbf_camera test_camera(void)
{
    rbf_camera cam = rbf_camera_default();
    cam.eye[0] = 0.6, cam.eye[1] = 0.8, cam.eye[2] = 3.0;
    cam.fovy_degrees = 40.0;
    return cam;
}

/* The packet traversal's first hits vs brute force, every pixel of a 64 x 64
 * image through rbf_backend.sphere_hits. */
static void hits_vs_brute_force(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    tu_cloud cloud = tu_cloud_random(300, 7, 1.0, NULL, 0.05f, 0.15f, 0.5f, 1.5f, 1);
    rbf_scene *s = tu_scene(&cloud);
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 2.5f, 5.0f);
    const rbf_camera cam = test_camera();
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 64;
    p.sphere_scale = 0.8f;
    p.isa = isa;
    rbf_framebuffer *fb = NULL;
    TU_EXPECT(rbf_framebuffer_create(p.width, p.height, &fb), RBF_OK);
    rbf_frame_view fv;
    TU_EXPECT(rbf_check_render_args(s, &cam, &tf, 1, &p, fb, &fv), RBF_OK);
    rbf_frame_storage fs;
    TU_EXPECT(rbf_frame_prepare(s, &cam, &tf, 1, &p, &fv, fb, &fs), RBF_OK);
    const rbf_frame *f = &fs.frame;
    const rbf_backend *b = rbf_backend_for(isa);
    int hits = 0, misses = 0, skipped = 0;
    double worst = 0.0;
    float t[16];
    for (int gy = 0; gy < p.height; gy += b->packet_h)
        for (int gx = 0; gx < p.width; gx += b->packet_w) {
            b->sphere_hits(f, gx, gy, t);
            for (int l = 0; l < b->lanes; ++l) {
                const int i = gx + l % b->packet_w, j = gy + l / b->packet_w;
                double o[3], d[3];
                rbf_view_ray(&f->view, i, j, o, d);
                long hit;
                int grazing;
                const double tb = brute_hit(f->p, p.sphere_scale, o, d, &hit, &grazing);
                if (grazing) {
                    ++skipped;
                    continue;
                }
                if (hit < 0) {
                    ++misses;
                    if (t[l] != -1.0f)
                        fail_msg("pixel (%d, %d): brute force misses, the kernel hits at %g", i, j,
                                 (double)t[l]);
                    continue;
                }
                ++hits;
                const double e = fabs(t[l] - tb) / tb;
                if (!(e <= 1e-5))
                    fail_msg("pixel (%d, %d): t = %.9g, brute force %.9g (rel. error %.2e)", i, j,
                             (double)t[l], tb, e);
                worst = e > worst ? e : worst;
            }
        }
    printf("  %d hits (worst relative t error %.2e), %d misses, %d near-tangent rays skipped\n",
           hits, worst, misses, skipped);
    assert_true(hits > 400 && misses > 400 && skipped < (hits + misses) / 10);
    rbf_frame_release(&fs);
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

/* A transparent volume: the classic ball rendering, computed here per pixel
 * from the conventions (first hit, normal (x - c)/R, Blinn-Phong with the
 * light, the ball's colour), against the rendered image. */
static void balls_only(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    tu_cloud cloud = tu_cloud_random(200, 3, 1.0, NULL, 0.06f, 0.16f, 0.5f, 1.5f, 2);
    rbf_scene *s = tu_scene(&cloud);
    const rbf_tfn_point clear[2] = {{0.0f, {1, 1, 1, 0}}, {1.0f, {1, 1, 1, 0}}};
    const rbf_tfn tf[2] = {{clear, 2}, {clear, 2}};
    const float colors[6] = {0.9f, 0.2f, 0.1f, 0.2f, 0.4f, 0.95f};
    const rbf_camera cam = test_camera();
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 48;
    p.sphere_scale = 1.0f;
    p.sphere_colors = colors;
    p.light_dir[0] = -0.4f, p.light_dir[1] = 0.7f, p.light_dir[2] = 0.5f;
    p.isa = isa;
    rbf_framebuffer *fb = tu_render(s, &cam, tf, 2, &p, NULL);
    const float *px = rbf_framebuffer_pixels(fb);
    rbf_view view;
    TU_EXPECT(rbf_view_setup(&cam, p.width, p.height, &view), RBF_OK);
    /* the particles in world coordinates, for the brute force */
    rbf_particles w = s->p;
    float *xyz = malloc(3 * w.n * sizeof *xyz);
    assert_non_null(xyz);
    w.x = xyz, w.y = xyz + w.n, w.z = xyz + 2 * w.n;
    for (size_t i = 0; i < w.n; ++i) {
        w.x[i] = (float)(s->p.x[i] + s->p.center[0]);
        w.y[i] = (float)(s->p.y[i] + s->p.center[1]);
        w.z[i] = (float)(s->p.z[i] + s->p.center[2]);
    }
    double l[3] = {p.light_dir[0], p.light_dir[1], p.light_dir[2]};
    const double ln = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
    for (int a = 0; a < 3; ++a)
        l[a] /= ln;
    int hits = 0;
    double worst = 0.0;
    for (int j = 0; j < p.height; ++j)
        for (int i = 0; i < p.width; ++i) {
            double o[3], d[3], want[4] = {0, 0, 0, 0};
            rbf_view_ray(&view, i, j, o, d);
            long hit;
            int grazing;
            const double t = brute_hit(&w, p.sphere_scale, o, d, &hit, &grazing);
            if (grazing)
                continue;
            if (hit >= 0) {
                const double R = p.sphere_scale * (w.radius ? w.radius[hit] : w.radius_const);
                const double n[3] = {(o[0] + t * d[0] - w.x[hit]) / R,
                                     (o[1] + t * d[1] - w.y[hit]) / R,
                                     (o[2] + t * d[2] - w.z[hit]) / R};
                double h[3] = {l[0] - d[0], l[1] - d[1], l[2] - d[2]};
                const double hn = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
                const double ndl = n[0] * l[0] + n[1] * l[1] + n[2] * l[2];
                const double ndh = (n[0] * h[0] + n[1] * h[1] + n[2] * h[2]) / hn;
                const uint32_t m = w.field ? w.field[hit] : 0;
                for (int ch = 0; ch < 3; ++ch)
                    want[ch] = colors[3 * m + ch] * (p.ambient + p.diffuse * fmax(ndl, 0.0)) +
                               p.specular * pow(fmax(ndh, 0.0), p.shininess);
                want[3] = 1.0;
                ++hits;
            }
            for (int ch = 0; ch < 4; ++ch) {
                const double e = fabs(px[4 * (j * p.width + i) + ch] - want[ch]);
                worst = e > worst ? e : worst;
            }
        }
    printf("  balls only: %d ball pixels, worst |rendered - classic| %.2e\n", hits, worst);
    assert_true(hits > 300 && hits < p.width * p.height - 300);
    assert_true(worst <= 1e-4);
    free(xyz);
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

/* Volume and balls of field 1 only (sphere_fields), lit and unlit, against the
 * reference: the volume ends at the balls and they show behind it. */
static void volume_and_balls_vs_reference(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    tu_cloud cloud = tu_cloud_random(600, 5, 1.0, NULL, 0.05f, 0.12f, 0.5f, 1.5f, 2);
    rbf_scene *s = tu_scene(&cloud);
    rbf_tfn_point pts[2][4];
    rbf_tfn tf[2] = {tu_tfn_ramp(pts[0], 2.5f, 3.0f), tu_tfn_ramp(pts[1], 2.5f, 3.0f)};
    pts[1][1].rgba[2] = 0.6f;
    const rbf_camera cam = test_camera();
    for (int lit = 0; lit <= 1; ++lit) {
        rbf_render_params p = rbf_render_params_default();
        p.width = p.height = 40;
        p.dt = 0.01f;
        p.sigma = 3.0f;
        p.alpha_ext = 1.0f;
        p.lighting = lit;
        p.sphere_scale = 0.6f;
        p.sphere_fields = 2u; /* field 1's particles only */
        p.isa = isa;
        rbf_framebuffer *ref = tu_reference(s, &cam, tf, 2, &p);
        rbf_framebuffer *fb = tu_render(s, &cam, tf, 2, &p, NULL);
        p.sphere_scale = 0.0f;
        rbf_framebuffer *plain = tu_render(s, &cam, tf, 2, &p, NULL);
        const tu_diff d = tu_compare(fb, ref), dv = tu_compare(fb, plain);
        printf("  volume + balls, lighting %d: vs reference rmse %.2e max %.2e; balls change "
               "the image by rmse %.3f\n", lit, d.rmse, d.max_abs, dv.rmse);
        assert_true(dv.rmse > 0.05); /* the balls show */
        assert_true(d.rmse <= 1e-5 && d.max_abs <= 2e-3);
        rbf_framebuffer_release(plain);
        rbf_framebuffer_release(fb);
        rbf_framebuffer_release(ref);
    }
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

/* Arguments: a negative or non-finite scale, a scale beyond sigma, a field
 * outside the scene, a negative colour: each refused naming the argument. */
static void bad_sphere_params(void **state)
{
    (void)state;
    rbf_scene *s = tu_one_particle();
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.0f, 1.0f);
    const rbf_camera cam = test_camera();
    rbf_framebuffer *fb = NULL;
    TU_EXPECT(rbf_framebuffer_create(8, 8, &fb), RBF_OK);
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 8;
    const float bad_scales[3] = {-1.0f, NAN, 2.5f};
    for (int k = 0; k < 3; ++k) {
        p.sphere_scale = bad_scales[k];
        TU_EXPECT(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_PARAMETER);
        assert_non_null(strstr(rbf_last_error(), "sphere_scale"));
    }
    p.sphere_scale = 1.0f;
    p.sphere_fields = 4u;
    TU_EXPECT(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "sphere_fields"));
    p.sphere_fields = 0;
    const float colors[3] = {0.5f, -0.1f, 0.5f};
    p.sphere_colors = colors;
    TU_EXPECT(rbf_render(s, &cam, &tf, 1, &p, fb, NULL), RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "sphere_colors[1]"));
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(hits_vs_brute_force),
        cmocka_unit_test(balls_only),
        cmocka_unit_test(volume_and_balls_vs_reference),
        cmocka_unit_test(bad_sphere_params),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
