#include <stdlib.h>

#include "runtime/error.h"
#include "frame/framebuffer.h"

rbf_status rbf_check_image_size(int width, int height)
{
    if (width <= 0 || height <= 0)
        return rbf_fail(RBF_ERR_BAD_IMAGE_SIZE, "image size %d x %d must be positive", width, height);
    if (width > RBF_MAX_IMAGE_EDGE || height > RBF_MAX_IMAGE_EDGE ||
        (size_t)width * (size_t)height > RBF_MAX_IMAGE_PIXELS)
        return rbf_fail(RBF_ERR_BAD_IMAGE_SIZE, "image size %d x %d exceeds %d per edge or %zu pixels",
                        width, height, RBF_MAX_IMAGE_EDGE, (size_t)RBF_MAX_IMAGE_PIXELS);
    return RBF_OK;
}

rbf_status rbf_framebuffer_create(int width, int height, rbf_framebuffer **out)
{
    if (!out)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "out is NULL");
    rbf_status st = rbf_check_image_size(width, height);
    if (st)
        return st;
    rbf_framebuffer *fb = malloc(sizeof *fb);
    float *px = fb ? calloc((size_t)width * (size_t)height * 4, sizeof(float)) : NULL;
    if (!px) {
        free(fb);
        return rbf_fail(RBF_ERR_OUT_OF_MEMORY, "cannot allocate a %d x %d framebuffer", width, height);
    }
    fb->width = width;
    fb->height = height;
    fb->rgba = px;
    *out = fb;
    return rbf_ok();
}

void rbf_framebuffer_release(rbf_framebuffer *fb)
{
    if (!fb)
        return;
    free(fb->rgba);
    free(fb);
}

const float *rbf_framebuffer_pixels(const rbf_framebuffer *fb) { return fb ? fb->rgba : NULL; }

void rbf_framebuffer_size(const rbf_framebuffer *fb, int *width, int *height)
{
    if (width) *width = fb ? fb->width : 0;
    if (height) *height = fb ? fb->height : 0;
}
