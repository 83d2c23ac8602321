/* Data-parallel rendering in one process ("virtual ranks"), on the backend
 * under test (RBFVOL_ISA): a scene split into B k-d bricks, each brick's
 * owned particles and ghosts rendered with rbf_render_brick, the shares
 * composited in rbf_kdtree_visibility_order with rbf_composite_over, against
 * rbf_render of the whole scene: max abs <= 1e-5 at alpha_ext = 1 for every
 * case of docs/distributed.md, within 1 - alpha_ext + 1e-5 below it. The
 * seam test holds the pixels whose rays cross a split plane to the same
 * bound as the others, with samples and rays placed exactly on the planes.
 * Projection mode: the sum of the bricks' owned-particle projections. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "frame/framebuffer.h"
#include "test_util.h"

#define EXACT 1e-5

/* A scene's particles, world positions as floats. */
typedef struct cloud {
    size_t n;
    float *xyz, *radii, *values, *attr;
    uint32_t *fields;
    uint32_t num_fields;
    float radius;
} cloud;

static cloud from_tu(tu_cloud *t)
{
    cloud c = {t->n, t->xyz, t->radii, t->values, NULL, t->fields, t->num_fields, t->radius_const};
    return c;
}

/* The particles idx[0..m) of c as a committed scene. */
static rbf_scene *subset_scene(const cloud *c, const size_t *idx, size_t m)
{
    float *xyz = malloc(3 * m * sizeof *xyz), *r = malloc(m * sizeof *r), *v = malloc(m * sizeof *v);
    float *at = malloc(m * sizeof *at);
    uint32_t *f = malloc(m * sizeof *f);
    assert_true(xyz && r && v && at && f);
    for (size_t k = 0; k < m; ++k) {
        const size_t i = idx[k];
        memcpy(xyz + 3 * k, c->xyz + 3 * i, 3 * sizeof *xyz);
        r[k] = c->radii ? c->radii[i] : c->radius;
        v[k] = c->values[i];
        at[k] = c->attr ? c->attr[i] : 0.0f;
        f[k] = c->fields ? c->fields[i] : 0;
    }
    rbf_scene *s = NULL;
    TU_EXPECT(rbf_scene_create(&s), RBF_OK);
    TU_EXPECT(rbf_scene_set_positions(s, xyz, m), RBF_OK);
    TU_EXPECT(rbf_scene_set_radii(s, r, m), RBF_OK);
    TU_EXPECT(rbf_scene_set_values(s, v, m), RBF_OK);
    if (c->num_fields > 1)
        TU_EXPECT(rbf_scene_set_fields(s, f, m, c->num_fields), RBF_OK);
    if (c->attr)
        TU_EXPECT(rbf_scene_set_attribute(s, at, m), RBF_OK);
    TU_EXPECT(rbf_scene_commit(s), RBF_OK);
    free(xyz), free(r), free(v), free(at), free(f);
    return s;
}

static rbf_scene *whole_scene(const cloud *c)
{
    size_t *idx = malloc(c->n * sizeof *idx);
    for (size_t i = 0; i < c->n; ++i)
        idx[i] = i;
    rbf_scene *s = subset_scene(c, idx, c->n);
    free(idx);
    return s;
}

static double *positions_d(const cloud *c)
{
    double *x = malloc(3 * c->n * sizeof *x);
    for (size_t i = 0; i < 3 * c->n; ++i)
        x[i] = c->xyz[i];
    return x;
}

/* The composited bricks of `tree` (whose bounds hold the whole scene's
 * extent) into a new framebuffer. *empty counts the bricks with no particle
 * (skipped: their share is transparent). */
static rbf_framebuffer *render_bricks(const cloud *c, const rbf_kdtree *tree, const rbf_camera *cam,
                                      const rbf_tfn *tfns, const rbf_render_params *p, int *empty)
{
    const int B = rbf_kdtree_num_bricks(tree);
    rbf_scene **scenes = calloc((size_t)B, sizeof *scenes);
    rbf_box *boxes = malloc((size_t)B * sizeof *boxes), extent;
    size_t *idx = malloc(c->n * sizeof *idx);
    int have_extent = 0;
    *empty = 0;
    for (int b = 0; b < B; ++b) {
        TU_EXPECT(rbf_kdtree_brick(tree, b, &boxes[b]), RBF_OK);
        size_t m = 0; /* owned and ghosts: every support that reaches the brick */
        for (size_t i = 0; i < c->n; ++i) {
            const double x[3] = {c->xyz[3 * i], c->xyz[3 * i + 1], c->xyz[3 * i + 2]};
            const double r = c->radii ? c->radii[i] : c->radius;
            if (rbf_brick_reaches(&boxes[b], x, (double)p->sigma * r))
                idx[m++] = i;
        }
        if (!m) {
            ++*empty;
            continue;
        }
        scenes[b] = subset_scene(c, idx, m);
        rbf_box e;
        TU_EXPECT(rbf_scene_extent(scenes[b], p->sigma, &e), RBF_OK);
        for (int a = 0; a < 3; ++a) { /* the union of the bricks' extents */
            extent.lo[a] = have_extent ? fmin(extent.lo[a], e.lo[a]) : e.lo[a];
            extent.hi[a] = have_extent ? fmax(extent.hi[a], e.hi[a]) : e.hi[a];
        }
        have_extent = 1;
    }
    int *order = malloc((size_t)B * sizeof *order);
    TU_EXPECT(rbf_kdtree_visibility_order(tree, cam, order), RBF_OK);
    rbf_framebuffer *acc = NULL, *share = NULL;
    TU_EXPECT(rbf_framebuffer_create(p->width, p->height, &acc), RBF_OK);
    TU_EXPECT(rbf_framebuffer_create(p->width, p->height, &share), RBF_OK);
    const size_t px = (size_t)p->width * p->height;
    for (int k = B - 1; k >= 0; --k) { /* back to front: acc = share over acc */
        const int b = order[k];
        if (!scenes[b])
            continue;
        TU_EXPECT(rbf_render_brick(scenes[b], &boxes[b], &extent, cam, tfns,
                                   (int)c->num_fields, p, share, NULL),
                  RBF_OK);
        rbf_composite_over(share->rgba, acc->rgba, px);
        rbf_scene_release(scenes[b]);
    }
    rbf_framebuffer_release(share);
    free(order), free(idx), free(boxes), free(scenes);
    return acc;
}

static double max_abs(const rbf_framebuffer *a, const rbf_framebuffer *b)
{
    double m = 0.0;
    for (size_t i = 0; i < 4 * (size_t)a->width * a->height; ++i)
        m = fmax(m, fabs((double)a->rgba[i] - b->rgba[i]));
    return m;
}

/* rbf_render of the whole scene against the bricks of an ORB into B bricks
 * (B = 1, 2, 3, 4, 5, 8) over the whole scene's extent; returns the largest
 * difference. eye_on_plane: the eye is moved onto one of each tree's split
 * planes first. */
static double against_whole(const cloud *c, rbf_camera cam, const rbf_tfn *tfns,
                            const rbf_render_params *p, int eye_on_plane, const char *name)
{
    static const int counts[] = {1, 2, 3, 4, 5, 8};
    rbf_scene *whole = whole_scene(c);
    rbf_box bounds;
    TU_EXPECT(rbf_scene_extent(whole, p->sigma, &bounds), RBF_OK);
    double *x = positions_d(c), worst = 0.0;
    for (size_t t = 0; t < sizeof counts / sizeof *counts; ++t) {
        rbf_kdtree *tree = NULL;
        TU_EXPECT(rbf_kdtree_build(x, NULL, c->n, counts[t], &bounds, &tree), RBF_OK);
        if (eye_on_plane && counts[t] > 1) { /* a face of brick 0 inside the bounds is a split plane */
            rbf_box b0;
            TU_EXPECT(rbf_kdtree_brick(tree, 0, &b0), RBF_OK);
            int a = 0;
            while (a < 3 && b0.hi[a] == bounds.hi[a])
                ++a;
            assert_true(a < 3);
            cam.eye[a] = b0.hi[a];
        }
        rbf_framebuffer *ref = tu_render(whole, &cam, tfns, (int)c->num_fields, p, NULL);
        int empty;
        rbf_framebuffer *img = render_bricks(c, tree, &cam, tfns, p, &empty);
        const double d = max_abs(ref, img);
        printf("  %-22s B = %d: max |bricks - whole| = %.3g\n", name, counts[t], d);
        worst = fmax(worst, d);
        rbf_framebuffer_release(ref);
        rbf_framebuffer_release(img);
        rbf_kdtree_release(tree);
    }
    free(x);
    rbf_scene_release(whole);
    return worst;
}

/* The common scene: 600 particles in [-1, 1]^3 with radii in [0.08, 0.2]. */
typedef struct fixture {
    tu_cloud t;
    cloud c;
    rbf_tfn_point pts[4][4];
    rbf_tfn tfns[4];
    rbf_camera cam;
    rbf_render_params p;
} fixture;

static void fixture_init(fixture *fx, uint32_t num_fields, int per_radius)
{
    fx->t = tu_cloud_random(600, 11, 1.0, NULL, 0.08f, per_radius ? 0.2f : 0.08f, 0.5f, 1.5f,
                            num_fields);
    fx->c = from_tu(&fx->t);
    for (uint32_t m = 0; m < 4; ++m)
        fx->tfns[m] = tu_tfn_ramp(fx->pts[m], 2.0f, 4.0f + (float)m);
    const double centre[3] = {0, 0, 0};
    fx->cam = tu_camera_close(centre, 0);
    fx->p = tu_params_close(0.08f);
    fx->p.width = 64;
    fx->p.height = 56;
    fx->p.count_work = 0;
    /* continuous: a truncated Gaussian jumps at sigma r, and positions
     * relative to each brick's centre round differently (docs/distributed.md) */
    fx->p.kernel = RBF_KERNEL_SMOOTH;
}

static void fixture_free(fixture *fx) { tu_cloud_free(&fx->t); }

static void eye_outside(void **state)
{
    (void)state;
    fixture fx;
    fixture_init(&fx, 1, 1);
    assert_true(against_whole(&fx.c, fx.cam, fx.tfns, &fx.p, 0, "eye outside") <= EXACT);
    fixture_free(&fx);
}

static void eye_inside_a_brick(void **state)
{
    (void)state;
    fixture fx;
    fixture_init(&fx, 1, 1);
    const double eye[3] = {0.23, -0.17, 0.31}, at[3] = {-0.5, 0.2, -1.0};
    memcpy(fx.cam.eye, eye, sizeof eye);
    memcpy(fx.cam.look_at, at, sizeof at);
    fx.cam.fovy_degrees = 70.0;
    assert_true(against_whole(&fx.c, fx.cam, fx.tfns, &fx.p, 0, "eye inside") <= EXACT);
    fixture_free(&fx);
}

static void eye_on_a_split_plane(void **state)
{
    (void)state;
    fixture fx;
    fixture_init(&fx, 1, 1);
    const double eye[3] = {0.1, 0.05, 0.2}, at[3] = {0.4, -0.3, -1.0};
    memcpy(fx.cam.eye, eye, sizeof eye);
    memcpy(fx.cam.look_at, at, sizeof at);
    fx.cam.fovy_degrees = 80.0;
    assert_true(against_whole(&fx.c, fx.cam, fx.tfns, &fx.p, 1, "eye on a plane") <= EXACT);
    fixture_free(&fx);
}

static void orthographic(void **state)
{
    (void)state;
    fixture fx;
    fixture_init(&fx, 1, 1);
    const double centre[3] = {0, 0, 0};
    fx.cam = tu_camera_close(centre, 1);
    assert_true(against_whole(&fx.c, fx.cam, fx.tfns, &fx.p, 0, "orthographic") <= EXACT);
    fixture_free(&fx);
}

static void one_radius_gaussian(void **state)
{
    (void)state;
    fixture fx;
    fixture_init(&fx, 1, 0);
    /* the Gaussian's jump e^(-sigma^2/2) at sigma = 5 is 3.7e-6, below the bound */
    fx.p.kernel = RBF_KERNEL_GAUSSIAN;
    fx.p.sigma = 5.0f;
    assert_true(against_whole(&fx.c, fx.cam, fx.tfns, &fx.p, 0, "one radius, Gaussian") <= EXACT);
    fixture_free(&fx);
}

static void lit_attribute_fields(void **state)
{
    (void)state;
    fixture fx;
    fixture_init(&fx, 3, 1);
    float *attr = malloc(fx.c.n * sizeof *attr);
    for (size_t i = 0; i < fx.c.n; ++i)
        attr[i] = fx.c.xyz[3 * i] + 0.5f * fx.c.xyz[3 * i + 2];
    fx.p.lighting = 1;
    double d = against_whole(&fx.c, fx.cam, fx.tfns, &fx.p, 0, "lit, 3 fields");
    rbf_tfn_point map_pts[4];
    const rbf_tfn map = tu_tfn_ramp(map_pts, 1.0f, 1.0f);
    fx.c.attr = attr;
    fx.p.lighting = 0;
    fx.p.attribute_colormap = &map;
    d = fmax(d, against_whole(&fx.c, fx.cam, fx.tfns, &fx.p, 0, "attribute, 3 fields"));
    assert_true(d <= EXACT);
    free(attr);
    fixture_free(&fx);
}

/* Balls: a ghost's ball is drawn only by the brick that holds its hit. Flat
 * balls (ambient only) to the exact bound; shaded balls within 1e-4: their
 * normal, (hit - centre) / R, takes float rounding of the hit point, relative
 * to each brick's scene centre, divided by R (measured 1.4e-5). */
static void opaque_balls(void **state)
{
    (void)state;
    fixture fx;
    fixture_init(&fx, 2, 1);
    fx.p.sphere_scale = 0.5f;
    fx.p.sphere_fields = 1; /* field 0's particles are balls, field 1 stays volume */
    assert_true(against_whole(&fx.c, fx.cam, fx.tfns, &fx.p, 0, "shaded balls") <= 1e-4);
    fx.p.specular = 0.0f, fx.p.diffuse = 0.0f, fx.p.ambient = 1.0f;
    assert_true(against_whole(&fx.c, fx.cam, fx.tfns, &fx.p, 0, "flat balls") <= EXACT);
    fixture_free(&fx);
}

/* Early termination is local to a brick: a brick behind an opaque one still
 * integrates, and each brick stops at its own alpha_ext. */
static void early_termination_bound(void **state)
{
    (void)state;
    fixture fx;
    fixture_init(&fx, 1, 1);
    fx.p.alpha_ext = 0.99f;
    const double d = against_whole(&fx.c, fx.cam, fx.tfns, &fx.p, 0, "alpha_ext 0.99");
    assert_true(d <= 1.0 - 0.99 + EXACT);
    fixture_free(&fx);
}

/* 2 x 2 x 2 bricks cut at x, y, z = 0, particles exactly on the planes and
 * one at the corner whose support spans all eight; a ninth, empty brick
 * beyond the data (no particle reaches it: it is skipped). */
static void planes_corner_and_empty_brick(void **state)
{
    (void)state;
    fixture fx;
    fixture_init(&fx, 1, 1);
    for (size_t i = 0; i < 60; ++i) /* on the planes */
        fx.c.xyz[3 * i + i % 3] = 0.0f;
    for (size_t i = 60; i < 64; ++i) { /* at the corner, large */
        fx.c.xyz[3 * i] = fx.c.xyz[3 * i + 1] = fx.c.xyz[3 * i + 2] = 0.0f;
        fx.c.radii[i] = 0.2f;
    }
    rbf_scene *whole = whole_scene(&fx.c);
    rbf_box e;
    TU_EXPECT(rbf_scene_extent(whole, fx.p.sigma, &e), RBF_OK);
    rbf_box boxes[9];
    const double far = e.hi[0] + 1.0;
    for (int b = 0; b < 8; ++b)
        for (int a = 0; a < 3; ++a) {
            boxes[b].lo[a] = (b >> a) & 1 ? 0.0 : e.lo[a];
            boxes[b].hi[a] = (b >> a) & 1 ? e.hi[a] : 0.0;
        }
    boxes[8] = (rbf_box){{e.hi[0], e.lo[1], e.lo[2]}, {far, e.hi[1], e.hi[2]}};
    rbf_kdtree *tree = NULL;
    TU_EXPECT(rbf_kdtree_from_boxes(boxes, 9, &tree), RBF_OK);
    size_t spanning = 0; /* the corner particles reach every brick but the empty one */
    for (int b = 0; b < 8; ++b)
        spanning += rbf_brick_reaches(&boxes[b], (double[3]){0, 0, 0}, 0.2 * fx.p.sigma);
    assert_int_equal(spanning, 8);
    rbf_camera cams[2] = {fx.cam, fx.cam};
    cams[1].projection = RBF_ORTHOGRAPHIC;
    for (int k = 0; k < 2; ++k) {
        rbf_framebuffer *ref = tu_render(whole, &cams[k], fx.tfns, 1, &fx.p, NULL);
        int empty;
        rbf_framebuffer *img = render_bricks(&fx.c, tree, &cams[k], fx.tfns, &fx.p, &empty);
        const double d = max_abs(ref, img);
        printf("  planes and corner (%s): 9 bricks, %d empty: max %.3g\n",
               k ? "orthographic" : "perspective", empty, d);
        assert_int_equal(empty, 1);
        assert_true(d <= EXACT);
        rbf_framebuffer_release(ref);
        rbf_framebuffer_release(img);
    }
    rbf_kdtree_release(tree);
    rbf_scene_release(whole);
    fixture_free(&fx);
}

/* A constant slab (a lattice of equal particles, |z| <= 0.5) seen straight
 * down z by an orthographic camera, cut by planes that samples and rays lie
 * exactly on: z planes at sample positions t_k, x and y planes through pixel
 * centres. Double-counted or missed samples would show on the pixels whose
 * rays cross a plane (or run in one); they must match as well as the rest. */
static void seam(void **state)
{
    (void)state;
    const int side = 21, layers = 9;
    const float h = 0.1f;
    cloud c = {0};
    c.n = (size_t)side * side * layers;
    c.xyz = malloc(3 * c.n * sizeof *c.xyz);
    c.values = malloc(c.n * sizeof *c.values);
    c.num_fields = 1;
    c.radius = 0.125f;
    size_t n = 0;
    for (int k = 0; k < layers; ++k)
        for (int j = 0; j < side; ++j)
            for (int i = 0; i < side; ++i, ++n) {
                c.xyz[3 * n] = (i - side / 2) * h;
                c.xyz[3 * n + 1] = (j - side / 2) * h;
                c.xyz[3 * n + 2] = (k - layers / 2) * h;
                c.values[n] = 1.0f;
            }
    rbf_tfn_point pts[4];
    const rbf_tfn tfn = tu_tfn_ramp(pts, 4.0f, 2.0f);
    rbf_render_params p = tu_params_close(0.125f);
    p.width = p.height = 64;
    p.count_work = 0;
    p.kernel = RBF_KERNEL_SMOOTH;
    p.dt = 1.0f / 64.0f;
    rbf_camera cam = rbf_camera_default(); /* eye at z = 4 looking down: t = 4 - z */
    cam.projection = RBF_ORTHOGRAPHIC;
    cam.eye[0] = cam.eye[1] = 0.0, cam.eye[2] = 4.0;
    cam.height = 2.0; /* pixel centres at x = -1 + (i + 1/2) / 32 */
    rbf_scene *whole = whole_scene(&c);
    rbf_box e;
    TU_EXPECT(rbf_scene_extent(whole, p.sigma, &e), RBF_OK);
    /* planes: z at t = (k + 1/2) dt, x and y through pixel centres */
    const double zs[2] = {4.0 - 250.5 / 64.0, 4.0 - 262.5 / 64.0};
    const double xs = -1.0 + 20.5 / 32.0, ys = -1.0 + 40.5 / 32.0;
    rbf_box boxes[12];
    int B = 0;
    for (int kz = 0; kz < 3; ++kz)
        for (int ky = 0; ky < 2; ++ky)
            for (int kx = 0; kx < 2; ++kx, ++B) {
                rbf_box *b = &boxes[B];
                b->lo[0] = kx ? xs : e.lo[0], b->hi[0] = kx ? e.hi[0] : xs;
                b->lo[1] = ky ? ys : e.lo[1], b->hi[1] = ky ? e.hi[1] : ys;
                b->lo[2] = kz == 0 ? e.lo[2] : zs[2 - kz];
                b->hi[2] = kz == 2 ? e.hi[2] : zs[1 - kz];
            }
    rbf_kdtree *tree = NULL;
    TU_EXPECT(rbf_kdtree_from_boxes(boxes, B, &tree), RBF_OK);
    rbf_framebuffer *ref = tu_render(whole, &cam, &tfn, 1, &p, NULL);
    int empty;
    rbf_framebuffer *img = render_bricks(&c, tree, &cam, &tfn, &p, &empty);
    double on = 0.0, off = 0.0, alpha = 0.0;
    for (int j = 0; j < p.height; ++j)
        for (int i = 0; i < p.width; ++i) {
            /* every ray crosses the z planes; these also run in an x or y plane or next to it */
            const int near_xy = i == 20 || i == 21 || j == 22 || j == 23;
            const size_t q = 4 * ((size_t)j * p.width + i);
            double d = 0.0;
            for (int ch = 0; ch < 4; ++ch)
                d = fmax(d, fabs((double)ref->rgba[q + ch] - img->rgba[q + ch]));
            *(near_xy ? &on : &off) = fmax(near_xy ? on : off, d);
            alpha = fmax(alpha, ref->rgba[q + 3]);
        }
    printf("  seam: max difference on the planes' pixels %.3g, elsewhere %.3g (alpha %.3f)\n",
           on, off, alpha);
    assert_true(alpha > 0.5); /* the slab is there */
    assert_true(on <= EXACT);
    assert_true(off <= EXACT);
    rbf_framebuffer_release(ref);
    rbf_framebuffer_release(img);
    rbf_kdtree_release(tree);
    rbf_scene_release(whole);
    free(c.xyz), free(c.values);
}

/* Projection mode sums per particle: the bricks' projections of their owned
 * particles (no ghosts) add up to the whole scene's. */
static void projection_sum(void **state)
{
    (void)state;
    fixture fx;
    fixture_init(&fx, 2, 1);
    rbf_scene *whole = whole_scene(&fx.c);
    rbf_box bounds;
    TU_EXPECT(rbf_scene_extent(whole, fx.p.sigma, &bounds), RBF_OK);
    const size_t px = (size_t)fx.p.width * fx.p.height, nv = 2 * px;
    float *ref = malloc(nv * sizeof *ref), *part = malloc(nv * sizeof *part);
    double *sum = calloc(nv, sizeof *sum), peak = 0.0, d = 0.0;
    TU_EXPECT(rbf_render_projection(whole, &fx.cam, &fx.p, ref, NULL), RBF_OK);
    double *x = positions_d(&fx.c);
    rbf_kdtree *tree = NULL;
    TU_EXPECT(rbf_kdtree_build(x, NULL, fx.c.n, 5, &bounds, &tree), RBF_OK);
    size_t *idx = malloc(fx.c.n * sizeof *idx);
    for (int b = 0; b < 5; ++b) {
        size_t m = 0;
        for (size_t i = 0; i < fx.c.n; ++i)
            if (rbf_kdtree_locate(tree, x + 3 * i) == b)
                idx[m++] = i;
        assert_true(m > 0);
        rbf_scene *s = subset_scene(&fx.c, idx, m);
        TU_EXPECT(rbf_render_projection(s, &fx.cam, &fx.p, part, NULL), RBF_OK);
        for (size_t k = 0; k < nv; ++k)
            sum[k] += part[k];
        rbf_scene_release(s);
    }
    for (size_t k = 0; k < nv; ++k) {
        peak = fmax(peak, fabs(ref[k]));
        d = fmax(d, fabs(sum[k] - ref[k]));
    }
    printf("  projection: 5 bricks' sum against the whole: %.3g of the peak %.3g\n", d / peak, peak);
    assert_true(peak > 0.0);
    assert_true(d <= 1e-6 * peak);
    free(idx), free(x), free(ref), free(part), free(sum);
    rbf_kdtree_release(tree);
    rbf_scene_release(whole);
    fixture_free(&fx);
}

static void refusals(void **state)
{
    (void)state;
    fixture fx;
    fixture_init(&fx, 1, 1);
    rbf_scene *whole = whole_scene(&fx.c);
    rbf_box e;
    TU_EXPECT(rbf_scene_extent(whole, fx.p.sigma, &e), RBF_OK);
    rbf_framebuffer *fb = NULL;
    TU_EXPECT(rbf_framebuffer_create(fx.p.width, fx.p.height, &fb), RBF_OK);
    TU_EXPECT(rbf_render_brick(whole, NULL, &e, &fx.cam, fx.tfns, 1, &fx.p, fb, NULL),
              RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(rbf_last_error(), "brick"));
    TU_EXPECT(rbf_render_brick(whole, &e, NULL, &fx.cam, fx.tfns, 1, &fx.p, fb, NULL),
              RBF_ERR_NULL_ARGUMENT);
    assert_non_null(strstr(rbf_last_error(), "extent"));
    rbf_box flat = e;
    flat.hi[1] = flat.lo[1];
    TU_EXPECT(rbf_render_brick(whole, &flat, &e, &fx.cam, fx.tfns, 1, &fx.p, fb, NULL),
              RBF_ERR_BAD_PARAMETER);
    rbf_render_params p = fx.p;
    p.target_error = 1e-2f;
    TU_EXPECT(rbf_render_brick(whole, &e, &e, &fx.cam, fx.tfns, 1, &p, fb, NULL),
              RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "target_error"));
    p = fx.p;
    p.adaptive_steps = 9.0f;
    TU_EXPECT(rbf_render_brick(whole, &e, &e, &fx.cam, fx.tfns, 1, &p, fb, NULL),
              RBF_ERR_BAD_PARAMETER);
    assert_non_null(strstr(rbf_last_error(), "adaptive_steps"));
    TU_EXPECT(rbf_scene_extent(whole, 0.0f, &e), RBF_ERR_BAD_PARAMETER);
    /* one brick holding the whole extent renders what rbf_render does */
    TU_EXPECT(rbf_scene_extent(whole, fx.p.sigma, &e), RBF_OK);
    rbf_framebuffer *ref = tu_render(whole, &fx.cam, fx.tfns, 1, &fx.p, NULL);
    TU_EXPECT(rbf_render_brick(whole, &e, &e, &fx.cam, fx.tfns, 1, &fx.p, fb, NULL), RBF_OK);
    assert_true(max_abs(ref, fb) <= EXACT);
    rbf_framebuffer_release(ref);
    rbf_framebuffer_release(fb);
    rbf_scene_release(whole);
    fixture_free(&fx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(eye_outside),
        cmocka_unit_test(eye_inside_a_brick),
        cmocka_unit_test(eye_on_a_split_plane),
        cmocka_unit_test(orthographic),
        cmocka_unit_test(one_radius_gaussian),
        cmocka_unit_test(lit_attribute_fields),
        cmocka_unit_test(opaque_balls),
        cmocka_unit_test(early_termination_bound),
        cmocka_unit_test(planes_corner_and_empty_brick),
        cmocka_unit_test(seam),
        cmocka_unit_test(projection_sum),
        cmocka_unit_test(refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
