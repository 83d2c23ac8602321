/* rbfview --script FILE: one action per line, played through the handlers the
 * window uses (mouse and key actions are injected as SDL events), so a script
 * tests the interactive paths. Actions (docs/viewer.md):
 *   drag DX DY | pan DX DY      left / right mouse drag by DX, DY pixels
 *   wheel N                     N wheel steps (+ zooms in)
 *   key NAME                    an SDL key name; one upper-case letter = shift+key
 *   set NAME VALUE              any render parameter of the library's table but
 *                               width/height (sigma, dt, opacity, ...: range-checked),
 *                               tf_min tf_max colormap isa color_by
 *   wait                        until the full-quality frame of the view is shown
 *   screenshot PATH             wait, then write that frame (PNG/EXR/PFM)
 *   save-scene PATH             the JSON scene file of the view
 *   window-shot PATH            wait, then write the window as shown (overlay too); the
 *                               next line runs once it is written
 *   spin MS                     orbit continuously for MS ms, then print the frame
 *                               rate and frame times while moving
 *   resize W H | sleep MS | frame N | next | prev
 *   open PATH | scene NAME N    switch to a particle file / a built-in scene
 *   quit
 * Blank lines and lines starting with '#' are skipped. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli_parse.h"
#include "rbfview.h"

#define MAX_LINE 4200

struct rbfv_script {
    char **lines;
    int *line_no;
    int count, pos;
    double sleep_until;
    double spin_start, spin_until; /* `spin` in progress when spin_until > 0 */
    double spin_cpu_start;         /* process CPU time at its start, ms */
    const char *path;
    int shot_pending;              /* `window-shot` asked for; the script waits for the capture */
};

rbfv_script *rbfv_script_load(const char *path)
{
    FILE *f = fopen(path, "r");
    rbfv_script *s;
    char buf[MAX_LINE];
    int no = 0, cap = 0;
    if (!f) {
        fprintf(stderr, "rbfview: cannot open script '%s'\n", path);
        return NULL;
    }
    s = (rbfv_script *)calloc(1, sizeof *s);
    if (!s)
        goto oom;
    s->path = path;
    while (fgets(buf, sizeof buf, f)) {
        char *t = buf, *end;
        ++no;
        while (isspace((unsigned char)*t))
            ++t;
        end = t + strlen(t);
        while (end > t && isspace((unsigned char)end[-1]))
            *--end = '\0';
        if (!*t || *t == '#')
            continue;
        if (s->count == cap) {
            int nc = cap ? 2 * cap : 16;
            char **nl = (char **)realloc(s->lines, (size_t)nc * sizeof *nl);
            int *nn;
            if (!nl)
                goto oom;
            s->lines = nl;
            nn = (int *)realloc(s->line_no, (size_t)nc * sizeof *nn);
            if (!nn)
                goto oom;
            s->line_no = nn;
            cap = nc;
        }
        s->lines[s->count] = (char *)malloc(strlen(t) + 1);
        if (!s->lines[s->count])
            goto oom;
        strcpy(s->lines[s->count], t);
        s->line_no[s->count++] = no;
    }
    fclose(f);
    return s;
oom:
    fclose(f);
    rbfv_script_free(s);
    fprintf(stderr, "rbfview: out of memory reading '%s'\n", path);
    return NULL;
}

void rbfv_script_free(rbfv_script *s)
{
    int i;
    if (!s)
        return;
    for (i = 0; i < s->count; ++i)
        free(s->lines[i]);
    free(s->lines);
    free(s->line_no);
    free(s);
}

static void push_drag(int button, int dx, int dy)
{
    SDL_Event ev;
    memset(&ev, 0, sizeof ev);
    ev.type = SDL_MOUSEBUTTONDOWN;
    ev.button.button = (Uint8)button;
    ev.button.state = SDL_PRESSED;
    SDL_PushEvent(&ev);
    memset(&ev, 0, sizeof ev);
    ev.type = SDL_MOUSEMOTION;
    ev.motion.state = SDL_BUTTON(button);
    ev.motion.xrel = dx;
    ev.motion.yrel = dy;
    SDL_PushEvent(&ev);
    memset(&ev, 0, sizeof ev);
    ev.type = SDL_MOUSEBUTTONUP;
    ev.button.button = (Uint8)button;
    ev.button.state = SDL_RELEASED;
    SDL_PushEvent(&ev);
}

static int push_key(const char *name)
{
    SDL_Event ev;
    SDL_Keycode key;
    int shift = 0;
    if (name[0] && !name[1] && isupper((unsigned char)name[0])) {
        char lower[2] = {(char)tolower((unsigned char)name[0]), '\0'};
        key = SDL_GetKeyFromName(lower);
        shift = 1;
    } else {
        key = SDL_GetKeyFromName(name);
    }
    if (key == SDLK_UNKNOWN)
        return 0;
    memset(&ev, 0, sizeof ev);
    ev.type = SDL_KEYDOWN;
    ev.key.state = SDL_PRESSED;
    ev.key.keysym.sym = key;
    ev.key.keysym.mod = shift ? KMOD_LSHIFT : KMOD_NONE;
    SDL_PushEvent(&ev);
    return 1;
}

static double cpu_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* One step of `spin`: a motion event per loop turn while it lasts, then the
 * report. Returns 1 while spinning. */
static int spin_step(rbfv_script *s, rbfv_viewer *v, double now)
{
    SDL_Event ev;
    memset(&ev, 0, sizeof ev);
    if (now < s->spin_until) {
        ev.type = SDL_MOUSEMOTION;
        ev.motion.state = SDL_BUTTON(SDL_BUTTON_LEFT);
        ev.motion.xrel = 3;
        SDL_PushEvent(&ev);
        return 1;
    }
    ev.type = SDL_MOUSEBUTTONUP;
    ev.button.button = SDL_BUTTON_LEFT;
    SDL_PushEvent(&ev);
    {
        int n = v->num_moving;
        double med = 0.0, dur = now - s->spin_start, cpu = cpu_ms() - s->spin_cpu_start;
        qsort(v->moving_ms, (size_t)n, sizeof v->moving_ms[0], cmp_double);
        if (n)
            med = n % 2 ? v->moving_ms[n / 2] : 0.5 * (v->moving_ms[n / 2 - 1] + v->moving_ms[n / 2]);
        printf("spin        %d frames while moving in %.0f ms: %.1f fps, median %.1f ms/frame, "
               "last: 1/%d resolution (%dx%d), dt x%.2g\n",
               n, dur, dur > 0 ? n * 1e3 / dur : 0.0, med, v->moving_scale,
               (v->desc.params.width + v->moving_scale - 1) / (v->moving_scale ? v->moving_scale : 1),
               (v->desc.params.height + v->moving_scale - 1) / (v->moving_scale ? v->moving_scale : 1),
               (double)v->moving_dt_shown);
        /* on a shared machine the wall time says little: the CPU time the
         * process used per frame (render threads + UI) does not depend on
         * the load; over the render threads it is the wall time of a frame
         * on that many idle cores */
        printf("spin        process CPU %.1f ms per moving frame (%.1f ms over %d render threads)\n",
               n ? cpu / n : 0.0, n && v->shown.stats.threads ? cpu / n / v->shown.stats.threads : 0.0,
               v->shown.stats.threads);
        if (v->desc.params.target_error > 0.0f)
            printf("spin        %u plan(s) for the target error so far (kept while valid)\n",
                   v->shown.plans);
    }
    s->spin_until = 0.0;
    return 0;
}

static int fail(const rbfv_script *s, const char *what)
{
    fprintf(stderr, "rbfview: %s:%d: %s: '%s'\n", s->path, s->line_no[s->pos], what,
            s->lines[s->pos]);
    return RBFV_EXIT_USAGE;
}

/* What an action asks of rbfv_script_step besides an exit code (> 0). */
enum {
    NEXT = 0,       /* done: on to the next line */
    YIELD = -1,     /* done: the event loop handles what it injected first */
    HOLD = -2,      /* started (spin, sleep): the line ends later */
    NOT_MINE = -3   /* not an action of this group */
};

/* The actions played as injected events: drag, pan, wheel, key, spin. */
static int event_action(rbfv_script *s, rbfv_viewer *v, const char *cmd, const char *a, int n,
                        int ia, int ib, double now)
{
    SDL_Event ev;
    memset(&ev, 0, sizeof ev);
    if ((strcmp(cmd, "drag") == 0 || strcmp(cmd, "pan") == 0) && n == 3) {
        push_drag(cmd[0] == 'd' ? SDL_BUTTON_LEFT : SDL_BUTTON_RIGHT, ia, ib);
    } else if (strcmp(cmd, "wheel") == 0 && n == 2) {
        ev.type = SDL_MOUSEWHEEL;
        ev.wheel.y = ia;
        SDL_PushEvent(&ev);
    } else if (strcmp(cmd, "key") == 0 && n == 2) {
        if (!push_key(a))
            return fail(s, "unknown key");
    } else if (strcmp(cmd, "spin") == 0 && n == 2 && ia > 0) {
        ev.type = SDL_MOUSEBUTTONDOWN;
        ev.button.button = SDL_BUTTON_LEFT;
        SDL_PushEvent(&ev);
        v->num_moving = 0;
        s->spin_start = now;
        s->spin_cpu_start = cpu_ms();
        s->spin_until = now + ia;
        return HOLD;
    } else {
        return NOT_MINE;
    }
    return YIELD;
}

/* `scene NAME N`: a built-in scene of N particles. */
static int open_scene(rbfv_script *s, rbfv_viewer *v, const char *name, const char *count)
{
    rbft_desc src;
    rbft_error e;
    rbft_desc_init(&src);
    if (rbft_scene_from_name(name, &src.generator, &e) != RBFT_OK ||
        !rbft_parse_count(count, &src.n))
        return fail(s, "bad scene");
    src.source = RBFT_SOURCE_GENERATOR;
    src.set = RBFT_SET_OF(RBFT_SET_SOURCE, RBFT_SET_N);
    return rbfv_open(v, &src);
}

/* The actions that change or save the viewer's state directly (rbfview_actions.c). */
static int viewer_action(rbfv_script *s, rbfv_viewer *v, const char *cmd, const char *a,
                         const char *b, int n, int ia, int ib, double now)
{
    int rc = 0;
    if (strcmp(cmd, "set") == 0 && n == 3) {
        if (rbfv_set_value(v, a, b) != 0)
            return fail(s, "bad setting");
    } else if (strcmp(cmd, "wait") == 0 && n == 1) {
    } else if (strcmp(cmd, "screenshot") == 0 && n == 2) {
        rc = rbfv_write_screenshot(v, a);
    } else if (strcmp(cmd, "window-shot") == 0 && n == 2) {
        /* the capture is made by the next draw: the actions after this line wait for it,
         * else they would change what it shows (two runs, two different files) */
        if (s->shot_pending) {
            if (v->window_shot[0])
                return HOLD;
            s->shot_pending = 0;
            return rc;
        }
        if (strlen(a) >= sizeof v->window_shot)
            return fail(s, "path too long");
        strcpy(v->window_shot, a);
        v->redraw = 1;
        s->shot_pending = 1;
        return HOLD;
    } else if (strcmp(cmd, "save-scene") == 0 && n == 2) {
        rc = rbfv_save_scene(v, a);
    } else if (strcmp(cmd, "resize") == 0 && n == 3 && ia >= 16 && ib >= 16) {
        rbfv_resize(v, ia, ib);
    } else if (strcmp(cmd, "sleep") == 0 && n == 2 && ia >= 0) {
        s->sleep_until = now + ia;
        return HOLD;
    } else if (strcmp(cmd, "frame") == 0 && n == 2 && ia >= 0) {
        if (rbfv_step_frame(v, ia - (int)v->frame) != 0)
            return fail(s, "no such frame");
    } else if ((strcmp(cmd, "next") == 0 || strcmp(cmd, "prev") == 0) && n == 1) {
        if (rbfv_step_frame(v, cmd[0] == 'n' ? 1 : -1) != 0)
            return fail(s, "no such frame");
    } else if (strcmp(cmd, "open") == 0 && n == 2) {
        rc = rbfv_open_file(v, a);
        if (rc < 0)
            return fail(s, "path too long");
    } else if (strcmp(cmd, "scene") == 0 && n == 3) {
        rc = open_scene(s, v, a, b);
    } else if (strcmp(cmd, "quit") == 0 && n == 1) {
        v->quit = 1;
        return YIELD;
    } else {
        return fail(s, "unknown action or wrong arguments");
    }
    return rc;
}

int rbfv_script_step(rbfv_script *s, rbfv_viewer *v)
{
    while (s->pos < s->count) {
        char cmd[32], a[MAX_LINE], b[64];
        int n = sscanf(s->lines[s->pos], "%31s %4199s %63s", cmd, a, b), ia = 0, ib = 0, rc;
        double now = rbfv_now_ms();
        if (s->spin_until > 0.0) {
            if (spin_step(s, v, now))
                return 0;
            ++s->pos;
            return 0;
        }
        if (s->sleep_until > 0.0) {
            if (now < s->sleep_until)
                return 0;
            s->sleep_until = 0.0;
            ++s->pos;
            continue;
        }
        if (n >= 2 && !rbft_parse_int(a, -100000, 100000, &ia))
            ia = 0;
        if (n >= 3 && !rbft_parse_int(b, -100000, 100000, &ib))
            ib = 0;
        if ((strcmp(cmd, "wait") == 0 || strcmp(cmd, "screenshot") == 0 ||
             strcmp(cmd, "window-shot") == 0) &&
            !rbfv_is_refined(v))
            return 0; /* until the full frame of this view is on screen */
        rc = event_action(s, v, cmd, a, n, ia, ib, now);
        if (rc == NOT_MINE)
            rc = viewer_action(s, v, cmd, a, b, n, ia, ib, now);
        if (rc == HOLD)
            return 0;
        if (rc > 0)
            return rc;
        ++s->pos;
        if (rc == YIELD)
            return 0;
    }
    return 0;
}
