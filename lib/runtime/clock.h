/* The library's clock for the statistics' times (monotonic, milliseconds). */
#ifndef RBF_CLOCK_H
#define RBF_CLOCK_H
#include <time.h>

static inline double rbf_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

#endif
