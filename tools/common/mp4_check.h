/* rbftools: whether a file is a complete MP4, read from its structure (not
 * from whoever wrote it: ffmpeg can exit 0 after "Error writing trailer"). */
#ifndef RBFT_MP4_CHECK_H
#define RBFT_MP4_CHECK_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 1 if the file open as fd (read from offset 0 with pread) is a sequence of
 * top-level boxes that exactly fills it, starting with 'ftyp' and holding a
 * 'moov' (the index a player needs, written last) and an 'mdat'; else 0 with
 * the reason in why (cap bytes). */
int rbft_mp4_is_complete(int fd, char *why, size_t cap);

#ifdef __cplusplus
}
#endif
#endif
