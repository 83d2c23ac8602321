/* libFuzzer target for the HDF5 snapshot reader: the first byte picks options
 * (part type, radius and value modes), the rest builds a well-formed snapshot
 * in a file through libhdf5's writer (hdf5_builder.h says why not raw bytes and
 * what the bytes choose), which is then read. Invariants as
 * in fuzz_check.h. libhdf5 itself is not instrumented: coverage guides the
 * mutations through our reader's paths. */
#include "fuzz_check.h"
#include "fuzz_tmpfile.h"
#include "hdf5_builder.h"

#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const values[4] = {NULL, "Masses", "Density", "InternalEnergy"};
    unsigned char sel = size ? data[0] : 0;
    rbf_read_options o = fuzz_options(sel, RBF_FORMAT_HDF5);
    rbf_particle_data d;
    rbf_io_error e;
    const char *path = fuzz_tmpfile("in.hdf5", NULL, 0);
    if (!hdf5_build_snapshot(size ? data + 1 : data, size ? size - 1 : 0, path)) {
        unlink(path);
        return 0;
    }
    o.hdf5_part_type = (sel >> 6) & 1;
    o.value_mode = (rbf_value_mode)((sel >> 4) & 3);
    o.value_column = values[(sel >> 4) & 3] ? values[(sel >> 4) & 3] : "Masses";
    o.radius_column = "SmoothingLength";
    o.field_mode = RBF_FIELD_ONE;
    o.positions_double = sel & 1;
    if (sel & 0x80) /* an attribute: a 1-column dataset, or a component of an (N, k) one */
        o.attribute_column = (sel & 2) ? "Velocities[1]" : (sel & 4) ? "Masses" : "ParticleIDs";
    if (rbf_read_particles(path, &o, &d, &e) != RBF_OK)
        fuzz_check_failure(&d, &e);
    else {
        fuzz_check_data(&d);
        rbf_particle_data_free(&d);
    }
    unlink(path);
    return 0;
}
