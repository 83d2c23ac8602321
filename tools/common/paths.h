/* rbftools: file paths of the command-line tools.
 *
 * Output checks run before any work, so a typo in -o fails in milliseconds,
 * not after a long render. Scene files store their paths relative to the
 * scene file's own directory, so a scene file moved together with its data
 * still replays; rbft_path_relative / rbft_path_resolve are the two halves. */
#ifndef RBFT_PATHS_H
#define RBFT_PATHS_H

#include <stddef.h>

#include "rbft_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Image extensions rbftools writes. */
typedef enum rbft_image_kind { RBFT_IMAGE_NONE = 0, RBFT_IMAGE_PNG, RBFT_IMAGE_EXR, RBFT_IMAGE_PFM,
               RBFT_IMAGE_RAW } rbft_image_kind;
rbft_image_kind rbft_image_kind_of(const char *path); /* by extension, case-insensitive */

/* Checks that path can be created: not empty, not a directory, its directory
 * exists and is writable. `what` names it in the message ("-o", "--save-scene").
 * RBFT_ERR_ARGUMENT (bad name) or RBFT_ERR_IO (directory missing or read-only). */
rbft_status rbft_check_writable(const char *path, const char *what, rbft_error *err);
/* rbft_check_writable plus a known image extension (.png, .exr, .pfm). */
rbft_status rbft_check_image_output(const char *path, const char *what, rbft_error *err);

/* Writes into out the path of `target` relative to directory `base_dir` (both
 * made absolute first; target need not exist yet, its directory must). When
 * that is impossible, a relative target is made absolute (from the working
 * directory) so it still names the same file. Returns 0 if out is too small. */
int rbft_path_relative(const char *target, const char *base_dir, char *out, size_t cap);
/* The directory part of path ("." if none) into out. Returns 0 if too small. */
int rbft_path_dirname(const char *path, char *out, size_t cap);
/* Resolves path read from a file in directory base_dir: absolute paths stay,
 * relative ones are joined to base_dir. Returns 0 if out is too small. */
int rbft_path_resolve(const char *path, const char *base_dir, char *out, size_t cap);
/* A comma-separated colour-map list (--colormap, a scene file's colormap) with
 * each PATH.json entry (PATH.json:MAP too) made relative to base_dir
 * (to_relative) or resolved against it; names of built-in maps stay. Into out;
 * returns 0 if an entry or out is too small. */
int rbft_path_map_colormaps(const char *list, const char *base_dir, int to_relative, char *out,
                            size_t cap);

#ifdef __cplusplus
}
#endif
#endif
