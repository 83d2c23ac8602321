/* libFuzzer target for the AMBER NetCDF reader, from memory through nc_open_mem
 * (see fuzz_reader.h; a build without libnetcdf fuzzes its refusal). */
#define FUZZ_FORMAT RBF_FORMAT_NETCDF
#include "fuzz_reader.h"
