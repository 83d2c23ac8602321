/* A byte source that is either a file or a caller's buffer, so every reader can
 * also run from memory (fuzzing, embedding) without fmemopen. */
#include "io_internal.h"

#include <errno.h>
#include <string.h>

rbf_status io_source_open(io_source *src, const char *path, rbf_io_error *err)
{
    memset(src, 0, sizeof *src);
    src->fp = fopen(path, "rb");
    if (!src->fp)
        return io_fail(err, RBF_IO_ERR_OPEN, 0, "cannot open: %s", strerror(errno));
    /* The size bounds header counts (a header claiming 10^15 atoms is refused
     * before allocating). Pipes have none; readers then grow arrays instead. */
    if (fseek(src->fp, 0, SEEK_END) == 0) {
        long end = ftell(src->fp);
        if (end >= 0 && fseek(src->fp, 0, SEEK_SET) == 0) {
            src->size = (unsigned long long)end;
            src->size_known = 1;
        }
    }
    if (!src->size_known)
        clearerr(src->fp);
    return RBF_OK;
}

void io_source_mem(io_source *src, const void *data, size_t size)
{
    memset(src, 0, sizeof *src);
    src->mem = (const unsigned char *)data;
    src->mem_size = size;
    src->size = size;
    src->size_known = 1;
}

size_t io_source_read(io_source *src, void *dst, size_t len)
{
    size_t got;
    if (src->fp) {
        got = fread(dst, 1, len, src->fp);
    } else {
        got = src->mem_size - src->mem_pos;
        if (got > len)
            got = len;
        if (got)
            memcpy(dst, src->mem + src->mem_pos, got);
        src->mem_pos += got;
    }
    src->consumed += got;
    return got;
}

int io_source_failed(const io_source *src)
{
    return src->fp && ferror(src->fp);
}

void io_source_close(io_source *src)
{
    if (src->fp)
        fclose(src->fp);
    src->fp = NULL;
}
