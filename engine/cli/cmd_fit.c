/* cmd_fit.c - `rotordyn fit SPEC.yaml [-o DIR] [--quiet]` (netlist-schema §6).
 *
 * Reads a fit spec, loads and converts the data (CSV via csv.h, units via
 * units.h, B -> H by monotone interpolation of a B-H curve, or I -> H with
 * H = I N/(2 gap), physics-spec §2.9), runs the fit (solvers/fit.h) and writes
 * the fluid file, fit_data.csv, fit_summary.json and fit.log into DIR.
 * Spec-reading helpers are in engine/fitting/fit_spec.c. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "fitting/fit_spec.h"
#include "base/fileio.h"
#include "plot/plot.h"
#include "solvers/fit.h"
#include "netlist/fluid_file.h"
#include "io/json.h"
#include "base/rd_status.h"

static void usage(FILE *fp)
{
    fprintf(fp, "usage: rotordyn fit SPEC.yaml [-o DIR] [--quiet]\n");
}

/* --- outputs --- */

static int write_data_csv(const char *path, const rd_fit_spec *s, const rd_fit_problem *prob,
                          const rd_fit_result *res)
{
    rd_afile af;
    if (rd_afile_open(&af, path) != RD_OK)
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

static void json_params(rd_json *j, const rd_fit_problem *prob)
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
    if (prob->nlevels > 0) {
        rd_json_key(j, "field_levels");
        rd_json_begin_array(j);
        for (size_t l = 0; l < prob->nlevels; l++)
            rd_json_number(j, prob->level_H[l]);
        rd_json_end_array(j);
    }
}

static int write_summary(const char *path, const char *spec_path, const rd_fit_problem *prob,
                         const rd_fit_result *res)
{
    rd_afile af;
    if (rd_afile_open(&af, path) != RD_OK)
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
    json_params(&j, prob);
    json_corr_and_ids(&j, prob, res);
    rd_json_end_object(&j);
    fputc('\n', af.fp);
    return rd_afile_commit(&af);
}

static void print_report(const rd_fit_problem *prob, const rd_fit_result *res)
{
    printf("fit: %zu points, %zu free parameters\n", prob->data.m, prob->nfree);
    printf("  termination   %s (%s), %d iterations, %d restart(s), own check: %s\n",
           res->termination, res->reason, res->iterations, res->restarts,
           res->converged ? "converged" : "NOT converged");
    printf("  final cost    %.6g Pa^2\n  RMS residual  %.6g Pa\n  max residual  %.6g Pa\n"
           "  R^2           %.8f\n  rank %d of %zu, condition %.3g\n",
           res->cost, res->rms, res->max_residual, res->r2, res->rank, prob->nfree, res->cond);
    printf("  %-22s %-14s %-24s %s\n", "parameter", "unit", "value", "std. error");
    for (size_t k = 0; k < prob->np; k++) {
        const rd_fit_param *p = &prob->p[k];
        char extra[64] = "";
        if (strncmp(p->name, "tau_y_", 6) == 0)
            snprintf(extra, sizeof extra, "  (H = %.6g kA/m)",
                     prob->level_H[strtoul(p->name + 6, NULL, 10) - 1] / 1000.0);
        if (p->fixed)
            printf("  %-22s %-14s %-24.12g (fixed)%s\n", p->name, p->unit, p->value, extra);
        else if (p->unidentifiable)
            printf("  %-22s %-14s %-24.12g unidentifiable%s\n", p->name, p->unit, p->value, extra);
        else
            printf("  %-22s %-14s %-24.12g %.4g%s\n", p->name, p->unit, p->value, p->stderr_,
                   extra);
    }
    printf("  correlation:\n");
    for (size_t a = 0; a < prob->np; a++) {
        if (prob->p[a].fixed)
            continue;
        printf("    %-22s", prob->p[a].name);
        for (size_t b = 0; b < prob->np; b++)
            if (!prob->p[b].fixed)
                printf(" %6.3f", res->corr[a * prob->np + b]);
        printf("\n");
    }
}

static void print_identifiability(const rd_fit_problem *prob)
{
    size_t n = 0;
    for (size_t k = 0; k < prob->np; k++)
        n += prob->p[k].unidentifiable;
    if (n == 0)
        return;
    fprintf(stderr, "rotordyn fit: warning: the data do not determine:");
    for (size_t k = 0; k < prob->np; k++)
        if (prob->p[k].unidentifiable)
            fprintf(stderr, " %s", prob->p[k].name);
    fprintf(stderr, "\n  (near-null directions of the Jacobian: fix some of them with `fixed:`, or "
                    "choose a law with fewer parameters)\n");
}

/* Data against the fitted model, with residuals, next to fit_data.csv (a
 * plotting problem is a warning: the fit itself succeeded). */
static void plot_fit(const char *csv, const char *spec_path)
{
    rd_plot_opts o;
    rd_plot_opts_default(&o);
    const char *base = strrchr(spec_path, '/');
    o.title = base ? base + 1 : spec_path;
    o.quiet = true;
    if (rd_plot_result(csv, "fit", &o) != RD_OK)
        fprintf(stderr, "rotordyn: warning: no figure for %s\n", csv);
}

/* Write every output; returns RD_OK or RD_EIO. */
static int write_outputs(const rd_fit_spec *s, const char *dir, rd_fit_problem *prob,
                         const rd_fit_result *res)
{
    int rc = RD_OK;
    char *p = rd_path_join(dir, "fit_data.csv");
    if (!p || write_data_csv(p, s, prob, res) != RD_OK)
        rc = RD_EIO;
    else
        plot_fit(p, s->spec_path);
    free(p);
    p = rd_path_join(dir, "fit_summary.json");
    if (!p || write_summary(p, s->spec_path, prob, res) != RD_OK)
        rc = RD_EIO;
    free(p);
    p = rd_path_join(dir, "fit.log");
    rd_afile af;
    if (!p || rd_afile_open(&af, p) != RD_OK)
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
        if (prob->kind == RD_FIT_YIELD) {
            f.law = s->out_constitutive;
            f.viscosity = s->out_viscosity;
            f.core_ratio = s->out_core_ratio;
        }
        p = rd_path_join(dir, s->fluid_file ? s->fluid_file : "fluid.yaml");
        if (!p || rd_fluid_write(p, &f, s->name ? s->name : "fitted fluid", s->source) != RD_OK)
            rc = RD_EIO;
        free(p);
    }
    return rc;
}

static int parse_args(int argc, char **argv, const char **spec, const char **dir, bool *quiet)
{
    *spec = NULL;
    *dir = "out/fit";
    *quiet = false;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-o") == 0 && i + 1 < argc)
            *dir = argv[++i];
        else if (strcmp(argv[i], "--quiet") == 0 || strcmp(argv[i], "-q") == 0)
            *quiet = true;
        else if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            return 1;
        } else if (argv[i][0] == '-' || *spec) {
            fprintf(stderr, "rotordyn fit: unexpected argument '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        } else
            *spec = argv[i];
    }
    if (!*spec) {
        usage(stderr);
        return 2;
    }
    return 0;
}

int rd_cmd_fit(int argc, char **argv)
{
    const char *spec_path, *dir;
    bool quiet;
    int a = parse_args(argc, argv, &spec_path, &dir, &quiet);
    if (a != 0)
        return a == 1 ? 0 : 2;
    rd_diag d;
    rd_diag_init(&d);
    rd_fit_spec s;
    rd_fit_problem prob;
    rd_fit_result res;
    memset(&res, 0, sizeof res);
    char err[512];
    int exit_code = 2;
    int rc = rd_fit_spec_load(spec_path, &s, &prob, &d);
    rd_diag_print(&d, stderr);
    if (rc != RD_OK)
        goto out_spec;
    rc = rd_fit_start_values(&prob);
    if (rc != RD_OK) {
        fprintf(stderr, "%s: error: no start values from the data (%s); give them in 'initial:'\n",
                spec_path, rd_strerror(rc));
        goto out;
    }
    rc = rd_fit_run(&prob, &res, err, sizeof err);
    if (rc == RD_EINVAL) {
        fprintf(stderr, "%s: error: %s\n", spec_path, err);
        goto out;
    }
    exit_code = 1;
    if (rc != RD_OK) {
        fprintf(stderr, "%s: error: %s\n", spec_path, err);
        goto out;
    }
    if (write_outputs(&s, dir, &prob, &res) != RD_OK) {
        fprintf(stderr, "rotordyn fit: error: cannot write the outputs in '%s'\n", dir);
        goto out;
    }
    if (!quiet)
        print_report(&prob, &res);
    print_identifiability(&prob);
    if (!res.converged) {
        fprintf(stderr, "rotordyn fit: error: the fit did not converge (%s); see %s/fit.log\n",
                res.termination, dir);
        goto out;
    }
    exit_code = 0;
out:
    rd_fit_result_free(&res);
    rd_fit_free(&prob);
out_spec:
    rd_fit_spec_free(&s);
    rd_diag_free(&d);
    return exit_code;
}
