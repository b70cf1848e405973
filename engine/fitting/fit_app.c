/* fit_app.c - the fit application (fit_app.h): spec -> fit -> files.
 *
 * Reads a fit spec (fit_spec.c: data via csv.h, units via units.h, B -> H by
 * monotone interpolation of a B-H curve, or I -> H with H = I N/(2 gap),
 * physics-spec §2.9), runs the fit (solvers/fit.h) and writes the fluid file,
 * fit_data.csv with its figure, fit_summary.json and fit.log into the output
 * folder (netlist-schema §6). */
#define _POSIX_C_SOURCE 200809L
#include "fitting/fit_app.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileio.h"
#include "base/rd_status.h"
#include "io/json.h"
#include "netlist/fluid_file.h"
#include "plot/plot.h"

static int write_data_csv(const char *path, const rd_fit_spec *s, const rd_fit_problem *prob,
                          const rd_fit_result *res, const rd_sink *sink)
{
    rd_afile af;
    if (rd_afile_open(&af, path, sink) != RD_OK)
        return RD_EIO;
    bool flow = prob->kind != RD_FIT_YIELD;
    fprintf(af.fp, "field[A/m],%s%s[Pa],model[Pa],residual[Pa],weight[-],line[-]\n",
            flow ? "shear_rate[1/s]," : "", flow ? "shear_stress" : "yield_stress");
    for (size_t i = 0; i < s->m; i++) {
        fprintf(af.fp, "%.17g,", s->H[i]);
        if (flow)
            fprintf(af.fp, "%.17g,", s->gdot[i]);
        fprintf(af.fp, "%.17g,%.17g,%.17g,%.17g,%d\n", s->tau[i], res->model[i],
                res->model[i] - s->tau[i], s->w ? s->w[i] : 1.0, s->line[i]);
    }
    return rd_afile_commit(&af);
}

void rd_fit_json_params(rd_json *j, const rd_fit_problem *prob)
{
    rd_json_key(j, "parameters");
    rd_json_begin_object(j);
    for (size_t k = 0; k < prob->np; k++) {
        const rd_fit_param *p = &prob->p[k];
        rd_json_key(j, p->name);
        rd_json_begin_object(j);
        rd_json_key(j, "value");
        rd_json_number(j, p->value);
        rd_json_key(j, "stderr");
        rd_json_number(j, p->stderr_);
        rd_json_key(j, "unit");
        rd_json_string(j, p->unit);
        rd_json_key(j, "fixed");
        rd_json_bool(j, p->fixed);
        rd_json_end_object(j);
    }
    rd_json_end_object(j);
}

static void json_corr_and_ids(rd_json *j, const rd_fit_problem *prob, const rd_fit_result *res)
{
    rd_json_key(j, "correlation");
    rd_json_begin_object(j);
    rd_json_key(j, "names");
    rd_json_begin_array(j);
    for (size_t k = 0; k < prob->np; k++)
        rd_json_string(j, prob->p[k].name);
    rd_json_end_array(j);
    rd_json_key(j, "matrix");
    rd_json_begin_array(j);
    for (size_t a = 0; a < prob->np; a++) {
        rd_json_begin_array(j);
        for (size_t b = 0; b < prob->np; b++)
            rd_json_number(j, res->corr[a * prob->np + b]);
        rd_json_end_array(j);
    }
    rd_json_end_array(j);
    rd_json_end_object(j);
    rd_json_key(j, "unidentifiable");
    rd_json_begin_array(j);
    for (size_t k = 0; k < prob->np; k++)
        if (prob->p[k].unidentifiable)
            rd_json_string(j, prob->p[k].name);
    rd_json_end_array(j);
    rd_json_key(j, "identified");
    rd_json_begin_array(j);
    for (size_t k = 0; k < res->ncomb; k++) {
        const rd_fit_combination *c = &res->comb[k];
        rd_json_begin_object(j);
        rd_json_key(j, "combination");
        rd_json_string(j, c->expr);
        rd_json_key(j, "numerator");
        rd_json_string(j, prob->p[c->a].name);
        rd_json_key(j, "denominator");
        rd_json_string(j, prob->p[c->b].name);
        rd_json_key(j, "exponent");
        rd_json_number(j, c->exponent);
        rd_json_key(j, "value");
        rd_json_number(j, c->value);
        rd_json_key(j, "stderr");
        rd_json_number(j, c->stderr_);
        rd_json_end_object(j);
    }
    rd_json_end_array(j);
    if (prob->nlevels > 0) {
        rd_json_key(j, "field_levels");
        rd_json_begin_array(j);
        for (size_t l = 0; l < prob->nlevels; l++)
            rd_json_number(j, prob->level_H[l]);
        rd_json_end_array(j);
    }
}

static int write_summary(const char *path, const char *spec_path, const rd_fit_problem *prob,
                         const rd_fit_result *res, const rd_sink *sink)
{
    rd_afile af;
    if (rd_afile_open(&af, path, sink) != RD_OK)
        return RD_EIO;
    rd_json j;
    rd_json_init(&j, af.fp, 2);
    rd_json_begin_object(&j);
    rd_json_key(&j, "rotordyn");
    rd_json_string(&j, RD_VERSION);
    rd_json_key(&j, "spec");
    rd_json_string(&j, spec_path);
    const char *keys[] = {"cost", "rms", "max_residual", "r2"};
    double vals[] = {res->cost, res->rms, res->max_residual, res->r2};
    for (int k = 0; k < 4; k++) {
        rd_json_key(&j, keys[k]);
        rd_json_number(&j, vals[k]);
    }
    rd_json_key(&j, "units");
    rd_json_begin_object(&j);
    rd_json_key(&j, "cost");
    rd_json_string(&j, "Pa^2");
    rd_json_key(&j, "rms");
    rd_json_string(&j, "Pa");
    rd_json_key(&j, "max_residual");
    rd_json_string(&j, "Pa");
    rd_json_end_object(&j);
    rd_json_key(&j, "termination");
    rd_json_string(&j, res->termination);
    rd_json_key(&j, "termination_reason");
    rd_json_string(&j, res->reason);
    rd_json_key(&j, "converged");
    rd_json_bool(&j, res->converged);
    rd_json_key(&j, "convergence");
    rd_json_string(&j, res->converged ? "converged" : res->why);
    rd_json_key(&j, "iterations");
    rd_json_int(&j, res->iterations);
    rd_json_key(&j, "restarts");
    rd_json_int(&j, res->restarts);
    rd_json_key(&j, "points");
    rd_json_int(&j, (long)prob->data.m);
    rd_json_key(&j, "rank");
    rd_json_int(&j, res->rank);
    rd_json_key(&j, "condition");
    rd_json_number(&j, res->cond);
    rd_fit_json_params(&j, prob);
    json_corr_and_ids(&j, prob, res);
    rd_json_end_object(&j);
    fputc('\n', af.fp);
    return rd_afile_commit(&af);
}

/* Data against the fitted model, with residuals, next to fit_data.csv (a
 * plotting problem is a warning: the fit itself succeeded). */
static void plot_fit(const char *csv, const char *spec_path, const rd_sink *sink)
{
    rd_plot_opts o;
    rd_plot_opts_default(&o);
    const char *base = strrchr(spec_path, '/');
    o.title = base ? base + 1 : spec_path;
    o.quiet = true;
    o.sink = *sink;
    if (rd_plot_result(csv, "fit", &o) != RD_OK)
        rd_sink_emit(sink, RD_SEV_WARNING, NULL, 0, 0, "no figure for %s", csv);
}

/* Write every output; returns RD_OK or RD_EIO. */
static int write_outputs(const rd_fit_spec *s, const char *dir, rd_fit_problem *prob,
                         const rd_fit_result *res, const rd_sink *sink, bool plots)
{
    int rc = RD_OK;
    char *p = rd_path_join(dir, "fit_data_curve.csv"); /* before the figure, which draws it */
    if (!p || rd_fit_write_curve(p, &prob, NULL, 1, sink) != RD_OK)
        rc = RD_EIO;
    free(p);
    p = rd_path_join(dir, "fit_data.csv");
    if (!p || write_data_csv(p, s, prob, res, sink) != RD_OK)
        rc = RD_EIO;
    else if (plots)
        plot_fit(p, s->spec_path, sink);
    free(p);
    p = rd_path_join(dir, "fit_summary.json");
    if (!p || write_summary(p, s->spec_path, prob, res, sink) != RD_OK)
        rc = RD_EIO;
    free(p);
    p = rd_path_join(dir, "fit.log");
    rd_afile af;
    if (!p || rd_afile_open(&af, p, sink) != RD_OK)
        rc = RD_EIO;
    else {
        fputs(res->log ? res->log : "", af.fp);
        if (rd_afile_commit(&af) != RD_OK)
            rc = RD_EIO;
    }
    free(p);
    if (prob->kind != RD_FIT_LEVELS) {
        rd_mr_fluid f = prob->fluid;
        f.yield.clip = true; /* the written law never gives a negative yield stress */
        for (size_t i = 0; prob->kind != RD_FIT_YIELD && i < s->m; i++)
            if (s->gdot[i] > 0.0 && isfinite(s->gdot[i])) { /* the data's shear rates */
                f.fit_gdot_lo = f.fit_gdot_lo > 0.0 ? fmin(f.fit_gdot_lo, s->gdot[i]) : s->gdot[i];
                f.fit_gdot_hi = fmax(f.fit_gdot_hi, s->gdot[i]);
            }
        if (prob->kind == RD_FIT_YIELD) {
            f.law = s->out_constitutive;
            f.viscosity = s->out_viscosity;
            f.core_ratio = s->out_core_ratio;
        }
        p = rd_path_join(dir, s->fluid_file ? s->fluid_file : "fluid.yaml");
        if (!p ||
            rd_fluid_write(p, &f, s->name ? s->name : "fitted fluid", s->source, sink) != RD_OK)
            rc = RD_EIO;
        free(p);
    }
    return rc;
}

void rd_fit_app_free(rd_fit_app *a)
{
    if (!a)
        return;
    rd_fit_result_free(&a->res);
    rd_fit_free(&a->prob);
    for (size_t i = 0; i < a->ncompare; i++) {
        rd_fit_result_free(&a->cmp[i].res);
        rd_fit_free(&a->cmp[i].prob);
    }
    a->ncompare = 0;
    rd_fit_spec_free(&a->spec);
}

/* Load the spec and find start values; RD_EINVAL for any failure (told). */
static int prepare(const rd_fit_app_opts *o, rd_fit_app *a)
{
    rd_diag d;
    rd_diag_init(&d);
    int rc = rd_fit_spec_load(o->spec_path, &a->spec, &a->prob, &d);
    rd_sink_diag(&o->sink, &d);
    rd_diag_free(&d);
    if (rc != RD_OK) {
        memset(&a->prob, 0, sizeof(a->prob)); /* left freed by the loader */
        return RD_EINVAL;
    }
    if (a->spec.ncompare > 0) /* each law finds its own start values */
        return RD_OK;
    rc = rd_fit_start_values(&a->prob);
    if (rc != RD_OK) {
        rd_sink_emit(&o->sink, RD_SEV_ERROR, o->spec_path, 0, 0,
                     "no start values from the data (%s); give them in 'initial:'",
                     rd_strerror(rc));
        return RD_EINVAL;
    }
    return RD_OK;
}

int rd_fit_app_run(const rd_fit_app_opts *o, rd_fit_app *a)
{
    memset(a, 0, sizeof(*a));
    const char *dir = o->outdir ? o->outdir : "out/fit";
    int rc = prepare(o, a);
    if (rc != RD_OK)
        return rc;
    if (a->spec.ncompare > 0)
        return rd_fit_compare_run(o, dir, a);
    rc = rd_fit_run(&a->prob, &a->res);
    if (rc != RD_OK) {
        rd_sink_emit(&o->sink, RD_SEV_ERROR, o->spec_path, 0, 0, "%s", rd_fit_errmsg(&a->prob));
        return rc;
    }
    a->fitted = true;
    return write_outputs(&a->spec, dir, &a->prob, &a->res, &o->sink, !o->no_plots);
}
