/* Names of the kernel shapes (rbf_kernel). */
#include <string.h>

#include "error.h"
#include "rbfvol.h"

static const char *const kernel_names[] = {"gaussian", "smooth"};

const char *rbf_kernel_name(rbf_kernel kernel)
{
    if ((int)kernel < RBF_KERNEL_GAUSSIAN || kernel > RBF_KERNEL_SMOOTH)
        return "unknown";
    return kernel_names[kernel];
}

rbf_status rbf_kernel_from_name(const char *name, rbf_kernel *out)
{
    if (!name || !out)
        return rbf_fail(RBF_ERR_NULL_ARGUMENT, "%s is NULL", name ? "out" : "name");
    for (int i = RBF_KERNEL_GAUSSIAN; i <= RBF_KERNEL_SMOOTH; ++i)
        if (strcmp(name, kernel_names[i]) == 0) {
            *out = (rbf_kernel)i;
            return RBF_OK;
        }
    return rbf_fail(RBF_ERR_BAD_PARAMETER, "unknown kernel \"%s\": expected gaussian or smooth",
                    name);
}
