/* rbfvol_io: particle file readers and colour maps for rbfvol (C99).
 *
 * Formats (docs/formats.md says exactly what is read): XYZ / extended XYZ,
 * PDB, PDBx/mmCIF, LAMMPS text dump and data file, HDF5 snapshots (GADGET, SWIFT, AREPO), NumPy
 * .npy, GROMACS .gro, TRR and XTC, CHARMM/NAMD DCD, VASP POSCAR/CONTCAR/XDATCAR.
 * A reader fills an rbf_particle_data container; rbf_particle_data_apply hands
 * it to a scene. Every function validates its arguments, returns RBF_OK or an
 * error, and on error leaves *out empty (everything freed) and fills *err with
 * the file, the line or record, and what is wrong, so the user can fix the file.
 * A failure also sets rbf_last_error() (rbfvol.h) to the same words, after the
 * code's name: "RBF_IO_ERR_PARSE: atoms.xyz:3: ..." (err may be NULL then). */
#ifndef RBFVOL_IO_H
#define RBFVOL_IO_H

#include "rbfvol.h"

#include <stdio.h> /* FILE, for rbf_io_open_regular */

#if defined(__GNUC__) /* exported from the shared library, as in rbfvol.h */
#pragma GCC visibility push(default)
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* The readers' status codes (RBF_IO_ERR_OPEN ... RBF_IO_ERR_SELECTION, 64..72) are
 * members of rbf_status in rbfvol.h, named by rbf_status_name. Readers also return
 * RBF_ERR_NULL_ARGUMENT, RBF_ERR_BAD_PARAMETER (options), RBF_ERR_OUT_OF_MEMORY,
 * RBF_ERR_NONFINITE_POSITION, RBF_ERR_NONFINITE_VALUE, RBF_ERR_BAD_RADIUS and
 * RBF_ERR_NO_PARTICLES (a file or frame with no particles). */
#define RBF_IO_STATUS_END 73 /* one past the readers' codes */

/* Where and why reading failed. line: 1-based text line, or for binary files the
 * 1-based record (particle row); 0 when the problem is not tied to one. */
typedef struct rbf_io_error {
    rbf_status status;
    unsigned long long line;
    char file[256];
    char message[256];
} rbf_io_error;

/* "file:line: message" (or "file: message") into buf; returns buf. */
const char *rbf_io_error_format(const rbf_io_error *err, char *buf, size_t size);
/* The same as rbf_status_name(status), kept for programs written before the
 * readers' codes joined rbf_status. */
const char *rbf_io_status_name(int status);
/* Opens path for reading ("rb") if it is a regular file, the one open of every
 * file rbfvol reads. A FIFO, device, socket or directory is refused without
 * blocking (opened with O_NONBLOCK, then fstat) with RBF_IO_ERR_OPEN in err
 * (err->file = path) saying what it is; so is a file that cannot be opened.
 * Returns NULL on failure: path NULL is RBF_ERR_NULL_ARGUMENT; err NULL is
 * refused too (NULL, and rbf_last_error() says so). */
FILE *rbf_io_open_regular(const char *path, rbf_io_error *err);

/* ---------------------------------------------------------------- options */
typedef enum rbf_format {
    RBF_FORMAT_AUTO = 0, /* by extension: .xyz .extxyz .pdb .ent .lammpstrj .dump .h5 .hdf5
                            .npy .gro .data .lmp .dcd .poscar .vasp .trr .xtc .nc .ncdf .rbfp .cif .mmcif, a name
                            starting with POSCAR, CONTCAR or XDATCAR, each also with .gz
                            or .bz2 */
    RBF_FORMAT_XYZ, RBF_FORMAT_PDB, RBF_FORMAT_LAMMPS, RBF_FORMAT_HDF5, RBF_FORMAT_NPY,
    RBF_FORMAT_GRO,          /* GROMACS .gro (nm, converted to angstrom) */
    RBF_FORMAT_LAMMPS_DATA,  /* LAMMPS data file (read_data / write_data) */
    RBF_FORMAT_DCD,          /* CHARMM / NAMD / X-PLOR DCD trajectory (binary) */
    RBF_FORMAT_POSCAR,       /* VASP POSCAR / CONTCAR (by name: POSCAR*, CONTCAR*, .vasp) */
    RBF_FORMAT_XDATCAR,      /* VASP XDATCAR trajectory (by name: XDATCAR*) */
    RBF_FORMAT_TRR,          /* GROMACS TRR trajectory (XDR; nm, converted to angstrom) */
    RBF_FORMAT_XTC,          /* GROMACS XTC trajectory (compressed; nm, to angstrom) */
    RBF_FORMAT_RAW,          /* the tools' raw particle file .rbfp (docs/formats.md): it
                                carries its own radii, values and field ids, so of the
                                options only max_particles applies */
    RBF_FORMAT_NETCDF,       /* AMBER NetCDF trajectory (.nc .ncdf; needs libnetcdf) */
    RBF_FORMAT_MMCIF         /* PDBx/mmCIF (.cif .mmcif): _atom_site, models as frames */
} rbf_format; /* values are ABI: new formats are appended */

typedef enum rbf_radius_mode {
    RBF_RADIUS_AUTO = 0,   /* covalent if elements are known, else smoothing length (HDF5),
                              else a "radius" column / radii array, else constant */
    RBF_RADIUS_COVALENT,   /* Cordero et al. 2008 */
    RBF_RADIUS_VDW,        /* Bondi 1964, Alvarez 2013 where Bondi has none */
    RBF_RADIUS_CONSTANT,   /* options.radius for every particle */
    RBF_RADIUS_COLUMN,     /* column/dataset options.radius_column (npy: npy_radii) */
    RBF_RADIUS_SMOOTHING   /* HDF5 SmoothingLength times options.smoothing_factor */
} rbf_radius_mode;

typedef enum rbf_value_mode {
    RBF_VALUE_CONSTANT = 0, /* options.value for every particle */
    RBF_VALUE_COLUMN,       /* column/dataset options.value_column (npy: npy_values) */
    RBF_VALUE_MASS,         /* HDF5 Masses or Header/MassTable; text: column "mass" */
    RBF_VALUE_DENSITY,      /* HDF5 Density; text: column "density" */
    RBF_VALUE_MASS_DENSITY  /* HDF5 only: Masses / ((2 pi)^(3/2) r^3), r the radius read, so
                               that Phi (sum of k exp(-d^2 / 2r^2)) approximates the mass
                               density whatever the resolution (docs/formats.md) */
} rbf_value_mode;

typedef enum rbf_field_mode {
    RBF_FIELD_ONE = 0,   /* a single field */
    RBF_FIELD_ELEMENT,   /* one field per element present, ordered by atomic number */
    RBF_FIELD_TYPE       /* one per LAMMPS type, ordered by number; atom formats: as ELEMENT */
} rbf_field_mode;

/* Gaussian width per smoothing length for the cubic-spline (M4) kernel, matching the
 * kernel's per-axis standard deviation. GADGET/AREPO store the support radius H:
 * sigma = 0.27386 H. SWIFT stores h = H / 1.825742 (Dehnen & Aly 2012): sigma = h / 2. */
#define RBF_SMOOTHING_FACTOR_GADGET 0.2738613f
#define RBF_SMOOTHING_FACTOR_SWIFT 0.5f

typedef struct rbf_read_options {
    rbf_format format;
    rbf_radius_mode radius_mode;
    float radius;              /* constant radius, and the radius of unknown elements (1) */
    float radius_scale;        /* multiplies every radius (1) */
    const char *radius_column; /* for RBF_RADIUS_COLUMN (NULL: "radius") */
    float smoothing_factor;    /* 0: auto (SWIFT files 0.5, others 0.27386) */
    rbf_value_mode value_mode;
    float value;               /* constant value (1) */
    const char *value_column;  /* for RBF_VALUE_COLUMN */
    rbf_field_mode field_mode;
    int unknown_element_ok;    /* 1: an unknown element becomes "X" with radius `radius` */
    unsigned frame;            /* 0-based: PDB MODEL, LAMMPS timestep, XYZ frame */
    int hdf5_part_type;        /* N of PartTypeN (0 = gas) */
    const char *hdf5_coordinates; /* dataset name (NULL: "Coordinates") */
    const char *npy_values;    /* .npy file with N values (needs RBF_VALUE_COLUMN) */
    const char *npy_radii;     /* .npy file with N radii (needs RBF_RADIUS_COLUMN or AUTO) */
    size_t max_particles;      /* refuse more (default 2^31 - 1) */
    int positions_double;      /* 1: positions are kept as parsed, in doubles (out->xyz64;
                                  out->xyz is NULL): coordinates far from the origin (1e7
                                  offsets, galaxy snapshots stored in double) keep their
                                  digits up to rbf_scene_set_positions_d. 0 (default): floats */
    int trust_counts;          /* HDF5: 0 (default) believes a dataset's shape only as far
                                  as its stored bytes can hold it (expanded at most 1032:1
                                  when filtered, deflate's limit); 1 reads what the shape
                                  says (fill values of unwritten chunks, exotic filters).
                                  Text and .npy counts are always checked against the bytes
                                  left, which every row needs. */
    const char *attribute_column; /* NULL (default): none; else a per-particle column kept
                                  in out->attribute (e.g. for colour by attribute): a
                                  LAMMPS dump column, an extended-XYZ property (a
                                  component of a wider one as "name[k]"), PDB
                                  "occupancy" / "bfactor" / "charge" (mmCIF: these or
                                  any _atom_site item by name), GROMACS "vx" "vy"
                                  "vz", a LAMMPS data atom-style column ("q", "mol",
                                  "diameter", "density", "id"), or an N-row HDF5 dataset
                                  ("Velocities[0]" for a component). A missing column is
                                  RBF_IO_ERR_MISSING, and the message lists the ones the
                                  file has. */
    const char *npy_fields;    /* .npy file with N per-particle field ids (integers >= 0,
                                  < 65536, any integer or float dtype with integral
                                  values; needs RBF_FIELD_TYPE): field k is id k, so
                                  num_fields = the largest id + 1 */
    const char *select;        /* NULL (default): every particle; else a selection
                                  (docs/selections.md, e.g. "protein and not name H*")
                                  applied to every frame read: only the particles it
                                  selects are kept. Checked when the options are. */
    int keep_labels;           /* 1: fill out->labels (atom names, residues, ...) where
                                  the format has them; also on whenever select is set */
    int keep_virtual_sites;    /* PDB, GRO and topologies: 0 (default) drops the massless virtual
                                  sites of 4- and 5-site water models and lone pairs (an
                                  atom of a water residue named other than O* or H*, e.g.
                                  TIP4P's M, MW, OM, TIP5P's LP1, EP1; an LP* or EP* atom
                                  with no element): they carry no electrons to draw. The
                                  count is out->virtual_sites. 1 keeps them, as element X
                                  with the constant radius */
    const char *topology;      /* NULL (default): none; else a PSF (CHARMM / NAMD / X-PLOR,
                                  .psf) or AMBER PRMTOP (.prmtop, .parm7) file whose atoms
                                  name the coordinates of every frame read (same count and
                                  order): elements (from the atomic number, else the mass,
                                  else the name), labels (names, residues, segments, types)
                                  for select, attributes "charge" and "mass", value mode
                                  mass, field modes element and type. Massless atoms
                                  (virtual sites, lone pairs) follow keep_virtual_sites.
                                  docs/formats.md, "Topologies" */
    int wrap;                  /* 1: every frame read is wrapped into its periodic cell
                                  (rbf_particle_data_wrap); a frame without a cell is
                                  RBF_IO_ERR_MISSING. 0 (default): positions as stored */
    unsigned replicate[3];     /* images of the cell along a, b, c (rbf_particle_data_
                                  replicate) after the selection and the wrap; 0 or 1
                                  (default 0): none along that vector. Needs a cell as wrap */
} rbf_read_options;

rbf_read_options rbf_read_options_default(void);

/* -------------------------------------------------------------- container */
/* What a molecular file says about one atom, for selections (docs/selections.md).
 * Strings are trimmed and NUL-terminated, "" when the file has none. */
typedef struct rbf_atom_label {
    uint32_t index;   /* 0-based number of the atom in its frame of the file, counting
                         every atom record (PDB alternate locations that are skipped too),
                         so it stays the file's index after a selection */
    int32_t resid;    /* residue number (PDB 23-26, GRO 1-5); 0 when none */
    uint32_t type;    /* LAMMPS type; 0 when none */
    uint16_t z;       /* atomic number; 0 unknown */
    char name[6];     /* atom name (PDB 13-16, GRO 11-15) */
    char resname[6];  /* residue name (PDB 18-21, GRO 6-10) */
    char chain[2];    /* PDB chain identifier (column 22) */
    char segid[6];    /* PDB segment id (73-76); the chain when no atom has one */
} rbf_atom_label;

typedef struct rbf_particle_data {
    size_t n;
    float *xyz;             /* 3n, interleaved (NULL when read with positions_double) */
    double *xyz64;          /* 3n doubles, only when read with positions_double */
    float *radius;          /* n, or NULL: every particle has const_radius */
    float *value;           /* n, or NULL: every particle has const_value */
    uint32_t *field;        /* n ids in [0, num_fields), or NULL when num_fields == 1 */
    float *attribute;       /* n values of options.attribute_column, or NULL (none asked) */
    uint32_t num_fields;    /* >= 1 */
    char **field_names;     /* num_fields names: "Si", "O", "type 1", or "all" */
    float const_radius, const_value;
    rbf_format format;      /* the format that was read */
    int has_cell;           /* 1: the frame has a periodic cell (PDB CRYST1, GRO box,
                               extended XYZ Lattice=, LAMMPS dump and data box, DCD with
                               a unit cell, POSCAR, XDATCAR, TRR and XTC with a box,
                               AMBER NetCDF cell; docs/formats.md, "Periodic cells") */
    double cell[3][3];      /* its edge vectors a, b, c as rows, in the positions' unit
                               (angstrom); all 0 when has_cell is 0 */
    double cell_origin[3];  /* the cell's corner: (xlo, ylo, zlo) of a LAMMPS box, else 0 */
    size_t virtual_sites;   /* virtual sites dropped (options.keep_virtual_sites) */
    rbf_atom_label *labels; /* n, or NULL: only with options.keep_labels or select, from
                               the formats that have them (PDB, mmCIF, GRO, XYZ, POSCAR, LAMMPS
                               dump and data; docs/selections.md says which fields) */
} rbf_particle_data;

/* Reads a particle file. opt may be NULL (defaults). An HDF5 snapshot written in
 * pieces (Header NumFilesPerSnapshot > 1: STEM.0.hdf5 ... STEM.N-1.hdf5) is read
 * whole from any piece, or from STEM; a missing piece is an error naming it. */
rbf_status rbf_read_particles(const char *path, const rbf_read_options *opt,
                              rbf_particle_data *out, rbf_io_error *err);
/* Reads from memory (text formats and .npy; opt->format must not be AUTO unless
 * name has a known extension). name is used in error messages only. */
rbf_status rbf_read_particles_mem(const void *data, size_t size, const char *name,
                                  const rbf_read_options *opt, rbf_particle_data *out,
                                  rbf_io_error *err);
void rbf_particle_data_free(rbf_particle_data *data); /* NULL ok; leaves it empty */

/* Periodic cells (docs/formats.md, "Periodic cells"), on a frame with has_cell.
 * Wrap: every position x becomes origin + cell^T frac(s), s = the fractional
 * coordinates of x - origin and frac(s) = s - floor(s) in [0, 1), as ASE's
 * atoms.wrap() for a cell at the origin. Replicate: counts[k] >= 1 images along
 * edge k; image (i, j, l) holds every particle moved by i a + j b + l c, images in
 * the order of ASE's atoms.repeat (i slowest, l fastest, each image all particles
 * in their order), every per-particle array (radii, values, fields, attributes,
 * labels) copied alike; the cell becomes (counts[0] a, counts[1] b, counts[2] c).
 * Errors: NULL data or counts RBF_ERR_NULL_ARGUMENT; no cell RBF_IO_ERR_MISSING; a
 * cell of zero volume or not finite, a count of 0 RBF_ERR_BAD_PARAMETER; more than
 * max_particles (or memory) RBF_IO_ERR_TOO_LARGE / RBF_ERR_OUT_OF_MEMORY; err
 * (may be NULL) names the argument, and data is left as it was. */
rbf_status rbf_particle_data_wrap(rbf_particle_data *data, rbf_io_error *err);
rbf_status rbf_particle_data_replicate(rbf_particle_data *data, const unsigned counts[3],
                                       size_t max_particles, rbf_io_error *err);

/* Slices of a file, for processes that each read their own share (rbfrender-mpi,
 * docs/distributed.md). Formats whose particle i lies at a place known from the
 * header: RBF_FORMAT_RAW (.rbfp), RBF_FORMAT_NPY (positions, and the npy_radii
 * and npy_values side files alike; not npy_fields, whose number of fields needs
 * every id) and RBF_FORMAT_HDF5 (a hyperslab of every N-row dataset of the part
 * type: Coordinates, SmoothingLength, Masses, Density, the value, radius and
 * attribute columns). rbf_format_reads_ranges says which (1) and which not (0). */
int rbf_format_reads_ranges(rbf_format format);
/* The file's particle count from its header (HDF5: the rows of Coordinates),
 * without reading the particles. A format not read by range is RBF_IO_ERR_FORMAT
 * with a message saying so; the other errors as rbf_read_particles. */
rbf_status rbf_read_count(const char *path, const rbf_read_options *opt, size_t *count,
                          rbf_io_error *err);
/* Reads particles [first, first + count) of path: the same numbers as those rows
 * of rbf_read_particles (a concatenation of ranges is the whole read, bit for
 * bit), with num_fields, field names and constants as the whole read has them;
 * error lines count from the file's first particle. opt->max_particles bounds
 * count, not the file. first + count beyond the file's count is
 * RBF_ERR_BAD_PARAMETER naming first and count; count 0 checks the file and
 * first and returns an empty *out (n = 0, nothing allocated). options.select and
 * options.topology are refused (RBF_ERR_BAD_PARAMETER naming them), and so is
 * a format not read by range (RBF_IO_ERR_FORMAT). */
rbf_status rbf_read_range(const char *path, const rbf_read_options *opt, size_t first,
                          size_t count, rbf_particle_data *out, rbf_io_error *err);

/* Selections (docs/selections.md): compile once, apply to any number of frames. */
typedef struct rbf_selection rbf_selection;
/* Compiles text. A malformed one is RBF_IO_ERR_SELECTION with a message naming the
 * character position (1-based) and the token, e.g. "selection 'name CA and (resid 3':
 * at character 18, end of text: ')' expected to close the '(' at character 13". */
rbf_status rbf_selection_compile(const char *text, rbf_selection **out, rbf_io_error *err);
void rbf_selection_free(rbf_selection *sel); /* NULL ok */
/* Keeps the particles of data that sel selects, in their order, with every
 * per-particle array (positions, radii, values, fields, attributes, labels)
 * compacted alike; num_fields and field_names stay (ids keep their meaning).
 * Selecting nothing is RBF_IO_ERR_SELECTION and leaves data as it was; so is a
 * keyword that needs labels data lacks (e.g. name on a DCD). */
rbf_status rbf_selection_apply(const rbf_selection *sel, rbf_particle_data *data,
                               rbf_io_error *err);
/* Writes 1 into mask[i] for every selected particle, 0 else (mask: data->n bytes);
 * *count gets the number selected (may be 0 here). Same errors as apply otherwise. */
rbf_status rbf_selection_match(const rbf_selection *sel, const rbf_particle_data *data,
                               unsigned char *mask, size_t *count, rbf_io_error *err);

/* Sets positions (double ones through rbf_scene_set_positions_d), radii, values and
 * fields on the scene (not committed). */
rbf_status rbf_particle_data_apply(const rbf_particle_data *data, rbf_scene *scene);

/* ----------------------------------------------------------- trajectories
 * Multi-frame files, for rendering every frame. Open once, then read any frame:
 *
 *     rbf_trajectory *t;
 *     if (rbf_trajectory_open("run.lammpstrj", &opt, &t, &err) == RBF_OK) {
 *         for (size_t i = 0; i < rbf_trajectory_frames(t); i++)
 *             if (rbf_trajectory_read(t, i, &data, &err) == RBF_OK) { ...; rbf_particle_data_free(&data); }
 *         rbf_trajectory_close(t);
 *     }
 *
 * Frames count from 0. A frame is: a PDB MODEL (a file without MODEL records is
 * one frame), an mmCIF model (pdbx_PDB_model_num), a LAMMPS dump timestep, an XYZ / extended XYZ frame, a GROMACS .gro
 * frame, a DCD, TRR, XTC or XDATCAR frame; gzip/bzip2-compressed files alike. HDF5: a numbered series of snapshots,
 * the path naming the first (snap_007.hdf5 -> snap_007, snap_008, ... while the
 * files exist; the last run of digits before the extension counts, zero-padded to its
 * width); a name without digits is one frame; a member may be a multi-file snapshot
 * (snap_007.0.hdf5 ... read as one, below). .npy: one frame.
 * Cost: open reads the file once, without parsing atoms, and keeps one offset per
 * frame (16 bytes); rbf_trajectory_read(i) seeks to frame i and parses only that
 * frame (compressed files: decompresses up to it, parses one frame). Each read
 * returns a complete container or an error naming the file and line, as
 * rbf_read_particles does; opt->frame is ignored, the other options apply to
 * every frame. The strings in opt (column names, npy paths) must stay valid
 * until rbf_trajectory_close. */
typedef struct rbf_trajectory rbf_trajectory;

rbf_status rbf_trajectory_open(const char *path, const rbf_read_options *opt,
                               rbf_trajectory **out, rbf_io_error *err);
size_t rbf_trajectory_frames(const rbf_trajectory *t); /* >= 1 once open; 0 for NULL */
rbf_status rbf_trajectory_read(rbf_trajectory *t, size_t frame, rbf_particle_data *out,
                               rbf_io_error *err);
/* NULL, or why the trajectory has fewer frames than the file began: an XYZ or
 * LAMMPS dump file (gzip/bzip2 alike) cut inside its last frame, as a killed
 * simulation leaves it, keeps the frames before, and this says where the file
 * ends and how many frames were kept. Valid until rbf_trajectory_close. */
const char *rbf_trajectory_warning(const rbf_trajectory *t);
/* The file frame i comes from (the series member, else the path); NULL if out of range. */
const char *rbf_trajectory_frame_path(const rbf_trajectory *t, size_t frame);
void rbf_trajectory_close(rbf_trajectory *t); /* NULL ok */
/* Opens, counts and closes: the number of frames of path. */
rbf_status rbf_count_frames(const char *path, const rbf_read_options *opt, size_t *count,
                            rbf_io_error *err);

rbf_format rbf_format_from_path(const char *path); /* RBF_FORMAT_AUTO if unknown */
const char *rbf_format_name(rbf_format format);     /* "xyz", "pdb", ..., "gro", "lammps-data" */
/* The format of a name as rbf_format_name spells it ("auto" is RBF_FORMAT_AUTO);
 * -1 if no format has that name. */
int rbf_format_from_name(const char *name);
/* The names of every format but auto, ", "-separated ("xyz, pdb, ..."), for messages. */
const char *rbf_format_list(void);

/* ---------------------------------------------------- ranges from the data
 * A quick low-resolution look at the field Phi as the renderer will see it, to
 * choose transfer-function ranges from the data (rbfrender's, rbfview's and
 * Python's Scene.auto_range choice for files; docs/library.md, "Ranges from
 * the data"). Rays of a res x res grid through the camera are marched across
 * the support box (rbf_support_box, far outliers left out); at each step every
 * field's Phi_m (kappa times the sum of k exp(-d^2 / 2 r^2) over the particles
 * of field m within sigma r, docs/conventions.md) is summed exactly in double.
 * The nonzero values are kept with the ray they came from: their percentiles
 * give a value range, and their sums along rays a peak opacity. */
#define RBF_PHI_RAYS 64        /* rays per side of the tools' look */
#define RBF_PHI_STEPS 192      /* samples per ray across the supports */
#define RBF_PHI_MAX_FIELDS 256 /* fields a sample set can tell apart */
#define RBF_AUTO_TAU 1.5f      /* optical depth of the median ray: opacity 0.78 */

typedef struct rbf_phi_samples {
    size_t count;    /* nonzero (sample, field) values */
    float *phi;      /* count values of Phi_m */
    uint32_t *ray;   /* count ray indices, in [0, num_rays) */
    uint8_t *field;  /* count field ids (< num_fields of the data) */
    int num_rays;
    float step;      /* spacing of the samples along a ray (world units) */
} rbf_phi_samples;

/* Samples Phi of data on res x res rays of camera (image aspect width : height;
 * perspective rays from the eye, orthographic ones from the eye's plane), at
 * most max_steps steps per ray across the support box. data needs positions
 * (xyz or xyz64), radii >= 0, num_fields in [1, RBF_PHI_MAX_FIELDS] and field
 * ids below it; res in [1, 1024], max_steps >= 1, width and height >= 1,
 * sigma > 0, kappa finite, a camera that gives rays. A bad argument is
 * RBF_ERR_NULL_ARGUMENT or RBF_ERR_BAD_PARAMETER (RBF_ERR_BAD_CAMERA for the
 * camera) with a message naming it; *out is then empty. err may be NULL. */
rbf_status rbf_phi_sample(const rbf_particle_data *data, const rbf_camera *camera, int width,
                          int height, float sigma, float kappa, int res, int max_steps,
                          rbf_phi_samples *out, rbf_io_error *err);
void rbf_phi_samples_free(rbf_phi_samples *samples); /* NULL ok; leaves it empty */

/* rbf_phi_sample of particles spread over several holders (the ranks of an MPI
 * job): each sample of Phi is a sum over the particles, so every holder sums
 * its own into a dense array with a slot for every sample, the arrays are
 * added (an MPI_Reduce with MPI_SUM), and the sum becomes the sample set. The
 * box is the support box of all holders' particles (rbfvol.h: rbf_fit_extent_of
 * with spec NULL, outliers left out, combined). The samples are rbf_phi_sample's
 * of the whole data but for the order of the sums (double rounding, before the
 * values become floats). Doubles in a dense array: */
size_t rbf_phi_dense_size(int res, int max_steps, uint32_t num_fields);
/* One holder's particles rows (rows->num_fields: the whole data's; rows->n may
 * be 0) into dense (rbf_phi_dense_size doubles, overwritten). Arguments as
 * rbf_phi_sample, and box_lo < box_hi finite. */
rbf_status rbf_phi_sample_part(const rbf_particle_data *rows, const rbf_camera *camera,
                               int width, int height, float sigma, float kappa, int res,
                               int max_steps, const double box_lo[3], const double box_hi[3],
                               double *dense, rbf_io_error *err);
/* The summed dense array as rbf_phi_sample's sample set (same order). */
rbf_status rbf_phi_samples_from_dense(const double *dense, int res, int max_steps,
                                      uint32_t num_fields, const double box_lo[3],
                                      const double box_hi[3], rbf_phi_samples *out,
                                      rbf_io_error *err);

/* 1 if data has per-particle values of both signs (a signed quantity, such as
 * a charge); 0 otherwise (also for NULL). */
int rbf_particle_values_signed(const rbf_particle_data *data);

/* The value range of field `field` of the samples (-1: of all fields):
 *   linear: [0, the 99.5th percentile of the nonzero Phi];
 *   log_scale: [the 2nd percentile of the positive Phi, the 99.5th];
 *   signed (not log; values_signed, or at least 2 % of the values negative
 *   reaching 1 % of the positive extent): symmetric [-m, m], m the larger
 *   99.5th percentile of Phi > 0 and of -Phi > 0, and *is_signed = 1;
 *   only negative values: [-(99.5th percentile of -Phi), 0].
 * RBF_ERR_BAD_PARAMETER when there is nothing to measure (no nonzero Phi of
 * that field, no positive Phi for log_scale, no spread). */
rbf_status rbf_auto_range(const rbf_phi_samples *samples, int field, int values_signed,
                          int log_scale, float range[2], int *is_signed, rbf_io_error *err);
/* The range of all fields into range, and each field's own range over its own
 * samples into ranges[0 .. num_fields) (a field the camera does not see, or
 * num_fields 1, keeps the range of all). num_fields in [1, RBF_PHI_MAX_FIELDS]. */
rbf_status rbf_auto_ranges(const rbf_phi_samples *samples, int num_fields, int values_signed,
                           int log_scale, float range[2], float (*ranges)[2], int *is_signed,
                           rbf_io_error *err);
/* The opacity ramp's shape over [lo, hi] at peak 1, at value v: linear
 * (v - lo) / (hi - lo), log(v / lo) / log(hi / lo) for log_scale, or
 * |v| / max(|lo|, |hi|) when lo < 0 < hi (not log); clamped to [0, 1]. */
float rbf_opacity_shape(float v, float lo, float hi, int log_scale);
/* The peak extinction a_max at which the median ray with any opacity reaches
 * optical depth RBF_AUTO_TAU, each sample's opacity shaped over its field's
 * range ranges[field] (num_ranges entries; fields beyond use the last).
 * 1 / step when no ray has any (1 for NULL samples or ranges). */
float rbf_auto_peak(const rbf_phi_samples *samples, const float (*ranges)[2], int num_ranges,
                    int log_scale);

/* --------------------------------------------------------------- elements */
/* Atomic number of a symbol ("Si", case-insensitive, or a number "14"); 0 if unknown. */
int rbf_element_from_symbol(const char *symbol, size_t len);
const char *rbf_element_symbol(int z);   /* "X" for 0 or out of range */
float rbf_element_covalent_radius(int z); /* angstrom; 0 if the table has none */
float rbf_element_vdw_radius(int z);      /* angstrom; 0 if the table has none */

/* ------------------------------------------------------------- colour maps */
/* Colour spaces (docs/conventions.md, "Colour spaces"): the renderer works in linear
 * light, so every rbf_tfn colour is linear RGB. Colour tables are defined in sRGB
 * (matplotlib's, ParaView's, Jmol's), and the maps below decode them to linear when
 * they load them; the image writers sRGB-encode once at output (rbfvol_image.h). */
/* One sRGB channel (IEC 61966-2-1, clamped to [0, 1], NaN -> 0) as linear light:
 * v / 12.92 up to 0.04045, ((v + 0.055) / 1.055)^2.4 above. */
float rbf_srgb_to_linear(float v);

typedef struct rbf_colormap {
    int num_points;
    rbf_tfn_point *points;  /* rbf_tfn-ready: x strictly increasing, A = opacity */
    char name[64];
} rbf_colormap;

/* Built-in map over [v0, v1] (v0 < v1), opacity rising linearly from a0 at v0 to a1
 * at v1: matplotlib's "viridis", "inferno", "hot" (our "heat") and "gray" ("grey"),
 * their sRGB tables decoded to linear at control points chosen so that linear
 * interpolation stays within half an 8-bit step of matplotlib's 256 colours once
 * encoded (lib/io/gen_tables.py); and the ramps "cool" (transparent black, cyan,
 * magenta), "rainbow" (transparent black, blue, cyan, green, yellow, red) and
 * "diverging" (alias "coolwarm": Moreland's blue, grey, red, for signed fields),
 * their sRGB colours sampled at 33 points, each decoded. Names are matched
 * without case; an unknown one is RBF_ERR_BAD_PARAMETER listing them. */
rbf_status rbf_colormap_builtin(const char *name, float v0, float v1, float a0, float a1,
                                rbf_colormap *out, rbf_io_error *err);
/* The built-in maps' names, ", "-separated, aliases left out: "viridis, inferno,
 * heat, grey, cool, rainbow, diverging". */
const char *rbf_colormap_names(void);
/* ParaView colour-map JSON (a list of maps or one map object): RGBPoints gives the
 * colours (sRGB, as ParaView writes them; decoded to linear at every point), Points (x, opacity, midpoint, sharpness) the opacity; without Points the
 * opacity is a0..a1 as above. Takes the map named `name` (NULL: the first). If v0 < v1
 * the map's x range is rescaled onto [v0, v1]. */
rbf_status rbf_colormap_read_paraview(const char *path, const char *name, float v0,
                                      float v1, float a0, float a1, rbf_colormap *out,
                                      rbf_io_error *err);
rbf_status rbf_colormap_parse_paraview(const char *json, size_t len, const char *name,
                                       float v0, float v1, float a0, float a1,
                                       rbf_colormap *out, rbf_io_error *err);
void rbf_colormap_free(rbf_colormap *map); /* NULL ok */
rbf_tfn rbf_colormap_tfn(const rbf_colormap *map); /* borrows map->points */

#ifdef __cplusplus
}
#endif
#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#endif
