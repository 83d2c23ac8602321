/* rbftools: image output through OpenImageIO (a C interface over a C++ shim;
 * nothing throws across it).
 *
 * Input is rbfvol's framebuffer: float RGBA, linear, premultiplied, row 0 at
 * the top. The writer composites it over a premultiplied background colour bg:
 *     out.rgb = C.rgb + (1 - A) * bg.rgb,   out.a = A + (1 - A) * bg.a
 * and stores, by file extension (case-insensitive):
 *   .png  8-bit RGBA, each channel clamped to [0, 1]; colour channels sRGB-
 *         encoded (IEC 61966-2-1 curve) unless RBFT_IMAGE_PNG_LINEAR is given,
 *         alpha always linear; value = round(255 * v)
 *   .exr  32-bit float RGBA, linear, unclamped, alpha kept (premultiplied,
 *         as OpenEXR expects)
 *   .pfm  32-bit float RGB, linear, unclamped (alpha dropped) */
#ifndef RBFT_IMAGE_IO_H
#define RBFT_IMAGE_IO_H

#include "rbft_error.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { RBFT_IMAGE_PNG_LINEAR = 1 };

/* The composited, encoded value of one channel as written to PNG (before
 * the 8-bit quantisation), for tests: clamp, then sRGB-encode if srgb. */
float rbft_png_encode(float linear, int srgb);

/* Writes width x height premultiplied RGBA (4*w*h floats) composited over bg
 * (NULL = transparent black). flags: 0 or RBFT_IMAGE_PNG_LINEAR. */
rbft_status rbft_image_write(const char *path, int width, int height, const float *rgba,
                             const float bg[4], int flags, rbft_error *err);

/* Read-back helper (tests): the stored pixel values as floats, channels as in
 * the file (PNG: 8-bit values / 255, no decoding; EXR/PFM: as stored), row 0
 * at the top. *pixels is malloc'ed: free it with rbft_image_free. */
rbft_status rbft_image_read(const char *path, int *width, int *height, int *channels,
                            float **pixels, rbft_error *err);
void rbft_image_free(float *pixels);

#ifdef __cplusplus
}
#endif
#endif
