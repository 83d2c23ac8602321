/* rbf_version(): the version this library was built as (rbfvol_version.h). */
#include "rbfvol.h"
#include "rbfvol_version.h" /* generated from cmake/rbfvol_version.h.in */

const char *rbf_version(void) { return RBFVOL_VERSION_STRING; }
