/* A byte source that is either a file or a caller's buffer, so every reader can
 * also run from memory (fuzzing, embedding) without fmemopen. gzip and bzip2
 * data are recognised by their magic bytes (not the name) and decompressed as
 * they are read, in the source's own 64 KiB buffer: a compressed 10M-atom file
 * costs no more memory than a plain one. */
#define _POSIX_C_SOURCE 200809L /* fseeko, stat, fdopen */
#include "io_internal.h"

#include <fcntl.h>
#include <unistd.h>

#include <bzlib.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <zlib.h>

#define IO_RAW_CHUNK (1u << 16)

typedef struct io_codec {
    int kind;               /* IO_CODEC_GZIP or IO_CODEC_BZIP2 */
    z_stream z;
    bz_stream bz;
    int live;               /* the stream is initialised */
    int ended;              /* the last member ended and no input followed */
    unsigned char in[IO_RAW_CHUNK];
} io_codec;

/* Reads raw (possibly compressed) bytes from the file or the buffer. */
static size_t raw_read(io_source *src, void *dst, size_t len)
{
    size_t got = 0;
    if (src->peek_pos < src->peek_len) { /* the bytes detect_codec looked at */
        unsigned char *d = (unsigned char *)dst;
        while (got < len && src->peek_pos < src->peek_len)
            d[got++] = src->peek[src->peek_pos++];
        return got + (got < len ? raw_read(src, d + got, len - got) : 0);
    }
    if (src->fp) {
        got = fread(dst, 1, len, src->fp);
        if (got < len && ferror(src->fp) && !src->fail[0])
            snprintf(src->fail, sizeof src->fail, "read error: %s", strerror(errno));
        return got;
    }
    got = src->mem_size - src->mem_pos;
    if (got > len)
        got = len;
    if (got)
        memcpy(dst, src->mem + src->mem_pos, got);
    src->mem_pos += got;
    return got;
}

static int codec_start(io_codec *c)
{
    if (c->kind == IO_CODEC_GZIP) {
        memset(&c->z, 0, sizeof c->z);
        c->live = inflateInit2(&c->z, 15 + 32) == Z_OK; /* 32: gzip or zlib header */
    } else {
        memset(&c->bz, 0, sizeof c->bz);
        c->live = BZ2_bzDecompressInit(&c->bz, 0, 0) == BZ_OK;
    }
    return c->live;
}

static void codec_end(io_codec *c)
{
    if (c->live) {
        if (c->kind == IO_CODEC_GZIP)
            inflateEnd(&c->z);
        else
            BZ2_bzDecompressEnd(&c->bz);
    }
    c->live = 0;
}

/* Decompresses up to len bytes. Concatenated members (as `cat a.gz b.gz` makes)
 * are read one after the other, as gzip and bzip2 themselves do. */
static size_t codec_read(io_source *src, unsigned char *dst, size_t len)
{
    io_codec *c = src->codec;
    size_t out = 0;
    while (out < len && !c->ended && !src->fail[0]) {
        unsigned avail_in = c->kind == IO_CODEC_GZIP ? c->z.avail_in : c->bz.avail_in;
        int end = 0, bad = 0;
        size_t before = out;
        if (avail_in == 0) {
            size_t got = raw_read(src, c->in, sizeof c->in);
            if (got == 0) {
                if (!src->fail[0]) {
                    snprintf(src->fail, sizeof src->fail, "%s data ends early (truncated "
                             "file?)", c->kind == IO_CODEC_GZIP ? "gzip" : "bzip2");
                    src->ended_early = 1;
                }
                break;
            }
            if (c->kind == IO_CODEC_GZIP) {
                c->z.next_in = c->in;
                c->z.avail_in = (uInt)got;
            } else {
                c->bz.next_in = (char *)c->in;
                c->bz.avail_in = (unsigned)got;
            }
        }
        if (c->kind == IO_CODEC_GZIP) {
            int r;
            c->z.next_out = dst + out;
            c->z.avail_out = (uInt)(len - out);
            r = inflate(&c->z, Z_NO_FLUSH);
            out = len - c->z.avail_out;
            end = r == Z_STREAM_END;
            bad = r != Z_OK && !end &&
                  !(r == Z_BUF_ERROR && (out > before || c->z.avail_in == 0));
        } else {
            int r;
            c->bz.next_out = (char *)dst + out;
            c->bz.avail_out = (unsigned)(len - out);
            r = BZ2_bzDecompress(&c->bz);
            out = len - c->bz.avail_out;
            end = r == BZ_STREAM_END;
            bad = r != BZ_OK && !end;
        }
        if (bad) {
            snprintf(src->fail, sizeof src->fail, "corrupt %s data",
                     c->kind == IO_CODEC_GZIP ? "gzip" : "bzip2");
            break;
        }
        if (end) {
            /* Another member follows only if input is left (or still unread). */
            unsigned left = c->kind == IO_CODEC_GZIP ? c->z.avail_in : c->bz.avail_in;
            unsigned char next;
            if (left == 0) {
                if (raw_read(src, &next, 1) == 0) {
                    c->ended = 1;
                    break;
                }
                c->in[0] = next;
                left = 1;
            } else {
                memmove(c->in, c->kind == IO_CODEC_GZIP ? (unsigned char *)c->z.next_in
                                                        : (unsigned char *)c->bz.next_in,
                        left);
            }
            codec_end(c);
            if (!codec_start(c)) {
                snprintf(src->fail, sizeof src->fail, "out of memory for decompression");
                break;
            }
            if (c->kind == IO_CODEC_GZIP) {
                c->z.next_in = c->in;
                c->z.avail_in = left;
            } else {
                c->bz.next_in = (char *)c->in;
                c->bz.avail_in = left;
            }
        }
    }
    return out;
}

/* Looks at the first bytes and, for gzip or bzip2, sets up decompression. The
 * bytes looked at are kept in src->peek and read again, so pipes work too. */
static rbf_status detect_codec(io_source *src, rbf_io_error *err)
{
    unsigned char *h = src->peek;
    size_t got = raw_read(src, h, sizeof src->peek);
    int kind = got >= 2 && h[0] == 0x1f && h[1] == 0x8b                   ? IO_CODEC_GZIP
               : got == 3 && h[0] == 'B' && h[1] == 'Z' && h[2] == 'h' ? IO_CODEC_BZIP2
                                                                      : 0;
    src->peek_len = got;
    src->peek_pos = 0;
    if (!kind)
        return RBF_OK;
    src->codec = (io_codec *)calloc(1, sizeof(io_codec));
    if (!src->codec)
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for decompression");
    src->codec->kind = kind;
    if (!codec_start(src->codec))
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for decompression");
    src->compression = kind;
    src->size_known = 0; /* the decompressed size is not known in advance */
    return RBF_OK;
}

/* What a file that is not a regular one is, for the message. */
static const char *kind_of(mode_t mode)
{
    return S_ISDIR(mode)    ? "is a directory, not a particle file"
           : S_ISFIFO(mode) ? "is a FIFO (named pipe), not a regular file: reading it could "
                              "wait forever"
           : S_ISCHR(mode) || S_ISBLK(mode) ? "is a device, not a regular file"
           : S_ISSOCK(mode)                 ? "is a socket, not a regular file"
                                            : "is not a regular file";
}

rbf_status io_check_regular(const char *path, rbf_io_error *err)
{
    struct stat sb;
    if (stat(path, &sb) != 0) /* stat does not open: a FIFO cannot block it */
        return io_fail(err, RBF_IO_ERR_OPEN, 0, "cannot open: %s", strerror(errno));
    if (!S_ISREG(sb.st_mode))
        return io_fail(err, RBF_IO_ERR_OPEN, 0, "%s", kind_of(sb.st_mode));
    return RBF_OK;
}

static FILE *do_io_open_regular(const char *path, rbf_io_error *err)
{
    struct stat sb;
    int fd, flags;
    FILE *f;
    if (!err)
        return NULL;
    io_error_reset(err, path);
    if (!path) {
        io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "path is NULL");
        return NULL;
    }
    /* stat first: a device or FIFO is refused without being opened at all (an
     * open can have effects: a tape rewinds, a FIFO's writer sees a reader) */
    if (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode)) {
        io_fail(err, RBF_IO_ERR_OPEN, 0, "%s", kind_of(sb.st_mode));
        return NULL;
    }
    /* O_NONBLOCK: should path become a FIFO after the stat, the open still does
     * not wait for a writer; fstat then judges the file actually opened */
    fd = open(path, O_RDONLY | O_NONBLOCK);
    if (fd < 0) {
        io_fail(err, RBF_IO_ERR_OPEN, 0, "cannot open: %s", strerror(errno));
        return NULL;
    }
    if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode)) {
        io_fail(err, RBF_IO_ERR_OPEN, 0, "%s",
                S_ISREG(sb.st_mode) ? strerror(errno) : kind_of(sb.st_mode));
        close(fd);
        return NULL;
    }
    flags = fcntl(fd, F_GETFL);
    if (flags < 0 || fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0 || !(f = fdopen(fd, "rb"))) {
        io_fail(err, RBF_IO_ERR_OPEN, 0, "cannot open: %s", strerror(errno));
        close(fd);
        return NULL;
    }
    return f;
}

rbf_status io_source_open(io_source *src, const char *path, rbf_io_error *err)
{
    char file[sizeof err->file];
    memset(src, 0, sizeof *src);
    /* the one open of every particle, side and colour-map file: regular files
     * only (rbf_io_open_regular), keeping the caller's error file name */
    snprintf(file, sizeof file, "%s", err->file);
    src->fp = rbf_io_open_regular(path, err);
    if (file[0])
        snprintf(err->file, sizeof err->file, "%s", file);
    if (!src->fp)
        return err->status;
    /* The size bounds header counts (a header claiming 10^15 atoms is refused
     * before allocating). Should it be unknown, readers grow arrays instead. */
    if (fseek(src->fp, 0, SEEK_END) == 0) {
        long end = ftell(src->fp);
        if (end >= 0 && fseek(src->fp, 0, SEEK_SET) == 0) {
            src->size = (unsigned long long)end;
            src->size_known = 1;
        }
    }
    if (!src->size_known)
        clearerr(src->fp);
    if (detect_codec(src, err) != RBF_OK) {
        io_source_close(src);
        return err->status;
    }
    return RBF_OK;
}

void io_source_mem(io_source *src, const void *data, size_t size)
{
    rbf_io_error scratch;
    memset(src, 0, sizeof *src);
    src->mem = (const unsigned char *)data;
    src->mem_size = size;
    src->size = size;
    src->size_known = 1;
    if (detect_codec(src, &scratch) != RBF_OK)
        snprintf(src->fail, sizeof src->fail, "out of memory for decompression");
}

size_t io_source_read(io_source *src, void *dst, size_t len)
{
    size_t got = src->codec ? codec_read(src, (unsigned char *)dst, len)
                            : raw_read(src, dst, len);
    src->consumed += got;
    return got;
}

int io_source_failed(const io_source *src)
{
    return src->fail[0] != '\0';
}

rbf_status io_source_seek(io_source *src, unsigned long long offset, rbf_io_error *err)
{
    if (!src->codec) {
        if (src->fp ? fseeko(src->fp, (off_t)offset, SEEK_SET) != 0 : offset > src->mem_size)
            return io_fail(err, RBF_IO_ERR_OPEN, 0, "cannot seek to byte %llu", offset);
        src->peek_pos = src->peek_len;
        src->mem_pos = (size_t)offset;
        src->consumed = offset;
        return RBF_OK;
    }
    /* Compressed data cannot be entered in the middle: decompress from the start
     * and drop the bytes before offset (no parsing, one 64 KiB buffer). */
    if (offset < src->consumed) {
        int kind = src->codec->kind;
        codec_end(src->codec);
        memset(src->codec, 0, sizeof *src->codec);
        src->codec->kind = kind;
        if (src->fp ? fseek(src->fp, 0, SEEK_SET) != 0 : 0)
            return io_fail(err, RBF_IO_ERR_OPEN, 0, "cannot seek: %s", strerror(errno));
        src->mem_pos = 0;
        src->peek_pos = src->peek_len = 0;
        src->consumed = 0;
        if (!codec_start(src->codec))
            return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for decompression");
    }
    while (src->consumed < offset) {
        unsigned char skip[4096];
        unsigned long long want = offset - src->consumed;
        size_t n = want < sizeof skip ? (size_t)want : sizeof skip;
        if (io_source_read(src, skip, n) != n)
            return io_fail(err, RBF_IO_ERR_TRUNCATED, 0, "%s",
                           src->fail[0] ? src->fail : "file ends before the frame");
    }
    return RBF_OK;
}

void io_source_close(io_source *src)
{
    if (src->codec) {
        codec_end(src->codec);
        free(src->codec);
        src->codec = NULL;
    }
    if (src->fp)
        fclose(src->fp);
    src->fp = NULL;
}

void io_frame_mark(io_source *src, unsigned long long offset, unsigned long long line)
{
    io_frame_list *f = src->frames;
    if (!f || f->failed)
        return;
    if (f->count == f->cap) {
        size_t cap = f->cap ? f->cap * 2 : 64;
        io_frame_pos *grown = (io_frame_pos *)realloc(f->pos, cap * sizeof *grown);
        if (!grown) {
            f->failed = 1;
            return;
        }
        f->pos = grown;
        f->cap = cap;
    }
    f->pos[f->count].offset = offset;
    f->pos[f->count].line = line;
    f->count++;
}

void io_frame_complete(io_source *src)
{
    if (src->frames) {
        src->frames->says_complete = 1;
        src->frames->complete = src->frames->count;
    }
}

/* The public open: a failure also becomes the thread's last error (io_report). */
FILE *rbf_io_open_regular(const char *path, rbf_io_error *err)
{
    FILE *f;
    if (!err) {
        rbf_set_error(RBF_ERR_NULL_ARGUMENT, "%s: rbf_io_open_regular: err is NULL",
                      rbf_status_name(RBF_ERR_NULL_ARGUMENT));
        return NULL;
    }
    if (!(f = do_io_open_regular(path, err)))
        io_report(err, err->status, "rbf_io_open_regular");
    return f;
}
