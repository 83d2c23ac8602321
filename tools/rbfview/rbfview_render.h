/* rbfview: the render thread. The UI submits jobs (the newest pending job
 * replaces an older one that has not started) and takes finished frames; the
 * thread renders with rbf_render and converts the framebuffer to display
 * pixels. A job at scale k renders width/k x height/k with dt times dt_factor
 * (progressive refinement while the camera moves); scale 1 and dt_factor 1 is
 * the full-quality frame, whose float pixels stay available for a screenshot. */
#ifndef RBFVIEW_RENDER_H
#define RBFVIEW_RENDER_H

#include <stdint.h>

#include "rbfvol.h"
#include "scenes.h"

typedef struct rbfv_job {
    rbf_camera camera;
    rbft_tfns tfns;
    rbf_render_params params; /* the full-quality parameters */
    int scale;                /* >= 1 */
    float dt_factor;          /* >= 1 */
    uint64_t generation;      /* the UI's state counter, handed back with the frame */
} rbfv_job;

typedef struct rbfv_frame {
    int width, height; /* rendered size */
    uint32_t *argb;    /* width x height 0xAARRGGBB, composited over the background,
                          sRGB-encoded; owned by the caller of rbfv_renderer_take */
    size_t capacity;   /* pixels argb can hold */
    rbf_render_stats stats;
    rbf_status status; /* of rbf_render; message below */
    char message[256];
    uint64_t generation;
    int scale;
    float dt_factor;
    unsigned plans;    /* with a target error: plans made so far (a plan is kept while it
                          holds: rbf_error_plan_still_valid) */
} rbfv_frame;

typedef struct rbfv_renderer rbfv_renderer;

/* notify(user) is called from the render thread after each frame (e.g. to
 * wake the UI's event loop). Returns NULL if the thread cannot start. */
rbfv_renderer *rbfv_renderer_create(void (*notify)(void *user), void *user);
/* Waits for the frame in progress, stops the thread, frees everything. */
void rbfv_renderer_destroy(rbfv_renderer *r);
/* Waits until the thread is idle, then drops any pending job and renders
 * scene from now on (NULL: nothing). The caller keeps ownership of scene and
 * must not change or free it while it is set. */
void rbfv_renderer_set_scene(rbfv_renderer *r, const rbf_scene *scene);
void rbfv_renderer_submit(rbfv_renderer *r, const rbfv_job *job);
/* If a frame finished since the last call, copies it into *out (growing
 * out->argb as needed) and returns 1; else 0. -1: out of memory. */
int rbfv_renderer_take(rbfv_renderer *r, rbfv_frame *out);
/* Waits until no job is pending or running. */
void rbfv_renderer_wait_idle(rbfv_renderer *r);
/* After rbfv_renderer_wait_idle: the float RGBA pixels of the last
 * full-quality frame if its generation is `generation` (else NULL), valid
 * until the next submit. */
const float *rbfv_renderer_full_pixels(rbfv_renderer *r, uint64_t generation, int *width,
                                       int *height);

#endif
