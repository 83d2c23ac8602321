/* Multi-file GADGET/SWIFT snapshots: STEM.0.hdf5 ... STEM.(N-1).hdf5, N the
 * Header attribute NumFilesPerSnapshot. Any piece, or STEM itself, reads all N
 * pieces in order and concatenates them. A piece whose NumPart_ThisFile for the
 * part type is 0 is skipped (writers often leave its PartType group out); every
 * other piece must hold what its header says, and the sum what NumPart_Total
 * (plus NumPart_Total_HighWord times 2^32) says. A missing piece is refused by
 * name: half a snapshot would look like a whole one. A file without the
 * attribute, or with 1, is read alone (read_hdf5.c). */
#include "io_internal.h"

#include <hdf5.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define H5_MAX_TYPES 64 /* entries of a NumPart array read */

typedef struct h5_header {
    long long files;                   /* NumFilesPerSnapshot, 0 when absent */
    unsigned long long this_file;      /* NumPart_ThisFile[type] */
    unsigned long long total;          /* NumPart_Total[type] + HighWord[type] << 32 */
    int has_this, has_total;
} h5_header;

static int is_file(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISREG(sb.st_mode);
}

/* Entry `index` of the numeric Header attribute `name` into *v; 0 if absent
 * (or too short, or not numeric). */
static int header_entry(hid_t file, const char *name, int index, long long *v)
{
    long long vals[H5_MAX_TYPES];
    hid_t attr, space, type;
    hssize_t len;
    H5T_class_t cls;
    int ok;
    if (H5Aexists_by_name(file, "Header", name, H5P_DEFAULT) <= 0)
        return 0;
    if ((attr = H5Aopen_by_name(file, "Header", name, H5P_DEFAULT, H5P_DEFAULT)) < 0)
        return 0;
    space = H5Aget_space(attr);
    len = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
    if (space >= 0)
        H5Sclose(space);
    type = H5Aget_type(attr);
    cls = type >= 0 ? H5Tget_class(type) : H5T_NO_CLASS;
    if (type >= 0)
        H5Tclose(type);
    ok = (cls == H5T_INTEGER || cls == H5T_FLOAT) && len > index && len <= H5_MAX_TYPES &&
         H5Aread(attr, H5T_NATIVE_LLONG, vals) >= 0;
    H5Aclose(attr);
    if (ok)
        *v = vals[index];
    return ok;
}

/* The Header counts of path for part type `type`; RBF_IO_ERR_FORMAT if it is no
 * HDF5 file HDF5 can open (the single-file reader words that the same way). */
static rbf_status read_header(const char *path, int type, h5_header *h, rbf_io_error *err)
{
    long long v = 0, high = 0;
    hid_t file = -1, fapl;
    memset(h, 0, sizeof *h);
    if (H5Fis_hdf5(path) > 0) { /* strong close, as read_hdf5.c: nothing stays open */
        fapl = H5Pcreate(H5P_FILE_ACCESS);
        H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG);
        file = H5Fopen(path, H5F_ACC_RDONLY, fapl);
        H5Pclose(fapl);
    }
    if (file < 0)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "%s: not an HDF5 file HDF5 can open", path);
    if (H5Lexists(file, "Header", H5P_DEFAULT) > 0) {
        if (header_entry(file, "NumFilesPerSnapshot", 0, &v))
            h->files = v;
        if ((h->has_this = header_entry(file, "NumPart_ThisFile", type, &v)) != 0)
            h->this_file = (unsigned long long)(v < 0 ? 0 : v);
        if ((h->has_total = header_entry(file, "NumPart_Total", type, &v)) != 0) {
            if (!header_entry(file, "NumPart_Total_HighWord", type, &high))
                high = 0;
            h->total = (unsigned long long)(v < 0 ? 0 : v) +
                       ((unsigned long long)(high < 0 ? 0 : high) << 32);
        }
    }
    H5Fclose(file);
    return RBF_OK;
}

/* STEM and extension of a piece's name STEM.K.EXT (K digits, EXT h5 hdf5 hdf);
 * 0 if the name is not one. */
static int piece_name_parts(const char *path, size_t *stem_len, const char **ext)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/'), *k;
    if (!dot || (slash && dot < slash) ||
        !(io_streq_nocase(dot + 1, "hdf5") || io_streq_nocase(dot + 1, "h5") ||
          io_streq_nocase(dot + 1, "hdf")))
        return 0;
    for (k = dot; k > path && k[-1] >= '0' && k[-1] <= '9'; k--)
        ;
    if (k == dot || k == path || k[-1] != '.')
        return 0;
    *stem_len = (size_t)(k - 1 - path);
    *ext = dot + 1;
    return 1;
}

int io_hdf5_first_piece(const char *path, char *first, size_t size)
{
    static const char *const ext[2] = {"hdf5", "h5"};
    int i;
    if (!path || is_file(path))
        return 0;
    for (i = 0; i < 2; i++)
        if ((size_t)snprintf(first, size, "%s.0.%s", path, ext[i]) < size && is_file(first))
            return 1;
    return 0;
}

/* Appends n floats of src (or n copies of c when src is NULL) to *dst, which
 * holds `have` entries (or none, all equal to dst_c, when *dst is NULL); keeps
 * one constant while both sides are the same constant. */
static rbf_status append_floats(float **dst, float *dst_c, size_t have, const float *src,
                                float c, size_t n)
{
    size_t i;
    float *grown;
    if (!*dst && !src && *dst_c == c)
        return RBF_OK;
    if (!(grown = (float *)realloc(*dst, (have + n) * sizeof *grown)))
        return RBF_ERR_OUT_OF_MEMORY;
    if (!*dst)
        for (i = 0; i < have; i++)
            grown[i] = *dst_c;
    for (i = 0; i < n; i++)
        grown[have + i] = src ? src[i] : c;
    *dst = grown;
    return RBF_OK;
}

/* Moves piece p onto the end of all (p is freed). */
static rbf_status append(rbf_particle_data *all, rbf_particle_data *p, rbf_io_error *err)
{
    rbf_status st = RBF_OK;
    if (all->n == 0) {
        *all = *p;
        memset(p, 0, sizeof *p);
        return RBF_OK;
    }
    if (p->xyz) {
        float *g = (float *)realloc(all->xyz, 3 * (all->n + p->n) * sizeof *g);
        if (g) {
            memcpy(g + 3 * all->n, p->xyz, 3 * p->n * sizeof *g);
            all->xyz = g;
        } else {
            st = RBF_ERR_OUT_OF_MEMORY;
        }
    } else {
        double *g = (double *)realloc(all->xyz64, 3 * (all->n + p->n) * sizeof *g);
        if (g) {
            memcpy(g + 3 * all->n, p->xyz64, 3 * p->n * sizeof *g);
            all->xyz64 = g;
        } else {
            st = RBF_ERR_OUT_OF_MEMORY;
        }
    }
    if (st == RBF_OK)
        st = append_floats(&all->radius, &all->const_radius, all->n, p->radius,
                           p->const_radius, p->n);
    if (st == RBF_OK)
        st = append_floats(&all->value, &all->const_value, all->n, p->value, p->const_value,
                           p->n);
    if (st == RBF_OK && all->attribute) {
        float zero = 0.0f; /* every piece has the attribute: read with the same options */
        st = append_floats(&all->attribute, &zero, all->n, p->attribute, 0.0f, p->n);
    }
    if (st == RBF_OK)
        all->n += p->n;
    rbf_particle_data_free(p);
    return st == RBF_OK ? RBF_OK : io_fail(err, st, 0, "out of memory joining the pieces");
}

/* Piece k of the snapshot `path` names (STEM.K.EXT) into name. */
static void piece_path(const char *path, size_t stem_len, const char *ext, long long k,
                       char *name, size_t size)
{
    snprintf(name, size, "%.*s.%lld.%s", (int)stem_len, path, k, ext);
}

static rbf_status read_piece(const char *name, long long k, long long files,
                             const rbf_read_options *opt, rbf_particle_data *all,
                             unsigned long long *sum, rbf_io_error *err)
{
    rbf_particle_data p;
    h5_header h;
    rbf_status st;
    if (!is_file(name))
        return io_fail(err, RBF_IO_ERR_OPEN, 0, "missing piece %s of a snapshot in %lld files "
                       "(Header NumFilesPerSnapshot): every piece is needed", name, files);
    if ((st = read_header(name, opt->hdf5_part_type, &h, err)) != RBF_OK)
        return st;
    if (h.files != files)
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "piece %s says NumFilesPerSnapshot %lld, "
                       "piece 0 said %lld: pieces of different snapshots?", name, h.files, files);
    if (h.has_this && h.this_file == 0)
        return RBF_OK; /* no particles of this type here */
    memset(&p, 0, sizeof p);
    if ((st = io_read_hdf5_file(name, opt, &p, err)) != RBF_OK) {
        char why[sizeof err->message];
        memcpy(why, err->message, sizeof why);
        return io_fail(err, st, err->line, "piece %lld (%s): %.180s", k, name, why);
    }
    if (h.has_this && p.n != h.this_file) {
        rbf_particle_data_free(&p);
        return io_fail(err, RBF_ERR_SIZE_MISMATCH, 0, "piece %s holds %llu particles of part "
                       "type %d, its Header NumPart_ThisFile says %llu", name,
                       (unsigned long long)p.n, opt->hdf5_part_type, h.this_file);
    }
    *sum += p.n;
    if (*sum > opt->max_particles) {
        rbf_particle_data_free(&p);
        return io_fail(err, RBF_IO_ERR_TOO_LARGE, 0, "%llu particles in the first %lld pieces "
                       "exceed max_particles", *sum, k + 1);
    }
    return append(all, &p, err);
}

static rbf_status read_pieces(const char *path, const rbf_read_options *opt, long long files,
                              rbf_particle_data *out, rbf_io_error *err)
{
    size_t stem_len;
    const char *ext;
    char name[4096];
    unsigned long long sum = 0;
    h5_header first;
    rbf_status st = RBF_OK;
    long long k;
    memset(&first, 0, sizeof first);
    if (!piece_name_parts(path, &stem_len, &ext))
        return io_fail(err, RBF_IO_ERR_FORMAT, 0, "the Header says the snapshot is in %lld "
                       "files (NumFilesPerSnapshot), but this name is not STEM.K.hdf5, so the "
                       "others cannot be found: give the pieces their written names", files);
    piece_path(path, stem_len, ext, 0, name, sizeof name);
    if (is_file(name) && (st = read_header(name, opt->hdf5_part_type, &first, err)) != RBF_OK)
        return st;
    for (k = 0; k < files && st == RBF_OK; k++) {
        piece_path(path, stem_len, ext, k, name, sizeof name);
        st = read_piece(name, k, files, opt, out, &sum, err);
    }
    if (st == RBF_OK && sum == 0)
        st = io_fail(err, RBF_ERR_NO_PARTICLES, 0, "no particles of part type %d in any of "
                     "the %lld pieces", opt->hdf5_part_type, files);
    if (st == RBF_OK && first.has_total && first.total != sum)
        st = io_fail(err, RBF_ERR_SIZE_MISMATCH, 0, "the %lld pieces hold %llu particles of "
                     "part type %d, the Header's NumPart_Total says %llu", files, sum,
                     opt->hdf5_part_type, first.total);
    if (st != RBF_OK)
        rbf_particle_data_free(out);
    return st;
}

long long io_hdf5_pieces(const char *path, int part_type)
{
    H5E_auto2_t print;
    void *print_data;
    h5_header h;
    rbf_io_error ignored;
    rbf_status st;
    H5Eget_auto2(H5E_DEFAULT, &print, &print_data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    st = read_header(path, part_type, &h, &ignored);
    H5Eset_auto2(H5E_DEFAULT, print, print_data);
    return st == RBF_OK && h.files > 1 ? h.files : 1;
}

rbf_status io_read_hdf5(const char *path, const rbf_read_options *opt, rbf_particle_data *out,
                        rbf_io_error *err)
{
    H5E_auto2_t print;
    void *print_data;
    h5_header h;
    rbf_status st;
    if ((st = io_check_regular(path, err)) != RBF_OK)
        return st;
    /* HDF5's own error printing off while the headers are looked at */
    H5Eget_auto2(H5E_DEFAULT, &print, &print_data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    st = read_header(path, opt->hdf5_part_type, &h, err);
    H5Eset_auto2(H5E_DEFAULT, print, print_data);
    if (st != RBF_OK || h.files <= 1) /* one file (its reader words any failure) */
        return io_read_hdf5_file(path, opt, out, err);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    st = read_pieces(path, opt, h.files, out, err);
    H5Eset_auto2(H5E_DEFAULT, print, print_data);
    return st;
}
