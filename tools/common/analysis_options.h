/* The analysis-feature options of rbfrender (tools/common/analysis_options.c):
 * shading (--light, --light-dir, --ambient, --diffuse, --specular,
 * --shininess), colour by attribute (--color-by, --color-map, --color-range)
 * the shown fields (--fields) and opaque balls (--spheres, --sphere-fields,
 * --sphere-color). */
#ifndef RBFT_ANALYSIS_OPTIONS_H
#define RBFT_ANALYSIS_OPTIONS_H

#include "rbft_error.h"
#include "rbfvol.h"
#include "scenes.h"

typedef struct rbft_analysis {
    char color_by[32];  /* "" off; x | y | z | value | radius, or a file's column */
    char color_map[256];
    int range_set;
    float range[2];
    int scale;          /* rbft_scale (attribute_scale.h): --color-scale */
    int linthresh_set;  /* --color-linthresh given (else 1/100 of the range's largest |end|) */
    float linthresh;    /* symlog's linear threshold, > 0 */
    float shown_range[2]; /* the range the map spans, in the attribute's own units */
    rbf_tfn_point map_pts[RBFT_MAX_TFN_POINTS];
    rbf_tfn map;
    float *attribute;   /* n values, owned */
    float sphere_rgb[64 * 3]; /* --sphere-color, for every field */
} rbft_analysis;

/* The file column --color-by Q needs the reader to keep (the
 * attribute_column read option), or NULL when Q is a built-in quantity (x, y,
 * z, value, radius) or empty. */
const char *rbft_analysis_column(const char *color_by);

/* Usage text of these options. */
extern const char rbft_analysis_usage[];

/* Whether `name` (without "--") is one of these options; has_arg says if it takes one. */
int rbft_analysis_is_option(const char *name, int *has_arg);

/* Applies one option to a and params. RBFT_ERR_ARGUMENT with a message on bad values. */
rbft_status rbft_analysis_option(rbft_analysis *a, rbf_render_params *params, const char *name,
                                 const char *arg, rbft_error *err);

/* With --color-by: computes the attribute from the particles, sets it on the
 * (uncommitted) scene, each value through the scale (--color-scale: under log,
 * values <= 0 are clamped to the range's low end, with a line on stderr), and
 * the colour map over the scaled range (--color-range, default the attribute's
 * min:max, its positive part under log) into params. A constant attribute gets
 * a line on stderr and, without --color-range, a range centred on its value
 * (the map's middle colour). */
rbft_status rbft_analysis_apply(rbft_analysis *a, const rbft_particles *p, rbf_scene *scene,
                                rbf_render_params *params, rbft_error *err);

/* Default ball colours: with spheres on (params->sphere_scale > 0), no
 * --sphere-color, and every field an element (field mode element: names are
 * symbols), each field's balls get the element's CPK (Jmol) colour, the colour
 * of the "cpk" map. Returns 1 if it set params->sphere_colors (into a). */
int rbft_analysis_cpk_balls(rbft_analysis *a, rbf_render_params *params,
                            const rbft_particles *p);

/* Whether the analysis options names[0..count) (args: their values) turn balls
 * on; *colored: --sphere-color was given. */
int rbft_analysis_wants_balls(const char *const *names, const char *const *args, int count,
                              int *colored);

void rbft_analysis_free(rbft_analysis *a);

#endif
