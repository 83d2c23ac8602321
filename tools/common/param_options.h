/* The front ends' spellings of the library's render parameters
 * (tools/common/param_options.c): which description item each one sets and its
 * command-line option. Ranges and defaults are never written here: they are the
 * library's table (rbf_param_find, lib/params/params.c). */
#ifndef RBFT_PARAM_OPTIONS_H
#define RBFT_PARAM_OPTIONS_H

#include <stdio.h>

#include "rbfvol.h"
#include "rbft_error.h"
#include "scene_file.h"

typedef struct rbft_param_option {
    int bit;            /* RBFT_SET_* item */
    const char *key;    /* the library's key, also the scene file's render.KEY */
    const char *option; /* the command line's, e.g. "--opacity" */
} rbft_param_option;

/* The render parameters the tools take as numbers; count in *n. */
const rbft_param_option *rbft_param_options(int *n);

/* A value refused by the library's row for key, as
 * "OPTION VALUE: must be RANGE" (RBFT_ERR_ARGUMENT); RBFT_OK for an unknown key. */
rbft_status rbft_check_param(const char *key, double value, const char *option, rbft_error *err);

/* Parses text as key's number, checks it against the library's row (messages
 * "OPTION TEXT: must be RANGE (what)") and stores it in *p. */
rbft_status rbft_parse_param(rbf_render_params *p, const char *key, const char *option,
                             const char *text, rbft_error *err);

/* The number in p's field for key (a numeric row), 0 for another key. */
double rbft_param_value(const rbf_render_params *p, const char *key);

/* Every numeric parameter present in d->set checked against the library's
 * table; names are the options (scene_file 0) or 'render.KEY' (scene_file 1). */
rbft_status rbft_check_param_items(const rbft_desc *d, int scene_file, rbft_error *err);

/* The --help lines of these options (rbfrender, rbfbench, rbfview, rbfrender-mpi):
 * each option's range, default and doc from the table, so a new row shows in every
 * program's help. takes(option) says which ones the program has (NULL: all). */
void rbft_param_options_help(FILE *f, int (*takes)(const char *option));
/* The library's whole table as a Markdown table (rbfrender --list-params;
 * docs/library.md "Parameters" holds its output, checked by a test). */
void rbft_param_table_markdown(FILE *f);

#endif
