/* The README's library example as a complete program: a cloud of Gaussian
 * particles rendered once, errors checked at every call, and the image written
 * with rbfvol_image if a path is given.
 *
 * Build against an installed rbfvol (see examples/README.md):
 *   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/your/prefix && cmake --build build-examples
 *   cc -std=c99 render_cloud.c $(pkg-config --cflags --libs rbfvol-image) -o render_cloud
 * Run: ./render_cloud [OUT.png|.exr|.pfm|.raw]  (prints the version, the image's
 * coverage and the render time; exits 1 on any error, a failed write included) */
#include <rbfvol.h>
#include <rbfvol_image.h>
#include <rbfvol_version.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CHECK(call)                                                        \
    do {                                                                   \
        if ((call) != RBF_OK) {                                            \
            fprintf(stderr, "render_cloud: %s: %s\n", #call, rbf_last_error()); \
            return 1;                                                      \
        }                                                                  \
    } while (0)

/* Uniform in [0, 1): a small LCG, so every run renders the same cloud. */
static float uniform(unsigned long *state)
{
    *state = *state * 6364136223846793005ul + 1442695040888963407ul;
    return (float)((*state >> 40) & 0xffffff) / 16777216.0f;
}

int main(int argc, char **argv)
{
    if (strcmp(rbf_version(), RBFVOL_VERSION_STRING) != 0) {
        fprintf(stderr, "render_cloud: built with rbfvol %s headers, runs with library %s\n",
                RBFVOL_VERSION_STRING, rbf_version());
        return 1;
    }

    /* 2000 particles in a unit cube around the origin, radii 0.02-0.05, values 0.5-1. */
    enum { N = 2000 };
    static float xyz[3 * N], radii[N], values[N];
    unsigned long seed = 1;
    float r = 0.02f;
    for (size_t i = 0; i < N; ++i) {
        for (int c = 0; c < 3; ++c)
            xyz[3 * i + (size_t)c] = uniform(&seed) - 0.5f;
        radii[i] = 0.02f + 0.03f * uniform(&seed);
        values[i] = 0.5f + 0.5f * uniform(&seed);
    }

    rbf_scene *scene;
    CHECK(rbf_scene_create(&scene));
    CHECK(rbf_scene_set_positions(scene, xyz, N));  /* 3n floats; copied */
    CHECK(rbf_scene_set_radii(scene, radii, N));    /* or rbf_scene_set_radius(scene, r) */
    CHECK(rbf_scene_set_values(scene, values, N));  /* or rbf_scene_set_value(scene, k) */
    CHECK(rbf_scene_commit(scene));                 /* validates, centres, builds the BVH */

    rbf_camera cam = rbf_camera_default();          /* perspective; or RBF_ORTHOGRAPHIC */
    cam.eye[0] = 0.0; cam.eye[1] = 0.0; cam.eye[2] = 2.5;
    cam.look_at[0] = cam.look_at[1] = cam.look_at[2] = 0.0;
    rbf_tfn_point pts[2] = {{0.0f, {0, 0, 0, 0}}, {2.0f, {1, 0.8f, 0.3f, 4.0f}}};
    rbf_tfn tf = {pts, 2};                          /* one per field; A = extinction per unit length */
    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 256;
    p.dt = 0.5f * r;                                /* sample spacing: pick it from the radii */
    rbf_framebuffer *fb;
    CHECK(rbf_framebuffer_create(p.width, p.height, &fb));
    rbf_render_stats st;
    CHECK(rbf_render(scene, &cam, &tf, 1, &p, fb, &st)); /* float RGBA, linear, premultiplied */

    /* The cloud covers the middle of the image: some pixels must be opaque-ish. */
    const float *px = rbf_framebuffer_pixels(fb);
    size_t covered = 0;
    for (size_t i = 0; i < (size_t)p.width * (size_t)p.height; ++i)
        covered += px[4 * i + 3] > 0.01f;
    printf("rbfvol %s: %d x %d, %s backend, %.1f ms, %zu of %d pixels covered\n", rbf_version(),
           p.width, p.height, rbf_isa_name(st.isa), st.ms, covered, p.width * p.height);

    if (argc > 1) { /* composited over opaque black; every failure is reported */
        rbf_image_options io = rbf_image_options_default();
        io.background[3] = 1.0f;
        CHECK(rbf_image_write_framebuffer(argv[1], fb, &io));
        printf("wrote %s\n", argv[1]);
    }
    rbf_framebuffer_release(fb);
    rbf_scene_release(scene);
    return covered > 0 ? 0 : 1;
}
