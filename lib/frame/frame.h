/* Validation of one frame's inputs and their translation into the kernels'
 * rbf_frame (scene-relative camera, sigma-expanded box, classification tables). */
#ifndef RBF_FRAME_H
#define RBF_FRAME_H
#include "kernel_api.h"
#include "rbfvol.h"

typedef struct rbf_frame_storage {
    rbf_frame frame;
    rbf_tfn_table *tables;       /* the shown fields' */
    int num_tables;
    rbf_tfn_table attribute_table;
    int has_attribute_table;
    float *support_s2;           /* amplitude-aware truncation (lib/frame/truncation.h) */
} rbf_frame_storage;

/* Shading: unlit where |grad Phi| <= RBF_UNLIT_RATIO |Phi| / (largest radius). */
#define RBF_UNLIT_RATIO 1e-3

/* The unit direction towards the light: params' light_dir, or the headlight. */
void rbf_light_direction(const rbf_render_params *p, const rbf_camera *camera, double l[3]);
/* Opaque spheres: field m's ball colour (params' sphere_colors, else the
 * transfer function's colour at its last point), and whether field m's
 * particles are balls. */
void rbf_sphere_color(const rbf_render_params *p, const rbf_tfn *tfns, uint32_t m, float rgb[3]);
int rbf_field_is_sphere(const rbf_render_params *p, uint32_t m);
/* Whether params show scene field m. */
int rbf_field_shown(const rbf_render_params *p, uint32_t m);

/* RBF_ERR_NOT_COMMITTED, saying why, unless the (non-NULL) scene is committed:
 * shared by every entry point that renders a scene. */
rbf_status rbf_check_committed(const rbf_scene *scene);
/* rbf_check_committed, then the image size (rbf_check_image_size): how both
 * render calls start once their pointers are checked. */
rbf_status rbf_check_committed_size(const rbf_scene *scene, int width, int height);
/* What rbf_check_render_args derives from a frame's arguments, built once
 * per frame and passed on to rbf_frame_prepare: the view of the camera
 * relative to the scene centre (so the kernels' floats stay small) and the
 * box of the centres grown by sigma times the largest radius, in the same
 * coordinates. */
typedef struct rbf_frame_view {
    rbf_view view;
    double box_lo[3], box_hi[3];
} rbf_frame_view;

/* Checks every argument of rbf_render / rbf_render_reference / rbf_render_grid
 * and, when out is not NULL, leaves there the view and box it checked. */
rbf_status rbf_check_render_args(const rbf_scene *scene, const rbf_camera *camera,
                                 const rbf_tfn *tfns, int num_tfns,
                                 const rbf_render_params *params, const rbf_framebuffer *fb,
                                 rbf_frame_view *out);
/* The (checked) camera relative to the scene centre, viewed at width x height. */
rbf_status rbf_scene_relative_view(const rbf_scene *scene, const rbf_camera *camera, int width,
                                   int height, rbf_view *view);
/* The box of the scene's relative centres grown by sigma times the largest
 * radius (docs/conventions.md "Ray extent"). */
void rbf_frame_box(const rbf_scene *scene, float sigma, double lo[3], double hi[3]);
/* Builds the frame from what rbf_check_render_args accepted and derived. */
rbf_status rbf_frame_prepare(const rbf_scene *scene, const rbf_camera *camera,
                             const rbf_tfn *tfns, int num_tfns, const rbf_render_params *params,
                             const rbf_frame_view *fv, rbf_framebuffer *fb,
                             rbf_frame_storage *out);
void rbf_frame_release(rbf_frame_storage *s);
/* The sample counters' range over the box [lo, hi] seen by view from eye
 * (all in one frame of coordinates): RBF_ERR_BAD_DT, saying why, when float
 * indices would not hold it. */
rbf_status rbf_check_sample_range(const rbf_view *view, const double eye[3],
                                  const double lo[3], const double hi[3], float dt);
/* rbf_render_brick: narrows a prepared frame (without adaptive steps) to the
 * brick's share of each ray; center is the scene's. */
rbf_status rbf_frame_clip_to_brick(rbf_frame *f, const rbf_brick_clip *clip,
                                   const rbf_camera *camera, const double center[3]);

#endif
