/* The packet kernel for the sse backend: compiled with only this ISA's flags
 * (see lib/CMakeLists.txt), so nothing else in the library needs them. */
#include "isa_sse.h"
#include "kernel.h"
