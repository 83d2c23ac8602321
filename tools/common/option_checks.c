/* Render values refused when the options are read, in the options' own terms,
 * instead of by rbf_render after the file is loaded (with API wording and
 * exit 1). The ranges are the library's (lib/frame/frame.c rbf_check_render_args). */
#include "option_checks.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "analysis_options.h"
#include "param_options.h"

static int find(const rbft_cli_analysis *an, const char *name)
{
    for (int i = 0; an && i < an->count; ++i)
        if (strcmp(an->name[i], name) == 0)
            return i;
    return -1;
}

static rbft_status check_values(const rbft_desc *cli, rbft_error *err)
{
    const rbf_render_params *p = &cli->params;
    const rbft_set s = cli->set;
    rbft_status st = rbft_check_param_items(cli, 0, err); /* the library's ranges */
    if (st != RBFT_OK)
        return st;
    if (rbft_set_has(s, RBFT_SET_ADAPTIVE_STEPS) && p->adaptive_steps > 1.0f &&
        p->adaptive_steps < 3.0f)
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "--adaptive-steps %g has no effect: the step widths are powers of 3 "
                         "(use 3, 9, 27, ..., or 0 for every step)",
                         (double)p->adaptive_steps);
    return RBFT_OK;
}

/* Options whose effect --mode projection does not have: it sums the column
 * density of all fields and maps it with its own colour map. */
static rbft_status check_projection(const rbft_desc *cli, const rbft_cli_analysis *an,
                                    rbft_error *err)
{
    static const struct {
        int bit;
        const char *name;
    } bits[] = {{RBFT_SET_COLORMAP, "--colormap"}, {RBFT_SET_RANGE, "--range"},
                {RBFT_SET_LOG, "--log"},           {RBFT_SET_DT, "--dt"},
                {RBFT_SET_OPACITY, "--opacity"},   {RBFT_SET_ALPHA_EXT, "--alpha-ext"},
                {RBFT_SET_TARGET_ERROR, "--target-error"}, {RBFT_SET_REFERENCE, "--reference"},
                {RBFT_SET_ADAPTIVE_STEPS, "--adaptive-steps"},
                {RBFT_SET_AMPLITUDE_TOLERANCE, "--amplitude-tolerance"}};
    static const char why[] = "has no effect with --mode projection (column density of all "
                              "fields, its own colour map: see --projection-scale)";
    for (size_t k = 0; k < sizeof bits / sizeof bits[0]; ++k)
        if (rbft_set_has(cli->set, bits[k].bit))
            return rbft_fail(err, RBFT_ERR_ARGUMENT, "%s %s", bits[k].name, why);
    if (an && an->count > 0) /* every analysis option is a volume feature */
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "--%s %s", an->name[0], why);
    return RBFT_OK;
}

/* The values a scene file gave (the command line's are checked above): named
 * by their key, not by an option the user did not give. */
static rbft_status check_file_values(const rbft_desc *cli, const rbft_desc *final,
                                     rbft_error *err)
{
    const rbf_render_params *p = &final->params;
    if (!rbft_set_has(cli->set, RBFT_SET_SIGMA) && !(p->sigma > 0.0f && p->sigma <= 1000.0f))
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "render.sigma %g (scene file): the support (in radii) must be in "
                         "(0, 1000]",
                         (double)p->sigma);
    if (!rbft_set_has(cli->set, RBFT_SET_KAPPA) && !(p->kappa > 0.0f && isfinite(p->kappa)))
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "render.kappa %g (scene file): must be finite and > 0", (double)p->kappa);
    if (!rbft_set_has(cli->set, RBFT_SET_DT) && !(p->dt > 0.0f && isfinite(p->dt)))
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "render.dt %g (scene file): the sample spacing must be finite and > 0",
                         (double)p->dt);
    return RBFT_OK;
}

rbft_status rbft_check_render_options(const rbft_desc *cli, const rbft_desc *final,
                                      const rbft_cli_analysis *an, rbft_error *err)
{
    rbft_status st = check_values(cli, err);
    if (st == RBFT_OK)
        st = check_file_values(cli, final, err);
    rbft_analysis scratch;
    rbf_render_params p = final->params;
    int by;
    if (st != RBFT_OK)
        return st;
    memset(&scratch, 0, sizeof scratch);
    p.sphere_scale = 0.0f;
    for (int i = 0; an && i < an->count; ++i)
        if ((st = rbft_analysis_option(&scratch, &p, an->name[i], an->arg[i], err)) != RBFT_OK)
            return st;
    if (final->projection_mode && (st = check_projection(cli, an, err)) != RBFT_OK)
        return st;
    if (p.sphere_scale > p.sigma && !(final->params.target_error > 0.0f))
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "--spheres %g: a ball must lie inside its particle's support: at most "
                         "--sigma (%g)",
                         (double)p.sphere_scale, (double)p.sigma);
    by = find(an, "color-by") >= 0 ||
         (rbft_set_has(final->set, RBFT_SET_COLOR_BY) && final->color_by[0]);
    if (!by && find(an, "color-map") >= 0)
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "--color-map colours the --color-by quantity and has no effect without "
                         "--color-by (the fields' colour maps are --colormap)");
    if (!by && find(an, "color-range") >= 0)
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "--color-range is the --color-by quantity's range and has no effect "
                         "without --color-by (the fields' range is --range)");
    if (!by && (find(an, "color-scale") >= 0 || find(an, "color-linthresh") >= 0))
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "--color-scale and --color-linthresh scale the --color-by quantity and "
                         "have no effect without --color-by (the fields' log scale is --log)");
    return RBFT_OK;
}

rbft_status rbft_check_field_ids(const rbft_cli_analysis *an, const rbft_particles *p,
                                 rbft_error *err)
{
    static const char *const opts[2] = {"fields", "sphere-fields"};
    for (int k = 0; k < 2; ++k) {
        const int i = find(an, opts[k]);
        rbft_analysis scratch;
        rbf_render_params q = rbf_render_params_default();
        uint64_t mask;
        char list[256];
        size_t len = 0;
        if (i < 0)
            continue;
        memset(&scratch, 0, sizeof scratch);
        if (rbft_analysis_option(&scratch, &q, an->name[i], an->arg[i], err) != RBFT_OK)
            return err ? err->status : RBFT_ERR_ARGUMENT;
        mask = k == 0 ? q.visible_fields : q.sphere_fields;
        if (p->num_fields >= 64 || (mask >> p->num_fields) == 0)
            continue;
        list[0] = '\0';
        for (uint32_t f = 0; f < p->num_fields && len + 40 < sizeof list; ++f) {
            int w = snprintf(list + len, sizeof list - len, "%s%u%s%s", f ? ", " : "", f,
                             p->field_names[f][0] ? " " : "", p->field_names[f]);
            len += w > 0 ? (size_t)w : 0;
        }
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "--%s %s: the particles have %u field%s (%s%s)",
                         opts[k], an->arg[i], p->num_fields, p->num_fields == 1 ? "" : "s",
                         list, len + 40 >= sizeof list ? ", ..." : "");
    }
    return RBFT_OK;
}
