// OpenImageIO 2.4 shim for image_io.h: the only C++ in rbfvol. Every entry
// point catches everything, so no exception crosses the C boundary.
#include "image_io.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace {

enum class Format { png, exr, pfm, unknown };

Format format_of(const std::string &path)
{
    std::string::size_type dot = path.find_last_of('.');
    if (dot == std::string::npos)
        return Format::unknown;
    std::string ext = path.substr(dot + 1);
    for (char &c : ext)
        c = (char)std::tolower((unsigned char)c);
    if (ext == "png")
        return Format::png;
    if (ext == "exr")
        return Format::exr;
    if (ext == "pfm")
        return Format::pfm;
    return Format::unknown;
}

float srgb_encode(float v)
{
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

// PFM: "PF\n<w> <h>\n-1\n" (negative scale = little-endian), then float RGB
// rows from the bottom of the image to the top.
rbft_status write_pfm(const char *path, int w, int h, const std::vector<float> &rgb,
                      rbft_error *err)
{
    const uint32_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    const bool little = first == 1;
    FILE *f = std::fopen(path, "wb");
    if (!f)
        return rbft_fail(err, RBFT_ERR_IO, "image '%s': cannot create: %s", path,
                         std::strerror(errno));
    bool ok = std::fprintf(f, "PF\n%d %d\n%s\n", w, h, little ? "-1.0" : "1.0") > 0;
    for (int y = h - 1; ok && y >= 0; --y)
        ok = std::fwrite(rgb.data() + (size_t)y * (size_t)w * 3, sizeof(float), (size_t)w * 3,
                         f) == (size_t)w * 3;
    if (std::fclose(f) != 0)
        ok = false;
    if (!ok)
        return rbft_fail(err, RBFT_ERR_IO, "image '%s': write failed", path);
    return RBFT_OK;
}

rbft_status write_image(const char *path, int w, int h, const float *rgba, const float *bg,
                        int flags, rbft_error *err)
{
    Format fmt = format_of(path);
    if (fmt == Format::unknown)
        return rbft_fail(err, RBFT_ERR_ARGUMENT,
                         "image '%s': unknown extension (expected .png, .exr or .pfm)", path);
    const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    if (!bg)
        bg = zero;
    const size_t npix = (size_t)w * (size_t)h;
    const int nch = fmt == Format::pfm ? 3 : 4;
    const bool srgb = !(flags & RBFT_IMAGE_PNG_LINEAR);

    OIIO::ImageSpec spec;
    std::vector<float> fbuf;
    std::vector<unsigned char> bbuf;
    if (fmt == Format::png) {
        spec = OIIO::ImageSpec(w, h, 4, OIIO::TypeDesc::UINT8);
        spec.attribute("oiio:ColorSpace", srgb ? "sRGB" : "Linear");
        bbuf.resize(npix * 4);
    } else {
        spec = OIIO::ImageSpec(w, h, nch, OIIO::TypeDesc::FLOAT);
        spec.attribute("oiio:ColorSpace", "Linear");
        fbuf.resize(npix * (size_t)nch);
    }
    spec.attribute("Software", "rbfvol rbfrender");
    for (size_t i = 0; i < npix; ++i) {
        const float *px = rgba + 4 * i;
        const float t = 1.0f - px[3];
        float out[4];
        for (int c = 0; c < 4; ++c)
            out[c] = px[c] + t * bg[c];
        if (fmt == Format::png) {
            for (int c = 0; c < 4; ++c) {
                float v = rbft_png_encode(out[c], c < 3 && srgb);
                bbuf[4 * i + (size_t)c] = (unsigned char)std::lround(255.0f * v);
            }
        } else {
            for (int c = 0; c < nch; ++c)
                fbuf[(size_t)nch * i + (size_t)c] = out[c];
        }
    }

    if (fmt == Format::pfm) // OIIO 2.4 reads PFM but cannot write it
        return write_pfm(path, w, h, fbuf, err);

    std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path);
    if (!out)
        return rbft_fail(err, RBFT_ERR_IO, "image '%s': no writer: %s", path,
                         OIIO::geterror().c_str());
    if (!out->open(path, spec))
        return rbft_fail(err, RBFT_ERR_IO, "image '%s': cannot open: %s", path,
                         out->geterror().c_str());
    bool ok = fmt == Format::png ? out->write_image(OIIO::TypeDesc::UINT8, bbuf.data())
                                 : out->write_image(OIIO::TypeDesc::FLOAT, fbuf.data());
    std::string msg = ok ? std::string() : out->geterror();
    if (!out->close() && ok) {
        ok = false;
        msg = out->geterror();
    }
    if (!ok)
        return rbft_fail(err, RBFT_ERR_IO, "image '%s': write failed: %s", path, msg.c_str());
    return RBFT_OK;
}

rbft_status read_image(const char *path, int *w, int *h, int *ch, float **pixels,
                       rbft_error *err)
{
    std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
    if (!in)
        return rbft_fail(err, RBFT_ERR_IO, "image '%s': cannot open: %s", path,
                         OIIO::geterror().c_str());
    const OIIO::ImageSpec &spec = in->spec();
    const size_t n = (size_t)spec.width * (size_t)spec.height * (size_t)spec.nchannels;
    float *buf = (float *)std::malloc(n * sizeof(float));
    if (!buf)
        return rbft_fail(err, RBFT_ERR_MEMORY, "image '%s': out of memory", path);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, buf)) {
        std::string msg = in->geterror();
        std::free(buf);
        return rbft_fail(err, RBFT_ERR_IO, "image '%s': read failed: %s", path, msg.c_str());
    }
    *w = spec.width;
    *h = spec.height;
    *ch = spec.nchannels;
    *pixels = buf;
    in->close();
    return RBFT_OK;
}

} // namespace

extern "C" float rbft_png_encode(float linear, int srgb)
{
    float v = linear > 0.0f ? (linear < 1.0f ? linear : 1.0f) : 0.0f; // NaN -> 0
    return srgb ? srgb_encode(v) : v;
}

extern "C" rbft_status rbft_image_write(const char *path, int width, int height,
                                        const float *rgba, const float bg[4], int flags,
                                        rbft_error *err)
{
    if (!path || !rgba)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "image write: NULL argument");
    if (width <= 0 || height <= 0 || width > (1 << 16) || height > (1 << 16))
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "image write: bad size %d x %d", width, height);
    try {
        return write_image(path, width, height, rgba, bg, flags, err);
    } catch (const std::bad_alloc &) {
        return rbft_fail(err, RBFT_ERR_MEMORY, "image '%s': out of memory", path);
    } catch (const std::exception &e) {
        return rbft_fail(err, RBFT_ERR_IO, "image '%s': %s", path, e.what());
    } catch (...) {
        return rbft_fail(err, RBFT_ERR_IO, "image '%s': unknown error", path);
    }
}

extern "C" rbft_status rbft_image_read(const char *path, int *width, int *height,
                                       int *channels, float **pixels, rbft_error *err)
{
    if (!path || !width || !height || !channels || !pixels)
        return rbft_fail(err, RBFT_ERR_ARGUMENT, "image read: NULL argument");
    *pixels = nullptr;
    try {
        return read_image(path, width, height, channels, pixels, err);
    } catch (const std::bad_alloc &) {
        return rbft_fail(err, RBFT_ERR_MEMORY, "image '%s': out of memory", path);
    } catch (const std::exception &e) {
        return rbft_fail(err, RBFT_ERR_IO, "image '%s': %s", path, e.what());
    } catch (...) {
        return rbft_fail(err, RBFT_ERR_IO, "image '%s': unknown error", path);
    }
}

extern "C" void rbft_image_free(float *pixels) { std::free(pixels); }
