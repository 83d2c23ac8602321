/* The readers' old name function: rbf_status_name (lib/runtime/error.c) names every code of
 * the three libraries now; this stays for programs that call it. */
#include "rbfvol_io.h"

const char *rbf_io_status_name(int status)
{
    return rbf_status_name((rbf_status)status);
}
