/* api_run.c - runs and fits of the embedding API (rd_api.h): one analysis at
 * a time, its files captured in memory (base/fileio.h rd_capture), the
 * host's progress and cancel callbacks in place of the terminal's. */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/an_common.h"
#include "analyses/summary.h"
#include "api/api_impl.h"
#include "base/fileio.h"
#include "base/interrupt.h"
#include "base/rd_status.h"
#include "base/rd_string.h"
#include "blocks/blocks.h"
#include "fitting/fit_app.h"

/* PLplot has one figure stream per process (plot/plot_draw.c), and the
 * fitter redirects the process's stdout and stderr while Ceres runs
 * (solvers/fit_ceres.c): runs with figures, and fits, take these locks. */
static pthread_mutex_t plot_lock = PTHREAD_MUTEX_INITIALIZER;
static pthread_mutex_t fit_lock = PTHREAD_MUTEX_INITIALIZER;

typedef struct run_ctx {
    const rd_api_run_opts *o;
} run_ctx;

static void on_progress(void *ctx, rd_progress *p, rd_progress_event ev)
{
    const run_ctx *rc = ctx;
    rc->o->progress(rc->o->ctx, p->label, p->done, p->total, p->unit, (int)ev);
}

static bool on_cancel(void *ctx)
{
    const run_ctx *rc = ctx;
    return rc->o->cancel(rc->o->ctx);
}

/* Install the capture of rep's files and the callbacks for the calling thread;
 * undone by end_run. */
static void begin_run(rd_api_result *r, const rd_api_run_opts *o, run_ctx *rc)
{
    rc->o = o;
    rd_capture cap = {.fn = api_result_capture, .ctx = r, .files = o->outdir != NULL};
    rd_capture_set(&cap);
    rd_interrupt_set_cancel(o->cancel ? on_cancel : NULL, rc);
}

static void end_run(void)
{
    rd_capture_set(NULL);
    rd_interrupt_set_cancel(NULL, NULL);
}

/* The status code of a finished run, as rd_run's loop decides it. */
static int settle_status(rd_an_report *rep, int rc, bool cancelled)
{
    if (rc != RD_OK && rc != RD_EINTR && rep->status[0] == 'o')
        rd_report_fail(rep, "%s", rd_strerror(rc));
    if ((rc == RD_EINTR || cancelled) && rep->status[0] == 'o')
        rep->status = "partial";
    if (rep->status[0] == 'f')
        return rc != RD_OK && rc != RD_EINTR ? rc : RD_ESOLVER;
    return rep->status[0] == 'p' ? RD_EINTR : RD_OK;
}

static int run_node(rd_api_model *m, const rd_node *an, const rd_api_run_opts *opts,
                    rd_api_result **out)
{
    static const rd_api_run_opts none = {0};
    const rd_api_run_opts *o = opts ? opts : &none;
    const rd_analysis_type *t = rd_analysis_find(rd_an_string(an, "type", ""));
    if (!t) {
        rd_node_error(&m->d, an, "analysis needs a known 'type'");
        return RD_EINVAL;
    }
    run_ctx rc;
    rd_run_opts ro = {.netlist_path = m->model->nl->path,
                      .types = rd_blocks_builtin(),
                      .outdir = o->outdir ? o->outdir : ".",
                      .ov = m->ov,
                      .nov = m->nset,
                      .no_plots = !(o->plots && o->outdir),
                      .quiet = true,
                      .sink = api_sink(m),
                      .progress = {.fn = o->progress ? on_progress : NULL, .ctx = &rc}};
    rc.o = o;
    rd_an_env env = {.m = m->model,
                     .nl = m->model->nl,
                     .opts = &ro,
                     .outdir = ro.outdir,
                     .plots = !ro.no_plots,
                     .quiet = true,
                     .sink = ro.sink,
                     .progress = ro.progress};
    void *cfg = NULL;
    if (t->parse(&env, an, &cfg, &m->d) != RD_OK || rd_diag_has_errors(&m->d)) {
        t->free_cfg(cfg);
        return RD_EINVAL;
    }
    rd_api_result *r = api_result_new(rd_an_string(an, "name", ""), t->name);
    if (!r) {
        t->free_cfg(cfg);
        return RD_ENOMEM;
    }
    if (env.plots)
        pthread_mutex_lock(&plot_lock);
    begin_run(r, o, &rc);
    double t0 = rd_wall_time();
    int code = t->run(&env, cfg, &r->rep);
    r->rep.wall_s = rd_wall_time() - t0;
    bool cancelled = rd_interrupted();
    end_run();
    if (env.plots)
        pthread_mutex_unlock(&plot_lock);
    t->free_cfg(cfg);
    code = settle_status(&r->rep, code, cancelled);
    if (r->rep.message)
        rd_diag_add(&m->d, RD_SEV_ERROR, NULL, 0, 0, "%s '%s': %s", t->name, r->rep.name,
                    r->rep.message);
    if (o->outdir) {
        char *sp = rd_path_join(o->outdir, "summary.json");
        if (!sp || rd_summary_write(sp, &ro, m->model, &m->d, &r->rep, 1) != RD_OK)
            code = code == RD_OK ? RD_EIO : code;
        free(sp);
    }
    if (api_result_finish(r) != RD_OK) {
        rd_api_result_free(&r);
        return RD_ENOMEM;
    }
    *out = r;
    return code;
}

static bool not_loaded(rd_api_model *m, rd_api_result **out)
{
    *out = NULL;
    api_reset_diag(m);
    if (m->model)
        return false;
    rd_diag_add(&m->d, RD_SEV_ERROR, NULL, 0, 0, "no netlist is loaded");
    return true;
}

int rd_api_run(rd_api_model *m, const char *name, const rd_api_run_opts *opts, rd_api_result **out)
{
    if (not_loaded(m, out))
        return RD_EINVAL;
    const rd_netlist *nl = m->model->nl;
    const char *cands[257];
    size_t nc = 0;
    for (size_t i = 0; i < nl->nanalyses; i++) {
        const char *n = rd_an_string(nl->analyses[i], "name", "");
        if (strcmp(n, name) == 0)
            return run_node(m, nl->analyses[i], opts, out);
        if (nc < 256)
            cands[nc++] = n;
    }
    cands[nc] = NULL;
    const char *sug = rd_suggest(name, cands);
    rd_diag_add(&m->d, RD_SEV_ERROR, nl->path, 0, 0, "no analysis named '%s'%s%s%s", name,
                sug ? "; did you mean '" : "", sug ? sug : "", sug ? "'?" : "");
    return RD_EINVAL;
}

int rd_api_run_spec(rd_api_model *m, const char *text, size_t len, const rd_api_run_opts *opts,
                    rd_api_result **out)
{
    if (not_loaded(m, out))
        return RD_EINVAL;
    rd_node *an = rd_yaml_load_string("<analysis>", text, len, &m->d);
    if (!an)
        return RD_EINVAL;
    int rc = RD_EINVAL;
    if (an->kind != RD_NODE_MAP)
        rd_node_error(&m->d, an, "an analysis is a mapping: {name: ..., type: ..., ...}");
    else if (!rd_node_get(an, "name"))
        rd_node_error(&m->d, an, "analysis needs a 'name'");
    else
        rc = run_node(m, an, opts, out);
    rd_node_free(&an);
    return rc;
}

/* ---- fits ---- */

static int fit_values(rd_api_result *r, const rd_fit_app *a)
{
    int rc = RD_OK;
    const rd_fit_result *res = &a->res;
    for (size_t k = 0; rc == RD_OK && k < a->prob.np; k++) {
        const rd_fit_param *p = &a->prob.p[k];
        char key[RD_FIT_NAME_LEN + 16];
        rc = rd_report_num(&r->rep, p->name, p->value, p->unit);
        snprintf(key, sizeof key, "%s_stderr", p->name);
        if (rc == RD_OK)
            rc = rd_report_num(&r->rep, key, p->stderr_, p->unit);
    }
    if (rc == RD_OK)
        rc = rd_report_num(&r->rep, "cost", res->cost, "Pa^2");
    if (rc == RD_OK)
        rc = rd_report_num(&r->rep, "rms", res->rms, "Pa");
    if (rc == RD_OK)
        rc = rd_report_num(&r->rep, "max_residual", res->max_residual, "Pa");
    if (rc == RD_OK)
        rc = rd_report_num(&r->rep, "r2", res->r2, NULL);
    if (rc == RD_OK)
        rc = rd_report_num(&r->rep, "iterations", res->iterations, NULL);
    if (rc == RD_OK)
        rc = rd_report_str(&r->rep, "converged", res->converged ? "true" : "false");
    if (rc == RD_OK)
        rc = rd_report_str(&r->rep, "termination", res->termination);
    return rc;
}

int rd_api_fit(rd_api_model *m, const char *spec_path, const rd_api_run_opts *opts,
               rd_api_result **out)
{
    static const rd_api_run_opts none = {0};
    const rd_api_run_opts *o = opts ? opts : &none;
    *out = NULL;
    api_reset_diag(m);
    rd_api_result *r = api_result_new("fit", "fit");
    if (!r)
        return RD_ENOMEM;
    rd_fit_app_opts fo = {.spec_path = spec_path,
                          .outdir = o->outdir ? o->outdir : ".",
                          .sink = api_sink(m),
                          .no_plots = !(o->plots && o->outdir)};
    rd_fit_app a;
    run_ctx rc;
    pthread_mutex_lock(&fit_lock);
    if (!fo.no_plots)
        pthread_mutex_lock(&plot_lock);
    begin_run(r, o, &rc);
    double t0 = rd_wall_time();
    int code = rd_fit_app_run(&fo, &a);
    r->rep.wall_s = rd_wall_time() - t0;
    end_run();
    if (!fo.no_plots)
        pthread_mutex_unlock(&plot_lock);
    pthread_mutex_unlock(&fit_lock);
    if (code == RD_EINVAL) {
        rd_fit_app_free(&a);
        rd_api_result_free(&r);
        return RD_EINVAL;
    }
    if (a.fitted && fit_values(r, &a) != RD_OK)
        code = RD_ENOMEM;
    if (code != RD_OK)
        rd_report_fail(&r->rep, "%s", rd_strerror(code));
    else if (!a.res.converged)
        rd_report_warn(&r->rep, NULL, "the fit did not converge (%s)", a.res.reason);
    rd_fit_app_free(&a);
    if (api_result_finish(r) != RD_OK) {
        rd_api_result_free(&r);
        return RD_ENOMEM;
    }
    *out = r;
    return code;
}
