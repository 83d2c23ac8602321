/* libFuzzer target for the raw .rbfp reader (lib/io/read_rbfp.c): the input is
 * the file, read from memory. On success the container meets fuzz_check.h's
 * invariants (n >= 1, finite positions and values, radii > 0, field ids below
 * num_fields); on failure it is empty and the error has a message. A header
 * claiming more particles than the input holds must fail before allocating
 * (the 2 GiB RSS limit of run_fuzzers.sh would catch it). */
#include "fuzz_check.h"

#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    o.format = RBF_FORMAT_RAW;
    o.max_particles = (size_t)1 << 28; /* the tools' limit */
    if (rbf_read_particles_mem(data, size, "in.rbfp", &o, &d, &e) != RBF_OK) {
        fuzz_check_failure(&d, &e);
        return 0;
    }
    fuzz_check_data(&d);
    rbf_particle_data_free(&d);
    return 0;
}
