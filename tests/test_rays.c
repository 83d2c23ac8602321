/* The kernels' vectorised ray set-up (simd/kernel/rays_tpl.h, through
 * rbf_backend.packet_rays) against the shared scalar one (lib/frame/rays.c,
 * rbf_ray_setup, which the reference uses): every field of every lane's ray
 * bit for bit equal, for perspective and orthographic cameras, a camera far
 * from the data (moved ray origins), one inside the volume (rays from t = 0),
 * axis-parallel rays, and an image whose edge and tile cut packets.
 * The box's pixel bound (rbf_view_box_pixels) against every ray's own box
 * test, and frames with the tiles outside it skipped (lib/render/render.c) against
 * frames that render every tile (a traced render culls none), bit for bit;
 * the same for a box behind the eye (every tile skipped), and frames with no
 * bound (the eye in the box, the box across the eye's plane). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "camera/camera.h"
#include "backend/dispatch.h"
#include "frame/frame.h"
#include "frame/rays.h"
#include "render/render_internal.h"
#include "scene/scene.h"
#include "test_util.h"

static void check_camera(const rbf_backend *b, const rbf_scene *s, const rbf_camera *cam,
                         int width, int height, float dt, const char *what)
{
    const rbf_tfn_point pts[2] = {{0.0f, {0, 0, 0, 0}}, {1.0f, {1, 1, 1, 1}}};
    const rbf_tfn tf = {pts, 2};
    rbf_render_params p = rbf_render_params_default();
    p.width = width;
    p.height = height;
    p.dt = dt;
    rbf_framebuffer *fb = NULL;
    TU_EXPECT(rbf_framebuffer_create(p.width, p.height, &fb), RBF_OK);
    rbf_frame_view fv;
    TU_EXPECT(rbf_check_render_args(s, cam, &tf, 1, &p, fb, &fv), RBF_OK);
    rbf_frame_storage fs;
    TU_EXPECT(rbf_frame_prepare(s, cam, &tf, 1, &p, &fv, fb, &fs), RBF_OK);
    const rbf_frame *f = &fs.frame;
    /* a tile cut that is not packet-aligned, as the last tile of a row */
    const int x1 = width - 3, y1 = height - 1;
    rbf_ray rays[16];
    long live = 0, lanes = 0;
    for (int gy = 0; gy < height + b->packet_h; gy += b->packet_h)
        for (int gx = 0; gx < width + b->packet_w; gx += b->packet_w) {
            b->packet_rays(f, gx, gy, x1, y1, rays);
            for (int l = 0; l < b->lanes; ++l, ++lanes) {
                const int i = gx + l % b->packet_w, j = gy + l / b->packet_w;
                rbf_ray ref;
                rbf_ray_setup(f, i, j, &ref);
                if (i >= x1 || j >= y1)
                    ref.klo = ref.khi = 0.0f;
                live += ref.klo < ref.khi;
                if (memcmp(&ref, &rays[l], sizeof ref) != 0)
                    fail_msg("%s, pixel (%d, %d): the kernel's ray differs from rbf_ray_setup's "
                             "(klo %.9g/%.9g, khi %.9g/%.9g, o.x %.9g/%.9g, base_lo.x %.9g/%.9g)",
                             what, i, j, (double)rays[l].klo, (double)ref.klo,
                             (double)rays[l].khi, (double)ref.khi, (double)rays[l].o[0],
                             (double)ref.o[0], (double)rays[l].base_lo[0], (double)ref.base_lo[0]);
            }
        }
    printf("  %-34s %ld lanes, %ld in the volume: identical\n", what, lanes, live);
    assert_true(live > 0 && live < lanes);
    rbf_frame_release(&fs);
    rbf_framebuffer_release(fb);
}

static void packet_rays_match_scalar_setup(void **state)
{
    (void)state;
    const rbf_isa isa = tu_backend_or_skip();
    const rbf_backend *b = rbf_backend_for(isa);
    tu_cloud cloud = tu_cloud_random(200, 3, 1.0, NULL, 0.04f, 0.12f, 0.5f, 1.5f, 1);
    rbf_scene *s = tu_scene(&cloud);

    rbf_camera cam = rbf_camera_default();
    cam.eye[0] = 0.3, cam.eye[1] = -0.7, cam.eye[2] = 4.0;
    cam.fovy_degrees = 50.0;
    check_camera(b, s, &cam, 67, 45, 0.013f, "perspective");

    cam.eye[0] = 2e4, cam.eye[1] = 1e4, cam.eye[2] = 3e4; /* rays start ~1e6 samples out */
    cam.fovy_degrees = 0.01;
    check_camera(b, s, &cam, 40, 40, 0.037f, "perspective, far away");

    cam.eye[0] = 0.1, cam.eye[1] = 0.2, cam.eye[2] = 0.1; /* inside: samples from t = 0 */
    cam.fovy_degrees = 90.0;
    check_camera(b, s, &cam, 33, 50, 0.02f, "perspective, inside the volume");

    cam = rbf_camera_default();
    cam.projection = RBF_ORTHOGRAPHIC;
    cam.eye[0] = 0.0, cam.eye[1] = 0.0, cam.eye[2] = 5.0; /* d = (0, 0, -1): flat x, y slabs */
    cam.height = 3.0;
    check_camera(b, s, &cam, 51, 38, 0.05f, "orthographic, axis-parallel");

    cam.eye[0] = -3.0, cam.eye[1] = 2.0, cam.eye[2] = 1.5;
    cam.height = 2.2;
    check_camera(b, s, &cam, 29, 64, 0.008f, "orthographic, oblique");

    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

/* The sigma-grown box of the scene, in world coordinates, as the frame has it. */
static void grown_box(const rbf_scene *s, double lo[3], double hi[3])
{
    const rbf_particles *q = &s->p;
    for (int a = 0; a < 3; ++a) {
        lo[a] = q->center[a] + q->lo[a] - 2.0 * q->max_radius;
        hi[a] = q->center[a] + q->hi[a] + 2.0 * q->max_radius;
    }
}

/* rbf_view_box_pixels' answer for the scene's box must be `expect`, and is
 * checked against every ray's own box test:
 * - RBF_BOX_IN_RECT: every pixel whose ray meets the box has its centre inside
 *   the bound, and the bound is not the whole image (so tiles do get skipped);
 * - RBF_BOX_UNSEEN: no ray meets the box, and the rect holds no pixel;
 * - RBF_BOX_UNBOUNDED: the answer alone.
 * Returns the rays that meet the box. */
static long check_box_view(const rbf_scene *s, const rbf_camera *cam, int width, int height,
                           rbf_box_view expect, const char *what)
{
    rbf_view view;
    TU_EXPECT(rbf_view_setup(cam, width, height, &view), RBF_OK);
    double lo[3], hi[3], rect[4];
    grown_box(s, lo, hi);
    assert_int_equal(rbf_view_box_pixels(&view, width, height, lo, hi, rect), expect);
    long hits = 0;
    double worst = 0.0; /* pixels outside the bound, of rays that meet the box */
    for (int j = 0; j < height; ++j)
        for (int i = 0; i < width; ++i) {
            double o[3], d[3], te, tx;
            rbf_view_ray(&view, i, j, o, d);
            if (!rbf_ray_box(o, d, lo, hi, &te, &tx))
                continue;
            ++hits;
            if (expect != RBF_BOX_IN_RECT)
                continue;
            const double x = i + 0.5, y = j + 0.5;
            const double out = fmax(fmax(rect[0] - x, x - rect[1]), fmax(rect[2] - y, y - rect[3]));
            worst = out > worst ? out : worst;
        }
    if (expect == RBF_BOX_IN_RECT) {
        printf("  %-34s bound [%.1f, %.1f] x [%.1f, %.1f], %ld rays meet the box, worst %.2e px out\n",
               what, rect[0], rect[1], rect[2], rect[3], hits, worst);
        assert_true(hits > 0 && worst < 1e-6);
        assert_true(rect[1] - rect[0] < 0.8 * width || rect[3] - rect[2] < 0.8 * height);
    } else {
        printf("  %-34s %s, %ld rays meet the box\n", what,
               expect == RBF_BOX_UNSEEN ? "unseen" : "no bound", hits);
    }
    if (expect == RBF_BOX_UNSEEN) {
        assert_int_equal(hits, 0);
        assert_true(rect[0] > rect[1] && rect[2] > rect[3]);
    }
    return hits;
}

/* An observer that records nothing: a traced frame renders every tile. */
static void observe_pass(void *user, int kw, int K, int lanes, const rbf_ray *rays,
                         const int *active)
{
    (void)user, (void)kw, (void)K, (void)lanes, (void)rays, (void)active;
}

/* Renders with the cull and traced (no tile skipped), with opaque spheres of
 * sphere_scale radii (0: none); asserts the images bit-identical and
 * min_covered <= covered pixels <= max_covered. */
static void check_culled_frame(const rbf_scene *s, const rbf_camera *cam, int width, int height,
                               int tile, float sphere_scale, long min_covered, long max_covered,
                               const char *what)
{
    const rbf_isa isa = tu_backend_or_skip();
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 2.0f, 4.0f);
    rbf_render_params p = rbf_render_params_default();
    p.width = width;
    p.height = height;
    p.tile_size = tile;
    p.dt = 0.03f;
    p.isa = isa;
    p.sphere_scale = sphere_scale;
    rbf_framebuffer *culled = NULL, *full = NULL;
    TU_EXPECT(rbf_framebuffer_create(width, height, &culled), RBF_OK);
    TU_EXPECT(rbf_framebuffer_create(width, height, &full), RBF_OK);
    TU_EXPECT(rbf_render(s, cam, &tf, 1, &p, culled, NULL), RBF_OK);
    const rbf_trace trace = {NULL, observe_pass, NULL, NULL};
    TU_EXPECT(rbf_render_traced(s, cam, &tf, 1, &p, full, NULL, &trace), RBF_OK);
    const float *a = rbf_framebuffer_pixels(culled), *b = rbf_framebuffer_pixels(full);
    long covered = 0;
    for (long k = 0; k < 4L * width * height; k += 4)
        covered += b[k + 3] > 0.0f;
    printf("  %-34s %ld of %d pixels covered: identical\n", what, covered, width * height);
    assert_true(covered >= min_covered && covered <= max_covered);
    assert_memory_equal(a, b, 4 * sizeof(float) * (size_t)width * (size_t)height);
    rbf_framebuffer_release(culled);
    rbf_framebuffer_release(full);
}

static void tiles_outside_the_box_are_skipped_exactly(void **state)
{
    (void)state;
    const double off[3] = {0.9, -0.6, 0.2};
    tu_cloud cloud = tu_cloud_random(300, 5, 0.4, off, 0.03f, 0.09f, 0.5f, 1.5f, 1);
    rbf_scene *s = tu_scene(&cloud);
    rbf_camera cam = rbf_camera_default();
    cam.eye[0] = 0.2, cam.eye[1] = 0.1, cam.eye[2] = 4.0;
    cam.fovy_degrees = 60.0;
    const long half = 97 * 80 / 2;
    check_box_view(s, &cam, 97, 80, RBF_BOX_IN_RECT, "perspective, bound");
    check_culled_frame(s, &cam, 97, 80, 8, 0.0f, 1, half, "perspective, tiles of 8");
    check_culled_frame(s, &cam, 97, 80, 13, 0.0f, 1, half, "perspective, tiles of 13");
    cam.projection = RBF_ORTHOGRAPHIC;
    cam.height = 4.0;
    cam.eye[0] = -2.0, cam.eye[1] = 3.0, cam.eye[2] = 2.5;
    check_box_view(s, &cam, 70, 90, RBF_BOX_IN_RECT, "orthographic, bound");
    check_culled_frame(s, &cam, 70, 90, 8, 0.0f, 1, 70 * 90 / 2, "orthographic, tiles of 8");
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

static void set_camera(rbf_camera *cam, double ex, double ey, double ez, double lx, double ly,
                       double lz, double fovy)
{
    *cam = rbf_camera_default();
    cam->eye[0] = ex, cam->eye[1] = ey, cam->eye[2] = ez;
    cam->look_at[0] = lx, cam->look_at[1] = ly, cam->look_at[2] = lz;
    cam->fovy_degrees = fovy;
}

/* A box behind the eye or beside the view: no ray sees it and every tile is
 * skipped; the frames are the traced (unskipped) ones bit for bit, with and
 * without spheres. A box the view cannot bound (the eye inside it, the box
 * across the eye's plane and in view, its face on that plane) skips nothing. */
static void tiles_of_a_box_behind_the_eye_are_skipped_exactly(void **state)
{
    (void)state;
    const double off[3] = {0.9, -0.6, 0.2};
    tu_cloud cloud = tu_cloud_random(300, 5, 0.4, off, 0.03f, 0.09f, 0.5f, 1.5f, 1);
    rbf_scene *s = tu_scene(&cloud);
    double lo[3], hi[3];
    grown_box(s, lo, hi);
    const long all = 97L * 80;
    rbf_camera cam;

    /* the box wholly behind the eye, the camera looking away from it */
    set_camera(&cam, 0.9, -0.6, 2.0, 0.9, -0.6, 5.0, 60.0);
    check_box_view(s, &cam, 97, 80, RBF_BOX_UNSEEN, "behind, looking away (+z)");
    check_culled_frame(s, &cam, 97, 80, 8, 0.0f, 0, 0, "behind, frame");
    check_culled_frame(s, &cam, 97, 80, 13, 1.0f, 0, 0, "behind, frame with spheres");
    set_camera(&cam, 3.0, 2.0, 1.0, 5.1, 4.6, 1.8, 90.0); /* away from the box, obliquely */
    check_box_view(s, &cam, 97, 80, RBF_BOX_UNSEEN, "behind, oblique");
    check_culled_frame(s, &cam, 97, 80, 8, 0.0f, 0, 0, "behind, oblique, frame");
    /* just behind: the eye 0.05 (2% of the box's size seen from it) in front of
     * the box's face, a 150-degree view whose edge rays pass the face at 10
     * degrees; the largest spheres (sphere_scale = sigma) reach the face */
    set_camera(&cam, 0.9, -0.6, hi[2] + 0.05, 0.9, -0.6, 5.0, 150.0);
    check_box_view(s, &cam, 97, 80, RBF_BOX_UNSEEN, "just behind, wide");
    check_culled_frame(s, &cam, 97, 80, 8, 2.0f, 0, 0, "just behind, wide, spheres");
    /* within the margin (0.2%): no bound */
    set_camera(&cam, 0.9, -0.6, hi[2] + 0.005, 0.9, -0.6, 5.0, 150.0);
    check_box_view(s, &cam, 97, 80, RBF_BOX_UNBOUNDED, "within the margin");
    check_culled_frame(s, &cam, 97, 80, 8, 2.0f, 0, 0, "within the margin, spheres");
    /* far behind: rays' origins moved far from the eye (rbf_frame_sample_base) */
    set_camera(&cam, 0.9, -0.6, 3e3, 0.9, -0.6, 5e3, 60.0);
    check_box_view(s, &cam, 97, 80, RBF_BOX_UNSEEN, "far behind");
    check_culled_frame(s, &cam, 97, 80, 8, 1.0f, 0, 0, "far behind, spheres");

    /* beside the view, across the eye's plane: outside the view's bottom side
     * (at 55 degrees below the axis; a 40- and a 100-degree view), its left
     * side (75 degrees off the axis) */
    set_camera(&cam, 0.9, 0.8, 0.2, 2.0, 0.8, 0.2, 40.0);
    check_box_view(s, &cam, 97, 80, RBF_BOX_UNSEEN, "beside, below the view");
    check_culled_frame(s, &cam, 97, 80, 8, 2.0f, 0, 0, "beside, below, spheres");
    cam.fovy_degrees = 100.0;
    check_box_view(s, &cam, 97, 80, RBF_BOX_UNSEEN, "beside, just below the view");
    check_culled_frame(s, &cam, 97, 80, 13, 2.0f, 0, 0, "beside, just below, spheres");
    set_camera(&cam, 0.9, -0.6, 3.0, 3.0, -0.6, 3.0, 60.0);
    check_box_view(s, &cam, 97, 80, RBF_BOX_UNSEEN, "beside, left of the view");
    check_culled_frame(s, &cam, 97, 80, 8, 0.0f, 0, 0, "beside, left, frame");
    /* a box in front of the eye and off the image: unseen too */
    set_camera(&cam, 0.9, -0.6, 4.0, 0.9, 3.0, 3.0, 30.0);
    check_box_view(s, &cam, 97, 80, RBF_BOX_UNSEEN, "in front, off the image");
    check_culled_frame(s, &cam, 97, 80, 8, 1.0f, 0, 0, "in front, off the image, spheres");

    /* no bound: the box's face on the eye's plane (rays at t = 0 touch it) */
    set_camera(&cam, 0.9, -0.6, hi[2], 0.9, -0.6, 5.0, 150.0);
    check_box_view(s, &cam, 97, 80, RBF_BOX_UNBOUNDED, "face on the eye's plane");
    check_culled_frame(s, &cam, 97, 80, 8, 1.0f, 0, 0, "face on the eye's plane, frame");
    /* the eye inside the box */
    set_camera(&cam, 0.9, -0.6, 0.2, 2.0, -0.3, 0.1, 70.0);
    assert_true(check_box_view(s, &cam, 97, 80, RBF_BOX_UNBOUNDED, "eye inside") ==
                all);
    check_culled_frame(s, &cam, 97, 80, 8, 0.0f, 1, all, "eye inside, frame");
    check_culled_frame(s, &cam, 97, 80, 13, 1.0f, 1, all, "eye inside, frame with spheres");
    /* the box across the eye's plane, the eye outside it, looking along it */
    set_camera(&cam, 0.9, 0.5, 0.2, 2.0, 0.3, 0.2, 90.0);
    assert_true(check_box_view(s, &cam, 97, 80, RBF_BOX_UNBOUNDED, "across") > 0);
    check_culled_frame(s, &cam, 97, 80, 8, 0.0f, 1, all, "across the eye's plane, frame");
    check_culled_frame(s, &cam, 97, 80, 13, 1.0f, 1, all, "across, frame with spheres");
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

/* Random cameras around the box (eyes within 3 of it, any direction, 10 to
 * 170 degrees): whenever the answer is RBF_BOX_UNSEEN, no ray meets the box;
 * whenever it is RBF_BOX_IN_RECT, every ray that meets it is in the rect. */
static void random_views_agree_with_every_ray(void **state)
{
    (void)state;
    const double lo[3] = {0.32, -1.18, -0.38}, hi[3] = {1.48, -0.02, 0.78};
    uint64_t seed = 11;
    int unseen = 0, in_rect = 0, unbounded = 0;
    for (int k = 0; k < 400; ++k) {
        rbf_camera cam = rbf_camera_default();
        for (int a = 0; a < 3; ++a) {
            cam.eye[a] = lo[a] - 3.0 + (hi[a] - lo[a] + 6.0) * tu_rand(&seed);
            cam.look_at[a] = cam.eye[a] + 2.0 * tu_rand(&seed) - 1.0;
        }
        cam.fovy_degrees = 10.0 + 160.0 * tu_rand(&seed);
        const int width = 31 + (int)(40.0 * tu_rand(&seed)), height = 23 + (k % 17);
        rbf_view view;
        if (rbf_view_setup(&cam, width, height, &view) != RBF_OK)
            continue;
        double rect[4];
        const rbf_box_view bv = rbf_view_box_pixels(&view, width, height, lo, hi, rect);
        unseen += bv == RBF_BOX_UNSEEN, in_rect += bv == RBF_BOX_IN_RECT;
        unbounded += bv == RBF_BOX_UNBOUNDED;
        for (int j = 0; j < height; ++j)
            for (int i = 0; i < width; ++i) {
                double o[3], d[3], te, tx;
                rbf_view_ray(&view, i, j, o, d);
                if (!rbf_ray_box(o, d, lo, hi, &te, &tx) || bv == RBF_BOX_UNBOUNDED)
                    continue;
                const double x = i + 0.5, y = j + 0.5;
                if (bv == RBF_BOX_UNSEEN || x < rect[0] - 1e-6 || x > rect[1] + 1e-6 ||
                    y < rect[2] - 1e-6 || y > rect[3] + 1e-6)
                    fail_msg("camera %d, pixel (%d, %d): its ray meets the box, answer %d", k, i,
                             j, (int)bv);
            }
    }
    printf("  400 random views: %d unseen, %d in a rect, %d unbounded; every ray agrees\n",
           unseen, in_rect, unbounded);
    assert_true(unseen > 50 && in_rect > 20 && unbounded > 20);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(packet_rays_match_scalar_setup),
        cmocka_unit_test(tiles_outside_the_box_are_skipped_exactly),
        cmocka_unit_test(tiles_of_a_box_behind_the_eye_are_skipped_exactly),
        cmocka_unit_test(random_views_agree_with_every_ray),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
