/* rbftools: image sequences of trajectories: numbered file names, a progress
 * bar, and an MP4 through ffmpeg when it is installed. */
#ifndef RBFT_FRAME_SEQUENCE_H
#define RBFT_FRAME_SEQUENCE_H

#include <stddef.h>
#include <stdio.h>

#include "rbft_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Digits of the frame numbers for `frames` frames: at least 4. */
int rbft_frame_digits(size_t frames);
/* "dir/name.png" -> "dir/name_0007.png" (frame 7, 4 digits); with pattern = 1,
 * the printf pattern ffmpeg reads ("dir/name_%04d.png", '%' in the name doubled).
 * Returns 0 if out is too small. */
int rbft_frame_path(const char *output, size_t frame, int digits, int pattern, char *out,
                    size_t cap);

/* "[#####     ]  5/10" on f, rewritten in place (\r); a newline after the last. */
void rbft_progress(FILE *f, size_t done, size_t total);

/* 1 if an ffmpeg executable is on PATH. */
int rbft_have_ffmpeg(void);
/* Runs ffmpeg to encode the numbered PNGs of `output` (frames first, first + 1,
 * ...) at fps into mp4 (H.264, yuv420p, even size), all or nothing: ffmpeg
 * writes a new file in mp4's directory, which replaces mp4 only if ffmpeg
 * exited 0, printed no error and the file is a complete MP4 (mp4_check.h).
 * Otherwise RBFT_ERR_IO saying why, and mp4 is as it was. */
rbft_status rbft_encode_mp4(const char *output, int digits, size_t first, int fps,
                            const char *mp4, rbft_error *err);

#ifdef __cplusplus
}
#endif
#endif
