/* A particle file (XYZ, PDB, LAMMPS dump, HDF5 snapshot, .npy) rendered to an
 * image with the three rbfvol libraries: rbfvol_io reads it, rbfvol renders it
 * from a camera framing the particles, rbfvol_image writes it.
 * Run: ./render_file PARTICLES OUT.png   (exits 1 on any error) */
#include <rbfvol.h>
#include <rbfvol_image.h>
#include <rbfvol_io.h>

#include <stdio.h>

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: render_file PARTICLES OUT.png|.exr|.pfm|.raw\n");
        return 2;
    }
    /* Check the output before the work, so a typo costs nothing. */
    if (rbf_image_check_path(argv[2], NULL) != RBF_OK) {
        fprintf(stderr, "render_file: %s\n", rbf_last_error());
        return 1;
    }
    rbf_particle_data data;
    rbf_io_error err;
    if (rbf_read_particles(argv[1], NULL, &data, &err) != RBF_OK) {
        char msg[600];
        fprintf(stderr, "render_file: %s\n", rbf_io_error_format(&err, msg, sizeof msg));
        return 1;
    }
    int rc = 1;
    rbf_scene *scene = NULL;
    rbf_framebuffer *fb = NULL;
    rbf_colormap map = {0};
    rbf_scene_info info;
    if (rbf_scene_create(&scene) != RBF_OK || rbf_particle_data_apply(&data, scene) != RBF_OK ||
        rbf_scene_commit(scene) != RBF_OK || rbf_scene_get_info(scene, &info) != RBF_OK)
        goto fail;

    /* Look at the particles from +z (perspective), their supports (sigma 2)
     * filling 85 % of the frame: the library's fit. */
    rbf_camera_fit_spec view = rbf_camera_fit_spec_default();
    rbf_camera cam;
    if (rbf_camera_fit_view("z", NULL, &view) != RBF_OK)
        goto fail;
    view.projection = RBF_PERSPECTIVE;
    if (rbf_camera_fit_scene(scene, 2.0f, &view, &cam, NULL) != RBF_OK)
        goto fail;

    /* One colour map for every field (the file's fields, e.g. one per element). */
    if (rbf_colormap_builtin("viridis", 0.0f, 1.0f, 0.0f, 2.0f / info.max_radius, &map, &err) != RBF_OK) {
        char msg[600];
        fprintf(stderr, "render_file: %s\n", rbf_io_error_format(&err, msg, sizeof msg));
        goto out;
    }
    rbf_tfn tfns[64];
    int nf = (int)info.num_fields;
    if (nf > 64) {
        fprintf(stderr, "render_file: %d fields; this example handles up to 64\n", nf);
        goto out;
    }
    for (int m = 0; m < nf; ++m)
        tfns[m] = rbf_colormap_tfn(&map);

    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 256;
    p.dt = 0.25f * info.max_radius;
    rbf_render_stats st;
    rbf_image_options io = rbf_image_options_default();
    io.background[3] = 1.0f; /* opaque black behind the particles */
    if (rbf_framebuffer_create(p.width, p.height, &fb) != RBF_OK ||
        rbf_render(scene, &cam, tfns, nf, &p, fb, &st) != RBF_OK ||
        rbf_image_write_framebuffer(argv[2], fb, &io) != RBF_OK)
        goto fail;
    printf("%s: %zu particles, %d field(s), %.1f ms; wrote %s\n", argv[1], info.num_particles, nf,
           st.ms, argv[2]);
    rc = 0;
    goto out;
fail:
    fprintf(stderr, "render_file: %s\n", rbf_last_error());
out:
    rbf_colormap_free(&map);
    rbf_framebuffer_release(fb);
    rbf_scene_release(scene);
    rbf_particle_data_free(&data);
    return rc;
}
