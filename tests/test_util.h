/* Shared helpers of the CMocka tests: deterministic scenes, transfer
 * functions, image comparison, and the backend under test (RBFVOL_ISA). */
#ifndef RBF_TEST_UTIL_H
#define RBF_TEST_UTIL_H
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "rbfvol.h"

/* Deterministic uniform numbers in [0, 1) (splitmix64). */
double tu_rand(uint64_t *state);

typedef struct tu_cloud {
    size_t n;
    float *xyz, *radii, *values;
    uint32_t *fields;
    uint32_t num_fields;
    float radius_const; /* used when radii is NULL */
} tu_cloud;

/* n particles in the box [-1,1]^3 scaled by extent, offset by `offset`;
 * radii in [rmin, rmax] (per particle unless rmin == rmax), values in [vmin, vmax]. */
tu_cloud tu_cloud_random(size_t n, uint64_t seed, double extent, const double offset[3],
                         float rmin, float rmax, float vmin, float vmax, uint32_t num_fields);
void tu_cloud_free(tu_cloud *c);
/* Creates and commits a scene from a cloud (asserts success). */
rbf_scene *tu_scene(const tu_cloud *c);
/* One particle at the origin, radius 1, value 1, committed. */
rbf_scene *tu_one_particle(void);

/* A ramp over [0, vmax]: colour black -> orange -> white, A from 0 to amax. */
rbf_tfn tu_tfn_ramp(rbf_tfn_point pts[4], float vmax, float amax);

typedef struct tu_diff {
    double rmse, max_abs;
    double mean_a, mean_b;
} tu_diff;
tu_diff tu_compare(const rbf_framebuffer *a, const rbf_framebuffer *b);

/* The backend under test: RBF_ISA_AUTO resolved (RBFVOL_ISA honoured). Calls
 * cmocka's skip() with a visible message when the CPU lacks it. */
rbf_isa tu_backend_or_skip(void);

/* The close-up view of a unit cloud centred at `centre`: from centre + (0.6, 0.9, 3.3),
 * 40 degrees (orthographic: 2.6 high). */
rbf_camera tu_camera_close(const double centre[3], int ortho);
/* A small frame (48 x 40) on the backend under test (skips when the CPU lacks it),
 * dt half the smallest radius, no early termination, work counted. */
rbf_render_params tu_params_close(float rmin);

/* Renders with params (asserts success) into a new framebuffer. */
rbf_framebuffer *tu_render(const rbf_scene *s, const rbf_camera *cam, const rbf_tfn *tfns,
                           int num_tfns, const rbf_render_params *p, rbf_render_stats *stats);
rbf_framebuffer *tu_reference(const rbf_scene *s, const rbf_camera *cam, const rbf_tfn *tfns,
                              int num_tfns, const rbf_render_params *p);

/* Asserts st == expected and that the message is non-empty. */
#define TU_EXPECT(call, expected)                                                                \
    do {                                                                                         \
        rbf_status st_ = (call);                                                                 \
        if (st_ != (expected))                                                                   \
            fail_msg("%s returned %s, expected %s (%s)", #call, rbf_status_name(st_),           \
                     rbf_status_name(expected), rbf_last_error());                               \
        if ((expected) != RBF_OK)                                                                \
            assert_true(rbf_last_error()[0] != '\0');                                            \
    } while (0)

#endif
