/* The render thread of rbfview (pthreads): one pending job, one thread. */
#define _POSIX_C_SOURCE 200809L
#include "rbfview_render.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "rbfvol_image.h"

/* 2^16 entries: the sRGB curve's steepest slope (12.92) moves the encoded value by
 * at most 0.03 of an 8-bit step between entries, so the window shows what the PNG
 * writer stores but where that lies within 0.03 of a rounding boundary (4096
 * entries: one step off for 5% of values, most in dark tones). */
#define LUT_SIZE 65536
/* plans kept, one per image size: the full frame and the coarse scales */
#define PLANS 8

struct rbfv_renderer {
    pthread_t thread;
    pthread_mutex_t lock;
    pthread_cond_t wake; /* a job or quit */
    pthread_cond_t idle; /* a job finished */
    int quit, has_job, busy;
    rbfv_job pending;
    const rbf_scene *scene;
    void (*notify)(void *);
    void *user;
    /* owned by the thread while busy */
    rbfv_job job;
    rbf_framebuffer *fb_full, *fb_coarse;
    uint8_t lut[LUT_SIZE]; /* linear [0, 1] -> sRGB 8-bit, as the PNG writer encodes */
    /* the finished frame (under lock) */
    rbfv_frame done;
    int fresh;
    uint64_t full_generation;
    int has_full;
    /* --target-error: a plan per image size (the full frame and the coarse ones
     * shown while the camera moves), kept while rbf_error_plan_still_valid holds
     * (the render thread's) */
    rbf_error_plan plan[PLANS];
    int has_plan[PLANS], next_plan;
    unsigned plans;
};

/* The plan slot of p's image size: its own, else the next one round-robin. */
static int plan_slot(rbfv_renderer *r, const rbf_render_params *p)
{
    for (int i = 0; i < PLANS; ++i)
        if (r->has_plan[i] && r->plan[i].width == p->width && r->plan[i].height == p->height)
            return i;
    const int i = r->next_plan;
    r->next_plan = (i + 1) % PLANS;
    r->has_plan[i] = 0;
    return i;
}

/* With a target, p's settings from the plan of its size, planned again when the
 * orbit, zoom or a changed parameter leaves it invalid. */
static rbf_status planned_params(rbfv_renderer *r, const rbf_scene *scene, const rbf_tfn *views,
                                 int n, rbf_render_params *p, double *predicted)
{
    rbf_status st = RBF_OK;
    int valid = 0;
    if (p->target_error <= 0.0f)
        return RBF_OK;
    const int slot = plan_slot(r, p);
    if (r->has_plan[slot])
        st = rbf_error_plan_still_valid(&r->plan[slot], scene, &r->job.camera, views, n, p,
                                        &valid, NULL);
    if (st == RBF_OK && !valid) {
        rbf_render_params chosen;
        st = rbf_plan_target_error(scene, &r->job.camera, views, n, p, &chosen, &r->plan[slot]);
        r->has_plan[slot] = st == RBF_OK;
        r->plans += st == RBF_OK;
    }
    *predicted = r->plan[slot].predicted;
    p->dt = r->plan[slot].dt; /* what rbf_plan_target_error's out holds */
    p->sigma = r->plan[slot].sigma;
    p->alpha_ext = r->plan[slot].alpha_ext;
    p->exp_mode = r->plan[slot].exp_mode;
    p->target_error = 0.0f;
    return st;
}

static uint8_t encode(const uint8_t *lut, float v)
{
    if (!(v > 0.0f))
        return lut[0];
    if (v >= 1.0f)
        return lut[LUT_SIZE - 1];
    return lut[(int)(v * (LUT_SIZE - 1) + 0.5f)];
}

/* Composites over the background (as rbf_image_write does) and encodes. */
static void to_display(const uint8_t *lut, const float *rgba, size_t n, const float bg[4],
                       uint32_t *out)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        const float *p = rgba + 4 * i;
        float t = 1.0f - p[3];
        uint32_t r = encode(lut, p[0] + t * bg[0]), g = encode(lut, p[1] + t * bg[1]),
                 b = encode(lut, p[2] + t * bg[2]);
        out[i] = 0xFF000000u | r << 16 | g << 8 | b;
    }
}

/* (Re)creates *fb at w x h if its size differs. */
static rbf_status ensure_fb(rbf_framebuffer **fb, int w, int h)
{
    int cw = 0, ch = 0;
    if (*fb)
        rbf_framebuffer_size(*fb, &cw, &ch);
    if (*fb && cw == w && ch == h)
        return RBF_OK;
    rbf_framebuffer_release(*fb);
    *fb = NULL;
    return rbf_framebuffer_create(w, h, fb);
}

static int grow(rbfv_frame *f, size_t pixels)
{
    uint32_t *p;
    if (f->capacity >= pixels)
        return 1;
    p = (uint32_t *)realloc(f->argb, pixels * sizeof *p);
    if (!p)
        return 0;
    f->argb = p;
    f->capacity = pixels;
    return 1;
}

/* Renders r->job into r->done (called without the lock; done is only read by
 * take() under the lock while !busy... so it is written here under the lock). */
static void render_job(rbfv_renderer *r, const rbf_scene *scene)
{
    const rbfv_job *j = &r->job;
    int full = j->scale == 1 && j->dt_factor == 1.0f;
    rbf_render_params p = j->params;
    rbf_framebuffer **fb = full ? &r->fb_full : &r->fb_coarse;
    rbf_tfn views[RBFT_MAX_FIELDS];
    rbf_render_stats stats;
    rbf_status st;
    int n = rbft_tfns_view(&j->tfns, views);
    memset(&stats, 0, sizeof stats);
    p.width = (p.width + j->scale - 1) / j->scale;
    p.height = (p.height + j->scale - 1) / j->scale;
    p.dt *= j->dt_factor;
    p.count_work = 1; /* the overlay's evaluations/s; the image is the same bit for bit */
    const float target = p.target_error;
    double predicted = 0.0;
    st = ensure_fb(fb, p.width, p.height);
    if (st == RBF_OK)
        st = planned_params(r, scene, views, n, &p, &predicted);
    if (st == RBF_OK)
        st = rbf_render(scene, &j->camera, views, n, &p, *fb, &stats);
    if (st == RBF_OK && target > 0.0f) /* as rbf_render reports it when it plans */
        stats.predicted_error = predicted;

    pthread_mutex_lock(&r->lock);
    r->done.status = st;
    r->done.message[0] = '\0';
    if (st != RBF_OK) {
        strncpy(r->done.message, rbf_last_error(), sizeof r->done.message - 1);
        r->done.message[sizeof r->done.message - 1] = '\0';
    } else if (!grow(&r->done, (size_t)p.width * (size_t)p.height)) {
        r->done.status = RBF_ERR_OUT_OF_MEMORY;
        strcpy(r->done.message, "out of memory for the display pixels");
    }
    if (r->done.status == RBF_OK) {
        to_display(r->lut, rbf_framebuffer_pixels(*fb), (size_t)p.width * (size_t)p.height,
                   p.background, r->done.argb);
        r->done.width = p.width;
        r->done.height = p.height;
    }
    r->done.stats = stats;
    r->done.generation = j->generation;
    r->done.scale = j->scale;
    r->done.dt_factor = j->dt_factor;
    r->done.plans = r->plans;
    r->fresh = 1;
    if (full && st == RBF_OK) {
        r->has_full = 1;
        r->full_generation = j->generation;
    }
    pthread_mutex_unlock(&r->lock);
}

static void *thread_main(void *arg)
{
    rbfv_renderer *r = (rbfv_renderer *)arg;
    pthread_mutex_lock(&r->lock);
    for (;;) {
        const rbf_scene *scene;
        while (!r->quit && !r->has_job)
            pthread_cond_wait(&r->wake, &r->lock);
        if (r->quit)
            break;
        r->job = r->pending;
        r->has_job = 0;
        r->busy = 1;
        scene = r->scene;
        pthread_mutex_unlock(&r->lock);
        if (scene)
            render_job(r, scene);
        pthread_mutex_lock(&r->lock);
        r->busy = 0;
        pthread_cond_broadcast(&r->idle);
        if (scene && r->notify) {
            pthread_mutex_unlock(&r->lock);
            r->notify(r->user);
            pthread_mutex_lock(&r->lock);
        }
    }
    pthread_mutex_unlock(&r->lock);
    return NULL;
}

rbfv_renderer *rbfv_renderer_create(void (*notify)(void *user), void *user)
{
    rbfv_renderer *r = (rbfv_renderer *)calloc(1, sizeof *r);
    int i;
    if (!r)
        return NULL;
    for (i = 0; i < LUT_SIZE; ++i)
        r->lut[i] = (uint8_t)lroundf(255.0f * rbf_image_png_encode((float)i / (LUT_SIZE - 1), 1));
    r->notify = notify;
    r->user = user;
    pthread_mutex_init(&r->lock, NULL);
    pthread_cond_init(&r->wake, NULL);
    pthread_cond_init(&r->idle, NULL);
    if (pthread_create(&r->thread, NULL, thread_main, r) != 0) {
        pthread_cond_destroy(&r->idle);
        pthread_cond_destroy(&r->wake);
        pthread_mutex_destroy(&r->lock);
        free(r);
        return NULL;
    }
    return r;
}

void rbfv_renderer_destroy(rbfv_renderer *r)
{
    if (!r)
        return;
    pthread_mutex_lock(&r->lock);
    r->quit = 1;
    r->has_job = 0;
    pthread_cond_broadcast(&r->wake);
    pthread_mutex_unlock(&r->lock);
    pthread_join(r->thread, NULL);
    rbf_framebuffer_release(r->fb_full);
    rbf_framebuffer_release(r->fb_coarse);
    free(r->done.argb);
    pthread_cond_destroy(&r->idle);
    pthread_cond_destroy(&r->wake);
    pthread_mutex_destroy(&r->lock);
    free(r);
}

void rbfv_renderer_set_scene(rbfv_renderer *r, const rbf_scene *scene)
{
    pthread_mutex_lock(&r->lock);
    r->has_job = 0;
    while (r->busy)
        pthread_cond_wait(&r->idle, &r->lock);
    r->scene = scene;
    r->has_full = 0;
    r->fresh = 0;
    pthread_mutex_unlock(&r->lock);
}

void rbfv_renderer_submit(rbfv_renderer *r, const rbfv_job *job)
{
    pthread_mutex_lock(&r->lock);
    r->pending = *job;
    r->has_job = 1;
    pthread_cond_signal(&r->wake);
    pthread_mutex_unlock(&r->lock);
}

int rbfv_renderer_take(rbfv_renderer *r, rbfv_frame *out)
{
    int rc = 0;
    pthread_mutex_lock(&r->lock);
    if (r->fresh) {
        size_t n = (size_t)r->done.width * (size_t)r->done.height;
        r->fresh = 0;
        if (r->done.status == RBF_OK && !grow(out, n)) {
            rc = -1;
        } else {
            uint32_t *keep = out->argb;
            size_t cap = out->capacity;
            *out = r->done;
            out->argb = keep;
            out->capacity = cap;
            if (r->done.status == RBF_OK)
                memcpy(out->argb, r->done.argb, n * sizeof *out->argb);
            rc = 1;
        }
    }
    pthread_mutex_unlock(&r->lock);
    return rc;
}

void rbfv_renderer_wait_idle(rbfv_renderer *r)
{
    pthread_mutex_lock(&r->lock);
    while (r->busy || r->has_job)
        pthread_cond_wait(&r->idle, &r->lock);
    pthread_mutex_unlock(&r->lock);
}

const float *rbfv_renderer_full_pixels(rbfv_renderer *r, uint64_t generation, int *width,
                                       int *height)
{
    const float *px = NULL;
    pthread_mutex_lock(&r->lock);
    if (!r->busy && !r->has_job && r->has_full && r->full_generation == generation &&
        r->fb_full) {
        rbf_framebuffer_size(r->fb_full, width, height);
        px = rbf_framebuffer_pixels(r->fb_full);
    }
    pthread_mutex_unlock(&r->lock);
    return px;
}
