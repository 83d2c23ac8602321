/* rbfview: what a key or a script line does to the viewer's state (settings,
 * trajectory frames, switching sources, saving). The window's event loop and
 * the script both call these; they call the loader below them and never the
 * window or the script, and mark every change (rbfv_changed) themselves. */
#define _POSIX_C_SOURCE 200809L
#include "rbfview.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "cli_parse.h"
#include "rbfvol_image.h"
#include "scene_layers.h"

double rbfv_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

void rbfv_changed(rbfv_viewer *v)
{
    ++v->generation;
    v->changed_ms = rbfv_now_ms();
}

int rbfv_is_refined(const rbfv_viewer *v)
{
    return v->have_shown && v->shown.generation == v->generation && v->shown.scale == 1 &&
           v->shown.dt_factor == 1.0f && v->shown.status == RBF_OK;
}

void rbfv_resize(rbfv_viewer *v, int w, int h)
{
    SDL_SetWindowSize(v->window, w, h);
    if (v->desc.params.width != w || v->desc.params.height != h) {
        v->desc.params.width = w;
        v->desc.params.height = h;
        rbfv_changed(v);
    }
}

/* rbfv_load, and the change marked when it succeeds. */
static int load(rbfv_viewer *v, const rbft_desc *src, int keep_view)
{
    int rc = rbfv_load(v, src, keep_view);
    if (rc == 0)
        rbfv_changed(v);
    return rc;
}

/* The source switched to last (or the options' when none was), reloaded with
 * the view and settings kept. */
static int reload(rbfv_viewer *v)
{
    return load(v, v->has_source ? &v->source : NULL, 1);
}

int rbfv_step_frame(rbfv_viewer *v, int delta)
{
    unsigned old = v->frame;
    if (v->desc.source != RBFT_SOURCE_FILE || (delta < 0 && (unsigned)-delta > old) ||
        old + (unsigned)delta >= v->num_frames)
        return 1;
    if (delta == 0)
        return 0;
    v->frame = old + (unsigned)delta;
    if (reload(v) != 0) {
        v->frame = old;
        return 1;
    }
    snprintf(v->status, sizeof v->status, "frame %u", v->frame);
    return 0;
}

int rbfv_open(rbfv_viewer *v, const rbft_desc *src)
{
    v->frame = 0;
    return load(v, src, 0);
}

int rbfv_open_file(rbfv_viewer *v, const char *path)
{
    rbft_desc src;
    rbft_desc_init(&src);
    if (strlen(path) >= sizeof src.file)
        return -1;
    strcpy(src.file, path);
    src.source = RBFT_SOURCE_FILE;
    src.set = RBFT_SET_OF(RBFT_SET_SOURCE);
    return rbfv_open(v, &src);
}

/* ---------------------------------------------------------------- settings */
/* Colour by attribute: what key v steps through ("" = off). */
static const char *const color_sources[] = {"", "x", "y", "z", "value", "radius"};
#define NUM_COLOR_SOURCES ((int)(sizeof color_sources / sizeof color_sources[0]))

/* Colours the volume by a per-particle quantity ("" = off): the scene is
 * rebuilt with that attribute, view and settings kept. 0 ok, 1 refused. */
static int set_color_by(rbfv_viewer *v, const char *source)
{
    char old[sizeof v->desc.color_by];
    int k = 0;
    while (k < NUM_COLOR_SOURCES && strcmp(source, color_sources[k]) != 0)
        ++k;
    if (k == NUM_COLOR_SOURCES)
        return 1;
    memcpy(old, v->desc.color_by, sizeof old);
    snprintf(v->desc.color_by, sizeof v->desc.color_by, "%s", source);
    rbft_set_remove(&v->desc.set, RBFT_SET_COLOR_RANGE); /* the new quantity's own min:max */
    if (reload(v) != 0) {
        memcpy(v->desc.color_by, old, sizeof old);
        return 1;
    }
    snprintf(v->status, sizeof v->status, "colour by %s", source[0] ? source : "off");
    return 0;
}

static int next_color_source(const rbfv_viewer *v)
{
    int k = 0;
    while (k < NUM_COLOR_SOURCES && strcmp(v->desc.color_by, color_sources[k]) != 0)
        ++k;
    return k + 1 < NUM_COLOR_SOURCES ? k + 1 : 0;
}

static int next_backend(rbf_isa cur, int step)
{
    int k, i = (int)cur;
    if (cur == RBF_ISA_AUTO && rbf_isa_resolve(cur, &cur) == RBF_OK)
        i = (int)cur;
    for (k = 0; k < RBF_ISA_COUNT; ++k) {
        i += step;
        if (i < RBF_ISA_SCALAR)
            i = RBF_ISA_COUNT - 1;
        if (i >= RBF_ISA_COUNT)
            i = RBF_ISA_SCALAR;
        if (rbf_isa_supported((rbf_isa)i))
            return i;
    }
    return (int)cur;
}

/* The library key a script's "set NAME" changes: "opacity" is opacity_scale,
 * any other render parameter of the library's table is its own key; the image
 * size belongs to the window (resize W H). NULL for a name of the viewer's own. */
static const char *script_param_key(const char *name)
{
    if (strcmp(name, "opacity") == 0)
        return "opacity_scale";
    const rbf_param_info *info = rbf_param_find(name);
    if (!info || !(info->modes & (RBF_PARAM_VOLUME | RBF_PARAM_PROJECTION)) ||
        strcmp(name, "width") == 0 || strcmp(name, "height") == 0)
        return NULL;
    return name;
}

int rbfv_set_value(rbfv_viewer *v, const char *name, const char *value)
{
    rbf_render_params *p = &v->desc.params;
    float f = 0.0f;
    int num = rbft_parse_float(value, &f);
    if (strcmp(name, "colormap") == 0) {
        int k;
        for (k = 0; rbfv_colormap_name(k); ++k)
            if (strcmp(rbfv_colormap_name(k), value) == 0)
                break;
        if (!rbfv_colormap_name(k))
            return 1;
        v->colormap = k;
        if (rbfv_update_tfns(v))
            return 1;
    } else if (strcmp(name, "color_by") == 0) {
        if (set_color_by(v, strcmp(value, "off") == 0 ? "" : value))
            return 1;
    } else if (strcmp(name, "isa") == 0) {
        rbf_isa isa;
        if (rbf_isa_from_name(value, &isa) != RBF_OK || !rbf_isa_supported(isa))
            return 1;
        p->isa = isa;
    } else if (script_param_key(name)) {
        /* the library's row parses and range-checks it (lib/params/params.c) */
        if (rbf_params_set(p, script_param_key(name), value) != RBF_OK) {
            fprintf(stderr, "rbfview: set %s %s: %s\n", name, value, rbf_last_error());
            return 1;
        }
    } else if (!num) {
        return 1;
    } else if (strcmp(name, "tf_min") == 0 || strcmp(name, "tf_max") == 0) {
        float lo = name[3] == 'i' ? f : v->range_x0, hi = name[3] == 'i' ? v->range_x1 : f;
        if (!(hi > lo))
            return 1;
        v->range_x0 = lo;
        v->range_x1 = hi;
        rbfv_update_tfns(v);
    } else {
        return 1;
    }
    rbfv_changed(v);
    return 0;
}

/* ------------------------------------------------------------------ keys */
static float stepped(float x, int up, float factor)
{
    return up ? x * factor : x / factor;
}

/* The keys that change a render parameter; 0 for any other key. */
static int param_key(rbf_render_params *p, SDL_Keycode key, int up)
{
    static const float levels[] = {0.5f, 0.9f, 0.95f, 0.99f, 0.999f, 1.0f};
    int i = 0;
    switch (key) {
    case SDLK_s: p->sigma = fmaxf(0.25f, p->sigma + (up ? 0.25f : -0.25f)); break;
    case SDLK_k: p->kappa = stepped(p->kappa, up, 1.25f); break;
    case SDLK_d: p->dt = stepped(p->dt, up, 1.25f); break;
    case SDLK_o: p->opacity_scale = stepped(p->opacity_scale, up, 1.25f); break;
    case SDLK_a:
        while (i < 5 && levels[i] < p->alpha_ext)
            ++i;
        i = up ? (i < 5 ? i + 1 : 5) : (i > 0 ? i - 1 : 0);
        p->alpha_ext = levels[i];
        break;
    case SDLK_b: p->isa = (rbf_isa)next_backend(p->isa, up ? -1 : 1); break;
    case SDLK_l: p->lighting = !p->lighting; break; /* headlight unless light_dir set */
    case SDLK_g: /* opaque balls of half the radius (at most sigma radii) */
        p->sphere_scale = p->sphere_scale > 0.0f ? 0.0f : fminf(0.5f, p->sigma);
        break;
    default: return 0;
    }
    return 1;
}

/* The keys that edit the transfer functions (range ends, colour map, hidden
 * fields); 0 for any other key. */
static int tfn_key(rbfv_viewer *v, SDL_Keycode key)
{
    float span = v->range_x1 - v->range_x0;
    if (key >= SDLK_F1 && key <= SDLK_F8) {
        int f = (int)(key - SDLK_F1);
        if ((uint32_t)f >= v->num_fields)
            return 1;
        v->hidden ^= 1u << f;
    } else if (key == SDLK_1) {
        v->range_x0 -= 0.05f * span;
    } else if (key == SDLK_2) {
        if (v->range_x0 + 0.05f * span < v->range_x1)
            v->range_x0 += 0.05f * span;
    } else if (key == SDLK_3) {
        if (v->range_x1 - 0.05f * span > v->range_x0)
            v->range_x1 -= 0.05f * span;
    } else if (key == SDLK_4) {
        v->range_x1 += 0.05f * span;
    } else if (key == SDLK_c) {
        v->colormap = rbfv_colormap_name(v->colormap + 1) ? v->colormap + 1 : 0;
    } else {
        return 0;
    }
    rbfv_update_tfns(v);
    return 1;
}

/* The keys that do not change the image (screenshot, save, playback, frames,
 * overlay, quit). */
static void other_key(rbfv_viewer *v, SDL_Keycode key)
{
    static int shots, saves;
    char path[64];
    switch (key) {
    case SDLK_p:
        snprintf(v->pending_shot, sizeof v->pending_shot, "rbfview-%03d.png", ++shots);
        break;
    case SDLK_w:
        snprintf(path, sizeof path, "rbfview-%03d.json", ++saves);
        rbfv_save_scene(v, path);
        break;
    case SDLK_SPACE:
        v->playing = !v->playing;
        v->play_next_ms = 0.0;
        break;
    case SDLK_RIGHT:
    case SDLK_LEFT:
        if (rbfv_step_frame(v, key == SDLK_RIGHT ? 1 : -1))
            snprintf(v->status, sizeof v->status, "no frame %s",
                     key == SDLK_RIGHT ? "after" : "before");
        break;
    case SDLK_h: v->show_overlay = !v->show_overlay; break;
    case SDLK_q:
    case SDLK_ESCAPE: v->quit = 1; break;
    default: break;
    }
}

void rbfv_key(rbfv_viewer *v, SDL_Keycode key, int shift)
{
    if (key == SDLK_v) {
        set_color_by(v, color_sources[next_color_source(v)]);
    } else if (key == SDLK_r) {
        v->desc.camera = v->home;
    } else if (!param_key(&v->desc.params, key, shift) && !tfn_key(v, key)) {
        other_key(v, key); /* the image stays as it is */
        return;
    }
    rbfv_changed(v);
}

/* ---------------------------------------------------------------- saving */
int rbfv_save_scene(rbfv_viewer *v, const char *path)
{
    rbft_desc rec = v->desc;
    rbft_error e;
    rbf_isa isa;
    if (rbf_isa_resolve(rec.params.isa, &isa) == RBF_OK)
        rec.params.isa = isa; /* the backend that runs, as rbfrender records it */
    rec.reference = 0;
    rec.output[0] = '\0';
    if (rbft_desc_write(path, &rec, &e) != RBFT_OK) {
        snprintf(v->status, sizeof v->status, "%s", e.message);
        fprintf(stderr, "rbfview: %s\n", e.message);
        return RBFV_EXIT_LIB;
    }
    snprintf(v->status, sizeof v->status, "saved %s", path);
    printf("saved       %s\n", path);
    return 0;
}

int rbfv_write_screenshot(rbfv_viewer *v, const char *path)
{
    int w = 0, h = 0;
    const float *px;
    rbf_image_options io = rbf_image_options_default();
    rbfv_renderer_wait_idle(v->rt);
    px = rbfv_renderer_full_pixels(v->rt, v->generation, &w, &h);
    if (!px) {
        fprintf(stderr, "rbfview: no full-quality frame of the current view to save\n");
        return RBFV_EXIT_LIB;
    }
    memcpy(io.background, v->desc.params.background, sizeof io.background);
    if (rbf_image_write(path, px, w, h, &io) != RBF_OK) {
        snprintf(v->status, sizeof v->status, "%s", rbf_last_error());
        fprintf(stderr, "rbfview: %s\n", rbf_last_error());
        return RBFV_EXIT_LIB;
    }
    snprintf(v->status, sizeof v->status, "wrote %s", path);
    printf("wrote       %s\n", path);
    return 0;
}
