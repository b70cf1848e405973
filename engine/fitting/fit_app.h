/* fit_app.h - the fit application: a fit spec in, a fluid file out
 * (netlist-schema §6), callable without the command line.
 *
 * rd_fit_app_run reads a fit spec (fit_spec.h), runs the fit (solvers/fit.h)
 * and writes into the output folder the fluid file, fit_data.csv (data, model
 * and residuals) with its figure, fit_data_curve.csv (the model on a fine
 * grid, which the figure draws), fit_summary.json and fit.log (the solver's
 * own output). What it has to tell (the spec's diagnostics, a failed fit, a
 * file that cannot be written, a missing figure) goes to the sink of its
 * options; the results stay in rd_fit_app for the caller to show
 * (`rotordyn fit` prints a table of them).
 */
#ifndef RD_FIT_APP_H
#define RD_FIT_APP_H

#include <stdbool.h>

#include "base/diag.h"
#include "io/json.h"
#include "fitting/fit_spec.h"
#include "solvers/fit.h"

typedef struct rd_fit_app_opts {
    const char *spec_path; /* the fit spec (YAML) */
    const char *outdir;    /* output folder; NULL = "out/fit" */
    rd_sink sink;          /* diagnostics, warnings and errors; zeroed: told nowhere */
    bool no_plots;         /* no figure of fit_data.csv (the embedding API's default) */
} rd_fit_app_opts;

/* One law of a model comparison (fit_compare.c). */
typedef struct rd_fit_compare_entry {
    rd_constitutive law;
    rd_fit_problem prob;
    rd_fit_result res;
    int rc;                          /* RD_OK when it was fitted */
    bool fitted;                     /* prob and res hold its results */
    size_t k;                        /* free parameters */
    double ss;                       /* weighted residual sum of squares [Pa^2] */
    double aic, bic;                 /* NAN unless loss: none */
    int rank_aic, rank_bic, rank_r2; /* 1 = best; 0 = not fitted or not defined */
} rd_fit_compare_entry;

/* A fit and what it was made from (owned; rd_fit_app_free). */
typedef struct rd_fit_app {
    rd_fit_spec spec;
    rd_fit_problem prob; /* parameters with values, errors and flags after the fit */
    rd_fit_result res;   /* res.converged: the fitter's own convergence check */
    bool fitted;         /* the fit ran to its end: prob and res hold its results */
    /* model comparison (spec.ncompare > 0): prob/res above are unused */
    size_t ncompare;
    rd_fit_compare_entry cmp[RD_FIT_SPEC_MAX_COMPARE];
    bool aic_valid; /* loss: none, so AIC and BIC are defined */
} rd_fit_app;

/* rd_fit_app_run - read o->spec_path, fit, write the outputs into o->outdir.
 * Returns
 *   RD_OK      every output is written (the fit may still not have
 *              converged: see a->res.converged);
 *   RD_EINVAL  the spec, its data or its start values cannot be used, or
 *              the fitter rejected the setup: nothing is written;
 *   RD_EIO     a->fitted: an output could not be written;
 *   another    the fit failed (RD_ESOLVER, RD_ENOMEM, ...).
 * The reasons go to o->sink. a is filled in every case; release it with
 * rd_fit_app_free. */
int rd_fit_app_run(const rd_fit_app_opts *o, rd_fit_app *a);

/* rd_fit_app_free - release a (NULL or zeroed is fine). */
void rd_fit_app_free(rd_fit_app *a);

/* rd_fit_compare_run - the comparison of a loaded spec (fit_compare.c): fit
 * every law, rank, write fit_compare.csv, fit_compare_data.csv (+ figure),
 * fit_summary.json and fit.log into dir. RD_OK, RD_EIO (an output), or
 * RD_ESOLVER (no law could be fitted). */
int rd_fit_compare_run(const rd_fit_app_opts *o, const char *dir, rd_fit_app *a);

#define RD_FIT_CURVE_POINTS 200 /* per curve of NAME_curve.csv */

/* rd_fit_write_curve - the fitted model(s) on a fine grid inside the data
 * (fit_curve.c) into the CSV at path: `field[A/m], shear_rate[1/s],
 * model[Pa]` for a flow fit, RD_FIT_CURVE_POINTS rows per field level with
 * shear rates spaced evenly in ln from the level's smallest positive to its
 * largest; `field[A/m], model[Pa]` for a yield-stress fit. With laws (n
 * entries naming the problems' laws) the model columns are model_LAW[Pa],
 * one per problem, on the grid of probs[0] (all fitted to the same data).
 * Calls rd_fit_apply on each problem. RD_OK, RD_EIO or RD_EINVAL (n = 0). */
int rd_fit_write_curve(const char *path, rd_fit_problem *const *probs, const rd_constitutive *laws,
                       size_t n, const rd_sink *sink);

/* rd_fit_law_name - the spec's name of a constitutive law ("herschel_bulkley"). */
const char *rd_fit_law_name(rd_constitutive law);

/* rd_fit_json_params - the `parameters` object of fit_summary.json. */
void rd_fit_json_params(rd_json *j, const rd_fit_problem *prob);

#endif
