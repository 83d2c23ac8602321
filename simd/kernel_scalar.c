/* The packet kernel for the scalar backend: compiled with only this ISA's flags
 * (see lib/CMakeLists.txt), so nothing else in the library needs them. */
#include "isa_scalar.h"
#include "kernel.h"
