/* The periodic cell (overlay_cell.h): 12 edges projected through the camera,
 * stroked by cairo over the rendered image. */
#include "overlay_cell.h"

#include <math.h>

#include "legend_text.h"
#include "overlay_axes.h"

#ifdef RBFT_HAVE_CAIRO
#include <cairo.h>
#endif

const int rbft_cell_edges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                    {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

double rbft_cell_line_width(int height)
{
    return height >= 768 ? 3.0 : height >= 256 ? 2.0 : 1.0; /* the legend's sizes */
}

/* the image plane's half height at unit distance (perspective) or in world units */
static double half_height(const rbf_camera *c)
{
    return c->projection == RBF_ORTHOGRAPHIC ? 0.5 * c->height
                                             : tan(0.5 * c->fovy_degrees * 3.14159265358979323846 /
                                                   180.0);
}

/* The camera-space point (right, up, depth) of world point p. */
static void to_camera(const rbf_camera *c, const double f[3], const double r[3], const double u[3],
                      const double p[3], double q[3])
{
    const double v[3] = {p[0] - c->eye[0], p[1] - c->eye[1], p[2] - c->eye[2]};
    q[0] = v[0] * r[0] + v[1] * r[1] + v[2] * r[2];
    q[1] = v[0] * u[0] + v[1] * u[1] + v[2] * u[2];
    q[2] = v[0] * f[0] + v[1] * f[1] + v[2] * f[2];
}

/* Pixel position of camera-space q (in front of a perspective eye). */
static void to_pixels(const rbf_camera *c, int width, int height, const double q[3], double *px,
                      double *py)
{
    const double hh = half_height(c), hw = hh * width / (double)height;
    const double x = c->projection == RBF_ORTHOGRAPHIC ? q[0] : q[0] / q[2];
    const double y = c->projection == RBF_ORTHOGRAPHIC ? q[1] : q[1] / q[2];
    *px = (x + hw) * width / (2.0 * hw);
    *py = (hh - y) * height / (2.0 * hh);
}

int rbft_cell_project(const rbf_camera *camera, int width, int height, const double p[3],
                      double *px, double *py, double *depth)
{
    double f[3], r[3], u[3], q[3];
    if (!camera || !p || !px || !py || width < 1 || height < 1 ||
        !rbft_camera_basis(camera, f, r, u))
        return -1;
    to_camera(camera, f, r, u, p, q);
    if (depth)
        *depth = q[2];
    if (camera->projection != RBF_ORTHOGRAPHIC && !(q[2] > 0.0))
        return -1;
    to_pixels(camera, width, height, q, px, py);
    return 0;
}

#ifdef RBFT_HAVE_CAIRO
/* Appends the edge q0-q1 (camera space) to cr's path, cut at a near plane in
 * front of a perspective eye. */
static void edge_path(cairo_t *cr, const rbf_camera *c, int width, int height, double q0[3],
                      double q1[3], double near)
{
    double x0, y0, x1, y1;
    int k;
    if (c->projection != RBF_ORTHOGRAPHIC) {
        if (q0[2] < near && q1[2] < near)
            return;
        if (q0[2] < near || q1[2] < near) { /* move the end behind onto the near plane */
            double *back = q0[2] < near ? q0 : q1, *front = q0[2] < near ? q1 : q0;
            const double t = (near - back[2]) / (front[2] - back[2]);
            for (k = 0; k < 3; k++)
                back[k] += t * (front[k] - back[k]);
        }
    }
    to_pixels(c, width, height, q0, &x0, &y0);
    to_pixels(c, width, height, q1, &x1, &y1);
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
}
#endif

int rbft_draw_cell(float *rgba, int width, int height, const rbf_camera *camera,
                   const double cell[3][3], const double origin[3])
{
#ifdef RBFT_HAVE_CAIRO
    const double lw = rbft_cell_line_width(height);
    double f[3], r[3], u[3], corner[8][3], near = 0.0;
    cairo_surface_t *s;
    cairo_t *cr;
    int i, k, pass;
    if (!rgba || !cell || !origin || width < 16 || height < 16 ||
        !rbft_camera_basis(camera, f, r, u))
        return -1;
    for (i = 0; i < 8; i++) {
        double p[3];
        for (k = 0; k < 3; k++)
            p[k] = origin[k] + (i & 1) * cell[0][k] + (i >> 1 & 1) * cell[1][k] +
                   (i >> 2 & 1) * cell[2][k];
        to_camera(camera, f, r, u, p, corner[i]);
        near = fmax(near, fabs(corner[i][2]));
    }
    near *= 1e-6; /* in front of the eye, well away from a division by 0 */
    s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
    cr = cairo_create(s);
    if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
        cairo_destroy(cr);
        cairo_surface_destroy(s);
        return -1;
    }
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    for (pass = 0; pass < 2; ++pass) { /* every black outline, then every white core */
        for (i = 0; i < 12; i++) {
            double q0[3], q1[3];
            for (k = 0; k < 3; k++) {
                q0[k] = corner[rbft_cell_edges[i][0]][k];
                q1[k] = corner[rbft_cell_edges[i][1]][k];
            }
            edge_path(cr, camera, width, height, q0, q1, near);
        }
        cairo_set_source_rgb(cr, pass, pass, pass);
        cairo_set_line_width(cr, pass ? lw : lw + 2.0);
        cairo_stroke(cr);
    }
    cairo_surface_flush(s);
    rbft_composite_argb32(rgba, width, height, 0, 0, cairo_image_surface_get_data(s),
                          cairo_image_surface_get_stride(s), width, height);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    return 0;
#else
    (void)rgba;
    (void)width;
    (void)height;
    (void)camera;
    (void)cell;
    (void)origin;
    return -1;
#endif
}
