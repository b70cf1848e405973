/* fit_stats.c - statistics of a fit at its solution (fit.h): cost with the
 * robust loss, RMS, R^2, rank and condition of the column-scaled Jacobian,
 * the Gauss-Newton convergence check, standard errors and correlations. */
#include "solvers/fit.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

/* Ceres' stock losses with scale a act on s = r^2 as rho(s) = a^2 rho1(s/a^2);
 * rho and rho' are needed for the cost and the stationarity check. */
static void loss_eval(rd_fit_loss type, double a, double s, double *rho, double *drho)
{
    double a2 = a * a;
    switch (type) {
    case RD_FIT_LOSS_HUBER:
        *rho = s <= a2 ? s : 2.0 * a * sqrt(s) - a2;
        *drho = s <= a2 ? 1.0 : a / sqrt(s);
        return;
    case RD_FIT_LOSS_CAUCHY:
        *rho = a2 * log1p(s / a2);
        *drho = 1.0 / (1.0 + s / a2);
        return;
    case RD_FIT_LOSS_SOFTL1:
        *rho = 2.0 * a2 * (sqrt(1.0 + s / a2) - 1.0);
        *drho = 1.0 / sqrt(1.0 + s / a2);
        return;
    case RD_FIT_LOSS_NONE: break;
    }
    *rho = s;
    *drho = 1.0;
}

/* Cost, RMS, max residual, R^2 from the model values. Also applies the
 * loss weights sqrt(rho') to r and J for the stationarity check. */
static void fit_measures(rd_fit_problem *prob, double *r, double *J, rd_fit_result *res)
{
    const rd_fit_data *d = &prob->data;
    double a = prob->loss_scale / prob->scale, sw = 0, swy = 0, ssr = 0, sst = 0, se = 0;
    res->cost = res->max_residual = 0;
    for (size_t i = 0; i < d->m; i++) {
        double w = d->w ? d->w[i] : 1.0, e = res->model[i] - d->tau[i], rho, drho;
        loss_eval(prob->loss, a, r[i] * r[i], &rho, &drho);
        res->cost += 0.5 * rho * prob->scale * prob->scale;
        se += e * e;
        res->max_residual = fmax(res->max_residual, fabs(e));
        sw += w;
        swy += w * d->tau[i];
        ssr += w * e * e;
        double c = sqrt(drho);
        r[i] *= c;
        for (size_t k = 0; k < prob->nfree; k++)
            J[i * prob->nfree + k] *= c;
    }
    double mean = sw > 0 ? swy / sw : 0;
    for (size_t i = 0; i < d->m; i++)
        sst += (d->w ? d->w[i] : 1.0) * (d->tau[i] - mean) * (d->tau[i] - mean);
    res->rms = sqrt(se / (double)d->m);
    res->r2 = sst > 0 ? 1.0 - ssr / sst : NAN;
}

/* Column-scale J (m x n), SVD it, and derive the rank, condition, the
 * Gauss-Newton decrease and the pseudo-inverse covariance (internal u, in
 * units of the scaled residuals; times s^2 by the caller). */
static int svd_analysis(rd_fit_problem *prob, const double *u, const double *r, double *J,
                        double *cov, rd_fit_result *res)
{
    size_t m = prob->data.m, n = prob->nfree;
    double colnorm[RD_FIT_MAX_PARAMS], sv[RD_FIT_MAX_PARAMS], superb[RD_FIT_MAX_PARAMS];
    double *vt = malloc(n * n * sizeof *vt), *uu = malloc(m * n * sizeof *uu);
    if (!vt || !uu) {
        free(vt);
        free(uu);
        return RD_ENOMEM;
    }
    for (size_t k = 0; k < n; k++) {
        double s = 0;
        for (size_t i = 0; i < m; i++)
            s += J[i * n + k] * J[i * n + k];
        colnorm[k] = s > 0 ? sqrt(s) : 1.0;
        for (size_t i = 0; i < m; i++)
            J[i * n + k] /= colnorm[k];
    }
    lapack_int info =
        LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'S', 'A', (lapack_int)m, (lapack_int)n, J, (lapack_int)n,
                       sv, uu, (lapack_int)n, vt, (lapack_int)n, superb);
    if (info != 0) {
        free(vt);
        free(uu);
        return RD_ESOLVER;
    }
    /* Relative singular values below 1e-8 are numerically null: J^T J then has a
     * condition beyond 1e16 and (J^T J)^-1 carries no correct digit in double. */
    size_t rank = 0;
    while (rank < n && sv[rank] > 1e-8 * sv[0])
        rank++;
    res->rank = (int)rank;
    res->cond = rank == n ? sv[0] / sv[n - 1] : INFINITY;
    double rr = 0, proj = 0, du[RD_FIT_MAX_PARAMS] = {0};
    for (size_t i = 0; i < m; i++)
        rr += r[i] * r[i];
    for (size_t k = 0; k < rank; k++) {
        double c = 0;
        for (size_t i = 0; i < m; i++)
            c += uu[i * n + k] * r[i];
        proj += c * c;
        for (size_t a = 0; a < n; a++) /* du = -D^-1 V S^-1 U^T r */
            du[a] -= vt[k * n + a] * c / (sv[k] * colnorm[a]);
    }
    res->gn_step = 0;
    for (size_t a = 0; a < n; a++)
        res->gn_step = fmax(res->gn_step, fabs(du[a]) / (1.0 + fabs(u[a])));
    /* A Gauss-Newton step lowers 1/2|r|^2 by 1/2|U_r^T r|^2 (projection of r on
     * the range of J); relative to the cost this is scale free. */
    res->gn_decrease = rr > 0 ? proj / rr : 0;
    for (size_t a = 0; a < n; a++)
        for (size_t b = 0; b < n; b++) {
            double s = 0;
            for (size_t k = 0; k < rank; k++)
                s += vt[k * n + a] * vt[k * n + b] / (sv[k] * sv[k]);
            cov[a * n + b] = s / (colnorm[a] * colnorm[b]);
        }
    /* Parameters with a large share in a null direction cannot be determined;
     * 0.2 flags components well above the 1/sqrt(n) of a spread-out vector's
     * smallest parts without flagging round-off. */
    for (size_t k = rank; k < n; k++)
        for (size_t a = 0; a < n; a++)
            if (fabs(vt[k * n + a]) > 0.2)
                prob->p[prob->free_idx[a]].unidentifiable = true;
    free(vt);
    free(uu);
    return RD_OK;
}

/* Map the internal covariance to user parameters: C_x = D C_u D, D = dx/du.
 * s2 C_u is already in u units: the residual scale cancels between s^2 and
 * (J^T J)^-1. */
static void fill_errors(rd_fit_problem *prob, const double *cov, const double *dxdu, double s2,
                        rd_fit_result *res)
{
    size_t n = prob->nfree, np = prob->np;
    for (size_t j = 0; j < np * np; j++)
        res->corr[j] = NAN;
    for (size_t a = 0; a < n; a++) {
        rd_fit_param *pa = &prob->p[prob->free_idx[a]];
        double va = cov[a * n + a];
        pa->stderr_ = pa->unidentifiable ? NAN : sqrt(s2 * va) * fabs(dxdu[a]);
        for (size_t b = 0; b < n; b++) {
            const rd_fit_param *pb = &prob->p[prob->free_idx[b]];
            double vb = cov[b * n + b];
            if (pa->unidentifiable || pb->unidentifiable || !(va > 0) || !(vb > 0))
                continue;
            res->corr[prob->free_idx[a] * np + prob->free_idx[b]] = cov[a * n + b] / sqrt(va * vb);
        }
    }
    for (size_t j = 0; j < np; j++)
        if (prob->p[j].fixed)
            prob->p[j].stderr_ = 0.0;
}

int rd_fit_statistics(rd_fit_problem *prob, const double *u, rd_fit_result *res)
{
    size_t m = prob->data.m, n = prob->nfree;
    double *r = malloc(m * sizeof *r), *J = malloc(m * n * sizeof *J);
    double *cov = malloc(n * n * sizeof *cov);
    res->model = malloc(m * sizeof *res->model);
    res->corr = malloc(prob->np * prob->np * sizeof *res->corr);
    res->np = prob->np;
    int rc = (r && J && cov && res->model && res->corr) ? RD_OK : RD_ENOMEM;
    if (rc != RD_OK)
        goto out;
    for (size_t j = 0; j < prob->np; j++)
        prob->p[j].unidentifiable = false;
    rc = rd_fit_residuals(prob, u, r, J);
    if (rc != RD_OK)
        goto out;
    for (size_t i = 0; i < m; i++)
        res->model[i] = rd_fit_point(prob, i, NULL);
    fit_measures(prob, r, J, res);
    rc = svd_analysis(prob, u, r, J, cov, res);
    if (rc != RD_OK)
        goto out;
    /* s^2 = 2 cost/(m - p) in scaled units: sum of squared (weighted) residuals */
    double ss = 0, dxdu[RD_FIT_MAX_PARAMS];
    for (size_t i = 0; i < m; i++)
        ss += r[i] * r[i];
    double s2 = m > n ? ss / (double)(m - n) : NAN;
    rd_fit_from_internal(prob, u, dxdu);
    fill_errors(prob, cov, dxdu, s2, res);
    /* Converged when a Gauss-Newton step would lower the cost by less than
     * 1e-6 of itself (Ceres' own function tolerance) or would move no
     * parameter by more than 1e-6 relative (log-space parameters: 1e-6 of the
     * value) - the second covers exact data, where any step removes ~all the
     * remaining cost. */
    res->converged = res->gn_decrease < 1e-6 || res->gn_step < 1e-6;
out:
    free(r);
    free(J);
    free(cov);
    return rc;
}
