/* rbftools: status codes and error messages shared by the tool helpers
 * (scene generators, raw particle files, scene files, image output).
 *
 * The tools do not use thread-local state: every fallible function takes an
 * optional rbft_error * (NULL to ignore) that receives a readable message. */
#ifndef RBFT_ERROR_H
#define RBFT_ERROR_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum rbft_status {
    RBFT_OK = 0,
    RBFT_ERR_ARGUMENT,   /* a bad argument: NULL, N out of range, unknown name */
    RBFT_ERR_MEMORY,     /* an allocation failed (or would overflow) */
    RBFT_ERR_IO,         /* a file could not be opened, read or written */
    RBFT_ERR_FORMAT,     /* a file's contents are malformed (bad magic, truncated, bad JSON) */
    RBFT_ERR_LIBRARY     /* rbfvol returned an error; see rbf_last_error() */
} rbft_status;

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

/* Stable name of a status, e.g. "RBFT_ERR_FORMAT". */
const char *rbft_status_name(rbft_status status);

#ifdef __cplusplus
}
#endif
#endif
