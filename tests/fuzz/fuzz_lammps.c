/* libFuzzer target for the lammps reader (see fuzz_reader.h). */
#define FUZZ_FORMAT RBF_FORMAT_LAMMPS
#include "fuzz_reader.h"
