/* rbfbench --variants: the cost of each kernel variant on one scene, timed in
 * one run (tools/rbfbench/bench_variants.c). */
#ifndef RBFT_BENCH_VARIANTS_H
#define RBFT_BENCH_VARIANTS_H
#include <stdio.h>

#include "rbfvol.h"
#include "scenes.h"

/* Renders `parts` (one field) with every variant the library specialises
 * (lighting, attribute, exp mode, radius kind, fields) on each of the
 * backends `isas`, `frames` rounds alternated round-robin over backends and
 * variants after one warm-up each, and prints per backend the wall ms/frame
 * (median, min), the process CPU ms/frame (median) and their ratios to the
 * first variant shown (lean unless left out). case_mask: the variants to
 * run (bit k: the k-th of rbft_variant_case_keys), 0 = all. Returns 0, or 1
 * on a library error (message printed). */
int rbft_bench_variants(const rbft_particles *parts, const rbf_camera *camera,
                        const rbf_tfn *tfn, const rbf_render_params *base, const rbf_isa *isas,
                        int num_isas, unsigned case_mask, int frames, FILE *out);

/* The variant mask of a comma list of case keys, or 0 if the list is empty
 * or names an unknown case. */
unsigned rbft_variant_cases_parse(const char *list);

/* The case keys, comma-separated, for messages. */
const char *rbft_variant_case_keys(void);

#endif
