/* Parallel reads under mpirun: rank 0 writes a .rbfp of 150 000 clustered
 * particles (two fields, own radii and values); every rank reads only its
 * contiguous slice (rbf_read_range; the counts read add up to the file's),
 * then the ranks fit the camera and the support box collectively (the outlier
 * sample gathered to rank 0, the cut broadcast, extents and wedges by
 * MPI_Allreduce MIN / MAX / SUM) and sample Phi collectively (each rank's dense
 * share summed by MPI_Reduce). Against rank 0's whole read: the camera, the
 * box and the outlier count bit for bit, and the same Phi samples (count,
 * rays, fields; values within one float rounding) and automatic ranges. */
#include "mpi_check.h"

#include <unistd.h>

#include "rbfvol_io.h"

#define NP 150000

static void put_u32(unsigned char *p, uint32_t v)
{
    for (int k = 0; k < 4; ++k)
        p[k] = (unsigned char)(v >> (8 * k));
}

static void put_f32(unsigned char *p, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    put_u32(p, u);
}

/* The documented .rbfp layout (docs/formats.md): header, xyz, radii, values, ids. */
static int write_rbfp(const char *path, const mc_cloud *c)
{
    size_t bytes = 32 + (size_t)NP * 24, i;
    unsigned char *b = malloc(bytes), *p = b + 32;
    FILE *f = fopen(path, "wb");
    int ok;
    memcpy(b, "RBFP", 4);
    put_u32(b + 4, 1);
    put_u32(b + 8, NP);
    put_u32(b + 12, 0);
    put_u32(b + 16, 7);
    put_u32(b + 20, 2);
    put_f32(b + 24, 1.0f);
    put_f32(b + 28, 1.0f);
    for (i = 0; i < 3 * (size_t)NP; ++i, p += 4)
        put_f32(p, (float)c->xyz[i]);
    for (i = 0; i < NP; ++i, p += 4)
        put_f32(p, c->radii[i]);
    for (i = 0; i < NP; ++i, p += 4)
        put_f32(p, c->values[i]);
    for (i = 0; i < NP; ++i, p += 4)
        put_u32(p, c->fields[i]);
    ok = f && fwrite(b, 1, bytes, f) == bytes;
    if (f)
        fclose(f);
    free(b);
    return ok;
}

static void allreduce_extent(rbf_fit_extent *e)
{
    MPI_Allreduce(MPI_IN_PLACE, e->lo, 3, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, e->hi, 3, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, e->wedge, 4, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, &e->left, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
}

/* The outlier rule's sample of the slice [b, e), gathered on rank 0 in rank
 * (= global) order; the cut broadcast. */
static rbf_fit_cut collective_cut(const rbf_particle_data *d, size_t n, size_t b, int rank,
                                  int size)
{
    size_t stride = rbf_fit_sample_stride(n), i, m = 0;
    float *mine = malloc((3 * (d->n / stride + 2)) * sizeof *mine), *all = NULL;
    int count, *counts = malloc((size_t)size * sizeof *counts), *displs = malloc((size_t)size * sizeof *displs);
    rbf_fit_cut cut;
    for (i = b; i < b + d->n; ++i)
        if (i % stride == 0)
            memcpy(mine + 3 * m++, d->xyz + 3 * (i - b), 3 * sizeof *mine);
    count = (int)(3 * m);
    MPI_Gather(&count, 1, MPI_INT, counts, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (rank == 0) {
        int total = 0;
        for (int r = 0; r < size; ++r) {
            displs[r] = total;
            total += counts[r];
        }
        all = malloc(((size_t)total + 1) * sizeof *all);
    }
    MPI_Gatherv(mine, count, MPI_FLOAT, all, counts, displs, MPI_FLOAT, 0, MPI_COMM_WORLD);
    if (rank == 0)
        CHECK(rbf_fit_cut_from_sample(n, (size_t)(displs[size - 1] + counts[size - 1]) / 3, all,
                                      0, &cut) == RBF_OK, "%s", rbf_last_error());
    MPI_Bcast(&cut, (int)sizeof cut, MPI_BYTE, 0, MPI_COMM_WORLD);
    free(mine);
    free(all);
    free(counts);
    free(displs);
    return cut;
}

int main(int argc, char **argv)
{
    char path[256];
    int rank, size;
    size_t n = 0, b, e, i, differ = 0;
    rbf_particle_data mine;
    rbf_camera_fit_spec spec = rbf_camera_fit_spec_default();
    rbf_fit_extent ext, wedge, box;
    rbf_camera cam;
    unsigned long long got, total = 0;
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    long pid = (long)getpid();
    MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    snprintf(path, sizeof path, "/tmp/rbfvol_parallel_read_%ld.rbfp", pid);
    if (rank == 0) {
        mc_cloud c = mc_cloud_clustered(NP, 21, 0.004f, 0.02f);
        CHECK(write_rbfp(path, &c), "cannot write %s", path);
        mc_cloud_free(&c);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    /* every rank: the count, then only its own slice */
    CHECK(rbf_read_count(path, NULL, &n, NULL) == RBF_OK && n == NP, "count %zu", n);
    b = n * (size_t)rank / (size_t)size;
    e = n * (size_t)(rank + 1) / (size_t)size;
    CHECK(rbf_read_range(path, NULL, b, e - b, &mine, NULL) == RBF_OK, "%s", rbf_last_error());
    got = mine.n;
    printf("rank %d read particles [%zu, %zu): %llu\n", rank, b, e, got);
    CHECK(got == e - b, "read %llu, slice %zu", got, e - b);
    MPI_Allreduce(&got, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    CHECK(total == n, "%llu read over the ranks, file %zu", total, n);
    /* the camera fit and the support box, collectively */
    spec.aspect = 1.25;
    rbf_fit_cut cut = collective_cut(&mine, n, b, rank, size);
    CHECK(rbf_fit_extent_of(&cut, &spec, mine.n, mine.xyz, mine.radius, 0, 2.0f, &ext) == RBF_OK,
          "%s", rbf_last_error());
    allreduce_extent(&ext);
    CHECK(rbf_fit_wedge_of(&cut, &spec, &ext, mine.n, mine.xyz, mine.radius, 0, 2.0f, &wedge) ==
              RBF_OK, "%s", rbf_last_error());
    allreduce_extent(&wedge);
    memcpy(ext.wedge, wedge.wedge, sizeof ext.wedge);
    size_t left = 0;
    CHECK(rbf_fit_finish(&spec, &ext, &cam, &left) == RBF_OK, "%s", rbf_last_error());
    CHECK(rbf_fit_extent_of(&cut, NULL, mine.n, mine.xyz, mine.radius, 0, 2.0f, &box) == RBF_OK,
          "%s", rbf_last_error());
    allreduce_extent(&box);
    /* Phi through the fitted camera: each rank's share, summed on rank 0 */
    size_t len = rbf_phi_dense_size(64, 192, 2);
    double *part = malloc(len * sizeof *part), *sum = rank == 0 ? malloc(len * sizeof *sum) : NULL;
    CHECK(rbf_phi_sample_part(&mine, &cam, 160, 128, 2.0f, 1.0f, 64, 192, box.lo, box.hi, part,
                              NULL) == RBF_OK, "%s", rbf_last_error());
    MPI_Reduce(part, sum, (int)len, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
    if (rank == 0) { /* against the whole file read by one process */
        rbf_particle_data whole;
        rbf_camera one;
        rbf_phi_samples ws, ss;
        double lo[3], hi[3];
        float r1[2], r2[2], fr1[2][2], fr2[2][2];
        int s1, s2;
        size_t left1 = 0, box_left = 0;
        CHECK(rbf_read_particles(path, NULL, &whole, NULL) == RBF_OK, "%s", rbf_last_error());
        CHECK(rbf_camera_fit(whole.n, whole.xyz, whole.radius, 0, 2.0f, &spec, &one, &left1) ==
                  RBF_OK, "%s", rbf_last_error());
        CHECK(one.projection == cam.projection && !memcmp(one.eye, cam.eye, sizeof one.eye) &&
                  !memcmp(one.look_at, cam.look_at, sizeof one.look_at) &&
                  !memcmp(one.up, cam.up, sizeof one.up) && one.height == cam.height &&
                  one.fovy_degrees == cam.fovy_degrees && left1 == left,
              "camera differs (outliers %zu vs %zu)", left1, left);
        CHECK(rbf_support_box(whole.n, whole.xyz, whole.radius, 0, 2.0f, 0, lo, hi, &box_left) ==
                  RBF_OK && !memcmp(lo, box.lo, sizeof lo) && !memcmp(hi, box.hi, sizeof hi) &&
                  box_left == box.left, "support box differs");
        CHECK(rbf_phi_sample(&whole, &cam, 160, 128, 2.0f, 1.0f, 64, 192, &ws, NULL) == RBF_OK,
              "%s", rbf_last_error());
        CHECK(rbf_phi_samples_from_dense(sum, 64, 192, 2, box.lo, box.hi, &ss, NULL) == RBF_OK,
              "%s", rbf_last_error());
        CHECK(ss.count == ws.count && ss.count > 1000 &&
                  !memcmp(ss.ray, ws.ray, ws.count * sizeof *ws.ray) &&
                  !memcmp(ss.field, ws.field, ws.count), "samples differ: %zu vs %zu", ss.count,
              ws.count);
        for (i = 0; ss.count == ws.count && i < ws.count; ++i) {
            differ += ss.phi[i] != ws.phi[i];
            CHECK(fabsf(ss.phi[i] - ws.phi[i]) <= 2.4e-7f * fabsf(ws.phi[i]), "phi %zu", i);
        }
        CHECK(rbf_auto_ranges(&ws, 2, 0, 0, r1, fr1, &s1, NULL) == RBF_OK &&
                  rbf_auto_ranges(&ss, 2, 0, 0, r2, fr2, &s2, NULL) == RBF_OK &&
                  !memcmp(r1, r2, sizeof r1) && !memcmp(fr1, fr2, sizeof fr1),
              "auto ranges differ: %g:%g vs %g:%g", (double)r1[0], (double)r1[1], (double)r2[0],
              (double)r2[1]);
        printf("ranks %d: camera and box bit for bit, %zu Phi samples, %zu differ in the last "
               "float bit, range %g:%g\n", size, ws.count, differ, (double)r2[0], (double)r2[1]);
        rbf_phi_samples_free(&ws);
        rbf_phi_samples_free(&ss);
        rbf_particle_data_free(&whole);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    if (rank == 0)
        remove(path);
    free(part);
    free(sum);
    rbf_particle_data_free(&mine);
    return mc_finish("mpi_parallel_read");
}
