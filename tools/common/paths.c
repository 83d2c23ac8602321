/* File paths: output checks and paths relative to a scene file (paths.h). */
#define _XOPEN_SOURCE 700 /* realpath */
#include "paths.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef PATH_MAX
#define PATH_MAX 4096
#endif

rbft_image_kind rbft_image_kind_of(const char *path)
{
    const char *dot = path ? strrchr(path, '.') : NULL;
    if (!dot || strchr(dot, '/'))
        return RBFT_IMAGE_NONE;
    if (strcasecmp(dot, ".png") == 0)
        return RBFT_IMAGE_PNG;
    if (strcasecmp(dot, ".exr") == 0)
        return RBFT_IMAGE_EXR;
    if (strcasecmp(dot, ".pfm") == 0)
        return RBFT_IMAGE_PFM;
    if (strcasecmp(dot, ".raw") == 0) /* float RGBA, no header (rbfvol_image.h) */
        return RBFT_IMAGE_RAW;
    return RBFT_IMAGE_NONE;
}

int rbft_path_dirname(const char *path, char *out, size_t cap)
{
    const char *slash = strrchr(path, '/');
    size_t len;
    if (!slash) {
        if (cap < 2)
            return 0;
        strcpy(out, ".");
        return 1;
    }
    len = slash == path ? 1 : (size_t)(slash - path);
    if (len >= cap)
        return 0;
    memcpy(out, path, len);
    out[len] = '\0';
    return 1;
}

rbft_status rbft_check_writable(const char *path, const char *what, rbft_error *err)
{
    char dir[PATH_MAX];
    struct stat sb;
    size_t len = path ? strlen(path) : 0;
    if (len == 0)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "%s: empty file name", what);
    if (path[len - 1] == '/' || (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode)))
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "%s '%s' is a directory, not a file name", what,
                         path);
    if (!rbft_path_dirname(path, dir, sizeof dir))
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "%s '%s': path too long", what, path);
    if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return rbft_fail(err, RBFT_ERR_IO, "%s '%s': directory '%s' does not exist", what, path,
                         dir);
    if (access(dir, W_OK) != 0)
        return rbft_fail(err, RBFT_ERR_IO, "%s '%s': directory '%s' is not writable (%s)", what,
                         path, dir, strerror(errno));
    return RBFT_OK;
}

rbft_status rbft_check_image_output(const char *path, const char *what, rbft_error *err)
{
    rbft_status st = rbft_check_writable(path, what, err);
    if (st == RBFT_OK && rbft_image_kind_of(path) == RBFT_IMAGE_NONE)
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "%s '%s': unknown image format (expected .png, .exr, .pfm or .raw)", what,
                         path);
    return st;
}

/* Absolute, symlink-free form of path; path itself need not exist, its directory must. */
static int absolute(const char *path, char *out)
{
    char dir[PATH_MAX], real[PATH_MAX];
    const char *base;
    if (realpath(path, out))
        return 1;
    if (!rbft_path_dirname(path, dir, sizeof dir) || !realpath(dir, real))
        return 0;
    base = strrchr(path, '/');
    base = base ? base + 1 : path;
    if (strlen(real) + 1 + strlen(base) >= PATH_MAX)
        return 0;
    strcpy(out, real);
    if (strcmp(real, "/") != 0)
        strcat(out, "/");
    strcat(out, base);
    return 1;
}

static int copy_out(const char *s, char *out, size_t cap)
{
    if (strlen(s) >= cap)
        return 0;
    strcpy(out, s);
    return 1;
}

int rbft_path_relative(const char *target, const char *base_dir, char *out, size_t cap)
{
    char t[PATH_MAX], b[PATH_MAX];
    size_t common = 0, i, len = 0;
    if (!absolute(target, t) || !realpath(base_dir, b)) {
        /* not resolvable (its directory is missing): keep it valid from anywhere */
        if (target[0] != '/' && getcwd(t, sizeof t) && strlen(t) + 1 + strlen(target) < cap) {
            strcpy(out, t);
            strcat(out, "/");
            strcat(out, target);
            return 1;
        }
        return copy_out(target, out, cap);
    }
    if (strcmp(b, "/") == 0)
        b[0] = '\0'; /* so that "/" + component works like any directory */
    /* the longest common prefix of whole components: b's end or a '/' in both */
    for (i = 0;; ++i) {
        if ((b[i] == '\0' || b[i] == '/') && (t[i] == '/' || t[i] == '\0'))
            common = i;
        if (b[i] == '\0' || t[i] != b[i])
            break;
    }
    /* one "../" per component of b after the common prefix */
    for (i = common; b[i]; ++i)
        if (b[i] == '/') {
            if (len + 3 >= cap)
                return 0;
            memcpy(out + len, "../", 3);
            len += 3;
        }
    out[len] = '\0';
    if (t[common] == '/')
        ++common;
    if (!copy_out(t + common, out + len, cap - len))
        return 0;
    if (out[0] == '\0')
        return copy_out(".", out, cap);
    return 1;
}

int rbft_path_resolve(const char *path, const char *base_dir, char *out, size_t cap)
{
    size_t need;
    if (path[0] == '/' || path[0] == '\0' || !base_dir || strcmp(base_dir, ".") == 0)
        return copy_out(path, out, cap);
    need = strlen(base_dir) + 1 + strlen(path);
    if (need >= cap)
        return 0;
    strcpy(out, base_dir);
    strcat(out, "/");
    strcat(out, path);
    return 1;
}

int rbft_path_map_colormaps(const char *list, const char *base_dir, int to_relative, char *out,
                            size_t cap)
{
    const char *p = list;
    size_t len = 0;
    out[0] = '\0';
    while (p) {
        const char *comma = strchr(p, ','), *json;
        size_t n = comma ? (size_t)(comma - p) : strlen(p), k;
        char entry[PATH_MAX], path[PATH_MAX], mapped[PATH_MAX];
        if (n >= sizeof entry)
            return 0;
        memcpy(entry, p, n);
        entry[n] = '\0';
        json = strstr(entry, ".json");
        if (json && (json[5] == '\0' || json[5] == ':')) {
            k = (size_t)(json + 5 - entry);
            memcpy(path, entry, k);
            path[k] = '\0';
            if (!(to_relative ? rbft_path_relative(path, base_dir, mapped, sizeof mapped)
                              : rbft_path_resolve(path, base_dir, mapped, sizeof mapped)))
                return 0;
            if (strlen(mapped) + strlen(entry + k) >= sizeof path)
                return 0;
            strcpy(path, mapped);
            strcat(path, entry + k);
        } else {
            strcpy(path, entry);
        }
        if (len + strlen(path) + 2 > cap)
            return 0;
        if (len)
            out[len++] = ',';
        strcpy(out + len, path);
        len += strlen(path);
        p = comma ? comma + 1 : NULL;
    }
    return 1;
}
