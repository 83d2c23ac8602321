// rbfvol._core.auto_classify: the transfer-function ranges rbfrender chooses
// for a file (rbfvol_io.h: rbf_auto_ranges over rbf_phi_sample, a quick
// 64 x 64-ray look at Phi through the camera), so that a colour map given by name renders
// a dense crystal as readably in Python as on the command line. Arrays come in
// the C layout (float32 / uint32, C-contiguous); rbfvol/scene.py converts.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "classify.h"
#include "rbfvol_io.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace {

using xyz_in = nb::ndarray<const float, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
using f32_in = nb::ndarray<const float, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using u32_in = nb::ndarray<const uint32_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

// Frees the samples on every way out.
struct samples_guard {
    rbf_phi_samples s;
    samples_guard() { std::memset(&s, 0, sizeof s); }
    ~samples_guard() { rbf_phi_samples_free(&s); }
};

// Returns {"range": (lo, hi), "field_ranges": [(lo, hi), ...], "a_max": a, "signed": b}
// or None when Phi is zero on every sampled ray (nothing in view to measure).
nb::object auto_classify(xyz_in xyz, std::optional<f32_in> radii, float radius,
                         std::optional<f32_in> values, float value,
                         std::optional<u32_in> fields, uint32_t num_fields,
                         std::vector<double> eye, std::vector<double> look_at,
                         std::vector<double> up, int projection, double fovy, double height,
                         int width_px, int height_px, float sigma, float kappa, bool log_scale)
{
    if (num_fields < 1 || num_fields > RBF_PHI_MAX_FIELDS)
        throw nb::value_error(("auto_classify: num_fields must be in [1, " +
                               std::to_string(RBF_PHI_MAX_FIELDS) + "]").c_str());
    if (eye.size() != 3 || look_at.size() != 3 || up.size() != 3)
        throw nb::value_error("auto_classify: eye, look_at and up need 3 numbers");
    const size_t n = xyz.shape(0);
    rbf_particle_data p; // a borrowed view of the arrays, never freed
    std::memset(&p, 0, sizeof p);
    p.n = n;
    p.xyz = const_cast<float *>(xyz.data());
    p.const_radius = radius;
    p.const_value = value;
    p.num_fields = num_fields;
    if (radii) {
        if (radii->shape(0) != n)
            throw nb::value_error("auto_classify: radii length differs from positions");
        p.radius = const_cast<float *>(radii->data());
    }
    if (values) {
        if (values->shape(0) != n)
            throw nb::value_error("auto_classify: values length differs from positions");
        p.value = const_cast<float *>(values->data());
    }
    if (fields) {
        if (fields->shape(0) != n)
            throw nb::value_error("auto_classify: fields length differs from positions");
        p.field = const_cast<uint32_t *>(fields->data());
    }
    rbf_camera cam = rbf_camera_default();
    cam.projection = (rbf_projection)projection;
    std::memcpy(cam.eye, eye.data(), sizeof cam.eye);
    std::memcpy(cam.look_at, look_at.data(), sizeof cam.look_at);
    std::memcpy(cam.up, up.data(), sizeof cam.up);
    cam.fovy_degrees = fovy;
    cam.height = height;

    samples_guard smp;
    rbf_io_error e;
    rbf_status sampled;
    const int values_signed = rbf_particle_values_signed(&p);
    {
        nb::gil_scoped_release unlocked;
        sampled = rbf_phi_sample(&p, &cam, width_px, height_px, sigma, kappa, RBF_PHI_RAYS,
                                 RBF_PHI_STEPS, &smp.s, &e);
    }
    if (sampled == RBF_ERR_BAD_FIELD_ID)
        throw nb::value_error(("auto_classify: " + std::string(e.message)).c_str());
    if (sampled != RBF_OK) // a camera or size the render will refuse with the library's own message
        return nb::none();
    std::vector<float> store(2 * (size_t)num_fields);
    float range[2], (*ranges)[2] = reinterpret_cast<float(*)[2]>(store.data());
    int is_signed = 0;
    if (rbf_auto_ranges(&smp.s, (int)num_fields, values_signed, log_scale ? 1 : 0, range, ranges,
                        &is_signed, &e) != RBF_OK ||
        !(range[1] > range[0]) || (log_scale && !(range[0] > 0.0f)))
        return nb::none(); // nothing in view to measure: the caller keeps its default
    nb::list field_ranges;
    for (uint32_t m = 0; m < num_fields; ++m)
        field_ranges.append(nb::make_tuple(ranges[m][0], ranges[m][1]));
    const float a_max =
        rbf_auto_peak(&smp.s, (const float(*)[2])ranges, (int)num_fields, log_scale ? 1 : 0);
    nb::dict out;
    out["range"] = nb::make_tuple(range[0], range[1]);
    out["field_ranges"] = field_ranges;
    out["a_max"] = a_max;
    out["signed"] = is_signed != 0;
    return out;
}

} // namespace

void rbfvol_bind_classify(nb::module_ &m)
{
    m.def("auto_classify", &auto_classify, "xyz"_a.noconvert(), "radii"_a.none(), "radius"_a,
          "values"_a.none(), "value"_a, "fields"_a.none(), "num_fields"_a, "eye"_a, "look_at"_a,
          "up"_a, "projection"_a, "fovy"_a, "height"_a, "width_px"_a, "height_px"_a, "sigma"_a,
          "kappa"_a, "log_scale"_a,
          "Value ranges per field and a peak extinction from a quick look at Phi through "
          "the camera (rbfrender's choice for files); None if nothing is in view.");
}
