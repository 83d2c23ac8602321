/* libFuzzer target for the raw .rbfp reader (tools/raw_particles.c): the input
 * is written to a file and read. On success: n in [1, max], finite positions and
 * values, radii > 0, field ids < num_fields; on failure: a zeroed container and
 * a message. A header claiming more particles than the file holds must fail
 * before allocating (the 2 GiB RSS limit of run_fuzzers.sh would catch it). */
#include "fuzz_tmpfile.h"
#include "raw_particles.h"

#include <math.h>
#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_tmpfile("in.rbfp", data, size);
    rbft_particles p;
    rbft_error e;
    size_t i;
    if (rbft_raw_read(path, &p, &e) != RBFT_OK) {
        if (p.xyz || p.n || p.radii || p.values || p.fields || !e.message[0])
            abort();
    } else {
        if (!p.xyz || p.n == 0 || p.num_fields == 0)
            abort();
        if (!p.radii && !(isfinite(p.radius) && p.radius > 0))
            abort();
        for (i = 0; i < p.n; i++) {
            if (!isfinite(p.xyz[3 * i]) || !isfinite(p.xyz[3 * i + 1]) ||
                !isfinite(p.xyz[3 * i + 2]))
                abort();
            if (p.radii && !(p.radii[i] > 0 && isfinite(p.radii[i])))
                abort();
            if (p.values && !isfinite(p.values[i]))
                abort();
            if (p.fields && p.fields[i] >= p.num_fields)
                abort();
        }
        rbft_particles_free(&p);
    }
    unlink(path);
    return 0;
}
