/* The axes triad (overlay_axes.h): world x, y, z projected on the camera's
 * image plane, arrows drawn by cairo, labels by legend_text.h. */
#include "overlay_axes.h"

#include <math.h>

#include "legend_text.h"

#ifdef RBFT_HAVE_CAIRO
#include <cairo.h>
#endif

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static int normalize(double v[3])
{
    const double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(n > 1e-12) || !isfinite(n))
        return 0;
    v[0] /= n;
    v[1] /= n;
    v[2] /= n;
    return 1;
}

int rbft_camera_basis(const rbf_camera *c, double f[3], double r[3], double u[3])
{
    int i;
    for (i = 0; i < 3; ++i)
        f[i] = c->look_at[i] - c->eye[i];
    if (!normalize(f))
        return 0;
    cross(f, c->up, r);
    if (!normalize(r))
        return 0;
    cross(r, f, u);
    return 1;
}

int rbft_axes_layout(const rbf_camera *camera, int width, int height, rbft_axes *out)
{
    const int scale = height >= 768 ? 3 : height >= 256 ? 2 : 1; /* the legend's sizes */
    double f[3], r[3], u[3];
    int a;
    if (!camera || !out || !rbft_camera_basis(camera, f, r, u))
        return -1;
    out->length = 12 * scale + (width < height ? width : height) / 16;
    /* room for the labels beyond the tips */
    out->cx = out->cy = out->length + rbft_label_height(scale) + 6 * scale;
    for (a = 0; a < 3; ++a) {
        out->dir[a][0] = r[a];  /* world axis a's component along image right */
        out->dir[a][1] = -u[a]; /* and along image down */
    }
    return 0;
}

#ifdef RBFT_HAVE_CAIRO
/* depth of world axis a: its component along the view, larger is farther */
static double depth(const rbf_camera *c, int a)
{
    double f[3], r[3], u[3];
    return rbft_camera_basis(c, f, r, u) ? f[a] : 0.0;
}
#endif

int rbft_draw_axes(float *rgba, int width, int height, const rbf_camera *camera, rbft_axes *out)
{
#ifdef RBFT_HAVE_CAIRO
    /* sRGB (cairo's colours; the image gets them back at output); blue lifted
     * so it reads on black */
    static const double colour[3][3] = {{1.0, 0.15, 0.15}, {0.15, 0.8, 0.15}, {0.3, 0.5, 1.0}};
    static const char *const names[3] = {"x", "y", "z"};
    const int scale = height >= 768 ? 3 : height >= 256 ? 2 : 1;
    const double lw = 2.0 * scale + 1.0, outline = 2.0 * scale;
    rbft_axes t;
    int order[3] = {0, 1, 2}, i, j, size;
    cairo_surface_t *s;
    cairo_t *cr;
    if (!rgba || width < 48 || height < 48 || rbft_axes_layout(camera, width, height, &t) != 0)
        return -1;
    for (i = 0; i < 3; ++i) /* farthest first */
        for (j = i + 1; j < 3; ++j)
            if (depth(camera, order[j]) > depth(camera, order[i])) {
                const int k = order[i];
                order[i] = order[j];
                order[j] = k;
            }
    size = 2 * t.cx;
    s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, size, size);
    cr = cairo_create(s);
    if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
        cairo_destroy(cr);
        cairo_surface_destroy(s);
        return -1;
    }
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    for (i = 0; i < 3; ++i) {
        const int a = order[i];
        const double dx = t.dir[a][0] * t.length, dy = t.dir[a][1] * t.length;
        const double plen = sqrt(dx * dx + dy * dy), ox = t.cx, oy = t.cy;
        int pass;
        for (pass = 0; pass < 2; ++pass) { /* black outline, then the colour */
            const double grow = pass ? 0.0 : outline;
            if (pass)
                cairo_set_source_rgb(cr, colour[a][0], colour[a][1], colour[a][2]);
            else
                cairo_set_source_rgb(cr, 0, 0, 0);
            if (plen < 0.2 * t.length) { /* along the view: a dot */
                cairo_arc(cr, ox, oy, 1.5 * lw + grow, 0.0, 6.283185307179586);
                cairo_fill(cr);
                continue;
            }
            {
                const double ux = dx / plen, uy = dy / plen, head = 3.0 * lw;
                const double bx = ox + dx - ux * head, by = oy + dy - uy * head;
                cairo_set_line_width(cr, lw + 2.0 * grow);
                cairo_move_to(cr, ox, oy);
                cairo_line_to(cr, bx, by);
                cairo_stroke(cr);
                /* the arrowhead */
                cairo_set_line_width(cr, 2.0 * grow + 0.01);
                cairo_move_to(cr, ox + dx, oy + dy);
                cairo_line_to(cr, bx - uy * head * 0.6, by + ux * head * 0.6);
                cairo_line_to(cr, bx + uy * head * 0.6, by - ux * head * 0.6);
                cairo_close_path(cr);
                cairo_fill_preserve(cr);
                cairo_stroke(cr);
            }
        }
    }
    cairo_surface_flush(s);
    rbft_composite_argb32(rgba, width, height, 0, 0, cairo_image_surface_get_data(s),
                          cairo_image_surface_get_stride(s), size, size);
    cairo_destroy(cr);
    cairo_surface_destroy(s);
    for (i = 0; i < 3; ++i) { /* labels past the tips, or beside the dot */
        const int a = order[i], lh = rbft_label_height(scale), lwid = rbft_label_width(names[a], scale);
        const double dx = t.dir[a][0], dy = t.dir[a][1], plen = sqrt(dx * dx + dy * dy);
        double lx, ly;
        if (plen < 0.2) {
            lx = t.cx + 3.0 * lw + lwid / 2.0;
            ly = t.cy + 3.0 * lw + lh / 2.0;
        } else {
            const double reach = t.length * plen + 0.5 * lh + 3.0 * scale;
            lx = t.cx + dx / plen * reach;
            ly = t.cy + dy / plen * reach;
        }
        rbft_draw_label(rgba, width, height, (int)lround(lx - lwid / 2.0),
                        (int)lround(ly - lh / 2.0), scale, names[a]);
    }
    if (out)
        *out = t;
    return 0;
#else
    (void)rgba;
    (void)width;
    (void)height;
    (void)camera;
    (void)out;
    return -1;
#endif
}
