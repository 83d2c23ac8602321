/* Reusing a plan (plan_reuse.h): a plan's settings were chosen from pilots of
 * one scene, camera and set of parameters; the frames of a trajectory or an
 * orbit that keep the scene's scale, the camera's distance and every other
 * input render them as they are, and a frame that changes them plans again. */
#include <math.h>
#include <string.h>

#include "frame/frame.h"
#include "frame/framebuffer.h"
#include "planner/plan_reuse.h"
#include "planner/screen_radius.h"
#include "runtime/error.h"
#include "scene/scene.h"

rbf_status rbf_check_planned_render(const rbf_scene *scene, const rbf_camera *camera,
                                    const rbf_tfn *tfns, int num_tfns,
                                    const rbf_render_params *in)
{
    if (!in) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "params is NULL");
    const double target = in->target_error;
    /* in float, as the field is: the double 1e-6 is above the float 1e-6 */
    if (!(in->target_error >= RBF_TARGET_ERROR_MIN && in->target_error <= 1.0f))
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "target_error = %.9g must be in [1e-6, 1]", target);
    rbf_render_params c = *in;
    c.target_error = 0.0f;
    c.width = c.height = 1;
    rbf_framebuffer probe = {1, 1, NULL};
    float px[4];
    probe.rgba = px;
    return rbf_check_render_args(scene, camera, tfns, num_tfns, &c, &probe, NULL);
}

/* FNV-1a over bytes */
static uint64_t hash_bytes(uint64_t h, const void *data, size_t n)
{
    const unsigned char *b = (const unsigned char *)data;
    for (size_t i = 0; i < n; ++i)
        h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

static uint64_t hash_tfn(uint64_t h, const rbf_tfn *t)
{
    h = hash_bytes(h, &t->num_points, sizeof t->num_points);
    for (int i = 0; i < t->num_points; ++i) {
        h = hash_bytes(h, &t->points[i].x, sizeof(float));
        h = hash_bytes(h, t->points[i].rgba, 4 * sizeof(float));
    }
    return h;
}

/* The transfer functions and every parameter that changes the image except
 * the four the plan chooses (threads, tile size, backend and counting do not
 * change it), field by field: a struct's padding is not hashed. */
static uint64_t fingerprint(const rbf_scene *scene, const rbf_tfn *tfns, int num_tfns,
                            const rbf_render_params *p)
{
    uint64_t h = 14695981039346656037ull;
#define H(field) h = hash_bytes(h, &p->field, sizeof p->field)
    H(width); H(height); H(kappa); H(opacity_scale); H(buffer_len); H(kernel); H(lighting);
    H(light_dir); H(ambient); H(diffuse); H(specular); H(shininess); H(visible_fields);
    H(sphere_scale); H(sphere_fields); H(target_error); H(adaptive_steps);
    H(amplitude_tolerance);
#undef H
    h = hash_bytes(h, &num_tfns, sizeof num_tfns);
    for (int m = 0; m < num_tfns; ++m)
        h = hash_tfn(h, &tfns[m]);
    const int colormap = p->attribute_colormap != NULL, colors = p->sphere_colors != NULL;
    h = hash_bytes(h, &colormap, sizeof colormap);
    if (colormap)
        h = hash_tfn(h, p->attribute_colormap);
    h = hash_bytes(h, &colors, sizeof colors);
    if (colors)
        h = hash_bytes(h, p->sphere_colors, 3 * sizeof(float) * scene->p.num_fields);
    return h;
}

static double box_diagonal(const rbf_particles *q)
{
    double d2 = 0.0;
    for (int a = 0; a < 3; ++a)
        d2 += ((double)q->hi[a] - q->lo[a]) * ((double)q->hi[a] - q->lo[a]);
    return sqrt(d2);
}

/* A pixel's width (world units) at the centre of the box of the particle
 * centres: the camera's distance, field of view and the image height in one. */
static double pixel_footprint(const rbf_scene *scene, const rbf_camera *camera, int height)
{
    if (camera->projection == RBF_ORTHOGRAPHIC)
        return camera->height / height;
    double d2 = 0.0;
    for (int a = 0; a < 3; ++a) {
        const double c = scene->p.center[a] + 0.5 * ((double)scene->p.lo[a] + scene->p.hi[a]);
        d2 += (c - camera->eye[a]) * (c - camera->eye[a]);
    }
    return 2.0 * sqrt(d2) * tan(0.5 * camera->fovy_degrees * 3.14159265358979323846 / 180.0) /
           height;
}

void rbf_plan_record_context(rbf_error_plan *plan, const rbf_scene *scene,
                             const rbf_camera *camera, const rbf_tfn *tfns, int num_tfns,
                             const rbf_render_params *in)
{
    plan->width = in->width;
    plan->height = in->height;
    plan->fingerprint = fingerprint(scene, tfns, num_tfns, in);
    plan->num_particles = scene->p.n;
    plan->num_fields = scene->p.num_fields;
    plan->extent = box_diagonal(&scene->p);
    plan->max_radius = scene->p.max_radius;
    plan->abs_value_sum = scene->abs_value_sum;
    plan->abs_column_sum = scene->abs_column_sum;
    plan->footprint = pixel_footprint(scene, camera, in->height);
}

/* a and b within RBF_PLAN_TOLERANCE of each other, relative (both 0 is equal) */
static int close_to(double a, double b)
{
    return fabs(a - b) <= RBF_PLAN_TOLERANCE * fmax(fabs(a), fabs(b));
}

/* The first rule `now` breaks against `plan`, or NULL. */
static const char *broken_rule(const rbf_error_plan *plan, const rbf_error_plan *now)
{
    if (now->width != plan->width || now->height != plan->height)
        return "the image size changed";
    if (now->fingerprint != plan->fingerprint)
        return "the transfer functions or parameters changed";
    if (now->num_particles != plan->num_particles || now->num_fields != plan->num_fields)
        return "the number of particles or fields changed";
    if (!close_to(now->extent, plan->extent))
        return "the scene's extent changed";
    if (!close_to(now->max_radius, plan->max_radius))
        return "the largest radius changed";
    if (!close_to(now->abs_value_sum, plan->abs_value_sum) ||
        !close_to(now->abs_column_sum, plan->abs_column_sum))
        return "the particles' values changed";
    if (!close_to(now->footprint, plan->footprint))
        return "the camera's distance or zoom changed";
    return NULL;
}

rbf_status rbf_error_plan_still_valid(const rbf_error_plan *plan, const rbf_scene *scene,
                                      const rbf_camera *camera, const rbf_tfn *tfns,
                                      int num_tfns, const rbf_render_params *params, int *valid,
                                      const char **reason)
{
    if (!plan) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "plan is NULL");
    if (!valid) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "valid is NULL");
    *valid = 0;
    if (reason)
        *reason = NULL;
    if (!(plan->target > 0.0) || plan->width < 1 || plan->height < 1)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "plan was not made by rbf_plan_target_error");
    rbf_status st = rbf_check_planned_render(scene, camera, tfns, num_tfns, params);
    if (st)
        return st;
    rbf_error_plan now;
    memset(&now, 0, sizeof now);
    rbf_plan_record_context(&now, scene, camera, tfns, num_tfns, params);
    const char *why = broken_rule(plan, &now);
    /* dt was chosen from the smallest radius on screen: a smaller particle on
     * screen needs a finer one (only the particles below it are tested) */
    if (!why && rbf_min_radius_on_screen(scene, camera, params, params->width, params->height,
                                         plan->sigma, plan->min_radius) < plan->min_radius)
        why = "a particle smaller than the planned smallest radius on screen is reached";
    *valid = why == NULL;
    if (reason)
        *reason = why;
    return rbf_ok();
}
