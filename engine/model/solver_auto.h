/* solver_auto.h - integration settings chosen from the model for the
 * `solver:` keys a netlist did not write (docs/solver-defaults.md; netlist-schema §9).
 *
 * A written key always wins (rd_solver_opts.given). For the others:
 *   max_order  the highest BDF order k <= 5 whose stability wedge A(alpha_k)
 *              holds every "fast" mode of the model linearised at rest:
 *              modes with |lambda| > 10 x the excitation frequency. A mode
 *              lambda = -zeta w + i w sqrt(1 - zeta^2) lies in the wedge
 *              |arg(-lambda)| <= alpha_k exactly when zeta >= cos(alpha_k);
 *              alpha_3..5 = 86.03, 73.35, 51.84 deg. BDF2 is A-stable, so the
 *              choice is never below 2.
 *   rtol       1e-4 / max(1, D / 10), D the dynamic amplification |X| / (m_u e /
 *              m_total) of the linear unbalance response at the excitation: the
 *              steady amplitude error measures ~ rtol x D (docs/solver-defaults.md).
 *   atol       rtol x L / 10 for displacements, L the smallest length that
 *              matters: the clearances of the blocks (bearing.ball, MRD) and
 *              the largest linear unbalance-response amplitude at the
 *              excitation frequency; rotations get the same over span / pi
 *              (the slope of a first bending shape), velocities and angular
 *              velocities these times the excitation frequency.
 * The excitation frequency is the highest speed of the run (or, at rest, the
 * lowest natural frequency; 1 rad/s without one).
 *
 * The linear system and its modes at rest are computed once per model and
 * kept in it (rd_model.solver_cache), freed by rd_model_free.
 */
#ifndef RD_SOLVER_AUTO_H
#define RD_SOLVER_AUTO_H

#include <stdbool.h>

#include "model/model.h"

/* What was chosen for one run, and why. */
typedef struct rd_solver_auto {
    rd_solver_opts opts;         /* the options in effect (given keys untouched) */
    unsigned chosen;             /* RD_SOLVER_GIVEN_* bits of the keys chosen here */
    double excitation;           /* [rad/s] the frequency the choice was made for */
    double length;               /* [m] L of the tolerances, 0 when none was found */
    double span;                 /* [m] axial span for the rotations */
    double amplification;        /* D = |X| / (m_u e / m_total) of the linear unbalance response at
                                    the excitation, 0 when unknown */
    char length_from[96];        /* what set L ("clearance of brg_l", ...) */
    double velocity_freq;        /* [rad/s] the velocity atols' frequency (atol_disp x it) */
    double fast_freq, fast_zeta; /* least damped fast mode [rad/s], its damping ratio;
                                    0, NAN when there is none */
    char order_reason[240];      /* why max_order is what it is */
} rd_solver_auto;

/* rd_solver_auto_choose - the options for a run of m whose highest speed is
 * w_max [rad/s] (>= 0), into *out. Keys the netlist wrote are copied as they
 * are; the others are chosen as above. Never fails: when the linear system
 * cannot be built the order falls back to 2 (said in order_reason) and L to
 * the clearances and eccentricities. May run the model's residual (not during
 * a run of it). */
void rd_solver_auto_choose(rd_model *m, double w_max, rd_solver_auto *out);

/* rd_solver_cache_free - release m's cached linear system (NULL-safe). */
void rd_solver_cache_free(rd_model *m);

#endif
