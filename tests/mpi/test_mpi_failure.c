/* Failures: one rank's bad input makes every rank return the same error with
 * the failing rank's message (no rank left waiting in a collective: CTest's
 * timeout would catch a hang), and a difference between ranks is named.
 *   - a NaN position on the last rank (decompose): RBF_ERR_NONFINITE_POSITION
 *     everywhere, "rank P-1: ... particle ...";
 *   - the camera differs on the last rank (render): RBF_ERR_BAD_PARAMETER
 *     naming "camera"; the same for the transfer functions and the parameters;
 *   - dt = -1, NULL tfns or a NULL domain on the last rank only: its error on
 *     every rank;
 *   - target_error and a sigma above the ghosts' are refused on every rank;
 *   - domain_from_boxes: a k-d partition is accepted, overlapping boxes are
 *     refused on every rank with the core's reason.
 * After each failure the ranks go on to the next case: nothing is left half-done. */
#include "mpi_check.h"

static int rank, size;

/* every rank's status equal to `expected`, its message holding `needle` */
static void expect_all(rbf_status st, rbf_status expected, const char *needle, const char *what)
{
    CHECK(st == expected, "%s: status %s, expected %s (%s)", what, rbf_status_name(st),
          rbf_status_name(expected), rbf_last_error());
    CHECK(!needle || strstr(rbf_last_error(), needle), "%s: message \"%s\" lacks \"%s\"", what,
          rbf_last_error(), needle);
    if (rank == 0)
        printf("%s: %s \"%s\"\n", what, rbf_status_name(st), rbf_last_error());
}

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    int last = size - 1;
    char last_prefix[32];
    snprintf(last_prefix, sizeof last_prefix, "rank %d: ", last);
    mc_cloud cloud = mc_cloud_clustered(4000, 7, 0.03f, 0.05f), part;
    rbf_mpi_particles local = mc_stripe(&cloud, rank, size, 1, 0, &part);
    rbf_mpi_decompose_options opt = rbf_mpi_decompose_options_default();
    rbf_scene *scene = NULL;
    rbf_mpi_domain *domain = NULL;

    /* a NaN on the last rank */
    if (rank == last && part.n > 2)
        part.xyz[3 * 2 + 1] = NAN;
    rbf_status st = rbf_mpi_decompose(MPI_COMM_WORLD, &local, &opt, &scene, &domain);
    expect_all(st, RBF_ERR_NONFINITE_POSITION, last_prefix, "NaN on the last rank");
    CHECK(!scene && !domain, "outputs set after a failure");
    if (rank == last && part.n > 2)
        part.xyz[3 * 2 + 1] = 0.25;

    /* a NULL output on the last rank */
    st = rbf_mpi_decompose(MPI_COMM_WORLD, &local, &opt, rank == last ? NULL : &scene, &domain);
    expect_all(st, RBF_ERR_NULL_ARGUMENT, "local_scene", "NULL local_scene on the last rank");

    st = rbf_mpi_decompose(MPI_COMM_WORLD, &local, &opt, &scene, &domain);
    expect_all(st, RBF_OK, NULL, "good input");
    if (st != RBF_OK)
        return mc_finish("mpi_failure");

    rbf_tfn_point pts[2] = {{0, {0, 0, 0, 0}}, {3, {1, 0.5f, 0.2f, 2}}};
    rbf_tfn tfn = {pts, 2};
    rbf_render_params p = rbf_render_params_default();
    p.width = 48;
    p.height = 40;
    p.dt = 0.02f;
    p.threads = 1;
    rbf_camera cam = rbf_camera_default();
    cam.eye[2] = 4;
    rbf_framebuffer *fb = NULL;
    rbf_framebuffer_create(p.width, p.height, &fb);
    st = rbf_mpi_render(MPI_COMM_WORLD, domain, scene, &cam, &tfn, 1, &p, RBF_COMPOSITE_REDUCE, 0,
                        fb, NULL);
    expect_all(st, RBF_OK, NULL, "a good frame");

    if (size > 1) {
        rbf_camera other = cam;
        other.eye[0] += rank == last ? 1e-9 : 0;
        st = rbf_mpi_render(MPI_COMM_WORLD, domain, scene, &other, &tfn, 1, &p,
                            RBF_COMPOSITE_REDUCE, 0, fb, NULL);
        expect_all(st, RBF_ERR_BAD_PARAMETER, "different camera", "the camera differs on the last rank");

        rbf_tfn_point pts2[2] = {{0, {0, 0, 0, 0}}, {3, {1, 0.5f, 0.2f, 2.5f}}};
        rbf_tfn tfn2 = {rank == last ? pts2 : pts, 2};
        st = rbf_mpi_render(MPI_COMM_WORLD, domain, scene, &cam, &tfn2, 1, &p,
                            RBF_COMPOSITE_REDUCE, 0, fb, NULL);
        expect_all(st, RBF_ERR_BAD_PARAMETER, "different transfer functions", "a tfn differs on the last rank");

        rbf_render_params q = p;
        q.kappa = rank == last ? 2.0f : 1.0f;
        st = rbf_mpi_render(MPI_COMM_WORLD, domain, scene, &cam, &tfn, 1, &q,
                            RBF_COMPOSITE_REDUCE, 0, fb, NULL);
        expect_all(st, RBF_ERR_BAD_PARAMETER, "different kappa (a render parameter)", "kappa differs on the last rank");

        q = p;
        q.threads = rank + 1; /* allowed to differ: the image does not depend on it */
        st = rbf_mpi_render(MPI_COMM_WORLD, domain, scene, &cam, &tfn, 1, &q,
                            RBF_COMPOSITE_REDUCE, 0, fb, NULL);
        expect_all(st, RBF_OK, NULL, "threads differ (allowed)");

        st = rbf_mpi_render(MPI_COMM_WORLD, domain, scene, &cam, &tfn, 1, &p,
                            rank == last ? RBF_COMPOSITE_REDUCE_SCATTER : RBF_COMPOSITE_REDUCE, 0,
                            fb, NULL);
        expect_all(st, RBF_ERR_BAD_PARAMETER, "different root or compositor", "the compositor differs on the last rank");
    }
    rbf_render_params bad = p;
    if (rank == last)
        bad.dt = -1;
    st = rbf_mpi_render(MPI_COMM_WORLD, domain, scene, &cam, &tfn, 1, &bad, RBF_COMPOSITE_REDUCE, 0,
                        fb, NULL);
    expect_all(st, RBF_ERR_BAD_DT, last_prefix, "dt = -1 on the last rank");

    st = rbf_mpi_render(MPI_COMM_WORLD, domain, scene, &cam, rank == last ? NULL : &tfn, 1, &p,
                        RBF_COMPOSITE_REDUCE, 0, fb, NULL);
    expect_all(st, RBF_ERR_NULL_ARGUMENT, "tfns", "NULL tfns on the last rank");

    st = rbf_mpi_render(MPI_COMM_WORLD, rank == last ? NULL : domain, scene, &cam, &tfn, 1, &p,
                        RBF_COMPOSITE_REDUCE, 0, fb, NULL);
    expect_all(st, RBF_ERR_NULL_ARGUMENT, "domain is NULL", "NULL domain on the last rank");

    rbf_render_params te = p;
    te.target_error = 1e-3f;
    st = rbf_mpi_render(MPI_COMM_WORLD, domain, scene, &cam, &tfn, 1, &te, RBF_COMPOSITE_REDUCE, 0,
                        fb, NULL);
    expect_all(st, RBF_ERR_BAD_PARAMETER, "target_error", "target_error");

    rbf_render_params wide = p;
    wide.sigma = opt.sigma * 1.5f;
    st = rbf_mpi_render(MPI_COMM_WORLD, domain, scene, &cam, &tfn, 1, &wide, RBF_COMPOSITE_REDUCE, 0,
                        fb, NULL);
    expect_all(st, RBF_ERR_BAD_SIGMA, "ghosts", "sigma above the decomposition's");

    /* the ranks are still in step: a good frame after all this */
    st = rbf_mpi_render(MPI_COMM_WORLD, domain, scene, &cam, &tfn, 1, &p,
                        RBF_COMPOSITE_REDUCE_SCATTER, 0, fb, NULL);
    expect_all(st, RBF_OK, NULL, "a good frame after the failures");

    /* an application's own bricks: slabs along x are a k-d partition ... */
    rbf_box slab = {{-1 + 2.0 * rank / size, -1, -1}, {-1 + 2.0 * (rank + 1) / size, 1, 1}};
    rbf_mpi_domain *own = NULL;
    st = rbf_mpi_domain_from_boxes(MPI_COMM_WORLD, &slab, &own);
    expect_all(st, RBF_OK, NULL, "slabs as bricks");
    rbf_mpi_domain_release(own);
    own = NULL;
    if (size > 1) { /* ... overlapping ones are not */
        rbf_box wide_box = slab;
        if (rank == last)
            wide_box.lo[0] -= 0.5 / size;
        st = rbf_mpi_domain_from_boxes(MPI_COMM_WORLD, &wide_box, &own);
        expect_all(st, RBF_ERR_BAD_PARAMETER, "overlap", "overlapping bricks");
        CHECK(!own, "a domain from overlapping boxes");
    }

    rbf_framebuffer_release(fb);
    rbf_mpi_domain_release(domain);
    rbf_scene_release(scene);
    mc_cloud_free(&part);
    mc_cloud_free(&cloud);
    return mc_finish("mpi_failure");
}
