/* fit_start.c - start values of the fit parameters from the data (fit.h).
 *
 * Nothing here is hand-tuned to a data set: the rational law starts from the
 * linear least-squares problem tau (H^2 + c1 H + c2) = a1 H^3 + a2 H^2 + a3 H
 * + a4 (linear in the six coefficients), the power law from a log-log line,
 * the saturating law from tau_sat = max tau; flow curves from straight lines
 * through the high-shear half of each level (physics-spec §2.2: above yield
 * tau = tau_y + eta gdot). */
#include "solvers/fit.h"

#include <assert.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

#define RD_FIT_START_PTS 4096 /* points of one level used for its start values */

/* Least squares min |A x - b| (m x n row-major, m >= 1) with columns scaled
 * to unit norm first (powers of H span many decades). x gets n values. */
static int lsq_solve(double *A, double *b, size_t m, size_t n, double *x)
{
    double cs[8];
    assert(n <= 8);
    for (size_t k = 0; k < n; k++) {
        double s = 0;
        for (size_t i = 0; i < m; i++)
            s += A[i * n + k] * A[i * n + k];
        cs[k] = s > 0 ? sqrt(s) : 1.0;
        for (size_t i = 0; i < m; i++)
            A[i * n + k] /= cs[k];
    }
    size_t ldb = m > n ? m : n;
    double *B = calloc(ldb, sizeof *B);
    if (!B)
        return RD_ENOMEM;
    memcpy(B, b, m * sizeof *B);
    /* dgels wants column-major: transpose into a work copy. */
    double *Ac = malloc(m * n * sizeof *Ac);
    if (!Ac) {
        free(B);
        return RD_ENOMEM;
    }
    for (size_t i = 0; i < m; i++)
        for (size_t k = 0; k < n; k++)
            Ac[k * m + i] = A[i * n + k];
    lapack_int info = LAPACKE_dgels(LAPACK_COL_MAJOR, 'N', (lapack_int)m, (lapack_int)n, 1, Ac,
                                    (lapack_int)m, B, (lapack_int)ldb);
    for (size_t k = 0; k < n; k++)
        x[k] = B[k] / cs[k];
    free(Ac);
    free(B);
    return info == 0 ? RD_OK : RD_ESOLVER;
}

/* Denominator H^2 + c1 H + c2 positive on [0, hmax] (checked at 201 points
 * and analytically at the vertex). */
static bool den_positive(double c1, double c2, double hmax)
{
    double hv = -0.5 * c1;
    if (hv > 0 && hv < hmax && hv * hv + c1 * hv + c2 <= 0)
        return false;
    for (int k = 0; k <= 200; k++) {
        double h = hmax * k / 200.0;
        if (h * h + c1 * h + c2 <= 0)
            return false;
    }
    return true;
}

static int rational_start(double *c, const double *h, const double *t, size_t n)
{
    double hmax = 0;
    for (size_t i = 0; i < n; i++)
        hmax = fmax(hmax, h[i]);
    double *A = malloc(n * 6 * sizeof *A), *b = malloc(n * sizeof *b);
    if (!A || !b) {
        free(A);
        free(b);
        return RD_ENOMEM;
    }
    for (size_t i = 0; i < n; i++) {
        double row[6] = {h[i] * h[i] * h[i], h[i] * h[i], h[i], 1.0, -t[i] * h[i], -t[i]};
        memcpy(A + 6 * i, row, sizeof row);
        b[i] = t[i] * h[i] * h[i];
    }
    int rc = lsq_solve(A, b, n, 6, c);
    if (rc == RD_OK && den_positive(c[4], c[5], hmax))
        goto out;
    /* Fallback: a fixed positive denominator with its knee at mid-range,
     * H^2 + (hmax/2)^2, and the numerator by linear least squares. */
    c[4] = 0;
    c[5] = hmax > 0 ? 0.25 * hmax * hmax : 1.0;
    for (size_t i = 0; i < n; i++) {
        double row[4] = {h[i] * h[i] * h[i], h[i] * h[i], h[i], 1.0};
        memcpy(A + 4 * i, row, sizeof row);
        b[i] = t[i] * (h[i] * h[i] + c[5]);
    }
    rc = lsq_solve(A, b, n, 4, c);
out:
    free(A);
    free(b);
    return rc;
}

static int power_start(double *c, const double *h, const double *t, size_t n)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0, hmax = 0, tmax = 0;
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        hmax = fmax(hmax, h[i]);
        tmax = fmax(tmax, t[i]);
        if (h[i] > 0 && t[i] > 0) {
            double x = log(h[i]), y = log(t[i]);
            sx += x, sy += y, sxx += x * x, sxy += x * y;
            k++;
        }
    }
    double det = (double)k * sxx - sx * sx;
    if (k >= 2 && det > 1e-12 * (double)k * sxx) {
        c[1] = ((double)k * sxy - sx * sy) / det;
        c[0] = exp((sy - c[1] * sx) / (double)k);
    } else if (hmax > 0 && tmax > 0) { /* one usable point: a line through it */
        c[1] = 1.0;
        c[0] = tmax / hmax;
    } else {
        return RD_EINVAL;
    }
    return RD_OK;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int saturating_start(double *c, const double *h, const double *t, size_t n)
{
    double tmax = 0, hmax = 0;
    for (size_t i = 0; i < n; i++) {
        tmax = fmax(tmax, t[i]);
        hmax = fmax(hmax, h[i]);
    }
    if (!(tmax > 0) || !(hmax > 0))
        return RD_EINVAL;
    double *hs = malloc(n * sizeof *hs);
    if (!hs)
        return RD_ENOMEM;
    size_t k = 0;
    for (size_t i = 0; i < n; i++) /* invert tau = tau_sat tanh(H/h_sat) per point */
        if (t[i] > 0 && t[i] < 0.99 * tmax && h[i] > 0)
            hs[k++] = h[i] / atanh(t[i] / tmax);
    qsort(hs, k, sizeof *hs, cmp_double);
    c[0] = tmax;
    c[1] = k > 0 ? hs[k / 2] : 0.5 * hmax;
    free(hs);
    return RD_OK;
}

int rd_fit_yield_start(rd_yield_stress *y, const double *H, const double *tau, size_t n,
                       const bool *keep)
{
    assert(y && H && tau);
    if (n == 0)
        return RD_EINVAL;
    double *h = malloc(n * sizeof *h), *t = malloc(n * sizeof *t), c[6] = {0};
    if (!h || !t) {
        free(h);
        free(t);
        return RD_ENOMEM;
    }
    for (size_t i = 0; i < n; i++) {
        h[i] = H[i] / y->field_unit;
        t[i] = tau[i] / y->stress_unit;
    }
    int rc = RD_EINVAL;
    switch (y->law) {
    case RD_YIELD_RATIONAL: rc = rational_start(c, h, t, n); break;
    case RD_YIELD_POWER: rc = power_start(c, h, t, n); break;
    case RD_YIELD_SATURATING: rc = saturating_start(c, h, t, n); break;
    case RD_YIELD_ZERO: rc = RD_OK; break;
    }
    const char *const *names = rd_yield_param_names(y->law);
    for (size_t k = 0; rc == RD_OK && names[k]; k++)
        if (!keep || !keep[k])
            *rd_yield_param_ptr(y, names[k]) = c[k];
    free(h);
    free(t);
    return rc;
}

/* Straight line tau = b + a gdot through the upper half (by shear rate) of
 * level l; returns false when the level has fewer than two distinct rates. */
static bool level_line(const rd_fit_problem *prob, size_t l, double *a, double *b,
                       double *core_visc)
{
    const rd_fit_data *d = &prob->data;
    double gmin = INFINITY, gmax = 0, tmin = 0;
    for (size_t i = 0; i < d->m; i++)
        if (prob->level_of[i] == l) {
            gmax = fmax(gmax, d->gdot[i]);
            if (d->gdot[i] < gmin)
                gmin = d->gdot[i], tmin = d->tau[i];
        }
    /* the upper half on a log scale: rheometer sweeps are log-spaced */
    double gcut = sqrt(gmin * gmax), sx = 0, sy = 0, sxx = 0, sxy = 0;
    size_t k = 0;
    for (size_t i = 0; i < d->m; i++)
        if (prob->level_of[i] == l && d->gdot[i] >= gcut) {
            double x = d->gdot[i], y = d->tau[i];
            sx += x, sy += y, sxx += x * x, sxy += x * y;
            k++;
        }
    double det = (double)k * sxx - sx * sx;
    *core_visc = gmin > 0 ? tmin / gmin : NAN;
    if (k < 2 || !(det > 0))
        return false;
    *a = ((double)k * sxy - sx * sy) / det;
    *b = (sy - *a * sx) / (double)k;
    return true;
}

static void set_if_free(rd_fit_problem *prob, const char *name, double v)
{
    rd_fit_param *p = rd_fit_param_find(prob, name);
    if (p && !p->given)
        p->value = v;
}

/* Points of level l in the upper half of its shear rates (log scale:
 * rheometer sweeps are log-spaced), where the post-yield branch holds. */
static size_t upper_half(const rd_fit_problem *prob, size_t l, size_t *idx)
{
    const rd_fit_data *d = &prob->data;
    double gmin = INFINITY, gmax = 0;
    for (size_t i = 0; i < d->m; i++)
        if (prob->level_of[i] == l) {
            gmax = fmax(gmax, d->gdot[i]);
            gmin = fmin(gmin, d->gdot[i]);
        }
    double gcut = sqrt(gmin * gmax);
    size_t k = 0;
    for (size_t i = 0; i < d->m; i++)
        if (prob->level_of[i] == l && d->gdot[i] >= gcut)
            idx[k++] = i;
    return k;
}

/* Least-squares line y = b + a x through n points; false if degenerate. */
static bool line_fit(const double *x, const double *y, size_t n, double *a, double *b, double *ssr)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t k = 0; k < n; k++)
        sx += x[k], sy += y[k], sxx += x[k] * x[k], sxy += x[k] * y[k];
    double det = (double)n * sxx - sx * sx;
    if (n < 2 || !(det > 0))
        return false;
    *a = ((double)n * sxy - sx * sy) / det;
    *b = (sy - *a * sx) / (double)n;
    if (ssr) {
        *ssr = 0;
        for (size_t k = 0; k < n; k++)
            *ssr += (y[k] - *b - *a * x[k]) * (y[k] - *b - *a * x[k]);
    }
    return true;
}

/* Herschel-Bulkley start of one level, linearised: for tau_y on a grid of
 * 64 values in [0, 0.99 min tau) of the upper half, ln(tau - tau_y) = ln K +
 * n ln(gdot/gdot_ref) is a straight line; the tau_y of the smallest residual
 * wins. */
static bool hb_level_start(const rd_fit_problem *prob, const size_t *idx, size_t k, double *ty,
                           double *K, double *n)
{
    const rd_fit_data *d = &prob->data;
    double x[RD_FIT_START_PTS], y[RD_FIT_START_PTS], tmin = INFINITY, best = INFINITY;
    k = k < RD_FIT_START_PTS ? k : RD_FIT_START_PTS;
    for (size_t j = 0; j < k; j++)
        tmin = fmin(tmin, d->tau[idx[j]]);
    if (!(tmin > 0))
        return false;
    for (int gi = 0; gi < 64; gi++) {
        double t0 = 0.99 * tmin * gi / 64.0, a, b, ssr;
        for (size_t j = 0; j < k; j++) {
            x[j] = log(d->gdot[idx[j]] / prob->fluid.shear_rate_ref);
            y[j] = log(d->tau[idx[j]] - t0);
        }
        if (line_fit(x, y, k, &a, &b, &ssr) && ssr < best && a > 0)
            best = ssr, *ty = t0, *n = a, *K = exp(b);
    }
    return isfinite(best);
}

/* Casson start of one level: sqrt(tau) = sqrt(tau_y) + sqrt(eta) sqrt(gdot)
 * is a straight line in sqrt(gdot). */
static bool casson_level_start(const rd_fit_problem *prob, const size_t *idx, size_t k, double *ty,
                               double *eta)
{
    const rd_fit_data *d = &prob->data;
    double x[RD_FIT_START_PTS], y[RD_FIT_START_PTS], a, b;
    k = k < RD_FIT_START_PTS ? k : RD_FIT_START_PTS;
    for (size_t j = 0; j < k; j++) {
        x[j] = sqrt(d->gdot[idx[j]]);
        y[j] = sqrt(fmax(d->tau[idx[j]], 0.0));
    }
    if (!line_fit(x, y, k, &a, &b, NULL) || !(a > 0))
        return false;
    *eta = a * a;
    *ty = b > 0 ? b * b : 0.0;
    return true;
}

/* Start values of the constitutive parameters of one level. */
typedef struct level_start {
    double tau_y, eta, K, n, core_visc; /* core_visc: lowest-rate tau/gdot */
    bool ok;
} level_start;

static void level_estimate(const rd_fit_problem *prob, size_t l, size_t *idx, level_start *o)
{
    double a = NAN, b = NAN;
    o->ok = level_line(prob, l, &a, &b, &o->core_visc);
    o->eta = a, o->tau_y = b, o->K = NAN, o->n = 1.0;
    size_t k = upper_half(prob, l, idx);
    if (prob->fluid.law == RD_CONST_HB)
        o->ok = hb_level_start(prob, idx, k, &o->tau_y, &o->K, &o->n);
    else if (prob->fluid.law == RD_CONST_CASSON)
        o->ok = casson_level_start(prob, idx, k, &o->tau_y, &o->eta);
}

/* Per-level estimates -> eta (median), tau_y, K, n per level, alpha. */
static int flow_lines(rd_fit_problem *prob, double *eta, double *alpha, double *tau_y, double *K,
                      double *n)
{
    size_t L = prob->nlevels, ns = 0, nc = 0;
    double *slopes = malloc(2 * L * sizeof *slopes), *cores = slopes + L, tmax = 0;
    size_t *idx = malloc(prob->data.m * sizeof *idx);
    if (!slopes || !idx) {
        free(slopes);
        free(idx);
        return RD_ENOMEM;
    }
    for (size_t i = 0; i < prob->data.m; i++)
        tmax = fmax(tmax, fabs(prob->data.tau[i]));
    bool hb = prob->fluid.law == RD_CONST_HB;
    for (size_t l = 0; l < L; l++) {
        level_start o;
        level_estimate(prob, l, idx, &o);
        double slope = hb ? o.K / prob->fluid.shear_rate_ref : o.eta;
        if (o.ok && slope > 0)
            slopes[ns++] = slope;
        /* a yield stress can only be positive; 1e-3 of the data scale keeps
         * the log-space start finite for a level without one */
        tau_y[l] = o.ok && o.tau_y > 1e-3 * tmax ? o.tau_y : 1e-3 * tmax;
        K[l] = o.ok && hb ? o.K : NAN;
        n[l] = o.ok && hb ? o.n : 1.0;
        if (isfinite(o.core_visc) && o.core_visc > 0 && (!hb || o.ok))
            cores[nc++] = hb ? o.core_visc / slope : o.core_visc;
    }
    free(idx);
    if (ns == 0) {
        free(slopes);
        return RD_EINVAL;
    }
    qsort(slopes, ns, sizeof *slopes, cmp_double);
    *eta = slopes[ns / 2];
    for (size_t l = 0; l < L; l++) /* a level without an estimate: the median */
        if (hb && !isfinite(K[l]))
            K[l] = *eta * prob->fluid.shear_rate_ref;
    qsort(cores, nc, sizeof *cores, cmp_double);
    /* alpha from the steepest low-shear slope; at least 2 (core stiffer) */
    *alpha = nc > 0 ? fmax(2.0, hb ? cores[nc - 1] : cores[nc - 1] / *eta) : 100.0;
    free(slopes);
    return RD_OK;
}

static void level_name(char *nm, const char *base, size_t l)
{
    snprintf(nm, RD_FIT_NAME_LEN, "%s_%zu", base, l + 1);
}

/* The per-level fit that gives a joint fit its start values. */
static int joint_start(rd_fit_problem *prob, double *eta, double *alpha, double *tau_y, double *K,
                       double *n)
{
    rd_fit_problem sub;
    int rc = rd_fit_init(&sub, RD_FIT_LEVELS, RD_YIELD_ZERO, prob->fluid.law, &prob->data);
    if (rc != RD_OK)
        return rc;
    sub.fluid.shear_rate_ref = prob->fluid.shear_rate_ref;
    rc = rd_fit_start_values(&sub);
    rd_fit_result res;
    memset(&res, 0, sizeof res);
    if (rc == RD_OK)
        rc = rd_fit_run(&sub, &res);
    if (rc == RD_OK) {
        rd_fit_param *pv = rd_fit_param_find(&sub, "viscosity");
        rd_fit_param *pa = rd_fit_param_find(&sub, "core_viscosity_ratio");
        *eta = pv ? pv->value : *eta;
        *alpha = pa ? pa->value : RD_BINGHAM_RATIO;
        for (size_t l = 0; l < sub.nlevels; l++) {
            char nm[RD_FIT_NAME_LEN];
            level_name(nm, "tau_y", l);
            tau_y[l] = rd_fit_param_find(&sub, nm)->value;
            if (prob->fluid.law != RD_CONST_HB)
                continue;
            level_name(nm, "K", l);
            K[l] = rd_fit_param_find(&sub, nm)->value;
            level_name(nm, "n", l);
            n[l] = rd_fit_param_find(&sub, nm)->value;
        }
    }
    rd_fit_result_free(&res);
    rd_fit_free(&sub);
    return rc;
}

/* Start of a field law c0 + ... through per-level values v_l at H_l:
 * constant: the mean; power: c0 = the lowest level's value, then a log-log
 * line through the other levels' excess; saturating: c0 as for power, c1 the
 * largest excess, c2 the median of h/atanh(excess/c1). */
static void field_law_start(rd_field_law *fl, const double *H, const double *v, size_t L)
{
    double h[RD_FIT_MAX_PARAMS], x[RD_FIT_MAX_PARAMS], y[RD_FIT_MAX_PARAMS], mean = 0;
    size_t k = 0;
    for (size_t l = 0; l < L; l++)
        mean += v[l] / (double)L, h[l] = H[l] / 1000.0;
    fl->c[0] = fl->law == RD_FLAW_CONSTANT ? mean : v[0];
    double dmax = 0, sgn = 0;
    for (size_t l = 1; l < L; l++)
        if (fabs(v[l] - v[0]) > fabs(dmax))
            dmax = v[l] - v[0];
    sgn = dmax >= 0 ? 1.0 : -1.0;
    if (fl->law == RD_FLAW_POWER) {
        for (size_t l = 1; l < L; l++)
            if (h[l] > 0 && sgn * (v[l] - v[0]) > 0)
                x[k] = log(h[l]), y[k] = log(sgn * (v[l] - v[0])), k++;
        double a, b;
        if (line_fit(x, y, k, &a, &b, NULL) && a > 0)
            fl->c[1] = sgn * exp(b), fl->c[2] = a;
        else
            fl->c[1] = h[L - 1] > 0 ? dmax / h[L - 1] : 0.0, fl->c[2] = 1.0;
    } else if (fl->law == RD_FLAW_SATURATING) {
        fl->c[1] = dmax != 0 ? 1.05 * dmax : 1e-3 * fabs(v[0]) + 1e-12;
        for (size_t l = 1; l < L; l++) {
            double r = (v[l] - v[0]) / fl->c[1];
            if (h[l] > 0 && r > 0 && r < 0.99)
                x[k++] = h[l] / atanh(r);
        }
        qsort(x, k, sizeof *x, cmp_double);
        fl->c[2] = k > 0 ? x[k / 2] : 0.5 * fmax(h[L - 1], 1.0);
    }
}

static void set_field_law(rd_fit_problem *prob, char q, rd_field_law *fl, const double *v)
{
    field_law_start(fl, prob->level_H, v, prob->nlevels);
    const char *const *names = rd_fit_field_law_names(q, fl->law);
    for (size_t k = 0; names[k]; k++)
        set_if_free(prob, names[k], fl->c[k]);
}

static int flow_start(rd_fit_problem *prob)
{
    size_t L = prob->nlevels;
    double eta, alpha, *tau_y = malloc(3 * L * sizeof *tau_y), *K = tau_y + L, *n = K + L;
    if (!tau_y)
        return RD_ENOMEM;
    int rc = flow_lines(prob, &eta, &alpha, tau_y, K, n);
    if (rc == RD_OK && prob->kind == RD_FIT_JOINT &&
        joint_start(prob, &eta, &alpha, tau_y, K, n) != RD_OK)
        rc = flow_lines(prob, &eta, &alpha, tau_y, K, n); /* keep the line estimates */
    if (rc == RD_OK) {
        set_if_free(prob, "viscosity", eta);
        set_if_free(prob, "core_viscosity_ratio", alpha);
        for (size_t l = 0; l < L; l++) {
            char nm[RD_FIT_NAME_LEN];
            level_name(nm, "tau_y", l);
            set_if_free(prob, nm, tau_y[l]);
            level_name(nm, "K", l);
            set_if_free(prob, nm, K[l]);
            level_name(nm, "n", l);
            set_if_free(prob, nm, n[l]);
        }
    }
    if (rc == RD_OK && prob->kind == RD_FIT_JOINT && prob->fluid.law == RD_CONST_HB) {
        set_field_law(prob, 'K', &prob->fluid.consistency, K);
        set_field_law(prob, 'n', &prob->fluid.flow_index, n);
    }
    if (rc == RD_OK && prob->kind == RD_FIT_JOINT) {
        bool keep[8] = {false};
        const char *const *names = rd_yield_param_names(prob->fluid.yield.law);
        for (size_t k = 0; names[k] && k < 8; k++)
            keep[k] = rd_fit_param_find(prob, names[k])->given;
        rc = rd_fit_yield_start(&prob->fluid.yield, prob->level_H, tau_y, L, keep);
        for (size_t k = 0; rc == RD_OK && names[k]; k++)
            set_if_free(prob, names[k], *rd_yield_param_ptr(&prob->fluid.yield, names[k]));
    }
    free(tau_y);
    return rc;
}

/* Move start values into their bounds: 1e-3 of the width inside. */
static void clamp_starts(rd_fit_problem *prob)
{
    for (size_t j = 0; j < prob->np; j++) {
        rd_fit_param *p = &prob->p[j];
        if (!p->bounded || p->given)
            continue;
        double eps = 1e-3 * (p->hi - p->lo);
        if (!(p->value >= p->lo + eps))
            p->value = p->lo + eps;
        if (!(p->value <= p->hi - eps))
            p->value = p->hi - eps;
    }
}

int rd_fit_start_values(rd_fit_problem *prob)
{
    rd_fit_apply(prob); /* given values into the fluid */
    int rc;
    if (prob->kind == RD_FIT_YIELD) {
        bool keep[8] = {false};
        const char *const *names = rd_yield_param_names(prob->fluid.yield.law);
        for (size_t k = 0; names[k] && k < 8; k++)
            keep[k] = prob->p[k].given;
        rc = rd_fit_yield_start(&prob->fluid.yield, prob->data.H, prob->data.tau, prob->data.m,
                                keep);
        for (size_t k = 0; rc == RD_OK && names[k]; k++)
            prob->p[k].value = *rd_yield_param_ptr(&prob->fluid.yield, names[k]);
    } else {
        rc = flow_start(prob);
    }
    clamp_starts(prob);
    rd_fit_apply(prob);
    return rc;
}
