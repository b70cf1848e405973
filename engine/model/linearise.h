/* linearise.h - the linearised system of a model for modal analysis and
 * unbalance response: M = dr/da, K = dr/dq, C(omega) = C0 + omega G from the
 * blocks' own Jacobians (analytic or block-local FD) at a linearisation point.
 *
 * G is extracted as C(omega = 1) - C(omega = 0), exact when C is affine in
 * omega (gyroscopic terms). Time-dependent blocks (the ball bearing's cage) are
 * linearised at t = 0; nonlinear blocks contribute their tangent at the point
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
    double *M, *K, *C0, *G; /* n x n row-major, owned */
    rd_modal_dof *dofs;     /* n, owned */
    double *q0;             /* linearisation point (n), owned */
    rd_modal_system sys;    /* views of the arrays above */
    const char *errmsg;     /* why rd_linearise failed, NULL on success */
    rd_linear_note *notes;  /* blocks non-smooth at q0 (nnotes), owned */
    int nnotes;
    bool about_static;   /* q0 is the static equilibrium (static_eq.h) */
    rd_static_info stat; /* its solve, when about_static */
    char errbuf[400];    /* errmsg's text when it is not static */
} rd_linear;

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
