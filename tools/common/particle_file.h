/* rbftools: loading a particle file of any supported format into rbft_particles.
 *
 * Raw ".rbfp" files (raw_particles.h) are read here; every other format (XYZ,
 * PDB, LAMMPS dump, HDF5, NumPy .npy) through rbfvol_io's rbf_read_particles,
 * whose arrays are handed over to rbft_particles without a copy. The read
 * options are rbfvol_io's (rbf_read_options); raw files ignore them.
 * The command-line spelling of the options is shared by rbfrender and rbfbench. */
#ifndef RBFT_PARTICLE_FILE_H
#define RBFT_PARTICLE_FILE_H

#include "rbfvol_io.h"
#include "rbft_error.h"
#include "scenes.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Checks a format name: "auto" (.rbfp is raw, other extensions go to rbfvol_io),
 * "raw", or an rbfvol_io format name as rbf_format_name spells it ("xyz", "pdb",
 * "lammps", "hdf5", "npy", "gro", "lammps-data"). RBFT_ERR_ARGUMENT if unknown. */
rbft_status rbft_format_check(const char *format, rbft_error *err);

/* Reads path into *out (zeroed first, and again on error with everything freed).
 * opt may be NULL (rbfvol_io defaults); opt->format is ignored (format decides).
 * Errors: RBFT_ERR_ARGUMENT (bad format or option, a missing requested column),
 * RBFT_ERR_IO (cannot open), RBFT_ERR_FORMAT (bad contents), RBFT_ERR_MEMORY.
 * The message names the file and, for text formats, the line. More than
 * RBFT_MAX_FIELDS fields or RBFT_MAX_PARTICLES particles is RBFT_ERR_ARGUMENT. */
rbft_status rbft_load_particles(const char *path, const char *format,
                                const rbf_read_options *opt, rbft_particles *out,
                                rbft_error *err);

/* The frames of a particle file, read one at a time with the same options
 * (opt->frame is ignored). Raw .rbfp and .npy files have one frame. */
typedef struct rbft_trajectory rbft_trajectory;
/* Opens path and counts its frames (*frames >= 1). opt (may be NULL) and its
 * strings must outlive the trajectory. Errors as rbft_load_particles. */
rbft_status rbft_trajectory_open(const char *path, const char *format,
                                 const rbf_read_options *opt, rbft_trajectory **out,
                                 size_t *frames, rbft_error *err);
/* Reads frame (0-based) into *out, as rbft_load_particles. */
rbft_status rbft_trajectory_read(rbft_trajectory *t, size_t frame, rbft_particles *out,
                                 rbft_error *err);
/* NULL, or why the trajectory has fewer frames than its file began (a file
 * cut inside its last frame: rbf_trajectory_warning); for the caller to print. */
const char *rbft_trajectory_warning(const rbft_trajectory *t);
void rbft_trajectory_close(rbft_trajectory *t); /* NULL ok */

/* p's arrays as rbfvol_io's container, borrowed (nothing copied; no field
 * names): for the library functions that take rbf_particle_data
 * (rbf_phi_sample, ...). Never rbf_particle_data_free the view. */
rbf_particle_data rbft_particles_view(const rbft_particles *p);

/* Radii the renderer can use: rbfvol's representable range (rbfvol.h). */
#define RBFT_MIN_RADIUS ((float)RBF_RADIUS_MIN)
#define RBFT_MAX_RADIUS ((float)RBF_RADIUS_MAX)

/* Checks what the renderer and the transfer functions need from particles,
 * with a message that says what is wrong and which option helps: every
 * coordinate and the particles' extent in rbfvol's representable range
 * (RBF_COORD_MAX, RBF_EXTENT_MAX), every radius in [RBFT_MIN_RADIUS,
 * RBFT_MAX_RADIUS], every value finite. `source` names
 * the file or scene in the message. RBFT_ERR_ARGUMENT on a bad particle. */
rbft_status rbft_particles_check(const rbft_particles *p, const char *source, rbft_error *err);
/* kappa * sum |k_i| <= RBF_FIELD_MAX (rbfvol.h), before a colour range is
 * sampled from the field: otherwise a message naming kappa and the values. */
rbft_status rbft_particles_check_kappa(const rbft_particles *p, float kappa, const char *source,
                                       rbft_error *err);

/* Command-line read options, "--radius-mode" etc. given without the dashes:
 * returns 1 if name takes a value, 0 if it takes none, -1 if it is not one. */
int rbft_read_option_arity(const char *name);
/* Applies one read option to *opt (arg NULL for a flag). RBFT_ERR_ARGUMENT with a
 * message naming the option for a bad value. arg must outlive opt (names are kept). */
rbft_status rbft_read_option_apply(rbf_read_options *opt, const char *name, const char *arg,
                                   rbft_error *err);
/* Names of the read modes, as on the command line and in scene files
 * ("covalent", "column", "element", ...); *_from_name returns 0 if unknown. */
const char *rbft_radius_mode_name(rbf_radius_mode m);
const char *rbft_value_mode_name(rbf_value_mode m);
const char *rbft_field_mode_name(rbf_field_mode m);
int rbft_radius_mode_from_name(const char *s, rbf_radius_mode *out);
int rbft_value_mode_from_name(const char *s, rbf_value_mode *out);
int rbft_field_mode_from_name(const char *s, rbf_field_mode *out);

/* The lines of --help that describe the read options (and --format). */
const char *rbft_read_options_help(void);

#ifdef __cplusplus
}
#endif
#endif
