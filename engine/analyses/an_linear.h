/* an_linear.h - what the linear analyses (modal, unbalance_response) say about
 * their linearisation point and their grids: warnings for blocks linearised
 * where they are non-smooth, the static solve's record, dropped eigenvalues,
 * and the refined peaks file NAME_peaks.csv (netlist-schema §9). */
#ifndef RD_AN_LINEAR_H
#define RD_AN_LINEAR_H

#include "analyses/analysis.h"
#include "model/linearise.h"

/* rd_an_linear_point - warn (sink and rep) for every block of lin->notes, and
 * record the static solve in rep when lin is about the static equilibrium:
 * static_cage_angle "t = 0" (the cages are not averaged), static_residual,
 * static_steps. */
void rd_an_linear_point(const rd_an_env *env, const rd_linear *lin, rd_an_report *rep);

/* rd_an_half_power - the half-power bandwidth [rad/s] of the peak of |X| at
 * speed wp with amplitude ap, from amplitude samples amp(w) near it (the
 * caller's function, which re-solves): the width between the two speeds where
 * |X| = ap / sqrt(2), found by bisection on each side within [wp/2, 2 wp];
 * NaN when a side is not found. */
double rd_an_half_power(double wp, double ap, double (*amp)(void *user, double w), void *user);

#endif
