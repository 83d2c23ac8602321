/* rbfview internals shared by its files: the viewer state, and the functions
 * of the files under the window. Who calls whom (no file calls a file above it):
 *   rbfview.c          window, event loop, mouse, overlay, main: calls all below
 *   rbfview_script.c   --script FILE: lines played as injected events and actions
 *   rbfview_actions.c  what a key or a script line does: settings, frames,
 *                      switching sources, saving; marks each change
 *   rbfview_load.c     options; loading a scene the way rbfrender does (preset <
 *                      scene file < options); transfer-function edits
 *   rbfview_render.c   the render thread          (rbfview_render.h)
 *   rbfview_orbit.c    camera orbit / pan / zoom  (rbfview_orbit.h)
 *   rbfview_font.c     the overlay's bitmap font  (rbfview_font.h) */
#ifndef RBFVIEW_H
#define RBFVIEW_H

#include <SDL.h>

#include "analysis_options.h"
#include "exit_codes.h"
#include "rbfview_render.h"
#include "particle_file.h"
#include "rbfvol_io.h"
#include "scene_file.h"

/* The viewer's names for the tools' exit codes (exit_codes.h). */
#define RBFV_EXIT_LIB EXIT_LIB
#define RBFV_EXIT_USAGE EXIT_USAGE

/* What the command line asked for (each layer keeps its set bits). */
typedef struct rbfv_options {
    rbft_desc cli;          /* items given as options (read options included) */
    rbft_desc file;         /* --scene-file, if any */
    const char *colormap;   /* --colormap */
    const char *script;     /* --script */
    const char *view;       /* --view: the fitted view's direction (NULL: iso) */
} rbfv_options;

typedef struct rbfv_script rbfv_script;

typedef struct rbfv_viewer {
    rbfv_options opt;
    /* the loaded scene */
    rbf_scene *scene;
    rbft_analysis *analysis; /* colour by attribute, ball colours: what desc.params points at */
    size_t num_particles;
    uint32_t num_fields;
    char field_names[8][16]; /* the overlay's: the first fields' element or type names */
    rbft_desc desc;        /* what a full-quality frame renders (desc.tfns: see tf_*) */
    rbft_desc source;      /* the source switched to (open, scene, a dropped file) */
    int has_source;
    rbf_camera home;       /* the loaded view, for "reset view" */
    rbft_tfns base_tfns;   /* transfer functions before range, colour map, field edits */
    float tf_x0, tf_x1;    /* base_tfns' value range (the preset's) */
    float range_x0, range_x1; /* the range they are stretched to */
    float tf_amax;
    int colormap;          /* index into rbfv_colormaps(); 0 = the loaded ones */
    uint32_t hidden;       /* bit f: field f is not drawn */
    unsigned frame;        /* trajectory frame (read option) */
    rbft_trajectory *traj; /* the frames of the file shown (NULL for a built-in scene) */
    char traj_file[RBFT_PATH_LEN];
    /* strings the open trajectory points at; two slots, so that opening the
     * next file cannot overwrite those of the one still installed */
    char traj_path[2][RBFT_PATH_LEN], traj_format[2][32];
    char traj_radius_column[2][256], traj_value_column[2][256], traj_attribute_column[2][256];
    int traj_slot, traj_new_slot; /* of the installed / the newly opened one */
    size_t num_frames;
    int playing, last_frame_reached;
    /* UI */
    SDL_Window *window;
    SDL_Renderer *ren;
    SDL_Texture *tex, *overlay;
    int tex_w, tex_h, overlay_w, overlay_h;
    uint32_t *overlay_px;
    int show_overlay;
    rbfv_renderer *rt;
    rbfv_frame shown;      /* the frame on screen */
    int have_shown;
    uint64_t generation, submitted_gen;
    int submitted_full;
    double changed_ms;     /* last change of the view or settings */
    int dragging;          /* mouse button held: 1 orbit, 2 pan */
    int coarse_scale;      /* resolution divisor while moving */
    float moving_dt;       /* dt factor while moving */
    int moving_tuned;      /* the two above come from a moving frame of this scene */
    double frame_times[32];
    int num_frame_times;
    double play_next_ms;
    char status[600];      /* last message for the overlay */
    char pending_shot[RBFT_PATH_LEN]; /* screenshot to take at the next full frame */
    char window_shot[RBFT_PATH_LEN];  /* window capture (with the overlay) at the next draw */
    int redraw;
    /* frames taken while moving, for `spin` (script) */
    int num_moving;
    double moving_ms[1024];
    int moving_scale;
    float moving_dt_shown;
    int quit, exit_code;
    rbfv_script *script;
} rbfv_viewer;

/* rbfview_load.c: called by the actions, the script and the window; calls
 * none of them. */
int rbfv_parse_args(int argc, char **argv, rbfv_options *o); /* 0 or an exit code */
/* Loads the source described by the options (with src's source items on top
 * when src is not NULL) into v; keep_view keeps camera and settings (a
 * trajectory frame). Returns 0, or an exit code with the message printed and
 * v unchanged. The caller marks the change (rbfv_changed). */
int rbfv_load(rbfv_viewer *v, const rbft_desc *src, int keep_view);
void rbfv_unload(rbfv_viewer *v);
/* Recomputes desc.tfns from base_tfns, range, colour map and hidden fields. */
int rbfv_update_tfns(rbfv_viewer *v);
const char *rbfv_colormap_name(int index); /* NULL past the end */

/* rbfview_actions.c: called by the window and the script; calls the loader. */
double rbfv_now_ms(void);
void rbfv_changed(rbfv_viewer *v); /* the view or a setting changed: render anew */
int rbfv_is_refined(const rbfv_viewer *v); /* the full frame of the current state is shown */
void rbfv_resize(rbfv_viewer *v, int w, int h);
int rbfv_step_frame(rbfv_viewer *v, int delta); /* 0 ok, 1 no such frame */
int rbfv_set_value(rbfv_viewer *v, const char *name, const char *value); /* 0 ok */
void rbfv_key(rbfv_viewer *v, SDL_Keycode key, int shift); /* a key pressed */
/* Switches to src (its first frame, the view fitted anew): 0 or rbfv_load's
 * exit code. rbfv_open_file: src is the particle file at path; -1 for a path
 * too long. */
int rbfv_open(rbfv_viewer *v, const rbft_desc *src);
int rbfv_open_file(rbfv_viewer *v, const char *path);
int rbfv_save_scene(rbfv_viewer *v, const char *path); /* 0 or RBFV_EXIT_LIB */
int rbfv_write_screenshot(rbfv_viewer *v, const char *path); /* needs a full frame */

/* rbfview_script.c: called by the window. */
rbfv_script *rbfv_script_load(const char *path); /* NULL: message printed */
void rbfv_script_free(rbfv_script *s);
/* Runs actions until one must wait; returns 0, or an exit code on error. */
int rbfv_script_step(rbfv_script *s, rbfv_viewer *v);

#endif
