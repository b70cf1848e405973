/* ida_driver.h - one transient integration of a model with SUNDIALS IDA.
 *
 * Lifecycle (SUNDIALS style): rd_sim_create -> rd_sim_run (once or several
 * times, each continuing in time) -> rd_sim_free(&s). The spin speed is a
 * prescribed ramp omega(t) = w0 + rate (t - t0) up to w1 and then constant;
 * phi(t) is its exact integral. Output goes to callbacks on an equidistant
 * grid (IDA one-step mode + IDAGetDky interpolation, so the grid never
 * shortens steps) and at once-per-revolution roots phi = 2 pi k (Poincaré).
 */
#ifndef RD_IDA_DRIVER_H
#define RD_IDA_DRIVER_H

#include <stdbool.h>
#include <stddef.h>

#include "model/model.h"

typedef struct rd_speed {
    double w0;   /* speed at t0 [rad/s] */
    double rate; /* ramp rate [rad/s^2]; 0 = constant */
    double w1;   /* final speed when rate != 0 */
    double t0;   /* time of w0 [s] */
    double
        phi0; /* spin angle at t0 [rad] (a continued run keeps the rotor's and the cage's phase) */
} rd_speed;

/* rd_speed_eval - omega, omega_dot and phi (= phi0 at t0, its exact integral
 * after) at time t. */
void rd_speed_eval(const rd_speed *s, double t, double *omega, double *omega_dot, double *phi);

typedef struct rd_sim_stats {
    long steps, res_evals, jac_evals, err_fails, nl_fails, nl_iters;
    long order_hist[6]; /* steps taken at order 1..5 */
    double h_min, h_max, h_last;
    const char *linear; /* "dense" | "band" | "klu" */
    size_t unknowns, nnz, bandwidth;
} rd_sim_stats;

/* Called at each output time with the state: y, yp interleaved (2N). Return
 * 0 to continue, non-zero to stop the run (rd_sim_run returns RD_EINTR). */
typedef int (*rd_sim_out_fn)(void *user, const rd_ctx *c, const double *y, const double *yp);

typedef struct rd_sim rd_sim;

typedef enum { RD_INIT_REST, RD_INIT_STATE, RD_INIT_STATIC } rd_init_kind;

/* rd_sim_create - set up IDA for model m from time t0.
 *   init   RD_INIT_REST (q = v = 0), RD_INIT_STATE (y0 given, 2N values), or
 *          RD_INIT_STATIC (static equilibrium under the loads at t0)
 *   poincare  enable the once-per-revolution root
 * Consistent initial conditions by IDACalcIC. Returns RD_OK, RD_ESOLVER
 * (message in rd_sim_error) or RD_ENOMEM. *out is NULL on failure. */
int rd_sim_create(rd_sim **out, rd_model *m, const rd_speed *sp, double t0, rd_init_kind init,
                  const double *y0, bool poincare);

/* rd_sim_create_from - as rd_sim_create with RD_INIT_STATE-style y0 and also
 * the derivatives yp0 (2N, may be NULL) as IDACalcIC's starting guess: the
 * continuation of a sweep from the previous speed's final state. */
int rd_sim_create_from(rd_sim **out, rd_model *m, const rd_speed *sp, double t0, rd_init_kind init,
                       const double *y0, const double *yp0, bool poincare);

/* rd_sim_run - integrate to t_end, calling out at t0 + k dt_out (k >= 1; k = 0
 * too on the first run when at_start) and on_root at each root. Either
 * callback may be NULL. progress: when non-NULL called as (user, t) about
 * every 1 % of the interval. Returns RD_OK, RD_EINTR (a callback asked to
 * stop), or RD_ESOLVER with a message naming the time, IDA's flag and the
 * block with a non-finite residual if any. The total number of steps of the
 * sim is bounded by solver.max_steps [1e6]: RD_ESOLVER when it is used up. */
int rd_sim_run(rd_sim *s, double t_end, double dt_out, bool at_start, rd_sim_out_fn out,
               rd_sim_out_fn on_root, void *user);

/* rd_sim_state - current time and state (2N each, owned by the sim). */
double rd_sim_state(const rd_sim *s, const double **y, const double **yp);

/* rd_sim_stats_get - counters so far. */
void rd_sim_stats_get(const rd_sim *s, rd_sim_stats *st);

/* rd_sim_error - the last failure message ("" when none). */
const char *rd_sim_error(const rd_sim *s);

/* rd_sim_ctx - ctx (omega, phi, gravity) at time t. */
void rd_sim_ctx(const rd_sim *s, double t, rd_ctx *c);

/* rd_sim_free - free and set *s to NULL; NULL is a no-op. */
void rd_sim_free(rd_sim **s);

#endif
