/* rbf_mpi_render_projection against rbf_render_projection of the whole scene
 * on rank 0: the column densities summed over the ranks' owned particles equal
 * the whole scene's to float rounding (<= 1e-6 of the peak), two fields,
 * per-particle radii, perspective and orthographic. A domain with ghosts is
 * refused (they would count twice), and rbf_mpi_render refuses a ghost-free one. */
#include "mpi_check.h"

#define W 128
#define H 96

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    int rank, size;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    mc_cloud cloud = mc_cloud_clustered(100000, 9, 0.008f, 0.02f), part;
    rbf_scene *whole = rank == 0 ? mc_scene(&cloud, 2, 0) : NULL;
    rbf_mpi_particles local = mc_stripe(&cloud, rank, size, 2, 0, &part);
    rbf_mpi_decompose_options opt = rbf_mpi_decompose_options_default();
    opt.ghosts = 0;
    opt.build_threads = 1;
    rbf_scene *scene = NULL;
    rbf_mpi_domain *domain = NULL;
    rbf_status st = rbf_mpi_decompose(MPI_COMM_WORLD, &local, &opt, &scene, &domain);
    CHECK(st == RBF_OK, "decompose: %s", rbf_last_error());
    rbf_mpi_domain_info info;
    rbf_mpi_domain_get_info(domain, &info);
    CHECK(info.ghosts == 0, "%zu ghosts with options.ghosts = 0", info.ghosts);

    rbf_render_params p = rbf_render_params_default();
    p.width = W;
    p.height = H;
    p.sigma = 3.0f;
    p.threads = 1;
    size_t count = (size_t)W * H * 2;
    float *out = malloc(count * sizeof *out), *ref = malloc(count * sizeof *ref);
    for (int v = 0; v < 2; v++) {
        rbf_camera cam = rbf_camera_default();
        cam.eye[0] = 0.6, cam.eye[1] = 0.9, cam.eye[2] = 3.3;
        if (v == 1) {
            cam.projection = RBF_ORTHOGRAPHIC;
            cam.height = 2.6;
        }
        st = rbf_mpi_render_projection(MPI_COMM_WORLD, domain, scene, &cam, 2, &p, 0, out);
        CHECK(st == RBF_OK, "projection: %s", rbf_last_error());
        if (rank == 0) {
            CHECK(rbf_render_projection(whole, &cam, &p, ref, NULL) == RBF_OK, "%s", rbf_last_error());
            double peak = 0, diff = 0;
            for (size_t i = 0; i < count; i++) {
                peak = fmax(peak, fabs(ref[i]));
                diff = fmax(diff, fabs((double)out[i] - ref[i]));
            }
            printf("view %d, P = %d: max |sum of ranks - whole| = %.3g of a peak %.4g (%.2g)\n", v,
                   size, diff, peak, diff / peak);
            CHECK(peak > 0 && diff <= 1e-6 * peak, "view %d: %g of %g", v, diff, peak);
        }
    }
    rbf_camera cam = rbf_camera_default();
    rbf_tfn_point pts[2] = {{0, {0, 0, 0, 0}}, {3, {1, 0.5f, 0.2f, 2}}};
    rbf_tfn tfns[2] = {{pts, 2}, {pts, 2}};
    rbf_framebuffer *fb = NULL;
    rbf_framebuffer_create(W, H, &fb);
    st = rbf_mpi_render(MPI_COMM_WORLD, domain, scene, &cam, tfns, 2, &p, RBF_COMPOSITE_REDUCE, 0,
                        fb, NULL);
    CHECK(st == RBF_ERR_BAD_PARAMETER && strstr(rbf_last_error(), "no ghosts"), "%s",
          rbf_last_error());
    rbf_mpi_domain_release(domain);
    rbf_scene_release(scene);
    opt.ghosts = 1;
    st = rbf_mpi_decompose(MPI_COMM_WORLD, &local, &opt, &scene, &domain);
    CHECK(st == RBF_OK, "decompose: %s", rbf_last_error());
    st = rbf_mpi_render_projection(MPI_COMM_WORLD, domain, scene, &cam, 2, &p, 0, out);
    CHECK(st == RBF_ERR_BAD_PARAMETER && strstr(rbf_last_error(), "counted twice"), "%s",
          rbf_last_error());
    rbf_framebuffer_release(fb);
    rbf_mpi_domain_release(domain);
    rbf_scene_release(scene);
    rbf_scene_release(whole);
    free(out), free(ref);
    mc_cloud_free(&part);
    mc_cloud_free(&cloud);
    return mc_finish("mpi_projection");
}
