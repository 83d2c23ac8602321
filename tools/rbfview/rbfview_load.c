/* rbfview: options, loading a scene (the layering of rbfrender: the scene's
 * preset < --scene-file < options), transfer-function edits. It calls no
 * other file of rbfview but the render thread's: the callers mark the change. */
#define _POSIX_C_SOURCE 200809L
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis_options.h"
#include "cli_parse.h"
#include "param_options.h"
#include "particle_file.h"
#include "rbfview.h"
#include "scene_layers.h"
#include "tfn_colormap.h"
#include "tfn_from_data.h"

#define DEFAULT_SIZE 800

static void usage(FILE *f)
{
    fprintf(f,
        "usage: rbfview [options]\n"
        "An interactive window over rbfvol. Loads what rbfrender loads.\n"
        "\n"
        "  --scene NAME --n N --seed S   built-in scene (default clustered, 200000, 1)\n"
        "  --file PATH                   particle file (any format rbfrender reads)\n"
        "%s"
        "  --scene-file F.json           a render description (rbfrender's schema)\n"
        "  --colormap LIST (--tf)        colour maps per field: %s\n"
        "  --isa I --threads N           backend, worker threads (0 = one per core)\n"
        "  --width W --height H          window size (default %d x %d)\n"
        "  --view V                      fitted view: iso | x | -x | y | -y | z | -z\n"
        "                                (axis views orthographic; docs/tools.md)\n"
        "  --script FILE                 play actions from FILE (docs/viewer.md)\n"
        "  -h, --help                    this text\n"
        "\n"
        "Mouse: left drag orbits, right drag (or shift + left) pans, wheel zooms.\n"
        "Keys (shift = up): s sigma, k kappa, d dt, a alpha_ext, o opacity,\n"
        "  1/2 lower/raise the low end of the colour range, 3/4 the high end,\n"
        "  c colour map, F1..F8 toggle fields, b backend, l lighting, g spheres,\n  r reset view,\n"
        "  p screenshot, w save scene, space play/pause frames, left/right step,\n"
        "  h overlay, q or Esc quit.\n",
        rbft_read_options_help(), rbft_tfn_ramp_names(), DEFAULT_SIZE, DEFAULT_SIZE);
    fprintf(f, "\nRender parameters (the library's table: its ranges, and the library's defaults\n"
               "where the lines above name none of this program's or the scene's preset):\n");
    rbft_param_options_help(f, NULL); /* apply_option takes every one of them */
}

static int usage_error(const char *what, const char *arg)
{
    fprintf(stderr, "rbfview: %s '%s'\nTry 'rbfview --help'.\n", what, arg);
    return RBFV_EXIT_USAGE;
}

static int copy_path(char *dst, size_t cap, const char *src)
{
    if (strlen(src) >= cap)
        return 0;
    strcpy(dst, src);
    return 1;
}

/* One option; returns 0 or an exit code. */
static int apply_option(rbfv_options *o, const char *name, const char *arg)
{
    rbft_desc *d = &o->cli;
    rbft_error e;
    int num_params = 0;
    const rbft_param_option *params = rbft_param_options(&num_params);
    for (int k = 0; k < num_params; ++k) /* numbers: the library's row checks them */
        if (strcmp(name, params[k].option + 2) == 0) { /* "--dt" without its dashes */
            if (rbft_parse_param(&d->params, params[k].key, params[k].option, arg, &e) != RBFT_OK)
                return usage_error(e.message, arg);
            rbft_set_add(&d->set, params[k].bit);
            return 0;
        }
    if (strcmp(name, "scene") == 0) {
        if (rbft_scene_from_name(arg, &d->generator, &e) != RBFT_OK)
            return usage_error(e.message, arg);
        d->source = RBFT_SOURCE_GENERATOR;
        rbft_set_add(&d->set, RBFT_SET_SOURCE);
    } else if (strcmp(name, "n") == 0 || strcmp(name, "seed") == 0) {
        int is_n = name[0] == 'n';
        if (!rbft_parse_count(arg, is_n ? &d->n : &d->seed))
            return usage_error("bad count", arg);
        rbft_set_add(&d->set, is_n ? RBFT_SET_N : RBFT_SET_SEED);
    } else if (strcmp(name, "file") == 0) {
        if (!copy_path(d->file, sizeof d->file, arg))
            return usage_error("path too long", arg);
        d->source = RBFT_SOURCE_FILE;
        rbft_set_add(&d->set, RBFT_SET_SOURCE);
    } else if (strcmp(name, "format") == 0) {
        if (rbft_format_check(arg, &e) != RBFT_OK || !copy_path(d->format, sizeof d->format, arg))
            return usage_error("bad format", arg);
        rbft_set_add(&d->set, RBFT_SET_FORMAT);
    } else if (strcmp(name, "scene-file") == 0) {
        if (rbft_desc_read(arg, &o->file, &e) != RBFT_OK) {
            fprintf(stderr, "rbfview: %s\n", e.message);
            return e.status == RBFT_ERR_IO ? RBFV_EXIT_LIB : RBFV_EXIT_USAGE;
        }
    } else if (strcmp(name, "colormap") == 0 || strcmp(name, "tf") == 0) {
        o->colormap = arg;
    } else if (strcmp(name, "script") == 0) {
        o->script = arg;
    } else if (strcmp(name, "view") == 0) {
        rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
        if (rbf_camera_fit_view(arg, NULL, &spec) != RBF_OK)
            return usage_error(rbf_last_error(), arg);
        o->view = arg;
    } else if (strcmp(name, "isa") == 0) {
        if (rbf_isa_from_name(arg, &d->params.isa) != RBF_OK)
            return usage_error("unknown --isa", arg);
        rbft_set_add(&d->set, RBFT_SET_ISA);
    } else if (strcmp(name, "threads") == 0) {
        if (!rbft_parse_int(arg, 0, 4096, &d->params.threads))
            return usage_error("bad --threads", arg);
        rbft_set_add(&d->set, RBFT_SET_THREADS);
    } else if (strcmp(name, "width") == 0 || strcmp(name, "height") == 0) {
        int is_w = name[0] == 'w';
        if (!rbft_parse_int(arg, 16, 16384, is_w ? &d->params.width : &d->params.height))
            return usage_error("bad window size", arg);
        rbft_set_add(&d->set, is_w ? RBFT_SET_WIDTH : RBFT_SET_HEIGHT);
    } else if (rbft_desc_read_option(d, name, arg, &e) != RBFT_OK) {
        return usage_error(e.message, arg ? arg : "");
    }
    return 0;
}

int rbfv_parse_args(int argc, char **argv, rbfv_options *o)
{
    int i;
    memset(o, 0, sizeof *o);
    rbft_desc_init(&o->cli);
    rbft_desc_init(&o->file);
    for (i = 1; i < argc; ++i) {
        const char *name = argv[i], *arg = NULL, *eq;
        char buf[64];
        int takes_arg, rc;
        if (strcmp(name, "-h") == 0 || strcmp(name, "--help") == 0) {
            usage(stdout);
            exit(0);
        }
        if (strncmp(name, "--", 2) != 0 || !name[2])
            return usage_error("unexpected argument", name);
        name += 2;
        eq = strchr(name, '=');
        if (eq) {
            if ((size_t)(eq - name) >= sizeof buf)
                return usage_error("unknown option", argv[i]);
            memcpy(buf, name, (size_t)(eq - name));
            buf[eq - name] = '\0';
            name = buf;
            arg = eq + 1;
        }
        takes_arg = rbft_read_option_arity(name);
        if (takes_arg < 0)
            takes_arg = 1; /* every rbfview option takes a value */
        if (takes_arg && !arg) {
            if (i + 1 >= argc)
                return usage_error("option needs a value:", argv[i]);
            arg = argv[++i];
        }
        rc = apply_option(o, name, arg);
        if (rc)
            return rc;
    }
    return 0;
}

/* ------------------------------------------------------------ loading */
static const char *const colormaps[] = {"loaded", "viridis", "inferno", "heat", "grey",
                                        "cool", "rainbow", NULL};

const char *rbfv_colormap_name(int index)
{
    return index >= 0 && index < (int)(sizeof colormaps / sizeof colormaps[0]) ? colormaps[index]
                                                                              : NULL;
}

static void print_error(const rbft_error *e)
{
    fprintf(stderr, "rbfview: %s\n", e->message);
}

static int lib_error(const char *what)
{
    fprintf(stderr, "rbfview: %s failed: %s\n", what, rbf_last_error());
    return RBFV_EXIT_LIB;
}

static void copy_column(char *dst, size_t cap, const char *src)
{
    dst[0] = '\0';
    if (src && strlen(src) < cap)
        strcpy(dst, src);
}

/* The frames of d's file: the open trajectory when stepping through it,
 * else a newly opened one (which the caller closes unless it installs it). */
static rbft_status open_frames(rbfv_viewer *v, const rbft_desc *d, const rbf_read_options *read,
                               int keep_view, rbft_trajectory **traj, size_t *frames,
                               rbft_error *e)
{
    const char *attr = read->attribute_column ? read->attribute_column : "";
    if (keep_view && v->traj && strcmp(v->traj_file, d->file) == 0 &&
        strcmp(v->traj_attribute_column[v->traj_slot], attr) == 0) {
        *traj = v->traj;
        *frames = v->num_frames;
        return RBFT_OK;
    }
    if (strlen(d->file) >= sizeof v->traj_file)
        return rbft_fail(e, RBFT_ERR_ARGUMENT, "path too long");
    /* the trajectory keeps pointers to the path, format and option strings: give
     * it copies that live as long as the viewer (one open file at a time) */
    {
        rbf_read_options keep = *read;
        int slot = v->traj ? !v->traj_slot : 0; /* not the strings the open one uses */
        v->traj_new_slot = slot;
        copy_column(v->traj_path[slot], sizeof v->traj_path[slot], d->file);
        copy_column(v->traj_format[slot], sizeof v->traj_format[slot], d->format);
        copy_column(v->traj_radius_column[slot], sizeof v->traj_radius_column[slot],
                    read->radius_column);
        copy_column(v->traj_value_column[slot], sizeof v->traj_value_column[slot],
                    read->value_column);
        keep.radius_column = read->radius_column ? v->traj_radius_column[slot] : NULL;
        copy_column(v->traj_attribute_column[slot], sizeof v->traj_attribute_column[slot], attr);
        keep.value_column = read->value_column ? v->traj_value_column[slot] : NULL;
        keep.attribute_column = read->attribute_column ? v->traj_attribute_column[slot] : NULL;
        return rbft_trajectory_open(v->traj_path[slot], v->traj_format[slot], &keep, traj,
                                    frames, e);
    }
}

/* Frees what rbfv_load built and did not install. */
static void drop(rbfv_viewer *v, rbf_scene *scene, rbft_particles *p, rbft_trajectory *traj,
                 rbft_analysis *a)
{
    rbf_scene_release(scene);
    rbft_particles_free(p);
    if (traj != v->traj)
        rbft_trajectory_close(traj);
    if (a) {
        rbft_analysis_free(a);
        free(a);
    }
}

/* What rbfv_load builds before it installs it. */
typedef struct loaded {
    rbft_particles p;
    rbft_trajectory *traj; /* v->traj when stepping through it */
    size_t frames;
    rbft_preset preset;
    rbft_desc base;          /* preset < scene file < options (< the source switched to) */
    int keep;                /* keep the view and settings shown (a frame, a colour-by change) */
    rbft_analysis *analysis; /* the analysis features of what is shown */
    rbf_render_params ap;    /* the parameters pointing into analysis */
    rbf_scene *scene;
} loaded;

/* The particles of d's source (frame v->frame) into b->p, and a file's frames.
 * A molecule's balls are CPK-coloured: one field per element, as in rbfrender
 * (a file without elements, e.g. a LAMMPS dump of types only, loads as asked
 * instead; d then records the field mode that worked). */
static rbft_status read_source(rbfv_viewer *v, rbft_desc *d, rbf_read_options *read,
                               int keep_view, loaded *b, rbft_error *e)
{
    rbf_field_mode asked = read->field_mode;
    rbft_status ts = RBFT_OK;
    int elements;
    if (d->source == RBFT_SOURCE_GENERATOR) {
        ts = rbft_scene_generate(d->generator, d->n, d->seed, &b->p, e);
        if (ts == RBFT_OK && v->frame > 0) {
            rbft_particles_free(&b->p);
            ts = rbft_fail(e, RBFT_ERR_ARGUMENT, "a built-in scene has one frame, not %u",
                           v->frame + 1);
        }
        return ts;
    }
    elements = keep_view ? v->desc.read.field_mode == RBF_FIELD_ELEMENT /* as shown */
                         : rbft_desc_wants_elements(d) && !v->opt.colormap &&
                               !rbft_set_has(d->set, RBFT_SET_SPHERE_SCALE);
    for (int attempt = elements ? 0 : 1; attempt < 2; ++attempt) {
        read->field_mode = attempt == 0 ? RBF_FIELD_ELEMENT : asked;
        b->traj = NULL;
        ts = open_frames(v, d, read, keep_view, &b->traj, &b->frames, e);
        if (ts == RBFT_OK && v->frame >= b->frames)
            ts = rbft_fail(e, RBFT_ERR_ARGUMENT, "%s: frame %u requested, the file has %zu",
                           d->file, v->frame, b->frames);
        if (ts == RBFT_OK)
            ts = rbft_trajectory_read(b->traj, v->frame, &b->p, e);
        if (ts != RBFT_OK && b->traj && b->traj != v->traj)
            rbft_trajectory_close(b->traj);
        if (ts == RBFT_OK) {
            if (attempt == 0)
                rbft_set_add(&d->set, RBFT_SET_FIELD_MODE);
            break;
        }
    }
    if (ts != RBFT_OK)
        b->traj = NULL;
    return ts;
}

/* The transfer functions of b->base: a file's first view takes them from its
 * data, as rbfrender chooses them (tfn_from_data.h; --colormap names the maps);
 * a trajectory's next frame, or a colour-by change, keeps the colours it has.
 * 0 or an exit code, the message printed. */
static int choose_tfns(rbfv_viewer *v, const rbft_desc *d, int keep_view, loaded *b)
{
    const rbfv_options *o = &v->opt;
    rbft_error e;
    if (d->source == RBFT_SOURCE_FILE &&
        !(keep_view && b->p.num_fields == (uint32_t)v->base_tfns.count)) {
        rbft_classify_request req;
        rbft_classify_report rep;
        req.given = rbft_set_none();
        req.range_auto = 0;
        if (o->colormap) {
            copy_column(b->base.colormap, sizeof b->base.colormap, o->colormap);
            rbft_set_add(&req.given, RBFT_SET_COLORMAP);
        }
        if (rbft_classify_from_data(&req, o->file.set, &b->preset, &b->p, &b->base, &rep, &e) !=
            RBFT_OK) {
            print_error(&e);
            return e.status == RBFT_ERR_ARGUMENT ? RBFV_EXIT_USAGE : RBFV_EXIT_LIB;
        }
        if (rep.sampled) { /* the keys stretch the colour maps from the range found */
            b->preset.tf_x0 = rep.range[0];
            b->preset.tf_x1 = rep.range[1];
            b->preset.tf_amax = rep.a_max;
        }
    } else if (o->colormap &&
               rbft_colormap_list(o->colormap, (int)b->p.num_fields, b->preset.tf_x0,
                                  b->preset.tf_x1, b->preset.tf_amax, &b->base.tfns, &e) !=
                   RBFT_OK) {
        print_error(&e);
        return e.status == RBFT_ERR_ARGUMENT ? RBFV_EXIT_USAGE : RBFV_EXIT_LIB;
    }
    if ((uint32_t)b->base.tfns.count != b->p.num_fields) {
        fprintf(stderr, "rbfview: %d transfer function(s) for a scene with %u field(s)\n",
                b->base.tfns.count, b->p.num_fields);
        return RBFV_EXIT_USAGE;
    }
    return 0;
}

/* b->base: d's source on its preset, under the layers (as in rbfrender), with
 * a molecule's balls and lighting on a first view. 0 or an exit code. */
static int describe(rbfv_viewer *v, const rbft_desc *d, const rbft_desc *const *layers,
                    const rbf_read_options *read, int keep_view, loaded *b)
{
    rbft_desc *base = &b->base;
    rbft_error e;
    if (rbft_desc_preset(d, &b->p, v->opt.view, rbft_desc_aspect(d, DEFAULT_SIZE), &b->preset,
                         NULL, &e) != RBFT_OK) {
        print_error(&e);
        return RBFV_EXIT_LIB;
    }
    rbft_desc_on_preset(d, &b->preset, DEFAULT_SIZE, DEFAULT_SIZE, layers, 3, base);
    base->read = *read;
    if (d->source == RBFT_SOURCE_FILE)
        base->set = rbft_set_union(base->set, RBFT_SET_READ_ALL);
    if (rbft_desc_molecular(d) && !keep_view) { /* balls and lighting, as rbfrender */
        if (!rbft_set_has(d->set, RBFT_SET_SPHERE_SCALE)) {
            base->params.sphere_scale = base->params.sigma < 0.5f ? base->params.sigma : 0.5f;
            rbft_set_add(&base->set, RBFT_SET_SPHERE_SCALE);
        }
        if (!rbft_set_has(d->set, RBFT_SET_LIGHTING)) {
            base->params.lighting = 1;
            rbft_set_add(&base->set, RBFT_SET_LIGHTING);
        }
    }
    copy_column(base->radius_column, sizeof base->radius_column, read->radius_column);
    copy_column(base->value_column, sizeof base->value_column, read->value_column);
    base->read.radius_column = base->read.value_column = NULL; /* d's buffers: not kept */
    base->read.attribute_column = NULL;
    return choose_tfns(v, d, keep_view, b);
}

/* b->analysis and b->scene: the particles with the analysis features (colour by
 * attribute, ball colours) of what is shown. 0 or an exit code. */
static int build_scene(rbfv_viewer *v, int source, loaded *b)
{
    rbft_error e;
    rbf_status st;
    b->analysis = (rbft_analysis *)calloc(1, sizeof *b->analysis);
    b->ap = b->keep ? v->desc.params : b->base.params;
    if (!b->analysis) {
        fprintf(stderr, "rbfview: out of memory\n");
        return RBFV_EXIT_LIB;
    }
    if (rbft_desc_analysis(b->keep ? &v->desc : &b->base, b->p.num_fields, b->analysis, &b->ap,
                           &e) != RBFT_OK) {
        print_error(&e);
        return RBFV_EXIT_USAGE;
    }
    if (source == RBFT_SOURCE_FILE)
        rbft_analysis_cpk_balls(b->analysis, &b->ap, &b->p); /* element fields: CPK balls */
    st = rbf_scene_create(&b->scene);
    if (st == RBF_OK)
        st = rbft_particles_apply(&b->p, b->scene);
    if (st == RBF_OK && rbft_analysis_apply(b->analysis, &b->p, b->scene, &b->ap, &e) != RBFT_OK) {
        print_error(&e);
        return RBFV_EXIT_LIB;
    }
    if (st == RBF_OK &&
        rbft_set_any(b->base.set, RBFT_SET_OF(RBFT_SET_BVH_QUALITY, RBFT_SET_LEAF_SIZE)))
        st = rbf_scene_set_bvh_options(b->scene, b->base.bvh_quality, b->base.leaf_size);
    if (st == RBF_OK)
        st = rbf_scene_commit(b->scene);
    return st == RBF_OK ? 0 : lib_error("scene set-up");
}

/* The description shown: b->base, or on a kept view the camera, settings and
 * analysis items shown with b->base's source and read items. */
static void install_desc(rbfv_viewer *v, loaded *b)
{
    rbft_desc *base = &b->base;
    if (b->keep) {
        rbft_desc kept = v->desc;
        v->desc = *base;
        v->desc.camera = kept.camera;
        v->desc.params = kept.params;
        memcpy(v->desc.color_by, kept.color_by, sizeof kept.color_by);
        memcpy(v->desc.color_map, kept.color_map, sizeof kept.color_map);
        memcpy(v->desc.color_range, kept.color_range, sizeof kept.color_range);
        v->desc.color_scale = kept.color_scale, v->desc.color_linthresh = kept.color_linthresh;
        rbft_set_remove(&v->desc.set, RBFT_SET_COLOR_LINTHRESH);
        if (rbft_set_has(kept.set, RBFT_SET_COLOR_LINTHRESH))
            rbft_set_add(&v->desc.set, RBFT_SET_COLOR_LINTHRESH);
        rbft_set_add(&v->desc.set, RBFT_SET_COLOR_SCALE);
        memcpy(v->desc.sphere_colors, kept.sphere_colors, sizeof kept.sphere_colors);
        v->desc.num_sphere_colors = kept.num_sphere_colors;
        rbft_set_remove(&v->desc.set, RBFT_SET_COLOR_RANGE);
        if (rbft_set_has(kept.set, RBFT_SET_COLOR_RANGE))
            rbft_set_add(&v->desc.set, RBFT_SET_COLOR_RANGE);
        return;
    }
    if (v->desc.params.width > 0 && v->window) /* keep the window's size */
        base->params.width = v->desc.params.width, base->params.height = v->desc.params.height;
    v->desc = *base;
    v->home = base->camera;
    v->base_tfns = base->tfns;
    v->tf_x0 = v->range_x0 = b->preset.tf_x0;
    v->tf_x1 = v->range_x1 = b->preset.tf_x1;
    v->tf_amax = b->preset.tf_amax;
    v->colormap = 0;
    /* fields a scene file hides start hidden (F1 ... F8 show them) */
    v->hidden = base->params.visible_fields
                    ? (uint32_t)(~base->params.visible_fields &
                                 (v->num_fields >= 32 ? 0xffffffffu
                                                      : (1u << v->num_fields) - 1u))
                    : 0;
}

/* Installs what b holds: the render thread lets go of the old scene (and
 * analysis) first. */
static void install(rbfv_viewer *v, const rbft_desc *src, loaded *b)
{
    rbfv_renderer_set_scene(v->rt, NULL);
    rbf_scene_release(v->scene);
    v->scene = b->scene;
    if (v->analysis) {
        rbft_analysis_free(v->analysis);
        free(v->analysis);
    }
    v->analysis = b->analysis;
    if (b->traj != v->traj) {
        rbft_trajectory_close(v->traj);
        v->traj = b->traj;
        v->traj_slot = v->traj_new_slot;
    }
    v->num_frames = b->frames;
    if (b->traj)
        strcpy(v->traj_file, b->base.file);
    v->num_particles = b->p.n;
    v->num_fields = b->p.num_fields;
    for (uint32_t f = 0; f < 8; ++f) /* names ("O", "type 2"), or "" */
        snprintf(v->field_names[f], sizeof v->field_names[f], "%s",
                 f < b->p.num_fields ? b->p.field_names[f] : "");
    rbft_particles_free(&b->p); /* the scene holds its own copy */
    if (src && src != &v->source) {
        v->source = *src;
        v->has_source = 1;
    }
    install_desc(v, b);
    /* the pointers into the installed analysis */
    v->desc.params.attribute_colormap = b->ap.attribute_colormap;
    v->desc.params.sphere_colors = b->ap.sphere_colors;
    rbfv_update_tfns(v);
    v->moving_tuned = 0;
    rbfv_renderer_set_scene(v->rt, v->scene);
}

int rbfv_load(rbfv_viewer *v, const rbft_desc *src, int keep_view)
{
    loaded b;
    const rbft_desc *layers[3];
    rbft_desc d;
    rbf_read_options read;
    rbft_error e;
    rbft_status ts;
    int rc;

    memset(&b, 0, sizeof b);
    b.frames = 1;
    layers[0] = &v->opt.file;
    layers[1] = &v->opt.cli;
    layers[2] = src;
    rbft_desc_stack(&d, layers, 3);
    read = rbft_desc_read_options(&d); /* defaults < scene file < options */
    read.frame = v->frame;
    /* colour by a file column: the reader keeps it as the attribute (as rbfrender) */
    read.attribute_column = rbft_analysis_column(d.color_by);
    ts = read_source(v, &d, &read, keep_view, &b, &e);
    if (ts != RBFT_OK) {
        print_error(&e);
        return ts == RBFT_ERR_ARGUMENT ? RBFV_EXIT_USAGE : RBFV_EXIT_LIB;
    }
    rc = describe(v, &d, layers, &read, keep_view, &b);
    /* a trajectory frame (or a colour-by change) keeps the view and settings */
    b.keep = keep_view && b.p.num_fields == (uint32_t)v->base_tfns.count;
    if (!rc)
        rc = build_scene(v, d.source, &b);
    if (rc) {
        drop(v, b.scene, &b.p, b.traj, b.analysis);
        return rc;
    }
    install(v, src, &b);
    return 0;
}

void rbfv_unload(rbfv_viewer *v)
{
    if (v->rt)
        rbfv_renderer_set_scene(v->rt, NULL);
    rbf_scene_release(v->scene);
    v->scene = NULL;
    rbft_trajectory_close(v->traj);
    v->traj = NULL;
    if (v->analysis) {
        rbft_analysis_free(v->analysis);
        free(v->analysis);
        v->analysis = NULL;
    }
}

int rbfv_update_tfns(rbfv_viewer *v)
{
    rbft_tfns t = v->base_tfns;
    const char *name = rbfv_colormap_name(v->colormap);
    const uint32_t all = v->num_fields >= 32 ? 0xffffffffu : (1u << v->num_fields) - 1u;
    float scale;
    int f, k, none_shown;
    if (v->colormap > 0 && name) {
        rbft_error e;
        if (rbft_colormap_list(name, (int)v->num_fields, v->tf_x0, v->tf_x1, v->tf_amax, &t,
                               &e) != RBFT_OK) {
            snprintf(v->status, sizeof v->status, "%s", e.message);
            return 1;
        }
    }
    /* Hidden fields are left out by visible_fields (no evaluations for them); with
     * every field hidden (0 would show all) the volume turns transparent instead,
     * keeping the colours the balls take from the transfer functions. */
    none_shown = v->num_fields > 0 && (v->hidden & all) == all;
    v->desc.params.visible_fields =
        none_shown || !(v->hidden & all) ? 0 : (uint64_t)(all & ~v->hidden);
    /* stretch [tf_x0, tf_x1] onto [range_x0, range_x1] (x stays increasing) */
    scale = v->tf_x1 > v->tf_x0 ? (v->range_x1 - v->range_x0) / (v->tf_x1 - v->tf_x0) : 1.0f;
    for (f = 0; f < t.count; ++f)
        for (k = 0; k < t.num_points[f]; ++k) {
            rbf_tfn_point *pt = &t.points[f][k];
            if (v->range_x0 != v->tf_x0 || v->range_x1 != v->tf_x1)
                pt->x = v->range_x0 + (pt->x - v->tf_x0) * scale;
            if (none_shown)
                pt->rgba[3] = 0.0f;
        }
    v->desc.tfns = t;
    return 0;
}
