/* shooting_sens.c - the sensitivity monodromy provider (shooting_sens.h).
 *
 * Why sensitivities: the finite-difference provider needs n_s + 1 runs of one
 * period per Newton matrix (97 on the paper rotor) and, at a loose rtol, its
 * differences are dominated by the integration noise divided by the step
 * (rtol 1e-4: h = 1e-2, errors of order 1). The variational equations
 * F_y dy + F_y' dy' = 0 integrated next to the state (IDAS, staggered
 * corrector, the state's iteration matrix reused) give the derivative of the
 * flow in one run, to the integrator's own accuracy, for the price of n_s
 * back-substitutions and n_s sparse products per corrector iteration plus
 * two Jacobian evaluations per step (docs/periodic.md §2 has the measured
 * costs). References: Hindmarsh et al., "SUNDIALS: Suite of nonlinear and
 * differential/algebraic equation solvers", ACM TOMS 31 (2005), and the
 * IDAS user guide (forward sensitivity analysis, staggered corrector).
 */
#include "analyses/shooting_sens.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"
#include "base/rd_string.h"
#include "solvers/linalg.h"

/* One run with the ns sensitivities; Mo as in the contract. S: n x ns work. */
static int sens_run(rd_shoot *sh, const double *y0, double tol_scale, double *S, double *Mo)
{
    const size_t n = sh->n, ns = sh->ns;
    memset(S, 0, n * ns * sizeof(double));
    for (size_t c = 0; c < ns; c++)
        S[c * n + sh->idx[c]] = sh->s[sh->idx[c]];
    rd_rotor_sim *sim = NULL;
    int rc = rd_rotor_sim_create_sens(&sim, sh->m, &sh->sp, sh->sp.t0, y0, ns, S, tol_scale);
    if (rc == RD_OK)
        rc = rd_rotor_sim_run(sim, sh->sp.t0 + sh->T, 0, false, NULL, NULL, NULL);
    if (rc == RD_OK)
        rc = rd_rotor_sim_sens(sim, S);
    if (rc == RD_OK) {
        for (size_t r = 0; r < ns; r++) {
            size_t i = sh->idx[r];
            for (size_t c = 0; c < ns; c++)
                Mo[r * ns + c] = S[c * n + i] / sh->s[i];
        }
    } else if (!sh->err) {
        sh->err = rd_asprintf("the sensitivity run from t = %.6g s: %s", sh->sp.t0,
                              sim ? rd_rotor_sim_errmsg(sim) : "cannot set up the run");
    }
    if (sim) {
        rd_sim_stats st;
        rd_rotor_sim_stats(sim, &st);
        rd_shoot_add_stats(&sh->st, &st);
    }
    rd_rotor_sim_free(&sim);
    sh->runs++;
    return rc;
}

/* The largest distance from a multiplier of M0 to the nearest one of M1
 * (each ns x ns, unchanged) into *d. */
static int multiplier_distance(size_t ns, const double *M1, const double *M0, double *d)
{
    double *A = malloc(ns * ns * sizeof(double)), *ev = malloc(4 * ns * sizeof(double));
    int rc = A && ev ? RD_OK : RD_ENOMEM;
    for (int k = 0; rc == RD_OK && k < 2; k++) {
        memcpy(A, k ? M1 : M0, ns * ns * sizeof(double));
        rc = rd_dense_eig(ns, A, ev + 2 * k * ns, ev + (2 * k + 1) * ns);
    }
    *d = 0;
    for (size_t i = 0; rc == RD_OK && i < ns; i++) {
        double best = INFINITY;
        for (size_t j = 0; j < ns; j++)
            best = fmin(best, hypot(ev[i] - ev[2 * ns + j], ev[ns + i] - ev[3 * ns + j]));
        *d = fmax(*d, best);
    }
    free(A);
    free(ev);
    return rc;
}

/* The largest |mu| of M (ns x ns, unchanged) into *mu. */
static int max_abs_multiplier(size_t ns, const double *M, double *mu)
{
    double *A = malloc(ns * ns * sizeof(double)), *ev = malloc(2 * ns * sizeof(double));
    int rc = A && ev ? RD_OK : RD_ENOMEM;
    if (rc == RD_OK) {
        memcpy(A, M, ns * ns * sizeof(double));
        rc = rd_dense_eig(ns, A, ev, ev + ns);
    }
    *mu = 0;
    for (size_t i = 0; rc == RD_OK && i < ns; i++)
        *mu = fmax(*mu, hypot(ev[i], ev[ns + i]));
    free(A);
    free(ev);
    return rc;
}

/* May the accurate run be skipped for the rtol matrix M0 (shooting_sens.h)? */
static int may_skip(const rd_shoot *sh, const rd_shoot_sens_reuse *ru, const double *M0, bool *skip)
{
    *skip = false;
    if (!ru || !(ru->err >= 0) || ru->age >= RD_SHOOT_REUSE_AGE)
        return RD_OK;
    double mu, rtol = rd_rotor_sim_opts(sh->m).rtol;
    int rc = max_abs_multiplier(sh->ns, M0, &mu);
    *skip = rc == RD_OK && mu + RD_SHOOT_REUSE_FACTOR * ru->err +
                                   RD_SHOOT_BDF_TOL * RD_SHOOT_SENS_ACCURATE * rtol <
                               1 - RD_SHOOT_REUSE_MARGIN;
    return rc;
}

int rd_shoot_monodromy_sens(rd_shoot *sh, void *user, const double *y0, const double *yT,
                            double *Mo, double *err)
{
    (void)yT;
    rd_shoot_sens_reuse *ru = user;
    const size_t ns = sh->ns;
    double *S = malloc(sh->n * ns * sizeof(double));
    double *M0 = err ? malloc(ns * ns * sizeof(double)) : NULL;
    int rc = RD_ENOMEM;
    bool skip = false;
    if (!S || (err && !M0))
        goto out;
    if ((rc = sens_run(sh, y0, 1.0, S, err ? M0 : Mo)) != RD_OK || !err)
        goto out;
    if ((rc = may_skip(sh, ru, M0, &skip)) != RD_OK)
        goto out;
    if (skip) {
        memcpy(Mo, M0, ns * ns * sizeof(double));
        *err = RD_SHOOT_REUSE_FACTOR * ru->err;
        ru->age++;
        ru->skipped++;
        goto out;
    }
    if ((rc = sens_run(sh, y0, RD_SHOOT_SENS_ACCURATE, S, Mo)) != RD_OK)
        goto out;
    rc = multiplier_distance(ns, Mo, M0, err);
    if (rc == RD_OK && ru)
        ru->err = *err, ru->age = 0;
out:
    free(S);
    free(M0);
    return rc;
}

int rd_shoot_parse_monodromy(const rd_node *an, rd_shoot_monodromy_fn *fn, const char **name,
                             rd_diag *d)
{
    const rd_node *n = rd_node_get(an, "monodromy");
    *fn = rd_shoot_monodromy_sens;
    *name = "sensitivity";
    if (!n)
        return RD_OK;
    if (n->kind == RD_NODE_SCALAR && strcmp(n->text, "sensitivity") == 0)
        return RD_OK;
    if (n->kind == RD_NODE_SCALAR && strcmp(n->text, "differences") == 0) {
        *fn = rd_shoot_monodromy_fd;
        *name = "differences";
        return RD_OK;
    }
    rd_node_error(d, n, "monodromy: expected sensitivity or differences");
    return RD_EINVAL;
}
