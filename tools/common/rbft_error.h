/* rbftools: status codes and error messages shared by the tool helpers
 * (scene generators, raw particle files, scene files, image output).
 *
 * The tools do not use thread-local state: every fallible function takes an
 * optional rbft_error * (NULL to ignore) that receives a readable message, in the
 * terms of the option or file the user gave, which the program prints. */
#ifndef RBFT_ERROR_H
#define RBFT_ERROR_H

#include "rbfvol.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The tools' statuses are the library's (one status type, rbfvol.h): each kind of
 * failure a helper reports is the library code that means it, so rbf_status_name
 * names it and a library status can be passed up as it is. The programs choose
 * their exit code by kind: RBFT_ERR_ARGUMENT is a usage error (exit_codes.h). */
typedef rbf_status rbft_status;
#define RBFT_OK RBF_OK
#define RBFT_ERR_ARGUMENT RBF_ERR_BAD_PARAMETER /* a bad argument: NULL, N out of range,
                                                    unknown name */
#define RBFT_ERR_MEMORY RBF_ERR_OUT_OF_MEMORY   /* an allocation failed (or would overflow) */
#define RBFT_ERR_IO RBF_IO_ERR_OPEN             /* a file could not be opened, read or written */
#define RBFT_ERR_FORMAT RBF_IO_ERR_FORMAT       /* a file's contents are malformed (bad magic,
                                                    truncated, bad JSON) */

#define RBFT_ERROR_LEN 512

typedef struct rbft_error {
    rbft_status status;
    char message[RBFT_ERROR_LEN];
} rbft_error;

/* Records status and a printf-style message in err (if err is not NULL);
 * returns status, so that `return rbft_fail(err, RBFT_ERR_IO, "...")` works. */
rbft_status rbft_fail(rbft_error *err, rbft_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Clears err (status RBFT_OK, empty message). NULL is a no-op. */
void rbft_error_clear(rbft_error *err);

#ifdef __cplusplus
}
#endif
#endif
