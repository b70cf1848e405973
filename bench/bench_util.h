/* bench_util.h - what the benchmarks share: a clock and the peak disc radius
 * of a run's output (one copy each; bench/bench_*.c). */
#ifndef RD_BENCH_UTIL_H
#define RD_BENCH_UTIL_H

#include <stddef.h>

#include "netlist/block.h"

/* rd_bench_now - a monotonic clock [s]. */
double rd_bench_now(void);

/* The largest radius hypot(y[2 ix], y[2 iy]) [m] of the outputs at t >= t_from. */
typedef struct rd_bench_peak {
    size_t ix, iy; /* the DOFs of x and y */
    double t_from; /* [s] */
    double peak;   /* [m], 0 before the first output */
} rd_bench_peak;

/* rd_bench_peak_out - an rd_rotor_sim output callback; user is an rd_bench_peak. */
int rd_bench_peak_out(void *user, const rd_ctx *c, const double *y, const double *yp);

#endif
