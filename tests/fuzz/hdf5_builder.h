/* Builds a well-formed HDF5 snapshot from fuzz bytes, with libhdf5's own writer,
 * for fuzz_hdf5.c. Why not mutate HDF5 files byte by byte: libhdf5 1.10 (Debian
 * bookworm's libhdf5-103) is not hardened against corrupt containers — a
 * byte-mutated file crashed it inside H5Lexists (a local-heap memcpy) within
 * 8000 inputs, in code rbfvol cannot change. What rbfvol owns is how it reads a
 * container libhdf5 can parse: which groups, links, datasets and attributes
 * exist, their shapes, types, layouts, stored bytes and values. The bytes pick
 * exactly those, so every crash or broken invariant found is ours.
 *
 * Byte stream (missing bytes read as 0):
 *   flags       bit 0 /Header group, bit 1 Header/MassTable, bit 2 /HydroScheme,
 *               bit 3 newest file format (checksummed metadata)
 *   MassTable   if flags bit 1: length (mod 12), type (mod 4), then the values
 *   records     up to 12, while bytes remain:
 *     op        name = names[op & 7], group = groups[(op >> 3) & 3],
 *               kind = op >> 5 (see enum record_kind)
 *     type      element type (mod 7, see element_type)
 *     rank      0 (scalar) .. 3, then dims[0] (0..255), dims[1] (0..4), dims[2] (1..3)
 *     values    element bytes, raw (NaN, Inf and huge values included) */
#ifndef RBFVOL_FUZZ_HDF5_BUILDER_H
#define RBFVOL_FUZZ_HDF5_BUILDER_H

#include <hdf5.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct byte_stream {
    const uint8_t *data;
    size_t size, pos;
} byte_stream;

static inline unsigned take(byte_stream *s)
{
    return s->pos < s->size ? s->data[s->pos++] : 0u;
}

/* Fills n bytes from the stream (zeros once it runs out). */
static inline void take_bytes(byte_stream *s, void *dst, size_t n)
{
    size_t have = s->pos < s->size ? s->size - s->pos : 0;
    size_t k = n < have ? n : have;
    memcpy(dst, s->data + s->pos, k);
    memset((char *)dst + k, 0, n - k);
    s->pos += k;
}

enum record_kind {
    KIND_CONTIGUOUS,
    KIND_CHUNKED,
    KIND_DEFLATE,
    KIND_COMPACT,
    KIND_PARTIAL,   /* chunked, only the first chunk written */
    KIND_UNWRITTEN, /* chunked, 2^24 rows declared, nothing written */
    KIND_GROUP,     /* a group where a dataset is expected */
    KIND_DANGLING   /* a soft link to nothing */
};

static inline hid_t element_type(unsigned t)
{
    switch (t % 7) {
    case 0: return H5T_IEEE_F32LE;
    case 1: return H5T_IEEE_F64LE;
    case 2: return H5T_STD_I32LE;
    case 3: return H5T_STD_I64LE;
    case 4: return H5T_STD_U8LE;
    case 5: return H5T_IEEE_F32BE;
    default: return H5T_C_S1; /* sized to 8 bytes by the caller */
    }
}

/* The group a record goes into, created on first use. */
static inline hid_t builder_group(hid_t file, hid_t groups[4], unsigned g)
{
    static const char *const names[4] = {"PartType0", "PartType1", "/", "Header"};
    if (groups[g] < 0)
        groups[g] = g == 2 ? H5Gopen2(file, "/", H5P_DEFAULT)
                   : H5Lexists(file, names[g], H5P_DEFAULT) > 0
                       ? H5Gopen2(file, names[g], H5P_DEFAULT)
                       : H5Gcreate2(file, names[g], H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    return groups[g];
}

static inline void builder_mass_table(hid_t file, byte_stream *s)
{
    hsize_t len = take(s) % 12;
    unsigned t = take(s) % 4;
    hid_t type = element_type(t == 3 ? 6 : t); /* float, double, int or a string */
    hid_t header, space, attr;
    void *values;
    if (H5Tget_class(type) == H5T_STRING) {
        type = H5Tcopy(type);
        H5Tset_size(type, 8);
    } else
        type = H5Tcopy(type);
    header = H5Lexists(file, "Header", H5P_DEFAULT) > 0
                 ? H5Gopen2(file, "Header", H5P_DEFAULT)
                 : H5Gcreate2(file, "Header", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    space = len ? H5Screate_simple(1, &len, NULL) : H5Screate(H5S_SCALAR);
    attr = H5Acreate2(header, "MassTable", type, space, H5P_DEFAULT, H5P_DEFAULT);
    values = calloc(len ? len : 1, H5Tget_size(type));
    take_bytes(s, values, (len ? len : 1) * H5Tget_size(type));
    if (attr >= 0) {
        H5Awrite(attr, type, values);
        H5Aclose(attr);
    }
    free(values);
    H5Sclose(space);
    H5Gclose(header);
    H5Tclose(type);
}

static inline void builder_record(hid_t file, hid_t groups[4], byte_stream *s)
{
    static const char *const names[8] = {"Coordinates", "Masses", "SmoothingLength", "Density",
                                         "InternalEnergy", "ParticleIDs", "Velocities", "Header"};
    unsigned op, kind, rank, r;
    const char *name;
    hid_t loc, type, space, dcpl, ds;
    hsize_t dims[3], chunk[3], count = 1;
    void *values;
    /* One statement per byte: the order of evaluation inside an initialiser
     * list is unspecified in C. */
    op = take(s);
    kind = op >> 5;
    name = names[op & 7];
    type = H5Tcopy(element_type(take(s)));
    rank = take(s) % 4;
    dims[0] = take(s);
    dims[1] = take(s) % 5;
    dims[2] = take(s) % 3 + 1;
    loc = builder_group(file, groups, (op >> 3) & 3);
    if (H5Tget_class(type) == H5T_STRING)
        H5Tset_size(type, 8);
    if (loc < 0 || H5Lexists(loc, name, H5P_DEFAULT) != 0) {
        H5Tclose(type);
        return;
    }
    if (kind == KIND_GROUP || kind == KIND_DANGLING) {
        if (kind == KIND_GROUP)
            H5Gclose(H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
        else
            H5Lcreate_soft("/nowhere", loc, name, H5P_DEFAULT, H5P_DEFAULT);
        H5Tclose(type);
        return;
    }
    if (kind == KIND_UNWRITTEN)
        dims[0] = (hsize_t)1 << 24;
    for (r = 0; r < rank; r++) {
        chunk[r] = dims[r] ? (r == 0 && dims[0] > 16 ? 16 : dims[r]) : 1;
        count *= dims[r];
    }
    space = rank ? H5Screate_simple((int)rank, dims, NULL) : H5Screate(H5S_SCALAR);
    dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (rank && kind != KIND_CONTIGUOUS && kind != KIND_COMPACT)
        H5Pset_chunk(dcpl, (int)rank, chunk);
    if (rank && kind == KIND_DEFLATE)
        H5Pset_deflate(dcpl, 1);
    if (kind == KIND_COMPACT && count * H5Tget_size(type) < 32768)
        H5Pset_layout(dcpl, H5D_COMPACT);
    ds = H5Dcreate2(loc, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    if (ds >= 0 && kind != KIND_UNWRITTEN) {
        hsize_t write_count = count, start[3] = {0, 0, 0};
        hid_t file_space = H5S_ALL, mem_space = H5S_ALL;
        if (kind == KIND_PARTIAL && rank && dims[0] > chunk[0]) {
            hsize_t rows[3] = {chunk[0], rank > 1 ? dims[1] : 1, rank > 2 ? dims[2] : 1};
            write_count = count / dims[0] * chunk[0];
            file_space = H5Scopy(space);
            H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, NULL, rows, NULL);
            mem_space = H5Screate_simple((int)rank, rows, NULL);
        }
        values = calloc(write_count ? write_count : 1, H5Tget_size(type));
        take_bytes(s, values, write_count * H5Tget_size(type));
        if (write_count)
            H5Dwrite(ds, type, mem_space, file_space, H5P_DEFAULT, values);
        free(values);
        if (file_space != H5S_ALL) {
            H5Sclose(file_space);
            H5Sclose(mem_space);
        }
    }
    if (ds >= 0)
        H5Dclose(ds);
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Tclose(type);
}

/* Builds the snapshot into the file at path (closed before returning, so that
 * the newest format's checksums are final); 0 if libhdf5 refused to create it. */
static inline int hdf5_build_snapshot(const uint8_t *data, size_t size, const char *path)
{
    byte_stream s = {data, size, 0};
    unsigned flags = take(&s), records = 0, g;
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS), file, groups[4] = {-1, -1, -1, -1};
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    if (flags & 8)
        H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
    file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    if (file < 0)
        return 0;
    if (flags & 1)
        H5Gclose(H5Gcreate2(file, "Header", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (flags & 2)
        builder_mass_table(file, &s);
    if (flags & 4)
        H5Gclose(H5Gcreate2(file, "HydroScheme", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    while (s.pos < s.size && records++ < 12)
        builder_record(file, groups, &s);
    for (g = 0; g < 4; g++)
        if (groups[g] >= 0)
            H5Gclose(groups[g]);
    return H5Fclose(file) >= 0;
}

#endif
