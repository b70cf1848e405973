/* an_runup.c - the `runup` analysis (netlist-schema §7): a linear speed ramp
 * from rest through the critical speed; the time series of the node and the
 * outputs, and the envelope: the peak radial amplitude in each revolution
 * against the mean speed of that revolution (NAME_envelope.csv). */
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

typedef struct ru_cfg {
    const rd_node *an;
    rd_speed sp;
    double dt_out, t_end, limit;
    int initial;
    rd_signal *sig; /* node (2) + outputs */
    size_t nsig;
    char *file, *env_file;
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
        for (size_t i = 0; outs && i < no; i++)
            c->sig[c->nsig++] = outs[i];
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
    return rc == RD_OK && c->sig && c->env_file ? RD_OK : RD_EINVAL;
}

typedef struct ru_state {
    rd_trace tr;
    rd_afile env;
    long rev; /* revolution being measured */
    double peak, w_sum;
    long w_n;
    rd_ctrl_metrics cm;
    int cm_error;
} ru_state;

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
    return stop;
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
    if (rep->status[0] != 'f') {
        rd_an_plot(env, c->an, c->env_file, "envelope", rep);
    }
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
