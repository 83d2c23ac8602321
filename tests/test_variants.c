/* The variant table: every compiled (backend x variant) entry point renders a
 * scene that needs it (dispatch must pick exactly that entry point), once
 * with each exp mode (a runtime branch inside every entry point), and is
 * compared with the double-precision reference, within the core bounds
 * (RMSE <= 1e-5, max <= 2e-3 at alpha_ext = 1; fast exp within 20x, as in
 * test_render). A backend the CPU lacks is skipped, saying so. Which entry
 * points the whole suite ran is checked by tools/scripts/check_variant_coverage.sh. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "backend/dispatch.h"
#include "test_util.h"

#define RMSE_BOUND 1e-5
#define MAX_BOUND 2e-3

typedef struct entry {
    rbf_isa isa;
    rbf_variant v;
    int fast_exp;
    char name[96];
} entry;

static void render_entry(void **state)
{
    const entry *e = *state;
    if (!rbf_isa_supported(e->isa)) {
        printf("  %s: skipped, backend %s not supported by this CPU/OS\n", e->name,
               rbf_isa_name(e->isa));
        skip();
    }
    const int per_radius = (e->v & RBF_VARIANT_PER_RADIUS) != 0;
    const uint32_t fields = (e->v & RBF_VARIANT_MULTI_FIELD) ? 3 : 1;
    /* the scene needs exactly the variant's features */
    /* the seed each (variant, exp) pair had when exp was a variant bit */
    const uint64_t seed = 11 + (e->v << 1 | (unsigned)e->fast_exp);
    tu_cloud cloud = tu_cloud_random(1500, seed, 1.0, NULL, per_radius ? 0.04f : 0.07f,
                                     per_radius ? 0.1f : 0.07f, 0.5f, 1.5f, fields);
    rbf_scene *s = tu_scene(&cloud);
    const int by_attribute = (e->v & RBF_VARIANT_ATTRIBUTE) != 0;
    float *attr = NULL;
    if (by_attribute) { /* an attribute that varies across the cloud: x + 0.5 y */
        attr = malloc(cloud.n * sizeof *attr);
        assert_non_null(attr);
        for (size_t i = 0; i < cloud.n; ++i)
            attr[i] = cloud.xyz[3 * i] + 0.5f * cloud.xyz[3 * i + 1];
        TU_EXPECT(rbf_scene_set_attribute(s, attr, cloud.n), RBF_OK);
        TU_EXPECT(rbf_scene_commit(s), RBF_OK);
    }
    const rbf_tfn_point map_pts[3] = {{-1.0f, {0.1f, 0.2f, 0.9f, 1.0f}},
                                      {0.0f, {0.9f, 0.9f, 0.9f, 1.0f}},
                                      {1.0f, {0.9f, 0.1f, 0.1f, 1.0f}}};
    const rbf_tfn map = {map_pts, 3};
    rbf_camera cam = rbf_camera_default();
    cam.eye[0] = 0.7, cam.eye[1] = 0.9, cam.eye[2] = 3.2;
    cam.fovy_degrees = 40.0;
    rbf_tfn_point pts[3][4];
    rbf_tfn tf[3];
    for (uint32_t m = 0; m < fields; ++m) {
        tf[m] = tu_tfn_ramp(pts[m], 2.5f, 5.0f);
        pts[m][1].rgba[m % 3] = 0.2f; /* fields differ in colour */
    }
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 40;
    p.dt = 0.01f;
    p.sigma = 3.0f; /* sigma 2's 13.5% jump at the cut lets float-rounding flips at support
                       boundaries alone exceed the RMSE bound (see test_render) */
    p.alpha_ext = 1.0f;
    p.isa = e->isa;
    p.exp_mode = e->fast_exp ? RBF_EXP_FAST : RBF_EXP_ACCURATE;
    p.lighting = (e->v & RBF_VARIANT_LIT) != 0;
    p.light_dir[0] = 0.3f, p.light_dir[1] = 0.8f, p.light_dir[2] = 0.6f; /* not the headlight */
    if (by_attribute)
        p.attribute_colormap = &map;
    rbf_framebuffer *ref = tu_reference(s, &cam, tf, (int)fields, &p);
    const uint64_t before = rbf_variant_runs(e->isa, e->v);
    rbf_framebuffer *fb = tu_render(s, &cam, tf, (int)fields, &p, NULL);
    assert_true(rbf_variant_runs(e->isa, e->v) == before + 1); /* this entry point ran */
    tu_diff d = tu_compare(fb, ref);
    const double scale = e->fast_exp ? 20.0 : 1.0;
    printf("  %-40s vs reference: rmse %.2e max %.2e (mean %.4f)\n", e->name, d.rmse, d.max_abs,
           d.mean_b);
    assert_true(d.mean_b > 0.01); /* not an empty image */
    assert_true(d.rmse <= RMSE_BOUND * scale && d.max_abs <= MAX_BOUND * scale);
    rbf_framebuffer_release(fb);
    rbf_framebuffer_release(ref);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
    free(attr);
}

int main(void)
{
    /* 4 backends x RBF_VARIANT_COUNT x 2 exp modes */
    static entry entries[(RBF_ISA_COUNT - 1) * RBF_VARIANT_COUNT * 2];
    static struct CMUnitTest tests[(RBF_ISA_COUNT - 1) * RBF_VARIANT_COUNT * 2];
    int n = 0;
    for (int isa = RBF_ISA_SCALAR; isa < RBF_ISA_COUNT; ++isa)
        for (unsigned v = 0; v < RBF_VARIANT_COUNT; ++v)
            for (int fast = 0; fast <= 1; ++fast, ++n) {
                entry *e = &entries[n];
                char vname[64];
                e->isa = (rbf_isa)isa;
                e->v = v;
                e->fast_exp = fast;
                snprintf(e->name, sizeof e->name, "%s variant %u (%s), %s exp",
                         rbf_isa_name(e->isa), v, rbf_variant_name(v, vname, sizeof vname),
                         fast ? "fast" : "accurate");
                tests[n] = (struct CMUnitTest){e->name, render_entry, NULL, NULL, e};
            }
    return _cmocka_run_group_tests("variants", tests, (size_t)n, NULL, NULL);
}
