// Read-back of written images through OpenImageIO, for the tests (internal).
#include "image_internal.h"

#include <OpenImageIO/imageio.h>

#include <cstdlib>
#include <memory>
#include <new>
#include <string>

extern "C" rbf_status rbf_image_read(const char *path, int *width, int *height, int *channels,
                                     float **pixels)
{
    if (!path || !width || !height || !channels || !pixels)
        return rbf_set_error(RBF_ERR_NULL_ARGUMENT, "RBF_ERR_NULL_ARGUMENT: image read: NULL argument");
    *pixels = nullptr;
    try {
        std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
        if (!in)
            return rbf_set_error(RBF_IMAGE_ERR_WRITE, "image '%s': cannot open: %s", path,
                                 OIIO::geterror().c_str());
        const OIIO::ImageSpec &spec = in->spec();
        const size_t n = (size_t)spec.width * (size_t)spec.height * (size_t)spec.nchannels;
        float *buf = (float *)std::malloc(n * sizeof(float));
        if (!buf)
            return rbf_set_error(RBF_ERR_OUT_OF_MEMORY, "image '%s': out of memory", path);
        if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, buf)) {
            std::string msg = in->geterror();
            std::free(buf);
            return rbf_set_error(RBF_IMAGE_ERR_WRITE, "image '%s': read failed: %s", path, msg.c_str());
        }
        *width = spec.width;
        *height = spec.height;
        *channels = spec.nchannels;
        *pixels = buf;
        in->close();
        return RBF_OK;
    } catch (...) {
        return rbf_set_error(RBF_IMAGE_ERR_WRITE, "image '%s': read failed", path);
    }
}
