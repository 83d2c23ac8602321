/* rbfview: an interactive SDL2 window over rbfvol. Loads what
 * rbfrender loads; the mouse orbits / pans / zooms, keys change the render
 * settings; rendering runs on its own thread, at reduced resolution and
 * coarser dt while the view changes, then refines to full quality. The
 * screenshot is the full-quality frame written by rbfrender's image writer,
 * and "save scene" writes a scene file rbfrender replays to the same image.
 * Layout of the files: rbfview.h. */
#define _POSIX_C_SOURCE 200809L
#include "rbfview.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rbfvol_image.h"
#include "rbfview_font.h"
#include "rbfview_orbit.h"
#include "scene_layers.h"

#define SETTLE_MS 150.0      /* no change for this long: refine to full quality */
#define TARGET_MOVING_MS 70.0 /* frame time aimed at while moving (> 10 fps) */
#define MAX_SCALE 8
#define MOVING_DT_FACTOR 2.0f     /* dt while moving, times the set dt, at least */
#define MAX_MOVING_DT_FACTOR 4.0f
#define ORBIT_DEG_PER_PIXEL 0.4
#define ZOOM_PER_STEP 0.9
#define PLAY_FRAME_MS 200.0

static Uint32 frame_event = (Uint32)-1;

/* Called by the render thread: wake the event loop. */
static void notify_frame(void *user)
{
    SDL_Event ev;
    (void)user;
    memset(&ev, 0, sizeof ev);
    ev.type = frame_event;
    SDL_PushEvent(&ev);
}

static void on_event(rbfv_viewer *v, const SDL_Event *ev)
{
    switch (ev->type) {
    case SDL_QUIT: v->quit = 1; break;
    case SDL_KEYDOWN:
        rbfv_key(v, ev->key.keysym.sym, (ev->key.keysym.mod & KMOD_SHIFT) != 0);
        break;
    case SDL_MOUSEBUTTONDOWN:
        v->dragging = ev->button.button == SDL_BUTTON_LEFT &&
                              !(SDL_GetModState() & KMOD_SHIFT)
                          ? 1
                          : 2;
        break;
    case SDL_MOUSEBUTTONUP: v->dragging = 0; rbfv_changed(v); break;
    case SDL_MOUSEMOTION:
        if (!v->dragging || (!ev->motion.xrel && !ev->motion.yrel))
            break;
        if (v->dragging == 1)
            rbfv_orbit(&v->desc.camera, ev->motion.xrel * ORBIT_DEG_PER_PIXEL,
                       ev->motion.yrel * ORBIT_DEG_PER_PIXEL);
        else
            rbfv_pan(&v->desc.camera, (double)ev->motion.xrel / v->desc.params.height,
                     -(double)ev->motion.yrel / v->desc.params.height);
        rbfv_changed(v);
        break;
    case SDL_MOUSEWHEEL:
        if (ev->wheel.y) {
            rbfv_zoom(&v->desc.camera, pow(ZOOM_PER_STEP, ev->wheel.y));
            rbfv_changed(v);
        }
        break;
    case SDL_DROPFILE:
        if (ev->drop.file && rbfv_open_file(v, ev->drop.file) > 0)
            snprintf(v->status, sizeof v->status, "cannot load the dropped file");
        SDL_free(ev->drop.file);
        break;
    case SDL_WINDOWEVENT:
        if (ev->window.event == SDL_WINDOWEVENT_SIZE_CHANGED) {
            int w = 0, h = 0;
            SDL_GetRendererOutputSize(v->ren, &w, &h);
            if (w >= 1 && h >= 1 && (w != v->desc.params.width || h != v->desc.params.height)) {
                v->desc.params.width = w;
                v->desc.params.height = h;
                rbfv_changed(v);
            }
        }
        break;
    default: break;
    }
}

/* ------------------------------------------------------------ rendering */
static int moving(const rbfv_viewer *v)
{
    return v->dragging || rbfv_now_ms() - v->changed_ms < SETTLE_MS;
}

static void schedule(rbfv_viewer *v)
{
    rbfv_job job;
    int mov = moving(v);
    if (!v->scene)
        return;
    if (v->submitted_gen == v->generation && (mov || v->submitted_full))
        return;
    job.camera = v->desc.camera;
    job.tfns = v->desc.tfns;
    job.params = v->desc.params;
    job.scale = mov ? v->coarse_scale : 1;
    job.dt_factor = mov ? v->moving_dt : 1.0f;
    job.generation = v->generation;
    rbfv_renderer_submit(v->rt, &job);
    v->submitted_gen = v->generation;
    v->submitted_full = !mov;
}

/* The resolution divisor and dt factor of the next moving frames, from the
 * last frame's time. A packet's rays spread over more of the scene as the
 * resolution drops, so below some size a frame stops getting cheaper
 * (measured: 1M clustered particles cost about as much at 50 x 50 as at
 * 100 x 100): past MAX_SCALE the dt grows instead. */
static void adapt_moving(rbfv_viewer *v, const rbfv_frame *f)
{
    double ms = f->stats.ms;
    if (f->scale == 1 && f->dt_factor == 1.0f) { /* a full frame: a first guess */
        if (v->moving_tuned)
            return;
        int s = (int)ceil(sqrt(ms / MOVING_DT_FACTOR / TARGET_MOVING_MS));
        v->coarse_scale = s < 1 ? 1 : s > MAX_SCALE ? MAX_SCALE : s;
        v->moving_dt = MOVING_DT_FACTOR;
        return;
    }
    v->moving_tuned = 1;
    if (ms > 1.15 * TARGET_MOVING_MS) {
        if (v->coarse_scale < MAX_SCALE)
            v->coarse_scale = (int)ceil(fmin(MAX_SCALE, v->coarse_scale * 1.3));
        else if (v->moving_dt < MAX_MOVING_DT_FACTOR)
            v->moving_dt = fminf(MAX_MOVING_DT_FACTOR, v->moving_dt * 1.4142f);
    } else if (ms < 0.5 * TARGET_MOVING_MS) {
        if (v->moving_dt > MOVING_DT_FACTOR)
            v->moving_dt = fmaxf(MOVING_DT_FACTOR, v->moving_dt / 1.4142f);
        else if (v->coarse_scale > 1)
            --v->coarse_scale;
    }
}

static int take_frame(rbfv_viewer *v)
{
    int rc = rbfv_renderer_take(v->rt, &v->shown);
    if (rc <= 0)
        return rc;
    if (v->shown.status != RBF_OK) {
        snprintf(v->status, sizeof v->status, "render failed: %.120s", v->shown.message);
        fprintf(stderr, "rbfview: render failed: %s\n", v->shown.message);
        v->have_shown = 0;
        return 1;
    }
    if (v->num_frame_times == 32) {
        memmove(v->frame_times, v->frame_times + 1, 31 * sizeof v->frame_times[0]);
        --v->num_frame_times;
    }
    v->frame_times[v->num_frame_times++] = rbfv_now_ms();
    if (v->shown.scale > 1 || v->shown.dt_factor != 1.0f) {
        if (v->num_moving < (int)(sizeof v->moving_ms / sizeof v->moving_ms[0]))
            v->moving_ms[v->num_moving++] = v->shown.stats.ms;
        v->moving_scale = v->shown.scale;
        v->moving_dt_shown = v->shown.dt_factor;
    }
    adapt_moving(v, &v->shown);
    if (!v->tex || v->tex_w != v->shown.width || v->tex_h != v->shown.height) {
        if (v->tex)
            SDL_DestroyTexture(v->tex);
        v->tex = SDL_CreateTexture(v->ren, SDL_PIXELFORMAT_ARGB8888, SDL_TEXTUREACCESS_STREAMING,
                                   v->shown.width, v->shown.height);
        v->tex_w = v->shown.width;
        v->tex_h = v->shown.height;
    }
    if (v->tex)
        SDL_UpdateTexture(v->tex, NULL, v->shown.argb, v->shown.width * 4);
    v->have_shown = 1;
    return 1;
}

static double fps(const rbfv_viewer *v)
{
    double now = rbfv_now_ms();
    int i, first = -1;
    for (i = 0; i < v->num_frame_times; ++i)
        if (now - v->frame_times[i] < 2000.0) {
            first = i;
            break;
        }
    if (first < 0 || v->num_frame_times - first < 2)
        return 0.0;
    return (v->num_frame_times - 1 - first) * 1e3 /
           (v->frame_times[v->num_frame_times - 1] - v->frame_times[first]);
}

static void overlay_text(const rbfv_viewer *v, char *out, size_t cap)
{
    const rbf_render_params *p = &v->desc.params;
    const rbfv_frame *f = &v->shown;
    double sec = f->stats.ms * 1e-3, rate = fps(v);
    char fields[192] = "", res[96];
    uint32_t k;
    size_t len = 0;
    /* the F key's number, the field's element or type name where it has one, shown (+) or not */
    for (k = 0; k < v->num_fields && k < 8 && len + 24 < sizeof fields; ++k)
        len += (size_t)snprintf(fields + len, sizeof fields - len, "%s%u%s%.15s%s", k ? "  " : "",
                                k + 1, v->field_names[k][0] ? " " : "", v->field_names[k],
                                v->hidden >> k & 1 ? "-" : "+");
    if (rbfv_is_refined(v))
        snprintf(res, sizeof res, "%dX%d FULL", f->width, f->height);
    else
        snprintf(res, sizeof res, "%dX%d MOVING: 1/%d RES, DT X%.2g", f->width, f->height,
                 f->scale, (double)f->dt_factor);
    snprintf(out, cap,
             "%.1f FPS  %.1f MS/FRAME  %.3f G EVAL/S\n%s\n"
             "SIGMA %g  KAPPA %g  DT %.4g\nALPHA_EXT %g  OPACITY %g\n"
             "TF %s [%.3g, %.3g]  FIELDS %s\n%s  %d THREADS  LIGHT %s  SPHERES %s  COLOUR BY %.16s\n%zu PARTICLES  FRAME %u/%zu%s%s%s",
             rate, f->stats.ms, sec > 0 ? (double)f->stats.evaluations / sec * 1e-9 : 0.0, res,
             (double)p->sigma, (double)p->kappa, (double)p->dt, (double)p->alpha_ext,
             (double)p->opacity_scale, rbfv_colormap_name(v->colormap), (double)v->range_x0,
             (double)v->range_x1, fields, rbf_isa_name(f->stats.isa), f->stats.threads,
             p->lighting ? "ON" : "OFF", p->sphere_scale > 0.0f ? "ON" : "OFF",
             v->desc.color_by[0] ? v->desc.color_by : "OFF",
             v->num_particles, v->frame + 1, v->num_frames, v->playing ? " PLAYING" : "", v->status[0] ? "\n" : "",
             v->status);
}

/* Writes what the window shows (overlay included) as PNG through the image
 * writer: the 8-bit display values pass through unchanged (linear flag). */
static void capture_window(rbfv_viewer *v, const char *path)
{
    int w = 0, h = 0;
    size_t i, n;
    uint32_t *px;
    float *rgba;
    rbf_image_options io = rbf_image_options_default();
    io.png_linear = 1; /* the window's pixels are already display-encoded */
    SDL_GetRendererOutputSize(v->ren, &w, &h);
    n = (size_t)w * (size_t)h;
    px = (uint32_t *)malloc(n * sizeof *px);
    rgba = (float *)malloc(4 * n * sizeof *rgba);
    if (px && rgba &&
        SDL_RenderReadPixels(v->ren, NULL, SDL_PIXELFORMAT_ARGB8888, px, w * 4) == 0) {
        for (i = 0; i < n; ++i) {
            rgba[4 * i + 0] = (float)(px[i] >> 16 & 0xFF) / 255.0f;
            rgba[4 * i + 1] = (float)(px[i] >> 8 & 0xFF) / 255.0f;
            rgba[4 * i + 2] = (float)(px[i] & 0xFF) / 255.0f;
            rgba[4 * i + 3] = 1.0f;
        }
        if (rbf_image_write(path, rgba, w, h, &io) == RBF_OK)
            printf("wrote       %s (window)\n", path);
        else
            fprintf(stderr, "rbfview: %s\n", rbf_last_error());
    } else {
        fprintf(stderr, "rbfview: cannot read the window's pixels: %s\n", SDL_GetError());
    }
    free(px);
    free(rgba);
}

static void draw(rbfv_viewer *v)
{
    SDL_SetRenderDrawColor(v->ren, 0, 0, 0, 255);
    SDL_RenderClear(v->ren);
    if (v->tex && v->have_shown)
        SDL_RenderCopy(v->ren, v->tex, NULL, NULL);
    if (v->show_overlay && v->have_shown) {
        char text[2048];
        int scale = v->desc.params.width >= 900 ? 2 : 1, w, h, i;
        overlay_text(v, text, sizeof text);
        rbfv_text_size(text, scale, &w, &h);
        w += 8;
        h += 6;
        if (w > v->overlay_w || h > v->overlay_h || !v->overlay) {
            uint32_t *px = (uint32_t *)realloc(v->overlay_px, (size_t)w * (size_t)h * 4);
            if (v->overlay)
                SDL_DestroyTexture(v->overlay);
            v->overlay = NULL;
            if (px) {
                v->overlay_px = px;
                v->overlay = SDL_CreateTexture(v->ren, SDL_PIXELFORMAT_ARGB8888,
                                               SDL_TEXTUREACCESS_STREAMING, w, h);
                v->overlay_w = w;
                v->overlay_h = h;
            }
            if (v->overlay)
                SDL_SetTextureBlendMode(v->overlay, SDL_BLENDMODE_BLEND);
        }
        if (v->overlay) {
            SDL_Rect dst = {4, 4, v->overlay_w, v->overlay_h};
            for (i = 0; i < v->overlay_w * v->overlay_h; ++i)
                v->overlay_px[i] = 0x90000000u;
            rbfv_draw_text(v->overlay_px, v->overlay_w, v->overlay_h, 4, 4, scale, text,
                           0xFFF0F0F0u);
            SDL_UpdateTexture(v->overlay, NULL, v->overlay_px, v->overlay_w * 4);
            SDL_RenderCopy(v->ren, v->overlay, NULL, &dst);
        }
    }
    if (v->window_shot[0]) {
        capture_window(v, v->window_shot);
        if (v->show_overlay && v->have_shown) { /* what the overlay says, for scripts */
            char text[2048];
            const char *line;
            overlay_text(v, text, sizeof text);
            line = strchr(text, '\n'); /* all but the first line, the timings */
            while (line && line[1]) {
                printf("overlay     %.*s\n", (int)strcspn(line + 1, "\n"), line + 1);
                line = strchr(line + 1, '\n');
            }
        }
        v->window_shot[0] = '\0';
    }
    SDL_RenderPresent(v->ren);
}

/* Trajectory playback: the next frame once this one is shown in full. */
static void play(rbfv_viewer *v)
{
    double now = rbfv_now_ms();
    if (!v->playing || !rbfv_is_refined(v) || now < v->play_next_ms)
        return;
    if (rbfv_step_frame(v, 1) != 0) {
        v->playing = 0;
        snprintf(v->status, sizeof v->status, "last frame: %u", v->frame);
        return;
    }
    v->play_next_ms = now + PLAY_FRAME_MS;
}

/* ------------------------------------------------------------------ main */
static int run(rbfv_viewer *v)
{
    int rc = 0;
    while (!v->quit) {
        SDL_Event ev;
        int redraw = 0;
        if (SDL_WaitEventTimeout(&ev, 10)) {
            do {
                if (ev.type == frame_event)
                    redraw = 1;
                else {
                    on_event(v, &ev);
                    redraw = 1;
                }
            } while (!v->quit && SDL_PollEvent(&ev));
        }
        if (v->quit)
            break;
        if (take_frame(v) != 0)
            redraw = 1;
        if (v->pending_shot[0] && rbfv_is_refined(v)) {
            rbfv_write_screenshot(v, v->pending_shot);
            v->pending_shot[0] = '\0';
            redraw = 1;
        }
        play(v);
        if (v->script) {
            rc = rbfv_script_step(v->script, v);
            if (rc)
                break;
        }
        schedule(v);
        if (redraw || v->redraw)
            draw(v);
        v->redraw = 0;
    }
    return rc;
}

int main(int argc, char **argv)
{
    static rbfv_viewer viewer; /* large (scene descriptions): not on the stack */
    rbfv_viewer *v = &viewer;
    int rc;
    rc = rbfv_parse_args(argc, argv, &v->opt);
    if (rc)
        return rc;
    if (v->opt.script && !(v->script = rbfv_script_load(v->opt.script)))
        return RBFV_EXIT_USAGE;
    v->show_overlay = 1;
    v->coarse_scale = 4;
    v->moving_dt = MOVING_DT_FACTOR;
    {
        /* the first frame shown: the options' or the scene file's --frame */
        static rbft_desc d; /* large: not on the stack */
        const rbft_desc *layers[2];
        layers[0] = &v->opt.file;
        layers[1] = &v->opt.cli;
        rbft_desc_stack(&d, layers, 2);
        v->frame = d.read.frame;
    }
    if (SDL_Init(SDL_INIT_VIDEO | SDL_INIT_EVENTS) != 0) {
        fprintf(stderr, "rbfview: SDL_Init failed: %s\n", SDL_GetError());
        rbfv_script_free(v->script);
        return RBFV_EXIT_LIB;
    }
    /* Without X11 or Wayland SDL falls back to a driver that shows nothing, and the
     * viewer would wait for input forever; asked for by name (SDL_VIDEODRIVER) it is kept. */
    if (!getenv("SDL_VIDEODRIVER") && SDL_GetCurrentVideoDriver() &&
        (!strcmp(SDL_GetCurrentVideoDriver(), "offscreen") ||
         !strcmp(SDL_GetCurrentVideoDriver(), "dummy"))) {
        fprintf(stderr, "rbfview: no display to open a window on (neither DISPLAY nor "
                        "WAYLAND_DISPLAY reaches a server; SDL chose its '%s' driver): run it "
                        "in a desktop session or under Xvfb; rbfrender writes images without one\n",
                SDL_GetCurrentVideoDriver());
        SDL_Quit();
        rbfv_script_free(v->script);
        return RBFV_EXIT_LIB;
    }
    frame_event = SDL_RegisterEvents(1);
    v->rt = rbfv_renderer_create(notify_frame, v);
    rc = v->rt ? rbfv_load(v, NULL, 0) : RBFV_EXIT_LIB;
    if (!rc) {
        v->window = SDL_CreateWindow("rbfview", SDL_WINDOWPOS_UNDEFINED, SDL_WINDOWPOS_UNDEFINED,
                                     v->desc.params.width, v->desc.params.height,
                                     SDL_WINDOW_RESIZABLE);
        v->ren = v->window ? SDL_CreateRenderer(v->window, -1, 0) : NULL;
        if (!v->ren) {
            fprintf(stderr, "rbfview: cannot open a window: %s\n", SDL_GetError());
            rc = RBFV_EXIT_LIB;
        }
    }
    if (!rc) {
        int w = 0, h = 0;
        SDL_SetHint(SDL_HINT_RENDER_SCALE_QUALITY, "1");
        SDL_GetRendererOutputSize(v->ren, &w, &h);
        if (w > 0 && h > 0 && (w != v->desc.params.width || h != v->desc.params.height)) {
            v->desc.params.width = w;
            v->desc.params.height = h;
        }
        rbfv_changed(v);
        rc = run(v);
        if (!rc)
            rc = v->exit_code;
    }
    rbfv_unload(v); /* waits for a frame in progress */
    rbfv_renderer_destroy(v->rt);
    free(v->shown.argb);
    free(v->overlay_px);
    if (v->overlay)
        SDL_DestroyTexture(v->overlay);
    if (v->tex)
        SDL_DestroyTexture(v->tex);
    if (v->ren)
        SDL_DestroyRenderer(v->ren);
    if (v->window)
        SDL_DestroyWindow(v->window);
    rbfv_script_free(v->script);
    SDL_Quit();
    return rc;
}
