/* linearise.h - the linearised system of a model for modal analysis and
 * unbalance response: M = dr/da, K = dr/dq, C(omega) = C0 + omega G from the
 * blocks' own Jacobians (analytic or block-local FD) at a linearisation point.
 *
 * G is extracted as C(omega = 1) - C(omega = 0), exact when C is affine in
 * omega (gyroscopic terms); blocks whose coefficients are tabulated against
 * the speed (bearing.linear with speeds:) are left out of that and evaluated
 * at each analysis speed instead (rd_linear_at_speed). Time-dependent blocks (the ball bearing's
 * cage) are linearised at t = 0; nonlinear blocks contribute their tangent at the point
 * (docs/modal.md explains what that means for a bearing inside its clearance
 * and for an MRD at zero velocity).
 */
#ifndef RD_LINEARISE_H
#define RD_LINEARISE_H

#include "model/model.h"
#include "model/static_eq.h"
#include "solvers/modal.h"

/* A block whose tangent at the linearisation point is no good as a linear
 * model (the smoothness hook of block.h). */
typedef struct rd_linear_note {
    const char *block;  /* the block's name (the model's) */
    const char *reason; /* the hook's static sentence */
} rd_linear_note;

typedef struct rd_linear {
    int n;
    double *M, *K, *C0, *G; /* n x n row-major, owned; K at omega = 0 */
    double *K1;             /* n x n dK/domega (owned), NULL when K does not depend on the speed
                               (rd_linearise only; sys.K1) */
    rd_modal_dof *dofs;     /* n, owned */
    double *q0;             /* linearisation point (n), owned */
    rd_modal_system sys;    /* views of the arrays above */
    const char *errmsg;     /* why rd_linearise failed, NULL on success */
    rd_linear_note *notes;  /* blocks non-smooth at q0 (nnotes), owned */
    int nnotes;
    bool about_static;   /* q0 is the static equilibrium (static_eq.h) */
    rd_static_info stat; /* its solve, when about_static */
    char errbuf[400];    /* errmsg's text when it is not static */
    bool about_orbit;    /* built by rd_linearise_orbit: q0 is the orbit's mean */
    int ndf;             /* blocks replaced by their describing function */
    int ndf_fallback;    /* of those, (block, direction) pairs that fell back to the
                            period-averaged tangent (no motion in that direction) */
    /* Blocks with tabulated speed-dependent coefficients (block.h speed_table):
     * K, C0, M are the other blocks' (kept in Kb, C0b, Mb) plus theirs at the
     * speed `omega`, which rd_linear_at_speed (sys.at_speed) moves; G holds
     * the other blocks' only. */
    int ntabled;
    double omega;          /* the speed of K, C0, M [rad/s] (0 after rd_linearise) */
    double *Kb, *C0b, *Mb; /* n x n, owned; NULL when ntabled == 0 */
    double *Kt, *Ct, *Mt;  /* n x n scratch, owned; NULL when ntabled == 0 */
    rd_model *model;       /* borrowed, for rd_linear_at_speed */
    /* The static equilibrium at each speed (rd__linear_equilibrium): wanted by
     * a speed_table block with `equilibrium` (a journal bearing without
     * `load:`), or by about: static on a model with a block whose speed range
     * has a reason (t.why). Its tabled blocks are then linearised at qw, the
     * equilibrium at `omega`, instead of at q0. */
    bool equil;
    double *qw; /* n + 1, owned; NULL without equil */
} rd_linear;

/* rd__linear_equilibrium - (model layer, for rd_linear_at_speed) the static
 * equilibrium q (n) at spin speed omega > 0 [rad/s] of the model whose
 * speed-tabled blocks keep their full nonlinear force while the others are
 * lin's linear system about q0 (K at omega = 0, plus omega K1), loaded by the
 * others' residual at q0 under gravity at omega = 0 (their weight: neither an
 * unbalance nor any other speed-dependent load). A continuation in that load
 * from q0 (s: 0 -> 1) with Newton steps on the tabled blocks' own tangents.
 * Returns RD_OK, RD_ESOLVER (no equilibrium: the reason in why, len bytes), or
 * RD_ENOMEM. */
int rd__linear_equilibrium(rd_linear *lin, double omega, double *q, char *why, size_t len);

/* rd_linear_at_speed - put K, C0, M of lin at spin speed omega [rad/s]: the
 * tabulated blocks' tangents at lin->q0 and omega (their coefficients
 * interpolated there) added to the other blocks' (a no-op when lin has no
 * tabulated block). The linear analyses call it through lin->sys.at_speed
 * (solvers/modal.h). RD_OK or RD_ESOLVER (a block failed). */
int rd_linear_at_speed(rd_linear *lin, double omega);

/* A settled periodic orbit at constant speed, sampled uniformly over whole
 * periods T = 2 pi / omega (steady.h: keep_states). */
typedef struct rd_orbit_samples {
    double omega;    /* spin speed [rad/s] > 0 */
    const double *y; /* ns x 2N states, interleaved (q_i, v_i) as the DAE's y */
    size_t ns;       /* samples, a whole number of periods */
    double dt;       /* sample interval [s] */
    double t0, phi0; /* time [s] and spin angle [rad] of sample 0 */
} rd_orbit_samples;

/* rd_linearise_orbit - the linear system about a periodic orbit
 * (docs/modal.md, "about: orbit"): q0 = the orbit's mean; every block whose
 * tangent (K, C, M) is the same at the mean and at four samples of the orbit
 * (1e-9 of its largest entry) is linear and enters with that tangent (C0 at
 * omega = 0, G = C(1) - C(0), as rd_linearise); every other block is replaced
 * by its first-harmonic describing function: with d(t) its relative x, y
 * displacement (port a minus port b, or port a alone) and r(t) its residual
 * on port a (a = 0), component-wise H_j = R1_j / D1_j, R1, D1 the first
 * Fourier coefficients over the samples, K_eq = Re H, C_eq = Im H / omega,
 * stamped as a two-port (blocks/two_port.h) into C0 (the block's G is then
 * part of C_eq at this speed); its inertia is its tangent at the mean. A
 * direction without first-harmonic motion (|D1_j| <= 1e-6 of the larger), and
 * a block that is not one or two x, y ports with r_b = -r_a, take the
 * period-averaged tangent instead (counted in ndf_fallback). Returns RD_OK,
 * RD_EINVAL (omega <= 0, no samples), RD_ENOMEM, RD_ESOLVER (a block failed;
 * rd_linear_errmsg says which). */
int rd_linearise_orbit(rd_model *m, const rd_orbit_samples *o, rd_linear *lin);

/* rd_linearise - build the linear system about rest (q = 0) or, when
 * about_static, about the static equilibrium under gravity (rd_static_solve at
 * t = 0, omega = 0: the ball bearings' cages at their angle of t = 0), and list
 * in lin->notes every block whose smoothness hook says its tangent there is no
 * good. Returns RD_OK, RD_ENOMEM, or RD_ESOLVER (no equilibrium, or a block
 * failed) with the reason in rd_linear_errmsg; on failure lin holds no arrays. */
int rd_linearise(rd_model *m, bool about_static, rd_linear *lin);

/* rd_linear_errmsg - why the last rd_linearise into lin failed; "" when it did
 * not (or for lack of memory). */
const char *rd_linear_errmsg(const rd_linear *lin);

/* rd_linear_free - release (NULL-safe). */
void rd_linear_free(rd_linear *lin);

#endif
