/* rbftools, inside the JSON scene-file reader (rbft_sf_*): what its three files
 * share. Not for use outside them; the reader's API is scene_file.h.
 *   scene_file_read.c         the document, scene (source, read options), camera,
 *                             transfer functions, trajectory
 *   scene_file_read_render.c  classification, render, attribute
 *   scene_file_values.c       typed values: each getter checks a key's type and
 *                             range and names the key ("render.dt") in its error
 * Every getter leaves its output alone when the key is absent. */
#ifndef RBFT_SCENE_FILE_READER_H
#define RBFT_SCENE_FILE_READER_H

#include <stddef.h>
#include <stdint.h>

#include <cJSON.h>

#include "scene_file.h"

typedef struct rbft_sf_reader {
    rbft_error *err;
    const char *base_dir; /* relative paths in the file are relative to it (NULL: as is) */
} rbft_sf_reader;

/* The error "scene file: 'SEC.KEY' must be WHAT" (RBFT_ERR_FORMAT). */
rbft_status rbft_sf_bad_type(rbft_sf_reader *r, const char *sec, const char *key,
                             const char *what);
/* Every member of obj must be one of names[] (NULL-terminated). */
rbft_status rbft_sf_check_keys(rbft_sf_reader *r, const cJSON *obj, const char *sec,
                               const char *const *names);
const cJSON *rbft_sf_member(const cJSON *obj, const char *key); /* NULL if absent */

/* A path read from the file, resolved against r->base_dir into dst. */
rbft_status rbft_sf_take_path(rbft_sf_reader *r, const char *key, const char *s, char *dst,
                              size_t cap);
/* A colour-map list: its PATH.json entries resolved against r->base_dir. */
rbft_status rbft_sf_take_colormap(rbft_sf_reader *r, const char *key, const char *list, char *dst,
                                  size_t cap);
/* s into dst, refused if too long for it. */
rbft_status rbft_sf_copy_str(rbft_sf_reader *r, const char *sec, const char *key, const char *s,
                             char *dst, size_t cap);

/* A finite number (|x| <= FLT_MAX); *present says whether the key was there. */
rbft_status rbft_sf_get_num(rbft_sf_reader *r, const cJSON *obj, const char *sec, const char *key,
                            double *out, int *present);
/* The getters below add bit to *set when the key is present. */
rbft_status rbft_sf_get_float(rbft_sf_reader *r, const cJSON *obj, const char *sec, const char *key,
                              float *out, int bit, rbft_set *set);
/* An integer in [lo, hi]. */
rbft_status rbft_sf_get_int(rbft_sf_reader *r, const cJSON *obj, const char *sec, const char *key,
                            double lo, double hi, int *out, int bit, rbft_set *set);
/* An integer in [lo, hi] up to 2^53 as a number, or any uint64 as a decimal string. */
rbft_status rbft_sf_get_u64(rbft_sf_reader *r, const cJSON *obj, const char *sec, const char *key,
                            uint64_t lo, uint64_t hi, uint64_t *out, int bit, rbft_set *set);
/* true / false as 1 / 0. */
rbft_status rbft_sf_get_bool(rbft_sf_reader *r, const cJSON *obj, const char *sec, const char *key,
                             int *out, int bit, rbft_set *set);
/* An array of field ids (integers 0..63) as a bit mask; [] = 0 (every field). */
rbft_status rbft_sf_get_fields(rbft_sf_reader *r, const cJSON *obj, const char *sec,
                               const char *key, uint64_t *mask, int bit, rbft_set *set);
/* A string (*out NULL if absent; points into obj). */
rbft_status rbft_sf_get_str(rbft_sf_reader *r, const cJSON *obj, const char *sec, const char *key,
                            const char **out);
/* An array of exactly n numbers. */
rbft_status rbft_sf_get_vec(rbft_sf_reader *r, const cJSON *obj, const char *sec, const char *key,
                            int n, double *out, int *present);

/* The sections of scene_file_read_render.c (o is the section's value). */
rbft_status rbft_sf_read_classification(rbft_sf_reader *r, const cJSON *o, rbft_desc *d);
rbft_status rbft_sf_read_render(rbft_sf_reader *r, const cJSON *o, rbft_desc *d);
rbft_status rbft_sf_read_attribute(rbft_sf_reader *r, const cJSON *o, rbft_desc *d);

#endif
