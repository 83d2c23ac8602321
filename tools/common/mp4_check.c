/* The structural check of a finished MP4 (mp4_check.h): ISO base media boxes,
 * each a 32-bit big-endian size (1: a 64-bit size follows the type; 0: to the
 * end of the file) and a 4-character type. */
#define _POSIX_C_SOURCE 200809L /* pread */
#include "mp4_check.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static uint64_t big_endian(const unsigned char *p, int bytes)
{
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i)
        v = v << 8 | p[i];
    return v;
}

int rbft_mp4_is_complete(int fd, char *why, size_t cap)
{
    struct stat st;
    uint64_t size, at = 0;
    int boxes = 0, moov = 0, mdat = 0;
    if (fstat(fd, &st) != 0 || st.st_size <= 0) {
        snprintf(why, cap, "the file is empty");
        return 0;
    }
    size = (uint64_t)st.st_size;
    while (at < size) {
        unsigned char h[16];
        uint64_t box, header = 8;
        if (size - at < 8 || pread(fd, h, 8, (off_t)at) != 8) {
            snprintf(why, cap, "it ends inside a box header at byte %llu", (unsigned long long)at);
            return 0;
        }
        box = big_endian(h, 4);
        if (box == 1) { /* 64-bit size after the type */
            if (size - at < 16 || pread(fd, h + 8, 8, (off_t)(at + 8)) != 8) {
                snprintf(why, cap, "it ends inside a box header at byte %llu",
                         (unsigned long long)at);
                return 0;
            }
            box = big_endian(h + 8, 8);
            header = 16;
        } else if (box == 0) {
            box = size - at;
        }
        if (box < header || box > size - at) {
            snprintf(why, cap, "box '%.4s' at byte %llu claims %llu bytes, %llu remain",
                     (const char *)h + 4, (unsigned long long)at, (unsigned long long)box,
                     (unsigned long long)(size - at));
            return 0;
        }
        if (boxes++ == 0 && memcmp(h + 4, "ftyp", 4) != 0) {
            snprintf(why, cap, "it does not start with an 'ftyp' box");
            return 0;
        }
        moov |= memcmp(h + 4, "moov", 4) == 0;
        mdat |= memcmp(h + 4, "mdat", 4) == 0;
        at += box;
    }
    if (!moov || !mdat) {
        snprintf(why, cap, "it has no '%s' box", moov ? "mdat" : "moov");
        return 0;
    }
    return 1;
}
