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

/* rd_bench_cpu - the process's CPU time [s] (both cores' worth when threads run). */
double rd_bench_cpu(void);

/* The time spent in the residuals and Jacobians of a model's mrd.squeeze_film
 * blocks (the MRD film force and its Jacobian), measured by a wrapper around
 * the block type's two entries. */
typedef struct rd_bench_mrd {
    double time; /* [s] monotonic, inside the wrapped calls */
    long res_calls, jac_calls;
} rd_bench_mrd;

struct rd_model;

/* rd_bench_wrap_mrd - route every mrd.squeeze_film block of m through a timed
 * copy of its type (everything else unchanged, so the run is too) and zero
 * *acc, which then collects the time; one model at a time (static copy). */
void rd_bench_wrap_mrd(struct rd_model *m, rd_bench_mrd *acc);

#endif
