/* rbfvol_image: writes rbfvol images to PNG, OpenEXR, PFM or raw float files
 * (through OpenImageIO), so programs that render with rbfvol need not write
 * their own image output. C99 interface; library rbfvol_image.
 *
 * Input: float RGBA, linear, premultiplied, row 0 at the top (what
 * rbf_framebuffer_pixels gives; docs/conventions.md, "Framebuffer and image
 * files"). The writer composites it over a premultiplied
 * background colour bg:
 *     out.rgb = C.rgb + (1 - A) * bg.rgb,   out.a = A + (1 - A) * bg.a
 * and stores, by format:
 *   PNG  8-bit RGBA, each channel clamped to [0, 1] (NaN -> 0); colour
 *        channels sRGB-encoded (IEC 61966-2-1 curve) unless png_linear, alpha
 *        always linear; value = round(255 * v)
 *   EXR  32-bit float RGBA, linear, unclamped, alpha kept (premultiplied, as
 *        OpenEXR expects)
 *   PFM  32-bit float RGB, linear, unclamped, alpha dropped; rows bottom to top
 *        as the format requires, machine byte order (scale -1: little-endian)
 *   RAW  32-bit float RGBA, linear, unclamped, no header: width x height x 4
 *        floats, row 0 first, machine byte order (little-endian on x86-64)
 *
 * Writes are all or nothing: the file is encoded in memory, written to a new
 * file beside the destination and renamed over it only once every byte is on
 * disk (written, flushed, closed), so a failure (full disk, no permission,
 * quota) leaves any earlier file of that name as it was and no partial file.
 * A destination that is not a regular file (a device such as /dev/stdout, a
 * FIFO), also through a symbolic link, is written in place; its write errors
 * are reported all the same. A symbolic link to a regular file is kept: the
 * file it points to is replaced.
 *
 * Every function returns RBF_OK or an error status and sets rbf_last_error()
 * (rbfvol.h) to a message naming the argument or the file and the reason. */
#ifndef RBFVOL_IMAGE_H
#define RBFVOL_IMAGE_H

#include "rbfvol.h"

#if defined(__GNUC__) /* exported from the shared library, as in rbfvol.h */
#pragma GCC visibility push(default)
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* The writer's status codes, RBF_IMAGE_ERR_FORMAT (80: unknown file extension or
 * format) and RBF_IMAGE_ERR_WRITE (81: the file could not be created, written,
 * flushed or renamed), are members of rbf_status in rbfvol.h. The writer also
 * returns RBF_ERR_NULL_ARGUMENT, RBF_ERR_BAD_IMAGE_SIZE, RBF_ERR_BAD_PARAMETER
 * and RBF_ERR_OUT_OF_MEMORY. */

typedef enum rbf_image_format {
    RBF_IMAGE_FORMAT_AUTO = 0, /* from the path's extension, case-insensitive:
                                  .png .exr .pfm .raw */
    RBF_IMAGE_FORMAT_PNG,
    RBF_IMAGE_FORMAT_EXR,
    RBF_IMAGE_FORMAT_PFM,
    RBF_IMAGE_FORMAT_RAW
} rbf_image_format;

typedef struct rbf_image_options {
    rbf_image_format format; /* default RBF_IMAGE_FORMAT_AUTO */
    float background[4];     /* premultiplied RGBA to composite over (default 0, 0, 0, 0) */
    int png_linear;          /* 1: PNG colour channels stored linear (default 0: sRGB) */
} rbf_image_options;

rbf_image_options rbf_image_options_default(void);

/* "png", "exr", "pfm", "raw" ("auto" for AUTO). */
const char *rbf_image_format_name(rbf_image_format format);
/* The format a path's extension names; RBF_IMAGE_ERR_FORMAT if none. */
rbf_status rbf_image_format_from_path(const char *path, rbf_image_format *out);

/* Checks, before any rendering, that path could be written with these options
 * (NULL: defaults): the format is known, and the destination's directory exists
 * and is writable (or the destination is a writable device or FIFO). Creates
 * nothing. The write itself can still fail (e.g. a full disk): check its status. */
rbf_status rbf_image_check_path(const char *path, const rbf_image_options *options);

/* Writes width x height pixels of premultiplied RGBA (4 * width * height floats)
 * to path. options NULL: defaults. */
rbf_status rbf_image_write(const char *path, const float *rgba, int width, int height,
                           const rbf_image_options *options);
/* One channel as the PNG writer encodes it before 8-bit quantisation: clamped
 * to [0, 1] (NaN -> 0), then sRGB-encoded if srgb (for displays that show what
 * a PNG would hold). */
float rbf_image_png_encode(float linear, int srgb);

/* Writes a framebuffer (its size and pixels). */
rbf_status rbf_image_write_framebuffer(const char *path, const rbf_framebuffer *fb,
                                       const rbf_image_options *options);

#ifdef __cplusplus
}
#endif

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#endif
