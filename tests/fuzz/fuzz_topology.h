/* libFuzzer body of the topology targets (fuzz_psf.c, fuzz_prmtop.c): the first byte
 * picks read options (fuzz_check.h), the rest is the topology, read from memory by
 * FUZZ_TOPOLOGY_READER; a topology read is then applied to a frame of its atoms at
 * made-up positions (io_topology_apply: radii, fields, labels, selection). Either
 * step returns RBF_OK with data meeting the invariants, or an error with nothing kept. */
#include "fuzz_check.h"
#include "io_internal.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rbf_read_options o = fuzz_options(size ? data[0] : 0, RBF_FORMAT_DCD);
    rbf_particle_data d;
    rbf_io_error e;
    io_topology t;
    io_source src;
    size_t i;
    memset(&e, 0, sizeof e);
    io_source_mem(&src, size ? data + 1 : data, size ? size - 1 : 0);
    o.format = RBF_FORMAT_AUTO;
    if (FUZZ_TOPOLOGY_READER(&src, &o, &t, &e) != RBF_OK) {
        io_source_close(&src);
        if (t.n || t.labels || t.charge || t.mass || !e.message[0])
            abort(); /* a failure keeps nothing and says why */
        return 0;
    }
    io_source_close(&src);
    if (t.n == 0 || !t.labels)
        abort();
    memset(&d, 0, sizeof d);
    d.n = t.n;
    d.format = RBF_FORMAT_DCD;
    d.xyz = (float *)calloc(3 * t.n, sizeof *d.xyz);
    if (!d.xyz)
        abort();
    for (i = 0; i < 3 * t.n; i++)
        d.xyz[i] = (float)(i % 97);
    if (io_topology_apply(&t, "fuzz.top", "fuzz.dcd", &o, &d, &e) != RBF_OK)
        fuzz_check_failure(&d, &e);
    else
        fuzz_check_data(&d);
    rbf_particle_data_free(&d);
    io_topology_free(&t);
    return 0;
}
