/* libFuzzer body shared by the per-format targets: the first byte picks reader
 * options (so radius, field and frame code paths are all reached), the rest is the
 * file. A reader must return RBF_OK with consistent arrays or an error with an
 * empty container; ASan catches the rest. */
#include "rbfvol_io.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    uint8_t sel = size ? data[0] : 0;
    size_t i;
    rbf_status st;
    o.format = FUZZ_FORMAT;
    o.field_mode = (rbf_field_mode)(sel % 3);
    o.radius_mode = (rbf_radius_mode)((sel / 3) % 6);
    o.unknown_element_ok = (sel >> 5) & 1;
    o.frame = (sel >> 6) & 1;
    o.max_particles = 1u << 20; /* keep allocations bounded like a real caller would */
    if (sel & 0x80) {
        o.value_mode = RBF_VALUE_COLUMN;
        o.value_column = "charge";
        o.radius_column = "occupancy";
    }
    st = rbf_read_particles_mem(size ? data + 1 : data, size ? size - 1 : 0, "fuzz", &o, &d, &e);
    if (st != RBF_OK) {
        if (d.xyz || d.n || d.field_names || !e.message[0])
            abort();
        return 0;
    }
    if (!d.xyz || d.n == 0 || d.num_fields == 0 || (d.num_fields > 1 && !d.field))
        abort();
    for (i = 0; i < d.n; i++)
        if ((d.field && d.field[i] >= d.num_fields) || (d.radius && !(d.radius[i] > 0)))
            abort();
    rbf_particle_data_free(&d);
    return 0;
}
