#ifndef RBF_FRAMEBUFFER_H
#define RBF_FRAMEBUFFER_H
#include "rbfvol.h"

/* Largest image accepted: 65536 per edge and 2^28 pixels (4 GiB of RGBA). */
#define RBF_MAX_IMAGE_EDGE 65536
#define RBF_MAX_IMAGE_PIXELS ((size_t)1 << 28)

struct rbf_framebuffer {
    int width, height;
    float *rgba;
};

rbf_status rbf_check_image_size(int width, int height);

#endif
