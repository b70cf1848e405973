/* shooting_sens.h - the monodromy provider of shooting.h from forward
 * sensitivities of the variational equations (IDAS), docs/periodic.md §2.
 * Analyses-internal. */
#ifndef RD_SHOOTING_SENS_H
#define RD_SHOOTING_SENS_H

#include "analyses/shooting.h"

/* rd_shoot_monodromy_sens - the provider (contract: rd_shoot_monodromy_fn in
 * shooting.h; user unused). One run of one period from y0 carries ns forward
 * sensitivities, column c starting as s_idx[c] e_idx[c] (the algebraic
 * components made consistent by IDACalcIC, as the flow's), so the scaled
 * monodromy is read off the sensitivities at t0 + T. Their residual is the
 * variational equation F_y dy + F_y' dy' = 0 with the model's analytic
 * Jacobian (ida_driver.h), on the state's own step sequence.
 * err NULL (a Newton matrix): one run, the sensitivities out of the local
 * error test. err != NULL: a second run with them in the error test; that
 * matrix is returned and *err = the max scaled column norm of the
 * difference of the two (the error of the run without control, so an upper
 * estimate of the returned one's). yT is not used: the run gives its own
 * Phi_T(y0). RD_OK or the run's error code (reason in sh->err). */
int rd_shoot_monodromy_sens(rd_shoot *sh, void *user, const double *y0, const double *yT,
                            double *Mo, double *err);

/* rd_shoot_parse_monodromy - the analysis key `monodromy: sensitivity |
 * differences` [sensitivity] of an (netlist-schema §9) into *fn
 * (rd_shoot_monodromy_sens or rd_shoot_monodromy_fd) and *name (static).
 * RD_OK, or RD_EINVAL with the error at the key in d. */
int rd_shoot_parse_monodromy(const rd_node *an, rd_shoot_monodromy_fn *fn, const char **name,
                             rd_diag *d);

#endif
