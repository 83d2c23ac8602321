#define _POSIX_C_SOURCE 200809L /* strtok_r */
#include "cli_parse.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int rbft_parse_double(const char *s, double *out)
{
    char *end;
    if (!s || !*s)
        return 0;
    errno = 0;
    *out = strtod(s, &end);
    return errno == 0 && *end == '\0' && isfinite(*out);
}

int rbft_parse_float(const char *s, float *out)
{
    double d;
    if (!rbft_parse_double(s, &d) || !isfinite((float)d))
        return 0;
    *out = (float)d;
    return 1;
}

int rbft_parse_int(const char *s, long lo, long hi, int *out)
{
    char *end;
    long v;
    if (!s || !*s)
        return 0;
    errno = 0;
    v = strtol(s, &end, 10);
    if (errno || *end || v < lo || v > hi)
        return 0;
    *out = (int)v;
    return 1;
}

int rbft_parse_count(const char *s, uint64_t *out)
{
    char *end;
    unsigned long long v, mul = 1;
    size_t len;
    if (!s || !*s || *s < '0' || *s > '9')
        return 0;
    len = strlen(s);
    if (s[len - 1] == 'k' || s[len - 1] == 'K')
        mul = 1000;
    else if (s[len - 1] == 'm' || s[len - 1] == 'M')
        mul = 1000000;
    errno = 0;
    v = strtoull(s, &end, 10);
    if (errno || end != s + len - (mul > 1) || v > UINT64_MAX / mul)
        return 0;
    *out = (uint64_t)(v * mul);
    return 1;
}

int rbft_parse_vec(const char *s, int n, double *out)
{
    char buf[256], *tok, *save = NULL;
    int i = 0;
    if (!s || strlen(s) >= sizeof buf)
        return 0;
    strcpy(buf, s);
    for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (i >= n || !rbft_parse_double(tok, &out[i]))
            return 0;
        ++i;
    }
    return i == n;
}
