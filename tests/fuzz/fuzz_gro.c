/* libFuzzer target for the GROMACS .gro reader (see fuzz_reader.h). */
#define FUZZ_FORMAT RBF_FORMAT_GRO
#include "fuzz_reader.h"
