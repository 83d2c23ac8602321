/* Which particles the rays of an image reach (lib/planner/screen_radius.c): the
 * planner's first dt comes from the smallest of them, and a plan stays valid while
 * no smaller one comes on screen. */
#ifndef RBF_SCREEN_RADIUS_H
#define RBF_SCREEN_RADIUS_H
#include "rbfvol.h"
#include "scene/particles.h"

/* The smallest radius in the committed particles. */
double rbf_min_radius(const rbf_particles *p);

/* The smallest radius below `below` of a shown, non-zero particle that some ray
 * of the W x H image passes within sigma radii of; `below` if none does (pass
 * INFINITY for the smallest of all; a finite bound skips every larger particle). */
double rbf_min_radius_on_screen(const rbf_scene *scene, const rbf_camera *camera,
                            const rbf_render_params *p, int W, int H, double sigma, double below);

#endif
