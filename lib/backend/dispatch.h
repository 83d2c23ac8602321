/* Backend and variant choice (lib/backend/dispatch.c); the public rbf_isa_* calls
 * are declared in rbfvol.h. */
#ifndef RBF_DISPATCH_H
#define RBF_DISPATCH_H
#include <stddef.h>
#include <stdint.h>

#include "kernel_api.h"
#include "rbfvol.h"

/* The backend table entry of an ISA (any ISA, supported here or not;
 * RBF_ISA_AUTO and out-of-range values give scalar). */
const rbf_backend *rbf_backend_for(rbf_isa isa);

/* The variant a prepared frame needs: the leanest the scene and parameters allow. */
rbf_variant rbf_frame_variant(const rbf_frame *f);

/* The entry point of backend b for frame f (counted, see rbf_variant_runs). */
rbf_tile_fn rbf_tile_for(const rbf_backend *b, const rbf_frame *f);

/* "lean" or the variant's features joined by '+' (e.g. "multi_field+per_radius"). */
const char *rbf_variant_name(rbf_variant v, char *buf, size_t size);

/* How many frames this process rendered with entry point (isa, v). */
uint64_t rbf_variant_runs(rbf_isa isa, rbf_variant v);

/* The projection variant particles p need (RBF_VARIANT_MULTI_FIELD |
 * RBF_VARIANT_PER_RADIUS bits), and backend b's entry point for it (counted
 * and logged like the tiles, see rbf_projection_runs). */
unsigned rbf_projection_variant(const rbf_particles *p);
rbf_projection_fn rbf_projection_for(const rbf_backend *b, const rbf_particles *p);

/* How many projections this process ran with entry point (isa, v). */
uint64_t rbf_projection_runs(rbf_isa isa, unsigned v);

#endif
