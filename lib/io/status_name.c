/* Names of status codes, core and IO (the core half needs librbfvol). */
#include "rbfvol_io.h"

const char *rbf_io_status_name(int status)
{
    static const char *const names[] = {
        "RBF_IO_ERR_OPEN", "RBF_IO_ERR_FORMAT", "RBF_IO_ERR_PARSE", "RBF_IO_ERR_TRUNCATED",
        "RBF_IO_ERR_ENCODING", "RBF_IO_ERR_UNKNOWN_ELEMENT", "RBF_IO_ERR_MISSING",
        "RBF_IO_ERR_TOO_LARGE", "RBF_IO_ERR_SELECTION"};
    if (status >= (int)RBF_IO_ERR_OPEN && status < RBF_IO_STATUS_END)
        return names[status - (int)RBF_IO_ERR_OPEN];
    if (status >= 0 && status < RBF_STATUS_COUNT)
        return rbf_status_name((rbf_status)status);
    return "RBF_IO_UNKNOWN_STATUS";
}
