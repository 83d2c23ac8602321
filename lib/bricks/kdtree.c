/* The k-d tree of bricks (docs/distributed.md "Bricks"): built by weighted
 * recursive bisection or recovered from a caller's boxes; it locates points
 * (half-open cells) and orders the bricks front to back for a camera. Every
 * answer is a chain of comparisons against the split planes, so it is the
 * same on every machine. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "runtime/error.h"
#include "rbfvol.h"

#define KD_BRICKS_MAX (1 << 20)

typedef struct kd_node {
    int axis;     /* split axis; -1 for a leaf */
    double split; /* left: x[axis] < split, right: x[axis] >= split */
    int left, right;
    int brick;    /* leaf: its brick number */
} kd_node;

struct rbf_kdtree {
    int num_bricks, num_nodes;
    kd_node *nodes; /* nodes[0] is the root */
    rbf_box *boxes; /* per brick */
};

static rbf_kdtree *tree_alloc(int num_bricks)
{
    rbf_kdtree *t = calloc(1, sizeof *t);
    if (!t)
        return NULL;
    t->nodes = calloc((size_t)(2 * num_bricks - 1), sizeof *t->nodes);
    t->boxes = calloc((size_t)num_bricks, sizeof *t->boxes);
    if (!t->nodes || !t->boxes) {
        rbf_kdtree_release(t);
        return NULL;
    }
    t->num_bricks = num_bricks;
    return t;
}

void rbf_kdtree_release(rbf_kdtree *tree)
{
    if (!tree)
        return;
    free(tree->nodes);
    free(tree->boxes);
    free(tree);
}

static int box_valid(const rbf_box *b)
{
    for (int a = 0; a < 3; ++a)
        if (!isfinite(b->lo[a]) || !isfinite(b->hi[a]) || !(b->lo[a] < b->hi[a]))
            return 0;
    return 1;
}

/* ------------------------------------------------------------------ build */

typedef struct keyed {
    double x;
    size_t i;
} keyed;

static int keyed_cmp(const void *pa, const void *pb)
{
    const keyed *a = pa, *b = pb;
    if (a->x != b->x)
        return a->x < b->x ? -1 : 1;
    return a->i < b->i ? -1 : a->i > b->i; /* ties by index: deterministic */
}

typedef struct build_ctx {
    const double *xyz, *weights;
    keyed *scratch;
    rbf_kdtree *t;
    int next_brick;
} build_ctx;

/* Cuts `region` holding particles idx[0..n) into `bricks` bricks; returns the node. */
static int build_node(build_ctx *c, size_t *idx, size_t n, int bricks, rbf_box region)
{
    const int id = c->t->num_nodes++;
    kd_node *nd = &c->t->nodes[id];
    if (bricks == 1) {
        nd->axis = -1;
        nd->brick = c->next_brick++;
        c->t->boxes[nd->brick] = region;
        return id;
    }
    int axis = 0; /* the longest axis */
    for (int a = 1; a < 3; ++a)
        if (region.hi[a] - region.lo[a] > region.hi[axis] - region.lo[axis])
            axis = a;
    const int nl = bricks / 2, nr = bricks - nl;
    const double lo = region.lo[axis], hi = region.hi[axis];
    double split = lo + (hi - lo) * ((double)nl / bricks); /* no particles: by volume */
    size_t m = 0; /* particles left of the cut, after sorting */
    if (n > 0) {
        double total = 0.0;
        for (size_t k = 0; k < n; ++k) {
            c->scratch[k].x = c->xyz[3 * idx[k] + axis];
            c->scratch[k].i = idx[k];
            total += c->weights ? c->weights[idx[k]] : 1.0;
        }
        qsort(c->scratch, n, sizeof *c->scratch, keyed_cmp);
        /* the cut whose left weight is nearest the left bricks' share */
        const double target = total * ((double)nl / bricks);
        double cum = 0.0, best = INFINITY;
        size_t best_m = 0;
        for (size_t k = 0; k <= n; ++k) {
            if (fabs(cum - target) < best) {
                best = fabs(cum - target);
                best_m = k;
            }
            if (k < n)
                cum += c->weights ? c->weights[c->scratch[k].i] : 1.0;
        }
        if (best_m > 0 && best_m < n) {
            const double s = c->scratch[best_m].x;
            if (s > lo && s < hi)
                split = s; /* half-open: the particle at s and its equals go right */
        }
        for (size_t k = 0; k < n; ++k)
            idx[k] = c->scratch[k].i;
        while (m < n && c->xyz[3 * idx[m] + axis] < split)
            ++m;
    }
    nd->axis = axis;
    nd->split = split;
    nd->brick = -1;
    rbf_box left = region, right = region;
    left.hi[axis] = split;
    right.lo[axis] = split;
    const int l = build_node(c, idx, m, nl, left);
    const int r = build_node(c, idx + m, n - m, nr, right);
    nd->left = l;
    nd->right = r;
    return id;
}

rbf_status rbf_kdtree_build(const double *xyz, const double *weights, size_t n, int num_bricks,
                            const rbf_box *bounds, rbf_kdtree **out)
{
    if (!out)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "out is NULL");
    *out = NULL;
    if (!bounds)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "bounds is NULL");
    if (n > 0 && !xyz)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "xyz is NULL but n = %zu", n);
    if (num_bricks < 1 || num_bricks > KD_BRICKS_MAX)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "num_bricks = %d must be in [1, %d]", num_bricks,
                        KD_BRICKS_MAX);
    if (!box_valid(bounds))
        return rbf_fail(RBF_ERR_BAD_PARAMETER,
                        "bounds must be finite with lo < hi on every axis (got [%g, %g] x [%g, %g] "
                        "x [%g, %g])",
                        bounds->lo[0], bounds->hi[0], bounds->lo[1], bounds->hi[1], bounds->lo[2],
                        bounds->hi[2]);
    for (size_t i = 0; i < 3 * n; ++i)
        if (!isfinite(xyz[i]))
            return rbf_fail(RBF_ERR_BAD_PARAMETER, "xyz[%zu] (particle %zu) is not finite", i,
                            i / 3);
    for (size_t i = 0; weights && i < n; ++i)
        if (!isfinite(weights[i]) || weights[i] < 0.0)
            return rbf_fail(RBF_ERR_BAD_PARAMETER, "weights[%zu] = %g must be finite and >= 0", i,
                            weights[i]);
    rbf_kdtree *t = tree_alloc(num_bricks);
    size_t *idx = malloc((n ? n : 1) * sizeof *idx);
    keyed *scratch = malloc((n ? n : 1) * sizeof *scratch);
    if (!t || !idx || !scratch) {
        rbf_kdtree_release(t);
        free(idx);
        free(scratch);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate a k-d tree of %d bricks over %zu "
                        "particles", num_bricks, n);
    }
    for (size_t i = 0; i < n; ++i)
        idx[i] = i;
    build_ctx c = {xyz, weights, scratch, t, 0};
    build_node(&c, idx, n, num_bricks, *bounds);
    free(idx);
    free(scratch);
    *out = t;
    return rbf_ok();
}

/* ------------------------------------------------------------- from boxes */

typedef struct boxes_ctx {
    const rbf_box *boxes;
    rbf_kdtree *t;
    int *ids; /* brick numbers, permuted in place by the partition */
} boxes_ctx;

/* A plane strictly inside `region` that every box of ids[0..n) lies on one
 * side of, with boxes on both sides: of those, the one that halves the count
 * best (then the lowest axis and value), so that the tree stays shallow. */
static int find_cut(const boxes_ctx *c, const int *ids, int n, const rbf_box *region, int *axis,
                    double *split)
{
    int best = n; /* |left - right| of the best cut so far */
    for (int a = 0; a < 3; ++a)
        for (int k = 0; k < n; ++k) {
            const double p = c->boxes[ids[k]].lo[a];
            if (!(p > region->lo[a] && p < region->hi[a]))
                continue;
            int ok = 1, left = 0;
            for (int q = 0; q < n && ok; ++q) {
                const rbf_box *b = &c->boxes[ids[q]];
                ok = b->hi[a] <= p || b->lo[a] >= p;
                left += b->hi[a] <= p;
            }
            const int imbalance = abs(2 * left - n);
            if (ok && (imbalance < best ||
                       (imbalance == best && a == *axis && p < *split))) {
                best = imbalance;
                *axis = a;
                *split = p;
            }
        }
    return best < n;
}

static rbf_status boxes_node(boxes_ctx *c, int *ids, int n, rbf_box region, int *node)
{
    const int id = c->t->num_nodes++;
    *node = id;
    if (n == 1) {
        const rbf_box *b = &c->boxes[ids[0]];
        for (int a = 0; a < 3; ++a)
            if (b->lo[a] != region.lo[a] || b->hi[a] != region.hi[a])
                return rbf_fail(RBF_ERR_BAD_PARAMETER,
                                "boxes leave a gap: brick %d [%g, %g] x [%g, %g] x [%g, %g] does "
                                "not fill its cell [%g, %g] x [%g, %g] x [%g, %g] of the k-d "
                                "partition (the boxes must tile their bounding box)",
                                ids[0], b->lo[0], b->hi[0], b->lo[1], b->hi[1], b->lo[2], b->hi[2],
                                region.lo[0], region.hi[0], region.lo[1], region.hi[1],
                                region.lo[2], region.hi[2]);
        c->t->nodes[id].axis = -1;
        c->t->nodes[id].brick = ids[0];
        c->t->boxes[ids[0]] = *b;
        return RBF_OK;
    }
    int axis = -1;
    double split = 0.0;
    if (!find_cut(c, ids, n, &region, &axis, &split))
        return rbf_fail(RBF_ERR_BAD_PARAMETER,
                        "boxes are not a k-d partition: no axis-aligned plane separates the %d "
                        "bricks in [%g, %g] x [%g, %g] x [%g, %g] (brick %d among them; a pinwheel "
                        "layout has no front-to-back order for every ray: redistribute into k-d "
                        "bricks)",
                        n, region.lo[0], region.hi[0], region.lo[1], region.hi[1], region.lo[2],
                        region.hi[2], ids[0]);
    int m = 0; /* left boxes first, stable in brick number */
    int *tmp = malloc((size_t)n * sizeof *tmp);
    if (!tmp)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate %d brick numbers", n);
    for (int k = 0; k < n; ++k)
        if (c->boxes[ids[k]].hi[axis] <= split)
            tmp[m++] = ids[k];
    for (int k = 0, r = m; k < n; ++k)
        if (!(c->boxes[ids[k]].hi[axis] <= split))
            tmp[r++] = ids[k];
    memcpy(ids, tmp, (size_t)n * sizeof *ids);
    free(tmp);
    c->t->nodes[id].axis = axis;
    c->t->nodes[id].split = split;
    c->t->nodes[id].brick = -1;
    rbf_box left = region, right = region;
    left.hi[axis] = split;
    right.lo[axis] = split;
    int l, r;
    rbf_status st = boxes_node(c, ids, m, left, &l);
    if (!st)
        st = boxes_node(c, ids + m, n - m, right, &r);
    if (st)
        return st;
    c->t->nodes[id].left = l;
    c->t->nodes[id].right = r;
    return RBF_OK;
}

rbf_status rbf_kdtree_from_boxes(const rbf_box *boxes, int num_bricks, rbf_kdtree **out)
{
    if (!out)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "out is NULL");
    *out = NULL;
    if (!boxes)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "boxes is NULL");
    if (num_bricks < 1 || num_bricks > KD_BRICKS_MAX)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "num_bricks = %d must be in [1, %d]", num_bricks,
                        KD_BRICKS_MAX);
    rbf_box region = boxes[0];
    for (int i = 0; i < num_bricks; ++i) {
        const rbf_box *b = &boxes[i];
        if (!box_valid(b))
            return rbf_fail(RBF_ERR_BAD_PARAMETER,
                            "boxes[%d] must be finite with lo < hi on every axis (got [%g, %g] x "
                            "[%g, %g] x [%g, %g])",
                            i, b->lo[0], b->hi[0], b->lo[1], b->hi[1], b->lo[2], b->hi[2]);
        for (int a = 0; a < 3; ++a) {
            region.lo[a] = fmin(region.lo[a], b->lo[a]);
            region.hi[a] = fmax(region.hi[a], b->hi[a]);
        }
    }
    for (int i = 0; i < num_bricks; ++i) /* overlaps first: the clearest message */
        for (int j = i + 1; j < num_bricks; ++j) {
            int inside = 1;
            for (int a = 0; a < 3; ++a)
                inside &= boxes[i].lo[a] < boxes[j].hi[a] && boxes[j].lo[a] < boxes[i].hi[a];
            if (inside)
                return rbf_fail(RBF_ERR_BAD_PARAMETER,
                                "boxes are not a k-d partition: boxes[%d] and boxes[%d] overlap",
                                i, j);
        }
    rbf_kdtree *t = tree_alloc(num_bricks);
    int *ids = malloc((size_t)num_bricks * sizeof *ids);
    if (!t || !ids) {
        rbf_kdtree_release(t);
        free(ids);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate a k-d tree of %d bricks",
                        num_bricks);
    }
    for (int i = 0; i < num_bricks; ++i)
        ids[i] = i;
    boxes_ctx c = {boxes, t, ids};
    int root;
    rbf_status st = boxes_node(&c, ids, num_bricks, region, &root);
    free(ids);
    if (st) {
        rbf_kdtree_release(t);
        return st;
    }
    *out = t;
    return rbf_ok();
}

/* ---------------------------------------------------------------- queries */

int rbf_kdtree_num_bricks(const rbf_kdtree *tree) { return tree ? tree->num_bricks : 0; }

rbf_status rbf_kdtree_brick(const rbf_kdtree *tree, int brick, rbf_box *out)
{
    if (!tree)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "tree is NULL");
    if (!out)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "out is NULL");
    if (brick < 0 || brick >= tree->num_bricks)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "brick = %d must be in [0, %d)", brick,
                        tree->num_bricks);
    *out = tree->boxes[brick];
    return rbf_ok();
}

int rbf_kdtree_locate(const rbf_kdtree *tree, const double xyz[3])
{
    if (!tree || !xyz)
        return -1;
    int n = 0;
    while (tree->nodes[n].axis >= 0)
        n = xyz[tree->nodes[n].axis] < tree->nodes[n].split ? tree->nodes[n].left
                                                            : tree->nodes[n].right;
    return tree->nodes[n].brick;
}

/* Front to back below node n: at a split, the side that every ray meets
 * first. Perspective: the eye's side (an eye on the plane: rays leave it
 * into one side only and never come back, so either order is valid; left
 * first). Orthographic: the side the view direction comes from. */
static void order_node(const rbf_kdtree *t, int n, int ortho, const double p[3], int *order,
                       int *count)
{
    const kd_node *nd = &t->nodes[n];
    if (nd->axis < 0) {
        order[(*count)++] = nd->brick;
        return;
    }
    const int right_first = ortho ? p[nd->axis] < 0.0 : p[nd->axis] > nd->split;
    order_node(t, right_first ? nd->right : nd->left, ortho, p, order, count);
    order_node(t, right_first ? nd->left : nd->right, ortho, p, order, count);
}

rbf_status rbf_kdtree_visibility_order(const rbf_kdtree *tree, const rbf_camera *camera,
                                       int *order)
{
    if (!tree)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "tree is NULL");
    if (!camera)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "camera is NULL");
    if (!order)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "order is NULL");
    const int ortho = camera->projection == RBF_ORTHOGRAPHIC;
    double p[3];
    for (int a = 0; a < 3; ++a) {
        p[a] = ortho ? camera->look_at[a] - camera->eye[a] : camera->eye[a];
        if (!isfinite(camera->eye[a]) || !isfinite(camera->look_at[a]))
            return rbf_fail(RBF_ERR_BAD_CAMERA, "camera eye and look_at must be finite");
    }
    int count = 0;
    order_node(tree, 0, ortho, p, order, &count);
    return rbf_ok();
}
