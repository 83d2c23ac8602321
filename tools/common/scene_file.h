/* rbftools: a render description (scene source, camera, transfer functions,
 * render parameters, output) and its JSON scene file (schema: docs/tools.md).
 *
 * Every item carries a "set" bit, so descriptions layer: rbfrender starts from
 * the scene's preset, then merges the scene file, then the command line. The
 * reader sets the bits of the keys present; the writer writes every item, so
 * a written file repeats a render exactly. Unknown keys and wrong types are
 * errors whose message names the key (e.g. "render.dt"). */
#ifndef RBFT_SCENE_FILE_H
#define RBFT_SCENE_FILE_H

#include <stdint.h>

#include "rbfvol.h"
#include "rbfvol_io.h"
#include "desc_set.h"
#include "rbft_error.h"
#include "scenes.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RBFT_PATH_LEN 4096
#define RBFT_SCENE_FILE_VERSION 1

/* Set items, one per item of the description (the set: desc_set.h). The
 * numbers are internal (never written to a file): add new items before
 * RBFT_SET_COUNT. */
enum rbft_set_item {
    RBFT_SET_SOURCE = 0, /* generator or file (whichever `source` says) */
    RBFT_SET_N = 1,
    RBFT_SET_SEED = 2,
    RBFT_SET_FORMAT = 3,
    RBFT_SET_BVH_QUALITY = 4,
    RBFT_SET_LEAF_SIZE = 5,
    RBFT_SET_PROJECTION = 6,
    RBFT_SET_EYE = 7,
    RBFT_SET_LOOK_AT = 8,
    RBFT_SET_UP = 9,
    RBFT_SET_FOVY = 10,
    RBFT_SET_ORTHO_HEIGHT = 11,
    RBFT_SET_TFNS = 12,
    RBFT_SET_DT = 13,
    RBFT_SET_SIGMA = 14,
    RBFT_SET_KAPPA = 15,
    RBFT_SET_OPACITY = 16,
    RBFT_SET_ALPHA_EXT = 17,
    RBFT_SET_BUFFER_LEN = 18,
    RBFT_SET_TILE = 19,
    RBFT_SET_THREADS = 20,
    RBFT_SET_ISA = 21,
    RBFT_SET_EXP = 22,
    RBFT_SET_WIDTH = 23,
    RBFT_SET_HEIGHT = 24,
    RBFT_SET_BACKGROUND = 25,
    RBFT_SET_REFERENCE = 26,
    RBFT_SET_OUTPUT = 27,
    RBFT_SET_RADIUS_MODE = 28,
    RBFT_SET_RADIUS = 29,
    RBFT_SET_RADIUS_SCALE = 30,
    RBFT_SET_RADIUS_COLUMN = 31,
    RBFT_SET_VALUE_MODE = 32,
    RBFT_SET_VALUE_COLUMN = 33,
    RBFT_SET_FIELD_MODE = 34,
    RBFT_SET_FRAME = 35,
    RBFT_SET_PART_TYPE = 36,
    RBFT_SET_UNKNOWN_OK = 37,
    RBFT_SET_COLORMAP = 38,
    RBFT_SET_RANGE = 39,
    RBFT_SET_LOG = 40,
    RBFT_SET_LEGEND = 41,
    RBFT_SET_KERNEL = 42, /* render.kernel */
    RBFT_SET_TARGET_ERROR = 43, /* render.target_error */
    RBFT_SET_LIGHTING = 44,
    RBFT_SET_LIGHT_DIR = 45,
    RBFT_SET_AMBIENT = 46,
    RBFT_SET_DIFFUSE = 47,
    RBFT_SET_SPECULAR = 48,
    RBFT_SET_SHININESS = 49,
    RBFT_SET_VISIBLE_FIELDS = 50,
    RBFT_SET_SPHERE_SCALE = 51,
    RBFT_SET_SPHERE_FIELDS = 52,
    RBFT_SET_SPHERE_COLORS = 53,
    RBFT_SET_COLOR_BY = 54, /* attribute.source */
    RBFT_SET_COLOR_MAP = 55, /* attribute.colormap */
    RBFT_SET_COLOR_RANGE = 56, /* attribute.range (absent: min:max) */
    RBFT_SET_MODE = 57, /* render.mode */
    RBFT_SET_PROJECTION_SCALE = 58, /* render.projection_scale */
    RBFT_SET_TRAJECTORY = 59, /* trajectory.first, last: every frame */
    RBFT_SET_MP4 = 60, /* trajectory.mp4 */
    RBFT_SET_FIELD_RANGES = 61, /* classification.field_ranges */
    RBFT_SET_NPY = 62, /* scene.read.npy_values, npy_radii, npy_fields */
    RBFT_SET_FPS = 63, /* trajectory.fps */
    /* render.adaptive_steps, render.amplitude_tolerance */
    RBFT_SET_ADAPTIVE_STEPS = 64,
    RBFT_SET_AMPLITUDE_TOLERANCE = 65,
    RBFT_SET_SELECT = 66, /* scene.read.select */
    RBFT_SET_KEEP_VIRTUAL = 67, /* scene.read.keep_virtual_sites */
    RBFT_SET_TOPOLOGY = 68, /* scene.read.topology */
    RBFT_SET_WRAP = 69, /* scene.read.wrap */
    RBFT_SET_REPLICATE = 70, /* scene.read.replicate */
    RBFT_SET_COLOR_SCALE = 71, /* attribute.scale */
    RBFT_SET_COLOR_LINTHRESH = 72, /* attribute.linthresh */
    RBFT_SET_COUNT
};
/* the set must hold every item (a negative array size stops the build otherwise) */
typedef char rbft_set_holds_every_item[RBFT_SET_COUNT <= 64 * RBFT_SET_WORDS ? 1 : -1];
/* The read options (scene.read) and classification inputs of a file source. */
#define RBFT_SET_READ_ALL                                                               \
    RBFT_SET_OF(RBFT_SET_RADIUS_MODE, RBFT_SET_RADIUS, RBFT_SET_RADIUS_SCALE,               \
                RBFT_SET_RADIUS_COLUMN, RBFT_SET_VALUE_MODE, RBFT_SET_VALUE_COLUMN,         \
                RBFT_SET_FIELD_MODE, RBFT_SET_FRAME, RBFT_SET_PART_TYPE, RBFT_SET_UNKNOWN_OK,  \
                RBFT_SET_SELECT, RBFT_SET_KEEP_VIRTUAL, RBFT_SET_TOPOLOGY, RBFT_SET_WRAP,       \
                RBFT_SET_REPLICATE)

typedef enum rbft_source { RBFT_SOURCE_GENERATOR = 0, RBFT_SOURCE_FILE } rbft_source;

typedef struct rbft_desc {
    rbft_set set;                 /* the RBFT_SET_* items given (desc_set.h) */
    /* scene source */
    rbft_source source;
    rbft_scene_kind generator;    /* source = generator */
    uint64_t n, seed;
    char file[RBFT_PATH_LEN];     /* source = file */
    char format[32];              /* "auto" (.rbfp = raw, else rbfvol_io), "raw", ... */
    rbf_bvh_quality bvh_quality;  /* applied only if its set bit is on */
    int leaf_size;                /* applied only if its set bit is on */
    /* how a file is read: rbfvol_io options; the column pointers are not used
     * (rbft_desc_read_options points them at the buffers below) */
    rbf_read_options read;
    char radius_column[256], value_column[256];
    char npy_values[RBFT_PATH_LEN], npy_radii[RBFT_PATH_LEN], npy_fields[RBFT_PATH_LEN];
    char select[1024];            /* the selection (docs/selections.md), "" = every atom */
    char topology[RBFT_PATH_LEN]; /* a PSF/PRMTOP naming the file's atoms, "" = none */
    /* view and classification */
    rbf_camera camera;
    rbft_tfns tfns;
    char colormap[RBFT_PATH_LEN]; /* --colormap list the tfns were made from ("" = preset) */
    float range[2];               /* value range of the colour maps */
    float field_ranges[RBFT_MAX_FIELDS][2]; /* field f's own range (auto ranges per field) */
    int num_field_ranges;         /* 0: every field uses range */
    int log_scale;                /* 1: colour maps spaced logarithmically over range */
    int legend;                   /* 1: a colour bar with the range in the image */
    int scale_bar, axes;          /* 1: a scale bar / axes triad (overlay_*.h; not saved) */
    int cell;                     /* 1: the file's periodic cell drawn (overlay_cell.h; not saved) */
    /* rendering */
    rbf_render_params params;     /* width, height, dt, ..., background, isa, exp_mode */
    int reference;                /* 1: rbf_render_reference */
    int projection_mode;          /* 1: render.mode "projection" (column density) */
    int projection_linear;        /* 1: render.projection_scale "linear" (else log) */
    /* analysis features beyond params (lighting, visible_fields, sphere_scale and
     * sphere_fields are in params; its two pointers are not used here) */
    float sphere_colors[RBFT_MAX_FIELDS][3]; /* with RBFT_SET_SPHERE_COLORS */
    int num_sphere_colors;
    char color_by[64];            /* attribute source: "" off; x, y, z, value, radius, ... */
    char color_map[RBFT_PATH_LEN]; /* its colour map ("" = viridis) */
    float color_range[2];         /* with RBFT_SET_COLOR_RANGE; else the source's min:max */
    int color_scale;              /* rbft_scale (attribute_scale.h), RBFT_SET_COLOR_SCALE */
    float color_linthresh;        /* symlog's threshold, with RBFT_SET_COLOR_LINTHRESH */
    char output[RBFT_PATH_LEN];   /* "" = no image */
    /* a trajectory (--all-frames): frames frame_first .. frame_last (UINT32_MAX: to the
     * end) to numbered images, and the MP4 made of them ("" = none) at fps */
    int all_frames;
    uint32_t frame_first, frame_last;
    char mp4[RBFT_PATH_LEN];
    int fps;
} rbft_desc;

/* rbfvol_io options for reading d's file (pointers into d: valid while d is). */
rbf_read_options rbft_desc_read_options(const rbft_desc *d);

/* Defaults: clustered, n 200000, seed 1, format "auto", rbf_camera_default(),
 * rbf_render_params_default(), no transfer functions, set = 0. */
void rbft_desc_init(rbft_desc *d);
/* Copies into dst every item whose bit is set in src; dst->set |= src->set. */
void rbft_desc_merge(rbft_desc *dst, const rbft_desc *src);

/* Parses JSON text / a file into d: only the keys present change (and get
 * their set bit). d must be initialised. On error d may be partly updated.
 * rbft_desc_read resolves the relative paths of the file (scene.file, output,
 * colour-map files) against the scene file's directory. */
rbft_status rbft_desc_parse(const char *json, rbft_desc *d, rbft_error *err);
rbft_status rbft_desc_read(const char *path, rbft_desc *d, rbft_error *err);

/* Writes every item of d as JSON (malloc'ed text; free with free()), or to a
 * file. bvh_quality / leaf_size are written only when set; the read options
 * only for a file source. rbft_desc_write stores paths relative to the
 * directory of the scene file, so moving both keeps them valid. */
rbft_status rbft_desc_to_json(const rbft_desc *d, char **json, rbft_error *err);
rbft_status rbft_desc_write(const char *path, const rbft_desc *d, rbft_error *err);

/* Names used in the schema. */
const char *rbft_bvh_quality_name(rbf_bvh_quality q); /* "low" "medium" "high" */
const char *rbft_exp_mode_name(rbf_exp_mode m);       /* "accurate" "fast" */
const char *rbft_projection_name(rbf_projection p);   /* "perspective" "orthographic" */
rbft_status rbft_bvh_quality_from_name(const char *s, rbf_bvh_quality *out, rbft_error *err);
rbft_status rbft_exp_mode_from_name(const char *s, rbf_exp_mode *out, rbft_error *err);
rbft_status rbft_projection_from_name(const char *s, rbf_projection *out, rbft_error *err);

#ifdef __cplusplus
}
#endif
#endif
