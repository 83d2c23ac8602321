#include "frame/frame.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camera/camera.h"
#include "runtime/error.h"
#include "frame/framebuffer.h"
#include "frame/kernel_shape.h"
#include "frame/rays.h"
#include "frame/truncation.h"
#include "scene/scene.h"

static int finite_nonneg(float v) { return isfinite(v) && v >= 0.0f; }

/* Shading, attribute colouring and the field subset. */
static rbf_status check_analysis_params(const rbf_scene *scene, const rbf_render_params *p)
{
    if (p->sphere_scale > 0.0f && p->sphere_scale > p->sigma)
        return rbf_fail(RBF_ERR_BAD_PARAMETER, "sphere_scale = %g must be <= sigma = %g: a sphere "
                        "must lie inside its particle's support (the volume's box bounds both)",
                        (double)p->sphere_scale, (double)p->sigma);
    const uint32_t nfs = scene->p.num_fields;
    if (p->sphere_scale > 0.0f && nfs < 64 && (p->sphere_fields >> nfs) != 0)
        return rbf_fail(RBF_ERR_BAD_PARAMETER,
                        "sphere_fields = 0x%llx names a field >= num_fields = %u",
                        (unsigned long long)p->sphere_fields, nfs);
    if (p->sphere_scale > 0.0f && p->sphere_colors)
        for (uint32_t i = 0; i < 3 * (nfs < 64 ? nfs : 64); ++i)
            if (!finite_nonneg(p->sphere_colors[i]))
                return rbf_fail(RBF_ERR_BAD_PARAMETER,
                                "sphere_colors[%u] (field %u) = %g must be finite and >= 0", i,
                                i / 3, (double)p->sphere_colors[i]);
    if (p->attribute_colormap) {
        rbf_status st = rbf_tfn_validate(p->attribute_colormap, 0);
        if (st) {
            char why[256];
            snprintf(why, sizeof why, "%s", rbf_last_error());
            return rbf_fail(st, "attribute_colormap: %s", why);
        }
        if (!scene->p.attribute)
            return rbf_fail(RBF_ERR_BAD_PARAMETER, "attribute_colormap is set but the scene has no "
                            "attribute (rbf_scene_set_attribute, then commit)");
    }
    const uint32_t nf = scene->p.num_fields;
    if (nf < 64 && (p->visible_fields >> nf) != 0)
        return rbf_fail(RBF_ERR_BAD_PARAMETER,
                        "visible_fields = 0x%llx names a field >= num_fields = %u",
                        (unsigned long long)p->visible_fields, nf);
    return RBF_OK;
}

void rbf_light_direction(const rbf_render_params *p, const rbf_camera *camera, double l[3])
{
    double n = 0.0;
    for (int a = 0; a < 3; ++a) {
        l[a] = p->light_dir[a];
        n += l[a] * l[a];
    }
    if (n == 0.0) /* headlight: from the eye along the view axis */
        for (int a = 0; a < 3; ++a) {
            l[a] = camera->eye[a] - camera->look_at[a];
            n += l[a] * l[a];
        }
    n = sqrt(n);
    for (int a = 0; a < 3; ++a)
        l[a] /= n;
}

void rbf_sphere_color(const rbf_render_params *p, const rbf_tfn *tfns, uint32_t m, float rgb[3])
{
    /* default: the field's transfer-function colour at its last point (a solid
     * per-element map gives the element's colour) */
    const float *c = p->sphere_colors ? p->sphere_colors + 3 * m
                                      : tfns[m].points[tfns[m].num_points - 1].rgba;
    for (int ch = 0; ch < 3; ++ch)
        rgb[ch] = c[ch];
}

int rbf_field_is_sphere(const rbf_render_params *p, uint32_t m)
{
    return p->sphere_fields == 0 || (m < 64 && (p->sphere_fields >> m & 1u));
}

int rbf_field_shown(const rbf_render_params *p, uint32_t m)
{
    return p->visible_fields == 0 || (m < 64 && (p->visible_fields >> m & 1u));
}

rbf_status rbf_check_committed(const rbf_scene *scene)
{
    if (!scene->committed)
        return rbf_fail(RBF_ERR_NOT_COMMITTED, "scene has %s: call rbf_scene_commit first",
                        scene->builds ? "changed since its last commit" : "never been committed");
    return RBF_OK;
}

rbf_status rbf_check_committed_size(const rbf_scene *scene, int width, int height)
{
    const rbf_status st = rbf_check_committed(scene);
    return st ? st : rbf_check_image_size(width, height);
}

rbf_status rbf_check_render_args(const rbf_scene *scene, const rbf_camera *camera,
                                 const rbf_tfn *tfns, int num_tfns,
                                 const rbf_render_params *p, const rbf_framebuffer *fb,
                                 rbf_frame_view *out)
{
    if (!scene) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "scene is NULL");
    if (!camera) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "camera is NULL");
    if (!tfns) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "tfns is NULL");
    if (!p) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "params is NULL");
    if (!fb) return rbf_fail(RBF_ERR_NULL_ARGUMENT, "framebuffer is NULL");
    rbf_status st = rbf_check_committed_size(scene, p->width, p->height);
    if (st)
        return st;
    if (fb->width != p->width || fb->height != p->height)
        return rbf_fail(RBF_ERR_BAD_IMAGE_SIZE, "framebuffer is %d x %d but params ask for %d x %d",
                        fb->width, fb->height, p->width, p->height);
    if ((st = rbf_params_check(p, RBF_PARAM_VOLUME))) /* every row's range (lib/params/params.c) */
        return st;
    if ((st = rbf_scene_check_kappa(scene, p->kappa)))
        return st;
    for (int c = 0; c < 4; ++c)
        if (!isfinite(p->background[c]))
            return rbf_fail(RBF_ERR_BAD_PARAMETER, "background[%d] is not finite", c);
    if ((st = check_analysis_params(scene, p)))
        return st;
    if (num_tfns != (int)scene->p.num_fields)
        return rbf_fail(RBF_ERR_BAD_TRANSFER_FUNCTION,
                        "num_tfns = %d but the scene has %u field(s): one transfer function per field",
                        num_tfns, scene->p.num_fields);
    for (int m = 0; m < num_tfns; ++m)
        if ((st = rbf_tfn_validate(&tfns[m], m)))
            return st;
    /* the camera as given is checked; the frame's view is the camera
     * relative to the scene centre, built here once and passed on */
    rbf_frame_view local;
    rbf_frame_view *v = out ? out : &local;
    if ((st = rbf_camera_check(camera, p->width, p->height)) ||
        (st = rbf_scene_relative_view(scene, camera, p->width, p->height, &v->view)))
        return st;
    rbf_frame_box(scene, p->sigma, v->box_lo, v->box_hi);
    double eye[3];
    for (int a = 0; a < 3; ++a)
        eye[a] = camera->eye[a] - scene->p.center[a];
    return rbf_check_sample_range(&v->view, eye, v->box_lo, v->box_hi, p->dt);
}

rbf_status rbf_scene_relative_view(const rbf_scene *scene, const rbf_camera *camera, int width,
                                   int height, rbf_view *view)
{
    rbf_camera rel = *camera;
    for (int a = 0; a < 3; ++a) {
        rel.eye[a] -= scene->p.center[a];
        rel.look_at[a] -= scene->p.center[a];
    }
    return rbf_view_setup(&rel, width, height, view);
}

void rbf_frame_box(const rbf_scene *scene, float sigma, double lo[3], double hi[3])
{
    const rbf_particles *q = &scene->p;
    const double grow = (double)sigma * q->max_radius;
    for (int a = 0; a < 3; ++a) {
        lo[a] = q->lo[a] - grow;
        hi[a] = q->hi[a] + grow;
    }
}

rbf_status rbf_check_sample_range(const rbf_view *view, const double eye[3],
                                  const double lo[3], const double hi[3], float dt)
{
    /* Sample indices are carried in float lanes, counted from the frame's
     * first sample (lib/frame/rays.c): exact below 2^24; and that first index must
     * itself be exact in double. */
    double far = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
        double d2 = 0.0;
        for (int a = 0; a < 3; ++a) {
            double e = ((corner >> a) & 1 ? hi[a] : lo[a]) - eye[a];
            d2 += e * e;
        }
        far = d2 > far ? d2 : far;
    }
    const double near = rbf_view_near(view, lo, hi);
    if (near / dt > 1e15)
        return rbf_fail(RBF_ERR_BAD_DT,
                        "the camera is %g sample spacings (dt = %g) from the data: more than the "
                        "1e15 whose positions double precision resolves",
                        near / dt, (double)dt);
    if ((sqrt(far) - near) / dt > 16000000.0)
        return rbf_fail(RBF_ERR_BAD_DT,
                        "dt = %g is too small: rays would take more than 1.6e7 samples through "
                        "the volume (the range of the sample counters)",
                        (double)dt);
    return RBF_OK;
}

/* The light of lit volumes and of spheres: its direction and the shading
 * coefficients. */
static void set_light(rbf_frame *f, const rbf_render_params *p, const rbf_camera *camera)
{
    double l[3];
    rbf_light_direction(p, camera, l);
    for (int a = 0; a < 3; ++a)
        f->light[a] = (float)l[a];
    f->ambient = p->ambient;
    f->diffuse = p->diffuse;
    f->specular = p->specular;
    f->shininess = p->shininess;
}

rbf_status rbf_frame_prepare(const rbf_scene *scene, const rbf_camera *camera,
                             const rbf_tfn *tfns, int num_tfns, const rbf_render_params *p,
                             const rbf_frame_view *fv, rbf_framebuffer *fb,
                             rbf_frame_storage *out)
{
    memset(out, 0, sizeof *out);
    rbf_frame *f = &out->frame;
    const rbf_particles *q = &scene->p;
    f->view = fv->view;
    rbf_status st;
    out->tables = calloc((size_t)num_tfns, sizeof *out->tables);
    if (!out->tables)
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate transfer function tables");
    /* tables of the shown fields only, in field order; hidden fields map to
     * no buffer and their particles are dropped before any evaluation */
    f->transparent_at_zero = 1;
    int shown = 0;
    for (int m = 0; m < num_tfns; ++m) {
        if (!rbf_field_shown(p, (uint32_t)m)) {
            f->field_slot[m] = RBF_FIELD_HIDDEN;
            f->field_subset = 1;
            continue;
        }
        if ((st = rbf_tfn_table_build(&tfns[m], p->opacity_scale, &out->tables[shown]))) {
            rbf_frame_release(out);
            return st;
        }
        out->num_tables = shown + 1;
        f->transparent_at_zero &= out->tables[shown].transparent_at_zero;
        f->field_slot[m] = (uint32_t)shown++;
    }
    if (p->attribute_colormap) {
        if ((st = rbf_tfn_table_build(p->attribute_colormap, 1.0f, &out->attribute_table))) {
            rbf_frame_release(out);
            return st;
        }
        out->has_attribute_table = 1;
        f->attribute_map = &out->attribute_table;
    }
    for (int a = 0; a < 3; ++a) {
        f->box_lo[a] = fv->box_lo[a];
        f->box_hi[a] = fv->box_hi[a];
    }
    f->p = q;
    f->nodes = scene->bvh.nodes;
    f->width = p->width;
    f->height = p->height;
    f->dt = p->dt;
    f->inv_dt = 1.0f / p->dt;
    f->sigma = p->sigma;
    const rbf_kernel_shape shape = rbf_kernel_shape_of(p->kernel, p->sigma);
    f->kappa = (float)(p->kappa * shape.scale); /* the smooth kernel keeps its peak */
    f->kernel_offset = (float)shape.offset;
    f->alpha_ext = p->alpha_ext;
    /* supports end at d = sigma r, or where exp2(-d^2 log2(e) / 2r^2) would
     * fall below 2^-125 (sigma > 13.2: terms < 1e-37 are dropped) */
    const double s2_underflow = 2.0 * 125.0 / 1.4426950408889634;
    const double s2 = (double)p->sigma * p->sigma;
    f->sigma2_eff = (float)(s2 < s2_underflow ? s2 : s2_underflow);
    /* one radius: the kernel scales positions by sqrt(-a) (simd/kernel/eval_tpl.h, add_row) */
    const float rc = q->radius_const;
    f->table_scale = q->radius ? 1.0f : sqrtf(1.4426950408889634f / (2.0f * rc * rc));
    f->K = p->buffer_len;
    f->num_fields = shown;
    f->tfn = out->tables;
    f->lighting = p->lighting;
    f->channels = 1 + (p->lighting ? 3 : 0) + (f->attribute_map ? 1 : 0);
    if (p->lighting) {
        set_light(f, p, camera);
        /* one radius: the gradient sums run in positions scaled by table_scale */
        f->grad_scale = q->radius ? 1.0f : 1.0f / (f->table_scale * rc * rc);
        f->unlit_ratio = (float)(RBF_UNLIT_RATIO / q->max_radius);
    }
    if (p->sphere_scale > 0.0f) {
        f->spheres = 1;
        f->sphere_scale = p->sphere_scale;
        f->sphere_fields = p->sphere_fields ? p->sphere_fields : ~(uint64_t)0;
        /* rays start kbase samples past the eye (lib/frame/rays.c): t >= 0 from the eye */
        f->sphere_tmin = (float)(-rbf_frame_sample_base(f) * (double)p->dt);
        for (int m = 0; m < num_tfns && m < RBF_FIELDS_MAX; ++m)
            rbf_sphere_color(p, tfns, (uint32_t)m, f->sphere_rgb[m]);
        if (!p->lighting) /* spheres are shaded whether or not the volume is */
            set_light(f, p, camera);
    }
    f->exp_mode = (int)p->exp_mode;
    f->count_work = p->count_work;
    f->rgba = fb->rgba;
    /* per frame, not per ray: it was a tenth of the rays' set-up */
    f->sample_base = rbf_frame_sample_base(f);
    rbf_steps_setup(&f->view, p->width, p->height, p->dt, p->adaptive_steps,
                    p->kernel == RBF_KERNEL_SMOOTH ? 2 : 1, f->sample_base, &f->steps);
    if (p->amplitude_tolerance > 0.0f) {
        out->support_s2 = rbf_support_table(q, tfns, p, f->sigma2_eff);
        if (!out->support_s2) {
            rbf_frame_release(out);
            return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate the particles' supports");
        }
        f->support_s2 = out->support_s2;
    }
    return RBF_OK;
}

rbf_status rbf_frame_clip_to_brick(rbf_frame *f, const rbf_brick_clip *clip,
                                   const rbf_camera *camera, const double center[3])
{
    /* the frame's box becomes the brick's part of the extent: it bounds
     * every sample the brick takes (for the first sample index, the sample
     * range and the culled tiles); each ray's share is rbf_ray_brick_range's */
    double lo[3], hi[3];
    int empty = 0;
    for (int a = 0; a < 3; ++a) {
        lo[a] = clip->lo[a] > clip->ext_lo[a] ? clip->lo[a] : clip->ext_lo[a];
        hi[a] = clip->hi[a] < clip->ext_hi[a] ? clip->hi[a] : clip->ext_hi[a];
        empty |= !(lo[a] <= hi[a]);
    }
    for (int a = 0; a < 3 && empty; ++a) { /* no sample: any box will do */
        lo[a] = clip->lo[a];
        hi[a] = clip->hi[a];
    }
    rbf_status st = rbf_check_sample_range(&clip->view, camera->eye, lo, hi, f->dt);
    if (st)
        return st;
    /* the first sample index from the global extent, the same for every brick
     * (and rbf_render's for the same extent): the rays' float origins, moved
     * there, then round alike in every brick */
    for (int a = 0; a < 3; ++a) {
        f->box_lo[a] = clip->ext_lo[a] - center[a];
        f->box_hi[a] = clip->ext_hi[a] - center[a];
    }
    f->sample_base = rbf_frame_sample_base(f);
    for (int a = 0; a < 3; ++a) {
        f->box_lo[a] = lo[a] - center[a];
        f->box_hi[a] = hi[a] - center[a];
    }
    f->brick = clip;
    f->sphere_tmin = (float)(-f->sample_base * (double)f->dt);
    return RBF_OK;
}

void rbf_frame_release(rbf_frame_storage *s)
{
    if (s->has_attribute_table)
        rbf_tfn_table_free(&s->attribute_table);
    free(s->support_s2);
    for (int m = 0; m < s->num_tables; ++m)
        rbf_tfn_table_free(&s->tables[m]);
    free(s->tables);
    memset(s, 0, sizeof *s);
}
