/* Token and number helpers for the text readers. Numbers must fill their whole
 * token: "1.5abc" is an error, not 1.5, so column shifts are caught. */
#include "io_internal.h"

#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>

void io_tokenize(char *s, io_tokens *t)
{
    t->count = 0;
    for (;;) {
        while (*s == ' ' || *s == '\t')
            s++;
        if (!*s)
            return;
        if (t->count < sizeof t->tok / sizeof t->tok[0])
            t->tok[t->count] = s;
        t->count++;
        while (*s && *s != ' ' && *s != '\t')
            s++;
        if (!*s)
            return;
        *s++ = '\0';
    }
}

int io_parse_double(const char *s, double *out)
{
    char *end;
    if (!*s)
        return -1;
    errno = 0;
    *out = strtod(s, &end);
    /* ERANGE underflow (1e-400) is harmless; overflow yields inf, caught later. */
    return *end ? -1 : 0;
}

int io_parse_ulong(const char *s, unsigned long long *out)
{
    char *end;
    if (!isdigit((unsigned char)*s))
        return -1;
    errno = 0;
    *out = strtoull(s, &end, 10);
    return (*end || errno == ERANGE) ? -1 : 0;
}

int io_streq_nocase(const char *a, const char *b)
{
    for (; *a && *b; a++, b++)
        if (tolower((unsigned char)*a) != tolower((unsigned char)*b))
            return 0;
    return *a == *b;
}

void io_fixed_field(const char *line, size_t len, size_t from, size_t to, char *dst,
                    size_t dst_size)
{
    size_t a = from - 1, b = to < len ? to : len, n;
    dst[0] = '\0';
    if (a >= b)
        return;
    while (a < b && (line[a] == ' ' || line[a] == '\t'))
        a++;
    while (b > a && (line[b - 1] == ' ' || line[b - 1] == '\t'))
        b--;
    n = b - a;
    if (n >= dst_size)
        n = dst_size - 1;
    memcpy(dst, line + a, n);
    dst[n] = '\0';
}
