/* Rendering one cloud spread over the ranks of an MPI job (docs/distributed.md,
 * "Running under MPI"): each rank starts with its own particles (here: every
 * P-th of a generated cloud, as a simulation's ranks would hold theirs),
 * rbf_mpi_decompose moves them into one brick per rank with ghosts, and
 * rbf_mpi_render composites the bricks' images on rank 0, which writes it.
 *
 * Build against an installed rbfvol built with MPI (see examples/README.md):
 *   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/your/prefix && cmake --build build-examples
 * Run: mpirun -np 4 build-examples/render_mpi [OUT.png]
 * (prints the decomposition and the frame's per-rank figures; exits 1 on any
 * error, on every rank) */
#include <rbfvol_image.h>
#include <rbfvol_mpi.h>

#include <stdio.h>
#include <stdlib.h>

/* Uniform in [0, 1): a small LCG, so every rank generates the same cloud. */
static float uniform(unsigned long *state)
{
    *state = *state * 6364136223846793005ul + 1442695040888963407ul;
    return (float)((*state >> 40) & 0xffffff) / 16777216.0f;
}

static int fail(int rank, const char *what)
{
    if (rank == 0) /* every rank has the same status and message: one prints it */
        fprintf(stderr, "render_mpi: %s: %s\n", what, rbf_last_error());
    MPI_Finalize();
    return 1;
}

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    int rank, size;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);

    /* This rank's particles: every size-th of 100 000 in a unit cube. */
    enum { N = 100000 };
    size_t n = 0;
    double *xyz = malloc(3 * sizeof(double) * (N / (size_t)size + 1));
    float *radii = malloc(sizeof(float) * (N / (size_t)size + 1));
    unsigned long seed = 1;
    for (size_t i = 0; i < N; ++i) {
        double x[3] = {uniform(&seed) - 0.5, uniform(&seed) - 0.5, uniform(&seed) - 0.5};
        float r = 0.004f + 0.006f * uniform(&seed);
        if ((int)(i % (size_t)size) != rank)
            continue;
        for (int c = 0; c < 3; ++c)
            xyz[3 * n + (size_t)c] = x[c];
        radii[n++] = r;
    }
    rbf_mpi_particles mine = rbf_mpi_particles_default();
    mine.n = n;
    mine.xyz = xyz;
    mine.radii = radii; /* values: 1 for all (mine.value) */

    rbf_render_params p = rbf_render_params_default();
    p.width = p.height = 256;
    p.dt = 0.002f;
    p.sigma = 2.0f;
    p.alpha_ext = 1.0f; /* no early termination: the same image as one process */

    rbf_mpi_decompose_options opt = rbf_mpi_decompose_options_default();
    opt.sigma = p.sigma; /* the ghosts cover supports of sigma radii */
    rbf_scene *scene;    /* owned particles + ghosts */
    rbf_mpi_domain *domain;
    if (rbf_mpi_decompose(MPI_COMM_WORLD, &mine, &opt, &scene, &domain) != RBF_OK)
        return fail(rank, "rbf_mpi_decompose");
    free(xyz);
    free(radii);
    rbf_mpi_domain_info info;
    rbf_mpi_domain_get_info(domain, &info);
    printf("rank %d: brick [%.3f %.3f %.3f] - [%.3f %.3f %.3f], %zu owned, %zu ghosts\n", rank,
           info.box.lo[0], info.box.lo[1], info.box.lo[2], info.box.hi[0], info.box.hi[1],
           info.box.hi[2], info.owned, info.ghosts);

    rbf_camera cam = rbf_camera_default(); /* the same camera, tfns and params on every rank */
    cam.eye[0] = 0.5; cam.eye[1] = 0.6; cam.eye[2] = 2.1;
    cam.look_at[0] = cam.look_at[1] = cam.look_at[2] = 0.0;
    rbf_tfn_point pts[2] = {{0.0f, {0, 0, 0, 0}}, {2.0f, {1, 0.8f, 0.3f, 30.0f}}};
    rbf_tfn tf = {pts, 2};
    rbf_framebuffer *fb = NULL; /* needed on the root only */
    if (rank == 0 && rbf_framebuffer_create(p.width, p.height, &fb) != RBF_OK)
        return fail(rank, "rbf_framebuffer_create");
    rbf_mpi_stats st;
    if (rbf_mpi_render(MPI_COMM_WORLD, domain, scene, &cam, &tf, 1, &p, RBF_COMPOSITE_REDUCE, 0, fb,
                       &st) != RBF_OK)
        return fail(rank, "rbf_mpi_render");

    int status = 0;
    if (rank == 0) {
        printf("frame: render %.1f ms max / %.1f ms mean over %d ranks, composite %.1f ms\n",
               st.render_ms_max, st.render_ms_mean, size, st.composite_ms);
        if (argc > 1) {
            rbf_image_options o = rbf_image_options_default();
            o.background[3] = 1.0f; /* over opaque black */
            if (rbf_image_write_framebuffer(argv[1], fb, &o) != RBF_OK) {
                fprintf(stderr, "render_mpi: %s\n", rbf_last_error());
                status = 1;
            } else {
                printf("wrote %s\n", argv[1]);
            }
        }
    }
    MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD); /* every rank exits alike */
    rbf_framebuffer_release(fb);
    rbf_mpi_domain_release(domain);
    rbf_scene_release(scene);
    MPI_Finalize();
    return status;
}
