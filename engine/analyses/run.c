/* run.c - `rotordyn run|check|mrd`: load, build, parse, run, summarise. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/an_common.h"
#include "analyses/analysis.h"
#include "analyses/points.h"
#include "base/fileio.h"
#include "base/interrupt.h"
#include "io/json.h"
#include "base/rd_status.h"
#include "analyses/report.h"
#include "analyses/rotor_draw.h"
#include "analyses/summary.h"
#include "solvers/mpi_ranks.h"

typedef struct planned {
    const rd_node *an;
    const rd_analysis_type *type;
    void *cfg;
    bool selected;
} planned;

static bool is_selected(const rd_run_opts *o, const rd_node *an)
{
    const char *name = rd_an_string(an, "name", "");
    const char *type = rd_an_string(an, "type", "");
    if (o->only_type && strcmp(type, o->only_type) != 0)
        return false;
    if (o->nonly == 0)
        return true;
    for (size_t i = 0; i < o->nonly; i++)
        if (strcmp(o->only[i], name) == 0)
            return true;
    return false;
}

/* --analysis names that match no analysis are input errors. */
static int check_selection(const rd_run_opts *o, const rd_netlist *nl, rd_diag *d)
{
    int rc = RD_OK;
    for (size_t i = 0; i < o->nonly; i++) {
        bool found = false;
        const char *cands[256];
        size_t nc = 0;
        for (size_t k = 0; k < nl->nanalyses; k++) {
            const char *name = rd_an_string(nl->analyses[k], "name", "");
            found |= strcmp(name, o->only[i]) == 0;
            if (nc < 255)
                cands[nc++] = name;
        }
        cands[nc] = NULL;
        if (!found) {
            const char *sug = rd_suggest(o->only[i], cands);
            rd_diag_add(d, RD_SEV_ERROR, nl->path, 0, 0,
                        "--analysis %s: no analysis of that name%s%s%s", o->only[i],
                        sug ? "; did you mean '" : "", sug ? sug : "", sug ? "'?" : "");
            rc = RD_EINVAL;
        }
    }
    return rc;
}

/* --report TEMPLATE is read before anything runs, so a missing or
 * non-regular template is an input error found by check, not after the run. */
static int check_report_template(const rd_run_opts *o, rd_diag *d)
{
    const char *why = NULL;
    FILE *fp = o->report ? rd_file_open_input(o->report, &why) : NULL;
    if (fp)
        fclose(fp);
    if (!o->report || fp)
        return RD_OK;
    rd_diag_add(d, RD_SEV_ERROR, o->report, 0, 0, "--report: cannot read the template: %s", why);
    return RD_EINVAL;
}

static int parse_all(const rd_an_env *env, planned *p, size_t n, rd_diag *d)
{
    int rc = RD_OK;
    for (size_t i = 0; i < n; i++) {
        const rd_node *an = env->nl->analyses[i];
        p[i].an = an;
        p[i].type = rd_analysis_find(rd_an_string(an, "type", ""));
        p[i].selected = is_selected(env->opts, an);
        if (!p[i].type) /* reported by the netlist loader */
            continue;
        if (p[i].type->parse(env, an, &p[i].cfg, d) != RD_OK)
            rc = RD_EINVAL;
    }
    return rc;
}

static int run_planned(const rd_an_env *env, planned *p, size_t n, rd_an_report *reps, size_t *nrep)
{
    int exit_code = 0;
    *nrep = 0;
    for (size_t i = 0; i < n; i++) {
        if (!p[i].selected || !p[i].type)
            continue;
        rd_an_report *r = &reps[(*nrep)++];
        if (rd_report_init(r, rd_an_string(p[i].an, "name", ""), p[i].type->name) != RD_OK) {
            rd_report_free(r);
            (*nrep)--;
            exit_code = 1;
            break;
        }
        double t0 = rd_wall_time();
        int rc = p[i].type->run(env, p[i].cfg, r);
        r->wall_s = rd_wall_time() - t0;
        if (rc != RD_OK && rc != RD_EINTR && r->status[0] == 'o')
            rd_report_fail(r, "%s", rd_strerror(rc));
        if (r->status[0] == 'f')
            exit_code = 1;
        if (env->opts->on_report)
            env->opts->on_report(env->opts->report_ctx, r);
        if (rd_interrupted()) {
            if (r->status[0] == 'o')
                r->status = "partial";
            rd_sink_emit(&env->sink, RD_SEV_INFO, NULL, 0, 0,
                         "interrupted; results so far are kept");
            break;
        }
    }
    return exit_code;
}

int rd_run(const rd_run_opts *o)
{
    /* A rank > 0 of an MPI job loads the netlist as rank 0 does, then only
     * runs the points rank 0 sends it (points.h): it tells nothing and writes
     * nothing else. */
    rd_run_opts worker;
    bool serve = rd_ranks_rank() > 0;
    if (serve) {
        worker = *o;
        worker.sink = (rd_sink){0};
        worker.progress = (rd_progress_sink){0};
        worker.on_report = NULL;
        worker.counts = NULL;
        worker.report = NULL;
        worker.quiet = true;
        o = &worker;
    }
    rd_diag d, bw; /* bw: the build's warnings, kept for summary.json */
    rd_diag_init(&d);
    rd_diag_init(&bw);
    int code = 2;
    planned *p = NULL;
    rd_an_report *reps = NULL;
    /* Every stage runs whatever the errors of the stages before it (a broken
     * netlist, a broken model), each leaving out only what depends on an
     * object in error, so that one check reports every error of the file. */
    rd_netlist *nl =
        rd_netlist_load_all(o->netlist_path, o->types, rd_analysis_names(), o->ov, o->nov, &d);
    rd_model *m = NULL;
    if (nl) {
        check_selection(o, nl, &d);
        m = rd_model_build_all(nl, &d); /* takes nl */
    }
    if (!m)
        goto out;
    rd_an_env env = {.m = m,
                     .nl = m->nl,
                     .opts = o,
                     .outdir = o->outdir ? o->outdir : "out",
                     .plots = !o->no_plots,
                     .quiet = o->quiet,
                     .sink = o->sink,
                     .progress = o->progress};
    size_t na = m->nl->nanalyses;
    p = calloc(na + 1, sizeof(*p));
    reps = calloc(na + 1, sizeof(*reps));
    if (!p || !reps)
        goto out;
    int prc = parse_all(&env, p, na, &d);
    if (check_report_template(o, &d) != RD_OK || prc != RD_OK || rd_diag_has_errors(&d))
        goto out;
    rd_sink_diag(&o->sink, &d); /* warnings */
    bw = d;
    rd_diag_init(&d);
    if (o->counts)
        *o->counts = (rd_run_counts){m->nblocks, m->nnets, m->ndof, na};
    if (o->check_only) {
        code = 0;
        goto out;
    }
    if (serve) {
        code = 0;
        goto out;
    }
    size_t nrep = 0;
    if (rd_out_confine(env.outdir) != RD_OK)
        goto out;
    rd_interrupt_install();
    code = run_planned(&env, p, na, reps, &nrep);
    rd_interrupt_uninstall();
    char *sp = rd_path_join(env.outdir, "summary.json");
    if (!sp || rd_summary_write(sp, o, m, &bw, reps, nrep) != RD_OK)
        code = code ? code : 1;
    else if (!o->quiet)
        rd_sink_emit(&o->sink, RD_SEV_INFO, NULL, 0, 0, "summary in %s", sp);
    free(sp);
    /* every report shows the rotor (the figure of `rotordyn draw`) */
    if (o->report && env.plots && rd_report_init(&reps[nrep], "geometry", "geometry") == RD_OK) {
        if (rd_an_plot_geometry(&env, &reps[nrep]) == RD_OK)
            nrep++;
        else
            rd_report_free(&reps[nrep]);
    }
    if (o->report && rd_report_write(o->report, env.outdir, reps, nrep, &o->sink) != RD_OK) {
        code = code ? code : 1;
    } else if (o->report) {
        rd_report_html_opts ho = {m->nl->title, o->netlist_path, o->ov, o->nov};
        int hrc = rd_report_html(env.outdir, reps, nrep, &ho, &o->sink);
        if (hrc != RD_OK && hrc != RD_EUNSUP)
            code = code ? code : 1;
    }
out:
    if (serve) {
        rd_interrupt_install(); /* a point's process stops at SIGINT like any run */
        rd_points_serve(o, o->outdir ? o->outdir : "out", !o->no_plots);
        rd_interrupt_uninstall();
    } else {
        rd_points_release();
    }
    rd_sink_diag(&o->sink, &d);
    size_t told = d.nerrors - d.nrepeated;
    if (code == 2 && rd_diag_has_errors(&d))
        rd_sink_emit(&o->sink, RD_SEV_INFO, NULL, 0, 0, "%zu error%s; nothing was run", told,
                     told == 1 ? "" : "s");
    for (size_t i = 0; p && m && i < m->nl->nanalyses; i++)
        if (p[i].type && p[i].cfg)
            p[i].type->free_cfg(p[i].cfg);
    for (size_t i = 0; reps && m && i <= m->nl->nanalyses; i++) /* + the geometry */
        rd_report_free(&reps[i]);
    free(p);
    free(reps);
    rd_model_free(&m);
    rd_diag_free(&d);
    rd_diag_free(&bw);
    rd_out_confine(NULL);
    return code;
}
