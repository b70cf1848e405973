/* fit.h - least-squares fits of MR-fluid laws to measured data (Ceres C API).
 *
 * Three problems (netlist-schema §6, physics-spec §2.2 and §2.9):
 *   RD_FIT_YIELD   yield stress vs field: tau_y(H) data, a yield law;
 *   RD_FIT_LEVELS  flow curves tau(gdot) at several field levels, the
 *                  bilinear or Bingham law with one tau_y per level;
 *   RD_FIT_JOINT   the same flow curves with tau_y(H_level) from a yield law,
 *                  so one fit gives the law's coefficients and the viscosity
 *                  parameters.
 * Parameters are named as in the fluid file (a1..a4, c1, c2, k, n, tau_sat,
 * h_sat, viscosity, core_viscosity_ratio) plus tau_y_1..tau_y_L (per-level
 * yield stress [Pa], levels in increasing field). Yield-law coefficients are
 * in kA/m and kPa, as the fluid file writes them. Positive parameters (k,
 * tau_sat, h_sat, viscosity, tau_y_l) are fitted as log x, the core viscosity
 * ratio as log(alpha - 1); a bounded parameter as lo + (hi-lo)(1+tanh u)/2.
 * Residuals are sqrt(w_i) (model_i - data_i), cost = 1/2 sum rho(r_i^2) [Pa^2].
 */
#ifndef RD_FIT_H
#define RD_FIT_H

#include <stdbool.h>
#include <stddef.h>

#include "models/mr_fluid.h"

typedef enum {
    RD_FIT_LOSS_NONE,
    RD_FIT_LOSS_HUBER,
    RD_FIT_LOSS_CAUCHY,
    RD_FIT_LOSS_SOFTL1
} rd_fit_loss;

typedef enum { RD_FIT_YIELD, RD_FIT_LEVELS, RD_FIT_JOINT } rd_fit_kind;

#define RD_FIT_MAX_PARAMS 48
#define RD_FIT_NAME_LEN 32

typedef enum {
    RD_PT_FREE, /* x = u */
    RD_PT_LOG,  /* x = exp(u) */
    RD_PT_LOG1, /* x = 1 + exp(u) (core viscosity ratio > 1) */
    RD_PT_TANH  /* x = lo + (hi - lo)(1 + tanh u)/2 */
} rd_fit_transform;

typedef struct rd_fit_param {
    char name[RD_FIT_NAME_LEN];
    char unit[RD_FIT_NAME_LEN]; /* unit of value, for reports ("kPa", "Pa*s", "-") */
    double value;               /* user value in unit: start value, then the result */
    rd_fit_transform tr;        /* set by rd_fit_prepare from positive/bounded */
    bool positive;              /* fitted in log space unless bounded */
    bool given;                 /* start value given by the user (else from the data) */
    bool fixed;
    bool bounded;
    double lo, hi;       /* bounds when bounded (lo < hi) */
    double stderr_;      /* standard error in unit (NAN if not available) */
    bool unidentifiable; /* in a near-null direction of the Jacobian */
} rd_fit_param;

/* Data points, all SI. The arrays are borrowed (the caller keeps them). */
typedef struct rd_fit_data {
    size_t m;
    const double *H;    /* field [A/m] */
    const double *gdot; /* shear rate [1/s] (flow fits; NULL for RD_FIT_YIELD) */
    const double *tau;  /* measured stress [Pa]: tau_y or shear stress */
    const double *w;    /* weights >= 0, NULL = all 1 */
} rd_fit_data;

typedef struct rd_fit_problem {
    rd_fit_kind kind;
    rd_mr_fluid fluid; /* laws; the fitted values end up here too */
    rd_fit_data data;
    size_t nlevels;   /* distinct field values (flow fits) */
    double *level_H;  /* nlevels, increasing (owned) */
    size_t *level_of; /* m: level index of each point (owned) */
    size_t np;
    rd_fit_param p[RD_FIT_MAX_PARAMS];
    rd_fit_loss loss;
    double loss_scale; /* [Pa], > 0 when loss != NONE */
    int max_restarts;  /* restarts after the 100-iteration cap [4] */
    /* set by rd_fit_prepare */
    size_t nfree;
    size_t free_idx[RD_FIT_MAX_PARAMS]; /* free parameter -> index in p */
    double scale;                       /* residual scale [Pa] (max |tau|): Ceres sees r / scale */
    char *errmsg; /* why the last rd_fit_prepare/rd_fit_run failed (owned), NULL after success */
    /* indices into p of the constitutive parameters (np when absent), set by
     * rd_fit_init: viscosity, core ratio, first tau_y_l, first K (K_l or the
     * consistency law's K0), first n (n_l or n0) */
    size_t i_visc, i_alpha, i_tau_y, i_K, i_n;
} rd_fit_problem;

/* A combination the data determine while its parameters alone run away
 * along a weak direction: |x_a| / |x_b|^exponent (exponent from the weak
 * singular vector, so that the combination does not change along it). */
typedef struct rd_fit_combination {
    size_t a, b;                         /* parameter indices into p */
    double exponent;                     /* r in x_a / x_b^r */
    double value;                        /* |x_a| / |x_b|^r in the parameters' units */
    double stderr_;                      /* its standard error (delta method) */
    char expr[2 * RD_FIT_NAME_LEN + 16]; /* "tau_sat/h_sat^1" */
} rd_fit_combination;

#define RD_FIT_MAX_COMB 4

typedef struct rd_fit_result {
    double cost;          /* 1/2 sum rho(r_i^2) [Pa^2] (no loss: 1/2 sum w r^2) */
    double rms;           /* sqrt(mean (model - data)^2) [Pa], unweighted */
    double max_residual;  /* max |model - data| [Pa] */
    double r2;            /* 1 - SS_res/SS_tot (weighted) */
    char termination[32]; /* Ceres' word: CONVERGENCE, NO_CONVERGENCE, FAILURE, ... */
    char reason[160];     /* Ceres' text in parentheses */
    int iterations;       /* summed over restarts */
    int restarts;
    bool converged;     /* our own check: relative Gauss-Newton decrease small */
    double gn_decrease; /* predicted relative cost decrease of a Gauss-Newton step */
    double gn_step;     /* max |du_k|/(1 + |u_k|) of that step (internal u) */
    int rank;           /* numerical rank of the column-scaled Jacobian */
    double cond;        /* its condition number (inf when rank deficient) */
    size_t np;
    double *corr;  /* np x np correlation, NAN for fixed/unidentifiable (owned) */
    double *model; /* m model values [Pa] (owned) */
    char *log;     /* captured Ceres output of every run (owned) */
    size_t ncomb;  /* determined combinations of runaway parameters */
    rd_fit_combination comb[RD_FIT_MAX_COMB];
    char why[320]; /* why the fit did not converge ("" when it did), agreeing with termination */
} rd_fit_result;

/* rd_fit_init - set up prob for kind with the given laws (yield law
 * ignored for RD_FIT_LEVELS, constitutive ignored for RD_FIT_YIELD) on data
 * (borrowed; must outlive prob). Creates the parameter list with NAN values
 * and finds the field levels. Returns RD_OK, RD_EINVAL (no data) or RD_ENOMEM. */
int rd_fit_init(rd_fit_problem *prob, rd_fit_kind kind, rd_yield_law yl, rd_constitutive cl,
                const rd_fit_data *data);

/* rd_fit_init_laws - rd_fit_init with the field laws of the Herschel-Bulkley
 * consistency (klaw) and flow index (nlaw) for an RD_FIT_JOINT fit with cl =
 * RD_CONST_HB (rd_fit_init uses constants); ignored otherwise. Parameters:
 *   per level (RD_FIT_LEVELS): tau_y_l [Pa], and for HB K_l [Pa], n_l [-];
 *   joint HB: the yield law's, then K0 [Pa] (+ Kk [Pa], Ke [-] power, or Ks
 *   [Pa], Kh [kA/m] saturating), then n0 (+ nk, ne or ns, nh), as
 *   rd_field_law c[0..2];
 *   viscosity [Pa s] for bilinear, Bingham and Casson (eta_C);
 *   core_viscosity_ratio for bilinear, HB and Casson.
 * The HB reference shear rate is prob->fluid.shear_rate_ref [1 1/s], set by
 * the caller before fitting. */
int rd_fit_init_laws(rd_fit_problem *prob, rd_fit_kind kind, rd_yield_law yl, rd_constitutive cl,
                     rd_field_law_kind klaw, rd_field_law_kind nlaw, const rd_fit_data *data);

/* rd_fit_field_law_names - the fit's names of the coefficients c[0..2] of a
 * field law of quantity q ('K' or 'n'): {"K0", "Kk", "Ke"} (power), {"K0",
 * "Ks", "Kh"} (saturating), {"K0"} (constant); NULL-ended, static. */
const char *const *rd_fit_field_law_names(char q, rd_field_law_kind law);

/* rd_fit_free - release what rd_fit_init allocated; NULL is a no-op. */
void rd_fit_free(rd_fit_problem *prob);

/* rd_fit_param_find - the parameter called name, or NULL. */
rd_fit_param *rd_fit_param_find(rd_fit_problem *prob, const char *name);

/* rd_fit_start_values - start values from the data for every parameter not
 * `given` (rational law: linear least squares with LAPACKE dgels; power:
 * log-log regression; saturating: tau_sat = max tau; flow curves: straight
 * lines through the high-shear half of each level, then for RD_FIT_JOINT a
 * per-level fit whose tau_y feed the yield-law start). Start values outside
 * the bounds are moved inside. Returns RD_OK, RD_EINVAL or RD_ESOLVER. */
int rd_fit_start_values(rd_fit_problem *prob);

/* rd_fit_prepare - choose transforms and list the free parameters. Returns
 * RD_OK or RD_EINVAL (no free parameter, fewer points than parameters, start
 * value NaN or outside its bounds; why: rd_fit_errmsg). */
int rd_fit_prepare(rd_fit_problem *prob);

/* rd_fit_errmsg - why the last rd_fit_prepare or rd_fit_run on prob failed,
 * "" when it did not (owned by prob, valid until its next call or
 * rd_fit_free). */
const char *rd_fit_errmsg(const rd_fit_problem *prob);

/* rd_fit_to_internal / rd_fit_from_internal - user values <-> internal
 * vector u (nfree entries) through the transforms. from_internal writes
 * p[].value and dx/du (nfree, may be NULL). */
void rd_fit_to_internal(const rd_fit_problem *prob, double *u);
void rd_fit_from_internal(rd_fit_problem *prob, const double *u, double *dxdu);

/* rd_fit_residuals - scaled residuals r_i = sqrt(w_i)(model_i - data_i)/scale
 * at u and, if J is not NULL, their Jacobian d r / d u (m x nfree,
 * row-major), analytic through the transforms. Sets p[].value from u.
 * RD_OK or RD_ERANGE (non-finite value). */
int rd_fit_residuals(rd_fit_problem *prob, const double *u, double *r, double *J);

/* rd_fit_model - model stress [Pa] at point i with the current p[].value. */
double rd_fit_model(rd_fit_problem *prob, size_t i);

/* rd_fit_run - prepare, solve with Ceres (restarting from the last point when
 * the iteration cap was hit, up to max_restarts times), then compute the
 * statistics into res (owned buffers; release with rd_fit_result_free).
 * Values of the parameters and prob->fluid are the fitted ones afterwards.
 * Returns RD_OK (even when not converged: see res->converged), RD_EINVAL
 * (setup), RD_ESOLVER (Ceres failed or evaluation failed), RD_ENOMEM; why:
 * rd_fit_errmsg(prob). */
int rd_fit_run(rd_fit_problem *prob, rd_fit_result *res);

/* rd_fit_result_free - release res's buffers; safe on a zeroed res. */
void rd_fit_result_free(rd_fit_result *res);

/* --- between the fit modules (fit.c, fit_start.c) --- */

/* rd_fit_apply - copy p[].value into prob->fluid (yield coefficients,
 * viscosity, core viscosity ratio). */
void rd_fit_apply(rd_fit_problem *prob);

/* rd_fit_point - model stress [Pa] at point i from prob->fluid and the
 * per-level values, and if g is not NULL d model / d p[j] for all np
 * parameters (user units). Call rd_fit_apply first. */
double rd_fit_point(rd_fit_problem *prob, size_t i, double *g);

/* rd_fit_eval - the model from prob->fluid and the per-level values at any
 * point: the stress [Pa] of field level `level` (< nlevels) at shear rate
 * gdot [1/s] >= 0 for flow fits (H unused), the yield stress [Pa] at field H
 * [A/m] for RD_FIT_YIELD (level, gdot unused). For smooth model curves
 * between the data points. Call rd_fit_apply first. */
double rd_fit_eval(const rd_fit_problem *prob, size_t level, double H, double gdot);

/* rd_fit_statistics - cost, RMS, R^2, convergence check, rank, standard
 * errors and correlation at internal point u (fit.c). */
int rd_fit_statistics(rd_fit_problem *prob, const double *u, rd_fit_result *res);

/* rd_fit_yield_start - start values of yield law y (kA/m, kPa) from n
 * points (H [A/m], tau [Pa]); only coefficients not marked in keep (by
 * rd_yield_param_names order; keep may be NULL) are set. RD_OK or RD_EINVAL. */
int rd_fit_yield_start(rd_yield_stress *y, const double *H, const double *tau, size_t n,
                       const bool *keep);

/* rd_fit_weak_directions - after rd_fit_statistics: parameters that run away
 * along a weak (not numerically null) direction of the column-scaled
 * Jacobian at u. A singular direction whose large components (> 0.2) all
 * belong to parameters with a relative standard error above
 * RD_FIT_RUNAWAY_RSE is reported: those parameters become unidentifiable (no
 * standard error) and the combination of its two largest components that
 * the direction leaves unchanged goes into res->comb; so does that of a
 * null direction with two or more large components (fit_ident.c). */
#define RD_FIT_RUNAWAY_RSE 10.0
int rd_fit_weak_directions(rd_fit_problem *prob, const double *u, rd_fit_result *res);

/* rd_fit_explain - res->why: "" when converged, else why not, in words
 * that agree with Ceres' termination (fit_ident.c). */
void rd_fit_explain(const rd_fit_problem *prob, rd_fit_result *res);

/* --- Ceres wrapper (fit_ceres.c) --- */

/* A generic least-squares problem of m scalar residuals in n unknowns:
 * eval(ctx, i, u, &r_i, jrow) computes residual i and, if jrow is not NULL,
 * its n derivatives. Returns RD_OK or a negative code. */
typedef int (*rd_lsq_eval_fn)(void *ctx, size_t i, const double *u, double *r, double *jrow);

typedef struct rd_lsq {
    size_t m, n;
    rd_lsq_eval_fn eval;
    void *ctx;
    rd_fit_loss loss;
    double loss_scale; /* in residual units */
} rd_lsq;

typedef struct rd_ceres_report {
    char termination[32];            /* first word of the "Termination:" line, or UNKNOWN */
    char reason[160];                /* the text in parentheses after it */
    int iterations;                  /* "Minimizer iterations", -1 if absent */
    double initial_cost, final_cost; /* "Initial"/"Final" lines, NAN if absent */
} rd_ceres_report;

/* rd_capture_output - run fn(arg) with file descriptors 1 and 2 redirected
 * into a temporary file (stdio flushed before and after) and return what was
 * written in *text (malloc'ed, caller frees). The redirect is process-wide:
 * nothing else may print meanwhile. RD_OK, RD_EIO or RD_ENOMEM. */
int rd_capture_output(void (*fn)(void *), void *arg, char **text);

/* rd_ceres_report_parse - read Ceres' FullReport text. RD_OK, or RD_EINVAL
 * when there is no Termination line (termination = "UNKNOWN"). */
int rd_ceres_report_parse(const char *log, rd_ceres_report *rep);

/* rd_ceres_solve - one ceres_solve on p from u (updated in place), one
 * residual block per residual (the loss acts per point). Ceres' output is
 * captured into *log (malloc'ed). RD_OK, RD_ESOLVER (no report) or RD_ENOMEM. */
int rd_ceres_solve(const rd_lsq *p, double *u, rd_ceres_report *rep, char **log);

#endif
