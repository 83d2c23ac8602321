/* Error reporting: every reader failure names the file, the line or record, and
 * the problem in words a user can act on. */
#include "io_internal.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void io_error_reset(rbf_io_error *err, const char *file)
{
    memset(err, 0, sizeof *err);
    err->status = RBF_OK;
    if (file) {
        /* Keep the tail of long paths: the file name is what the user recognises. */
        size_t len = strlen(file), keep = sizeof err->file - 1;
        strcpy(err->file, len > keep ? file + (len - keep) : file);
    }
}

rbf_status io_fail(rbf_io_error *err, rbf_status st, unsigned long long line,
                   const char *fmt, ...)
{
    va_list ap;
    err->status = st;
    err->line = line;
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
    return st;
}

rbf_status io_fail_frame(rbf_io_error *err, unsigned requested, unsigned have,
                         const char *what)
{
    if (have == 0)
        return io_fail(err, RBF_IO_ERR_MISSING, 0, "frame %u requested, the file has no %ss",
                       requested, what);
    return io_fail(err, RBF_IO_ERR_MISSING, 0,
                   "frame %u requested, the file has %u %s%s (frames count from 0: 0 to %u)",
                   requested, have, what, have == 1 ? "" : "s", have - 1);
}

const char *rbf_io_error_format(const rbf_io_error *err, char *buf, size_t size)
{
    if (!buf || size == 0)
        return buf;
    if (!err) {
        snprintf(buf, size, "(no error)");
    } else if (err->line) {
        snprintf(buf, size, "%s:%llu: %s", err->file[0] ? err->file : "(memory)",
                 err->line, err->message);
    } else {
        snprintf(buf, size, "%s: %s", err->file[0] ? err->file : "(memory)", err->message);
    }
    return buf;
}

rbf_status io_report(const rbf_io_error *err, rbf_status st, const char *function)
{
    char where[sizeof err->file + sizeof err->message + 32];
    if (st == RBF_OK)
        return st;
    if (err->file[0] || err->line)
        rbf_io_error_format(err, where, sizeof where);
    else /* no file to name (a NULL argument, a selection): the function instead */
        snprintf(where, sizeof where, "%s: %s", function, err->message);
    return rbf_set_error(st, "%s: %s", rbf_status_name(st), where);
}
