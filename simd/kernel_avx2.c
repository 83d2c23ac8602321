/* The packet kernel for the avx2 backend: compiled with only this ISA's flags
 * (see lib/CMakeLists.txt), so nothing else in the library needs them. */
#include "isa_avx2.h"
#include "kernel.h"
