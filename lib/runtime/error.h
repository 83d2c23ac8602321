/* Error reporting: every public function returns an rbf_status and leaves a
 * thread-local message that names the offending argument. */
#ifndef RBF_ERROR_H
#define RBF_ERROR_H
#include "rbfvol.h"

/* Records the message for rbf_last_error() and returns status, so that call
 * sites read `return rbf_fail(RBF_ERR_BAD_DT, "dt = %g must be > 0", dt);`. */
rbf_status rbf_fail(rbf_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Clears the message and returns RBF_OK. */
rbf_status rbf_ok(void);

#endif
