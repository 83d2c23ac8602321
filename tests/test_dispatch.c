/* Run-time backend selection: each backend the CPU supports can be forced and
 * is the one that runs; forcing one it lacks is RBF_ERR_ISA_UNSUPPORTED (shown
 * as skipped for that backend); RBFVOL_ISA overrides RBF_ISA_AUTO. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

static void force_each_backend(void **state)
{
    (void)state;
    rbf_scene *s = tu_one_particle();
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 1.0f, 2.0f);
    rbf_camera cam = rbf_camera_default();
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 8;
    rbf_framebuffer *fb = NULL;
    TU_EXPECT(rbf_framebuffer_create(8, 8, &fb), RBF_OK);
    unsetenv("RBFVOL_ISA");
    assert_true(rbf_isa_supported(RBF_ISA_SCALAR));
    for (int i = RBF_ISA_SCALAR; i < RBF_ISA_COUNT; ++i) {
        const rbf_isa isa = (rbf_isa)i;
        int lanes, w, h;
        rbf_isa_packet_shape(isa, &lanes, &w, &h);
        assert_int_equal(lanes, w * h);
        rbf_isa parsed;
        TU_EXPECT(rbf_isa_from_name(rbf_isa_name(isa), &parsed), RBF_OK);
        assert_int_equal(parsed, isa);
        p.isa = isa;
        rbf_render_stats st;
        if (rbf_isa_supported(isa)) {
            TU_EXPECT(rbf_render(s, &cam, &tf, 1, &p, fb, &st), RBF_OK);
            assert_int_equal(st.isa, isa);
            printf("  %-7s %2d lanes, %dx%d packets: forced and ran\n", rbf_isa_name(isa), lanes, w, h);
        } else {
            TU_EXPECT(rbf_render(s, &cam, &tf, 1, &p, fb, &st), RBF_ERR_ISA_UNSUPPORTED);
            assert_true(strstr(rbf_last_error(), rbf_isa_name(isa)) != NULL);
            printf("  %-7s skipped: not supported by this CPU/OS (forcing it: %s)\n", rbf_isa_name(isa),
                   rbf_last_error());
        }
    }
    rbf_framebuffer_release(fb);
    rbf_scene_release(s);
}

static void environment_override(void **state)
{
    (void)state;
    rbf_isa out, widest = RBF_ISA_SCALAR;
    unsetenv("RBFVOL_ISA");
    TU_EXPECT(rbf_isa_resolve(RBF_ISA_AUTO, &out), RBF_OK);
    for (int i = RBF_ISA_SCALAR; i < RBF_ISA_COUNT; ++i)
        if (rbf_isa_supported((rbf_isa)i))
            widest = (rbf_isa)i;
    assert_int_equal(out, widest); /* auto = the widest supported */
    for (int i = RBF_ISA_SCALAR; i < RBF_ISA_COUNT; ++i) {
        setenv("RBFVOL_ISA", rbf_isa_name((rbf_isa)i), 1);
        if (rbf_isa_supported((rbf_isa)i)) {
            TU_EXPECT(rbf_isa_resolve(RBF_ISA_AUTO, &out), RBF_OK);
            assert_int_equal(out, i);
        } else {
            TU_EXPECT(rbf_isa_resolve(RBF_ISA_AUTO, &out), RBF_ERR_ISA_UNSUPPORTED);
        }
        /* an explicit request beats the environment */
        TU_EXPECT(rbf_isa_resolve(RBF_ISA_SCALAR, &out), RBF_OK);
        assert_int_equal(out, RBF_ISA_SCALAR);
    }
    setenv("RBFVOL_ISA", "avx1024", 1);
    TU_EXPECT(rbf_isa_resolve(RBF_ISA_AUTO, &out), RBF_ERR_BAD_PARAMETER);
    assert_true(strstr(rbf_last_error(), "RBFVOL_ISA=avx1024") != NULL);
    TU_EXPECT(rbf_isa_from_name("neon", &out), RBF_ERR_BAD_PARAMETER);
    unsetenv("RBFVOL_ISA");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(force_each_backend),
        cmocka_unit_test(environment_override),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
