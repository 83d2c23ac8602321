/* rbfvol_image internals shared by its sources and its tests (not installed). */
#ifndef RBF_IMAGE_INTERNAL_H
#define RBF_IMAGE_INTERNAL_H

#include "rbfvol_image.h"

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Stores size bytes as the whole content of path, all or nothing (see
 * rbfvol_image.h: a new file in the destination's directory, flushed, then
 * renamed over it; devices and FIFOs are written in place). On failure the
 * temporary file is removed and rbf_last_error() says which step failed. */
rbf_status rbf_image_commit_file(const char *path, const unsigned char *bytes, size_t size);

/* The directory check of rbf_image_check_path (format not looked at). */
rbf_status rbf_image_check_destination(const char *path);

/* Read-back for tests: the stored values as floats, channels as in the file
 * (PNG: 8-bit value / 255, not decoded; EXR/PFM: as stored), row 0 at the top.
 * *pixels is malloc'ed (free()). RAW files are not read (no header). */
rbf_status rbf_image_read(const char *path, int *width, int *height, int *channels,
                          float **pixels);

#ifdef __cplusplus
}
#endif
#endif
