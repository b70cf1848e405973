/* schedule.h - the optimal current schedule of a run-up (netlist-schema §9,
 * current_schedule; docs/control.md).
 *
 * A `source.table` of the spin speed, piecewise linear over n knots at equal
 * speed steps from w0 to w1 with values u_k in [lower, upper], drives the
 * model (wired to a damper current, a coil command, a damper scale). One
 * evaluation is a run-up from rest at the analysis's speed ramp, with
 *     J = ||a||_p / A_ref + lambda_F F_max / F_ref + lambda_E E / E_ref,
 *     ||a||_p = ((1/T) int a(t)^p dt)^(1/p)
 * a the vibration amplitude (radius) of the measured node, F_max the largest
 * force any grounded block transmits, E the coil energy (sum of the coil.rl
 * `power` integrals; without coils the integral of u^2, i.e. R = 1 Ohm),
 * integrals trapezoidal over the output rows. The minimiser is Nelder-Mead
 * (Lagarias et al., SIAM J. Optim. 9 (1998) 112: reflection 1, expansion 2,
 * contraction 1/2, shrink 1/2) with every trial point projected onto the box:
 * finite differences of adaptive run-ups are too noisy for a gradient method.
 */
#ifndef RD_SCHEDULE_H
#define RD_SCHEDULE_H

#include <stdbool.h>
#include <stddef.h>

#include "analyses/analysis.h"
#include "model/signals.h"

typedef struct rd_sched_terms {
    double a_norm; /* ||a||_p [m] */
    double f_max;  /* [N] */
    double energy; /* [J] (or A^2 s when no coil carries energy: energy_u2) */
    double u2;     /* integral of the scheduled signal squared [A^2 s] */
    double J;      /* with the references and weights of the problem */
} rd_sched_terms;

typedef struct rd_sched {
    rd_model *m;
    rd_speed sp;
    double t_end, dt_out;
    rd_signal node[2];
    int table;           /* block index of the source.table */
    rd_signal table_out; /* its output (the scheduled signal) */
    size_t n;            /* knots */
    double lower, upper, p, lambda_f, lambda_e;
    double a_ref, f_ref, e_ref; /* references (> 0) */
    double *x;                  /* knot speeds [rad/s] */
    /* E is the integral of u^2 (R = 1 Ohm) instead of the coils' energy: set
     * by the caller when the schedule drives no coil (its constant upper
     * schedule puts no energy into one), so that E_ref is not 0 */
    bool energy_u2;
    double limit; /* amplitude limit of the control metrics [m] (0: none) */
    /* Optional, for one evaluation: each output row also goes to also(also_ctx)
     * (a trace), and the run's control metrics (rd_ctrl_report) into metrics. */
    rd_rotor_out_fn also;
    void *also_ctx;
    rd_an_report *metrics;
    long evals;
    char err[256]; /* why an evaluation failed */
} rd_sched;

/* rd_sched_init - the problem on model m (borrowed) with knots at n equal
 * steps of sp (a ramp) and the table block `table` (a source.table of speed).
 * References are 1 until set. RD_OK, RD_EINVAL (reason in s->err) or RD_ENOMEM. */
int rd_sched_init(rd_sched *s, rd_model *m, const rd_speed *sp, const rd_signal node[2], int table,
                  size_t n, double lower, double upper, double p, double dt_out);

/* rd_sched_eval - one run-up with the knot values u[n] (clipped to the box)
 * into *t (J from the current references; the coils' energy, or u2 with
 * s->energy_u2). RD_OK, or an error code with the reason in s->err. The table
 * keeps u afterwards. */
int rd_sched_eval(rd_sched *s, const double *u, rd_sched_terms *t);

/* rd_sched_minimise - Nelder-Mead from u (n values; the result on return)
 * with initial steps step, until the simplex's J values agree to ftol
 * (relative) and its extent is below xtol, or max_evals. *best gets the
 * terms at the result; *converged whether the tolerances were met. */
int rd_sched_minimise(rd_sched *s, double *u, double step, double ftol, double xtol, long max_evals,
                      rd_sched_terms *best, bool *converged);

/* rd_sched_best_constant - golden-section search of the constant schedule
 * over [lower, upper] to xtol: *u_best, *best. Assumes J unimodal in the
 * constant (the end values are compared too). */
int rd_sched_best_constant(rd_sched *s, double xtol, double *u_best, rd_sched_terms *best);

/* rd_sched_free - release s's arrays (the model is not freed). */
void rd_sched_free(rd_sched *s);

#endif
