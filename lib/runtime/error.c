#include "error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* One message per thread, so concurrent renders do not overwrite each other's
 * errors (__thread: C99 has no thread-local storage keyword; GCC and Clang
 * support this one). */
static __thread char last_error[1024];

const char *rbf_last_error(void) { return last_error; }

rbf_status rbf_ok(void)
{
    last_error[0] = '\0';
    return RBF_OK;
}

rbf_status rbf_fail(rbf_status status, const char *fmt, ...)
{
    int used = snprintf(last_error, sizeof last_error, "%s: ", rbf_status_name(status));
    if (used < 0 || (size_t)used >= sizeof last_error)
        return status;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(last_error + used, sizeof last_error - (size_t)used, fmt, ap);
    va_end(ap);
    return status;
}

rbf_status rbf_set_error(rbf_status status, const char *fmt, ...)
{
    va_list ap;
    if (!fmt) { /* no literal "" here: clang warns of an empty format string */
        last_error[0] = '\0';
        return status;
    }
    va_start(ap, fmt);
    vsnprintf(last_error, sizeof last_error, fmt, ap);
    va_end(ap);
    return status;
}

/* Every code of the three libraries is named here, so the core can name an io or
 * image code without depending on those libraries (they sit on the floor above). */
static const char *const status_names[RBF_STATUS_END] = {
    [RBF_OK] = "RBF_OK",
    [RBF_ERR_NULL_ARGUMENT] = "RBF_ERR_NULL_ARGUMENT",
    [RBF_ERR_NO_PARTICLES] = "RBF_ERR_NO_PARTICLES",
    [RBF_ERR_NONFINITE_POSITION] = "RBF_ERR_NONFINITE_POSITION",
    [RBF_ERR_NONFINITE_VALUE] = "RBF_ERR_NONFINITE_VALUE",
    [RBF_ERR_BAD_RADIUS] = "RBF_ERR_BAD_RADIUS",
    [RBF_ERR_BAD_FIELD_ID] = "RBF_ERR_BAD_FIELD_ID",
    [RBF_ERR_SIZE_MISMATCH] = "RBF_ERR_SIZE_MISMATCH",
    [RBF_ERR_BAD_DT] = "RBF_ERR_BAD_DT",
    [RBF_ERR_BAD_SIGMA] = "RBF_ERR_BAD_SIGMA",
    [RBF_ERR_BAD_KAPPA] = "RBF_ERR_BAD_KAPPA",
    [RBF_ERR_BAD_PARAMETER] = "RBF_ERR_BAD_PARAMETER",
    [RBF_ERR_BAD_IMAGE_SIZE] = "RBF_ERR_BAD_IMAGE_SIZE",
    [RBF_ERR_BAD_TRANSFER_FUNCTION] = "RBF_ERR_BAD_TRANSFER_FUNCTION",
    [RBF_ERR_BAD_CAMERA] = "RBF_ERR_BAD_CAMERA",
    [RBF_ERR_NOT_COMMITTED] = "RBF_ERR_NOT_COMMITTED",
    [RBF_ERR_OUT_OF_MEMORY] = "RBF_ERR_OUT_OF_MEMORY",
    [RBF_ERR_ISA_UNSUPPORTED] = "RBF_ERR_ISA_UNSUPPORTED",
    [RBF_ERR_BVH_BUILD] = "RBF_ERR_BVH_BUILD",
    [RBF_ERR_THREAD] = "RBF_ERR_THREAD",
    [RBF_IO_ERR_OPEN] = "RBF_IO_ERR_OPEN",
    [RBF_IO_ERR_FORMAT] = "RBF_IO_ERR_FORMAT",
    [RBF_IO_ERR_PARSE] = "RBF_IO_ERR_PARSE",
    [RBF_IO_ERR_TRUNCATED] = "RBF_IO_ERR_TRUNCATED",
    [RBF_IO_ERR_ENCODING] = "RBF_IO_ERR_ENCODING",
    [RBF_IO_ERR_UNKNOWN_ELEMENT] = "RBF_IO_ERR_UNKNOWN_ELEMENT",
    [RBF_IO_ERR_MISSING] = "RBF_IO_ERR_MISSING",
    [RBF_IO_ERR_TOO_LARGE] = "RBF_IO_ERR_TOO_LARGE",
    [RBF_IO_ERR_SELECTION] = "RBF_IO_ERR_SELECTION",
    [RBF_IMAGE_ERR_FORMAT] = "RBF_IMAGE_ERR_FORMAT",
    [RBF_IMAGE_ERR_WRITE] = "RBF_IMAGE_ERR_WRITE",
};

const char *rbf_status_name(rbf_status status)
{
    static __thread char unknown[32];
    int code = (int)status;
    if (code >= 0 && code < RBF_STATUS_END && status_names[code])
        return status_names[code];
    snprintf(unknown, sizeof unknown, "unknown status %d", code);
    return unknown;
}

rbf_status rbf_status_from_name(const char *name, rbf_status *out)
{
    int code;
    if (!name || !out)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "rbf_status_from_name: %s is NULL",
                        name ? "out" : "name");
    for (code = 0; code < RBF_STATUS_END; code++)
        if (status_names[code] && strcmp(status_names[code], name) == 0) {
            *out = (rbf_status)code;
            return rbf_ok();
        }
    return rbf_fail(RBF_ERR_BAD_PARAMETER, "rbf_status_from_name: '%s' is no status code", name);
}
