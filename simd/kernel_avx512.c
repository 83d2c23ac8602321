/* The packet kernel for the avx512 backend: compiled with only this ISA's flags
 * (see lib/CMakeLists.txt), so nothing else in the library needs them. */
#include "isa_avx512.h"
#include "kernel.h"
