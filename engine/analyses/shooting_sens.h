/* shooting_sens.h - the monodromy provider of shooting.h from forward
 * sensitivities of the variational equations (IDAS), docs/periodic.md §2.
 * Analyses-internal. */
#ifndef RD_SHOOTING_SENS_H
#define RD_SHOOTING_SENS_H

#include "analyses/shooting.h"

/* The tolerance factor of the provider's accurate run (err != NULL): its
 * matrix carries the BDF error of a flow at RD_SHOOT_SENS_ACCURATE rtol, so
 * rd_shoot_floquet_of adds RD_SHOOT_BDF_TOL RD_SHOOT_SENS_ACCURATE rtol. */
#define RD_SHOOT_SENS_ACCURATE 0.1

/* Skipping the accurate run along a branch (user of rd_shoot_monodromy_sens:
 * a rd_shoot_sens_reuse, or NULL never to skip). With err != NULL the run at
 * rtol comes first; its multipliers mu0 decide: when a measured estimate e
 * (the distance of the last accurate pair) is at most RD_SHOOT_REUSE_AGE
 * calls old and
 *     |mu0|max + RD_SHOOT_REUSE_FACTOR e + RD_SHOOT_BDF_TOL RD_SHOOT_SENS_ACCURATE rtol
 *         < 1 - RD_SHOOT_REUSE_MARGIN,
 * the rtol/10 run is skipped: the rtol matrix is returned with *err =
 * RD_SHOOT_REUSE_FACTOR e, so the caller's tolerance (that err plus the BDF
 * term of the rtol/10 flow) bounds |mu0 - mu| as the measured one does: mu0
 * is within e of the accurate run's multipliers, which are within the BDF term
 * of the exact ones. Why these numbers (docs/periodic.md §2): along the paper
 * rotor's branch e changes by at most 1.3x between consecutive points, so the
 * factor 3 covers 4 points; the margin 0.15 exceeds the largest change of
 * |mu|max between consecutive points there (0.11), so both ends of an
 * interval where |mu|max crosses 1, and every trial that locates the crossing,
 * keep the accurate matrix. */
#define RD_SHOOT_REUSE_FACTOR 3.0
#define RD_SHOOT_REUSE_MARGIN 0.15
#define RD_SHOOT_REUSE_AGE 4

typedef struct rd_shoot_sens_reuse {
    double err;   /* the last measured estimate, < 0: none yet */
    int age;      /* accurate matrices asked for since it was measured */
    long skipped; /* accurate runs skipped */
} rd_shoot_sens_reuse;

/* rd_shoot_monodromy_sens - the provider (contract: rd_shoot_monodromy_fn in
 * shooting.h; user a rd_shoot_sens_reuse (above) or NULL). One run of one period from y0 carries ns
 * forward sensitivities, column c starting as s_idx[c] e_idx[c] (the algebraic components made
 * consistent by IDACalcIC, as the flow's), so the scaled monodromy is read off the sensitivities at
 * t0 + T. Their residual is the variational equation F_y dy + F_y' dy' = 0 with the model's
 * analytic Jacobian (ida_driver.h), on the state's own step sequence. The sensitivities stay out of
 * the local error test: with it the C1 contacts (delta^1.5) make their second derivative unbounded
 * at each contact onset and the steps collapse (measured: 250,000 steps for 27 revolutions on the
 * paper rotor); without it they are integrated on the state's steps, with the state's formula. err
 * NULL (a Newton matrix): one run. err != NULL: a second run at rtol and atol / 10; that matrix is
 * returned and *err = the largest distance from a multiplier of the first matrix to the nearest one
 * of the second: the multiplier error of the run at the netlist's tolerance, so an upper estimate
 * of the returned one's. (Not the column norm of the matrix difference that shooting.h names for a
 * bound: the columns of the stiff contact and film components change by O(1) between the two
 * tolerances on the paper rotor, about multipliers near 0, while the dominant multipliers move by
 * 1e-3; Bauer-Fike would call that 10.) yT is not used: the run gives its own Phi_T(y0). RD_OK or
 * the run's error code (reason in sh->err). */
int rd_shoot_monodromy_sens(rd_shoot *sh, void *user, const double *y0, const double *yT,
                            double *Mo, double *err);

/* rd_shoot_parse_monodromy - the analysis key `monodromy: sensitivity |
 * differences` [sensitivity] of an (netlist-schema §9) into *fn
 * (rd_shoot_monodromy_sens or rd_shoot_monodromy_fd) and *name (static).
 * RD_OK, or RD_EINVAL with the error at the key in d. */
int rd_shoot_parse_monodromy(const rd_node *an, rd_shoot_monodromy_fn *fn, const char **name,
                             rd_diag *d);

#endif
