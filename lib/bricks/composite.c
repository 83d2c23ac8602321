/* The premultiplied "over" operator that joins bricks' images front to back
 * (docs/distributed.md): the same rule the kernels blend samples with, so a
 * ray's shares composited in visibility order equal the whole ray. */
#include <stddef.h>

#include "rbfvol.h"

void rbf_composite_over(const float *front, float *back, size_t pixels)
{
    if (!front || !back)
        return;
    for (size_t i = 0; i < pixels; ++i) {
        const float *f = front + 4 * i;
        float *b = back + 4 * i;
        const float t = 1.0f - f[3]; /* what the front lets through */
        for (int c = 0; c < 4; ++c)
            b[c] = f[c] + t * b[c];
    }
}
