/* fit_ident.c - runaway parameters, the combinations the data determine, and
 * the sentence that says why a fit did not converge (fit.h).
 *
 * A parameter can run away without the Jacobian becoming numerically
 * singular: tau_sat tanh(H/h_sat) with h_sat far above every field is
 * (tau_sat/h_sat) H, so the cost keeps falling, slower and slower, as both
 * grow together. The weak singular direction of the column-scaled Jacobian
 * then points along (d ln tau_sat, d ln h_sat) ~ (1, 1), the relative
 * standard errors of both are huge, and the combination left unchanged by a
 * step along the direction, tau_sat/h_sat, is what the data determine. */
#include "solvers/fit.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

/* Relative standard error of free parameter a (internal index). */
static double rel_error(const rd_fit_param *p)
{
    return isfinite(p->stderr_) && p->value != 0.0 ? p->stderr_ / fabs(p->value) : INFINITY;
}

/* d ln|x| / d u of free parameter k: 1 for log space, 1/x for free ones,
 * dx/du / x in general. */
static double dlog_du(const rd_fit_param *p, double dxdu)
{
    return p->value != 0.0 ? dxdu / p->value : 0.0;
}

/* The combination |x_a|/|x_b|^r left unchanged along direction w (in u):
 * r = (d ln x_a)/(d ln x_b) along w; its variance by the delta method from
 * the covariance cov (u units, n x n). */
static void combination(rd_fit_problem *prob, size_t ka, size_t kb, const double *w,
                        const double *dxdu, const double *cov, rd_fit_combination *c)
{
    size_t n = prob->nfree, ia = prob->free_idx[ka], ib = prob->free_idx[kb];
    const rd_fit_param *pa = &prob->p[ia], *pb = &prob->p[ib];
    double la = dlog_du(pa, dxdu[ka]), lb = dlog_du(pb, dxdu[kb]);
    c->a = ia, c->b = ib;
    c->exponent = (la * w[ka]) / (lb * w[kb]);
    c->value = fabs(pa->value) / pow(fabs(pb->value), c->exponent);
    /* ln c = ln|x_a| - r ln|x_b|: gradient in u */
    double ga = la, gb = -c->exponent * lb, v = 0;
    v = ga * ga * cov[ka * n + ka] + 2 * ga * gb * cov[ka * n + kb] + gb * gb * cov[kb * n + kb];
    c->stderr_ = v > 0 ? c->value * sqrt(v) : NAN;
    if (fabs(c->exponent - 1.0) < 5e-3)
        snprintf(c->expr, sizeof c->expr, "%s/%s", pa->name, pb->name);
    else
        snprintf(c->expr, sizeof c->expr, "%s/%s^%.3g", pa->name, pb->name, c->exponent);
}

/* Weak direction k (row k of vt, scaled coordinates): its parameters, when
 * every large component belongs to a runaway parameter. Returns how many
 * (0: not a runaway direction). */
static size_t runaway_members(const rd_fit_problem *prob, const double *vt, size_t k, size_t *mem)
{
    size_t n = prob->nfree, cnt = 0;
    for (size_t a = 0; a < n; a++) {
        if (fabs(vt[k * n + a]) <= 0.2)
            continue;
        const rd_fit_param *p = &prob->p[prob->free_idx[a]];
        if (!p->unidentifiable && !(rel_error(p) > RD_FIT_RUNAWAY_RSE))
            return 0;
        mem[cnt++] = a;
    }
    return cnt;
}

/* Mark the members of a runaway direction and record its combination. */
static void report_direction(rd_fit_problem *prob, const double *vt, const double *colnorm,
                             size_t k, const size_t *mem, size_t cnt, const double *dxdu,
                             const double *cov, rd_fit_result *res)
{
    size_t n = prob->nfree, np = prob->np;
    double w[RD_FIT_MAX_PARAMS];
    for (size_t a = 0; a < n; a++)
        w[a] = vt[k * n + a] / colnorm[a]; /* back to unscaled u */
    double score[RD_FIT_MAX_PARAMS];
    size_t a1 = mem[0], a2 = mem[0];
    for (size_t j = 0; j < cnt; j++) /* size of each component in ln|x| */
        score[j] = fabs(w[mem[j]] * dlog_du(&prob->p[prob->free_idx[mem[j]]], dxdu[mem[j]]));
    size_t j1 = 0, j2 = cnt > 1 ? 1 : 0;
    for (size_t j = 0; j < cnt; j++)
        if (score[j] > score[j1])
            j1 = j;
    for (size_t j = 0; j < cnt; j++)
        if (j != j1 && (j2 == j1 || score[j] > score[j2]))
            j2 = j;
    a1 = mem[j1], a2 = mem[j2];
    if (a2 < a1) { /* name the combination in the parameters' order */
        size_t t = a1;
        a1 = a2, a2 = t;
    }
    for (size_t j = 0; j < cnt; j++) {
        size_t ip = prob->free_idx[mem[j]];
        prob->p[ip].unidentifiable = true;
        prob->p[ip].stderr_ = NAN;
        for (size_t b = 0; b < np; b++)
            res->corr[ip * np + b] = res->corr[b * np + ip] = NAN;
    }
    if (cnt >= 2 && a1 != a2 && res->ncomb < RD_FIT_MAX_COMB)
        combination(prob, a1, a2, w, dxdu, cov, &res->comb[res->ncomb++]);
}

/* SVD of the column-scaled J (m x n row-major, overwritten); vt n x n. */
static int scaled_svd(double *J, size_t m, size_t n, double *colnorm, double *sv, double *vt)
{
    double superb[RD_FIT_MAX_PARAMS];
    for (size_t k = 0; k < n; k++) {
        double s = 0;
        for (size_t i = 0; i < m; i++)
            s += J[i * n + k] * J[i * n + k];
        colnorm[k] = s > 0 ? sqrt(s) : 1.0;
        for (size_t i = 0; i < m; i++)
            J[i * n + k] /= colnorm[k];
    }
    lapack_int info = LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'A', (lapack_int)m, (lapack_int)n, J,
                                     (lapack_int)n, sv, NULL, 1, vt, (lapack_int)n, superb);
    return info == 0 ? RD_OK : RD_ESOLVER;
}

int rd_fit_weak_directions(rd_fit_problem *prob, const double *u, rd_fit_result *res)
{
    size_t m = prob->data.m, n = prob->nfree;
    res->ncomb = 0;
    if (m <= n)
        return RD_OK;
    double *r = malloc(m * sizeof *r), *J = malloc(m * n * sizeof *J);
    double *vt = malloc(n * n * sizeof *vt), *cov = malloc(n * n * sizeof *cov);
    double colnorm[RD_FIT_MAX_PARAMS], sv[RD_FIT_MAX_PARAMS], dxdu[RD_FIT_MAX_PARAMS];
    int rc = (r && J && vt && cov) ? RD_OK : RD_ENOMEM;
    if (rc == RD_OK)
        rc = rd_fit_residuals(prob, u, r, J);
    if (rc == RD_OK)
        rc = scaled_svd(J, m, n, colnorm, sv, vt);
    if (rc != RD_OK)
        goto out;
    rd_fit_from_internal(prob, u, dxdu);
    double ss = 0;
    for (size_t i = 0; i < m; i++)
        ss += r[i] * r[i];
    double s2 = ss / (double)(m - n);
    for (size_t a = 0; a < n; a++) /* C_u = s^2 D^-1 V S^-2 V^T D^-1 over the non-null part */
        for (size_t b = 0; b < n; b++) {
            double c = 0;
            for (size_t k = 0; k < n && sv[k] > 1e-8 * sv[0]; k++)
                c += vt[k * n + a] * vt[k * n + b] / (sv[k] * sv[k]);
            cov[a * n + b] = s2 * c / (colnorm[a] * colnorm[b]);
        }
    /* weakest non-null directions first; stop at the first that is not a runaway */
    for (size_t k = n; k-- > 0;) {
        size_t mem[RD_FIT_MAX_PARAMS], cnt;
        if (!(sv[k] > 1e-8 * sv[0])) { /* null: flagged by rd_fit_statistics already */
            cnt = 0;
            for (size_t a = 0; a < n; a++)
                if (fabs(vt[k * n + a]) > 0.2)
                    mem[cnt++] = a;
        } else if ((cnt = runaway_members(prob, vt, k, mem)) == 0) {
            break;
        }
        report_direction(prob, vt, colnorm, k, mem, cnt, dxdu, cov, res);
    }
out:
    free(r);
    free(J);
    free(vt);
    free(cov);
    return rc;
}

void rd_fit_explain(const rd_fit_problem *prob, rd_fit_result *res)
{
    res->why[0] = '\0';
    if (res->converged)
        return;
    char tail[200] = "";
    size_t nu = 0;
    for (size_t j = 0; j < prob->np; j++)
        nu += prob->p[j].unidentifiable;
    if (res->ncomb > 0) {
        const rd_fit_combination *c = &res->comb[0];
        snprintf(tail, sizeof tail,
                 "; the cost still falls along a direction in which only %s = %.6g is "
                 "determined (%s and %s run away together)",
                 c->expr, c->value, prob->p[c->a].name, prob->p[c->b].name);
    } else if (nu > 0) {
        snprintf(tail, sizeof tail,
                 "; the Jacobian has a null direction (unidentifiable "
                 "parameters)");
    }
    if (strcmp(res->termination, "CONVERGENCE") == 0)
        snprintf(res->why, sizeof res->why,
                 "Ceres stopped on its tolerance (CONVERGENCE) but a Gauss-Newton step would "
                 "still lower the cost by %.2g of itself%s",
                 res->gn_decrease, tail);
    else if (strcmp(res->termination, "NO_CONVERGENCE") == 0)
        snprintf(res->why, sizeof res->why,
                 "Ceres stopped at its iteration limit (NO_CONVERGENCE) after %d iterations and "
                 "%d restart(s)%s",
                 res->iterations, res->restarts, tail);
    else
        snprintf(res->why, sizeof res->why, "Ceres ended with %s (%s)%s", res->termination,
                 res->reason, tail);
}
