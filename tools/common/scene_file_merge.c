/* Layering (scene_file.h): one description's set items over another's. */
#include "scene_file.h"

#include <string.h>

void rbft_desc_merge(rbft_desc *dst, const rbft_desc *src)
{
    const rbft_set s = src->set;
    int a;
#define HAS(item) rbft_set_has(s, item)
    if (HAS(RBFT_SET_SOURCE)) {
        dst->source = src->source;
        dst->generator = src->generator;
        memcpy(dst->file, src->file, sizeof dst->file);
    }
    if (HAS(RBFT_SET_N)) dst->n = src->n;
    if (HAS(RBFT_SET_SEED)) dst->seed = src->seed;
    if (HAS(RBFT_SET_FORMAT)) memcpy(dst->format, src->format, sizeof dst->format);
    if (HAS(RBFT_SET_BVH_QUALITY)) dst->bvh_quality = src->bvh_quality;
    if (HAS(RBFT_SET_LEAF_SIZE)) dst->leaf_size = src->leaf_size;
    if (HAS(RBFT_SET_PROJECTION)) dst->camera.projection = src->camera.projection;
    for (a = 0; a < 3; ++a) {
        if (HAS(RBFT_SET_EYE)) dst->camera.eye[a] = src->camera.eye[a];
        if (HAS(RBFT_SET_LOOK_AT)) dst->camera.look_at[a] = src->camera.look_at[a];
        if (HAS(RBFT_SET_UP)) dst->camera.up[a] = src->camera.up[a];
    }
    if (HAS(RBFT_SET_FOVY)) dst->camera.fovy_degrees = src->camera.fovy_degrees;
    if (HAS(RBFT_SET_ORTHO_HEIGHT)) dst->camera.height = src->camera.height;
    if (HAS(RBFT_SET_TFNS)) dst->tfns = src->tfns;
    if (HAS(RBFT_SET_DT)) dst->params.dt = src->params.dt;
    if (HAS(RBFT_SET_SIGMA)) dst->params.sigma = src->params.sigma;
    if (HAS(RBFT_SET_KAPPA)) dst->params.kappa = src->params.kappa;
    if (HAS(RBFT_SET_OPACITY)) dst->params.opacity_scale = src->params.opacity_scale;
    if (HAS(RBFT_SET_ALPHA_EXT)) dst->params.alpha_ext = src->params.alpha_ext;
    if (HAS(RBFT_SET_BUFFER_LEN)) dst->params.buffer_len = src->params.buffer_len;
    if (HAS(RBFT_SET_TILE)) dst->params.tile_size = src->params.tile_size;
    if (HAS(RBFT_SET_THREADS)) dst->params.threads = src->params.threads;
    if (HAS(RBFT_SET_ISA)) dst->params.isa = src->params.isa;
    if (HAS(RBFT_SET_EXP)) dst->params.exp_mode = src->params.exp_mode;
    if (HAS(RBFT_SET_KERNEL)) dst->params.kernel = src->params.kernel;
    if (HAS(RBFT_SET_TARGET_ERROR)) dst->params.target_error = src->params.target_error;
    if (HAS(RBFT_SET_ADAPTIVE_STEPS))
        dst->params.adaptive_steps = src->params.adaptive_steps;
    if (HAS(RBFT_SET_AMPLITUDE_TOLERANCE))
        dst->params.amplitude_tolerance = src->params.amplitude_tolerance;
    if (HAS(RBFT_SET_WIDTH)) dst->params.width = src->params.width;
    if (HAS(RBFT_SET_HEIGHT)) dst->params.height = src->params.height;
    if (HAS(RBFT_SET_BACKGROUND))
        memcpy(dst->params.background, src->params.background, sizeof dst->params.background);
    if (HAS(RBFT_SET_REFERENCE)) dst->reference = src->reference;
    if (HAS(RBFT_SET_OUTPUT)) memcpy(dst->output, src->output, sizeof dst->output);
    if (HAS(RBFT_SET_RADIUS_MODE)) dst->read.radius_mode = src->read.radius_mode;
    if (HAS(RBFT_SET_RADIUS)) dst->read.radius = src->read.radius;
    if (HAS(RBFT_SET_RADIUS_SCALE)) dst->read.radius_scale = src->read.radius_scale;
    if (HAS(RBFT_SET_RADIUS_COLUMN))
        memcpy(dst->radius_column, src->radius_column, sizeof dst->radius_column);
    if (HAS(RBFT_SET_VALUE_MODE)) dst->read.value_mode = src->read.value_mode;
    if (HAS(RBFT_SET_VALUE_COLUMN))
        memcpy(dst->value_column, src->value_column, sizeof dst->value_column);
    if (HAS(RBFT_SET_FIELD_MODE)) dst->read.field_mode = src->read.field_mode;
    if (HAS(RBFT_SET_FRAME)) dst->read.frame = src->read.frame;
    if (HAS(RBFT_SET_PART_TYPE)) dst->read.hdf5_part_type = src->read.hdf5_part_type;
    if (HAS(RBFT_SET_UNKNOWN_OK)) dst->read.unknown_element_ok = src->read.unknown_element_ok;
    if (HAS(RBFT_SET_SELECT)) memcpy(dst->select, src->select, sizeof dst->select);
    if (HAS(RBFT_SET_TOPOLOGY)) memcpy(dst->topology, src->topology, sizeof dst->topology);
    if (HAS(RBFT_SET_KEEP_VIRTUAL))
        dst->read.keep_virtual_sites = src->read.keep_virtual_sites;
    if (HAS(RBFT_SET_WRAP)) dst->read.wrap = src->read.wrap;
    if (HAS(RBFT_SET_REPLICATE))
        memcpy(dst->read.replicate, src->read.replicate, sizeof dst->read.replicate);
    if (HAS(RBFT_SET_NPY)) { /* .npy side files beside .npy positions */
        memcpy(dst->npy_values, src->npy_values, sizeof dst->npy_values);
        memcpy(dst->npy_radii, src->npy_radii, sizeof dst->npy_radii);
        memcpy(dst->npy_fields, src->npy_fields, sizeof dst->npy_fields);
    }
    if (HAS(RBFT_SET_TRAJECTORY)) {
        dst->all_frames = src->all_frames;
        dst->frame_first = src->frame_first;
        dst->frame_last = src->frame_last;
    }
    if (HAS(RBFT_SET_MP4)) memcpy(dst->mp4, src->mp4, sizeof dst->mp4);
    if (HAS(RBFT_SET_FPS)) dst->fps = src->fps;
    if (HAS(RBFT_SET_COLORMAP)) memcpy(dst->colormap, src->colormap, sizeof dst->colormap);
    if (HAS(RBFT_SET_RANGE)) memcpy(dst->range, src->range, sizeof dst->range);
    if (HAS(RBFT_SET_FIELD_RANGES)) {
        memcpy(dst->field_ranges, src->field_ranges, sizeof dst->field_ranges);
        dst->num_field_ranges = src->num_field_ranges;
    }
    if (HAS(RBFT_SET_LOG)) dst->log_scale = src->log_scale;
    if (HAS(RBFT_SET_LEGEND)) dst->legend = src->legend;
    /* the overlays are on only when asked (never saved, so no set bit) */
    dst->scale_bar |= src->scale_bar;
    dst->cell |= src->cell;
    dst->axes |= src->axes;
    if (HAS(RBFT_SET_LIGHTING)) dst->params.lighting = src->params.lighting;
    if (HAS(RBFT_SET_LIGHT_DIR))
        memcpy(dst->params.light_dir, src->params.light_dir, sizeof dst->params.light_dir);
    if (HAS(RBFT_SET_AMBIENT)) dst->params.ambient = src->params.ambient;
    if (HAS(RBFT_SET_DIFFUSE)) dst->params.diffuse = src->params.diffuse;
    if (HAS(RBFT_SET_SPECULAR)) dst->params.specular = src->params.specular;
    if (HAS(RBFT_SET_SHININESS)) dst->params.shininess = src->params.shininess;
    if (HAS(RBFT_SET_VISIBLE_FIELDS)) dst->params.visible_fields = src->params.visible_fields;
    if (HAS(RBFT_SET_SPHERE_SCALE)) dst->params.sphere_scale = src->params.sphere_scale;
    if (HAS(RBFT_SET_SPHERE_FIELDS)) dst->params.sphere_fields = src->params.sphere_fields;
    if (HAS(RBFT_SET_SPHERE_COLORS)) {
        memcpy(dst->sphere_colors, src->sphere_colors, sizeof dst->sphere_colors);
        dst->num_sphere_colors = src->num_sphere_colors;
    }
    if (HAS(RBFT_SET_COLOR_BY)) memcpy(dst->color_by, src->color_by, sizeof dst->color_by);
    if (HAS(RBFT_SET_COLOR_MAP)) memcpy(dst->color_map, src->color_map, sizeof dst->color_map);
    if (HAS(RBFT_SET_COLOR_RANGE))
        memcpy(dst->color_range, src->color_range, sizeof dst->color_range);
    if (HAS(RBFT_SET_COLOR_SCALE)) dst->color_scale = src->color_scale;
    if (HAS(RBFT_SET_COLOR_LINTHRESH)) dst->color_linthresh = src->color_linthresh;
    if (HAS(RBFT_SET_MODE)) dst->projection_mode = src->projection_mode;
    if (HAS(RBFT_SET_PROJECTION_SCALE)) dst->projection_linear = src->projection_linear;
#undef HAS
    dst->set = rbft_set_union(dst->set, s);
}
