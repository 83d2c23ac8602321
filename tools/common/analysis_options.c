/* rbfrender's analysis options: shading, colour by attribute, shown fields.
 * --color-by takes a per-particle quantity the particle set carries (x, y, z,
 * value, radius) or a column of the file, which the reader keeps as the
 * particles' attribute (rbf_read_options.attribute_column); the colour map is
 * any --colormap name or ParaView file. */
#include "analysis_options.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "attribute_magnitude.h"
#include "attribute_scale.h"
#include "cli_parse.h"
#include "param_options.h"
#include "tfn_colormap.h"

const char rbft_analysis_usage[] =
    "Analysis (off by default):\n"
    "  --light             Blinn-Phong shading from the analytic gradient, headlight\n"
    "  --light-dir X,Y,Z   direction towards the light (implies --light)\n"
    "  --ambient A --diffuse D --specular S --shininess N   (0.25, 0.75, 0.3, 24)\n"
    "  --color-by Q        colour by the kernel-weighted per-particle quantity Q:\n"
    "                      x | y | z | value | radius, or any column of the file (a\n"
    "                      LAMMPS dump or extended-XYZ column, PDB bfactor | occupancy |\n"
    "                      charge, .gro vx | vy | vz, an HDF5 dataset, NAME[k] for a\n"
    "                      component), or a magnitude: '|A,B,C|' of columns A, B, C,\n"
    "                      '|v|' of vx, vy, vz (else v[0..2]); opacity from the field\n"
    "  --color-map M       its colour map (viridis, ... or PATH.json[:MAP]; default viridis)\n"
    "  --color-range LO:HI its value range (default: the quantity's min:max)\n"
    "  --color-scale S     linear (default) | log (values <= 0 take the low end's\n"
    "                      colour) | symlog (linear within +-T, log outside)\n"
    "  --color-linthresh T symlog's T > 0 (default: 1/100 of the range's largest |end|)\n"
    "  --fields LIST       show only these fields (comma-separated ids), no rebuild\n"
    "  --spheres S         opaque balls of radius S r_i (0 < S <= sigma) inside the volume\n"
    "  --sphere-fields LIST  balls for these fields only (comma-separated ids; default all)\n"
    "  --sphere-color R,G,B  one ball colour for every field (default: each field's\n"
    "                      colour-map colour at its top)\n";

static const struct {
    const char *name;
    int has_arg;
} names[] = {{"light", 0},     {"light-dir", 1}, {"ambient", 1},   {"diffuse", 1},
             {"specular", 1},  {"shininess", 1}, {"color-by", 1},  {"color-map", 1},
             {"color-range", 1}, {"color-scale", 1}, {"color-linthresh", 1}, {"fields", 1}, {"spheres", 1}, {"sphere-fields", 1},
             {"sphere-color", 1}};

static int builtin_quantity(const char *q)
{
    static const char *const names[] = {"x", "y", "z", "value", "radius"};
    for (size_t k = 0; k < sizeof names / sizeof *names; ++k)
        if (strcmp(q, names[k]) == 0)
            return (int)k;
    return -1;
}

const char *rbft_analysis_column(const char *color_by)
{
    return color_by && color_by[0] && builtin_quantity(color_by) < 0 ? color_by : NULL;
}

int rbft_analysis_is_option(const char *name, int *has_arg)
{
    for (size_t i = 0; i < sizeof names / sizeof *names; ++i)
        if (strcmp(name, names[i].name) == 0) {
            *has_arg = names[i].has_arg;
            return 1;
        }
    return 0;
}

static rbft_status bad(rbft_error *err, const char *name, const char *arg, const char *want)
{
    return rbft_fail(err, RBFT_ERR_ARGUMENT, "bad value '%s' for --%s: %s", arg, name, want);
}

rbft_status rbft_analysis_option(rbft_analysis *a, rbf_render_params *p, const char *name,
                                 const char *arg, rbft_error *err)
{
    double v[3];
    if (strcmp(name, "light") == 0) {
        p->lighting = 1;
    } else if (strcmp(name, "light-dir") == 0) {
        if (!rbft_parse_vec(arg, 3, v) || (v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0))
            return bad(err, name, arg, "expected X,Y,Z, not all 0");
        for (int k = 0; k < 3; ++k)
            p->light_dir[k] = (float)v[k];
        p->lighting = 1;
    } else if (strcmp(name, "ambient") == 0 || strcmp(name, "diffuse") == 0 ||
               strcmp(name, "specular") == 0 || strcmp(name, "shininess") == 0) {
        char opt[32];
        snprintf(opt, sizeof opt, "--%s", name);
        return rbft_parse_param(p, name, opt, arg, err); /* the library's range */
    } else if (strcmp(name, "color-by") == 0) {
        if (!arg || !arg[0] || strlen(arg) >= sizeof a->color_by)
            return bad(err, name, arg ? arg : "", "expected x, y, z, value, radius, a column "
                       "name or |A,B,C| (at most 31 characters)");
        if (arg[0] == '|' && !rbft_magnitude_parse(arg, NULL, NULL))
            return bad(err, name, arg, "a magnitude is |NAME| or |A,B,C| (2 to 4 column "
                       "names, comma-separated, no spaces)");
        strcpy(a->color_by, arg);
    } else if (strcmp(name, "color-map") == 0) {
        if (strlen(arg) >= sizeof a->color_map)
            return bad(err, name, arg, "too long");
        strcpy(a->color_map, arg);
    } else if (strcmp(name, "color-range") == 0) {
        char *end = NULL;
        const float lo = strtof(arg, &end);
        if (!end || *end != ':' || !rbft_parse_float(end + 1, &a->range[1]) || !(lo < a->range[1]))
            return bad(err, name, arg, "expected LO:HI with LO < HI");
        a->range[0] = lo;
        a->range_set = 1;
    } else if (strcmp(name, "color-scale") == 0) {
        const int k = rbft_scale_from_name(arg);
        if (k < 0)
            return bad(err, name, arg ? arg : "", "expected linear, log or symlog");
        a->scale = k;
    } else if (strcmp(name, "color-linthresh") == 0) {
        float t;
        if (!rbft_parse_float(arg, &t) || !(t > 0.0f) || !isfinite(t))
            return bad(err, name, arg, "expected a finite number > 0");
        a->linthresh = t;
        a->linthresh_set = 1;
    } else if (strcmp(name, "spheres") == 0) {
        return rbft_parse_param(p, "sphere_scale", "--spheres", arg, err);
    } else if (strcmp(name, "sphere-color") == 0) {
        if (!rbft_parse_vec(arg, 3, v) || v[0] < 0.0 || v[1] < 0.0 || v[2] < 0.0)
            return bad(err, name, arg, "expected R,G,B, each >= 0");
        for (int m = 0; m < 64; ++m)
            for (int k = 0; k < 3; ++k)
                a->sphere_rgb[3 * m + k] = (float)v[k];
        p->sphere_colors = a->sphere_rgb;
    } else if (strcmp(name, "fields") == 0 || strcmp(name, "sphere-fields") == 0) {
        uint64_t mask = 0;
        const char *s = arg;
        for (;;) {
            char *end = NULL;
            const long m = strtol(s, &end, 10);
            if (end == s || m < 0 || m > 63)
                return bad(err, name, arg, "expected field ids in [0, 63], comma-separated");
            mask |= (uint64_t)1 << m;
            if (*end == '\0')
                break;
            if (*end != ',')
                return bad(err, name, arg, "expected field ids in [0, 63], comma-separated");
            s = end + 1;
        }
        *(name[0] == 'f' ? &p->visible_fields : &p->sphere_fields) = mask;
    } else {
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "unknown analysis option --%s", name);
    }
    return RBFT_OK;
}

rbft_status rbft_analysis_apply(rbft_analysis *a, const rbft_particles *p, rbf_scene *scene,
                                rbf_render_params *params, rbft_error *err)
{
    if (!a || !p || !scene || !params)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "rbft_analysis_apply: NULL argument");
    if (!a->color_by[0])
        return RBFT_OK;
    const int q = builtin_quantity(a->color_by);
    if (q < 0 && !p->attribute)
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "--color-by '%s': the particles carry no such column (built-in scenes "
                         "and .rbfp files have x, y, z, value, radius; a file's columns are read "
                         "when --color-by names them)", a->color_by);
    free(a->attribute);
    a->attribute = malloc((p->n ? p->n : 1) * sizeof *a->attribute);
    if (!a->attribute)
        return rbft_fail(err, RBFT_ERR_MEMORY, "cannot allocate %zu attribute values", p->n);
    double lo = 0.0, hi = 0.0, plo = 0.0, phi = 0.0; /* min:max; of the values > 0 */
    size_t num_pos = 0, num_clamped = 0;
    for (size_t i = 0; i < p->n; ++i) {
        float v;
        switch (q) {
        case 0: v = p->xyz[3 * i]; break;
        case 1: v = p->xyz[3 * i + 1]; break;
        case 2: v = p->xyz[3 * i + 2]; break;
        case 3: v = p->values ? p->values[i] : p->value; break;
        case 4: v = p->radii ? p->radii[i] : p->radius; break;
        default: v = p->attribute[i]; break;
        }
        a->attribute[i] = v;
        lo = i == 0 || v < lo ? v : lo;
        hi = i == 0 || v > hi ? v : hi;
        if (v > 0.0f) {
            plo = num_pos == 0 || v < plo ? v : plo;
            phi = num_pos == 0 || v > phi ? v : phi;
            ++num_pos;
        }
    }
    if (p->n > 0 && lo == hi)
        fprintf(stderr, "warning: --color-by '%s' is %g for every particle: one colour, the "
                "map's middle unless --color-range says otherwise\n", a->color_by, lo);
    if (a->scale == RBFT_SCALE_LOG) {
        if (a->range_set && !(a->range[0] > 0.0f))
            return rbft_fail(err, RBFT_ERR_ARGUMENT, "--color-range %g:%g: under --color-scale "
                             "log the low end must be > 0", (double)a->range[0],
                             (double)a->range[1]);
        if (!a->range_set && num_pos == 0 && p->n > 0)
            return rbft_fail(err, RBFT_ERR_ARGUMENT, "--color-by '%s' --color-scale log: no "
                             "value is > 0 (min %g, max %g); try --color-scale symlog",
                             a->color_by, lo, hi);
        if (!a->range_set)
            lo = plo, hi = phi;
    }
    if (a->range_set)
        lo = a->range[0], hi = a->range[1];
    if (a->scale == RBFT_SCALE_SYMLOG && !a->linthresh_set) {
        const double big = fabs(lo) > fabs(hi) ? fabs(lo) : fabs(hi);
        a->linthresh = big > 0.0 ? (float)(big / 100.0) : 1.0f;
    }
    {
        const double t_low = a->scale == RBFT_SCALE_LOG ? lo : -HUGE_VAL;
        double t0, t1;
        for (size_t i = 0; i < p->n; ++i) {
            double v = a->attribute[i];
            if (a->scale == RBFT_SCALE_LOG && !(v > 0.0)) {
                v = t_low; /* log of <= 0: the low end's colour */
                ++num_clamped;
            }
            a->attribute[i] = (float)rbft_scale_forward(a->scale, a->linthresh, v);
        }
        if (num_clamped)
            fprintf(stderr, "warning: --color-by '%s' --color-scale log: %zu of %zu values are "
                    "<= 0 and take the colour of the low end %g\n", a->color_by, num_clamped,
                    p->n, lo);
        t0 = rbft_scale_forward(a->scale, a->linthresh, lo);
        t1 = rbft_scale_forward(a->scale, a->linthresh, hi);
        if (!(t1 > t0)) { /* a constant quantity: a range centred on it */
            t0 -= 0.5;
            t1 = t0 + 1.0;
            lo = rbft_scale_inverse(a->scale, a->linthresh, t0);
            hi = rbft_scale_inverse(a->scale, a->linthresh, t1);
        }
        a->shown_range[0] = (float)lo;
        a->shown_range[1] = (float)hi;
        const rbf_status set = rbf_scene_set_attribute(scene, a->attribute, p->n);
        if (set != RBF_OK) /* passed up as it is: the library names what was wrong */
            return rbft_fail(err, set, "rbf_scene_set_attribute: %s", rbf_last_error());
        int n = 0;
        rbft_status st = rbft_colormap_entry(a->color_map[0] ? a->color_map : "viridis",
                                             (float)t0, (float)t1, 1.0f, a->map_pts, &n, err);
        if (st != RBFT_OK)
            return st;
        a->map.num_points = n;
    }
    a->map.points = a->map_pts;
    params->attribute_colormap = &a->map;
    return RBFT_OK;
}

int rbft_analysis_cpk_balls(rbft_analysis *a, rbf_render_params *params,
                            const rbft_particles *p)
{
    float rgb[3];
    if (!a || !params || !p || !(params->sphere_scale > 0.0f) || params->sphere_colors ||
        p->num_fields < 1 || p->num_fields > RBFT_MAX_FIELDS)
        return 0;
    for (uint32_t f = 0; f < p->num_fields; ++f) /* every field an element ("X": unknown) */
        if (!rbft_element_rgb(p->field_names[f], rgb) && strcmp(p->field_names[f], "X") != 0)
            return 0;
    for (uint32_t f = 0; f < p->num_fields; ++f) {
        rbft_element_rgb(p->field_names[f], rgb);
        memcpy(a->sphere_rgb + 3 * f, rgb, sizeof rgb);
    }
    params->sphere_colors = a->sphere_rgb;
    return 1;
}

int rbft_analysis_wants_balls(const char *const *names, const char *const *args, int count,
                              int *colored)
{
    int balls = 0;
    *colored = 0;
    for (int i = 0; i < count; ++i) {
        if (strcmp(names[i], "spheres") == 0)
            balls = args[i] && strtof(args[i], NULL) > 0.0f;
        if (strcmp(names[i], "sphere-color") == 0)
            *colored = 1;
    }
    return balls;
}

void rbft_analysis_free(rbft_analysis *a)
{
    free(a->attribute);
    memset(a, 0, sizeof *a);
}
