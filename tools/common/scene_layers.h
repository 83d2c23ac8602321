/* rbftools: how rbfrender and rbfview assemble the description they render,
 * so that both show the same image of the same inputs.
 *
 * Layers, lowest first: the scene's preset (camera, transfer functions, dt,
 * background chosen for the scene; for a particle file the camera is fitted to
 * the supports), then --scene-file, then the command line (and in rbfview the
 * source switched to). The analysis features a description carries beyond
 * rbf_render_params (colour by attribute, ball colours) are made ready to render
 * by rbft_desc_analysis; rbft_desc_record_analysis writes them back for
 * --save-scene. */
#ifndef RBFT_SCENE_LAYERS_H
#define RBFT_SCENE_LAYERS_H

#include <stddef.h>
#include <stdint.h>

#include "analysis_options.h"
#include "scene_file.h"

/* One read option of particle_file.h (name without "--", arg NULL for a flag)
 * into d->read, with the set bits of the items it gives (--radius-column also
 * gives the radius mode, ...) and its column name copied into d: the command
 * line's layer, so a scene file's other read options stay. RBFT_ERR_ARGUMENT
 * with a message on an unknown option or a bad value. */
rbft_status rbft_desc_read_option(rbft_desc *d, const char *name, const char *arg,
                                  rbft_error *err);

/* d = rbft_desc_init, then layers[0..n) merged in order (NULL entries skipped). */
void rbft_desc_stack(rbft_desc *d, const rbft_desc *const *layers, int n);

/* The preset of d's source for its particles p: the generator's; for a file
 * (or any source when view is not NULL or d gives an up) the camera is the
 * library's fit (rbf_camera_fit) of the supports (sigma r around each centre,
 * d's sigma) for an image of this aspect (width / height): the named view
 * (rbf_camera_fit_view; NULL: "iso") with d's up, projection and fovy where d
 * gives them, far outliers left out (counted in *outliers, may be NULL). */
rbft_status rbft_desc_preset(const rbft_desc *d, const rbft_particles *p, const char *view,
                             double aspect, rbft_preset *out, size_t *outliers, rbft_error *err);

/* The camera-fit spec rbft_desc_preset fits a file with: the named view (NULL:
 * "iso") with d's up, projection and fovy where d gives them, at this aspect.
 * For a caller that fits collectively (rbfrender-mpi). RBFT_ERR_ARGUMENT on a
 * bad view. */
rbft_status rbft_desc_fit_spec(const rbft_desc *d, const char *view, double aspect,
                               rbf_camera_fit_spec *spec, rbft_error *err);

/* 1 if d's source is a file of atoms with elements or types (xyz, pdb, gro,
 * lammps, lammps-data, poscar, xdatcar, mmcif) rendered as a volume: its first picture
 * has balls and lighting unless d (or the command line) says otherwise. */
int rbft_desc_molecular(const rbft_desc *d);

/* rbft_desc_molecular, and d names no field mode, colour map, value column or
 * ball colours: the balls are CPK-coloured by element fields. */
int rbft_desc_wants_elements(const rbft_desc *d);

/* d's width / height, default_size for a side d does not give. */
double rbft_desc_aspect(const rbft_desc *d, int default_size);

/* out = d's source and read items on the preset's camera, transfer functions, dt
 * and background at width x height, then layers[0..n) merged on top. */
void rbft_desc_on_preset(const rbft_desc *d, const rbft_preset *preset, int width, int height,
                         const rbft_desc *const *layers, int n, rbft_desc *out);

/* Sets a (cleared first: rbft_analysis_free it after rendering) and params from
 * d's colour by attribute (through the --color-by, --color-map, --color-range
 * options) and ball colours (params->sphere_colors then points into a). The
 * options of the command line may follow; then rbft_analysis_apply. Errors name
 * the scene-file key: RBFT_ERR_ARGUMENT. */
rbft_status rbft_desc_analysis(const rbft_desc *d, uint32_t num_fields, rbft_analysis *a,
                               rbf_render_params *params, rbft_error *err);

/* Records a and params' ball colours (num_fields of them) into d. */
void rbft_desc_record_analysis(const rbft_analysis *a, const rbf_render_params *params,
                               uint32_t num_fields, rbft_desc *d);

#endif
