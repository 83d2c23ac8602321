/* rbfbench --variants: the cost of each kernel variant on one scene, timed in
 * one run (tools/bench_variants.c). */
#ifndef RBFT_BENCH_VARIANTS_H
#define RBFT_BENCH_VARIANTS_H
#include <stdio.h>

#include "rbfvol.h"
#include "scenes.h"

/* Renders `parts` (one field) with every variant the library specialises
 * (lighting, attribute, exp mode, radius kind, fields), `frames` rounds
 * alternated round-robin after one warm-up each, and prints ms/frame
 * (median, min) and the ratio to the lean variant. Returns 0, or 1 on a
 * library error (message printed). */
int rbft_bench_variants(const rbft_particles *parts, const rbf_camera *camera,
                        const rbf_tfn *tfn, const rbf_render_params *base, int frames, FILE *out);

#endif
