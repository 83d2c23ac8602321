/* libFuzzer target for the npy reader (see fuzz_reader.h). */
#define FUZZ_FORMAT RBF_FORMAT_NPY
#include "fuzz_reader.h"
