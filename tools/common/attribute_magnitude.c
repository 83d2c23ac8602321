/* Magnitude columns (attribute_magnitude.h). */
#include "attribute_magnitude.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int rbft_magnitude_components(const char *column, int alt,
                              char comps[RBFT_MAGNITUDE_MAX][RBFT_MAGNITUDE_NAME], int *count)
{
    char names[RBFT_MAGNITUDE_MAX][RBFT_MAGNITUDE_NAME];
    size_t len;
    int n = 0, k;
    const char *s, *end;
    if (!column || column[0] != '|' || (len = strlen(column)) < 3 || column[len - 1] != '|')
        return 0;
    s = column + 1;
    end = column + len - 1;
    while (s <= end) {
        const char *c = memchr(s, ',', (size_t)(end - s));
        const char *stop = c ? c : end;
        size_t l = (size_t)(stop - s);
        if (l == 0 || l >= RBFT_MAGNITUDE_NAME || n == RBFT_MAGNITUDE_MAX ||
            memchr(s, ' ', l) || memchr(s, '|', l))
            return 0;
        memcpy(names[n], s, l);
        names[n++][l] = '\0';
        s = stop + 1;
    }
    if (n == 1) { /* '|NAME|': the three components of NAME */
        if (alt > 1 || strlen(names[0]) + 4 > RBFT_MAGNITUDE_NAME)
            return 0;
        for (k = 0; k < 3 && comps; ++k) {
            if (alt == 0)
                snprintf(comps[k], RBFT_MAGNITUDE_NAME, "%s%c", names[0], "xyz"[k]);
            else
                snprintf(comps[k], RBFT_MAGNITUDE_NAME, "%s[%d]", names[0], k);
        }
        n = 3;
    } else {
        if (alt != 0)
            return 0;
        for (k = 0; k < n && comps; ++k)
            memcpy(comps[k], names[k], RBFT_MAGNITUDE_NAME);
    }
    if (count)
        *count = n;
    return 1;
}

int rbft_magnitude_parse(const char *column, char comps[RBFT_MAGNITUDE_MAX][RBFT_MAGNITUDE_NAME],
                         int *count)
{
    return rbft_magnitude_components(column, 0, comps, count);
}

void rbft_magnitude_accumulate(double *acc, const float *c, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i)
        acc[i] += (double)c[i] * (double)c[i];
}

void rbft_magnitude_finish(float *out, const double *acc, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i)
        out[i] = (float)sqrt(acc[i]);
}
