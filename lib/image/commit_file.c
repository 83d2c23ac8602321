/* All-or-nothing file output for the image writers: the bytes go to a new file
 * in the destination's directory (same file system, so rename is atomic), every
 * write, the flush to disk and the close are checked, and only then is it
 * renamed over the destination. A failure at any step removes the new file and
 * leaves the destination as it was. Devices and FIFOs (e.g. /dev/stdout, or
 * /dev/full, the always-full device) cannot be replaced by rename; they are
 * written in place with the same checks. */
#define _XOPEN_SOURCE 700 /* realpath, fchmod, fsync */
#include "image_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* write() until done; EINTR retried; a short write that makes no progress is ENOSPC. */
static int write_all(int fd, const unsigned char *p, size_t n)
{
    while (n > 0) {
        ssize_t w = write(fd, p, n > (size_t)1 << 30 ? (size_t)1 << 30 : n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w < 0)
            return -1;
        if (w == 0) {
            errno = ENOSPC;
            return -1;
        }
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

/* The file a path finally names: symbolic links followed (so a link to a
 * regular file keeps being a link, and the file it points to is replaced). A
 * path whose file does not exist yet is returned as given. */
static void resolve(const char *path, char *out, size_t size)
{
    char *real = realpath(path, NULL);
    snprintf(out, size, "%s", real ? real : path);
    free(real);
}

static rbf_status write_in_place(const char *path, const unsigned char *bytes, size_t size)
{
    int fd = open(path, O_WRONLY | O_TRUNC);
    if (fd < 0)
        fd = open(path, O_WRONLY); /* devices and FIFOs may refuse O_TRUNC */
    if (fd < 0)
        return rbf_set_error(RBF_IMAGE_ERR_WRITE, "RBF_IMAGE_ERR_WRITE: image '%s': cannot open: %s",
                             path, strerror(errno));
    if (write_all(fd, bytes, size) != 0) {
        int e = errno;
        close(fd);
        return rbf_set_error(RBF_IMAGE_ERR_WRITE, "RBF_IMAGE_ERR_WRITE: image '%s': write failed: %s",
                             path, strerror(e));
    }
    if (close(fd) != 0)
        return rbf_set_error(RBF_IMAGE_ERR_WRITE, "RBF_IMAGE_ERR_WRITE: image '%s': close failed: %s",
                             path, strerror(errno));
    return RBF_OK;
}

/* A new, exclusive file name beside target: ".NAME.tmp-PID-N" in its directory. */
static int create_temporary(const char *target, char *tmp, size_t size)
{
    static unsigned counter; /* unique enough together with the pid and O_EXCL */
    const char *slash = strrchr(target, '/');
    int dirlen = slash ? (int)(slash - target + 1) : 0;
    const char *name = slash ? slash + 1 : target;
    for (int attempt = 0; attempt < 100; ++attempt) {
        unsigned n = __atomic_fetch_add(&counter, 1u, __ATOMIC_RELAXED);
        int len = snprintf(tmp, size, "%.*s.%s.tmp-%ld-%u", dirlen, target, name, (long)getpid(), n);
        if (len < 0 || (size_t)len >= size) {
            errno = ENAMETOOLONG;
            return -1;
        }
        int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL, 0666);
        if (fd >= 0 || errno != EEXIST)
            return fd;
    }
    return -1;
}

rbf_status rbf_image_commit_file(const char *path, const unsigned char *bytes, size_t size)
{
    char target[PATH_MAX];
    resolve(path, target, sizeof target);
    struct stat st;
    int exists = stat(target, &st) == 0;
    if (exists && S_ISDIR(st.st_mode))
        return rbf_set_error(RBF_IMAGE_ERR_WRITE, "RBF_IMAGE_ERR_WRITE: image '%s': is a directory",
                             path);
    if (exists && !S_ISREG(st.st_mode))
        return write_in_place(path, bytes, size);

    char tmp[PATH_MAX + 64];
    int fd = create_temporary(target, tmp, sizeof tmp);
    if (fd < 0)
        return rbf_set_error(RBF_IMAGE_ERR_WRITE,
                             "RBF_IMAGE_ERR_WRITE: image '%s': cannot create a file in its "
                             "directory: %s", path, strerror(errno));
    const char *step = NULL;
    if (write_all(fd, bytes, size) != 0)
        step = "write failed";
    else if (exists && fchmod(fd, st.st_mode & 07777) != 0)
        step = "cannot keep the file's permissions";
    else if (fsync(fd) != 0)
        step = "flush to disk failed";
    int e = errno;
    if (close(fd) != 0 && !step) {
        step = "close failed";
        e = errno;
    }
    if (!step && rename(tmp, target) != 0) {
        step = "rename failed";
        e = errno;
    }
    if (step) {
        unlink(tmp);
        return rbf_set_error(RBF_IMAGE_ERR_WRITE, "RBF_IMAGE_ERR_WRITE: image '%s': %s: %s", path,
                             step, strerror(e));
    }
    return RBF_OK;
}

rbf_status rbf_image_check_destination(const char *path)
{
    char target[PATH_MAX];
    resolve(path, target, sizeof target);
    struct stat st;
    if (stat(target, &st) == 0) {
        if (S_ISDIR(st.st_mode))
            return rbf_set_error(RBF_IMAGE_ERR_WRITE,
                                 "RBF_IMAGE_ERR_WRITE: image '%s': is a directory", path);
        if (!S_ISREG(st.st_mode)) /* device or FIFO: written in place */
            return access(target, W_OK) == 0
                       ? RBF_OK
                       : rbf_set_error(RBF_IMAGE_ERR_WRITE,
                                       "RBF_IMAGE_ERR_WRITE: image '%s': not writable: %s", path,
                                       strerror(errno));
    }
    char dir[PATH_MAX];
    const char *slash = strrchr(target, '/');
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else
        snprintf(dir, sizeof dir, "%.*s", slash == target ? 1 : (int)(slash - target), target);
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return rbf_set_error(RBF_IMAGE_ERR_WRITE,
                             "RBF_IMAGE_ERR_WRITE: image '%s': directory '%s' does not exist", path,
                             dir);
    if (access(dir, W_OK | X_OK) != 0)
        return rbf_set_error(RBF_IMAGE_ERR_WRITE,
                             "RBF_IMAGE_ERR_WRITE: image '%s': directory '%s' is not writable: %s",
                             path, dir, strerror(errno));
    return RBF_OK;
}
