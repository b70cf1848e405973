/* bench_util.c - the benchmarks' shared helpers (bench_util.h). */
#define _POSIX_C_SOURCE 200809L
#include "bench_util.h"

#include <math.h>
#include <time.h>

double rd_bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int rd_bench_peak_out(void *user, const rd_ctx *c, const double *y, const double *yp)
{
    (void)yp;
    rd_bench_peak *p = user;
    if (c->t >= p->t_from)
        p->peak = fmax(p->peak, hypot(y[2 * p->ix], y[2 * p->iy]));
    return 0;
}
