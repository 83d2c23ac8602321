/* The check the last-error tests of rbfvol_io and rbfvol_image share: st is
 * want, and the thread's last error starts "NAME: " (rbf_status_name's
 * spelling) and holds each given word. Include after <cmocka.h> and rbfvol.h. */
#ifndef RBF_LAST_ERROR_CHECK_H
#define RBF_LAST_ERROR_CHECK_H

#include <string.h>

static void check_last_error(int line, rbf_status st, rbf_status want, const char *word1,
                             const char *word2)
{
    const char *last = rbf_last_error();
    const char *name = rbf_status_name(want);
    if (st != want)
        fail_msg("line %d: got %s, expected %s (last error \"%s\")", line, rbf_status_name(st),
                 name, last);
    if (strncmp(last, name, strlen(name)) != 0 || strncmp(last + strlen(name), ": ", 2) != 0)
        fail_msg("line %d: last error \"%s\" does not start with \"%s: \"", line, last, name);
    if (word1 && !strstr(last, word1))
        fail_msg("line %d: last error \"%s\" does not name \"%s\"", line, last, word1);
    if (word2 && !strstr(last, word2))
        fail_msg("line %d: last error \"%s\" does not name \"%s\"", line, last, word2);
}

#endif
