/* Eight threads render one committed scene at once, on every backend the CPU
 * supports, each with two workers of its own: every image equals the one a
 * lone render makes. Built alone with -fsanitize=thread in CI (.ci/run), so
 * ThreadSanitizer checks the renderer's shared state (scene, BVH, dispatch). */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

#include "test_util.h"

#define THREADS 8

typedef struct job {
    const rbf_scene *scene;
    const rbf_camera *cam;
    const rbf_tfn *tf;
    rbf_render_params p;
    rbf_framebuffer *fb;
    rbf_status st;
} job;

static void *render_job(void *arg)
{
    job *j = arg;
    j->st = rbf_render(j->scene, j->cam, j->tf, 1, &j->p, j->fb, NULL);
    return NULL;
}

static void concurrent_renders(void **state)
{
    (void)state;
    tu_cloud cloud = tu_cloud_random(2000, 23, 1.0, NULL, 0.03f, 0.1f, 0.5f, 1.5f, 1);
    rbf_scene *s = tu_scene(&cloud);
    rbf_camera cam = rbf_camera_default();
    cam.eye[2] = 3.5;
    rbf_tfn_point pts[4];
    rbf_tfn tf = tu_tfn_ramp(pts, 3.0f, 4.0f);
    int ran = 0;
    for (int isa = RBF_ISA_SCALAR; isa < RBF_ISA_COUNT; ++isa) {
        if (!rbf_isa_supported((rbf_isa)isa)) {
            printf("  %-6s skipped: not supported by this CPU/OS\n", rbf_isa_name((rbf_isa)isa));
            continue;
        }
        rbf_render_params p = rbf_render_params_default();
        p.width = p.height = 24;
        p.dt = 0.02f;
        p.threads = 2;
        p.tile_size = 8;
        p.isa = (rbf_isa)isa;
        rbf_framebuffer *lone = tu_render(s, &cam, &tf, 1, &p, NULL);
        job jobs[THREADS];
        pthread_t threads[THREADS];
        for (int i = 0; i < THREADS; ++i) {
            jobs[i] = (job){s, &cam, &tf, p, NULL, RBF_ERR_THREAD};
            TU_EXPECT(rbf_framebuffer_create(p.width, p.height, &jobs[i].fb), RBF_OK);
            assert_int_equal(pthread_create(&threads[i], NULL, render_job, &jobs[i]), 0);
        }
        const size_t bytes = (size_t)p.width * p.height * 4 * sizeof(float);
        for (int i = 0; i < THREADS; ++i) {
            pthread_join(threads[i], NULL);
            assert_int_equal(jobs[i].st, RBF_OK);
            assert_memory_equal(rbf_framebuffer_pixels(lone), rbf_framebuffer_pixels(jobs[i].fb),
                                bytes);
            rbf_framebuffer_release(jobs[i].fb);
        }
        printf("  %-6s %d concurrent renders equal the lone one\n", rbf_isa_name((rbf_isa)isa),
               THREADS);
        rbf_framebuffer_release(lone);
        ++ran;
    }
    assert_true(ran > 0);
    rbf_scene_release(s);
    tu_cloud_free(&cloud);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(concurrent_renders)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
