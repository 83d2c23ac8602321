// rbfvol._core: the thin nanobind layer over the C API (include/rbfvol.h,
// include/rbfvol_io.h). It only accepts arrays already in the layout the C
// functions take (float32 / uint32, C-contiguous): the Python layer
// (rbfvol/scene.py) converts, so "no copy" is decided in one visible place.
// Every C status other than RBF_OK becomes rbfvol.RbfError carrying
// rbf_last_error() (read on the same thread, right after the failing call).
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <climits>
#include <cstring>
#include <ctime>
#include <mutex>
#include <new>
#include <shared_mutex>
#include <string>
#include <vector>

#include "classify.h"
#include "rbfvol.h"
#include "rbfvol_io.h"
#ifdef RBFVOL_PY_MPI
#include <mpi4py/mpi4py.h>
#include "rbfvol_mpi.h"
#endif
extern "C" {
#include "frame/framebuffer.h" // rbf_check_image_size: the size test rbf_framebuffer_create makes
}

namespace nb = nanobind;
using namespace nb::literals;

namespace {

PyObject *g_error_type = nullptr; // rbfvol._core.RbfError

// A C status turned into a C++ exception; the translator below raises RbfError.
struct rbf_exception {
    int status;
    std::string message;
};

// The Python type name of h, for messages.
std::string py_type_name(nb::handle h)
{
    return nb::cast<std::string>(nb::handle(h.type()).attr("__name__"));
}

// nb::cast<T>(v) for argument `what`: a value of the wrong type is a TypeError
// naming the argument (nanobind's own cast_error says only "std::bad_cast").
template <typename T> T arg(nb::handle v, const std::string &what, const char *expected)
{
    try {
        return nb::cast<T>(v);
    } catch (const nb::cast_error &) {
        throw nb::type_error((what + " must be " + expected + ", got " + py_type_name(v) +
                              (PyLong_Check(v.ptr()) ? " out of range" : "")).c_str());
    }
}

// An array argument cast without conversion (the package converts first).
template <typename A> A arg_array(nb::handle v, const std::string &what, const char *expected)
{
    try {
        return nb::cast<A>(v, false);
    } catch (const nb::cast_error &) {
        throw nb::type_error((what + " must be " + expected + ", got " + py_type_name(v)).c_str());
    }
}

void check(rbf_status st)
{
    if (st != RBF_OK)
        throw rbf_exception{(int)st, rbf_last_error()};
}

void check_io(rbf_status st, const rbf_io_error &err)
{
    if (st != RBF_OK) {
        char buf[600];
        throw rbf_exception{(int)st, rbf_io_error_format(&err, buf, sizeof buf)};
    }
}

// The size test of render's framebuffer (rbf_check_image_size), for any Python
// integers: one beyond C's int is refused as too large with the same status,
// not as a cast error, so every entry point reports a bad size the same way.
void check_image_size(nb::int_ width, nb::int_ height)
{
    long long v[2];
    nb::handle h[2] = {width, height};
    for (int k = 0; k < 2; ++k) {
        int overflow = 0;
        v[k] = PyLong_AsLongLongAndOverflow(h[k].ptr(), &overflow);
        if (overflow || v[k] < INT_MIN || v[k] > INT_MAX)
            throw rbf_exception{(int)RBF_ERR_BAD_IMAGE_SIZE,
                                "image size " + nb::cast<std::string>(nb::str(width)) + " x " +
                                    nb::cast<std::string>(nb::str(height)) + " exceeds " +
                                    std::to_string(RBF_MAX_IMAGE_EDGE) + " per edge"};
    }
    check(rbf_check_image_size((int)v[0], (int)v[1]));
}

// CLOCK_MONOTONIC, the clock of Python's time.monotonic() on Linux.
double monotonic_seconds()
{
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

// Framebuffers of images numpy has dropped, kept for the next render of the
// same size: a C program renders into one framebuffer again and again, and so
// does a Python loop `img = scene.render(...)` after its first two frames
// (the previous image is alive while the next renders), without allocating
// and page-faulting 16 MB per 1 MP frame. rbf_render writes every pixel, so a
// reused framebuffer holds nothing of its last frame (tested).
class framebuffer_pool {
public:
    rbf_framebuffer *acquire(int w, int h, rbf_status *status)
    {
        {
            std::lock_guard<std::mutex> lock(m_);
            for (size_t i = 0; i < free_.size(); ++i) {
                int fw, fh;
                rbf_framebuffer_size(free_[i], &fw, &fh);
                if (fw == w && fh == h) {
                    rbf_framebuffer *fb = free_[i];
                    free_.erase(free_.begin() + (long)i);
                    *status = RBF_OK;
                    return fb;
                }
            }
        }
        rbf_framebuffer *fb = nullptr;
        *status = rbf_framebuffer_create(w, h, &fb);
        return fb;
    }
    void give_back(rbf_framebuffer *fb)
    {
        rbf_framebuffer *drop = nullptr;
        {
            std::lock_guard<std::mutex> lock(m_);
            free_.push_back(fb);
            if (free_.size() > kept) {
                drop = free_.front();
                free_.erase(free_.begin());
            }
        }
        rbf_framebuffer_release(drop);
    }

private:
    static constexpr size_t kept = 2;
    std::mutex m_;
    std::vector<rbf_framebuffer *> free_;
};
framebuffer_pool g_pool;

using positions_in = nb::ndarray<const float, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
using positions_d_in = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
using floats_in = nb::ndarray<const float, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using ids_in = nb::ndarray<const uint32_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using tfn_in = nb::ndarray<const float, nb::shape<-1, 5>, nb::c_contig, nb::device::cpu>;
using image_out = nb::ndarray<nb::numpy, float, nb::ndim<3>>;

// One rbf_scene. Renders take the lock shared (the C library allows concurrent
// renders of one committed scene), changes take it exclusive (it forbids
// changing a scene while it renders). Both wait with the GIL released.
// rbf_camera_fit_spec as rbfvol.Camera.fit packs it: (projection, direction,
// up, fovy_degrees, fill, aspect, keep_outliers); the library checks each field.
nb::tuple spec_to_tuple(const rbf_camera_fit_spec &f)
{
    return nb::make_tuple((int)f.projection,
                          nb::make_tuple(f.direction[0], f.direction[1], f.direction[2]),
                          nb::make_tuple(f.up[0], f.up[1], f.up[2]), f.fovy_degrees, f.fill,
                          f.aspect, (bool)f.keep_outliers);
}

std::vector<double> vec3(nb::handle h, const char *what);

rbf_camera_fit_spec spec_from_tuple(nb::tuple t)
{
    if (t.size() != 7)
        throw nb::value_error("camera fit spec needs 7 items");
    rbf_camera_fit_spec f = rbf_camera_fit_spec_default();
    f.projection = (rbf_projection)arg<int>(t[0], "camera projection", "an integer");
    std::vector<double> d = vec3(t[1], "direction"), u = vec3(t[2], "up");
    for (int k = 0; k < 3; ++k) {
        f.direction[k] = d[k];
        f.up[k] = u[k];
    }
    f.fovy_degrees = arg<double>(t[3], "camera fovy", "a number");
    f.fill = arg<double>(t[4], "fill", "a number");
    f.aspect = arg<double>(t[5], "aspect", "a number");
    f.keep_outliers = arg<bool>(t[6], "keep_outliers", "a bool") ? 1 : 0;
    return f;
}

nb::tuple camera_to_tuple(const rbf_camera &c)
{
    return nb::make_tuple((int)c.projection, nb::make_tuple(c.eye[0], c.eye[1], c.eye[2]),
                          nb::make_tuple(c.look_at[0], c.look_at[1], c.look_at[2]),
                          nb::make_tuple(c.up[0], c.up[1], c.up[2]), c.fovy_degrees, c.height);
}

class scene {
public:
    scene() { check(rbf_scene_create(&s_)); }
    ~scene() { rbf_scene_release(s_); }
    scene(const scene &) = delete;
    scene &operator=(const scene &) = delete;

    template <typename F> void change(F &&f)
    {
        nb::gil_scoped_release nogil;
        std::unique_lock<std::shared_mutex> lock(mutex_);
        f();
    }

    void set_positions(positions_in xyz)
    {
        change([&] { check(rbf_scene_set_positions(s_, xyz.data(), xyz.shape(0))); });
    }
    void set_positions_d(positions_d_in xyz)
    {
        change([&] { check(rbf_scene_set_positions_d(s_, xyz.data(), xyz.shape(0))); });
    }
    void set_radius(float r)
    {
        change([&] { check(rbf_scene_set_radius(s_, r)); });
    }
    void set_radii(floats_in r)
    {
        change([&] { check(rbf_scene_set_radii(s_, r.data(), r.shape(0))); });
    }
    void set_value(float v)
    {
        change([&] { check(rbf_scene_set_value(s_, v)); });
    }
    void set_values(floats_in v)
    {
        change([&] { check(rbf_scene_set_values(s_, v.data(), v.shape(0))); });
    }
    void set_fields(nb::object ids, uint32_t num_fields)
    {
        if (ids.is_none()) {
            change([&] { check(rbf_scene_set_fields(s_, nullptr, 0, num_fields)); });
            return;
        }
        ids_in a = nb::cast<ids_in>(ids, false);
        change([&] { check(rbf_scene_set_fields(s_, a.data(), a.shape(0), num_fields)); });
    }
#ifdef RBFVOL_PY_ANALYSIS // rbfvol.h with shading, attribute colouring, field subsets
    void set_attribute(nb::object a)
    {
        if (a.is_none()) {
            change([&] { check(rbf_scene_set_attribute(s_, nullptr, 0)); });
            return;
        }
        floats_in v = nb::cast<floats_in>(a, false);
        change([&] { check(rbf_scene_set_attribute(s_, v.data(), v.shape(0))); });
    }
#endif
    void set_keep_staged(bool keep)
    {
        change([&] { check(rbf_scene_set_keep_staged(s_, keep ? 1 : 0)); });
    }
    void set_bvh_options(int quality, int max_leaf_size)
    {
        change([&] {
            check(rbf_scene_set_bvh_options(s_, (rbf_bvh_quality)quality, max_leaf_size));
        });
    }
    void commit()
    {
        change([&] { check(rbf_scene_commit(s_)); });
    }

    nb::dict info() const
    {
        rbf_scene_info i;
        rbf_status st;
        {   // a consistent snapshot: not while a change is half done
            nb::gil_scoped_release nogil;
            std::shared_lock<std::shared_mutex> lock(mutex_);
            st = rbf_scene_get_info(s_, &i);
        }
        check(st);
        nb::dict d;
        d["num_particles"] = i.num_particles;
        d["num_fields"] = i.num_fields;
        d["per_particle_radius"] = (bool)i.per_particle_radius;
        d["per_particle_value"] = (bool)i.per_particle_value;
        d["center"] = nb::make_tuple(i.center[0], i.center[1], i.center[2]);
        d["bounds_lo"] = nb::make_tuple(i.bounds_lo[0], i.bounds_lo[1], i.bounds_lo[2]);
        d["bounds_hi"] = nb::make_tuple(i.bounds_hi[0], i.bounds_hi[1], i.bounds_hi[2]);
        d["max_radius"] = i.max_radius;
        d["bvh_nodes"] = i.bvh_nodes;
        d["bvh_leaves"] = i.bvh_leaves;
        d["bvh_depth"] = i.bvh_depth;
        d["bytes"] = i.bytes;
        d["staged_bytes"] = i.staged_bytes;
        d["build_ms"] = i.build_ms;
        d["builds"] = i.builds;
        return d;
    }

    // rbf_camera_fit_scene: (camera tuple, far outliers left out)
    nb::tuple fit_camera(float sigma, nb::tuple spec) const
    {
        rbf_camera_fit_spec f = spec_from_tuple(spec);
        rbf_camera c;
        size_t outliers = 0;
        rbf_status st;
        {
            nb::gil_scoped_release nogil;
            std::shared_lock<std::shared_mutex> lock(mutex_);
            st = rbf_camera_fit_scene(s_, sigma, &f, &c, &outliers);
        }
        check(st);
        return nb::make_tuple(camera_to_tuple(c), outliers);
    }

    nb::tuple render(nb::tuple camera, std::vector<tfn_in> tfns, nb::dict params,
                     bool reference);
    nb::tuple projection(nb::tuple camera, nb::dict params, bool reference);

private:
    rbf_scene *s_ = nullptr;
    mutable std::shared_mutex mutex_;
};

std::vector<double> vec3(nb::handle h, const char *what)
{
    std::vector<double> v =
        arg<std::vector<double>>(h, std::string("camera ") + what, "3 numbers");
    if (v.size() != 3)
        throw nb::value_error((std::string("camera ") + what + " needs 3 numbers").c_str());
    return v;
}

// (projection, eye, look_at, up, fovy_degrees, height), as rbfvol.Camera packs it.
rbf_camera camera_from_tuple(nb::tuple t)
{
    if (t.size() != 6)
        throw nb::value_error("camera tuple needs 6 items");
    rbf_camera c = rbf_camera_default();
    c.projection = (rbf_projection)arg<int>(t[0], "camera projection", "an integer");
    const char *names[3] = {"eye", "look_at", "up"};
    double *dst[3] = {c.eye, c.look_at, c.up};
    for (int k = 0; k < 3; ++k) {
        std::vector<double> v = vec3(t[k + 1], names[k]);
        std::memcpy(dst[k], v.data(), 3 * sizeof(double));
    }
    c.fovy_degrees = arg<double>(t[4], "camera fovy", "a number");
    c.height = arg<double>(t[5], "camera height", "a number");
    return c;
}

// (M, 5) rows x, r, g, b, a as the C API's control points.
std::vector<rbf_tfn_point> tfn_points(const tfn_in &t)
{
    std::vector<rbf_tfn_point> pts(t.shape(0));
    const float *row = t.data();
    for (size_t j = 0; j < pts.size(); ++j, row += 5) {
        pts[j].x = row[0];
        std::memcpy(pts[j].rgba, row + 1, 4 * sizeof(float));
    }
    return pts;
}

// What rbf_render_params borrows during the render (the attribute colour map).
struct params_storage {
    std::vector<float> sphere_colors;
#ifdef RBFVOL_PY_ANALYSIS
    std::vector<rbf_tfn_point> attribute_points;
    rbf_tfn attribute_tfn;
#endif
};

// Applies the keyword parameters onto rbf_render_params; an unknown key is a
// TypeError naming it, so a typo never renders silently with a default.
void apply_params(rbf_render_params &p, nb::dict d, params_storage &keep)
{
    (void)keep;
    for (auto [k, v] : d) {
        std::string key = arg<std::string>(k, "a keyword", "a string");
        const std::string what = "render(): " + key;
        // A number of the library's table: its row checks the range and names
        // the key (lib/params/params.c), as rbfrender and scene files do.
        const rbf_param_info *info = rbf_param_find(key.c_str());
        if (info && !(info->modes & RBF_PARAM_SCENE) &&
            (info->type == RBF_PARAM_INT || info->type == RBF_PARAM_FLOAT)) {
            const double x = info->type == RBF_PARAM_INT ? (double)arg<int>(v, what, "an integer")
                                                         : arg<double>(v, what, "a number");
            check(rbf_params_set_number(&p, key.c_str(), x));
            continue;
        }
        if (key == "count_work") p.count_work = arg<bool>(v, what, "True or False") ? 1 : 0;
        else if (key == "isa") {
            std::string s = arg<std::string>(v, what, "a name (a string)");
            check(rbf_isa_from_name(s.c_str(), &p.isa));
        } else if (key == "exp_mode") {
            std::string s = arg<std::string>(v, what, "a name (a string)");
            check(rbf_exp_mode_from_name(s.c_str(), &p.exp_mode));
#ifdef RBFVOL_PY_ANALYSIS
        } else if (key == "lighting") {
            p.lighting = arg<bool>(v, what, "True or False") ? 1 : 0;
        } else if (key == "light_dir") {
            std::vector<float> l = arg<std::vector<float>>(v, what, "a sequence of numbers");
            if (l.size() != 3)
                throw nb::value_error("light_dir needs 3 numbers (towards the light)");
            std::memcpy(p.light_dir, l.data(), sizeof p.light_dir);
        }        else if (key == "visible_fields") p.visible_fields = arg<uint64_t>(v, what, "a bit mask in [0, 2**64)");
        else if (key == "attribute_colormap") {
            if (!v.is_none()) {
                keep.attribute_points = tfn_points(arg_array<tfn_in>(v, what, "an (M, 5) float32 C-contiguous array"));
                keep.attribute_tfn = {keep.attribute_points.data(), (int)keep.attribute_points.size()};
                p.attribute_colormap = &keep.attribute_tfn;
            }
#endif
        } else if (key == "sphere_fields") {
            p.sphere_fields = arg<uint64_t>(v, what, "a bit mask in [0, 2**64)");
        } else if (key == "sphere_colors") {
            if (!v.is_none()) {
                auto c = arg_array<nb::ndarray<const float, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>>(v, what, "an (N, 3) float32 C-contiguous array");
                keep.sphere_colors.assign(c.data(), c.data() + 3 * c.shape(0));
                p.sphere_colors = keep.sphere_colors.data();
            }
        } else if (key == "kernel") {
            std::string s = arg<std::string>(v, what, "a name (a string)");
            check(rbf_kernel_from_name(s.c_str(), &p.kernel));
        } else if (key == "background") {
            std::vector<float> b = arg<std::vector<float>>(v, what, "a sequence of numbers");
            if (b.size() != 4)
                throw nb::value_error("background needs 4 numbers (premultiplied RGBA)");
            std::memcpy(p.background, b.data(), sizeof p.background);
        } else {
            throw nb::type_error(("render() got an unexpected keyword argument '" + key + "'").c_str());
        }
    }
}

nb::tuple scene::render(nb::tuple camera, std::vector<tfn_in> tfns, nb::dict params,
                        bool reference)
{
    rbf_camera cam = camera_from_tuple(camera);
    rbf_render_params p = rbf_render_params_default();
    params_storage keep;
    apply_params(p, params, keep);

    // The C API takes rbf_tfn_point structs; the (M, 5) rows are x, r, g, b, a.
    std::vector<std::vector<rbf_tfn_point>> points(tfns.size());
    std::vector<rbf_tfn> tf(tfns.size());
    for (size_t m = 0; m < tfns.size(); ++m) {
        points[m] = tfn_points(tfns[m]);
        tf[m] = {points[m].data(), (int)points[m].size()};
    }

    rbf_framebuffer *fb = nullptr;
    rbf_render_stats st;
    std::memset(&st, 0, sizeof st);
    double t0, t1;
    rbf_status status;
    std::string message;
    {
        nb::gil_scoped_release nogil;
        std::shared_lock<std::shared_mutex> lock(mutex_);
        t0 = monotonic_seconds();
        fb = g_pool.acquire(p.width, p.height, &status);
        if (status == RBF_OK) {
            status = reference
                         ? rbf_render_reference(s_, &cam, tf.data(), (int)tf.size(), &p, fb)
                         : rbf_render(s_, &cam, tf.data(), (int)tf.size(), &p, fb, &st);
        }
        t1 = monotonic_seconds();
        if (status != RBF_OK)
            message = rbf_last_error();
    }
    if (status != RBF_OK) {
        if (fb)
            g_pool.give_back(fb);
        throw rbf_exception{(int)status, message};
    }

    // The image is the framebuffer itself: no copy; back to the pool with the last view.
    nb::capsule owner(fb, [](void *f) noexcept { g_pool.give_back((rbf_framebuffer *)f); });
    float *pixels = const_cast<float *>(rbf_framebuffer_pixels(fb));
    image_out image(pixels, {(size_t)p.height, (size_t)p.width, 4}, owner);

    nb::dict s;
    s["ms"] = reference ? 1e3 * (t1 - t0) : st.ms;
    s["isa"] = reference ? std::string("reference") : std::string(rbf_isa_name(st.isa));
    s["threads"] = st.threads;
    s["samples"] = st.samples;
    s["evaluations"] = st.evaluations;
    s["kernel_slots"] = st.kernel_slots;
    s["kernel_rows_reached"] = st.kernel_rows_reached;
    s["particles_visited"] = st.particles_visited;
    s["nodes_visited"] = st.nodes_visited;
    s["passes"] = st.passes;
    s["kernel"] = std::string(rbf_kernel_name(reference ? p.kernel : st.kernel));
    s["sigma"] = reference ? p.sigma : st.sigma;
    s["dt"] = reference ? p.dt : st.dt;
    s["predicted_error"] = st.predicted_error;
    s["adaptive_steps"] = reference ? 1 : st.adaptive_steps;
    s["alpha_ext"] = reference ? p.alpha_ext : st.alpha_ext;
    s["nogil_start"] = t0; // the GIL was released from here ...
    s["nogil_end"] = t1;   // ... to here (time.monotonic() clock)
    return nb::make_tuple(image, s);
}

// Projection mode: per pixel and field the line integral of the field (no dt),
// an (H, W, F) array; float from the BVH path, double from the reference.
nb::tuple scene::projection(nb::tuple camera, nb::dict params, bool reference)
{
    rbf_camera cam = camera_from_tuple(camera);
    rbf_render_params p = rbf_render_params_default();
    params_storage keep;
    apply_params(p, params, keep);
    // The size is checked as render's framebuffer checks it, before anything is
    // allocated; the output is sized from the scene's field count read under the
    // same lock as the render, so an update between the two cannot change it.
    check(rbf_check_image_size(p.width, p.height));
    float *out_f = nullptr;
    double *out_d = nullptr;
    uint32_t num_fields = 0;
    rbf_render_stats st;
    std::memset(&st, 0, sizeof st);
    rbf_status status;
    std::string message;
    double t0 = 0.0, t1 = 0.0;
    {
        nb::gil_scoped_release nogil;
        std::shared_lock<std::shared_mutex> lock(mutex_);
        rbf_scene_info info;
        status = rbf_scene_get_info(s_, &info);
        if (status == RBF_OK) {
            num_fields = info.num_fields;
            size_t count = (size_t)p.width * (size_t)p.height * (num_fields ? num_fields : 1);
            if (reference)
                out_d = new (std::nothrow) double[count];
            else
                out_f = new (std::nothrow) float[count];
            if (!out_d && !out_f)
                status = rbf_set_error(RBF_ERR_OUT_OF_MEMORY,
                                       "cannot allocate the %d x %d x %u projection", p.width,
                                       p.height, (unsigned)num_fields);
        }
        if (status == RBF_OK) {
            t0 = monotonic_seconds();
            status = reference ? rbf_render_projection_reference(s_, &cam, &p, out_d)
                               : rbf_render_projection(s_, &cam, &p, out_f, &st);
            t1 = monotonic_seconds();
        }
        if (status != RBF_OK)
            message = rbf_last_error();
    }
    if (status != RBF_OK) {
        delete[] out_f;
        delete[] out_d;
        throw rbf_exception{(int)status, message};
    }
    nb::dict s;
    s["ms"] = reference ? 1e3 * (t1 - t0) : st.ms;
    s["evaluations"] = st.evaluations;
    s["threads"] = st.threads;
    s["nogil_start"] = t0;
    s["nogil_end"] = t1;
    std::initializer_list<size_t> shape = {(size_t)p.height, (size_t)p.width, (size_t)num_fields};
    if (reference) {
        nb::capsule owner(out_d, [](void *q) noexcept { delete[] (double *)q; });
        return nb::make_tuple(nb::ndarray<nb::numpy, double, nb::ndim<3>>(out_d, shape, owner), s);
    }
    nb::capsule owner(out_f, [](void *q) noexcept { delete[] (float *)q; });
    return nb::make_tuple(nb::ndarray<nb::numpy, float, nb::ndim<3>>(out_f, shape, owner), s);
}

// Field `field` of an (H, W, F) projection through a colour map, as an image.
image_out projection_colorize(nb::ndarray<const float, nb::ndim<3>, nb::c_contig, nb::device::cpu> values,
                              int field, tfn_in cmap, bool log_scale)
{
    std::vector<rbf_tfn_point> pts(cmap.shape(0));
    for (size_t j = 0; j < pts.size(); ++j) {
        pts[j].x = cmap(j, 0);
        for (int c = 0; c < 4; ++c)
            pts[j].rgba[c] = cmap(j, 1 + c);
    }
    rbf_tfn tf = {pts.data(), (int)pts.size()};
    rbf_framebuffer *fb = nullptr;
    check(rbf_framebuffer_create((int)values.shape(1), (int)values.shape(0), &fb));
    rbf_status st = rbf_projection_colorize(values.data(), (int)values.shape(2), field, &tf,
                                            log_scale ? 1 : 0, fb);
    if (st != RBF_OK) {
        std::string message = rbf_last_error();
        rbf_framebuffer_release(fb);
        throw rbf_exception{(int)st, message};
    }
    nb::capsule owner(fb, [](void *f) noexcept { rbf_framebuffer_release((rbf_framebuffer *)f); });
    float *pixels = const_cast<float *>(rbf_framebuffer_pixels(fb));
    return image_out(pixels, {values.shape(0), values.shape(1), 4}, owner);
}

// ------------------------------------------------------------------ rbfvol_io

// A C-owned array handed to numpy without a copy; `owner` frees it.
template <typename T>
nb::object view(T *data, size_t n, size_t cols, nb::handle owner)
{
    if (!data)
        return nb::none();
    if (cols == 1)
        return nb::cast(nb::ndarray<nb::numpy, T, nb::ndim<1>>(data, {n}, owner));
    return nb::cast(nb::ndarray<nb::numpy, T, nb::ndim<2>>(data, {n, cols}, owner));
}

nb::dict read_particles(const std::string &path, nb::dict opts)
{
    rbf_read_options o = rbf_read_options_default();
    std::string radius_column, value_column, coords, npy_values, npy_radii, npy_fields, attribute_column, select,
        topology;
    for (auto [k, v] : opts) {
        std::string key = arg<std::string>(k, "a keyword", "a string");
        const std::string what = "read_file(): " + key;
        if (key == "format") o.format = (rbf_format)arg<int>(v, what, "an integer");
        else if (key == "radius_mode") o.radius_mode = (rbf_radius_mode)arg<int>(v, what, "an integer");
        else if (key == "radius") o.radius = arg<float>(v, what, "a number");
        else if (key == "radius_scale") o.radius_scale = arg<float>(v, what, "a number");
        else if (key == "radius_column") { radius_column = arg<std::string>(v, what, "a string"); o.radius_column = radius_column.c_str(); }
        else if (key == "smoothing_factor") o.smoothing_factor = arg<float>(v, what, "a number");
        else if (key == "value_mode") o.value_mode = (rbf_value_mode)arg<int>(v, what, "an integer");
        else if (key == "value") o.value = arg<float>(v, what, "a number");
        else if (key == "value_column") { value_column = arg<std::string>(v, what, "a string"); o.value_column = value_column.c_str(); }
        else if (key == "field_mode") o.field_mode = (rbf_field_mode)arg<int>(v, what, "an integer");
        else if (key == "unknown_element_ok") o.unknown_element_ok = arg<bool>(v, what, "True or False") ? 1 : 0;
        else if (key == "keep_virtual_sites") o.keep_virtual_sites = arg<bool>(v, what, "True or False") ? 1 : 0;
        else if (key == "frame") o.frame = arg<unsigned>(v, what, "a non-negative integer");
        else if (key == "hdf5_part_type") o.hdf5_part_type = arg<int>(v, what, "an integer");
        else if (key == "hdf5_coordinates") { coords = arg<std::string>(v, what, "a string"); o.hdf5_coordinates = coords.c_str(); }
        else if (key == "npy_values") { npy_values = arg<std::string>(v, what, "a string"); o.npy_values = npy_values.c_str(); }
        else if (key == "npy_radii") { npy_radii = arg<std::string>(v, what, "a string"); o.npy_radii = npy_radii.c_str(); }
        else if (key == "npy_fields") { npy_fields = arg<std::string>(v, what, "a string"); o.npy_fields = npy_fields.c_str(); }
        else if (key == "attribute_column") { attribute_column = arg<std::string>(v, what, "a column name (a string)"); o.attribute_column = attribute_column.c_str(); }
        else if (key == "topology") { topology = arg<std::string>(v, what, "a topology file name (a string)"); o.topology = topology.c_str(); }
        else if (key == "select") { select = arg<std::string>(v, what, "a selection (a string, docs/selections.md)"); o.select = select.c_str(); }
        else if (key == "max_particles") o.max_particles = arg<size_t>(v, what, "a non-negative integer");
        else if (key == "wrap") o.wrap = arg<bool>(v, what, "True or False") ? 1 : 0;
        else if (key == "replicate") {
            std::vector<unsigned> r = arg<std::vector<unsigned>>(v, what, "3 whole numbers (NA, NB, NC)");
            if (r.size() != 3 || !r[0] || !r[1] || !r[2])
                throw nb::value_error((what + ": expected 3 whole numbers >= 1 (NA, NB, NC)").c_str());
            std::memcpy(o.replicate, r.data(), sizeof o.replicate);
        }
        else throw nb::type_error(("read_particles() got an unexpected keyword argument '" + key + "'").c_str());
    }
    auto *data = new rbf_particle_data();
    rbf_io_error err;
    rbf_status st;
    {
        nb::gil_scoped_release nogil;
        st = rbf_read_particles(path.c_str(), &o, data, &err);
    }
    if (st != RBF_OK) {
        delete data;
        check_io(st, err);
    }
    nb::capsule owner(data, [](void *p) noexcept {
        rbf_particle_data_free((rbf_particle_data *)p);
        delete (rbf_particle_data *)p;
    });
    nb::dict d;
    d["positions"] = view(data->xyz, data->n, 3, owner);
    d["radii"] = data->radius ? view(data->radius, data->n, 1, owner) : nb::cast(data->const_radius);
    d["values"] = data->value ? view(data->value, data->n, 1, owner) : nb::cast(data->const_value);
    d["fields"] = view(data->field, data->n, 1, owner);
    d["attribute"] = view(data->attribute, data->n, 1, owner);
    d["num_fields"] = data->num_fields;
    nb::list names;
    for (uint32_t m = 0; m < data->num_fields; ++m)
        names.append(data->field_names ? nb::str(data->field_names[m]) : nb::str("all"));
    d["field_names"] = names;
    d["format"] = rbf_format_name(data->format);
    /* the periodic cell (docs/formats.md, "Periodic cells"): None without one */
    if (data->has_cell) {
        const double(*c)[3] = data->cell;
        d["cell"] = nb::make_tuple(nb::make_tuple(c[0][0], c[0][1], c[0][2]),
                                   nb::make_tuple(c[1][0], c[1][1], c[1][2]),
                                   nb::make_tuple(c[2][0], c[2][1], c[2][2]));
        d["cell_origin"] = nb::make_tuple(data->cell_origin[0], data->cell_origin[1],
                                          data->cell_origin[2]);
    } else {
        d["cell"] = nb::none();
        d["cell_origin"] = nb::none();
    }
    return d;
}

nb::ndarray<nb::numpy, float, nb::shape<-1, 5>> colormap_array(rbf_colormap &map)
{
    size_t n = (size_t)map.num_points;
    float *rows = new float[5 * n];
    for (size_t j = 0; j < n; ++j) {
        rows[5 * j] = map.points[j].x;
        std::memcpy(rows + 5 * j + 1, map.points[j].rgba, 4 * sizeof(float));
    }
    rbf_colormap_free(&map);
    nb::capsule owner(rows, [](void *p) noexcept { delete[] (float *)p; });
    return nb::ndarray<nb::numpy, float, nb::shape<-1, 5>>(rows, {n, 5}, owner);
}

#ifdef RBFVOL_PY_MPI
// rbfvol.mpi.render: one frame of the particles spread over an mpi4py
// communicator's ranks (rbf_mpi_decompose + rbf_mpi_render, docs/distributed.md).
// Collective: every rank calls it with its own particles; the image is returned
// on root, None elsewhere. Every rank raises the same RbfError when one fails.
using positions_d_any = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
using floats_any = nb::ndarray<const float, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using ids_any = nb::ndarray<const uint32_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

nb::object mpi_render(nb::handle comm_obj, positions_d_any xyz, nb::object radii, float radius,
                      nb::object values, float value, nb::object fields, uint32_t num_fields,
                      nb::tuple camera, std::vector<tfn_in> tfns, nb::dict params, int root,
                      int compositor, float ghost_sigma)
{
    if (import_mpi4py() < 0)
        throw nb::python_error();
    MPI_Comm *comm = PyMPIComm_Get(comm_obj.ptr());
    if (!comm)
        throw nb::python_error();
    rbf_camera cam = camera_from_tuple(camera);
    rbf_render_params p = rbf_render_params_default();
    params_storage keep;
    apply_params(p, params, keep);
    std::vector<std::vector<rbf_tfn_point>> points(tfns.size());
    std::vector<rbf_tfn> tf(tfns.size());
    for (size_t m = 0; m < tfns.size(); ++m) {
        points[m] = tfn_points(tfns[m]);
        tf[m] = {points[m].data(), (int)points[m].size()};
    }
    rbf_mpi_particles local = rbf_mpi_particles_default();
    local.n = xyz.shape(0);
    local.xyz = xyz.data();
    floats_any r, v;
    ids_any ids;
    if (radii.is_none()) local.radius = radius;
    else { r = nb::cast<floats_any>(radii, false); local.radii = r.data(); }
    if (values.is_none()) local.value = value;
    else { v = nb::cast<floats_any>(values, false); local.values = v.data(); }
    if (!fields.is_none()) { ids = nb::cast<ids_any>(fields, false); local.field_ids = ids.data(); }
    local.num_fields = num_fields;
    rbf_mpi_decompose_options opt = rbf_mpi_decompose_options_default();
    opt.sigma = ghost_sigma;

    int rank = 0;
    MPI_Comm_rank(*comm, &rank);
    rbf_framebuffer *fb = nullptr;
    rbf_status status = RBF_OK;
    std::string message;
    {
        nb::gil_scoped_release nogil; // MPI is called from this thread only
        rbf_scene *scene = nullptr;
        rbf_mpi_domain *domain = nullptr;
        status = rbf_mpi_decompose(*comm, &local, &opt, &scene, &domain);
        // the framebuffer on root; a failure there is every rank's (rbf_mpi_agree)
        if (status == RBF_OK)
            status = rbf_mpi_agree(*comm, rank == root
                                              ? rbf_framebuffer_create(p.width, p.height, &fb)
                                              : RBF_OK);
        if (status == RBF_OK)
            status = rbf_mpi_render(*comm, domain, scene, &cam, tf.data(), (int)tf.size(), &p,
                                    (rbf_compositor)compositor, root, fb, nullptr);
        if (status != RBF_OK)
            message = rbf_last_error();
        rbf_mpi_domain_release(domain);
        rbf_scene_release(scene);
    }
    if (status != RBF_OK) {
        rbf_framebuffer_release(fb);
        throw rbf_exception{(int)status, message};
    }
    if (rank != root) {
        rbf_framebuffer_release(fb);
        return nb::none();
    }
    nb::capsule owner(fb, [](void *f) noexcept { rbf_framebuffer_release((rbf_framebuffer *)f); });
    float *pixels = const_cast<float *>(rbf_framebuffer_pixels(fb));
    return nb::cast(image_out(pixels, {(size_t)p.height, (size_t)p.width, 4}, owner));
}
#endif

} // namespace

NB_MODULE(_core, m)
{
    m.doc() = "Low-level binding of the rbfvol C library (use the rbfvol package).";

    g_error_type = PyErr_NewExceptionWithDoc(
        "rbfvol.RbfError",
        "An error reported by the rbfvol C library: str() is its message, "
        ".status its symbolic name (e.g. 'RBF_ERR_BAD_DT'), .code the number.",
        PyExc_ValueError, nullptr);
    m.attr("RbfError") = nb::handle(g_error_type);
    nb::register_exception_translator([](const std::exception_ptr &p, void *) {
        try {
            std::rethrow_exception(p);
        } catch (const rbf_exception &e) {
            nb::object exc = nb::handle(g_error_type)(nb::str(e.message.c_str()));
            exc.attr("status") = nb::str(rbf_io_status_name(e.status));
            exc.attr("code") = e.status;
            PyErr_SetObject(g_error_type, exc.ptr());
        }
    });

    nb::class_<scene>(m, "Scene")
        .def(nb::init<>())
        .def("set_positions", &scene::set_positions, "xyz"_a.noconvert())
        .def("set_positions_d", &scene::set_positions_d, "xyz"_a.noconvert())
        .def("set_radius", &scene::set_radius)
        .def("set_radii", &scene::set_radii, "radii"_a.noconvert())
        .def("set_value", &scene::set_value)
        .def("set_values", &scene::set_values, "values"_a.noconvert())
        .def("set_fields", &scene::set_fields, "ids"_a.none(), "num_fields"_a)
#ifdef RBFVOL_PY_ANALYSIS
        .def("set_attribute", &scene::set_attribute, "attribute"_a.none())
#endif
        .def("set_keep_staged", &scene::set_keep_staged)
        .def("set_bvh_options", &scene::set_bvh_options)
        .def("commit", &scene::commit)
        .def("info", &scene::info)
        .def("fit_camera", &scene::fit_camera, "sigma"_a, "spec"_a)
        .def("render", &scene::render, "camera"_a, "tfns"_a.noconvert(), "params"_a,
             "reference"_a)
        .def("projection", &scene::projection, "camera"_a, "params"_a, "reference"_a);
    m.def("projection_colorize", &projection_colorize, "values"_a.noconvert(), "field"_a,
          "colormap"_a.noconvert(), "log_scale"_a);

    rbfvol_bind_classify(m);
    // the library's parameter table (rbf_param_at), for the conformance test and tools
    m.def("param_table", [] {
        static const char *const types[] = {"int", "float", "bool", "enum", "float3", "mask"};
        nb::list rows;
        for (int i = 0; i < rbf_param_count(); ++i) {
            const rbf_param_info *r = rbf_param_at(i);
            nb::dict d;
            d["key"] = r->key;
            d["type"] = types[r->type];
            d["default"] = r->default_value;
            d["min"] = r->min;
            d["max"] = r->max;
            d["min_exclusive"] = (bool)r->min_exclusive;
            d["max_exclusive"] = (bool)r->max_exclusive;
            d["zero_is_off"] = (bool)r->zero_is_off;
            d["volume"] = (bool)(r->modes & RBF_PARAM_VOLUME);
            d["projection"] = (bool)(r->modes & RBF_PARAM_PROJECTION);
            d["scene"] = (bool)(r->modes & RBF_PARAM_SCENE);
            nb::list names;
            for (int k = 0; k < r->num_names; ++k)
                names.append(nb::str(r->names[k]));
            d["names"] = names;
            d["doc"] = r->doc;
            rows.append(d);
        }
        return rows;
    });
#ifdef RBFVOL_PY_MPI
    m.attr("HAVE_MPI") = true;
    m.def("mpi_render", &mpi_render, "comm"_a, "xyz"_a.noconvert(), "radii"_a.none(), "radius"_a,
          "values"_a.none(), "value"_a, "fields"_a.none(), "num_fields"_a, "camera"_a,
          "tfns"_a.noconvert(), "params"_a, "root"_a, "compositor"_a, "ghost_sigma"_a);
#else
    m.attr("HAVE_MPI") = false;
#endif
    // rbf_camera_fit_spec_default, then rbf_camera_fit_view(name, up) (up None: the view's)
    m.def("camera_fit_spec", [](const std::string &view, nb::object up) {
        rbf_camera_fit_spec f = rbf_camera_fit_spec_default();
        std::vector<double> u;
        if (!up.is_none())
            u = vec3(up, "up");
        check(rbf_camera_fit_view(view.c_str(), up.is_none() ? nullptr : u.data(), &f));
        return spec_to_tuple(f);
    }, "view"_a, "up"_a.none());
    // rbf_camera_fit of points (3n float32) of radius 0: framing a box's corners
    m.def("camera_fit_points", [](positions_in xyz, nb::tuple spec) {
        rbf_camera_fit_spec f = spec_from_tuple(spec);
        rbf_camera c;
        check(rbf_camera_fit(xyz.shape(0), xyz.data(), nullptr, 0.0f, 1.0f, &f, &c, nullptr));
        return camera_to_tuple(c);
    }, "xyz"_a.noconvert(), "spec"_a);
    m.def("read_particles", &read_particles, "path"_a, "options"_a);
    m.def("check_image_size", &check_image_size, "width"_a, "height"_a);
    m.def("colormap_names", [] { return std::string(rbf_colormap_names()); });
    m.def("colormap_builtin", [](const std::string &name, float v0, float v1, float a0, float a1) {
        rbf_colormap map;
        rbf_io_error err;
        check_io(rbf_colormap_builtin(name.c_str(), v0, v1, a0, a1, &map, &err), err);
        return colormap_array(map);
    });
    // name "" takes the file's first map
    m.def("colormap_paraview", [](const std::string &path, const std::string &name, float v0,
                                  float v1, float a0, float a1) {
        rbf_colormap map;
        rbf_io_error err;
        check_io(rbf_colormap_read_paraview(path.c_str(), name.empty() ? nullptr : name.c_str(),
                                            v0, v1, a0, a1, &map, &err), err);
        return colormap_array(map);
    });

    m.def("element_from_symbol", [](const std::string &s) {
        return rbf_element_from_symbol(s.c_str(), s.size());
    });
    m.def("element_symbol", [](int z) { return std::string(rbf_element_symbol(z)); });
    m.def("element_covalent_radius", &rbf_element_covalent_radius);
    m.def("element_vdw_radius", &rbf_element_vdw_radius);

    m.def("isa_supported", [](const std::string &name) {
        rbf_isa isa;
        check(rbf_isa_from_name(name.c_str(), &isa));
        return rbf_isa_supported(isa) != 0;
    });
    m.def("isa_resolve", [](const std::string &name) {
        rbf_isa isa, out;
        check(rbf_isa_from_name(name.c_str(), &isa));
        check(rbf_isa_resolve(isa, &out));
        return std::string(rbf_isa_name(out));
    });

#ifdef RBFVOL_PY_ANALYSIS
    m.attr("HAS_ANALYSIS") = true;
#else
    m.attr("HAS_ANALYSIS") = false;
#endif
    m.attr("SMOOTHING_FACTOR_GADGET") = RBF_SMOOTHING_FACTOR_GADGET;
    m.attr("SMOOTHING_FACTOR_SWIFT") = RBF_SMOOTHING_FACTOR_SWIFT;
    m.attr("PERSPECTIVE") = (int)RBF_PERSPECTIVE;
    m.attr("ORTHOGRAPHIC") = (int)RBF_ORTHOGRAPHIC;
}
