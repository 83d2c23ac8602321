/* rbfvol: direct volume rendering of Gaussian radial basis functions on CPUs.
 *
 * Method: Knoll et al., "RBF Volume Ray Casting on Multicore and Manycore CPUs",
 * EuroVis 2014. The conventions (field, samples, classification, blending, the
 * reference) are defined in docs/conventions.md; they are restated briefly next
 * to each parameter.
 *
 * Life cycle (OSPRay-like):
 *   rbf_scene_create -> rbf_scene_set_* -> rbf_scene_commit (builds the BVH)
 *   -> rbf_render (many times, any parameters) -> rbf_scene_release.
 * Every setter COPIES the caller's array; the caller may free it on return.
 * Every function returns RBF_OK or an error code; rbf_last_error() gives a
 * readable message (thread-local) naming the offending argument. On error the
 * scene is left exactly as it was. */
#ifndef RBFVOL_H
#define RBFVOL_H

#include <stddef.h>
#include <stdint.h>

/* Everything declared in the public headers is exported from the shared
 * library; everything else is built hidden (-fvisibility=hidden). */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* The library's version, "major.minor.patch". The headers' version is in
 * <rbfvol_version.h> (RBFVOL_VERSION_MAJOR/MINOR/PATCH/STRING, RBFVOL_VERSION). */
const char *rbf_version(void);

typedef enum rbf_status {
    RBF_OK = 0,
    RBF_ERR_NULL_ARGUMENT,        /* a required pointer is NULL */
    RBF_ERR_NO_PARTICLES,         /* N = 0, or commit/render without positions */
    RBF_ERR_NONFINITE_POSITION,   /* NaN or Inf in a position */
    RBF_ERR_NONFINITE_VALUE,      /* NaN or Inf in a particle value */
    RBF_ERR_BAD_RADIUS,           /* radius <= 0 or non-finite */
    RBF_ERR_BAD_FIELD_ID,         /* field id >= number of fields, or 0 fields */
    RBF_ERR_SIZE_MISMATCH,        /* an array's length differs from the positions' */
    RBF_ERR_BAD_DT,               /* dt <= 0 or non-finite */
    RBF_ERR_BAD_SIGMA,            /* sigma <= 0 or non-finite */
    RBF_ERR_BAD_KAPPA,            /* kappa <= 0 or non-finite */
    RBF_ERR_BAD_PARAMETER,        /* any other render/build parameter out of range */
    RBF_ERR_BAD_IMAGE_SIZE,       /* width or height 0, or too large to allocate */
    RBF_ERR_BAD_TRANSFER_FUNCTION,/* unordered / non-finite / too few control points */
    RBF_ERR_BAD_CAMERA,           /* eye = look-at, up parallel to view, bad fov/height */
    RBF_ERR_NOT_COMMITTED,        /* render before commit, or scene changed since */
    RBF_ERR_OUT_OF_MEMORY,        /* an allocation failed */
    RBF_ERR_ISA_UNSUPPORTED,      /* requested SIMD backend not supported by this CPU/OS */
    RBF_ERR_BVH_BUILD,            /* Embree failed to build the BVH */
    RBF_ERR_THREAD,               /* a worker thread could not be started */
    RBF_STATUS_COUNT,             /* 20: one past the core library's codes */

    /* Returned by rbfvol_io (readers, selections, colour maps; rbfvol_io.h says
     * which function returns which). The numbers are fixed: compiled callers
     * compare against them. */
    RBF_IO_ERR_OPEN = 64,         /* cannot open or read the file (reason from errno) */
    RBF_IO_ERR_FORMAT = 65,       /* not this format: wrong magic, unsupported version/dtype */
    RBF_IO_ERR_PARSE = 66,        /* a line or field is malformed (bad number, ragged row) */
    RBF_IO_ERR_TRUNCATED = 67,    /* the file ends before the data its header promises */
    RBF_IO_ERR_ENCODING = 68,     /* a text file holds bytes that are not UTF-8, or NUL */
    RBF_IO_ERR_UNKNOWN_ELEMENT = 69, /* element symbol (or its radius) not in the tables */
    RBF_IO_ERR_MISSING = 70,      /* a requested column, dataset, model or frame is absent */
    RBF_IO_ERR_TOO_LARGE = 71,    /* a count exceeds the file's size or max_particles */
    RBF_IO_ERR_SELECTION = 72,    /* a selection string is malformed, names data the file
                                     lacks, or selects nothing */

    /* Returned by rbfvol_image (rbfvol_image.h). */
    RBF_IMAGE_ERR_FORMAT = 80,    /* unknown file extension or format */
    RBF_IMAGE_ERR_WRITE = 81      /* the file could not be created, written, flushed or
                                     renamed (reason from errno) */
} rbf_status;
/* One past the largest code: every status is in [0, RBF_STATUS_END). Values in
 * between that are no code (20..63, 73..79) are named "unknown status N". */
#define RBF_STATUS_END 82

/* Message describing the last error returned on the calling thread ("" if none).
 * Every failing function of rbfvol, rbfvol_io and rbfvol_image sets it, starting
 * with the code's name: "RBF_ERR_BAD_DT: dt = -1 must be > 0",
 * "RBF_IO_ERR_PARSE: atoms.xyz:3: ...". */
const char *rbf_last_error(void);
/* Stable symbolic name of any status code of the three libraries, e.g.
 * "RBF_ERR_BAD_DT", "RBF_IO_ERR_PARSE", "RBF_IMAGE_ERR_WRITE". A value that is
 * no code gives "unknown status N" (in a per-thread buffer that the next such
 * call overwrites). */
const char *rbf_status_name(rbf_status status);
/* The code a name as rbf_status_name spells it stands for; RBF_ERR_BAD_PARAMETER
 * (and *out unchanged) for a name that is no code. */
rbf_status rbf_status_from_name(const char *name, rbf_status *out);
/* Sets the message rbf_last_error() returns on the calling thread (printf-style,
 * used as given: no status name is prepended) and returns status. For libraries
 * layered on rbfvol (rbfvol_image reports through it) and for callers' own checks. */
rbf_status rbf_set_error(rbf_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* ---------------------------------------------------------------- backends */
typedef enum rbf_isa {
    RBF_ISA_AUTO = 0, /* widest backend the CPU and OS support; RBFVOL_ISA overrides */
    RBF_ISA_SCALAR,   /* 1 lane, the reference for the SIMD backends */
    RBF_ISA_SSE,      /* 4 lanes, SSE4.1 */
    RBF_ISA_AVX2,     /* 8 lanes, AVX2 + FMA */
    RBF_ISA_AVX512,   /* 16 lanes, AVX-512F + DQ */
    RBF_ISA_COUNT
} rbf_isa;

/* Lower-case name ("scalar", "sse", "avx2", "avx512", "auto"). */
const char *rbf_isa_name(rbf_isa isa);
/* Parses a name as above; returns RBF_ERR_BAD_PARAMETER for an unknown one. */
rbf_status rbf_isa_from_name(const char *name, rbf_isa *out);
/* 1 if this CPU and OS can run the backend (cpuid + xgetbv), else 0. */
int rbf_isa_supported(rbf_isa isa);
/* The backend RBF_ISA_AUTO resolves to (honours the RBFVOL_ISA environment variable;
 * an unknown or unsupported name there is an error). */
rbf_status rbf_isa_resolve(rbf_isa requested, rbf_isa *out);
/* Lanes and packet shape (rays wide x high) of a backend. */
void rbf_isa_packet_shape(rbf_isa isa, int *lanes, int *width, int *height);

/* ------------------------------------------------------------------ scenes */
typedef struct rbf_scene rbf_scene;

typedef enum rbf_bvh_quality {
    RBF_BVH_LOW = 0,    /* Embree Morton-code build over the particles */
    RBF_BVH_MEDIUM,     /* Morton cells of <= leaf particles, SAH above them (default; fastest) */
    RBF_BVH_HIGH        /* binned SAH over the particles; never spatial splits */
} rbf_bvh_quality;

rbf_status rbf_scene_create(rbf_scene **out);
void rbf_scene_release(rbf_scene *scene); /* NULL is a no-op */

/* The representable range (checked by the setters, commit and render, each
 * refusal naming the particle or argument): rendering runs in float relative to
 * the scene centre (computed in double), so what matters is the scene's own
 * extent, not its distance from the origin.
 *   |coordinate| <= RBF_COORD_MAX     positions, camera eye and look_at
 *   extent <= RBF_EXTENT_MAX          hi - lo of the particle centres, per axis
 *   RBF_RADIUS_MIN <= r <= RBF_RADIUS_MAX
 *   kappa * sum_i |k_i| <= RBF_FIELD_MAX   no partial sum of the field overflows
 *   kappa * sqrt(2 pi) * sum_i |k_i| r_i <= RBF_COLUMN_MAX   projection mode: no
 *                                     column density (line integral) overflows; with
 *                                     the smooth kernel both sums are also multiplied
 *                                     by its scale 1 / (1 - e^(-sigma^2/2)); refused
 *                                     as RBF_ERR_BAD_KAPPA, naming the quantity
 *   |colour| <= 1e6                   transfer functions' RGB
 * Extinction (A times opacity_scale) above RBF_TAU_MAX is taken as RBF_TAU_MAX:
 * opaque within any step longer than 1e-28. */
#define RBF_COORD_MAX 1e30
#define RBF_EXTENT_MAX 1e18
#define RBF_RADIUS_MIN 1e-18
#define RBF_RADIUS_MAX 1e18
#define RBF_FIELD_MAX 1e38
#define RBF_COLUMN_MAX 1e38
#define RBF_TAU_MAX 1e30
/* rbf_render_params.target_error's smallest value, a float: 1e-6 itself
 * (9.9999997e-7 as a float) is accepted, the float below it is not. */
#define RBF_TARGET_ERROR_MIN 1e-6f

/* n particle centres, xyz interleaved (3n floats). Replaces any earlier positions;
 * per-particle radii/values/fields of a different length must be set again. */
rbf_status rbf_scene_set_positions(rbf_scene *scene, const float *xyz, size_t n);
/* The same from doubles: data far from the origin (galaxy coordinates, large MD
 * boxes, a cloud 1e9 from the origin) keeps its float precision relative to the
 * scene centre, so it renders like the same cloud at the origin. */
rbf_status rbf_scene_set_positions_d(rbf_scene *scene, const double *xyz, size_t n);
/* One radius for all particles (default 1), or one per particle. */
rbf_status rbf_scene_set_radius(rbf_scene *scene, float radius);
rbf_status rbf_scene_set_radii(rbf_scene *scene, const float *radii, size_t n);
/* One value k for all particles (default 1), or one per particle (any sign, finite). */
rbf_status rbf_scene_set_value(rbf_scene *scene, float value);
rbf_status rbf_scene_set_values(rbf_scene *scene, const float *values, size_t n);
/* Field ids in [0, num_fields); NULL ids with num_fields = 1 clears them (one field). */
rbf_status rbf_scene_set_fields(rbf_scene *scene, const uint32_t *ids, size_t n,
                                uint32_t num_fields);
/* A per-particle attribute a_i (finite), for colouring by attribute
 * (rbf_render_params.attribute_colormap); NULL with n = 0 removes it. */
rbf_status rbf_scene_set_attribute(rbf_scene *scene, const float *attribute, size_t n);
/* BVH build options: quality and maximum particles per leaf (1..32, default 32:
 * leaves are filtered 16 particles at a time, so big leaves are cheap and make
 * a small tree; rbfbench --sweep leaf-size measures it). */
rbf_status rbf_scene_set_bvh_options(rbf_scene *scene, rbf_bvh_quality quality,
                                     int max_leaf_size);
/* Threads rbf_scene_commit uses (0, the default: one per core), Embree's
 * builder included. The tree and the particles' order are the same for any
 * thread count. */
rbf_status rbf_scene_set_build_threads(rbf_scene *scene, int threads);
/* keep = 1 (default): the setters' copies stay after commit, so one attribute
 * can be replaced and the scene re-committed. keep = 0: each successful commit
 * frees them (rbf_scene_info.staged_bytes becomes 0; 12 B/particle for float
 * positions, 24 for doubles, + 4 per radius/value/field id). What it gives up:
 * a later commit needs every dropped array set again (positions, and the
 * per-particle radii/values/fields it had, or their constant setters); until
 * then rbf_scene_commit refuses with RBF_ERR_NO_PARTICLES naming the missing
 * array. The committed scene renders exactly as with keep = 1. */
rbf_status rbf_scene_set_keep_staged(rbf_scene *scene, int keep);
/* The point commit stores positions relative to (in double; they are then
 * floats): by default the middle of the particles' box. Scenes that must
 * render bit-compatibly with another scene of the same data (the bricks of a
 * distributed render) pass that scene's centre, so that particles and samples
 * round alike. NULL restores the default. Needs a commit. */
rbf_status rbf_scene_set_center(rbf_scene *scene, const double center[3]);
/* Validates that all arrays agree, centres the data, builds the BVH. */
rbf_status rbf_scene_commit(rbf_scene *scene);

typedef struct rbf_scene_info {
    size_t num_particles;
    uint32_t num_fields;
    int per_particle_radius, per_particle_value;
    double center[3];           /* positions are stored relative to this */
    float bounds_lo[3], bounds_hi[3]; /* box of the particle centres (world) */
    float max_radius;
    size_t bvh_nodes, bvh_leaves, bvh_depth;
    size_t bytes;               /* memory the renderer reads: committed particles + BVH */
    size_t staged_bytes;        /* the setters' copies in the caller's order, kept so
                                   any one attribute can be replaced and re-committed */
    double build_ms;            /* last BVH build wall time */
    unsigned builds;            /* number of BVH builds so far */
} rbf_scene_info;
rbf_status rbf_scene_get_info(const rbf_scene *scene, rbf_scene_info *info);

/* ------------------------------------------------------------------ camera */
typedef enum rbf_projection { RBF_PERSPECTIVE = 0, RBF_ORTHOGRAPHIC } rbf_projection;

typedef struct rbf_camera {
    rbf_projection projection;
    double eye[3], look_at[3], up[3];
    double fovy_degrees;   /* perspective: vertical field of view, (0, 180) */
    double height;         /* orthographic: world height of the view, > 0 */
} rbf_camera;

/* A perspective camera (fovy 45 degrees) at eye (0, 0, 5) looking at the
 * origin, up +y, orthographic height 2. It frames the origin, not your data:
 * a scene far from the origin renders an empty (background) image with
 * RBF_OK. Use rbf_camera_fit_scene (or rbf_camera_fit) for a first view. */
rbf_camera rbf_camera_default(void);

/* ---------------------------------------------------------------- camera fit */
/* What a fitted view looks like. The fit frames spheres (the particles'
 * supports, centre c_i and radius sigma r_i): looking along -direction with
 * up, it places look_at and the eye so that the spheres' extent on the image
 * (their exact silhouettes, perspective included) fits the frame shrunk by
 * fill, touching it on one axis: the covered pixels span fill of the image
 * width or height, whichever limits, centred. fill 0.85 leaves a 7.5 % margin
 * on each side of that axis. Far outliers are left out of the framing unless
 * keep_outliers: a sphere is one when its centre is farther from the median
 * centre than 4 times the 95th percentile of those distances (clouds with
 * more than 5 % far points keep them all). */
typedef struct rbf_camera_fit_spec {
    rbf_projection projection;
    double direction[3]; /* from the framed centre towards the eye, length > 0 */
    double up[3];        /* image up, not parallel to direction */
    double fovy_degrees; /* perspective: (0, 180) */
    double fill;         /* (0, 1] */
    double aspect;       /* image width / height, > 0 */
    int keep_outliers;   /* 1: frame every sphere */
} rbf_camera_fit_spec;

/* The "iso" view (rbf_camera_fit_view), perspective fovy 40, fill 0.85,
 * aspect 1, far outliers left out. */
rbf_camera_fit_spec rbf_camera_fit_spec_default(void);

/* Sets spec's direction, up and projection to a named view: "iso" (oblique,
 * perspective, from (0.50, 0.38, 0.78) with up +y), or the axis views "x",
 * "-x", "y", "-y", "z", "-z" (orthographic, the eye on that side of the data
 * looking back: "z" shows x right, y up; "x" and "-x" have up +y; "y" has up
 * -z and "-y" up +z, so x points right). up, if not NULL, replaces the view's
 * up; "iso" then turns its direction with the rotation taking +y to up, so a
 * z-up data set gets the same oblique look. RBF_ERR_BAD_PARAMETER for an
 * unknown name, RBF_ERR_BAD_CAMERA for an up that is zero, non-finite or
 * parallel to the view. */
rbf_status rbf_camera_fit_view(const char *name, const double up[3], rbf_camera_fit_spec *spec);

/* Fits *camera to n spheres: centres xyz (3n floats), radii sigma * radii[i]
 * (radii NULL: sigma * radius for all). *outliers (may be NULL) receives the
 * number left out. Arguments are checked (NULL pointers, n = 0, non-finite
 * centres, negative or non-finite radii, sigma, and every spec field) with a
 * message naming the one at fault. */
rbf_status rbf_camera_fit(size_t n, const float *xyz, const float *radii, float radius,
                          float sigma, const rbf_camera_fit_spec *spec, rbf_camera *camera,
                          size_t *outliers);

/* The axis-aligned box [lo, hi] of the spheres rbf_camera_fit frames: centres
 * xyz (3n floats), radii sigma * radii[i] (radii NULL: sigma * radius), with
 * the same far outliers left out unless keep_outliers (the count in
 * *outliers, may be NULL). The box the fit sees, for tools that sample the
 * data through a fitted view (rbf_phi_sample in rbfvol_io.h). Arguments are
 * checked as rbf_camera_fit checks them; lo and hi must not be NULL. */
rbf_status rbf_support_box(size_t n, const float *xyz, const float *radii, float radius,
                           float sigma, int keep_outliers, double lo[3], double hi[3],
                           size_t *outliers);

/* rbf_camera_fit and rbf_support_box of particles shared by several holders
 * (the ranks of an MPI job, each holding some rows of one array of n_total
 * particles), with the same result bit for bit as one call on the whole array.
 * The fit reads the whole data only through every stride-th centre (the outlier
 * rule's medians) and through minima, maxima and counts over the particles it
 * keeps, which combine exactly in any order. So:
 *   1. every holder sends the centres of its rows whose global index is a
 *      multiple of rbf_fit_sample_stride(n_total), in global order, to one
 *      holder, which calls rbf_fit_cut_from_sample and shares the cut;
 *   2. every holder calls rbf_fit_extent_of on its rows; the extents combine by
 *      rbf_fit_extent_merge (lo: minimum, hi and wedge: maximum, left: sum);
 *   3. a perspective camera fit: every holder calls rbf_fit_wedge_of with the
 *      combined extent, and the wedges combine the same way (maximum);
 *   4. rbf_fit_finish makes the camera from the combined extent; a support box
 *      (spec NULL in step 2) is the combined extent's lo and hi.
 * A holder may have no rows (n = 0, xyz NULL). */
typedef struct rbf_fit_cut {
    double center[3]; /* the sample's median centre */
    double cut2;      /* a centre farther than sqrt(cut2) from it is an outlier (INFINITY: none) */
} rbf_fit_cut;

typedef struct rbf_fit_extent {
    double lo[3], hi[3];     /* least and greatest sphere extent along the view's right,
                                up and back (spec NULL: along x, y, z) */
    double wedge[4];         /* perspective fit: the greatest A and B of the horizontal and
                                vertical wedge (rbf_fit_wedge_of) */
    unsigned long long left; /* outliers left out */
} rbf_fit_extent;

/* The stride of the outlier rule's sample of n_total particles (>= 1). */
size_t rbf_fit_sample_stride(size_t n_total);
/* The cut from the m sampled centres (3m floats) of n_total particles (m must be
 * the sample's size: ceil(n_total / stride)); keep_outliers 1 gives no cut. */
rbf_status rbf_fit_cut_from_sample(size_t n_total, size_t m, const float *centres,
                                   int keep_outliers, rbf_fit_cut *cut);
/* An extent with nothing in it (lo +inf, hi, wedge -inf, left 0). */
rbf_fit_extent rbf_fit_extent_empty(void);
void rbf_fit_extent_merge(rbf_fit_extent *into, const rbf_fit_extent *other);
/* One holder's n rows (checked as rbf_camera_fit checks them) into *ext (set,
 * not merged). spec NULL: the support box's axes. */
rbf_status rbf_fit_extent_of(const rbf_fit_cut *cut, const rbf_camera_fit_spec *spec, size_t n,
                             const float *xyz, const float *radii, float radius, float sigma,
                             rbf_fit_extent *ext);
/* One holder's wedge maxima into ext->wedge, given the combined extent all. */
rbf_status rbf_fit_wedge_of(const rbf_fit_cut *cut, const rbf_camera_fit_spec *spec,
                            const rbf_fit_extent *all, size_t n, const float *xyz,
                            const float *radii, float radius, float sigma, rbf_fit_extent *ext);
/* The camera from the combined extent (and wedge, for perspective);
 * RBF_ERR_NO_PARTICLES when it holds no sphere. */
rbf_status rbf_fit_finish(const rbf_camera_fit_spec *spec, const rbf_fit_extent *all,
                          rbf_camera *camera, size_t *outliers);

/* rbf_camera_fit on a committed scene's particles (RBF_ERR_NOT_COMMITTED
 * before its first commit); sigma as in rbf_render_params. */
rbf_status rbf_camera_fit_scene(const rbf_scene *scene, float sigma,
                                const rbf_camera_fit_spec *spec, rbf_camera *camera,
                                size_t *outliers);

/* --------------------------------------------------------- transfer function */
/* Piecewise-linear RGBA over control points with non-decreasing values x: a
 * value v with x[j] < v <= x[j+1] gets the interpolation on that segment;
 * values below x[0] or above x[n-1] clamp to the end colours. Two points with
 * the same x make a step (the values above it get the second colour); one
 * point is a constant. A (times the opacity scale) is the extinction
 * coefficient per unit length. Exact however steep a segment (steps nudged by
 * one ulp included). */
typedef struct rbf_tfn_point {
    float x;
    float rgba[4];
} rbf_tfn_point;

typedef struct rbf_tfn {
    const rbf_tfn_point *points; /* borrowed for the duration of rbf_render */
    int num_points;              /* >= 1; x not decreasing, all finite, A >= 0 */
} rbf_tfn;

/* --------------------------------------------------------------- rendering */
/* How each kernel term exp(-d^2 / 2r^2) is evaluated (the speed/accuracy knob;
 * rbfbench --sweep exp measures it). */
typedef enum rbf_exp_mode {
    RBF_EXP_ACCURATE = 0, /* exp2 per sample, degree-6 polynomial: <= 2 ulp */
    RBF_EXP_FAST          /* exp2 per sample, degree-3 polynomial: 1.02e-4 relative */
} rbf_exp_mode;

/* The kernel g(d) each particle adds, k_i g(d) for d = |x - x_i| <= sigma r_i
 * (docs/accuracy.md): the truncated Gaussian exp(-d^2/2r^2) (it jumps to 0 at
 * sigma r, by e^(-sigma^2/2): 13.5% of the peak at sigma = 2), or the smooth one,
 * the Gaussian minus its value at the edge rescaled to keep the peak,
 * (exp(-d^2/2r^2) - e^(-sigma^2/2)) / (1 - e^(-sigma^2/2)), continuous at sigma r. */
typedef enum rbf_kernel {
    RBF_KERNEL_GAUSSIAN = 0, /* truncated Gaussian (default) */
    RBF_KERNEL_SMOOTH
} rbf_kernel;

typedef struct rbf_render_params {
    int width, height;      /* image size in pixels (default 512 x 512) */
    float dt;               /* sample spacing along rays (world units), > 0 (default 0.5:
                               choose it from the radii, e.g. r/2) */
    float sigma;            /* kernel truncation in radii (default 2) */
    float kappa;            /* global value scale (default 1) */
    float opacity_scale;    /* multiplies the transfer functions' A (default 1) */
    float alpha_ext;        /* early termination opacity in (0, 1]; 1 disables (default 0.99);
                               0 is refused: every ray would stop before its first sample */
    int buffer_len;         /* samples per ray per pass, K (default 128, 1..4096) */
    int threads;            /* worker threads; 0 = one per core */
    int tile_size;          /* tile edge in pixels (default 32) */
    float background[4];    /* premultiplied RGBA; kept for writers, not blended here */
    rbf_isa isa;            /* backend; RBF_ISA_AUTO picks the widest supported */
    rbf_exp_mode exp_mode;
    int count_work;         /* 1: count evaluations, kernel slots and particles into the
                               stats (default 0: the counting costs 5-10% of a frame;
                               samples, nodes and passes are always counted) */
    rbf_kernel kernel;      /* kernel shape (default RBF_KERNEL_GAUSSIAN) */
    /* Shading (off by default): per field, the normal n = -grad Phi / |grad Phi| from the
     * analytic gradient (summed in the same pass as Phi) lights the field's colour c:
     * c (ambient + diffuse max(0, n.l)) + specular max(0, n.h)^shininess, with one
     * directional light l and h = normalize(l - ray direction). Where |grad Phi| <=
     * 1e-3 |Phi| / (the largest radius) the sample keeps c unlit (no defined normal). */
    int lighting;           /* 1 on, 0 off (default) */
    float light_dir[3];     /* towards the light, world space, any length; all 0 (default):
                               a headlight, from the eye along the view axis */
    float ambient, diffuse, specular; /* >= 0, finite (defaults 0.25, 0.75, 0.3) */
    int shininess;          /* Blinn-Phong exponent, 1..1024 (default 24) */
    /* Colour by attribute (off by default): with a scene attribute a_i
     * (rbf_scene_set_attribute), field m's colour at x is this map's RGB (its own A is
     * unused) at the kernel-weighted attribute sum k_i g_i a_i / sum k_i g_i over
     * field m's particles, clamped to the map's value range; opacity still comes from
     * Phi_m through the field's transfer function. */
    const rbf_tfn *attribute_colormap; /* NULL: off (default); borrowed during rendering */
    /* Fields shown: bit m shows field m (m < 64); 0 (default) shows every field. A
     * hidden field costs no kernel evaluations; changing the set needs no commit. */
    uint64_t visible_fields;
    /* Opaque spheres (off by default): particle i is also a ball of radius
     * sphere_scale * r_i, found by the same BVH. A ray's first hit at t_hit (t >= 0;
     * from inside a ball, its far side) ends its volume integration (samples with
     * t < t_hit are taken) and the ball's colour, shaded by Blinn-Phong with the
     * lighting parameters above (light_dir, ambient, diffuse, specular, shininess;
     * whether or not `lighting` is on), is composited behind: C += (1 - A) c, A = 1.
     * With a transparent transfer function this is the classic ball rendering. */
    float sphere_scale;         /* s in (0, sigma]; 0 = no spheres (default) */
    uint64_t sphere_fields;     /* bit m: field m's particles are balls; 0 (default) = every
                                   field (independent of visible_fields) */
    const float *sphere_colors; /* 3 linear RGB in [0, inf) per scene field; NULL (default):
                                   each field's transfer-function colour at its last point */
    float target_error;     /* > 0: rbf_render chooses sigma, dt, alpha_ext and exp_mode for
                               this max abs error of the image (in [RBF_TARGET_ERROR_MIN, 1]; see
                               rbf_plan_target_error); 0: off (default) */
    /* Adaptive steps (off by default): > 1: a ray's step grows with the pixel footprint at
     * its distance and as its transmittance falls, to at most this many times dt (rounded
     * down to a power of 3: 3, 9, 27, ...; in [1, 10000]), samples staying on the grid
     * (k + 1/2) dt (docs/accuracy.md "Adaptive steps"); 0 or 1: every sample (default) */
    float adaptive_steps;
    /* Amplitude-aware truncation (off by default): in (0, 1): particle i's support ends
     * where kappa |k_i| times its kernel falls below this times its field's transfer-
     * function range (x_last - x_first), at most at sigma r_i; fainter particles reach
     * less far or, below it at their peak, nowhere (docs/accuracy.md); 0: off */
    float amplitude_tolerance;
} rbf_render_params;

rbf_render_params rbf_render_params_default(void);

/* ------------------------------------------------------ named parameters */
/* One table of every render parameter (the fields of rbf_render_params above,
 * but the pointers and the background) and the scene's BVH options, owned by the
 * library: rbf_render_params_default and the range checks of the render calls
 * are built from it, and front ends read the names, defaults and ranges here
 * instead of restating them (docs/library.md "Parameters" is generated from it). */
typedef enum rbf_param_type {
    RBF_PARAM_INT,    /* int */
    RBF_PARAM_FLOAT,  /* float (always finite) */
    RBF_PARAM_BOOL,   /* int, 0 or 1 */
    RBF_PARAM_ENUM,   /* an enum, named by names[value] */
    RBF_PARAM_FLOAT3, /* float[3] */
    RBF_PARAM_MASK    /* uint64_t bit set of field ids */
} rbf_param_type;

/* Modes that read a parameter (rbf_param_info.modes). */
#define RBF_PARAM_VOLUME 1u     /* rbf_render */
#define RBF_PARAM_PROJECTION 2u /* rbf_render_projection */
#define RBF_PARAM_SCENE 4u      /* a scene option (rbf_scene_set_bvh_options), not a render one */

typedef struct rbf_param_info {
    const char *key;            /* the rbf_render_params field, e.g. "sigma" */
    rbf_param_type type;
    double default_value;       /* every component's, for FLOAT3; the value, for ENUM */
    double min, max;            /* accepted range (for ENUM, 0 .. num_names - 1) */
    int min_exclusive, max_exclusive;
    int zero_is_off;            /* 0 is accepted too, and turns the feature off */
    unsigned modes;             /* RBF_PARAM_VOLUME | RBF_PARAM_PROJECTION | RBF_PARAM_SCENE */
    const char *const *names;   /* ENUM: the value names; else NULL */
    int num_names;
    const char *doc;            /* one line */
} rbf_param_info;

int rbf_param_count(void);
/* Row index (0 .. rbf_param_count() - 1); NULL outside. */
const rbf_param_info *rbf_param_at(int index);
/* The row of a key; NULL for an unknown one. */
const rbf_param_info *rbf_param_find(const char *key);
/* The accepted values in words ("in (0, 1000]", "0 (off) or in [1e-06, 1]",
 * "accurate or fast"); returns what snprintf returns. */
int rbf_param_range_text(const rbf_param_info *info, char *buf, size_t size);
/* RBF_OK if value is accepted by the row; else the row's code (RBF_ERR_BAD_SIGMA,
 * RBF_ERR_BAD_DT, RBF_ERR_BAD_KAPPA, RBF_ERR_BAD_IMAGE_SIZE or RBF_ERR_BAD_PARAMETER)
 * with the message "NAME = VALUE must be RANGE", NAME being name (a front end's own
 * spelling, e.g. "--sigma") or, when NULL, the key. Floats compare in float. */
rbf_status rbf_param_check_value(const rbf_param_info *info, double value, const char *name);
/* Checks every row the modes read (shading coefficients only with lighting or
 * balls on); the first refused one's code and message. */
rbf_status rbf_params_check(const rbf_render_params *params, unsigned modes);
/* Sets one parameter from text: a number, 0/1/true/false/on/off, an enum name,
 * "x,y,z", or a field-id list "0,2" ("all" or "" = 0). An unknown key, a scene
 * option, text that does not parse or a value out of range is refused with a
 * message naming the key; *params is then unchanged. */
rbf_status rbf_params_set(rbf_render_params *params, const char *key, const char *value);
/* The same for a number (bindings, scene files): INT, BOOL and ENUM rows take
 * integers; a FLOAT3 row sets every component; refused as rbf_params_set. */
rbf_status rbf_params_set_number(rbf_render_params *params, const char *key, double value);
/* A numeric row's value in *out (component 0..2 of a FLOAT3 row, else 0; a MASK
 * as its bits' number). */
rbf_status rbf_params_get(const rbf_render_params *params, const char *key, int component,
                          double *out);
/* Copies one row's value (every component) from src to dst. */
rbf_status rbf_params_copy(rbf_render_params *dst, const rbf_render_params *src, const char *key);

/* Names of the BVH qualities ("low", "medium", "high") and camera projections
 * ("perspective", "orthographic"); parsing an unknown name is RBF_ERR_BAD_PARAMETER. */
const char *rbf_bvh_quality_name(rbf_bvh_quality quality);
rbf_status rbf_bvh_quality_from_name(const char *name, rbf_bvh_quality *out);
const char *rbf_projection_name(rbf_projection projection);
rbf_status rbf_projection_from_name(const char *name, rbf_projection *out);

/* "accurate", "fast"; parsing an unknown name is RBF_ERR_BAD_PARAMETER. */
const char *rbf_exp_mode_name(rbf_exp_mode mode);
rbf_status rbf_exp_mode_from_name(const char *name, rbf_exp_mode *out);
/* "gaussian", "smooth"; parsing an unknown name is RBF_ERR_BAD_PARAMETER. */
const char *rbf_kernel_name(rbf_kernel kernel);
rbf_status rbf_kernel_from_name(const char *name, rbf_kernel *out);

typedef struct rbf_framebuffer rbf_framebuffer;
/* Float RGBA, linear, premultiplied, row 0 at the top. */
rbf_status rbf_framebuffer_create(int width, int height, rbf_framebuffer **out);
void rbf_framebuffer_release(rbf_framebuffer *fb);
const float *rbf_framebuffer_pixels(const rbf_framebuffer *fb); /* 4*w*h floats */
void rbf_framebuffer_size(const rbf_framebuffer *fb, int *width, int *height);

typedef struct rbf_render_stats {
    double ms;                     /* wall time of the frame */
    rbf_isa isa;                   /* backend that ran */
    int threads;
    uint64_t samples;              /* ray samples taken (blended, or skipped as empty) */
    /* the next four only with params.count_work (else 0) */
    uint64_t evaluations;          /* particle-sample kernel evaluations inside a support */
    uint64_t kernel_slots;         /* lane-sample slots the kernel computed (evaluations /
                                      kernel_slots is the SIMD mask efficiency) */
    uint64_t kernel_rows_reached;  /* (particle, packet, sample row) triples where the
                                      particle reached some lane: evaluations /
                                      (kernel_rows_reached x lanes) is the best mask
                                      efficiency this packet shape allows (a kernel
                                      computing no row that no lane needs) */
    uint64_t particles_visited;    /* (group, pass, particle) triples: particles that
                                      reached a sample of some packet of a group of 2 x 2
                                      packets in a pass */
    uint64_t nodes_visited;        /* (group, pass, node) triples entered */
    uint64_t passes;               /* packet passes (windows) */
    /* how the frame was made, so that a saved image can be reproduced */
    rbf_kernel kernel;
    float sigma, dt, alpha_ext;
    rbf_exp_mode exp_mode;
    double predicted_error;        /* with params.target_error: the plan's prediction, else 0 */
    int adaptive_steps;            /* the largest step factor adaptive steps used (1: fixed dt) */
} rbf_render_stats;

/* Renders one frame. tfns has one transfer function per field (num_tfns must
 * equal the scene's number of fields). fb must match params->width x height.
 * stats may be NULL. */
rbf_status rbf_render(const rbf_scene *scene, const rbf_camera *camera,
                      const rbf_tfn *tfns, int num_tfns,
                      const rbf_render_params *params, rbf_framebuffer *fb,
                      rbf_render_stats *stats);

/* The direct-method reference: every sample evaluated in double precision by
 * summing all particles whose support contains it (found with a uniform grid,
 * not the BVH). Early termination only if params->alpha_ext < 1. Slow. Writes
 * float RGBA to fb like rbf_render. */
rbf_status rbf_render_reference(const rbf_scene *scene, const rbf_camera *camera,
                                const rbf_tfn *tfns, int num_tfns,
                                const rbf_render_params *params, rbf_framebuffer *fb);

/* ------------------------------------------------------------ target error */
/* What rbf_plan_target_error chose and why (docs/accuracy.md "Target error"). */
typedef struct rbf_error_plan {
    double target;      /* params.target_error */
    double predicted;   /* truncation + step + termination: the predicted max abs error */
    double truncation;  /* sigma's pilot difference from sigma = 6 */
    double step;        /* 2 x the pilot difference between dt and dt/2 */
    double termination; /* 1 - alpha_ext (exact bound) */
    float dt, sigma, alpha_ext;
    rbf_exp_mode exp_mode;
    int pilot_renders, pilot_width, pilot_height;
    double min_radius;  /* the smallest radius on screen (of a particle some ray of the
                           image passes within sigma radii of): the first dt is half of it */
    /* the pilots' work summed, with params.count_work (else 0): compare with a frame's
       rbf_render_stats to see what planning costs */
    uint64_t pilot_evaluations, pilot_kernel_slots, pilot_samples;
    /* what the plan was made for, which rbf_error_plan_still_valid compares */
    int width, height;          /* the image's size */
    uint64_t fingerprint;       /* of the transfer functions and the parameters the plan keeps */
    size_t num_particles;
    uint32_t num_fields;
    double extent;              /* diagonal of the box of the particle centres */
    double max_radius, abs_value_sum, abs_column_sum; /* sum |k_i| and sum |k_i| r_i */
    double footprint;           /* a pixel's width at the centre of that box (world units) */
} rbf_error_plan;

/* Chooses alpha_ext, exp_mode, sigma and dt for params->target_error (the
 * max abs error of the premultiplied RGBA image against the converged image:
 * fine step, practically untruncated Gaussian, no early termination), from
 * exact bounds and pilot renders of this scene, camera and transfer
 * functions at a small resolution. *out is *params with those four set and
 * target_error 0; render with it to skip re-planning at every frame. */
rbf_status rbf_plan_target_error(const rbf_scene *scene, const rbf_camera *camera,
                                 const rbf_tfn *tfns, int num_tfns, const rbf_render_params *params,
                                 rbf_render_params *out, rbf_error_plan *plan);

/* Whether `plan` (from rbf_plan_target_error) still holds for this scene, camera,
 * transfer functions and params (as given to the planner, target_error set), so that
 * the frames of a trajectory or an orbit render its settings without planning again
 * (docs/accuracy.md "Reusing a plan"). *valid = 1 when: the image size, the transfer
 * functions and every parameter but the four the plan sets are the same; the scene has
 * as many particles and fields; its box of centres (diagonal), largest radius, sum |k_i|
 * and sum |k_i| r_i are each within RBF_PLAN_TOLERANCE (relative) of the planned ones;
 * a pixel's width at the box centre is too (camera distance, field of view, zoom); and
 * no particle smaller than the plan's smallest radius on screen is reached by a ray
 * (dt was chosen from it). Else *valid = 0 and *reason (if not NULL) names the first
 * rule that failed (a static string). Costs a pass over the radii below that radius. */
#define RBF_PLAN_TOLERANCE 0.05
rbf_status rbf_error_plan_still_valid(const rbf_error_plan *plan, const rbf_scene *scene,
                                      const rbf_camera *camera, const rbf_tfn *tfns,
                                      int num_tfns, const rbf_render_params *params, int *valid,
                                      const char **reason);

/* ------------------------------------------------------------- projection */
/* Projection mode (docs/accuracy.md): per pixel and field, the line integral
 * P_m = integral over t >= 0 of Phi_m(o + t d) (column density), exact per
 * particle in closed form with erf (a support holding the ray's start is
 * integrated from t = 0), no dt, on the backend's ray packets (params.isa).
 * Reads params' width, height, sigma, kappa, kernel, threads, tile_size and
 * isa; every pixel is the same on any thread count and tile size. out:
 * width * height * num_fields floats, pixel-major
 * (out[(j * width + i) * num_fields + m]). The stats report the evaluations
 * (particle-ray terms) and dt = 0. */
rbf_status rbf_render_projection(const rbf_scene *scene, const rbf_camera *camera,
                                 const rbf_render_params *params, float *out,
                                 rbf_render_stats *stats);
/* The same by summing every particle for every pixel in double, without the
 * BVH: the reference of the projection mode. Slow. */
rbf_status rbf_render_projection_reference(const rbf_scene *scene, const rbf_camera *camera,
                                           const rbf_render_params *params, double *out);
/* Maps field `field` of projection values (num_fields per pixel, fb's size)
 * through a colour map: the transfer function evaluated at the value, or at
 * log10 of it with log_scale = 1 (values <= 0 take the map's low end); A is
 * clamped to [0, 1] and the colour premultiplied by it. */
rbf_status rbf_projection_colorize(const float *values, int num_fields, int field,
                                   const rbf_tfn *colormap, int log_scale, rbf_framebuffer *fb);

/* ------------------------------------------------------------------ bricks */
/* Data-parallel rendering (docs/distributed.md): space is cut into convex
 * bricks (the leaves of a k-d tree); each brick renders its share of every
 * ray from its own particles plus ghosts, and the shares composited front to
 * back with rbf_composite_over equal rbf_render of the whole scene (to float
 * rounding; within 1 - alpha_ext with early termination). Nothing here uses
 * MPI: rbfvol_mpi.h builds on it. */
typedef struct rbf_box {
    double lo[3], hi[3]; /* world coordinates; a brick holds lo <= x < hi */
} rbf_box;

/* The box every ray of `scene` is clipped to for params->sigma: the box of
 * the particle centres grown by sigma * max radius (docs/conventions.md "Ray
 * extent"). A distributed render uses the union of all bricks' extents. */
rbf_status rbf_scene_extent(const rbf_scene *scene, float sigma, rbf_box *out);

/* Renders the brick's share of each ray: the samples t_k = (k + 1/2) dt of
 * rbf_render that lie in the ray's interval of `extent` AND in its half-open
 * interval of `brick` [t_in, t_out), so that adjacent bricks take every sample
 * exactly once. scene holds the brick's particles and its ghosts (every
 * particle whose support reaches the brick, rbf_brick_reaches); extent is the
 * global ray extent (the union of rbf_scene_extent over all bricks). Opaque
 * balls count only where their hit lies in the brick's interval. Early
 * termination is local to the brick. fb gets premultiplied RGBA (0 where no
 * sample was taken); stats as rbf_render. target_error is refused (plan once
 * with rbf_plan_target_error on the whole scene and pass its result). */
rbf_status rbf_render_brick(const rbf_scene *scene, const rbf_box *brick, const rbf_box *extent,
                            const rbf_camera *camera, const rbf_tfn *tfns, int num_tfns,
                            const rbf_render_params *params, rbf_framebuffer *fb,
                            rbf_render_stats *stats);

/* 1 if a particle at xyz (world) with support radius `support` (sigma * r)
 * reaches the brick: its distance to the box is below `support`. */
int rbf_brick_reaches(const rbf_box *brick, const double xyz[3], double support);

/* back = front over back, premultiplied RGBA floats, `pixels` pixels:
 * back = front + (1 - front.a) * back. Associative, not commutative. */
void rbf_composite_over(const float *front, float *back, size_t pixels);

/* A k-d partition of a box into bricks (leaves), numbered 0..n-1. */
typedef struct rbf_kdtree rbf_kdtree;
/* Weighted recursive bisection (ORB) of `bounds` into num_bricks bricks
 * (any count >= 1, not only powers of two): each cut splits a node's weight
 * in proportion to the bricks on either side, across the node's longest axis.
 * weights may be NULL (all 1). Deterministic. */
rbf_status rbf_kdtree_build(const double *xyz, const double *weights, size_t n, int num_bricks,
                            const rbf_box *bounds, rbf_kdtree **out);
/* The tree whose leaves are exactly these boxes, or RBF_ERR_BAD_PARAMETER
 * with a message saying why they are not a k-d partition (overlap, gap, no
 * axis-aligned cut separating them). */
rbf_status rbf_kdtree_from_boxes(const rbf_box *boxes, int num_bricks, rbf_kdtree **out);
void rbf_kdtree_release(rbf_kdtree *tree); /* NULL is a no-op */
int rbf_kdtree_num_bricks(const rbf_kdtree *tree);
rbf_status rbf_kdtree_brick(const rbf_kdtree *tree, int brick, rbf_box *out);
/* The brick holding point xyz (half-open: lo <= x < hi; points on the outer
 * faces or outside go to the nearest brick). */
int rbf_kdtree_locate(const rbf_kdtree *tree, const double xyz[3]);
/* order[0..n-1]: the bricks front to back for this camera (a valid order for
 * every ray; the same on every machine for the same inputs). */
rbf_status rbf_kdtree_visibility_order(const rbf_kdtree *tree, const rbf_camera *camera,
                                       int *order);

/* ----------------------------------------------------------- grid baseline */
/* The structured-grid baseline (docs/accuracy.md): the scene's fields
 * resampled onto a regular grid of spacing h (world units) over the
 * sigma-expanded box, each particle adding its kernel (params' sigma, kappa,
 * kernel) to the nodes of its support; then ray-cast with trilinear
 * interpolation at rbf_render's sample positions, classification, blending
 * and early termination. The grid borrows the scene: release the grid first. */
typedef struct rbf_grid rbf_grid;
typedef struct rbf_grid_info {
    int dims[3];        /* nodes per axis */
    uint32_t num_fields;
    double spacing;
    size_t bytes;       /* memory held by the grid */
    double resample_ms; /* wall time of rbf_grid_create */
} rbf_grid_info;
/* Refuses (RBF_ERR_BAD_PARAMETER) grids of more than 2^30 values. Uses
 * params->threads. */
rbf_status rbf_grid_create(const rbf_scene *scene, double spacing, const rbf_render_params *params,
                           rbf_grid **out);
void rbf_grid_release(rbf_grid *grid); /* NULL is a no-op */
rbf_status rbf_grid_get_info(const rbf_grid *grid, rbf_grid_info *out);
/* Like rbf_render, on the grid (params' sigma, kappa and kernel are those of
 * rbf_grid_create; the stats report them and count samples). */
rbf_status rbf_render_grid(const rbf_grid *grid, const rbf_camera *camera, const rbf_tfn *tfns,
                           int num_tfns, const rbf_render_params *params, rbf_framebuffer *fb,
                           rbf_render_stats *stats);

/* ------------------------------------------------------------- diagnostics */
/* The bare kernel rate of a backend: Gaussians added one at a time into an
 * L1-resident block of samples with the renderer's inner loop and exp, no
 * traversal, on `threads` threads (0 = one per core) for about `seconds`.
 * Gives lane-sample evaluations per second: the ceiling that end-to-end
 * rendering is measured against. */
rbf_status rbf_measure_kernel_rate(rbf_isa isa, rbf_exp_mode exp_mode, int threads,
                                   double seconds, double *evaluations_per_second);

#ifdef __cplusplus
}
#endif

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#endif
