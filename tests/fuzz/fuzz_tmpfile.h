/* For harnesses whose reader takes a path (HDF5, .rbfp, .npy side files,
 * trajectories): writes the input to a per-process file in /dev/shm (or /tmp). */
#ifndef RBFVOL_FUZZ_TMPFILE_H
#define RBFVOL_FUZZ_TMPFILE_H

#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static inline const char *fuzz_tmpfile(const char *tag, const void *data, size_t size)
{
    static char path[8][256];
    static int next;
    char *p = path[next++ & 7];
    FILE *f;
    const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    snprintf(p, 256, "%s/rbfvol_fuzz_%ld_%s", dir, (long)getpid(), tag);
    f = fopen(p, "wb");
    if (!f)
        abort();
    if (size && fwrite(data, 1, size, f) != size)
        abort();
    fclose(f);
    return p;
}

#endif
