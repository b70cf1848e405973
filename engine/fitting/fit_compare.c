/* fit_compare.c - model selection (`model: {compare: [LAWS]}`, netlist-schema
 * §9): every law fitted to the same data, ranked by AIC and BIC, with R^2,
 * the parameter count, standard errors and the identifiability check of each
 * fit; fit_compare.csv, fit_compare_data.csv with its figure (the laws drawn
 * from fit_compare_data_curve.csv, fit_curve.c), and a
 * `compare` section in fit_summary.json.
 *
 * With Gaussian errors of one unknown variance the maximised log-likelihood
 * is -m/2 ln(SS/m) + const (SS the weighted residual sum of squares), so
 *   AIC = m ln(SS/m) + 2k,   BIC = m ln(SS/m) + k ln m,
 * k the number of free parameters (Akaike 1974, Schwarz 1978; the common
 * variance parameter adds 1 to every k and does not change the ranking).
 * That likelihood is only the one minimised under `loss: none`: with a robust
 * loss the criteria are not defined and are written as null. */
#define _POSIX_C_SOURCE 200809L
#include "fitting/fit_app.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileio.h"
#include "base/rd_status.h"
#include "io/json.h"
#include "plot/plot.h"

const char *rd_fit_law_name(rd_constitutive law)
{
    switch (law) {
    case RD_CONST_BILINEAR: return "bilinear";
    case RD_CONST_BINGHAM: return "bingham";
    case RD_CONST_NEWTONIAN: return "newtonian";
    case RD_CONST_HB: return "herschel_bulkley";
    case RD_CONST_CASSON: return "casson";
    }
    return "?";
}

static size_t n_unidentifiable(const rd_fit_problem *p)
{
    size_t n = 0;
    for (size_t j = 0; j < p->np; j++)
        n += p->p[j].unidentifiable;
    return n;
}

/* Fit one law; failures are kept in e->rc and told through the sink. */
static void fit_one(const rd_fit_app_opts *o, rd_fit_app *a, rd_fit_compare_entry *e)
{
    e->rc = rd_fit_spec_problem(&a->spec, e->law, a->prob.loss, a->prob.loss_scale, &e->prob);
    if (e->rc == RD_OK && (e->rc = rd_fit_start_values(&e->prob)) != RD_OK)
        rd_sink_emit(&o->sink, RD_SEV_ERROR, o->spec_path, 0, 0, "%s: no start values (%s)",
                     rd_fit_law_name(e->law), rd_strerror(e->rc));
    if (e->rc == RD_OK && (e->rc = rd_fit_run(&e->prob, &e->res)) != RD_OK)
        rd_sink_emit(&o->sink, RD_SEV_ERROR, o->spec_path, 0, 0, "%s: %s", rd_fit_law_name(e->law),
                     rd_fit_errmsg(&e->prob));
    e->fitted = e->rc == RD_OK;
    if (!e->fitted)
        return;
    const rd_fit_data *d = &e->prob.data;
    e->ss = 0;
    for (size_t i = 0; i < d->m; i++) {
        double r = e->res.model[i] - d->tau[i];
        e->ss += (d->w ? d->w[i] : 1.0) * r * r;
    }
    double m = (double)d->m, k = (double)e->prob.nfree;
    e->k = e->prob.nfree;
    e->aic = a->aic_valid ? m * log(e->ss / m) + 2.0 * k : NAN;
    e->bic = a->aic_valid ? m * log(e->ss / m) + k * log(m) : NAN;
}

/* Rank (1 = best) of every fitted entry by value (smaller is better). */
static void rank_by(const rd_fit_app *a, const double *v, int *rank)
{
    for (size_t i = 0; i < a->ncompare; i++) {
        rank[i] = 0;
        if (!a->cmp[i].fitted || !isfinite(v[i]))
            continue;
        rank[i] = 1;
        for (size_t j = 0; j < a->ncompare; j++)
            rank[i] += a->cmp[j].fitted && isfinite(v[j]) && v[j] < v[i];
    }
}

static void ranks(rd_fit_app *a)
{
    double aic[RD_FIT_SPEC_MAX_COMPARE] = {0}, bic[RD_FIT_SPEC_MAX_COMPARE] = {0},
           r2[RD_FIT_SPEC_MAX_COMPARE] = {0};
    for (size_t i = 0; i < a->ncompare; i++) {
        aic[i] = a->cmp[i].aic, bic[i] = a->cmp[i].bic;
        r2[i] = a->cmp[i].fitted ? -a->cmp[i].res.r2 : NAN;
    }
    int ra[RD_FIT_SPEC_MAX_COMPARE], rb[RD_FIT_SPEC_MAX_COMPARE], rr[RD_FIT_SPEC_MAX_COMPARE];
    rank_by(a, aic, ra);
    rank_by(a, bic, rb);
    rank_by(a, r2, rr);
    for (size_t i = 0; i < a->ncompare; i++)
        a->cmp[i].rank_aic = ra[i], a->cmp[i].rank_bic = rb[i], a->cmp[i].rank_r2 = rr[i];
}

static double best_of(const rd_fit_app *a, bool bic)
{
    double b = INFINITY;
    for (size_t i = 0; i < a->ncompare; i++)
        if (a->cmp[i].fitted)
            b = fmin(b, bic ? a->cmp[i].bic : a->cmp[i].aic);
    return b;
}

static int write_table(const char *path, const rd_fit_app *a, const rd_sink *sink)
{
    rd_afile af;
    if (rd_afile_open(&af, path, sink) != RD_OK)
        return RD_EIO;
    fprintf(af.fp, "parameters[-],points[-],ss[Pa^2],rms[Pa],r2[-],aic[-],bic[-],delta_aic[-],"
                   "delta_bic[-],rank_aic[-],rank_bic[-],converged[-],unidentifiable[-],law\n");
    double ba = best_of(a, false), bb = best_of(a, true);
    for (size_t i = 0; i < a->ncompare; i++) {
        const rd_fit_compare_entry *e = &a->cmp[i];
        if (!e->fitted) { /* the first field stays numeric: 0 parameters fitted */
            fprintf(af.fp, "0,%zu,,,,,,,,,,0,,%s\n", a->spec.m, rd_fit_law_name(e->law));
            continue;
        }
        fprintf(af.fp, "%zu,%zu,%.17g,%.17g,%.17g,", e->k, e->prob.data.m, e->ss, e->res.rms,
                e->res.r2);
        if (a->aic_valid)
            fprintf(af.fp, "%.17g,%.17g,%.17g,%.17g,%d,%d,", e->aic, e->bic, e->aic - ba,
                    e->bic - bb, e->rank_aic, e->rank_bic);
        else
            fprintf(af.fp, ",,,,,,");
        fprintf(af.fp, "%d,%zu,%s\n", e->res.converged ? 1 : 0, n_unidentifiable(&e->prob),
                rd_fit_law_name(e->law));
    }
    return rd_afile_commit(&af);
}

static int write_data(const char *path, const rd_fit_app *a, const rd_sink *sink)
{
    rd_afile af;
    if (rd_afile_open(&af, path, sink) != RD_OK)
        return RD_EIO;
    const rd_fit_spec *s = &a->spec;
    fprintf(af.fp, "field[A/m],shear_rate[1/s],shear_stress[Pa]");
    for (int pass = 0; pass < 2; pass++)
        for (size_t k = 0; k < a->ncompare; k++)
            if (a->cmp[k].fitted)
                fprintf(af.fp, ",%s_%s[Pa]", pass ? "residual" : "model",
                        rd_fit_law_name(a->cmp[k].law));
    fputc('\n', af.fp);
    for (size_t i = 0; i < s->m; i++) {
        fprintf(af.fp, "%.17g,%.17g,%.17g", s->H[i], s->gdot[i], s->tau[i]);
        for (int pass = 0; pass < 2; pass++)
            for (size_t k = 0; k < a->ncompare; k++)
                if (a->cmp[k].fitted)
                    fprintf(af.fp, ",%.17g", a->cmp[k].res.model[i] - (pass ? s->tau[i] : 0.0));
        fputc('\n', af.fp);
    }
    return rd_afile_commit(&af);
}

static void json_entry(rd_json *j, const rd_fit_compare_entry *e, double ba, double bb)
{
    rd_json_begin_object(j);
    rd_json_key(j, "law");
    rd_json_string(j, rd_fit_law_name(e->law));
    rd_json_key(j, "fitted");
    rd_json_bool(j, e->fitted);
    if (!e->fitted) {
        rd_json_end_object(j);
        return;
    }
    const char *keys[] = {"ss", "rms", "r2", "aic", "bic", "delta_aic", "delta_bic"};
    double vals[] = {e->ss, e->res.rms, e->res.r2, e->aic, e->bic, e->aic - ba, e->bic - bb};
    for (int k = 0; k < 7; k++) {
        rd_json_key(j, keys[k]);
        rd_json_number(j, vals[k]);
    }
    rd_json_key(j, "free_parameters");
    rd_json_int(j, (long)e->k);
    rd_json_key(j, "rank_aic");
    rd_json_int(j, e->rank_aic);
    rd_json_key(j, "rank_bic");
    rd_json_int(j, e->rank_bic);
    rd_json_key(j, "rank_r2");
    rd_json_int(j, e->rank_r2);
    rd_json_key(j, "converged");
    rd_json_bool(j, e->res.converged);
    rd_json_key(j, "convergence");
    rd_json_string(j, e->res.converged ? "converged" : e->res.why);
    rd_json_key(j, "termination");
    rd_json_string(j, e->res.termination);
    rd_fit_json_params(j, &e->prob);
    rd_json_key(j, "unidentifiable");
    rd_json_begin_array(j);
    for (size_t k = 0; k < e->prob.np; k++)
        if (e->prob.p[k].unidentifiable)
            rd_json_string(j, e->prob.p[k].name);
    rd_json_end_array(j);
    rd_json_end_object(j);
}

static const char *best_law(const rd_fit_app *a, int which)
{
    for (size_t i = 0; i < a->ncompare; i++) {
        int r = which == 0   ? a->cmp[i].rank_aic
                : which == 1 ? a->cmp[i].rank_bic
                             : a->cmp[i].rank_r2;
        if (r == 1)
            return rd_fit_law_name(a->cmp[i].law);
    }
    return NULL;
}

static int write_summary(const char *path, const rd_fit_app *a, const rd_sink *sink)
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
    rd_json_string(&j, a->spec.spec_path);
    rd_json_key(&j, "points");
    rd_json_int(&j, (long)a->spec.m);
    rd_json_key(&j, "information_criteria");
    rd_json_string(&j, a->aic_valid ? "valid (loss: none)"
                                    : "not defined: the fit used a robust loss, not the "
                                      "Gaussian likelihood; ranked by R^2 only");
    const char *bk[] = {"best_aic", "best_bic", "best_r2"};
    for (int k = 0; k < 3; k++) {
        rd_json_key(&j, bk[k]);
        rd_json_string(&j, k < 2 && !a->aic_valid ? NULL : best_law(a, k));
    }
    rd_json_key(&j, "compare");
    rd_json_begin_array(&j);
    double ba = best_of(a, false), bb = best_of(a, true);
    for (size_t i = 0; i < a->ncompare; i++)
        json_entry(&j, &a->cmp[i], ba, bb);
    rd_json_end_array(&j);
    rd_json_end_object(&j);
    fputc('\n', af.fp);
    return rd_afile_commit(&af);
}

static int write_log(const char *path, const rd_fit_app *a, const rd_sink *sink)
{
    rd_afile af;
    if (rd_afile_open(&af, path, sink) != RD_OK)
        return RD_EIO;
    for (size_t i = 0; i < a->ncompare; i++)
        fprintf(af.fp, "##### %s\n%s", rd_fit_law_name(a->cmp[i].law),
                a->cmp[i].res.log ? a->cmp[i].res.log : "");
    return rd_afile_commit(&af);
}

/* Every fitted law on the fine grid, before the figure that draws them. */
static int write_curve(const char *dir, rd_fit_app *a, const rd_sink *sink)
{
    rd_fit_problem *probs[RD_FIT_SPEC_MAX_COMPARE];
    rd_constitutive laws[RD_FIT_SPEC_MAX_COMPARE];
    size_t n = 0;
    for (size_t k = 0; k < a->ncompare; k++)
        if (a->cmp[k].fitted)
            probs[n] = &a->cmp[k].prob, laws[n++] = a->cmp[k].law;
    char *p = rd_path_join(dir, "fit_compare_data_curve.csv");
    int rc = p ? rd_fit_write_curve(p, probs, laws, n, sink) : RD_ENOMEM;
    free(p);
    return rc;
}

static int write_all(const rd_fit_app_opts *o, const char *dir, rd_fit_app *a)
{
    const char *names[] = {"fit_compare.csv", "fit_compare_data.csv", "fit_summary.json",
                           "fit.log"};
    int rc = write_curve(dir, a, &o->sink) == RD_OK ? RD_OK : RD_EIO;
    for (int k = 0; k < 4; k++) {
        char *p = rd_path_join(dir, names[k]);
        int w = !p       ? RD_ENOMEM
                : k == 0 ? write_table(p, a, &o->sink)
                : k == 1 ? write_data(p, a, &o->sink)
                : k == 2 ? write_summary(p, a, &o->sink)
                         : write_log(p, a, &o->sink);
        if (w != RD_OK)
            rc = RD_EIO;
        else if (k == 1 && !o->no_plots) {
            rd_plot_opts po;
            rd_plot_opts_default(&po);
            const char *base = strrchr(a->spec.spec_path, '/');
            po.title = base ? base + 1 : a->spec.spec_path;
            po.quiet = true;
            po.sink = o->sink;
            if (rd_plot_result(p, "fit_compare", &po) != RD_OK)
                rd_sink_emit(&o->sink, RD_SEV_WARNING, NULL, 0, 0, "no figure for %s", p);
        }
        free(p);
    }
    return rc;
}

int rd_fit_compare_run(const rd_fit_app_opts *o, const char *dir, rd_fit_app *a)
{
    a->ncompare = a->spec.ncompare;
    a->aic_valid = a->prob.loss == RD_FIT_LOSS_NONE;
    if (!a->aic_valid)
        rd_sink_emit(&o->sink, RD_SEV_WARNING, o->spec_path, 0, 0,
                     "AIC and BIC assume the Gaussian likelihood of loss: none; with a robust "
                     "loss they are not defined and the laws are ranked by R^2 only");
    size_t nfit = 0;
    for (size_t i = 0; i < a->ncompare; i++) {
        a->cmp[i].law = a->spec.compare[i];
        fit_one(o, a, &a->cmp[i]);
        nfit += a->cmp[i].fitted;
    }
    if (nfit == 0)
        return RD_ESOLVER;
    ranks(a);
    a->fitted = true;
    return write_all(o, dir, a);
}
