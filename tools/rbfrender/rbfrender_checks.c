/* rbfrender's refusals before the work (rbfrender.h): every output checked
 * before a long render, options that need others, render values in option
 * terms, camera coordinates out of range. */
#include "rbfrender.h"

#include "frame_sequence.h"
#include "mp4_check.h"
#include "option_checks.h"
#include "paths.h"

#include <math.h>
#include <stdio.h>

/* Every file we will write, checked before the work: name, extension, directory. */
int check_outputs(const options *o, const rbft_desc *d)
{
    rbft_error e;
    if ((d->output[0] && rbft_check_image_output(d->output, "-o", &e) != RBFT_OK) ||
        (o->save_scene && rbft_check_writable(o->save_scene, "--save-scene", &e) != RBFT_OK) ||
        (o->write_raw && rbft_check_writable(o->write_raw, "--write-raw", &e) != RBFT_OK) ||
        (o->mp4 && rbft_check_writable(o->mp4, "--mp4", &e) != RBFT_OK)) {
        fprintf(stderr, "rbfrender: %s\n", e.message);
        return e.status == RBFT_ERR_IO ? EXIT_LIB : EXIT_USAGE;
    }
    return 0;
}

/* --all-frames and --mp4 need a file, and --mp4 numbered PNGs and ffmpeg. */
int check_trajectory_options(const options *o, const rbft_desc *d)
{
    if (!o->all_frames && !o->mp4)
        return 0;
    if (d->source != RBFT_SOURCE_FILE)
        return usage_error("--all-frames and --mp4 need a particle file (--file)%s%s", "", "");
    if (o->mp4 && !o->all_frames)
        return usage_error("--mp4 needs --all-frames%s%s", "", "");
    if (o->mp4 && (rbft_image_kind_of(d->output) != RBFT_IMAGE_PNG))
        return usage_error("--mp4 encodes the numbered PNG frames: give -o NAME.png%s%s", "", "");
    if (o->mp4 && !rbft_have_ffmpeg()) {
        fprintf(stderr, "rbfrender: --mp4: ffmpeg is not installed (Debian package ffmpeg); "
                        "the PNG frames can be rendered without --mp4\n");
        return EXIT_LIB;
    }
    return 0;
}

/* Render values, mode-ignored options and (after loading, p != NULL) field
 * ids, refused in option terms (option_checks.h). Returns 0 or EXIT_USAGE. */
int check_render_options(const options *o, const rbft_desc *d, const rbft_particles *p)
{
    const rbft_cli_analysis an = {o->analysis_name, o->analysis_arg, o->num_analysis};
    rbft_error e;
    if (p && d->cell && !p->has_cell) {
        fprintf(stderr, "rbfrender: --cell: %s has no periodic cell (docs/formats.md, "
                "\"Periodic cells\", lists the formats that give one)\n",
                d->source == RBFT_SOURCE_FILE ? d->file : "a generated scene");
        return EXIT_USAGE;
    }
    if ((p ? rbft_check_field_ids(&an, p, &e)
           : rbft_check_render_options(&o->d, d, &an, &e)) == RBFT_OK)
        return 0;
    fprintf(stderr, "rbfrender: %s\nTry 'rbfrender --help'.\n", e.message);
    return EXIT_USAGE;
}

/* Camera coordinates beyond RBFT_MAX_COORD make eye - look_at overflow (the
 * library would then say "eye equals look_at"): say what is wrong instead. */
#define RBFT_MAX_COORD RBF_COORD_MAX
int check_camera(const rbf_camera *c)
{
    static const char *const names[3] = {"eye", "look_at", "up"};
    const double *v[3];
    int k, a;
    v[0] = c->eye;
    v[1] = c->look_at;
    v[2] = c->up;
    for (k = 0; k < 3; ++k)
        for (a = 0; a < 3; ++a)
            if (!(fabs(v[k][a]) <= RBFT_MAX_COORD)) {
                fprintf(stderr,
                        "rbfrender: camera %s (%g, %g, %g) is out of range: coordinates must "
                        "lie within +-%g\n",
                        names[k], v[k][0], v[k][1], v[k][2], RBFT_MAX_COORD);
                return EXIT_USAGE;
            }
    return 0;
}
