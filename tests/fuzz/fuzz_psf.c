/* libFuzzer target for the PSF topology reader (see fuzz_topology.h). */
#define FUZZ_TOPOLOGY_READER io_read_psf
#include "fuzz_topology.h"
