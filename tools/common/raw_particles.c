/* Raw particle file writer (layout in raw_particles.h; rbfvol_io reads it). */
#include "raw_particles.h"

#include "commit_file.h"

#include <string.h>

static int host_is_little_endian(void)
{
    const uint32_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 1;
}

static void put_u32(unsigned char *p, uint32_t v)
{
    int i;
    for (i = 0; i < 4; ++i)
        p[i] = (unsigned char)(v >> (8 * i));
}

static void put_u64(unsigned char *p, uint64_t v)
{
    int i;
    for (i = 0; i < 8; ++i)
        p[i] = (unsigned char)(v >> (8 * i));
}

static void swap4(void *data, size_t count)
{
    unsigned char *b = (unsigned char *)data, t;
    size_t i;
    for (i = 0; i < count; ++i, b += 4) {
        t = b[0]; b[0] = b[3]; b[3] = t;
        t = b[1]; b[1] = b[2]; b[2] = t;
    }
}

/* Writes count 4-byte words little-endian, in chunks (swapping on BE hosts). */
static int write_words(rbf_commit *c, const void *data, size_t count)
{
    if (host_is_little_endian())
        return rbf_commit_write(c, data, 4 * count) == 0;
    {
        unsigned char buf[4096];
        const unsigned char *src = (const unsigned char *)data;
        while (count > 0) {
            size_t m = count < sizeof buf / 4 ? count : sizeof buf / 4;
            memcpy(buf, src, 4 * m);
            swap4(buf, m);
            if (rbf_commit_write(c, buf, 4 * m) != 0)
                return 0;
            src += 4 * m;
            count -= m;
        }
    }
    return 1;
}

rbft_status rbft_raw_write(const char *path, const rbft_particles *p, rbft_error *err)
{
    unsigned char hdr[RBFT_RAW_HEADER_BYTES];
    uint32_t flags = 0;
    float fr, fv;
    rbf_commit c;
    if (!path || !p || !p->xyz || p->n == 0)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "raw write: NULL or empty particles");
    if (p->radii)
        flags |= RBFT_RAW_PER_PARTICLE_RADIUS;
    if (p->values)
        flags |= RBFT_RAW_PER_PARTICLE_VALUE;
    if (p->fields)
        flags |= RBFT_RAW_PER_PARTICLE_FIELD;
    memcpy(hdr, "RBFP", 4);
    put_u32(hdr + 4, RBFT_RAW_VERSION);
    put_u64(hdr + 8, (uint64_t)p->n);
    put_u32(hdr + 16, flags);
    put_u32(hdr + 20, p->num_fields ? p->num_fields : 1);
    fr = p->radius;
    fv = p->value;
    memcpy(hdr + 24, &fr, 4);
    memcpy(hdr + 28, &fv, 4);
    if (!host_is_little_endian())
        swap4(hdr + 24, 2);
    /* all or nothing (commit_file.h): a failed or killed write keeps the old file */
    if (rbf_commit_begin(&c, "raw particles", path) != 0)
        return rbft_fail(err, RBFT_ERR_IO, "%s", c.message);
    rbf_commit_write(&c, hdr, sizeof hdr); /* a failure is sticky: reported by finish */
    write_words(&c, p->xyz, 3 * p->n);
    if (p->radii)
        write_words(&c, p->radii, p->n);
    if (p->values)
        write_words(&c, p->values, p->n);
    if (p->fields)
        write_words(&c, p->fields, p->n);
    if (rbf_commit_finish(&c) != 0)
        return rbft_fail(err, RBFT_ERR_IO, "%s", c.message);
    return RBFT_OK;
}
