/* fit.c - fit problem setup, model, residuals and analytic Jacobian (fit.h).
 *
 * Start values are in fit_start.c, the Ceres wrapper in fit_ceres.c. Models: yield laws
 * physics-spec §2.9, the bilinear and Bingham laws physics-spec §2.2 (rd_fluid_shear_stress). */
#include "solvers/fit.h"

#include <assert.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "base/rd_status.h"
#include "base/rd_string.h"

/* Coefficient units of the yield laws as the fluid file writes them. */
static const char *yield_unit(rd_yield_law law, size_t k)
{
    static const char *rat[] = {"kPa/(kA/m)",   "kPa",  "kPa*kA/m",
                                "kPa*(kA/m)^2", "kA/m", "(kA/m)^2"};
    static const char *pow_[] = {"kPa/(kA/m)^n", "-"};
    static const char *sat[] = {"kPa", "kA/m"};
    switch (law) {
    case RD_YIELD_RATIONAL: return k < 6 ? rat[k] : "-";
    case RD_YIELD_POWER: return k < 2 ? pow_[k] : "-";
    case RD_YIELD_SATURATING: return k < 2 ? sat[k] : "-";
    case RD_YIELD_ZERO: return "-";
    }
    return "-";
}

static rd_fit_param *add_param(rd_fit_problem *prob, const char *name, const char *unit,
                               bool positive)
{
    assert(prob->np < RD_FIT_MAX_PARAMS);
    rd_fit_param *p = &prob->p[prob->np++];
    memset(p, 0, sizeof *p);
    snprintf(p->name, sizeof p->name, "%s", name);
    snprintf(p->unit, sizeof p->unit, "%s", unit);
    p->value = NAN;
    p->positive = positive;
    p->stderr_ = NAN;
    return p;
}

/* Distinct field values (relative tolerance 1e-9 of the largest: values
 * read from one column are either equal or differ in a printed digit). */
static int find_levels(rd_fit_problem *prob)
{
    const rd_fit_data *d = &prob->data;
    double *sorted = malloc(d->m * sizeof *sorted);
    prob->level_of = malloc(d->m * sizeof *prob->level_of);
    if (!sorted || !prob->level_of) {
        free(sorted);
        return RD_ENOMEM;
    }
    double hmax = 0;
    for (size_t i = 0; i < d->m; i++) {
        sorted[i] = d->H[i];
        hmax = fmax(hmax, fabs(d->H[i]));
    }
    double tol = 1e-9 * hmax;
    size_t n = 0;
    for (size_t i = 0; i < d->m; i++) { /* insertion into a sorted unique list */
        size_t k = 0;
        while (k < n && sorted[k] < d->H[i] - tol)
            k++;
        if (k < n && fabs(sorted[k] - d->H[i]) <= tol)
            continue;
        memmove(sorted + k + 1, sorted + k, (n - k) * sizeof *sorted);
        sorted[k] = d->H[i];
        n++;
    }
    for (size_t i = 0; i < d->m; i++)
        for (size_t k = 0; k < n; k++)
            if (fabs(sorted[k] - d->H[i]) <= tol)
                prob->level_of[i] = k;
    prob->level_H = sorted;
    prob->nlevels = n;
    return RD_OK;
}

const char *const *rd_fit_field_law_names(char q, rd_field_law_kind law)
{
    static const char *const names[2][3][4] = {
        {{"K0", NULL}, {"K0", "Kk", "Ke", NULL}, {"K0", "Ks", "Kh", NULL}},
        {{"n0", NULL}, {"n0", "nk", "ne", NULL}, {"n0", "ns", "nh", NULL}}};
    int law_i = law == RD_FLAW_POWER ? 1 : law == RD_FLAW_SATURATING ? 2 : 0;
    return names[q == 'n'][law_i];
}

/* The coefficients of a field law: c0 in the quantity's unit (positive),
 * the power law's c1 [unit/(kA/m)^c2] free and c2 > 0, the saturating law's
 * c1 [unit] free and c2 [kA/m] > 0. */
static void add_field_law(rd_fit_problem *prob, char q, rd_field_law_kind law)
{
    const char *u = q == 'K' ? "Pa" : "-";
    const char *const *names = rd_fit_field_law_names(q, law);
    add_param(prob, names[0], u, true);
    if (law == RD_FLAW_POWER) {
        add_param(prob, names[1], q == 'K' ? "Pa/(kA/m)^e" : "1/(kA/m)^e", false);
        add_param(prob, names[2], "-", true);
    } else if (law == RD_FLAW_SATURATING) {
        add_param(prob, names[1], u, false);
        add_param(prob, names[2], "kA/m", true);
    }
}

static bool uses_viscosity(rd_constitutive cl)
{
    return cl != RD_CONST_HB;
}

static bool uses_core(rd_constitutive cl)
{
    return cl == RD_CONST_BILINEAR || cl == RD_CONST_HB || cl == RD_CONST_CASSON;
}

/* Per-level parameters NAME_1..NAME_L; RD_EINVAL when they do not fit. */
static int add_level_params(rd_fit_problem *prob, const char *name, const char *unit)
{
    for (size_t l = 0; l < prob->nlevels; l++) {
        if (prob->np >= RD_FIT_MAX_PARAMS)
            return RD_EINVAL;
        char nm[RD_FIT_NAME_LEN];
        snprintf(nm, sizeof nm, "%s_%zu", name, l + 1);
        add_param(prob, nm, unit, true);
    }
    return RD_OK;
}

static void fluid_defaults(rd_fit_problem *prob, rd_fit_kind kind, rd_yield_law yl,
                           rd_constitutive cl, rd_field_law_kind klaw, rd_field_law_kind nlaw)
{
    prob->fluid.law = kind == RD_FIT_YIELD ? RD_CONST_BILINEAR : cl;
    prob->fluid.viscosity = 0.3;
    prob->fluid.core_ratio = cl == RD_CONST_BINGHAM ? RD_BINGHAM_RATIO : 500;
    prob->fluid.shear_rate_ref = 1.0;
    prob->fluid.consistency.law = kind == RD_FIT_JOINT ? klaw : RD_FLAW_CONSTANT;
    prob->fluid.flow_index.law = kind == RD_FIT_JOINT ? nlaw : RD_FLAW_CONSTANT;
    prob->fluid.consistency.field_unit = prob->fluid.flow_index.field_unit = 1000.0;
    prob->fluid.consistency.c[0] = 0.3;
    prob->fluid.flow_index.c[0] = 1.0;
    rd_yield_stress *y = &prob->fluid.yield;
    y->law = kind == RD_FIT_LEVELS ? RD_YIELD_ZERO : yl;
    y->field_unit = 1000.0; /* kA/m and kPa: the fluid file's units */
    y->stress_unit = 1000.0;
    y->clip = false; /* a smooth model while fitting; the file gets clip: true */
}

/* The constitutive parameters of a flow fit, in the order fit.h states. */
static int add_flow_params(rd_fit_problem *prob, rd_fit_kind kind, rd_constitutive cl,
                           rd_field_law_kind klaw, rd_field_law_kind nlaw)
{
    int rc = RD_OK;
    if (kind == RD_FIT_JOINT && cl == RD_CONST_HB) {
        prob->i_K = prob->np;
        add_field_law(prob, 'K', klaw);
        prob->i_n = prob->np;
        add_field_law(prob, 'n', nlaw);
    }
    if (uses_viscosity(cl)) {
        prob->i_visc = prob->np;
        add_param(prob, "viscosity", "Pa*s", true);
    }
    if (uses_core(cl)) {
        prob->i_alpha = prob->np;
        add_param(prob, "core_viscosity_ratio", "-", true)->tr = RD_PT_LOG1;
    }
    if (kind == RD_FIT_LEVELS) {
        prob->i_tau_y = prob->np;
        rc = add_level_params(prob, "tau_y", "Pa");
        if (rc == RD_OK && cl == RD_CONST_HB) {
            prob->i_K = prob->np;
            rc = add_level_params(prob, "K", "Pa");
            prob->i_n = prob->np;
            if (rc == RD_OK)
                rc = add_level_params(prob, "n", "-");
        }
    }
    return rc;
}

int rd_fit_init_laws(rd_fit_problem *prob, rd_fit_kind kind, rd_yield_law yl, rd_constitutive cl,
                     rd_field_law_kind klaw, rd_field_law_kind nlaw, const rd_fit_data *data)
{
    assert(prob && data);
    memset(prob, 0, sizeof *prob);
    if (data->m == 0 || !data->H || !data->tau || (kind != RD_FIT_YIELD && !data->gdot))
        return RD_EINVAL;
    if (kind != RD_FIT_YIELD && cl == RD_CONST_NEWTONIAN)
        return RD_EINVAL;
    prob->kind = kind;
    prob->data = *data;
    prob->max_restarts = 4;
    fluid_defaults(prob, kind, yl, cl, klaw, nlaw);
    if (kind != RD_FIT_LEVELS) {
        const char *const *names = rd_yield_param_names(prob->fluid.yield.law);
        for (size_t k = 0; names[k]; k++) {
            bool pos = strcmp(names[k], "k") == 0 || strcmp(names[k], "tau_sat") == 0 ||
                       strcmp(names[k], "h_sat") == 0;
            add_param(prob, names[k], yield_unit(prob->fluid.yield.law, k), pos);
        }
    }
    prob->i_visc = prob->i_alpha = prob->i_tau_y = prob->i_K = prob->i_n = RD_FIT_MAX_PARAMS;
    int rc = kind == RD_FIT_YIELD ? RD_OK : find_levels(prob);
    if (rc == RD_OK && kind != RD_FIT_YIELD)
        rc = add_flow_params(prob, kind, cl, klaw, nlaw);
    if (rc != RD_OK) {
        rd_fit_free(prob);
        return rc;
    }
    return RD_OK;
}

int rd_fit_init(rd_fit_problem *prob, rd_fit_kind kind, rd_yield_law yl, rd_constitutive cl,
                const rd_fit_data *data)
{
    return rd_fit_init_laws(prob, kind, yl, cl, RD_FLAW_CONSTANT, RD_FLAW_CONSTANT, data);
}

void rd_fit_free(rd_fit_problem *prob)
{
    if (!prob)
        return;
    free(prob->level_H);
    free(prob->level_of);
    free(prob->errmsg);
    prob->errmsg = NULL;
    prob->level_H = NULL;
    prob->level_of = NULL;
    prob->nlevels = 0;
}

rd_fit_param *rd_fit_param_find(rd_fit_problem *prob, const char *name)
{
    for (size_t j = 0; j < prob->np; j++)
        if (strcmp(prob->p[j].name, name) == 0)
            return &prob->p[j];
    return NULL;
}

void rd_fit_apply(rd_fit_problem *prob)
{
    rd_mr_fluid *f = &prob->fluid;
    for (size_t j = 0; j < prob->np; j++) {
        const rd_fit_param *p = &prob->p[j];
        double *slot = rd_yield_param_ptr(&f->yield, p->name);
        if (slot)
            *slot = p->value;
        else if (strcmp(p->name, "viscosity") == 0)
            f->viscosity = p->value;
        else if (strcmp(p->name, "core_viscosity_ratio") == 0)
            f->core_ratio = p->value;
    }
    if (prob->kind == RD_FIT_JOINT && f->law == RD_CONST_HB) {
        size_t nk = rd_field_law_ncoef(f->consistency.law),
               nn = rd_field_law_ncoef(f->flow_index.law);
        for (size_t k = 0; k < nk; k++)
            f->consistency.c[k] = prob->p[prob->i_K + k].value;
        for (size_t k = 0; k < nn; k++)
            f->flow_index.c[k] = prob->p[prob->i_n + k].value;
    }
}

/* Number of yield-law parameters (they come first in p). */
static size_t n_yield(const rd_fit_problem *prob)
{
    if (prob->kind == RD_FIT_LEVELS)
        return 0;
    size_t n = 0;
    const char *const *names = rd_yield_param_names(prob->fluid.yield.law);
    while (names[n])
        n++;
    return n;
}

/* One local constitutive value and its derivatives d value/d p[idx[k]]. */
typedef struct dep {
    double v;
    size_t n, idx[8];
    double d[8];
} dep;

static void dep_one(dep *q, const rd_fit_problem *prob, size_t j)
{
    q->n = 0;
    if (j < prob->np) {
        q->v = prob->p[j].value;
        q->n = 1, q->idx[0] = j, q->d[0] = 1.0;
    }
}

/* A field law's value at the level and its coefficient derivatives. */
static void dep_law(dep *q, const rd_field_law *l, double H, size_t first)
{
    double g[3];
    q->v = rd_field_law_eval(l, H);
    q->n = rd_field_law_grad(l, H, g);
    for (size_t k = 0; k < q->n; k++)
        q->idx[k] = first + k, q->d[k] = g[k];
}

/* The five local parameters of the level of a flow point (rd_flow_params
 * order: tau_y, K, n, eta, alpha). */
static void level_deps(const rd_fit_problem *prob, size_t l, dep q[RD_FLOW_NGRAD])
{
    const rd_mr_fluid *f = &prob->fluid;
    double Hl = prob->level_H[l];
    for (int k = 0; k < RD_FLOW_NGRAD; k++)
        q[k].n = 0, q[k].v = 0.0;
    q[2].v = 1.0;
    q[3].v = f->viscosity;
    q[4].v = f->core_ratio;
    if (prob->kind == RD_FIT_JOINT) {
        double gy[8];
        q[0].v = rd_yield_stress_eval(&f->yield, Hl);
        q[0].n = rd_yield_param_grad(&f->yield, Hl, gy);
        for (size_t k = 0; k < q[0].n; k++)
            q[0].idx[k] = k, q[0].d[k] = gy[k] * 1.0;
        if (f->law == RD_CONST_HB) {
            dep_law(&q[1], &f->consistency, Hl, prob->i_K);
            dep_law(&q[2], &f->flow_index, Hl, prob->i_n);
        }
    } else {
        dep_one(&q[0], prob, prob->i_tau_y + l);
        if (f->law == RD_CONST_HB) {
            dep_one(&q[1], prob, prob->i_K + l);
            dep_one(&q[2], prob, prob->i_n + l);
        }
    }
    dep_one(&q[3], prob, prob->i_visc);
    if (prob->i_visc >= prob->np)
        q[3].v = f->viscosity;
    dep_one(&q[4], prob, prob->i_alpha);
    if (prob->i_alpha >= prob->np)
        q[4].v = f->core_ratio;
}

double rd_fit_point(rd_fit_problem *prob, size_t i, double *g)
{
    const rd_fit_data *d = &prob->data;
    const rd_mr_fluid *f = &prob->fluid;
    size_t ny = n_yield(prob);
    double gy[8] = {0};
    if (g)
        memset(g, 0, prob->np * sizeof *g);
    if (prob->kind == RD_FIT_YIELD) {
        if (g) {
            rd_yield_param_grad(&f->yield, d->H[i], gy);
            memcpy(g, gy, ny * sizeof *g);
        }
        return rd_yield_stress_eval(&f->yield, d->H[i]);
    }
    dep q[RD_FLOW_NGRAD];
    level_deps(prob, prob->level_of[i], q);
    rd_flow_params fp = {q[0].v, q[1].v, q[2].v, q[3].v, q[4].v, f->shear_rate_ref};
    double g5[RD_FLOW_NGRAD];
    double tau = rd_flow_stress(f->law, &fp, d->gdot[i], g ? g5 : NULL);
    for (int k = 0; g && k < RD_FLOW_NGRAD; k++)
        for (size_t j = 0; j < q[k].n; j++)
            if (q[k].d[j] != 0.0 && g5[k] != 0.0) /* 0 * inf (Casson at tau_y = 0) is 0 */
                g[q[k].idx[j]] += g5[k] * q[k].d[j];
    return tau;
}

double rd_fit_eval(const rd_fit_problem *prob, size_t level, double H, double gdot)
{
    const rd_mr_fluid *f = &prob->fluid;
    if (prob->kind == RD_FIT_YIELD)
        return rd_yield_stress_eval(&f->yield, H);
    assert(level < prob->nlevels);
    dep q[RD_FLOW_NGRAD];
    level_deps(prob, level, q);
    rd_flow_params fp = {q[0].v, q[1].v, q[2].v, q[3].v, q[4].v, f->shear_rate_ref};
    return rd_flow_stress(f->law, &fp, gdot, NULL);
}

double rd_fit_model(rd_fit_problem *prob, size_t i)
{
    assert(i < prob->data.m);
    rd_fit_apply(prob);
    return rd_fit_point(prob, i, NULL);
}

/* set_err - replace prob's message by the formatted text (NULL when even
 * that allocation fails: the caller still has the status code). */
static void set_err(rd_fit_problem *prob, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void set_err(rd_fit_problem *prob, const char *fmt, ...)
{
    free(prob->errmsg);
    va_list ap;
    va_start(ap, fmt);
    prob->errmsg = rd_vasprintf(fmt, ap);
    va_end(ap);
}

const char *rd_fit_errmsg(const rd_fit_problem *prob)
{
    return prob->errmsg ? prob->errmsg : "";
}

int rd_fit_prepare(rd_fit_problem *prob)
{
    free(prob->errmsg);
    prob->errmsg = NULL;
    prob->nfree = 0;
    for (size_t j = 0; j < prob->np; j++) {
        rd_fit_param *p = &prob->p[j];
        if (!isfinite(p->value)) {
            set_err(prob, "parameter '%s' has no finite start value", p->name);
            return RD_EINVAL;
        }
        if (p->bounded && !(p->lo <= p->value && p->value <= p->hi)) {
            set_err(prob, "parameter '%s' = %g lies outside its bounds [%g, %g]", p->name, p->value,
                    p->lo, p->hi);
            return RD_EINVAL;
        }
        if (p->bounded)
            p->tr = RD_PT_TANH;
        else if (strcmp(p->name, "core_viscosity_ratio") == 0)
            p->tr = RD_PT_LOG1;
        else
            p->tr = p->positive ? RD_PT_LOG : RD_PT_FREE;
        if ((p->tr == RD_PT_LOG && p->value <= 0) || (p->tr == RD_PT_LOG1 && p->value <= 1)) {
            set_err(prob, "parameter '%s' must be %s, start value %g", p->name,
                    p->tr == RD_PT_LOG ? "> 0" : "> 1", p->value);
            return RD_EINVAL;
        }
        if (!p->fixed)
            prob->free_idx[prob->nfree++] = j;
    }
    if (prob->nfree == 0) {
        set_err(prob, "every parameter is fixed: nothing to fit");
        return RD_EINVAL;
    }
    if (prob->data.m < prob->nfree) {
        set_err(prob, "%zu data points for %zu free parameters: too few points", prob->data.m,
                prob->nfree);
        return RD_EINVAL;
    }
    double s = 0;
    for (size_t i = 0; i < prob->data.m; i++)
        s = fmax(s, fabs(prob->data.tau[i]));
    prob->scale = s > 0 ? s : 1.0;
    return RD_OK;
}

/* Keep a bounded start strictly inside (lo, hi) so that atanh is finite: a
 * start on a bound is moved in by 1e-9 of the width, below any tolerance. */
static double to_u(const rd_fit_param *p)
{
    switch (p->tr) {
    case RD_PT_FREE: return p->value;
    case RD_PT_LOG: return log(p->value);
    case RD_PT_LOG1: return log(p->value - 1.0);
    case RD_PT_TANH: {
        double t = 2.0 * (p->value - p->lo) / (p->hi - p->lo) - 1.0;
        t = fmin(fmax(t, -1.0 + 1e-9), 1.0 - 1e-9);
        return atanh(t);
    }
    }
    return p->value;
}

void rd_fit_to_internal(const rd_fit_problem *prob, double *u)
{
    for (size_t k = 0; k < prob->nfree; k++)
        u[k] = to_u(&prob->p[prob->free_idx[k]]);
}

void rd_fit_from_internal(rd_fit_problem *prob, const double *u, double *dxdu)
{
    for (size_t k = 0; k < prob->nfree; k++) {
        rd_fit_param *p = &prob->p[prob->free_idx[k]];
        double x, dx;
        switch (p->tr) {
        case RD_PT_LOG: x = dx = exp(u[k]); break;
        case RD_PT_LOG1:
            dx = exp(u[k]);
            x = 1.0 + dx;
            break;
        case RD_PT_TANH: {
            double t = tanh(u[k]);
            x = p->lo + 0.5 * (p->hi - p->lo) * (1.0 + t);
            x = fmin(fmax(x, p->lo), p->hi); /* bounds hold exactly despite rounding */
            dx = 0.5 * (p->hi - p->lo) * (1.0 - t * t);
            break;
        }
        case RD_PT_FREE:
        default:
            x = u[k];
            dx = 1.0;
            break;
        }
        p->value = x;
        if (dxdu)
            dxdu[k] = dx;
    }
}

/* Values a log-space parameter reaches by under/overflow make no model. */
static bool fluid_usable(const rd_fit_problem *prob, const rd_mr_fluid *f)
{
    if (prob->kind == RD_FIT_YIELD)
        return f->viscosity > 0;
    if (prob->i_visc < prob->np && !(f->viscosity > 0))
        return false;
    return prob->i_alpha >= prob->np || f->core_ratio > 1.0;
}

int rd_fit_residuals(rd_fit_problem *prob, const double *u, double *r, double *J)
{
    double dxdu[RD_FIT_MAX_PARAMS], g[RD_FIT_MAX_PARAMS];
    rd_fit_from_internal(prob, u, dxdu);
    rd_fit_apply(prob);
    const rd_mr_fluid *f = &prob->fluid;
    if (!fluid_usable(prob, f))
        return RD_ERANGE; /* exp under/overflow of a log-space parameter */
    const rd_fit_data *d = &prob->data;
    for (size_t i = 0; i < d->m; i++) {
        double sw = sqrt(d->w ? d->w[i] : 1.0) / prob->scale;
        double mod = rd_fit_point(prob, i, J ? g : NULL);
        r[i] = sw * (mod - d->tau[i]);
        if (!isfinite(r[i]))
            return RD_ERANGE;
        if (J)
            for (size_t k = 0; k < prob->nfree; k++)
                J[i * prob->nfree + k] = sw * g[prob->free_idx[k]] * dxdu[k];
    }
    return RD_OK;
}

/* Residual i alone, for the Ceres callback (one block per point). */
static int eval_point(void *ctx, size_t i, const double *u, double *r, double *jrow)
{
    rd_fit_problem *prob = ctx;
    double dxdu[RD_FIT_MAX_PARAMS], g[RD_FIT_MAX_PARAMS];
    rd_fit_from_internal(prob, u, dxdu);
    rd_fit_apply(prob);
    const rd_mr_fluid *f = &prob->fluid;
    if (!fluid_usable(prob, f))
        return RD_ERANGE;
    const rd_fit_data *d = &prob->data;
    double sw = sqrt(d->w ? d->w[i] : 1.0) / prob->scale;
    double mod = rd_fit_point(prob, i, jrow ? g : NULL);
    *r = sw * (mod - d->tau[i]);
    if (jrow)
        for (size_t k = 0; k < prob->nfree; k++)
            jrow[k] = sw * g[prob->free_idx[k]] * dxdu[k];
    return isfinite(*r) ? RD_OK : RD_ERANGE;
}

/* Append text to the growing log. */
static int log_append(char **log, const char *text)
{
    size_t a = *log ? strlen(*log) : 0, b = strlen(text);
    char *n = realloc(*log, a + b + 1);
    if (!n)
        return RD_ENOMEM;
    memcpy(n + a, text, b + 1);
    *log = n;
    return RD_OK;
}

static bool hit_cap(const rd_ceres_report *rep)
{
    return strcmp(rep->termination, "NO_CONVERGENCE") == 0 &&
           (rep->iterations >= 100 || strstr(rep->reason, "iterations") != NULL);
}

/* Ceres runs, restarting from the last point when the cap was hit. */
static int solve(rd_fit_problem *prob, double *u, rd_fit_result *res)
{
    rd_lsq lsq = {prob->data.m, prob->nfree, eval_point,
                  prob,         prob->loss,  prob->loss_scale / prob->scale};
    for (int run = 0;; run++) {
        rd_ceres_report rep;
        char *log = NULL;
        int rc = rd_ceres_solve(&lsq, u, &rep, &log);
        if (log) {
            char head[64];
            snprintf(head, sizeof head, "=== ceres_solve run %d ===\n", run + 1);
            if (log_append(&res->log, head) != RD_OK || log_append(&res->log, log) != RD_OK)
                rc = RD_ENOMEM;
            free(log);
        }
        if (rc != RD_OK)
            return rc;
        snprintf(res->termination, sizeof res->termination, "%s", rep.termination);
        snprintf(res->reason, sizeof res->reason, "%s", rep.reason);
        res->iterations += rep.iterations > 0 ? rep.iterations : 0;
        res->restarts = run;
        if (!hit_cap(&rep) || run >= prob->max_restarts)
            break;
        /* a restart that no longer lowers the cost is pointless */
        if (run > 0 && fabs(rep.initial_cost - rep.final_cost) <= 1e-12 * rep.final_cost)
            break;
    }
    return strcmp(res->termination, "FAILURE") == 0 ? RD_ESOLVER : RD_OK;
}

/* Sum of squared scaled residuals at u (NAN when the model fails there). */
static double sumsq_at(rd_fit_problem *prob, const double *u, double *r)
{
    if (rd_fit_residuals(prob, u, r, NULL) != RD_OK)
        return NAN;
    double c = 0;
    for (size_t i = 0; i < prob->data.m; i++)
        c += r[i] * r[i];
    return c;
}

/* The Gauss-Newton step b (n values) at u from J (m x n); RD_OK or not. */
static int gn_step(rd_fit_problem *prob, const double *r, const double *J, double *Jc, double *b)
{
    size_t m = prob->data.m, n = prob->nfree;
    for (size_t i = 0; i < m; i++) {
        b[i] = -r[i];
        for (size_t k = 0; k < n; k++)
            Jc[k * m + i] = J[i * n + k];
    }
    double sv[RD_FIT_MAX_PARAMS];
    lapack_int rank;
    /* rcond 1e-10: drop near-null directions instead of stepping along them */
    return LAPACKE_dgelss(LAPACK_COL_MAJOR, (lapack_int)m, (lapack_int)n, 1, Jc, (lapack_int)m, b,
                          (lapack_int)m, sv, 1e-10, &rank) == 0
               ? RD_OK
               : RD_ESOLVER;
}

/* Gauss-Newton polish after Ceres (plain least squares only): Ceres stops on
 * its relative function tolerance (1e-6), which on exact or nearly exact data
 * leaves the parameters ~1e-8 off; Gauss-Newton steps converge quadratically
 * from there. A step is halved (up to 30 times) until it lowers the cost:
 * where the bi-viscous laws switch branch the model is only piecewise smooth
 * and a full step can overshoot. At most 20 steps. */
static int gn_polish(rd_fit_problem *prob, double *u)
{
    size_t m = prob->data.m, n = prob->nfree;
    double *r = malloc(m * sizeof *r), *J = malloc(m * n * sizeof *J), *b = malloc(m * sizeof *b);
    double *Jc = malloc(m * n * sizeof *Jc);
    int rc = (r && J && b && Jc) ? RD_OK : RD_ENOMEM;
    for (int it = 0; rc == RD_OK && it < 20; it++) {
        if (rd_fit_residuals(prob, u, r, J) != RD_OK)
            break;
        double c0 = 0, ut[RD_FIT_MAX_PARAMS], step = 0, t = 1.0, c1 = NAN;
        for (size_t i = 0; i < m; i++)
            c0 += r[i] * r[i];
        if (gn_step(prob, r, J, Jc, b) != RD_OK)
            break;
        for (int half = 0; half <= 30; half++, t *= 0.5) {
            for (size_t k = 0; k < n; k++)
                ut[k] = u[k] + t * b[k];
            c1 = sumsq_at(prob, ut, r);
            if (c1 < c0)
                break;
        }
        if (!(c1 < c0))
            break;
        for (size_t k = 0; k < n; k++)
            step = fmax(step, fabs(t * b[k]) / (1 + fabs(u[k])));
        memcpy(u, ut, n * sizeof *u);
        if (step < 1e-14 || c0 - c1 <= 1e-15 * c0)
            break;
    }
    free(r);
    free(J);
    free(b);
    free(Jc);
    return rc;
}

int rd_fit_run(rd_fit_problem *prob, rd_fit_result *res)
{
    memset(res, 0, sizeof *res);
    int rc = rd_fit_prepare(prob);
    if (rc != RD_OK)
        return rc;
    double u[RD_FIT_MAX_PARAMS];
    rd_fit_to_internal(prob, u);
    rc = solve(prob, u, res);
    if (rc == RD_ESOLVER)
        set_err(prob, "Ceres failed: %s (%s); see the fit log", res->termination, res->reason);
    else if (rc != RD_OK)
        set_err(prob, "fit: %s", rd_strerror(rc));
    if (rc != RD_OK)
        return rc;
    if (prob->loss == RD_FIT_LOSS_NONE && gn_polish(prob, u) != RD_OK) {
        set_err(prob, "fit: %s", rd_strerror(RD_ENOMEM));
        return RD_ENOMEM;
    }
    rd_fit_from_internal(prob, u, NULL);
    rd_fit_apply(prob);
    rc = rd_fit_statistics(prob, u, res);
    if (rc == RD_OK)
        rc = rd_fit_weak_directions(prob, u, res);
    if (rc != RD_OK)
        set_err(prob, "fit statistics: %s", rd_strerror(rc));
    else
        rd_fit_explain(prob, res);
    return rc;
}

void rd_fit_result_free(rd_fit_result *res)
{
    if (!res)
        return;
    free(res->corr);
    free(res->model);
    free(res->log);
    memset(res, 0, sizeof *res);
}
