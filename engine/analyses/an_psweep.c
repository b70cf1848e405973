/* an_psweep.c - the `parameter_sweep` analysis (netlist-schema §7): run a
 * wrapped analysis once per value of a top-level parameter and tabulate its
 * results (e.g. peak_speed and peak_amplitude vs the MRD current: Fig. 12).
 *
 * Each point reloads the netlist with `--set PARAM=VALUE` added, so every
 * block that refers to $PARAM (directly or through like:) follows it, and runs
 * in its own forked process (`jobs` at a time [2]); its files go to
 * DIR/NAME/PARAM=VALUE/ and its report comes back through a pipe
 * (rd_report_encode, with every length written). A stopped
 * sweep (Ctrl-C, or the test hook RD_PSWEEP_STOP_AFTER=k) keeps every finished
 * point and is marked partial. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "analyses/an_common.h"
#include "analyses/analysis.h"
#include "base/fileio.h"
#include "base/interrupt.h"
#include "base/progress.h"
#include "base/rd_status.h"
#include "base/rd_string.h"

typedef struct ps_cfg {
    const rd_node *an;
    char *param;
    char unit[96];
    double *values;
    size_t nvalues;
    int jobs;
    char *file;
} ps_cfg;

static const char *const ps_keys[] = {"parameter", "values", "analysis", "jobs", NULL};

static void ps_free(void *p)
{
    ps_cfg *c = p;
    if (!c)
        return;
    free(c->param);
    free(c->values);
    free(c->file);
    free(c);
}

/* Dimension and SI unit name of a parameter's written value ("0.3 A"). */
static rd_dim param_dim(const rd_netlist *nl, const rd_node *v, char *unit, size_t len)
{
    const rd_node *r = rd_netlist_resolve(nl, v, NULL);
    const char *t = r ? r->text : v->text;
    char *end = NULL;
    strtod(t, &end);
    while (end && *end == ' ')
        end++;
    double f;
    rd_dim d = RD_DIMLESS;
    if (end && *end)
        rd_unit_parse(end, &f, &d, NULL, NULL);
    char name[80];
    rd_dim_name(d, name, sizeof(name));
    const char *lb = strchr(name, '['), *rb = lb ? strchr(lb, ']') : NULL;
    if (lb && rb)
        snprintf(unit, len, "%.*s", (int)(rb - lb - 1), lb + 1);
    else
        snprintf(unit, len, "%s", rd_dim_eq(d, RD_DIMLESS) ? "1" : name);
    return d;
}

static int ps_parse(const rd_an_env *env, const rd_node *an, void **out, rd_diag *d)
{
    ps_cfg *c = calloc(1, sizeof(*c));
    if (!c)
        return RD_ENOMEM;
    *out = c;
    c->an = an;
    int rc = rd_an_check_keys(an, ps_keys, d);
    const char *name = rd_an_string(an, "parameter", NULL);
    const rd_netlist_param *par = NULL;
    const char *cands[256];
    size_t nc = 0;
    for (size_t i = 0; i < env->nl->nparams; i++) {
        if (name && strcmp(env->nl->params[i].name, name) == 0)
            par = &env->nl->params[i];
        if (nc < 255)
            cands[nc++] = env->nl->params[i].name;
    }
    cands[nc] = NULL;
    if (!par) {
        const char *sug = name ? rd_suggest(name, cands) : NULL;
        rd_node_error(d, rd_node_get(an, "parameter") ? rd_node_get(an, "parameter") : an,
                      "parameter_sweep: '%s' is not a top-level parameter%s%s%s",
                      name ? name : "(missing)", sug ? "; did you mean '" : "", sug ? sug : "",
                      sug ? "'?" : "");
        return RD_EINVAL;
    }
    c->param = rd_strdup(name);
    if (!c->param)
        return RD_ENOMEM;
    rd_dim dim = param_dim(env->nl, par->value, c->unit, sizeof(c->unit));
    rc |= rd_an_values(env, an, "values", dim, true, &c->values, &c->nvalues, d);
    double jobs = 2;
    rc |= rd_an_quantity(env, an, "jobs", RD_DIMLESS, false, 2, &jobs, NULL, d);
    c->jobs = jobs >= 1 && jobs <= 64 ? (int)jobs : 2;
    const rd_node *inner = rd_node_get(an, "analysis");
    const rd_analysis_type *t = inner ? rd_analysis_find(rd_an_string(inner, "type", "")) : NULL;
    if (!inner || inner->kind != RD_NODE_MAP || !t || strcmp(t->name, "parameter_sweep") == 0) {
        rd_node_error(d, inner ? inner : an,
                      "parameter_sweep needs `analysis:` with a type other than parameter_sweep");
        rc = RD_EINVAL;
    } else {
        void *cfg = NULL; /* validate the wrapped analysis now, so `check` sees its errors */
        rc |= t->parse(env, inner, &cfg, d);
        if (cfg)
            t->free_cfg(cfg);
    }
    c->file = rd_an_outfile(env, an, "parameter_sweep.csv");
    return rc == RD_OK && c->file ? RD_OK : RD_EINVAL;
}

static int write_full(int fd, const void *buf, size_t n)
{
    size_t put = 0;
    while (put < n) {
        ssize_t w = write(fd, (const char *)buf + put, n - put);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        put += (size_t)w;
    }
    return 0;
}

/* send_report - the encoded report behind its length (a uint64_t). An
 * unencodable report sends nothing: the parent sees a failed point. */
static void send_report(int fd, const rd_an_report *rep)
{
    char *buf = NULL;
    size_t len = 0;
    if (rd_report_encode(rep, &buf, &len) == RD_OK) {
        uint64_t n = len;
        if (write_full(fd, &n, sizeof(n)) == 0)
            write_full(fd, buf, len);
    }
    free(buf);
}

/* Child: reload with PARAM=VALUE, run the wrapped analysis, send the report. */
static void ps_child(const rd_an_env *env, const ps_cfg *c, double value, int fd)
{
    rd_an_report rep;
    rd_report_init(&rep, "", "");
    rep.status = "failed";
    size_t nov = env->opts->nov;
    rd_override *ov = calloc(nov + 1, sizeof(*ov));
    char val[64], dir[1024];
    snprintf(val, sizeof(val), "%.17g", value);
    for (size_t i = 0; ov && i < nov; i++)
        ov[i] = env->opts->ov[i];
    if (ov)
        ov[nov] = (rd_override){.target = c->param, .value = val};
    rd_diag d;
    rd_diag_init(&d);
    rd_netlist *nl = ov ? rd_netlist_load(env->nl->path, env->nl->types, env->nl->analysis_types,
                                          ov, nov + 1, &d)
                        : NULL;
    rd_model *m = nl ? rd_model_build(nl, &d) : NULL;
    const rd_node *outer = NULL;
    for (size_t i = 0; m && i < m->nl->nanalyses; i++)
        if (strcmp(rd_an_string(m->nl->analyses[i], "name", ""), rd_an_string(c->an, "name", "")) ==
            0)
            outer = m->nl->analyses[i];
    const rd_node *inner = outer ? rd_node_get(outer, "analysis") : NULL;
    const rd_analysis_type *t = inner ? rd_analysis_find(rd_an_string(inner, "type", "")) : NULL;
    snprintf(dir, sizeof(dir), "%s/%s/%s=%g", env->outdir, rd_an_string(c->an, "name", "sweep"),
             c->param, value);
    rd_an_env e2 = *env;
    e2.m = m;
    e2.nl = m ? m->nl : NULL;
    e2.outdir = dir;
    e2.quiet = true;
    e2.progress = (rd_progress_sink){0}; /* the parent reports the points */
    void *cfg = NULL;
    if (t && t->parse(&e2, inner, &cfg, &d) == RD_OK) {
        free(rep.type);
        rep.type = rd_strdup(t->name);
        rep.status = "ok";
        t->run(&e2, cfg, &rep);
    } else {
        rd_report_fail(&rep, "could not set up the point %s=%g", c->param, value);
    }
    if (cfg)
        t->free_cfg(cfg);
    send_report(fd, &rep);
    rd_report_free(&rep);
    rd_model_free(&m);
    rd_diag_free(&d);
    free(ov);
}

static int read_full(int fd, void *buf, size_t n)
{
    size_t got = 0;
    while (got < n) {
        ssize_t r = read(fd, (char *)buf + got, n - got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            return -1;
        got += (size_t)r;
    }
    return 0;
}

typedef struct ps_point {
    pid_t pid;
    int fd;
    bool done, ok;
    rd_an_report rep;
} ps_point;

/* receive_report - the report send_report wrote, into *rep; false when the
 * point's process sent none (it crashed) or sent something else. */
static bool receive_report(int fd, rd_an_report *rep)
{
    uint64_t n = 0;
    if (read_full(fd, &n, sizeof(n)) != 0 || n > SIZE_MAX - 1)
        return false;
    char *buf = malloc((size_t)n + 1);
    bool ok =
        buf && read_full(fd, buf, (size_t)n) == 0 && rd_report_decode(buf, (size_t)n, rep) == RD_OK;
    free(buf);
    return ok;
}

static void collect(ps_point *pt)
{
    pt->ok = receive_report(pt->fd, &pt->rep);
    if (!pt->ok)
        pt->rep.status = "failed";
    close(pt->fd);
    int st;
    waitpid(pt->pid, &st, 0);
    pt->done = true;
}

static int write_table(const rd_an_env *env, const ps_cfg *c, ps_point *pts, rd_an_report *rep)
{
    const rd_an_report *first = NULL;
    for (size_t i = 0; i < c->nvalues && !first; i++)
        if (pts[i].ok)
            first = &pts[i].rep;
    rd_afile f;
    int rc = rd_afile_open(&f, c->file, &env->sink);
    if (rc != RD_OK)
        return rc;
    fprintf(f.fp, "%s[%s]", c->param, c->unit);
    for (size_t k = 0; first && k < first->nres; k++)
        fprintf(f.fp, first->res[k].is_str || !first->res[k].unit[0] ? ",%s" : ",%s[%s]",
                first->res[k].key, first->res[k].unit);
    fprintf(f.fp, ",status\n");
    for (size_t i = 0; i < c->nvalues; i++) {
        if (!pts[i].done)
            continue;
        fprintf(f.fp, "%.10g", c->values[i]);
        for (size_t k = 0; first && k < first->nres; k++) {
            const rd_report_value *v = NULL;
            for (size_t j = 0; pts[i].ok && j < pts[i].rep.nres; j++)
                if (strcmp(pts[i].rep.res[j].key, first->res[k].key) == 0)
                    v = &pts[i].rep.res[j];
            if (!v)
                fprintf(f.fp, ",");
            else if (v->is_str)
                fprintf(f.fp, ",%s", v->str);
            else
                fprintf(f.fp, ",%.10g", v->num);
        }
        fprintf(f.fp, ",%s\n", pts[i].rep.status);
    }
    rc = rd_afile_commit(&f);
    if (rc == RD_OK)
        rd_report_add_file(rep, c->file, "parameter_sweep");
    return rc;
}

static int ps_run(const rd_an_env *env, void *p, rd_an_report *rep)
{
    ps_cfg *c = p;
    ps_point *pts = calloc(c->nvalues + 1, sizeof(*pts));
    if (!pts)
        return RD_ENOMEM;
    const char *hook = getenv("RD_PSWEEP_STOP_AFTER");
    long stop_after = hook ? strtol(hook, NULL, 10) : -1;
    size_t next = 0, running = 0, finished = 0;
    rd_progress prog;
    rd_progress_start(&prog, &env->progress, rd_an_string(c->an, "name", "parameter_sweep"),
                      (double)c->nvalues, "points");
    fflush(NULL);
    while ((next < c->nvalues && !rd_interrupted()) || running > 0) {
        while (running < (size_t)c->jobs && next < c->nvalues && !rd_interrupted()) {
            int fds[2];
            if (pipe(fds) != 0)
                break;
            pid_t pid = fork();
            if (pid == 0) {
                close(fds[0]);
                ps_child(env, c, c->values[next], fds[1]);
                close(fds[1]);
                _exit(0);
            }
            close(fds[1]);
            if (pid < 0) {
                close(fds[0]);
                break;
            }
            pts[next].pid = pid;
            pts[next].fd = fds[0];
            next++;
            running++;
        }
        /* wait for the oldest running point (results arrive in order) */
        for (size_t i = 0; i < next; i++)
            if (pts[i].pid && !pts[i].done) {
                collect(&pts[i]);
                running--;
                finished++;
                rd_progress_update(&prog, (double)finished);
                if (stop_after >= 0 && (long)finished >= stop_after)
                    rd_interrupt_request();
                break;
            }
        if (running == 0 && next == 0)
            break;
    }
    rd_progress_finish(&prog);
    bool partial = finished < c->nvalues;
    for (size_t i = 0; i < c->nvalues; i++)
        if (pts[i].done && pts[i].rep.status[0] == 'f')
            rd_report_fail(rep, "point %s=%g failed: %s", c->param, c->values[i],
                           pts[i].rep.message ? pts[i].rep.message : "");
    int rc = write_table(env, c, pts, rep);
    if (partial && rep->status[0] == 'o')
        rep->status = "partial";
    rd_report_num(rep, "points_done", (double)finished, "");
    if (rc == RD_OK)
        rd_an_plot(env, c->an, c->file, "parameter_sweep", rep);
    for (size_t i = 0; i < c->nvalues; i++)
        rd_report_free(&pts[i].rep);
    free(pts);
    return rc == RD_OK && partial ? RD_EINTR : rc;
}

const rd_analysis_type rd_analysis_parameter_sweep = {
    .name = "parameter_sweep",
    .keys = ps_keys,
    .parse = ps_parse,
    .run = ps_run,
    .free_cfg = ps_free,
    .doc = "any analysis over a top-level parameter, points in parallel processes",
};
