/* static_eq.h - the static equilibrium of a model: q with r(q, v = 0, a = 0) = 0
 * under the loads of a spin state (gravity; at a nonzero speed also what the
 * blocks exert at rest, e.g. an unbalance's centrifugal force at t0).
 *
 * Used by `about: static` (linearise.c) and `initial: static` (rotor_sim.c).
 * A rotor that rests on ball bearings has no stiffness at q = 0 (every ball
 * inside its clearance), so plain Newton from q = 0 has a singular tangent.
 * The solve is a homotopy in the load (docs/modal.md, "Static equilibrium"):
 *     H(q, s) = r(q; s g) + (1 - s) k_a q = 0,   s: 0 -> 1,
 * with an artificial stiffness k_a per DOF kind (1e-3 of the largest diagonal
 * stiffness of that kind at q = 0, or 1 when there is none) that holds the rotor
 * while the real supports take the load and is gone at s = 1. Each step is
 * Newton with a backtracking line search; the step in s halves on failure. At
 * s = 1 the tangent gets a Levenberg shift of 1e-12 k_a so that a DOF without
 * stiffness and without load (a free disc tilt) keeps a solvable system.
 *
 * Time-dependent blocks are evaluated at the spin state given: the ball
 * bearing's cage at the angle of c->phi (the cage angle of t = 0 for the
 * linear analyses), not averaged over the cage rotation.
 */
#ifndef RD_STATIC_EQ_H
#define RD_STATIC_EQ_H

#include <stddef.h>

#include "model/model.h"

/* The force tolerance of the solve: max |r_i| <= RD_STATIC_FTOL x the largest
 * force of the load at q = 0 (the weight of the heaviest node, ...). */
#define RD_STATIC_FTOL 1e-10

typedef struct rd_static_info {
    int steps;       /* continuation steps taken */
    int iterations;  /* Newton iterations, all steps */
    double residual; /* max |r_i| at the solution [N or N m] */
    double load;     /* the force scale the tolerance is relative to [N] */
} rd_static_info;

/* rd_static_solve - static equilibrium of m at spin state c (t, omega, phi and
 * gravity are used; v = a = 0).
 *   q     in: ignored (the path starts at q = 0); out: the equilibrium (ndof)
 *   info  out, may be NULL
 *   why   out: the reason when there is none, NUL-terminated (len > 0)
 * Returns RD_OK, RD_ESOLVER (no equilibrium: the message names the net that
 * runs away, e.g. a rotor with no support in that direction), RD_ENOMEM, or a
 * block's error. */
int rd_static_solve(rd_model *m, const rd_ctx *c, double *q, rd_static_info *info, char *why,
                    size_t len);

#endif
