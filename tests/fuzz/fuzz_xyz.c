/* libFuzzer target for the xyz reader (see fuzz_reader.h). */
#define FUZZ_FORMAT RBF_FORMAT_XYZ
#include "fuzz_reader.h"
