/* an_runup.c - the `runup` analysis (netlist-schema §7): a linear speed ramp
 * from rest through the critical speed; the time series of the node and the
 * outputs, the envelope: the peak radial amplitude in each revolution
 * against the mean speed of that revolution (NAME_envelope.csv), and the
 * waterfall: the whirl spectra of successive windows of the node's orbit
 * (NAME_waterfall.csv). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/an_common.h"
#include "analyses/analysis.h"
#include "analyses/control_metrics.h"
#include "base/fileio.h"
#include "base/interrupt.h"
#include "base/rd_math.h"
#include "base/rd_status.h"
#include "solvers/spectrum.h"

typedef struct ru_cfg {
    const rd_node *an;
    rd_speed sp;
    double dt_out, t_end, limit;
    int initial;
    rd_signal *sig; /* node (2) + outputs */
    size_t nsig;
    char *file, *env_file, *wf_file;
} ru_cfg;

static const char *const ru_keys[] = {"speed", "initial", "dt_out", "node", "limit", NULL};

static void ru_free(void *p)
{
    ru_cfg *c = p;
    if (!c)
        return;
    free(c->sig);
    free(c->file);
    free(c->env_file);
    free(c->wf_file);
    free(c);
}

static int ru_parse(const rd_an_env *env, const rd_node *an, void **out, rd_diag *d)
{
    ru_cfg *c = calloc(1, sizeof(*c));
    if (!c)
        return RD_ENOMEM;
    *out = c;
    c->an = an;
    int rc = rd_an_check_keys(an, ru_keys, d);
    rc |= rd_an_speed(env, an, "speed", &c->sp, d);
    if (rc == RD_OK && c->sp.rate == 0) {
        rd_node_error(d, rd_node_get(an, "speed"), "runup needs speed: {from, to, rate}");
        rc = RD_EINVAL;
    }
    rc |= rd_an_init_kind(an, &c->initial, d);
    rc |= rd_an_quantity(env, an, "dt_out", RD_TIME, false, 0, &c->dt_out, NULL, d);
    rc |= rd_an_quantity(env, an, "limit", RD_LENGTH, false, 0, &c->limit, NULL, d);
    rd_signal *node = NULL, *outs = NULL;
    size_t nn = 0, no = 0;
    rc |= rd_an_node(env, an, &node, &nn, d);
    rc |= rd_an_signals(env, an, "outputs", &outs, &no, d);
    c->sig = calloc(nn + no + 1, sizeof(rd_signal));
    if (c->sig) {
        for (size_t i = 0; node && i < nn; i++)
            c->sig[c->nsig++] = node[i];
        /* an output that repeats a node signal is recorded once: the CSV
         * has one column per signal (outputs themselves are never listed
         * twice: rd_an_signals rejects that) */
        for (size_t i = 0; outs && i < no; i++) {
            bool dup = false;
            for (size_t k = 0; k < c->nsig && !dup; k++)
                dup = strcmp(c->sig[k].name, outs[i].name) == 0;
            if (!dup)
                c->sig[c->nsig++] = outs[i];
        }
    }
    free(node);
    free(outs);
    if (rc == RD_OK && c->sp.rate != 0) {
        c->t_end = (c->sp.w1 - c->sp.w0) / c->sp.rate;
        if (c->dt_out <= 0) /* default: 32 samples per revolution at the top speed */
            c->dt_out = 2 * M_PI / (32 * fmax(fabs(c->sp.w0), fabs(c->sp.w1)));
        if (c->t_end / c->dt_out > RD_AN_ROWS_MAX) {
            const rd_node *at = rd_node_get(an, "dt_out");
            rd_node_error(d, at ? at : rd_node_get(an, "speed"),
                          "runup: %.3g rows of %.3g s over %.3g s; at most %.3g",
                          c->t_end / c->dt_out, c->dt_out, c->t_end, RD_AN_ROWS_MAX);
            rc = RD_EINVAL;
        }
    }
    c->file = rd_an_outfile(env, an, "runup.csv");
    c->env_file = c->file ? rd_an_sibling(c->file, "_envelope") : NULL;
    c->wf_file = c->file ? rd_an_sibling(c->file, "_waterfall") : NULL;
    return rc == RD_OK && c->sig && c->env_file && c->wf_file ? RD_OK : RD_EINVAL;
}

typedef struct ru_state {
    rd_trace tr;
    rd_afile env;
    long rev; /* revolution being measured */
    double peak, w_sum;
    long w_n;
    rd_ctrl_metrics cm;
    int cm_error;
    /* the node's orbit and the speed at every row, for the waterfall */
    double *x, *y, *w, *t;
    size_t n, cap;
    bool nomem;
} ru_state;

static void keep_row(ru_state *s, double t, double w)
{
    if (s->nomem)
        return;
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 4096;
        double *p[4] = {s->x, s->y, s->w, s->t};
        for (int k = 0; k < 4; k++) {
            double *q = realloc(p[k], cap * sizeof(double));
            if (!q) {
                s->nomem = true;
                return;
            }
            p[k] = q;
            s->x = p[0], s->y = p[1], s->w = p[2], s->t = p[3];
        }
        s->cap = cap;
    }
    s->x[s->n] = s->tr.val[0];
    s->y[s->n] = s->tr.val[1];
    s->w[s->n] = w;
    s->t[s->n++] = t;
}

static int ru_row(void *user, const rd_ctx *c, const double *y, const double *yp)
{
    ru_state *s = user;
    int stop = rd_trace_row(&s->tr, c, y, yp);
    if (s->tr.eval_error)
        return stop;
    long rev = (long)floor(c->phi / (2 * M_PI));
    if (rev != s->rev && s->w_n > 0) {
        fprintf(s->env.fp, "%.10g,%.10g\n", s->w_sum / (double)s->w_n, s->peak);
        s->peak = s->w_sum = 0;
        s->w_n = 0;
    }
    s->rev = rev;
    double a = hypot(s->tr.val[0], s->tr.val[1]);
    s->peak = fmax(s->peak, a);
    if (!s->cm_error && rd_ctrl_row(&s->cm, c, y, yp, a) != 0)
        s->cm_error = 1;
    s->w_sum += c->omega;
    s->w_n++;
    keep_row(s, c->t, c->omega);
    return stop;
}

/* Waterfall windows: the spin frequency sweeps at `rate`, so a window of T
 * seconds smears the 1x line over rate T while its bins are 2 pi / T apart;
 * T = sqrt(2 pi / |rate|) makes the two equal (the sharpest 1x ridge of a
 * ramp). Successive windows overlap by 3/4 (Hann windows then weigh every
 * sample alike), at most WF_MAX_WINDOWS of them (a larger hop beyond). The
 * rows kept are those within WF_ORDERS times the top speed (the ridges of
 * orders up to 4 forward and backward); the plot narrows it to the band
 * holding the energy. */
#define WF_MAX_WINDOWS 200
#define WF_ORDERS 4.0

static size_t wf_window(double rate, double dt, size_t n)
{
    double T = sqrt(2 * M_PI / fabs(rate));
    size_t win = (size_t)llround(T / dt);
    win = win < 4 * RD_SPECTRUM_MIN_SAMPLES ? 4 * RD_SPECTRUM_MIN_SAMPLES : win;
    return win > n ? n : win;
}

/* NAME_waterfall.csv: per window (time and mean speed of its samples), the
 * whirl spectrum of the node's orbit z = x + i y minus its mean. */
static int write_waterfall(const rd_an_env *env, const ru_cfg *c, const ru_state *s,
                           rd_an_report *rep)
{
    if (s->nomem || s->n < 4 * RD_SPECTRUM_MIN_SAMPLES)
        return RD_EINVAL;
    double dt = (s->t[s->n - 1] - s->t[0]) / (double)(s->n - 1);
    size_t win = wf_window(c->sp.rate, dt, s->n);
    size_t hop = win / 4 > 0 ? win / 4 : 1, nwin = (s->n - win) / hop + 1;
    if (nwin > WF_MAX_WINDOWS) {
        hop = (s->n - win) / (WF_MAX_WINDOWS - 1);
        nwin = (s->n - win) / hop + 1;
    }
    double top = fmax(fabs(c->sp.w0), fabs(c->sp.w1)), fmax_kept = WF_ORDERS * top;
    rd_afile f;
    int rc = rd_afile_open(&f, c->wf_file, &env->sink);
    if (rc != RD_OK)
        return rc;
    fprintf(f.fp, "speed[rad/s],time[s],frequency[rad/s],order,amplitude[m]\n");
    rd_spectrum_opts so = {.pad = 1, .remove_mean = true};
    for (size_t k = 0; rc == RD_OK && k < nwin; k++) {
        size_t i0 = k * hop;
        double wm = 0;
        for (size_t i = i0; i < i0 + win; i++)
            wm += s->w[i] / (double)win;
        rd_spectrum sp;
        rc = rd_spectrum_compute(s->x + i0, s->y + i0, win, dt, fmax(fabs(wm), 1e-300), &so, &sp);
        for (size_t b = 0; rc == RD_OK && b < sp.n_bins; b++)
            if (fabs(sp.frequency[b]) <= fmax_kept)
                fprintf(f.fp, "%.10g,%.10g,%.10g,%.10g,%.10g\n", wm,
                        0.5 * (s->t[i0] + s->t[i0 + win - 1]), sp.frequency[b],
                        sp.frequency[b] / fmax(fabs(wm), 1e-300), sp.amplitude[b]);
        if (rc != RD_OK)
            rd_report_warn(rep, &env->sink, "waterfall: %s", sp.why);
        rd_spectrum_free(&sp);
    }
    if (rc != RD_OK) {
        rd_afile_abort(&f);
        return rc;
    }
    rd_report_num(rep, "waterfall_windows", (double)nwin, NULL);
    rd_report_num(rep, "waterfall_window", (double)win * dt, "s");
    return rd_afile_commit(&f);
}

static int ru_run(const rd_an_env *env, void *p, rd_an_report *rep)
{
    ru_cfg *c = p;
    ru_state s;
    memset(&s, 0, sizeof(s));
    int rc = rd_trace_open(&s.tr, env, c->file, c->sig, c->nsig, c->t_end,
                           rd_an_string(c->an, "name", "runup"));
    if (rc == RD_OK && (rc = rd_afile_open(&s.env, c->env_file, &env->sink)) != RD_OK)
        rd_trace_close(&s.tr, rc, rep);
    if (rc != RD_OK) {
        rd_report_fail(rep, "cannot write %s", c->file);
        return rc;
    }
    fprintf(s.env.fp, "speed[rad/s],amplitude[m]\n");
    if (rd_ctrl_init(&s.cm, env->m, c->limit) != RD_OK)
        s.cm_error = 1;
    rd_rotor_sim *sim = NULL;
    rc = rd_rotor_sim_create(&sim, env->m, &c->sp, 0.0, c->initial ? RD_INIT_STATIC : RD_INIT_REST,
                             NULL, NULL, false);
    if (rc == RD_OK)
        rc = rd_rotor_sim_run(sim, c->t_end, c->dt_out, true, ru_row, NULL, &s);
    rd_an_finish_sim(env, sim, rc, rep);
    rd_rotor_sim_free(&sim);
    bool trace_ok = rd_trace_close(&s.tr, RD_OK, rep) == RD_OK;
    if (!trace_ok && rc == RD_OK)
        rc = RD_EIO;
    bool env_ok = rd_afile_commit(&s.env) == RD_OK;
    if (!env_ok) {
        rd_report_fail(rep, "cannot write %s", c->env_file);
        rc = RD_EIO;
    }
    if (!s.cm_error)
        rd_ctrl_report(&s.cm, rep);
    rd_ctrl_free(&s.cm);
    if (trace_ok)
        rd_report_add_file(rep, c->file, "timeseries");
    if (env_ok)
        rd_report_add_file(rep, c->env_file, "envelope");
    bool wf_ok = rep->status[0] != 'f' && write_waterfall(env, c, &s, rep) == RD_OK;
    if (wf_ok)
        rd_report_add_file(rep, c->wf_file, "waterfall");
    if (rep->status[0] != 'f') {
        rd_an_plot(env, c->an, c->env_file, "envelope", rep);
        if (trace_ok)
            rd_an_plot(env, c->an, c->file, "runup", rep);
        if (wf_ok)
            rd_an_plot(env, c->an, c->wf_file, "waterfall", rep);
    }
    free(s.x);
    free(s.y);
    free(s.w);
    free(s.t);
    return rc;
}

const rd_analysis_type rd_analysis_runup = {
    .name = "runup",
    .keys = ru_keys,
    .parse = ru_parse,
    .run = ru_run,
    .free_cfg = ru_free,
    .doc = "linear speed ramp: time series and the envelope per revolution",
};
