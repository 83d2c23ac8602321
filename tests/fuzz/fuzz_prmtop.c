/* libFuzzer target for the AMBER PRMTOP topology reader (see fuzz_topology.h). */
#define FUZZ_TOPOLOGY_READER io_read_prmtop
#include "fuzz_topology.h"
