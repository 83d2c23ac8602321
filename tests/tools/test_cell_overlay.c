/* rbfrender --cell (tools/common/overlay_cell.h), --wrap and --replicate, through
 * the PNG's pixels and the exit codes, on a GRO file with a triclinic box written
 * here:
 *   - the cell's 12 edges, projected in this test with the closed-form pinhole
 *     (and orthographic) camera of docs/conventions.md from the box numbers, are
 *     white along their length (sampled every 2 pixels: the pixel whose centre is
 *     nearest the projected line is above 0.9 in every channel), and every pixel farther
 *     than 4 pixels from every projected edge is byte-for-byte the image without
 *     --cell; a perspective and an orthographic view;
 *   - --cell, --wrap and --replicate on a file without a cell exit 2 naming the
 *     option; --replicate 0,1,1 and 2,2 are refused (2);
 *   - --replicate and --wrap reach the saved scene file (scene.read.replicate,
 *     scene.read.wrap), which renders the same bytes again. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include <cmocka.h>

#include "image_internal.h"

#define W 640
#define H 480

/* The box in nm as GROMACS writes it: v1(x) v2(y) v3(z) v1(y) v1(z) v2(x) v2(z) v3(x) v3(y) */
static const double box[9] = {3.0, 2.8, 2.5, 0.0, 0.0, 0.8, 0.0, 0.5, 0.6};
static const double eye[3] = {51.5, -33.0, 82.5}, look[3] = {21.5, 17.0, 12.5},
                    up[3] = {0.0, 0.0, 1.0};

typedef struct image {
    int w, h, ch;
    float *px;
} image;

static const char *path_of(const char *name)
{
    static char buf[8][1024];
    static int next;
    char *p = buf[next++ & 7];
    snprintf(p, 1024, "%s/cell_overlay_%s", WORK_DIR, name);
    return p;
}

/* A few oxygens near the middle of the box, one outside it (for --wrap). */
static const char *write_gro(void)
{
    const char *p = path_of("box.gro");
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fprintf(f, "triclinic box written by test_cell_overlay\n    4\n");
    fprintf(f, "%5d%-5s%5s%5d%8.3f%8.3f%8.3f\n", 1, "SOL", "OW", 1, 2.1, 1.6, 1.2);
    fprintf(f, "%5d%-5s%5s%5d%8.3f%8.3f%8.3f\n", 2, "SOL", "OW", 2, 2.3, 1.8, 1.3);
    fprintf(f, "%5d%-5s%5s%5d%8.3f%8.3f%8.3f\n", 3, "SOL", "OW", 3, 2.0, 1.9, 1.1);
    fprintf(f, "%5d%-5s%5s%5d%8.3f%8.3f%8.3f\n", 4, "SOL", "OW", 4, 5.2, 1.7, 1.4);
    fprintf(f, "%10.5f%10.5f%10.5f%10.5f%10.5f%10.5f%10.5f%10.5f%10.5f\n", box[0], box[1],
            box[2], box[3], box[4], box[5], box[6], box[7], box[8]);
    fclose(f);
    return p;
}

static int run(const char *args)
{
    char cmd[4096];
    int rc;
    snprintf(cmd, sizeof cmd, "'%s' --threads 2 %s > '%s' 2>&1", RBFRENDER, args,
             path_of("out.txt"));
    rc = system(cmd);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static const char *output_text(void)
{
    static char text[8192];
    FILE *f = fopen(path_of("out.txt"), "r");
    size_t n;
    assert_non_null(f);
    n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    return text;
}

static image render(const char *tag, const char *view, const char *extra)
{
    char args[3072];
    const char *out = path_of(tag);
    image im = {0, 0, 0, NULL};
    snprintf(args, sizeof args,
             "--file '%s' --width %d --height %d --eye %g,%g,%g --look-at %g,%g,%g "
             "--up %g,%g,%g %s -o '%s' %s",
             write_gro(), W, H, eye[0], eye[1], eye[2], look[0], look[1], look[2], up[0], up[1],
             up[2], view, out, extra);
    if (run(args) != 0)
        fail_msg("rbfrender %s: %s", args, output_text());
    assert_int_equal(rbf_image_read(out, &im.w, &im.h, &im.ch, &im.px), RBF_OK);
    assert_int_equal(im.w, W);
    assert_int_equal(im.h, H);
    return im;
}

static const float *pixel(const image *im, int i, int j)
{
    return im->px + ((size_t)j * im->w + i) * im->ch;
}

static double dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void unit(double v[3])
{
    const double n = sqrt(dot(v, v));
    v[0] /= n, v[1] /= n, v[2] /= n;
}

/* The pinhole (ortho_h = 0: fovy degrees) or orthographic (view height ortho_h)
 * image point of world point p: pixel (i, j) spans [i, i+1) x [j, j+1). */
static void project(const double p[3], double fovy, double ortho_h, double *x, double *y)
{
    double f[3], r[3], u[3], v[3], half;
    int k;
    for (k = 0; k < 3; k++)
        f[k] = look[k] - eye[k], v[k] = p[k] - eye[k];
    unit(f);
    r[0] = f[1] * up[2] - f[2] * up[1], r[1] = f[2] * up[0] - f[0] * up[2],
    r[2] = f[0] * up[1] - f[1] * up[0];
    unit(r);
    u[0] = r[1] * f[2] - r[2] * f[1], u[1] = r[2] * f[0] - r[0] * f[2],
    u[2] = r[0] * f[1] - r[1] * f[0];
    if (ortho_h > 0.0) {
        half = 0.5 * ortho_h;
        *x = 0.5 * W + dot(v, r) / half * 0.5 * H;
        *y = 0.5 * H - dot(v, u) / half * 0.5 * H;
    } else {
        half = tan(0.5 * fovy * 3.14159265358979323846 / 180.0) * dot(v, f);
        *x = 0.5 * W + dot(v, r) / half * 0.5 * H;
        *y = 0.5 * H - dot(v, u) / half * 0.5 * H;
    }
}

/* The 12 projected edges: corners o + i a + j b + k c of the box in angstrom. */
static void edges(double fovy, double ortho_h, double e[12][4])
{
    const double cell[3][3] = {{10 * box[0], 10 * box[3], 10 * box[4]},
                               {10 * box[5], 10 * box[1], 10 * box[6]},
                               {10 * box[7], 10 * box[8], 10 * box[2]}};
    double c[8][2];
    int i, k, n = 0;
    for (i = 0; i < 8; i++) {
        double p[3];
        for (k = 0; k < 3; k++)
            p[k] = (i & 1) * cell[0][k] + (i >> 1 & 1) * cell[1][k] + (i >> 2 & 1) * cell[2][k];
        project(p, fovy, ortho_h, &c[i][0], &c[i][1]);
    }
    for (i = 0; i < 8; i++)
        for (k = 0; k < 3; k++)
            if (!(i & 1 << k)) { /* corner i to the corner one edge vector further */
                e[n][0] = c[i][0], e[n][1] = c[i][1];
                e[n][2] = c[i | 1 << k][0], e[n][3] = c[i | 1 << k][1];
                n++;
            }
    assert_int_equal(n, 12);
}

static double distance_to_edge(const double e[4], double x, double y)
{
    const double dx = e[2] - e[0], dy = e[3] - e[1];
    double t = ((x - e[0]) * dx + (y - e[1]) * dy) / (dx * dx + dy * dy);
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    return hypot(x - e[0] - t * dx, y - e[1] - t * dy);
}

static void check_view(const char *tag, const char *view, double fovy, double ortho_h)
{
    char a[64], b[64];
    double e[12][4];
    image plain, with;
    int i, j, k, on = 0, white = 0, off = 0;
    snprintf(a, sizeof a, "%s_plain.png", tag);
    snprintf(b, sizeof b, "%s_cell.png", tag);
    plain = render(a, view, "");
    with = render(b, view, "--cell");
    edges(fovy, ortho_h, e);
    for (k = 0; k < 12; k++) { /* along each edge, the pixel nearest the line is white */
        const double len = hypot(e[k][2] - e[k][0], e[k][3] - e[k][1]);
        double s;
        for (s = 3.0; s < len - 3.0; s += 2.0) {
            const double x = e[k][0] + (e[k][2] - e[k][0]) * s / len,
                         y = e[k][1] + (e[k][3] - e[k][1]) * s / len;
            int pi = (int)floor(x), pj = (int)floor(y), di, dj, bi = pi, bj = pj;
            double best = 1e30;
            const float *p;
            for (dj = -1; dj <= 1; dj++) /* the pixel whose centre is nearest the line */
                for (di = -1; di <= 1; di++) {
                    const double dd = distance_to_edge(e[k], pi + di + 0.5, pj + dj + 0.5);
                    if (dd < best)
                        best = dd, bi = pi + di, bj = pj + dj;
                }
            pi = bi, pj = bj;
            if (pi < 0 || pj < 0 || pi >= W || pj >= H)
                continue;
            p = pixel(&with, pi, pj);
            on++;
            if (p[0] > 0.9f && p[1] > 0.9f && p[2] > 0.9f)
                white++;
            else if (on - white <= 5)
                print_message("%s edge %d at (%d, %d): %.3f %.3f %.3f, not white\n", tag, k,
                              pi, pj, p[0], p[1], p[2]);
        }
    }
    for (j = 0; j < H; j++) /* away from the edges, nothing changed */
        for (i = 0; i < W; i++) {
            double dmin = 1e30;
            for (k = 0; k < 12; k++)
                dmin = fmin(dmin, distance_to_edge(e[k], i + 0.5, j + 0.5));
            if (dmin > 4.0 && memcmp(pixel(&plain, i, j), pixel(&with, i, j),
                                     (size_t)with.ch * sizeof(float)) != 0 && off++ < 5)
                print_message("%s: pixel (%d, %d) %.1f px from every edge changed\n", tag, i, j,
                              dmin);
        }
    print_message("%s: %d of %d edge samples white, %d pixels off the edges changed\n", tag,
                  white, on, off);
    assert_true(on > 400);
    assert_int_equal(white, on);
    assert_int_equal(off, 0);
    free(plain.px);
    free(with.px);
}

static void cell_edges_perspective(void **state)
{
    (void)state;
    check_view("persp", "--projection perspective --fovy 40", 40.0, 0.0);
}

static void cell_edges_orthographic(void **state)
{
    (void)state;
    check_view("ortho", "--projection orthographic --ortho-height 70", 0.0, 70.0);
}

static void refusals(void **state)
{
    char args[2048], xyz[1024];
    FILE *f;
    static const char *const opts[3] = {"--cell", "--wrap", "--replicate 2,2,1"};
    int k;
    (void)state;
    snprintf(xyz, sizeof xyz, "%s", path_of("nocell.xyz")); /* path_of's buffers rotate */
    f = fopen(xyz, "w");
    assert_non_null(f);
    fprintf(f, "2\nno cell\nO 0 0 0\nO 1.2 0 0\n");
    fclose(f);
    for (k = 0; k < 3; k++) {
        snprintf(args, sizeof args, "--file '%s' --width 64 --height 64 -o '%s' %s", xyz,
                 path_of("nocell.png"), opts[k]);
        if (run(args) != 2)
            fail_msg("%s: not exit 2: %s", opts[k], output_text());
        if (!strstr(output_text(), k == 0 ? "--cell" : k == 1 ? "--wrap" : "--replicate") ||
            !strstr(output_text(), "cell"))
            fail_msg("%s: %s", opts[k], output_text());
    }
    snprintf(args, sizeof args, "--file '%s' -o '%s' --replicate 0,1,1", write_gro(),
             path_of("bad.png"));
    assert_int_equal(run(args), 2);
    assert_non_null(strstr(output_text(), "--replicate"));
    snprintf(args, sizeof args, "--file '%s' -o '%s' --replicate 2,2", write_gro(),
             path_of("bad.png"));
    assert_int_equal(run(args), 2);
}

static void scene_file_keeps_them(void **state)
{
    char args[2048], json[8192];
    const char *scene = path_of("rep.json");
    image a, b;
    FILE *f;
    size_t n;
    (void)state;
    snprintf(args, sizeof args, "--file '%s' --width 96 --height 80 --wrap --replicate 2,1,3 "
             "-o '%s' --save-scene '%s'", write_gro(), path_of("rep_a.png"), scene);
    if (run(args) != 0)
        fail_msg("%s", output_text());
    f = fopen(scene, "r");
    assert_non_null(f);
    n = fread(json, 1, sizeof json - 1, f);
    json[n] = '\0';
    fclose(f);
    assert_non_null(strstr(json, "\"wrap\":\ttrue"));
    assert_non_null(strstr(json, "\"replicate\":\t[2, 1, 3]"));
    snprintf(args, sizeof args, "--scene-file '%s' -o '%s'", scene, path_of("rep_b.png"));
    if (run(args) != 0)
        fail_msg("%s", output_text());
    assert_int_equal(rbf_image_read(path_of("rep_a.png"), &a.w, &a.h, &a.ch, &a.px), RBF_OK);
    assert_int_equal(rbf_image_read(path_of("rep_b.png"), &b.w, &b.h, &b.ch, &b.px), RBF_OK);
    assert_memory_equal(a.px, b.px, (size_t)a.w * a.h * a.ch * sizeof(float));
    free(a.px);
    free(b.px);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cell_edges_perspective),
        cmocka_unit_test(cell_edges_orthographic),
        cmocka_unit_test(refusals),
        cmocka_unit_test(scene_file_keeps_them),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
