/* libFuzzer target for the .npy side files (values, radii and field ids beside
 * positions): the positions file is a fixed valid (4, 3) float32 array; the
 * input (after a selector byte) is the values file, the radii file, both (split
 * at its middle), or the field ids file. Invariants as in fuzz_check.h. */
#include "fuzz_check.h"
#include "fuzz_tmpfile.h"

#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static size_t positions_npy(unsigned char *buf)
{
    static const char head[] = "{'descr': '<f4', 'fortran_order': False, 'shape': (4, 3), }";
    size_t h = 118, i; /* 10 + 118 = 128: header padded to 64 bytes as NumPy does */
    float xyz[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    memcpy(buf, "\x93NUMPY\x01\x00", 8);
    buf[8] = (unsigned char)(h & 0xff);
    buf[9] = (unsigned char)(h >> 8);
    memset(buf + 10, ' ', h);
    memcpy(buf + 10, head, sizeof head - 1);
    buf[10 + h - 1] = '\n';
    for (i = 0; i < 12; i++)
        memcpy(buf + 128 + 4 * i, &xyz[i], 4); /* little-endian hosts only (x86, arm) */
    return 128 + 48;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    unsigned char pos[256];
    unsigned char sel = size ? data[0] : 0;
    const uint8_t *body = size ? data + 1 : data;
    size_t len = size ? size - 1 : 0, half = len / 2;
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    const char *p = fuzz_tmpfile("pos.npy", pos, positions_npy(pos)), *v = NULL, *r = NULL,
               *f = NULL;
    o.format = RBF_FORMAT_NPY;
    o.max_particles = 1u << 20;
    switch (sel % 4) {
    case 0: v = fuzz_tmpfile("values.npy", body, len); break;
    case 1: r = fuzz_tmpfile("radii.npy", body, len); break;
    case 3:
        f = fuzz_tmpfile("fields.npy", body, len);
        o.npy_fields = f;
        o.field_mode = (sel & 8) ? RBF_FIELD_ONE : RBF_FIELD_TYPE; /* ONE: refused */
        break;
    default:
        v = fuzz_tmpfile("values.npy", body, half);
        r = fuzz_tmpfile("radii.npy", body + half, len - half);
    }
    if (v) {
        o.value_mode = RBF_VALUE_COLUMN;
        o.npy_values = v;
    }
    if (r) {
        o.radius_mode = (sel & 4) ? RBF_RADIUS_AUTO : RBF_RADIUS_COLUMN;
        o.npy_radii = r;
    }
    if (rbf_read_particles(p, &o, &d, &e) != RBF_OK)
        fuzz_check_failure(&d, &e);
    else {
        fuzz_check_data(&d);
        rbf_particle_data_free(&d);
    }
    unlink(p);
    if (v)
        unlink(v);
    if (r)
        unlink(r);
    if (f)
        unlink(f);
    return 0;
}
