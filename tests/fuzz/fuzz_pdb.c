/* libFuzzer target for the pdb reader (see fuzz_reader.h). */
#define FUZZ_FORMAT RBF_FORMAT_PDB
#include "fuzz_reader.h"
