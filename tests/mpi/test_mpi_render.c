/* rbf_mpi_decompose + rbf_mpi_render against rbf_render of the whole scene in
 * one process (rank 0): max abs <= 1e-5 with alpha_ext = 1 and continuous
 * transfer functions, for both compositors, three views (outside, orthographic,
 * eye inside the cloud), two decompositions (cost-weighted with two fields and
 * per-particle radii; count-weighted, one field, lit and coloured by an
 * attribute). The particles start on the ranks as a scrambled stripe. A frame
 * rendered twice is bit-identical, and the digests printed ("digest ...") are
 * compared across two runs by run_twice.sh. usage: test_mpi_render [N] */
#include "mpi_check.h"

#define W 160
#define H 128

static int rank, size;

static rbf_camera view(int v)
{
    rbf_camera c = rbf_camera_default();
    double eye[3][3] = {{0.7, 1.1, 3.4}, {-2.5, 0.4, 1.5}, {0.05, 0.02, 0.3}};
    double at[3][3] = {{0, 0, 0}, {0, 0, 0}, {0.4, -0.3, -1}};
    memcpy(c.eye, eye[v], sizeof c.eye);
    memcpy(c.look_at, at[v], sizeof c.look_at);
    c.fovy_degrees = v == 2 ? 70 : 40;
    if (v == 1) {
        c.projection = RBF_ORTHOGRAPHIC;
        c.height = 2.6;
    }
    return c;
}

static void run_case(const char *name, const mc_cloud *cloud, uint32_t num_fields, int lit,
                     rbf_mpi_weighting weighting)
{
    rbf_tfn_point p0[3] = {{0, {0, 0, 0, 0}}, {3, {1, 0.5f, 0.2f, 2}}, {30, {1, 1, 0.8f, 12}}};
    rbf_tfn_point p1[3] = {{0, {0, 0, 0, 0}}, {3, {0.2f, 0.5f, 1, 2}}, {30, {0.7f, 1, 1, 12}}};
    rbf_tfn tfns[2] = {{p0, 3}, {p1, 3}};
    rbf_tfn_point cmap_pts[2] = {{-1, {0, 0.3f, 1, 1}}, {1, {1, 0.3f, 0, 1}}};
    rbf_tfn cmap = {cmap_pts, 2};
    rbf_render_params p = rbf_render_params_default();
    p.width = W;
    p.height = H;
    p.dt = 0.005f;
    p.sigma = 2.5f;
    p.alpha_ext = 1.0f;
    p.threads = 1;
    p.count_work = 1;
    if (lit) {
        p.lighting = 1;
        p.attribute_colormap = &cmap;
    }

    rbf_scene *whole = rank == 0 ? mc_scene(cloud, num_fields, lit) : NULL;
    mc_cloud part;
    rbf_mpi_particles local = mc_stripe(cloud, rank, size, num_fields, lit, &part);
    rbf_mpi_decompose_options opt = rbf_mpi_decompose_options_default();
    opt.sigma = p.sigma;
    opt.weighting = weighting;
    opt.build_threads = 1;
    rbf_scene *scene = NULL;
    rbf_mpi_domain *domain = NULL;
    rbf_status st = rbf_mpi_decompose(MPI_COMM_WORLD, &local, &opt, &scene, &domain);
    CHECK(st == RBF_OK, "decompose: %s", rbf_last_error());
    if (st != RBF_OK)
        goto out;
    rbf_mpi_domain_info info;
    rbf_mpi_domain_get_info(domain, &info);
    unsigned long long mine[2] = {info.owned, info.ghosts}, sum[2];
    MPI_Allreduce(mine, sum, 2, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    CHECK(sum[0] == cloud->n, "owned particles add up to %llu, not %zu", sum[0], cloud->n);
    CHECK(info.total == cloud->n, "info.total %llu", info.total);
    CHECK(size == 1 ? sum[1] == 0 : sum[1] > 0, "%llu ghosts at P = %d", sum[1], size);
    if (rank == 0)
        printf("%s: P = %d, owned %zu on rank 0, ghosts/owned over all ranks %.4f\n", name, size,
               info.owned, (double)sum[1] / (double)sum[0]);

    rbf_framebuffer *ref = NULL, *fb = NULL, *again = NULL;
    if (rank == 0) {
        rbf_framebuffer_create(W, H, &ref);
        rbf_framebuffer_create(W, H, &fb);
        rbf_framebuffer_create(W, H, &again);
    }
    for (int v = 0; v < 3; v++) {
        rbf_camera cam = view(v);
        if (rank == 0) {
            st = rbf_render(whole, &cam, tfns, (int)num_fields, &p, ref, NULL);
            CHECK(st == RBF_OK, "rbf_render: %s", rbf_last_error());
        }
        for (int how = 0; how < 2; how++) {
            rbf_mpi_stats stats;
            for (int rep = 0; rep < 2; rep++) {
                st = rbf_mpi_render(MPI_COMM_WORLD, domain, scene, &cam, tfns, (int)num_fields, &p,
                                    (rbf_compositor)how, 0, rep ? again : fb, &stats);
                CHECK(st == RBF_OK, "rbf_mpi_render: %s", rbf_last_error());
                if (rep == 1)
                    CHECK(!stats.order_changed, "the same view rebuilt the ordered communicator");
            }
            if (rank == 0) {
                const float *a = rbf_framebuffer_pixels(fb), *r = rbf_framebuffer_pixels(ref);
                size_t floats = 4 * (size_t)W * H;
                double diff = mc_max_abs(a, r, floats), mean_a = 0;
                for (size_t i = 3; i < floats; i += 4)
                    mean_a += r[i] / (double)(W * H);
                printf("%s view %d %s: max |mpi - rbf_render| = %.3g (mean alpha %.3f), render "
                       "cpu max/mean %.2f, evaluations max/mean %.3f\n",
                       name, v, how ? "reduce_scatter" : "reduce", diff, mean_a,
                       stats.render_cpu_ms_max / stats.render_cpu_ms_mean,
                       (double)stats.evaluations_max * size / (double)stats.evaluations_sum);
                CHECK(diff <= 1e-5, "%s view %d compositor %d: max abs %g", name, v, how, diff);
                CHECK(mean_a > 0.05, "view %d shows almost nothing (%g)", v, mean_a);
                CHECK(memcmp(a, rbf_framebuffer_pixels(again), floats * sizeof(float)) == 0,
                      "the same frame twice is not bit-identical");
                printf("digest %s view %d compositor %d %016llx\n", name, v, how,
                       (unsigned long long)mc_digest(a, floats));
            }
        }
    }
    rbf_framebuffer_release(ref);
    rbf_framebuffer_release(fb);
    rbf_framebuffer_release(again);
out:
    rbf_mpi_domain_release(domain);
    rbf_scene_release(scene);
    rbf_scene_release(whole);
    mc_cloud_free(&part);
}

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    size_t n = argc > 1 ? (size_t)atol(argv[1]) : 150000;
    mc_cloud cloud = mc_cloud_clustered(n, 42, 0.008f, 0.02f);
    run_case("cost-2fields", &cloud, 2, 0, RBF_MPI_WEIGHT_COST);
    run_case("count-lit-attribute", &cloud, 1, 1, RBF_MPI_WEIGHT_COUNT);
    mc_cloud_free(&cloud);
    return mc_finish("mpi_render");
}
