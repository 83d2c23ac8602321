/* libFuzzer target for the ParaView colour-map JSON parser. */
#include "rbfvol_io.h"

#include <stdint.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rbf_colormap m;
    rbf_io_error e;
    int i;
    e.file[0] = '\0';
    if (rbf_colormap_parse_paraview((const char *)data, size, NULL, 0, size & 1 ? 1.0f : 0.0f,
                                    0, 1, &m, &e) != RBF_OK)
        return 0;
    for (i = 1; i < m.num_points; i++)
        if (!(m.points[i].x > m.points[i - 1].x))
            abort();
    rbf_colormap_free(&m);
    return 0;
}
