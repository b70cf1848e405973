/* journal_film.h - short (Ocvirk) plain cylindrical fluid-film journal bearing.
 *
 * Pure physics (SI, libm only). Reynolds' equation of a short bearing (no
 * circumferential pressure flow), journal spinning at omega, housing fixed:
 *     d/dz (h^3 / (12 mu) dp/dz) = (omega / 2) dh/dtheta + dh/dt,
 *     h = c - x cos(theta) - y sin(theta),
 * (Childs, Turbomachinery Rotordynamics, 1993, §3.3; San Andres, Modern
 * Lubrication Theory, notes 5). The right-hand side is -(vx_e cos(theta) +
 * vy_e sin(theta)) with the effective squeeze velocity
 *     v_e = v - (omega / 2) k x d = (vx + omega y / 2, vy - omega x / 2),
 * so the bearing's film is the Newtonian short squeeze film of models/mrd_film.h
 * (same p(z), same pi-film arc, same quadrature) squeezed at v_e: the journal
 * bearing force is F_sfd(d, v_e). A journal whirling at omega / 2 about the
 * centre has v_e = 0 and no force: the half-frequency whirl (Childs §3.4).
 *
 * Cavitation: pi (half-Sommerfeld / Guembel: the sub-ambient half of the film
 * carries no pressure) or 2pi (full Sommerfeld film: negative pressures kept,
 * F = F_pi(v_e) - F_pi(-v_e), the second term being the other half-arc).
 */
#ifndef RD_JOURNAL_FILM_H
#define RD_JOURNAL_FILM_H

#include <stdbool.h>

#include "models/mrd_film.h"

#define RD_JOURNAL_NODES 128 /* default circumferential nodes on the half-arc */

typedef enum { RD_JOURNAL_PI = 0, RD_JOURNAL_2PI = 1 } rd_journal_cavitation;

/* Bearing geometry and oil (SI). */
typedef struct rd_journal_params {
    double length;    /* L, axial length [m] */
    double radius;    /* R, journal radius [m] */
    double clearance; /* c, radial clearance [m] */
    double viscosity; /* mu, dynamic viscosity [Pa s] */
    rd_journal_cavitation cavitation;
    int nodes; /* circumferential nodes of the half-arc rule [RD_JOURNAL_NODES] */
} rd_journal_params;

/* A bearing ready for evaluation; build with rd_journal_film_init. */
typedef struct rd_journal_film {
    rd_journal_params p;
    rd_mrd_film film; /* the Newtonian short film (tau_y = 0) */
} rd_journal_film;

/* rd_journal_film_init - check p and build j (one allocation, inside j->film).
 * Returns 0, -EINVAL (a field not > 0, nodes outside 1..100000) or -ENOMEM.
 * Release with rd_journal_film_free. */
int rd_journal_film_init(rd_journal_film *j, const rd_journal_params *p);

/* rd_journal_film_free - release j (safe on a zeroed or freed j). */
void rd_journal_film_free(rd_journal_film *j);

/* rd_journal_force - the film force f [N] on the journal at relative
 * displacement d [m] and velocity v [m/s] (journal minus housing), spin omega
 * [rad/s]; and, when jac is not NULL, jac[i][j] = d f_i / d (dx, dy, vx, vy)_j
 * [N/m, N s/m] (analytic, of the discrete node sum). Returns true when the
 * film met the thickness guard 1e-3 c somewhere (contact; h clamped there). */
bool rd_journal_force(const rd_journal_film *j, double omega, const double d[2], const double v[2],
                      double f[2], double jac[2][4]);

/* rd_journal_short_load - the closed-form load capacity of the short pi-film
 * bearing at eccentricity ratio eps in [0, 1), divided by mu omega R L^3 / c^2
 * (Childs 1993, ch. 3):  eps sqrt(16 eps^2 + pi^2 (1 - eps^2)) / (4 (1 - eps^2)^2);
 * for the 2pi film pi eps / (2 (1 - eps^2)^(3/2)). */
double rd_journal_short_load(rd_journal_cavitation cav, double eps);

/* rd_journal_equilibrium - the journal position d [m] at which the film at
 * spin omega > 0 [rad/s] and v = 0 carries the static load w [N] (the force
 * the rotor exerts on the journal, e.g. its weight): f(d) + w = 0, by Newton
 * on the node-sum force from the closed-form guess. Returns 0, or -1 when the
 * load is zero, omega <= 0, or the film cannot carry it (eccentricity > 0.999). */
int rd_journal_equilibrium(const rd_journal_film *j, double omega, const double w[2], double d[2]);

#endif
