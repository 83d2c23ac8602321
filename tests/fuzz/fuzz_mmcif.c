/* libFuzzer target for the mmcif reader (see fuzz_reader.h): the tokenizer's
 * quotes, text fields and comments, loops and name-value pairs, models. */
#define FUZZ_FORMAT RBF_FORMAT_MMCIF
#include "fuzz_reader.h"
