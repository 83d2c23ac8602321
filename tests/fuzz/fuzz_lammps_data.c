/* libFuzzer target for the LAMMPS data-file reader (see fuzz_reader.h). */
#define FUZZ_FORMAT RBF_FORMAT_LAMMPS_DATA
#include "fuzz_reader.h"
