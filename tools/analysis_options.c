/* rbfrender's analysis options: shading, colour by attribute, shown fields.
 * --color-by takes a per-particle quantity the particle set carries (x, y, z,
 * value, radius); the colour map is any --colormap name or ParaView file. */
#include "analysis_options.h"

#include <stdlib.h>
#include <string.h>

#include "cli_parse.h"
#include "tfn_colormap.h"

const char rbft_analysis_usage[] =
    "Analysis (off by default):\n"
    "  --light             Blinn-Phong shading from the analytic gradient, headlight\n"
    "  --light-dir X,Y,Z   direction towards the light (implies --light)\n"
    "  --ambient A --diffuse D --specular S --shininess N   (0.25, 0.75, 0.3, 24)\n"
    "  --color-by Q        colour by the kernel-weighted per-particle quantity Q:\n"
    "                      x | y | z | value | radius (opacity still from the field)\n"
    "  --color-map M       its colour map (viridis, ... or PATH.json[:MAP]; default viridis)\n"
    "  --color-range LO:HI its value range (default: the quantity's min:max)\n"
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
             {"color-range", 1}, {"fields", 1}, {"spheres", 1}, {"sphere-fields", 1},
             {"sphere-color", 1}};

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
               strcmp(name, "specular") == 0) {
        float x;
        if (!rbft_parse_float(arg, &x) || x < 0.0f)
            return bad(err, name, arg, "expected a number >= 0");
        *(name[0] == 'a' ? &p->ambient : name[0] == 'd' ? &p->diffuse : &p->specular) = x;
    } else if (strcmp(name, "shininess") == 0) {
        if (!rbft_parse_int(arg, 1, 1024, &p->shininess))
            return bad(err, name, arg, "expected an integer in [1, 1024]");
    } else if (strcmp(name, "color-by") == 0) {
        static const char *const q[] = {"x", "y", "z", "value", "radius"};
        size_t k = 0;
        while (k < 5 && strcmp(arg, q[k]) != 0)
            ++k;
        if (k == 5)
            return bad(err, name, arg, "expected x, y, z, value or radius");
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
    } else if (strcmp(name, "spheres") == 0) {
        if (!rbft_parse_float(arg, &p->sphere_scale) || !(p->sphere_scale > 0.0f))
            return bad(err, name, arg, "expected a ball scale > 0 (and <= sigma)");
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
    if (!a->color_by[0])
        return RBFT_OK;
    a->attribute = malloc(p->n * sizeof *a->attribute);
    if (!a->attribute)
        return rbft_fail(err, RBFT_ERR_MEMORY, "cannot allocate %zu attribute values", p->n);
    float lo = 0.0f, hi = 0.0f;
    for (size_t i = 0; i < p->n; ++i) {
        float v;
        switch (a->color_by[0]) {
        case 'x': v = p->xyz[3 * i]; break;
        case 'y': v = p->xyz[3 * i + 1]; break;
        case 'z': v = p->xyz[3 * i + 2]; break;
        case 'v': v = p->values ? p->values[i] : p->value; break;
        default: v = p->radii ? p->radii[i] : p->radius; break;
        }
        a->attribute[i] = v;
        lo = i == 0 || v < lo ? v : lo;
        hi = i == 0 || v > hi ? v : hi;
    }
    if (rbf_scene_set_attribute(scene, a->attribute, p->n) != RBF_OK)
        return rbft_fail(err, RBFT_ERR_LIBRARY, "rbf_scene_set_attribute: %s", rbf_last_error());
    if (a->range_set)
        lo = a->range[0], hi = a->range[1];
    if (!(hi > lo)) /* a constant quantity: any range holding it */
        hi = lo + 1.0f;
    int n = 0;
    rbft_status st = rbft_colormap_entry(a->color_map[0] ? a->color_map : "viridis", lo, hi, 1.0f,
                                         a->map_pts, &n, err);
    if (st != RBFT_OK)
        return st;
    a->map.points = a->map_pts;
    a->map.num_points = n;
    params->attribute_colormap = &a->map;
    return RBFT_OK;
}

void rbft_analysis_free(rbft_analysis *a)
{
    free(a->attribute);
    memset(a, 0, sizeof *a);
}
