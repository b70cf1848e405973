/* cmd_fit.c - `rotordyn fit SPEC.yaml [-o DIR] [--quiet]` (netlist-schema §6).
 *
 * The command line of the fit application (fitting/fit_app.h): reads the
 * arguments, runs the fit with the messages going to stderr, prints the table
 * of results on stdout and maps the outcome to the exit code. */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"
#include "cli/cli_out.h"
#include "cli/cli.h"
#include "fitting/fit_app.h"

static void usage(FILE *fp)
{
    fprintf(fp, "usage: rotordyn fit SPEC.yaml [-o DIR] [--quiet]\n");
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

static void print_identifiability(const rd_fit_problem *prob, const rd_fit_result *res)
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
    fprintf(stderr, "\n  (near-null or runaway directions of the Jacobian: fix some of them with "
                    "`fixed:` or `bounds:`, or choose a law with fewer parameters)\n");
    for (size_t k = 0; k < res->ncomb; k++)
        fprintf(stderr, "  only the combination %s = %.6g +- %.3g is determined\n",
                res->comb[k].expr, res->comb[k].value, res->comb[k].stderr_);
}

/* The comparison table; returns the exit code (0 when every law converged). */
static int report_compare(const rd_fit_app *a, bool quiet, const char *dir)
{
    int code = 0;
    if (!quiet) {
        printf("model comparison: %zu points; AIC and BIC %s\n", a->spec.m,
               a->aic_valid ? "from the Gaussian likelihood (loss: none)"
                            : "not defined (robust loss)");
        printf("  %-18s %4s %12s %10s %12s %12s %10s %10s  %s\n", "law", "k", "SS [Pa^2]", "R^2",
               "AIC", "BIC", "rank AIC", "rank BIC", "converged");
    }
    for (size_t i = 0; i < a->ncompare; i++) {
        const rd_fit_compare_entry *e = &a->cmp[i];
        if (!e->fitted) {
            code = 1;
            if (!quiet)
                printf("  %-18s (not fitted)\n", rd_fit_law_name(e->law));
            continue;
        }
        if (!quiet)
            printf("  %-18s %4zu %12.6g %10.6f %12.6g %12.6g %10d %10d  %s\n",
                   rd_fit_law_name(e->law), e->k, e->ss, e->res.r2, e->aic, e->bic, e->rank_aic,
                   e->rank_bic, e->res.converged ? "yes" : "NO");
        print_identifiability(&e->prob, &e->res);
        if (!e->res.converged) {
            code = 1;
            fprintf(stderr, "rotordyn fit: error: %s did not converge: %s\n",
                    rd_fit_law_name(e->law), e->res.why);
        }
    }
    if (!quiet)
        printf("  table: %s/fit_compare.csv, data and models: %s/fit_compare_data.csv\n", dir, dir);
    return code;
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
    rd_fit_app_opts o = {.spec_path = spec_path, .outdir = dir, .sink = rd_cli_sink()};
    rd_fit_app fit;
    int rc = rd_fit_app_run(&o, &fit);
    int exit_code = 1;
    if (rc == RD_EINVAL) {
        exit_code = 2;
    } else if (rc != RD_OK) {
        if (fit.fitted)
            fprintf(stderr, "rotordyn fit: error: cannot write the outputs in '%s'\n", dir);
    } else if (fit.ncompare > 0) {
        exit_code = report_compare(&fit, quiet, dir);
    } else {
        if (!quiet)
            print_report(&fit.prob, &fit.res);
        print_identifiability(&fit.prob, &fit.res);
        if (fit.res.converged)
            exit_code = 0;
        else
            fprintf(stderr,
                    "rotordyn fit: error: the fit did not converge: %s; the best point found is "
                    "in %s/fit_summary.json, Ceres' log in %s/fit.log\n",
                    fit.res.why, dir, dir);
    }
    rd_fit_app_free(&fit);
    return exit_code;
}
