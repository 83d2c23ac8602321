/* What a plan was made for, and whether it still holds (lib/planner/plan_reuse.c,
 * docs/accuracy.md "Reusing a plan"). */
#ifndef RBF_PLAN_REUSE_H
#define RBF_PLAN_REUSE_H
#include "rbfvol.h"

/* The planner's render arguments (target_error in range; the rest as a render
 * with target_error 0 checks them, at 1 x 1: the pilots' size is the planner's). */
rbf_status rbf_check_planned_render(const rbf_scene *scene, const rbf_camera *camera,
                                    const rbf_tfn *tfns, int num_tfns,
                                    const rbf_render_params *in);

/* Records in plan what it was made for (the fields rbf_error_plan_still_valid
 * compares). The arguments were checked. */
void rbf_plan_record_context(rbf_error_plan *plan, const rbf_scene *scene,
                             const rbf_camera *camera, const rbf_tfn *tfns, int num_tfns,
                             const rbf_render_params *in);

#endif
