/* fit_app.h - the fit application: a fit spec in, a fluid file out
 * (netlist-schema §6), callable without the command line.
 *
 * rd_fit_app_run reads a fit spec (fit_spec.h), runs the fit (solvers/fit.h)
 * and writes into the output folder the fluid file, fit_data.csv (data, model
 * and residuals) with its figure, fit_summary.json and fit.log (the solver's
 * own output). What it has to tell (the spec's diagnostics, a failed fit, a
 * file that cannot be written, a missing figure) goes to the sink of its
 * options; the results stay in rd_fit_app for the caller to show
 * (`rotordyn fit` prints a table of them).
 */
#ifndef RD_FIT_APP_H
#define RD_FIT_APP_H

#include <stdbool.h>

#include "base/diag.h"
#include "fitting/fit_spec.h"
#include "solvers/fit.h"

typedef struct rd_fit_app_opts {
    const char *spec_path; /* the fit spec (YAML) */
    const char *outdir;    /* output folder; NULL = "out/fit" */
    rd_sink sink;          /* diagnostics, warnings and errors; zeroed: told nowhere */
} rd_fit_app_opts;

/* A fit and what it was made from (owned; rd_fit_app_free). */
typedef struct rd_fit_app {
    rd_fit_spec spec;
    rd_fit_problem prob; /* parameters with values, errors and flags after the fit */
    rd_fit_result res;   /* res.converged: the fitter's own convergence check */
    bool fitted;         /* the fit ran to its end: prob and res hold its results */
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

#endif
