/* The packet kernel, written once against packet.h and compiled once per ISA
 * by kernel_<isa>.c (which includes its isa_<name>.h first).
 *
 * Per group of 2 x 2 packets of rays (DESIGN.md section 2; the group shares
 * what neighbouring packets would each have done alike):
 *   1. rays are set up (shared scalar code, so every backend samples the same
 *      points) with their sample index range [klo, khi);
 *   2. window: the next K sample indices, each packet's bounding cylinder over
 *      them, and the group's;
 *   3. the BVH is traversed once by the group: a node is entered when its
 *      centre box grown by sigma * max radius meets some active lane's part
 *      of the window (slab test per lane, packet by packet);
 *   4. in a leaf, particles are filtered RBF_LANES at a time against the
 *      group's cylinder into candidates; each packet filters the candidates
 *      against its own cylinder, which also bounds each survivor's rows;
 *   5. the kernel runs over (row, survivor) jobs and adds w exp2(a |x_k - p|^2)
 *      to the rows where |x_k - p| <= sigma r, x_k the lanes' tabulated
 *      sample positions;
 *   6. per packet, the rows some particle reached are classified and
 *      composited front to back; lanes that reach alpha_ext stop;
 *   7. next window until every lane has stopped or left the volume.
 *
 * Each stage lives in its own template under kernel/ (included below in
 * dependency order; each says what it owns):
 *   packet_tpl.h    rays per lane, the bounding cylinder of a pass
 *   rays_tpl.h      ray set-up, in double vectors, bit for bit lib/frame/rays.c's
 *   window_tpl.h    the window's sample positions and buffer rows
 *   lists_tpl.h     candidates, survivors, jobs; the group's state
 *   eval_tpl.h      the kernel proper (add_row) over the jobs of one flush
 *   filter_tpl.h    leaf and packet filters, the per-variant processing
 *   traverse_tpl.h  BVH traversal by the group
 *   blend_tpl.h     classification, opacity, front-to-back compositing
 *   sphere_tpl.h    opaque spheres: first hits through the BVH, clip, composite
 *   projection_tpl.h  projection mode: erf, packets through the BVH, closed-form sums
 *   group_tpl.h     one group from set-up to pixels; the tile entry points
 *   backend_tpl.h   the exported rbf_backend record and its test helpers
 *
 * Specialised at compile time by one variant descriptor (rbf_variant in
 * kernel_api.h, a constant in every entry point): per-particle radius or one
 * radius; one field or many; shading (gradient sums) or not; colour by
 * attribute (attribute sums) or not. How exp is computed is a runtime
 * branch per flush of the kernel's jobs (eval_tpl.h). */
#include <math.h>
#include <string.h>

#include "kernel_api.h"
#include "packet.h"

#ifdef RBF_PROFILE /* keep the stages apart in profiles */
#define RBF_INLINE static __attribute__((noinline))
#else
#define RBF_INLINE static inline __attribute__((always_inline))
#endif
#define RBF_LOG2E 1.4426950408889634f
#define RBF_BIG 1.0e30f
#define L RBF_LANES

/* The features of a variant, as constants where v is one. */
#define RBF_PER_RADIUS(v) (((v) & RBF_VARIANT_PER_RADIUS) != 0)
#define RBF_MULTI_FIELD(v) (((v) & RBF_VARIANT_MULTI_FIELD) != 0)
#define RBF_LIT(v) (((v) & RBF_VARIANT_LIT) != 0)
#define RBF_ATTRIBUTE(v) (((v) & RBF_VARIANT_ATTRIBUTE) != 0)

#include "kernel/packet_tpl.h"
#include "kernel/rays_tpl.h"
#include "kernel/window_tpl.h"
#include "kernel/steps_tpl.h"
#include "kernel/lists_tpl.h"
#include "kernel/eval_tpl.h"
#include "kernel/filter_tpl.h"
#include "kernel/traverse_tpl.h"
#include "kernel/blend_tpl.h"
#include "kernel/sphere_tpl.h"
#include "kernel/projection_tpl.h"
#include "kernel/group_tpl.h"
#include "kernel/backend_tpl.h"

#undef L
