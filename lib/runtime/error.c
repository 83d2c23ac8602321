#include "error.h"

#include <stdarg.h>
#include <stdio.h>

/* One message per thread, so concurrent renders do not overwrite each other's
 * errors (__thread: C99 has no thread-local storage keyword; GCC and Clang
 * support this one). */
static __thread char last_error[512];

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
    va_start(ap, fmt);
    vsnprintf(last_error, sizeof last_error, fmt ? fmt : "", ap);
    va_end(ap);
    return status;
}

const char *rbf_status_name(rbf_status status)
{
    static const char *const names[RBF_STATUS_COUNT] = {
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
    };
    if ((int)status < 0 || status >= RBF_STATUS_COUNT || !names[status])
        return "RBF_ERR_UNKNOWN";
    return names[status];
}
