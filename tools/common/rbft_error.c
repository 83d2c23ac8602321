#include "rbft_error.h"

#include <stdarg.h>
#include <stdio.h>

rbft_status rbft_fail(rbft_error *err, rbft_status status, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
        err->status = status;
    }
    return status;
}

void rbft_error_clear(rbft_error *err)
{
    if (err) {
        err->status = RBFT_OK;
        err->message[0] = '\0';
    }
}
