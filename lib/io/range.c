/* The rows a reader reads (io_internal.h: io_range): every one for the plain
 * readers, or the slice rbf_read_range asks for, checked against the file's
 * count once the reader knows it. Below the readers, which call it. */
#include "io_internal.h"

#include <string.h>

io_range io_range_whole(void)
{
    io_range r;
    memset(&r, 0, sizeof r);
    r.whole = 1;
    return r;
}

rbf_status io_range_apply(io_range *r, unsigned long long total, const rbf_read_options *opt,
                          rbf_io_error *err)
{
    r->total = total;
    if (r->whole) {
        r->first = 0;
        r->count = total;
        return RBF_OK;
    }
    if (r->count_only)
        return RBF_OK;
    if (r->first > total || r->count > total - r->first)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "range: first = %llu, count = %llu "
                       "reaches past the file's %llu particles", r->first, r->count, total);
    if (r->count > (unsigned long long)opt->max_particles)
        return io_fail(err, RBF_IO_ERR_TOO_LARGE, 0, "range: count = %llu exceeds "
                       "max_particles %llu", r->count, (unsigned long long)opt->max_particles);
    return RBF_OK;
}
