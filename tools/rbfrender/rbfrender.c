/* rbfrender: render a built-in scene, a particle file or a JSON scene file to
 * PNG/EXR/PFM and print timings. `rbfrender --help` lists the options;
 * docs/tools.md documents them, the scene-file schema and the raw layout.
 * The program's files are listed in rbfrender.h.
 *
 * Layering: scene preset (camera, transfer functions, dt, background chosen
 * for the scene) < --scene-file < command-line options.
 * Exit codes: 0 ok, 1 library or I/O error, 2 bad options or scene file. */
#include "rbfrender.h"

#include "camera_orbit.h"
#include "raw_particles.h"
#include "scene_layers.h"

#include <stdio.h>
#include <string.h>

/* The demo: a scene that looks good and renders 1 MP in well under a second. */
#define DEMO_SCENE RBFT_SCENE_CLUSTERED
#define DEMO_N 200000
#define DEMO_SIZE 1024
#define DEMO_FRAMES 3
#define DEMO_OUTPUT "demo.png"

/* The description to render: the scene file, then the command line on top (the
 * demo under the command line), with the trajectory's items settled and the
 * options checked that need no particles. Returns 0 or an exit code. */
static int describe(options *o, rbft_desc *file_d, rbft_desc *d)
{
    const rbft_desc *layers[2];
    rbft_error e;
    int rc, i;
    /* Scene file, then the command line on top. */
    rbft_desc_init(file_d);
    layers[0] = file_d;
    layers[1] = &o->d;
    if (o->scene_file && rbft_desc_read(o->scene_file, file_d, &e) != RBFT_OK) {
        fprintf(stderr, "rbfrender: %s\n", e.message);
        return e.status == RBFT_ERR_IO ? EXIT_LIB : EXIT_USAGE;
    }
    if (o->demo) {
        rbft_desc demo;
        rbft_desc_init(&demo);
        demo.source = RBFT_SOURCE_GENERATOR;
        demo.generator = DEMO_SCENE;
        demo.n = DEMO_N;
        demo.seed = 1;
        demo.params.width = demo.params.height = DEMO_SIZE;
        strcpy(demo.output, DEMO_OUTPUT);
        demo.set = RBFT_SET_OF(RBFT_SET_SOURCE, RBFT_SET_N, RBFT_SET_SEED, RBFT_SET_WIDTH,
                               RBFT_SET_HEIGHT, RBFT_SET_OUTPUT);
        rbft_desc_merge(&demo, &o->d); /* the command line still wins */
        o->d = demo;
        if (!o->frames)
            o->frames = DEMO_FRAMES;
    }
    rbft_desc_stack(d, layers, 2);
    /* a trajectory, from the scene file or the command line: its first frame gives
     * the camera and the colours unless a frame is named */
    o->all_frames = d->all_frames;
    o->mp4 = d->mp4[0] ? d->mp4 : NULL;
    o->fps = d->fps;
    if (rbft_set_has(o->d.set, RBFT_SET_FRAME) && !rbft_set_has(o->d.set, RBFT_SET_TRAJECTORY))
        o->all_frames = d->all_frames = 0; /* --frame N: that frame alone, even from a
                                           trajectory's scene file */
    if (d->all_frames && !rbft_set_has(d->set, RBFT_SET_FRAME))
        d->read.frame = d->frame_first;

    rc = check_outputs(o, d);
    if (!rc)
        rc = check_trajectory_options(o, d);
    if (!rc)
        rc = check_render_options(o, d, NULL);
    if (rc)
        return rc;
    /* --color-by COLUMN (or the scene file's attribute.source): the reader keeps
     * that column as the attribute */
    d->read.attribute_column = rbft_analysis_column(d->color_by);
    for (i = 0; i < o->num_analysis; ++i)
        if (strcmp(o->analysis_name[i], "color-by") == 0)
            d->read.attribute_column = rbft_analysis_column(o->analysis_arg[i]);
    if (o->view || (rbft_set_has(d->set, RBFT_SET_UP) &&
                    !(rbft_set_has(d->set, RBFT_SET_EYE) && rbft_set_has(d->set, RBFT_SET_LOOK_AT)))) {
        /* a view the fit cannot take (scene_layers.h: the fit's up) */
        rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
        int own_up = rbft_set_has(d->set, RBFT_SET_UP) &&
                     !(rbft_set_has(d->set, RBFT_SET_EYE) &&
                       rbft_set_has(d->set, RBFT_SET_LOOK_AT));
        if (rbf_camera_fit_view(o->view ? o->view : "iso", own_up ? d->camera.up : NULL,
                                &spec) != RBF_OK)
            return usage_error("%s%s", rbf_last_error(), "");
    }
    return 0;
}

/* The particles, checked, molecule defaults applied first. 0 or an exit code
 * (with the particles freed). */
static int load(options *o, rbft_desc *d, rbft_particles *l)
{
    rbft_error e;
    int rc;
    molecular_defaults(o, d);
    rc = cpk_fields(o, d, l);
    if (rc < 0)
        rc = load_particles(d, l);
    if (rc)
        return rc;
    if (rbft_particles_check(l, d->source == RBFT_SOURCE_FILE ? d->file : "scene", &e) !=
        RBFT_OK) {
        fprintf(stderr, "rbfrender: %s\n", e.message);
        rbft_particles_free(l);
        return EXIT_LIB;
    }
    rc = check_render_options(o, d, l);
    if (rc)
        rbft_particles_free(l);
    return rc;
}

/* Preset < scene file < command line (scene_layers.h, as in rbfview), the
 * orbit, the transfer functions from the data and the analysis features.
 * Returns 0 or an exit code (with the particles freed). */
static int prepare(const options *o, const rbft_desc *file_d, rbft_particles *l, rbft_desc *d,
                   rbft_analysis *analysis)
{
    const rbft_desc *layers[2];
    rbft_preset preset;
    rbft_error e;
    int rc, i;
    layers[0] = file_d;
    layers[1] = &o->d;
    {
        size_t outliers = 0;
        if (rbft_desc_preset(d, l, o->view, rbft_desc_aspect(d, DEMO_SIZE), &preset, &outliers,
                             &e) != RBFT_OK) {
            fprintf(stderr, "rbfrender: %s\n", e.message);
            rbft_particles_free(l);
            return EXIT_LIB;
        }
        if (outliers)
            say("camera      fitted, %zu far outlier(s) left out of the view\n", outliers);
        rbft_desc_on_preset(d, &preset, DEMO_SIZE, DEMO_SIZE, layers, 2, d);
    }
    if ((o->orbit[0] != 0.0 || o->orbit[1] != 0.0 || o->orbit[2] != 0.0 || o->orbit[3] != 1.0) &&
        !rbft_camera_orbit(&d->camera, o->orbit[0], o->orbit[1], o->orbit[2], o->orbit[3])) {
        fprintf(stderr, "rbfrender: cannot orbit: the camera eye equals its look-at point\n");
        rbft_particles_free(l);
        return EXIT_USAGE;
    }
    rc = check_camera(&d->camera);
    if (rc) {
        rbft_particles_free(l);
        return rc;
    }
    /* before the auto range samples a field that overflows */
    if (rbft_particles_check_kappa(l, d->params.kappa,
                                   d->source == RBFT_SOURCE_FILE ? d->file : "scene",
                                   &e) != RBFT_OK) {
        fprintf(stderr, "rbfrender: %s\n", e.message);
        rbft_particles_free(l);
        return EXIT_LIB;
    }
    rc = classify(o, file_d, l, &preset, d);
    if (rc) {
        rbft_particles_free(l);
        return rc;
    }
    /* the scene file's analysis features, the command line's on top */
    if (rbft_desc_analysis(d, l->num_fields, analysis, &d->params, &e) != RBFT_OK) {
        fprintf(stderr, "rbfrender: %s\n", e.message);
        rbft_particles_free(l);
        return e.status == RBFT_ERR_IO ? EXIT_LIB : EXIT_USAGE;
    }
    for (i = 0; i < o->num_analysis; ++i)
        if (rbft_analysis_option(analysis, &d->params, o->analysis_name[i], o->analysis_arg[i],
                                 &e) != RBFT_OK) {
            rbft_particles_free(l);
            fprintf(stderr, "rbfrender: %s\n", e.message);
            return EXIT_USAGE;
        }
    if (d->source == RBFT_SOURCE_FILE && rbft_analysis_cpk_balls(analysis, &d->params, l))
        say("balls       CPK colours of the fields' elements\n");
    rbft_desc_record_analysis(analysis, &d->params, l->num_fields, d);
    if ((uint32_t)d->tfns.count != l->num_fields) {
        fprintf(stderr, "rbfrender: %d transfer function(s) for a scene with %u field(s)\n",
                d->tfns.count, l->num_fields);
        rbft_particles_free(l);
        return EXIT_USAGE;
    }
    return 0;
}

/* The scene of the particles with the analysis features applied, committed,
 * and its summary. Returns 0 or an exit code; *scene is set when created. */
static int build_scene(const options *o, rbft_desc *d, const rbft_particles *l,
                       rbft_analysis *analysis, rbf_scene **out)
{
    rbf_scene *scene = NULL;
    rbf_scene_info info;
    rbft_error e;
    rbf_status st;
    st = rbf_scene_create(&scene);
    if (st != RBF_OK)
        return lib_error("rbf_scene_create", st);
    *out = scene;
    st = rbft_particles_apply(l, scene);
    if (st == RBF_OK && rbft_analysis_apply(analysis, l, scene, &d->params, &e) != RBFT_OK) {
        fprintf(stderr, "rbfrender: %s\n", e.message);
        return e.status == RBFT_ERR_ARGUMENT ? EXIT_USAGE : EXIT_LIB;
    }
    /* a trajectory colours every frame over the first one's attribute range: fixed
     * here, so that --save-scene records it and one frame replays alike */
    if (st == RBF_OK && o->all_frames && analysis->color_by[0] && !analysis->range_set &&
        analysis->map.num_points >= 2) {
        memcpy(analysis->range, analysis->shown_range, sizeof analysis->range);
        analysis->range_set = 1;
    }
    if (st == RBF_OK && analysis->color_by[0]) /* and the symlog threshold the data chose */
        rbft_desc_record_analysis(analysis, &d->params, l->num_fields, d);
    if (st == RBF_OK && rbft_set_any(d->set, RBFT_SET_OF(RBFT_SET_BVH_QUALITY, RBFT_SET_LEAF_SIZE)))
        st = rbf_scene_set_bvh_options(scene, d->bvh_quality, d->leaf_size);
    if (st == RBF_OK)
        st = rbf_scene_commit(scene);
    if (st == RBF_OK)
        st = rbf_scene_get_info(scene, &info);
    if (st != RBF_OK) {
        return lib_error("scene set-up", st);
    }
    print_scene(d, l, &info);
    say("tfns        %d (%s)\n", d->tfns.count,
        d->colormap[0] ? d->colormap : "preset or scene file");
    return 0;
}

/* --save-scene: exactly what will be rendered, with the backend resolved. */
static int save_scene(const options *o, const rbft_desc *d)
{
    rbft_error e;
    if (o->save_scene) {
        rbft_desc rec = *d;
        rbf_isa isa;
        if (!d->reference && rbf_isa_resolve(d->params.isa, &isa) == RBF_OK)
            rec.params.isa = isa;
        if (rbft_desc_write(o->save_scene, &rec, &e) != RBFT_OK) {
            fprintf(stderr, "rbfrender: %s\n", e.message);
            return EXIT_LIB;
        }
        say("saved       %s\n", o->save_scene);
    }
    return 0;
}

int main(int argc, char **argv)
{
    options o;
    rbft_desc file_d, d;
    rbft_particles l;
    rbft_error e;
    rbf_scene *scene = NULL;
    int rc;
    rbft_analysis analysis;

    memset(&o, 0, sizeof o);
    memset(&analysis, 0, sizeof analysis);
    rbft_desc_init(&o.d);
    o.orbit[3] = 1.0;
    o.fps = 24;
    rc = parse_args(argc, argv, &o);
    if (rc)
        return rc;
    say_set_quiet(o.quiet);
    rc = describe(&o, &file_d, &d);
    if (!rc)
        rc = load(&o, &d, &l);
    if (!rc)
        rc = prepare(&o, &file_d, &l, &d, &analysis);
    if (rc)
        return rc;

    if (o.write_raw) {
        if (rbft_raw_write(o.write_raw, &l, &e) != RBFT_OK) {
            fprintf(stderr, "rbfrender: %s\n", e.message);
            rbft_particles_free(&l);
            return EXIT_LIB;
        }
        say("wrote       %s (%zu particles, raw)\n", o.write_raw, l.n);
    }
    if (!(!o.write_raw || d.output[0] || o.demo)) { /* --write-raw alone: no render */
        rbft_particles_free(&l);
        return 0;
    }
    rc = build_scene(&o, &d, &l, &analysis, &scene);
    if (!rc && o.save_scene)
        rc = save_scene(&o, &d);
    if (!rc)
        rc = o.all_frames ? render_trajectory(&o, &d, &analysis) : render_frames(&o, &d, &l, scene);
    rbft_analysis_free(&analysis);
    rbf_scene_release(scene);
    rbft_particles_free(&l);
    return rc;
}
