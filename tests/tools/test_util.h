/* Helpers shared by the tools tests: a private temporary directory. */
#ifndef RBFT_TEST_UTIL_H
#define RBFT_TEST_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Creates a fresh directory under $TMPDIR (or /tmp); returns its path in buf. */
static int make_temp_dir(char *buf, size_t cap)
{
    const char *base = getenv("TMPDIR");
    if (!base || !*base)
        base = "/tmp";
    if ((size_t)snprintf(buf, cap, "%s/rbftools_test_XXXXXX", base) >= cap)
        return 0;
    return mkdtemp(buf) != NULL;
}

static void join_path(char *out, size_t cap, const char *dir, const char *name)
{
    snprintf(out, cap, "%s/%s", dir, name);
}

#endif
