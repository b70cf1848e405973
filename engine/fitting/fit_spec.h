/* fit_spec.h - the reader of fit specs (netlist-schema §6).
 *
 * A fit spec names a data file, the roles of its columns and their units, the
 * model (yield law and/or constitutive law), start values, fixed parameters,
 * bounds, a robust loss and the fluid file to write. rd_fit_spec_load turns
 * it into SI data arrays and an rd_fit_problem (solvers/fit.h).
 */
#ifndef RD_FIT_SPEC_H
#define RD_FIT_SPEC_H

#include <stddef.h>

#include "base/diag.h"
#include "solvers/fit.h"
#include "models/mr_fluid.h"

#define RD_FIT_SPEC_MAX_COMPARE 4

typedef struct rd_fit_spec {
    char *spec_path;  /* as given (owned) */
    char *name;       /* fluid name for the file (owned, may be NULL) */
    char *source;     /* provenance text for the file (owned) */
    char *fluid_file; /* `file:` relative to the output folder (owned, may be NULL) */
    size_t m;         /* data points after `where:` */
    double *H;        /* field [A/m] (owned) */
    double *gdot;     /* shear rate [1/s] (owned; NULL for yield-stress data) */
    double *tau;      /* stress [Pa] (owned) */
    double *w;        /* weights (owned; NULL = 1) */
    int *line;        /* CSV line of each point (owned) */
    /* constitutive part written with a yield-stress-only fit (from `initial:`
     * or the seed paper's values) */
    rd_constitutive out_constitutive;
    double out_viscosity, out_core_ratio;
    /* `model: {compare: [LAWS]}`: the laws to fit to the same data and rank
     * (ncompare = 0: one fit); the yield law, the HB field laws and the
     * reference shear rate of the spec apply to each */
    size_t ncompare;
    rd_constitutive compare[RD_FIT_SPEC_MAX_COMPARE];
    rd_yield_law compare_yield;
    rd_field_law_kind compare_klaw, compare_nlaw;
    double compare_gdot_ref;
} rd_fit_spec;

/* rd_fit_spec_load - read the spec at path: data (paths relative to the
 * spec's folder), conversion to SI, then rd_fit_init on prob and the
 * initial/fixed/bounds/loss settings. Every error goes to d as
 * file:line:col. Returns RD_OK or RD_EINVAL/RD_EIO/RD_ENOMEM; on error s and
 * prob need only rd_fit_spec_free (prob is left freed). */
int rd_fit_spec_load(const char *path, rd_fit_spec *s, rd_fit_problem *prob, rd_diag *d);

/* rd_fit_spec_problem - set up prob for law cl of a comparison (the spec's
 * data, yield law, HB field laws, reference shear rate and loss). RD_OK or
 * rd_fit_init's codes. */
int rd_fit_spec_problem(const rd_fit_spec *s, rd_constitutive cl, rd_fit_loss loss,
                        double loss_scale, rd_fit_problem *prob);

/* rd_fit_spec_free - release s (zeroed c is fine). */
void rd_fit_spec_free(rd_fit_spec *s);

#endif
