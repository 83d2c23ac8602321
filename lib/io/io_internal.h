/* Shared plumbing of the readers: error filling, a streamed byte source (file or
 * memory), a line reader, token helpers, and the builder that validates particles
 * as they arrive and turns element/type keys into field ids at the end. */
#ifndef RBFVOL_IO_INTERNAL_H
#define RBFVOL_IO_INTERNAL_H

#include "rbfvol_io.h"

#include <stdio.h>

#if defined(__GNUC__)
#define IO_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define IO_PRINTF(a, b)
#endif

/* ------------------------------------------------------------------ errors */
void io_error_reset(rbf_io_error *err, const char *file);
/* Fills err (keeps err->file) and returns st, so readers can `return io_fail(...)`. */
rbf_status io_fail(rbf_io_error *err, rbf_status st, unsigned long long line,
                   const char *fmt, ...) IO_PRINTF(4, 5);
/* At a public function's return: a failure (st != RBF_OK) becomes the thread's
 * last error too (rbf_last_error), "CODE_NAME: file:line: message" as err holds it
 * (function names the call when err names no file). Returns st. Needs lib/runtime/error.c. */
rbf_status io_report(const rbf_io_error *err, rbf_status st, const char *function);

/* ------------------------------------------------------------------ source */
#define IO_CODEC_GZIP 1
#define IO_CODEC_BZIP2 2

/* Where a frame starts: byte offset (in the decompressed stream) and line. */
typedef struct io_frame_pos {
    unsigned long long offset, line;
} io_frame_pos;

/* Frame starts recorded by a reader that skips every frame (trajectory index). */
typedef struct io_frame_list {
    io_frame_pos *pos;
    size_t count, cap;
    int failed;                  /* out of memory while recording */
    int says_complete;           /* the reader reports frames read to their end */
    size_t complete;             /* of the count, those read to their end */
    int unterminated;            /* the file's last line has no end of line */
} io_frame_list;

struct io_codec;

typedef struct io_source {
    FILE *fp;                    /* owned when not NULL */
    const unsigned char *mem;    /* or a borrowed buffer */
    size_t mem_size, mem_pos;
    unsigned char peek[3];       /* first bytes, looked at for a compression magic */
    size_t peek_len, peek_pos;
    struct io_codec *codec;      /* gzip/bzip2 decoder, or NULL */
    int compression;             /* 0, IO_CODEC_GZIP or IO_CODEC_BZIP2 */
    unsigned long long size;     /* total bytes, when size_known (never for compressed) */
    int size_known;
    unsigned long long consumed; /* (decompressed) bytes handed out so far */
    unsigned long long line_base; /* lines before the first one read (frame seeks) */
    unsigned frame_base;         /* frames before the first one read (for messages) */
    io_frame_list *frames;       /* when set, readers record frame starts here */
    char fail[96];               /* why a read failed (errno text, corrupt data) */
    int ended_early;             /* compressed data stops before its end (a cut file) */
} io_source;

/* Fails with RBF_IO_ERR_OPEN for a missing path or a directory. */
rbf_status io_check_regular(const char *path, rbf_io_error *err);
rbf_status io_source_open(io_source *src, const char *path, rbf_io_error *err);
void io_source_mem(io_source *src, const void *data, size_t size);
/* Reads up to len bytes; returns the count (< len only at end of file or error). */
size_t io_source_read(io_source *src, void *dst, size_t len);
int io_source_failed(const io_source *src); /* a read error (src->fail), not end of file */
/* Positions the source at a byte offset of the (decompressed) stream. */
rbf_status io_source_seek(io_source *src, unsigned long long offset, rbf_io_error *err);
void io_source_close(io_source *src);
/* Records a frame start when src->frames is set (no-op otherwise). */
void io_frame_mark(io_source *src, unsigned long long offset, unsigned long long line);
/* Says every frame marked so far was read to its end (no-op unless src->frames is
 * set), so that a trajectory cut inside its last frame keeps the ones before. */
void io_frame_complete(io_source *src);

/* ------------------------------------------------------------------- lines */
#define IO_MAX_LINE (1u << 20)  /* longer lines are rejected: no text format needs them */

typedef struct io_lines {
    io_source *src;
    char *line;                  /* current line, NUL-terminated, without "\r\n" */
    size_t len, cap;
    unsigned long long lineno;   /* 1-based number of the current line */
    unsigned long long line_offset; /* byte offset of the current line's start */
    unsigned char chunk[1 << 16];
    size_t chunk_len, chunk_pos;
    int pushed_back, at_eof;
} io_lines;

void io_lines_init(io_lines *lr, io_source *src);
/* 1: a line is in lr->line; 0: end of file; -1: error (filled in err, *st set). */
int io_lines_next(io_lines *lr, rbf_io_error *err, rbf_status *st);
void io_lines_unget(io_lines *lr); /* the next io_lines_next returns the same line */
void io_lines_free(io_lines *lr);
/* Bytes not yet consumed, when the size is known (for count plausibility checks). */
unsigned long long io_lines_bytes_left(const io_lines *lr);

/* ------------------------------------------------------------------ tokens */
typedef struct io_tokens {
    char *tok[256];
    size_t count;      /* may exceed 256: only the first 256 are stored */
} io_tokens;

/* Splits s in place on blanks (space, tab). */
void io_tokenize(char *s, io_tokens *t);
/* Whole-string number parses; 0 on success. */
int io_parse_double(const char *s, double *out);
int io_parse_ulong(const char *s, unsigned long long *out);
int io_streq_nocase(const char *a, const char *b);
/* Copies columns [from, to] (1-based, inclusive) of a fixed-width line, trimmed. */
void io_fixed_field(const char *line, size_t len, size_t from, size_t to, char *dst,
                    size_t dst_size);

/* ----------------------------------------------------------------- builder */
/* ELEMENT and TYPE keys are made dense in key order; INDEX keys are field ids
 * already (npy_fields): kept as they are, num_fields = the largest + 1. */
typedef enum io_key_kind { IO_KEY_NONE = 0, IO_KEY_ELEMENT, IO_KEY_TYPE, IO_KEY_INDEX } io_key_kind;

typedef struct io_builder {
    const rbf_read_options *opt;
    rbf_io_error *err;
    rbf_radius_mode radius_mode;  /* resolved: never AUTO */
    int per_radius, per_value;
    int per_attribute;            /* opt->attribute_column is set */
    io_key_kind key_kind;
    size_t n, cap;
    float *xyz, *radius, *value;  /* xyz, or xyz64 when opt->positions_double */
    float *attribute;
    double *xyz64;
    uint32_t *key;                /* atomic number or type; becomes the field id */
    int per_labels;               /* labels asked (keep_labels or select) and the reader has them */
    int label_types;              /* the format's types are LAMMPS types (into label.type) */
    rbf_atom_label *labels;
    size_t virtual_sites;         /* dropped ones (keep_virtual_sites 0) */
} io_builder;

/* One particle as a reader sees it. Radius/value are used per the resolved modes. */
typedef struct io_atom {
    double xyz[3];
    int z;            /* atomic number, 0 = unknown/none */
    uint32_t type;    /* LAMMPS type */
    double radius;    /* raw column or smoothing length (before scale and factor) */
    double value;
    double attribute; /* options.attribute_column, when asked */
    const rbf_atom_label *label; /* names and residue, or NULL (index = order of arrival);
                                    z and type are filled from this atom */
    int virtual_site; /* kept virtual site: element X with the constant radius */
} io_atom;

void io_builder_init(io_builder *b, const rbf_read_options *opt, rbf_io_error *err,
                     rbf_radius_mode radius_mode, int per_value, io_key_kind key_kind);
/* Called by a reader whose format has labels, right after io_builder_init: keeps
 * them when the options ask (keep_labels or select). types: the format's types are
 * LAMMPS types. */
void io_builder_keep_labels(io_builder *b, int types);
/* Copies at most size - 1 characters of s (len of them), trimmed of blanks, into dst. */
void io_label_copy(char *dst, size_t size, const char *s, size_t len);
/* Grows capacity to at least n (exact when n is a known count). */
rbf_status io_builder_reserve(io_builder *b, size_t n);
rbf_status io_builder_add(io_builder *b, const io_atom *a, unsigned long long line);
/* A water virtual site (TIP4P/TIP5P M, MW, LP, ...) a reader found: unless the
 * read options keep them, it is counted and dropped (returns 1: skip the atom);
 * kept, it is marked and becomes element X (returns 0). */
int io_builder_virtual_site(io_builder *b, io_atom *a);
/* A header count to reserve: exact when the file size vouched for it, else (pipes)
 * at most 64Ki, growing as rows arrive, so a lying header cannot reserve gigabytes. */
size_t io_plausible_count(const io_source *src, unsigned long long count);
/* Coordinate k of particle i, whichever precision the builder keeps. */
#define IO_POS(b, i, k) ((b)->xyz64 ? (b)->xyz64[3 * (i) + (k)] : (double)(b)->xyz[3 * (i) + (k)])
#define IO_SET_POS(b, i, k, v)                                                            \
    ((b)->xyz64 ? (void)((b)->xyz64[3 * (i) + (size_t)(k)] = (v))                          \
                : (void)((b)->xyz[3 * (i) + (size_t)(k)] = (float)(v)))
/* Validates a per-particle radius (already in final units) / value / position. */
rbf_status io_check_particle(io_builder *b, size_t i, unsigned long long record);
/* Shrinks, maps keys to field ids, names the fields, moves everything into out. */
rbf_status io_builder_finish(io_builder *b, rbf_format format, rbf_particle_data *out);
void io_builder_free(io_builder *b);

/* Element of an atom named name4 (4 name columns, as in PDB 13-16) in residue
 * `residue`, for files without element columns; sym gets the symbol tried. */
int io_element_from_name(const char *name4, const char *residue, char sym[3]);
/* The element whose standard atomic weight a force-field mass is (lib/io/element_masses.c),
 * 0 if none or two are within its tolerance. */
int io_element_from_mass(double mass);
/* 1 if an atom named name4 in `residue` (with no element column) is a virtual site of a
 * 4- or 5-site water model or a lone pair (rbf_read_options.keep_virtual_sites). */
int io_is_virtual_site(const char *name4, const char *residue);
/* Appended to unknown-element messages: the option that accepts such atoms. */
#define IO_UNKNOWN_HINT " (unknown_element_ok, --unknown-element-ok in the tools, " \
                        "gives unknown elements the constant radius)"
/* A frame past the end: says frames count from 0 and which is the last. */
rbf_status io_fail_frame(rbf_io_error *err, unsigned requested, unsigned have,
                         const char *what);
/* Radius for element z under the builder's mode (handles unknown_element_ok). */
rbf_status io_element_radius(io_builder *b, int z, const char *symbol, unsigned long long line,
                             float *r);
/* Name of the radius column to read for RBF_RADIUS_COLUMN / AUTO ("radius"). */
const char *io_radius_column(const rbf_read_options *opt);
rbf_status io_check_options(const rbf_read_options *opt, rbf_io_error *err);
/* The attribute column a reader cannot find: RBF_IO_ERR_MISSING naming it and the
 * columns the file has (`have`, e.g. "id type x y z vx"). */
rbf_status io_fail_attribute(rbf_io_error *err, unsigned long long line, const char *name,
                             const char *have);
/* "name[k]" -> base name length and component k (0 and strlen without brackets);
 * returns 0 if the brackets are malformed. */
int io_column_component(const char *name, size_t *base_len, unsigned *k);

/* rbf_selection_compile without resetting err (keeps the file being read). */
rbf_status io_selection_compile(const char *text, rbf_selection **out, rbf_io_error *err);
/* Applies options.select to a frame just read (no-op without one). */
rbf_status io_apply_select(const rbf_read_options *opt, rbf_particle_data *out,
                           rbf_io_error *err);

/* Applies options.wrap and options.replicate to a frame just read (no-op without). */
rbf_status io_apply_periodic(const rbf_read_options *opt, rbf_particle_data *out,
                             rbf_io_error *err);

/* ------------------------------------------------------------------ binary */
/* Bytes left in a file of known size; ~0 when the size is unknown (compressed). */
unsigned long long io_bytes_left(const io_source *src);
/* Reads exactly len bytes, else RBF_IO_ERR_TRUNCATED "file ends inside <what>". */
rbf_status io_read_exact(io_source *src, void *dst, size_t len, rbf_io_error *err,
                         unsigned long long record, const char *what);
/* Skips len bytes; refuses to pass the end of a file of known size. */
rbf_status io_skip(io_source *src, unsigned long long len, rbf_io_error *err,
                   unsigned long long record, const char *what);
uint32_t io_get_u32(const unsigned char *p, int big);
float io_get_f32(const unsigned char *p, int big);
double io_get_f64(const unsigned char *p, int big);
/* Reads n reals of `size` bytes (4 or 8) times scale into coordinate k of particles
 * 0..n-1 of the builder (k < 0: 3n reals x y z x y z ...), growing it as the bytes
 * arrive (never from the count alone). */
rbf_status io_read_reals(io_source *src, io_builder *b, size_t n, int k, int size, int big,
                         double scale, unsigned long long record, const char *what);
/* Refuses the options a coordinates-only format (what: "a DCD") cannot serve. */
rbf_status io_coordinates_only(const rbf_read_options *opt, const char *what, rbf_io_error *err);
/* Cell vectors (rows) of lengths a b c and angles alpha beta gamma (degrees), a along
 * x and b in the xy plane (the usual convention of MDAnalysis, ASE and LAMMPS). */
void io_cell_from_lengths(double cell[3][3], double a, double b, double c, double alpha,
                          double beta, double gamma);

/* ---------------------------------------------------------------- topology */
/* The atoms of a topology file (PSF, PRMTOP): what names the coordinates of a
 * coordinates-only trajectory (options.topology, lib/io/topology.c). */
typedef struct io_topology {
    size_t n;
    rbf_atom_label *labels; /* index, name, resname, resid, segid, chain, type, z */
    double *charge;         /* n, in e */
    double *mass;           /* n, in u */
} io_topology;

/* Allocates the n atoms of t (zeroed, label.index = i); RBF_ERR_OUT_OF_MEMORY else. */
rbf_status io_topology_alloc(io_topology *t, size_t n, rbf_io_error *err);
void io_topology_free(io_topology *t); /* leaves it empty */
/* Element of a topology atom without an atomic number: its mass, else its name. */
int io_topology_element(double mass, const char *name, const char *resname);
/* The readers: t gets every atom of the file (nothing on failure). */
rbf_status io_read_psf(io_source *src, const rbf_read_options *opt, io_topology *t,
                       rbf_io_error *err);
rbf_status io_read_prmtop(io_source *src, const rbf_read_options *opt, io_topology *t,
                          rbf_io_error *err);
/* Reads options.topology (by extension, else by its first bytes); err->file names it. */
rbf_status io_topology_read(const char *path, const rbf_read_options *opt, io_topology *t,
                            rbf_io_error *err);
/* The options a coordinates-only reader gets under a topology: constant radii and
 * values, one field, no attribute, labels or selection (the topology serves them). */
rbf_read_options io_topology_coordinate_options(const rbf_read_options *opt);
/* Replaces *frame (read with the coordinate options from traj) by the particles of
 * t at its positions, with radii, values, fields, attributes and labels as opt
 * asks, then applies opt->select. The counts must agree (an error naming both
 * files). frame is freed on failure. */
rbf_status io_topology_apply(const io_topology *t, const char *topo_path, const char *traj,
                             const rbf_read_options *opt, rbf_particle_data *frame,
                             rbf_io_error *err);

/* ----------------------------------------------------------------- readers */
/* Shared by rbf_read_particles and the trajectory: resets err and out, applies
 * defaults (opt may point to NULL; *opt is then set to defaults), checks options. */
rbf_status io_start(const char *name, const rbf_read_options **opt, rbf_read_options *defaults,
                    rbf_particle_data *out, rbf_io_error *err);
rbf_status io_pick_format(const char *name, const rbf_read_options *opt, rbf_format *f,
                          rbf_io_error *err);
/* Runs the reader of a streamed format (not HDF5) on an open source. */
rbf_status io_run_reader(io_source *src, const char *path, rbf_format f,
                         const rbf_read_options *opt, rbf_particle_data *out, rbf_io_error *err);
rbf_status io_read_xyz(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                       rbf_io_error *err);
/* The cell of a PDB's header: the last CRYST1 before its first ATOM, HETATM or
 * ENDMDL record (1), or none (0); for a trajectory's models without their own. */
int io_pdb_header_cell(io_source *src, double cell[3][3]);
rbf_status io_read_pdb(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                       rbf_io_error *err);
/* PDBx/mmCIF (read_mmcif.c); io_mmcif_frames counts the models of a file. */
rbf_status io_read_mmcif(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                         rbf_io_error *err);
rbf_status io_mmcif_frames(const char *path, size_t *frames, rbf_io_error *err);
rbf_status io_read_lammps(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                          rbf_io_error *err);
rbf_status io_read_npy(io_source *src, const char *path, const rbf_read_options *opt,
                       rbf_particle_data *out, rbf_io_error *err);
rbf_status io_read_gro(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                       rbf_io_error *err);
rbf_status io_read_lammps_data(io_source *src, const rbf_read_options *opt,
                               rbf_particle_data *out, rbf_io_error *err);
rbf_status io_read_dcd(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                       rbf_io_error *err);
rbf_status io_read_trr(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                       rbf_io_error *err);
/* The raw .rbfp layout (read_rbfp.c). */
rbf_status io_read_rbfp(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                        rbf_io_error *err);

/* ------------------------------------------------- ranges (range.c, read_range.c)
 * The particles [first, first + count) of a file (rbf_read_range), or every
 * one (whole: the plain readers, which then take exactly their old path). */
typedef struct io_range {
    int whole;                       /* 1: every particle, read in order */
    int count_only;                  /* 1: the reader stops after setting total */
    unsigned long long first, count; /* set from total when whole */
    unsigned long long total;        /* out: the file's particle count */
} io_range;

io_range io_range_whole(void);
/* Once the reader knows the file's total: records it, and for a range checks
 * first + count <= total (RBF_ERR_BAD_PARAMETER naming first and count) and
 * count <= max_particles (RBF_IO_ERR_TOO_LARGE); for whole sets [0, total). */
rbf_status io_range_apply(io_range *r, unsigned long long total, const rbf_read_options *opt,
                          rbf_io_error *err);
rbf_status io_read_rbfp_range(io_source *src, const rbf_read_options *opt, io_range *r,
                              rbf_particle_data *out, rbf_io_error *err);
rbf_status io_read_npy_range(io_source *src, const char *path, const rbf_read_options *opt,
                             io_range *r, rbf_particle_data *out, rbf_io_error *err);
rbf_status io_read_hdf5_range(const char *path, const rbf_read_options *opt, io_range *r,
                              rbf_particle_data *out, rbf_io_error *err);
rbf_status io_read_xtc(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                       rbf_io_error *err);
rbf_status io_read_poscar(io_source *src, const rbf_read_options *opt, rbf_particle_data *out,
                          rbf_io_error *err);
rbf_status io_read_xdatcar(io_source *src, const rbf_read_options *opt,
                           rbf_particle_data *out, rbf_io_error *err);
/* AMBER NetCDF from path, or from data (size bytes) when data is set (path names it). */
rbf_status io_read_netcdf(const char *path, const void *data, size_t size,
                          const rbf_read_options *opt, rbf_particle_data *out,
                          rbf_io_error *err);
rbf_status io_netcdf_frames(const char *path, size_t *frames, rbf_io_error *err);
/* An HDF5 snapshot: every piece of a multi-file one (read_hdf5_pieces.c), each read
 * by io_read_hdf5_file, which reads one file (read_hdf5.c). */
rbf_status io_read_hdf5(const char *path, const rbf_read_options *opt, rbf_particle_data *out,
                        rbf_io_error *err);
rbf_status io_read_hdf5_file(const char *path, const rbf_read_options *opt,
                             rbf_particle_data *out, rbf_io_error *err);
/* The pieces of the snapshot path belongs to (NumFilesPerSnapshot), 1 for a
 * one-file snapshot or a header that cannot be read (its reader says why). */
long long io_hdf5_pieces(const char *path, int part_type);
/* 1 if path names no file but is the STEM of a multi-file snapshot whose piece
 * STEM.0.hdf5 (or .0.h5) exists: its name goes into first (size bytes). */
int io_hdf5_first_piece(const char *path, char *first, size_t size);

/* ------------------------------------------------------ Phi samples (field_sample.c)
 * rbf_phi_sample's steps, shared with the sampling of particles spread over
 * holders (field_sample_shared.c). */
/* Widens the support box [lo, hi] by the sampler's margin; the step along rays. */
float io_phi_step(double lo[3], double hi[3], int max_steps);
/* Samples data through camera in the box [box_lo, box_hi] (NULL: data's own
 * support box): the nonzero Phi into out, or with dense set every sample's Phi
 * into its slot (max_steps + 2 slots per ray, num_fields doubles each). */
rbf_status io_phi_run(const rbf_particle_data *data, const rbf_camera *camera, int width,
                      int height, float sigma, float kappa, int res, int max_steps,
                      const double box_lo[3], const double box_hi[3], rbf_phi_samples *out,
                      double *dense, rbf_io_error *err);
/* Appends one sample to s (capacity *cap); 0 when out of memory. */
int io_phi_push(rbf_phi_samples *s, size_t *cap, float v, uint32_t ray, uint32_t field);

#endif
