/* libFuzzer body shared by the per-format targets: the first byte picks reader
 * options (so radius, field and frame code paths are all reached), the rest is the
 * file, read from memory (gzip/bzip2 inputs are decompressed too). A reader must
 * return RBF_OK with data meeting fuzz_check.h's invariants, or an error with an
 * empty container; ASan and UBSan catch the rest. */
#include "fuzz_check.h"

#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rbf_read_options o = fuzz_options(size ? data[0] : 0, FUZZ_FORMAT);
    rbf_particle_data d;
    rbf_io_error e;
    if (rbf_read_particles_mem(size ? data + 1 : data, size ? size - 1 : 0, "fuzz", &o, &d,
                               &e) != RBF_OK) {
        fuzz_check_failure(&d, &e);
        return 0;
    }
    fuzz_check_data(&d);
    rbf_particle_data_free(&d);
    return 0;
}
