/* hertz_ball.h - Hertzian point-contact ball bearing with radial clearance (physics-spec §4).
 *
 * Pure physics. The inner ring (journal) is displaced by (dx, dy) relative to
 * the outer ring. Ball i sits at the cage angle
 *     theta_i = 2 pi (i-1)/N_b + theta_cage,
 * its contact deflection is
 *     delta_i = (dx cos theta_i + dy sin theta_i) cos alpha - r_0,
 * and the force of the inner ring on the outer ring is
 *     F = C_b sum_i delta_i^1.5 H(delta_i) (cos theta_i, sin theta_i).
 * The journal feels -F. delta^1.5 H(delta) is C^1, so the Jacobian below is
 * continuous across contact onset (its derivative 1.5 delta^0.5 vanishes there).
 */
#ifndef RD_HERTZ_BALL_H
#define RD_HERTZ_BALL_H

typedef struct rd_hertz_ball {
    int balls;            /* N_b >= 1 */
    double stiffness;     /* C_b [N/m^1.5] > 0 */
    double clearance;     /* r_0 [m] >= 0 (radial clearance; the block requires > 0) */
    double contact_angle; /* alpha [rad] */
} rd_hertz_ball;

/* rd_hertz_ball_cage_ratio - pure-rolling cage speed over shaft speed,
 * r_inner/(r_inner + r_outer) with raceway radii in m (physics-spec §4).
 * The cage angle is this ratio times the shaft spin angle phi, which is right
 * for any speed profile. Returns NaN when a radius is not positive. */
double rd_hertz_ball_cage_ratio(double r_inner, double r_outer);

/* rd_hertz_ball_force - Hertz force of the inner ring on the outer ring.
 *   p           bearing data (not NULL)
 *   dx, dy      inner-ring displacement relative to the outer ring [m]
 *   theta_cage  cage angle of ball 1 [rad]
 *   F           out: (F_x, F_y) [N] on the outer ring (not NULL)
 *   dF          out, may be NULL: dF[i][j] = dF_i/d(dx, dy)_j [N/m]
 *   contacts    out, may be NULL: number of balls with delta_i > 0
 * Returns 0, or -1 when p is not physical (outputs untouched). */
int rd_hertz_ball_force(const rd_hertz_ball *p, double dx, double dy, double theta_cage,
                        double F[2], double dF[2][2], int *contacts);

/* The cage-angle average of the force (`cage: averaged`): the balls smeared
 * uniformly over the circle, N_b/(2 pi) per radian,
 *     F_avg(d) = N_b C_b / (2 pi) int_0^{2 pi} delta(theta)_+^1.5 (cos, sin) dtheta,
 * which is the average of rd_hertz_ball_force over one ball pitch of the
 * cage angle. With rho = |d|, a = rho cos(alpha): the loaded arc is
 * |theta - theta_d| < phi_0, cos(phi_0) = r_0 / a, and by symmetry
 *     F_avg = f_r(rho) d / rho,  f_r = (N_b C_b / pi) int_0^{phi_0}
 *             (a cos(phi) - r_0)^1.5 cos(phi) dphi,
 * dF/dd = f_r' n n^T + (f_r / rho)(I - n n^T), n = d / rho. The substitution
 * phi = phi_0 (1 - t^2) turns both integrands (their (phi_0 - phi)^1.5 and
 * ^0.5 end points) into analytic functions of t on [0, 1], integrated by
 * the RD_HERTZ_AVG_NODES-point Gauss-Legendre rule (its error falls
 * geometrically with the node count: docs/periodic.md §3). f_r grows like
 * (a - r_0)^2 from the onset a = r_0, so F_avg is C^1 with a bounded second
 * derivative, and it does not depend on the cage angle. */
#define RD_HERTZ_AVG_NODES 16

/* The quadrature of rd_hertz_ball_force_avg (fill once with rd_hertz_avg_init). */
typedef struct rd_hertz_avg {
    double t[RD_HERTZ_AVG_NODES], w[RD_HERTZ_AVG_NODES];
} rd_hertz_avg;

/* rd_hertz_avg_init - the Gauss-Legendre nodes and weights on [0, 1] into q. */
void rd_hertz_avg_init(rd_hertz_avg *q);

/* rd_hertz_ball_force_avg - the cage-averaged force F_avg (above) of the
 * inner ring on the outer ring at the relative displacement (dx, dy) [m],
 * with dF (may be NULL) = dF_avg/d(dx, dy) [N/m] and contacts (may be
 * NULL) = N_b phi_0 / pi rounded, the balls loaded on average. Returns 0,
 * or -1 when p is not physical (outputs untouched). */
int rd_hertz_ball_force_avg(const rd_hertz_ball *p, const rd_hertz_avg *q, double dx, double dy,
                            double F[2], double dF[2][2], int *contacts);

#endif
