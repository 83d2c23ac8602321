/* Phi sampled through a camera when the particles are spread over holders
 * (rbfvol_io.h: rbf_phi_sample_part, rbf_phi_samples_from_dense): each holder's
 * share of every sample, in a dense array the holders add, then the nonzero
 * sums in rbf_phi_sample's order. */
#include "io_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

size_t rbf_phi_dense_size(int res, int max_steps, uint32_t num_fields)
{
    if (res < 1 || max_steps < 1)
        return 0;
    return (size_t)res * (size_t)res * ((size_t)max_steps + 2) * num_fields;
}

/* res, max_steps, num_fields and the box, as both calls take them. */
static rbf_status check_grid(int res, int max_steps, uint32_t num_fields, const double *lo,
                             const double *hi, const void *dense, rbf_io_error *err)
{
    int a;
    if (!lo || !hi || !dense)
        return io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "field sample: %s is NULL",
                       !lo ? "box_lo" : !hi ? "box_hi" : "dense");
    if (res < 1 || res > 1024 || max_steps < 1)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "field sample: res = %d not in [1, 1024] "
                       "or max_steps = %d < 1", res, max_steps);
    if (num_fields < 1 || num_fields > RBF_PHI_MAX_FIELDS)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "field sample: num_fields %u not in "
                       "[1, %d]", (unsigned)num_fields, RBF_PHI_MAX_FIELDS);
    for (a = 0; a < 3; ++a)
        if (!(isfinite(lo[a]) && isfinite(hi[a]) && lo[a] <= hi[a]))
            return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "field sample: box_lo[%d] = %g, "
                           "box_hi[%d] = %g must be finite and in order", a, lo[a], a, hi[a]);
    return RBF_OK;
}

rbf_status rbf_phi_sample_part(const rbf_particle_data *rows, const rbf_camera *camera,
                               int width, int height, float sigma, float kappa, int res,
                               int max_steps, const double box_lo[3], const double box_hi[3],
                               double *dense, rbf_io_error *err)
{
    rbf_io_error local;
    rbf_phi_samples none;
    rbf_status st;
    if (!err)
        err = &local;
    io_error_reset(err, NULL);
    if (!rows)
        return io_report(err, io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "field sample: rows is "
                                      "NULL"), "rbf_phi_sample_part");
    if ((st = check_grid(res, max_steps, rows->num_fields, box_lo, box_hi, dense, err)))
        return io_report(err, st, "rbf_phi_sample_part");
    memset(dense, 0, rbf_phi_dense_size(res, max_steps, rows->num_fields) * sizeof *dense);
    if (rows->n == 0) /* a holder without particles adds nothing */
        return RBF_OK;
    st = io_phi_run(rows, camera, width, height, sigma, kappa, res, max_steps, box_lo, box_hi,
                    &none, dense, err);
    rbf_phi_samples_free(&none);
    return io_report(err, st, "rbf_phi_sample_part");
}

rbf_status rbf_phi_samples_from_dense(const double *dense, int res, int max_steps,
                                      uint32_t num_fields, const double box_lo[3],
                                      const double box_hi[3], rbf_phi_samples *out,
                                      rbf_io_error *err)
{
    const size_t slots = (size_t)max_steps + 2;
    rbf_io_error local;
    double lo[3], hi[3];
    size_t cap = 0, ray, k;
    rbf_status st;
    uint32_t f;
    if (!err)
        err = &local;
    io_error_reset(err, NULL);
    if (!out)
        return io_report(err, io_fail(err, RBF_ERR_NULL_ARGUMENT, 0, "field sample: out is "
                                      "NULL"), "rbf_phi_samples_from_dense");
    memset(out, 0, sizeof *out);
    if ((st = check_grid(res, max_steps, num_fields, box_lo, box_hi, dense, err)))
        return io_report(err, st, "rbf_phi_samples_from_dense");
    memcpy(lo, box_lo, sizeof lo);
    memcpy(hi, box_hi, sizeof hi);
    out->num_rays = res * res;
    out->step = io_phi_step(lo, hi, max_steps);
    for (ray = 0; ray < (size_t)out->num_rays; ++ray)
        for (k = 0; k < slots; ++k)
            for (f = 0; f < num_fields; ++f) {
                double v = dense[(ray * slots + k) * num_fields + f];
                if (v != 0.0 && !io_phi_push(out, &cap, (float)v, (uint32_t)ray, f)) {
                    rbf_phi_samples_free(out);
                    return io_report(err, io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0,
                                                  "field sample: out of memory"),
                                     "rbf_phi_samples_from_dense");
                }
            }
    return RBF_OK;
}
