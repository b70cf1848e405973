/* an_control_compare.c - the `control_compare` analysis (netlist-schema §9,
 * control_compare; docs/control.md): the run-ups of several control
 * strategies, each a point of an earlier parameter_sweep of a `runup` or a
 * `current_schedule` (whose run-up at its result, FILE_runup.csv, is read),
 * side by side. From the files those analyses wrote it makes
 *   NAME.csv          the table of metrics, a row per strategy: peak vibration
 *                     amplitude and its speed, time above the limit, max and
 *                     RMS damper current, coil energy, max support force, J
 *                     (where the point has one: current_schedule's result)
 *   NAME_traces.csv   strategy, speed, amplitude, current at every output row
 *                     (kind control_compare: envelopes and currents against
 *                     speed, two panels sharing the speed axis)
 * Nothing is simulated again. The amplitude drawn is the peak hold of the
 * node's radius over the last revolution (the envelope of a whirl). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/an_common.h"
#include "analyses/analysis.h"
#include "base/fileio.h"
#include "base/rd_math.h"
#include "base/rd_status.h"
#include "base/rd_string.h"
#include "io/csv.h"

#define CC_MAX_CASES 16

typedef struct cc_case {
    const char *name, *label;
    const rd_node *at; /* the case's entry (errors at run time) */
    char *sweep_csv;   /* the sweep's table */
    char *dir;         /* OUTDIR/SWEEP: its points' folders are PARAM=VALUE below */
    const char *param; /* the swept parameter */
    char file[160];    /* the point's trace, relative to its folder */
    bool best, has_pt; /* point: best (smallest peak amplitude) | a value */
    double point;      /* the parameter value of the point */
    rd_speed sp;       /* the run-up's speed profile */
    char col[3][160];  /* trace columns: x, y, current ("name[unit]") */
} cc_case;

typedef struct cc_cfg {
    const rd_node *an;
    cc_case c[CC_MAX_CASES];
    size_t n;
    char *file, *traces;
} cc_cfg;

static const char *const cc_keys[] = {"cases", "current", NULL};
static const char *const case_keys[] = {"name", "label", "analysis", "point", "current", NULL};

static void cc_free(void *p)
{
    cc_cfg *c = p;
    if (!c)
        return;
    for (size_t i = 0; i < c->n; i++) {
        free(c->c[i].sweep_csv);
        free(c->c[i].dir);
    }
    free(c->file);
    free(c->traces);
    free(c);
}

/* The earlier analysis named `name` (before entry `self`), or NULL. */
static const rd_node *earlier(const rd_an_env *env, const rd_node *self, const char *name)
{
    for (size_t i = 0; i < env->nl->nanalyses && env->nl->analyses[i] != self; i++)
        if (strcmp(rd_an_string(env->nl->analyses[i], "name", ""), name) == 0)
            return env->nl->analyses[i];
    return NULL;
}

static void col_name(char *out, const rd_signal *s)
{
    snprintf(out, 160, "%s[%s]", s->name, s->unit);
}

/* The run-up inside the sweep: its speed, node and trace file. */
static int parse_inner(const rd_an_env *env, const rd_node *sw, const rd_node *inner, cc_case *k,
                       rd_diag *d)
{
    const char *type = rd_an_string(inner, "type", "");
    bool sched = strcmp(type, "current_schedule") == 0;
    if (!sched && strcmp(type, "runup") != 0) {
        rd_node_error(d, k->at,
                      "case '%s': analysis '%s' sweeps a %s; a runup or a "
                      "current_schedule is needed",
                      k->name, rd_an_string(sw, "name", ""), type);
        return RD_EINVAL;
    }
    rd_signal *node = NULL;
    size_t nn = 0;
    int rc = rd_an_speed(env, inner, "speed", &k->sp, d);
    rc |= rd_an_node(env, inner, &node, &nn, d);
    if (rc == RD_OK && (nn != 2 || !(k->sp.rate != 0))) {
        rd_node_error(d, k->at, "case '%s': the run-up needs a ramp and a node x, y", k->name);
        rc = RD_EINVAL;
    }
    if (rc == RD_OK) {
        col_name(k->col[0], &node[0]);
        col_name(k->col[1], &node[1]);
    }
    free(node);
    const char *f = rd_an_string(inner, "file", sched ? "current_schedule.csv" : "runup.csv");
    char *tf = sched ? rd_an_sibling(f, "_runup") : rd_strdup(f);
    if (!tf)
        return RD_ENOMEM;
    snprintf(k->file, sizeof k->file, "%s", tf);
    free(tf);
    return rc;
}

/* One entry of `cases:` {name, label, analysis, point, current}. */
static int parse_case(const rd_an_env *env, const rd_node *an, const rd_node *e, cc_case *k,
                      rd_diag *d)
{
    k->at = e;
    if (e->kind != RD_NODE_MAP) {
        rd_node_error(d, e, "a case is {name, label, analysis, point, current}");
        return RD_EINVAL;
    }
    int rc = rd_node_check_keys(e, case_keys, "a control_compare case", d) ? RD_EINVAL : RD_OK;
    k->name = rd_an_string(e, "name", NULL);
    const char *aname = rd_an_string(e, "analysis", NULL);
    if (!k->name || !aname) {
        rd_node_error(d, e, "a case needs name: and analysis: (an earlier parameter_sweep)");
        return RD_EINVAL;
    }
    k->label = rd_an_string(e, "label", k->name);
    if (strpbrk(k->label, ",\"\n")) { /* a cell of the CSVs, a column of the table */
        rd_node_error(d, rd_node_get(e, "label"), "label: no comma, quote or line break");
        rc = RD_EINVAL;
    }
    const rd_node *sw = earlier(env, an, aname);
    const rd_node *inner = sw ? rd_node_get(sw, "analysis") : NULL;
    if (!sw || strcmp(rd_an_string(sw, "type", ""), "parameter_sweep") != 0 || !inner) {
        rd_node_error(d, rd_node_get(e, "analysis"),
                      "case '%s': '%s' is not a parameter_sweep listed before this analysis",
                      k->name, aname);
        return RD_EINVAL;
    }
    k->param = rd_an_string(sw, "parameter", "");
    k->sweep_csv = rd_an_outfile(env, sw, "parameter_sweep.csv");
    k->dir = rd_path_join(env->outdir, aname);
    const rd_node *pt = rd_node_get(e, "point");
    k->best = pt && pt->kind == RD_NODE_SCALAR && strcmp(pt->text, "best") == 0;
    if (pt && !k->best) {
        char *end = NULL;
        k->point = pt->kind == RD_NODE_SCALAR ? strtod(pt->text, &end) : NAN;
        k->has_pt = end && *end == '\0' && isfinite(k->point);
        if (!k->has_pt) {
            rd_node_error(d, pt, "point: a value of '%s' (as in values:) or best", k->param);
            rc = RD_EINVAL;
        }
    }
    const rd_node *cn =
        rd_node_get(e, "current") ? rd_node_get(e, "current") : rd_node_get(an, "current");
    rd_signal is;
    if (!cn || cn->kind != RD_NODE_SCALAR) {
        rd_node_error(d, cn ? cn : e, "case '%s': current: the signal of the damper current",
                      k->name);
        rc = RD_EINVAL;
    } else {
        rd_diag_at at = {cn->file, cn->line, cn->col, "current: ", NULL};
        if (rd_signal_parse(env->m, cn->text, &is, d, &at) == RD_OK)
            col_name(k->col[2], &is);
        else
            rc = RD_EINVAL;
    }
    rc |= parse_inner(env, sw, inner, k, d);
    return rc | (k->sweep_csv && k->dir ? RD_OK : RD_ENOMEM);
}

static int cc_parse(const rd_an_env *env, const rd_node *an, void **out, rd_diag *d)
{
    cc_cfg *c = calloc(1, sizeof(*c));
    if (!c)
        return RD_ENOMEM;
    *out = c;
    c->an = an;
    int rc = rd_an_check_keys(an, cc_keys, d);
    const rd_node *cs = rd_node_get(an, "cases");
    if (!cs || cs->kind != RD_NODE_SEQ || cs->n == 0 || cs->n > CC_MAX_CASES) {
        rd_node_error(d, cs ? cs : an,
                      "control_compare needs cases: a list of 1 to %d "
                      "{name, label, analysis, point, current}",
                      CC_MAX_CASES);
        return RD_EINVAL;
    }
    for (size_t i = 0; i < cs->n; i++, c->n++) {
        rc |= parse_case(env, an, cs->items[i], &c->c[i], d);
        for (size_t j = 0; j < i && c->c[i].name; j++)
            if (c->c[j].name && strcmp(c->c[j].name, c->c[i].name) == 0) {
                rd_node_error(d, rd_node_get(cs->items[i], "name"), "case name '%s' repeated",
                              c->c[i].name);
                rc = RD_EINVAL;
            }
    }
    c->file = rd_an_outfile(env, an, "control_compare.csv");
    c->traces = c->file ? rd_an_sibling(c->file, "_traces") : NULL;
    return rc == RD_OK && c->traces ? RD_OK : RD_EINVAL;
}

/* ---- run: read what the sweeps wrote ---- */

/* The metrics a case takes from its sweep's row. */
enum { M_PEAK, M_PEAK_SPEED, M_ABOVE, M_IMAX, M_IRMS, M_COIL, M_FORCE, M_J, M_N };
static const struct {
    const char *prefix, *key, *unit;
    char how; /* '=': the column; '>': max over the columns PREFIX*; '+': their sum */
} metric[M_N] = {
    {"peak_amplitude[", "peak_amplitude", "m", '='},
    {"peak_speed[", "peak_speed", "rad/s", '='},
    {"time_above_limit[", "time_above_limit", "s", '='},
    {"current_max_", "current_max", "A", '>'},
    {"current_rms_", "current_rms", "A", '>'},
    {"coil_energy_", "coil_energy", "J", '+'},
    {"support_force_max_", "support_force_max", "N", '>'},
    {"J[", "J", "1", '='},
};

/* The row of case k in its sweep's table: the point's value, or the
 * smallest peak amplitude (best); its metrics into v (NAN when absent). */
static int case_row(const cc_case *k, const rd_csv *t, double *value, double *v, char *err,
                    size_t elen)
{
    int pc = -1;
    for (size_t j = 0; j < t->ncols; j++)
        if (strncmp(t->names[j], metric[M_PEAK].prefix, strlen(metric[M_PEAK].prefix)) == 0)
            pc = (int)j;
    long row = -1;
    double best = INFINITY;
    for (size_t r = 0; r < t->nrows; r++) {
        double x, a;
        if (!rd_csv_try_number(t, r, 0, &x))
            continue;
        if (k->best && pc >= 0 && rd_csv_try_number(t, r, (size_t)pc, &a) && a < best)
            best = a, row = (long)r;
        else if (!k->best && (!k->has_pt || fabs(x - k->point) <= 1e-9 * fmax(1, fabs(x))))
            if (row < 0)
                row = (long)r;
    }
    if (row < 0) {
        snprintf(err, elen, "case '%s': %s has no %s%s", k->name, t->path,
                 k->best ? "peak_amplitude column" : "row of that point", "");
        return RD_EINVAL;
    }
    rd_csv_try_number(t, (size_t)row, 0, value);
    for (int m = 0; m < M_N; m++) {
        v[m] = NAN;
        for (size_t j = 0; j < t->ncols; j++) {
            double x;
            if (strncmp(t->names[j], metric[m].prefix, strlen(metric[m].prefix)) != 0 ||
                !rd_csv_try_number(t, (size_t)row, j, &x))
                continue;
            if (metric[m].how == '=' || isnan(v[m]))
                v[m] = x;
            else
                v[m] = metric[m].how == '+' ? v[m] + x : fmax(v[m], x);
        }
    }
    return RD_OK;
}

/* The trace of case k (its point's run-up CSV) as rows of `traces`: the
 * speed of the ramp at each time, the peak hold of the node's radius over the
 * last revolution, the current. */
static int case_trace(const cc_case *k, const char *path, FILE *out, char *err, size_t elen)
{
    rd_csv t;
    rd_diag d;
    rd_diag_init(&d);
    int rc = rd_csv_read(path, &t, &d);
    rd_diag_free(&d);
    if (rc != RD_OK) {
        snprintf(err, elen, "case '%s': cannot read %s", k->name, path);
        return rc;
    }
    int tc = rd_csv_find(&t, "time[s]"), xc = rd_csv_find(&t, k->col[0]),
        yc = rd_csv_find(&t, k->col[1]), ic = rd_csv_find(&t, k->col[2]);
    double *tt = malloc((t.nrows + 1) * sizeof(double)),
           *r = malloc((t.nrows + 1) * sizeof(double));
    rc = tt && r ? RD_OK : RD_ENOMEM;
    if (rc == RD_OK && (tc < 0 || xc < 0 || yc < 0 || ic < 0)) {
        snprintf(err, elen, "case '%s': %s lacks a column of time[s], %s, %s, %s", k->name, path,
                 k->col[0], k->col[1], k->col[2]);
        rc = RD_EINVAL;
    }
    size_t from = 0;
    for (size_t i = 0; rc == RD_OK && i < t.nrows; i++) {
        double x = 0, y = 0, cur = 0, w, wd, phi;
        rd_csv_try_number(&t, i, (size_t)tc, &tt[i]);
        rd_csv_try_number(&t, i, (size_t)xc, &x);
        rd_csv_try_number(&t, i, (size_t)yc, &y);
        rd_csv_try_number(&t, i, (size_t)ic, &cur);
        r[i] = hypot(x, y);
        rd_speed_eval(&k->sp, tt[i], &w, &wd, &phi);
        double rev = 2 * M_PI / fmax(fabs(w), 1e-12), a = 0;
        while (from < i && tt[from] < tt[i] - rev)
            from++;
        for (size_t j = from; j <= i; j++)
            a = fmax(a, r[j]);
        fprintf(out, "%s,%.10g,%.10g,%.10g\n", k->label, w, a, cur);
    }
    free(tt);
    free(r);
    rd_csv_free(&t);
    return rc;
}

static void put_metrics(FILE *fp, const cc_case *k, const double *v)
{
    fprintf(fp, "%s", k->label);
    for (int m = 0; m < M_N; m++)
        fprintf(fp, ",%.10g", v[m]);
    fputc('\n', fp);
}

/* One case: its row of the metrics table, its report values KEY@NAME, its
 * rows of the traces. */
static int run_case(const cc_case *k, FILE *table, FILE *traces, rd_an_report *rep, char *err,
                    size_t elen)
{
    rd_csv t;
    rd_diag d;
    rd_diag_init(&d);
    int rc = rd_csv_read(k->sweep_csv, &t, &d);
    rd_diag_free(&d);
    if (rc != RD_OK) {
        snprintf(err, elen, "case '%s': cannot read %s", k->name, k->sweep_csv);
        return rc;
    }
    double value = 0, v[M_N];
    rc = case_row(k, &t, &value, v, err, elen);
    rd_csv_free(&t);
    if (rc != RD_OK)
        return rc;
    put_metrics(table, k, v);
    char key[200];
    for (int m = 0; m < M_N; m++)
        if (!isnan(v[m])) {
            snprintf(key, sizeof key, "%s@%s", metric[m].key, k->name);
            rd_report_num(rep, key, v[m], metric[m].unit);
        }
    snprintf(key, sizeof key, "%s@%s", k->param, k->name);
    rd_report_num(rep, key, value, "1");
    char *path = rd_asprintf("%s/%s=%g/%s", k->dir, k->param, value, k->file);
    rc = path ? case_trace(k, path, traces, err, elen) : RD_ENOMEM;
    free(path);
    return rc;
}

static int cc_run(const rd_an_env *env, void *p, rd_an_report *rep)
{
    cc_cfg *c = p;
    rd_afile ft, fr;
    int rc = rd_afile_open(&ft, c->file, &env->sink);
    if (rc != RD_OK)
        return rc;
    if ((rc = rd_afile_open(&fr, c->traces, &env->sink)) != RD_OK) {
        rd_afile_abort(&ft);
        return rc;
    }
    fputs("strategy", ft.fp);
    for (int m = 0; m < M_N; m++)
        fprintf(ft.fp, ",%s[%s]", metric[m].key, metric[m].unit);
    fputc('\n', ft.fp);
    fputs("strategy,speed[rad/s],amplitude[m],current[A]\n", fr.fp);
    char err[512] = "";
    for (size_t i = 0; rc == RD_OK && i < c->n; i++)
        rc = run_case(&c->c[i], ft.fp, fr.fp, rep, err, sizeof err);
    if (rc != RD_OK) {
        rd_afile_abort(&ft);
        rd_afile_abort(&fr);
        rd_report_fail(rep, "control_compare: %s", err[0] ? err : rd_strerror(rc));
        return rc;
    }
    rc = rd_afile_commit(&ft);
    int rc2 = rd_afile_commit(&fr);
    if (rc != RD_OK || rc2 != RD_OK) {
        rd_report_fail(rep, "cannot write %s", rc != RD_OK ? c->file : c->traces);
        return RD_EIO;
    }
    rd_report_add_file(rep, c->file, "table");
    rd_report_add_file(rep, c->traces, "control_compare");
    rd_an_plot(env, c->an, c->traces, "control_compare", rep);
    return RD_OK;
}

const rd_analysis_type rd_analysis_control_compare = {
    .name = "control_compare",
    .keys = cc_keys,
    .parse = cc_parse,
    .run = cc_run,
    .free_cfg = cc_free,
    .doc = "run-ups of control strategies side by side: metrics table, envelopes and currents",
};
