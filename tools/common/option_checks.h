/* rbfrender's render values checked in option terms before any work
 * (tools/common/option_checks.c): values the renderer would refuse, options the
 * chosen mode ignores, and field ids the loaded file does not have. Each
 * failure is RBFT_ERR_ARGUMENT (exit 2) with a message naming the option. */
#ifndef RBFT_OPTION_CHECKS_H
#define RBFT_OPTION_CHECKS_H

#include "rbft_error.h"
#include "scene_file.h"
#include "scenes.h"

/* The analysis options of a command line, as rbfrender collects them
 * (names without "--"; arg NULL for options without a value). */
typedef struct rbft_cli_analysis {
    const char *const *name, *const *arg;
    int count;
} rbft_cli_analysis;

/* Before loading: cli holds the items the command line gave (its set bits),
 * final the stacked description (scene file, command line). Checks
 *   --dt, --sigma, --kappa, --opacity, --alpha-ext, --buffer-len, --tile,
 *   --threads against the renderer's ranges;
 *   every analysis value (as rbft_analysis_option would), --spheres <= sigma;
 *   --adaptive-steps strictly between 1 and 3 (widths are powers of 3: no effect);
 *   options --mode projection ignores (colour maps, range, log, dt, opacity,
 *   lighting, balls, colour by, shown fields, target error, reference, adaptive
 *   steps, amplitude tolerance);
 *   --color-map / --color-range without a --color-by (here or in the scene file). */
rbft_status rbft_check_render_options(const rbft_desc *cli, const rbft_desc *final,
                                      const rbft_cli_analysis *an, rbft_error *err);

/* After loading: --fields and --sphere-fields name fields the particles have
 * ("--fields 9: the file has 1 field (0 all)"). */
rbft_status rbft_check_field_ids(const rbft_cli_analysis *an, const rbft_particles *p,
                                 rbft_error *err);

#endif
