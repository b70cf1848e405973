/* an_common.c - shared time-domain analysis pieces (an_common.h). */
#define _POSIX_C_SOURCE 200809L
#include "analyses/an_common.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "base/interrupt.h"
#include "base/rd_math.h"
#include "base/rd_status.h"
#include "base/rd_string.h"

double rd_wall_time(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double rd_rev_to_time(const rd_speed *sp, double nrev)
{
    double target = 2 * M_PI * nrev;
    if (sp->rate == 0.0)
        return sp->w0 > 0 ? target / sp->w0 : 0.0;
    /* phase during the ramp: w0 tau + rate tau^2 / 2 */
    double t_ramp = (sp->w1 - sp->w0) / sp->rate;
    double ph_ramp = sp->w0 * t_ramp + 0.5 * sp->rate * t_ramp * t_ramp;
    if (target <= ph_ramp) {
        double disc = sp->w0 * sp->w0 + 2 * sp->rate * target;
        return (-sp->w0 + sqrt(fmax(disc, 0))) / sp->rate;
    }
    return t_ramp + (sp->w1 > 0 ? (target - ph_ramp) / sp->w1 : 0.0);
}

int rd_an_init_kind(const rd_node *an, int *kind, rd_diag *d)
{
    static const char *const choices[] = {"rest", "static", NULL};
    return rd_an_choice(an, "initial", choices, 0, kind, d);
}

int rd_an_init_state(const rd_an_env *env, const rd_node *an, int *kind, rd_state *state,
                     rd_diag *d)
{
    const rd_node *n = rd_node_get(an, "initial");
    if (!n || n->kind != RD_NODE_SCALAR || strcmp(n->text, "rest") == 0 ||
        strcmp(n->text, "static") == 0)
        return rd_an_init_kind(an, kind, d);
    char *path = rd_netlist_path(env->nl, n->text);
    rd_diag_at at = {n->file, n->line, n->col, "initial: expected rest, static or a state file; ",
                     NULL};
    int rc = path ? rd_state_read(path, env->m, state, d, &at) : RD_ENOMEM;
    if (rc == RD_ENOMEM)
        rd_node_error(d, n, "initial: expected rest, static or a state file; ");
    else if (rc == RD_OK)
        *kind = 2;
    free(path);
    return rc == RD_OK ? RD_OK : RD_EINVAL;
}

int rd_an_default_outputs(const rd_model *m, const rd_node *an, rd_signal **sig, size_t *n,
                          rd_diag *d)
{
    free(*sig); /* `outputs: []` may have left an empty array */
    *sig = calloc(2, sizeof(rd_signal));
    *n = 0;
    if (!*sig)
        return RD_ENOMEM;
    if (rd_an_default_node(m, *sig) != RD_OK && rd_model_removed_any(m))
        return RD_EINVAL; /* the rotor may be a block in error (told already) */
    if (rd_an_default_node(m, *sig) != RD_OK) {
        rd_node_error(d, an,
                      "analysis '%s': no outputs given and the model has no rotor node to "
                      "record by default; list signals in 'outputs:'",
                      rd_an_string(an, "name", "?"));
        return RD_EINVAL;
    }
    *n = 2;
    return RD_OK;
}

void rd_csv_signal_header(FILE *fp, const char *first, const rd_signal *sig, size_t n,
                          const char *suffix)
{
    fputs(first, fp);
    for (size_t i = 0; i < n; i++)
        fprintf(fp, ",%s%s[%s]", sig[i].name, suffix ? suffix : "", sig[i].unit);
    fputc('\n', fp);
}

int rd_trace_open(rd_trace *tr, const rd_an_env *env, const char *path, const rd_signal *sig,
                  size_t nsig, double t_total, const char *label)
{
    memset(tr, 0, sizeof(*tr));
    tr->m = env->m;
    tr->sig = sig;
    tr->nsig = nsig;
    tr->t_total = t_total;
    tr->val = calloc(nsig + 1, sizeof(double));
    if (!tr->val)
        return RD_ENOMEM;
    int rc = rd_afile_open(&tr->f, path, &env->sink);
    if (rc != RD_OK) {
        free(tr->val);
        tr->val = NULL;
        return rc;
    }
    rd_csv_signal_header(tr->f.fp, "time[s]", sig, nsig, NULL);
    rd_progress_start(&tr->prog, &env->progress, label, t_total, "s");
    return RD_OK;
}

int rd_trace_row(void *user, const rd_ctx *c, const double *y, const double *yp)
{
    rd_trace *tr = user;
    int rc = rd_signals_eval(tr->m, tr->sig, tr->nsig, c, y, yp, tr->val);
    if (rc != 0) {
        tr->eval_error = rc;
        return 1;
    }
    fprintf(tr->f.fp, "%.12g", c->t);
    for (size_t i = 0; i < tr->nsig; i++)
        fprintf(tr->f.fp, ",%.12g", tr->val[i]);
    fputc('\n', tr->f.fp);
    tr->rows++;
    rd_progress_update(&tr->prog, c->t);
    return rd_interrupted() ? 1 : 0;
}

int rd_trace_close(rd_trace *tr, int rc, rd_an_report *rep)
{
    free(tr->val);
    tr->val = NULL;
    rd_progress_finish(&tr->prog);
    if (!tr->f.fp)
        return rc;
    char *path = rd_strdup(tr->f.path);
    int wrc = rd_afile_commit(&tr->f);
    if (wrc != RD_OK) {
        /* listed when opened; it is not there after all (issue 19 item 4) */
        if (path)
            rd_report_drop_file(rep, path);
        rd_report_fail(rep, "cannot write %s", path ? path : "the result file");
        rc = wrc;
    }
    free(path);
    return rc;
}

void rd_an_finish_sim(const rd_an_env *env, rd_rotor_sim *sim, int rc, rd_an_report *rep)
{
    (void)env;
    if (sim) {
        rd_rotor_sim_stats(sim, &rep->stats);
        rep->sauto = *rd_rotor_sim_auto(sim);
        rep->has_stats = true;
    }
    if (rc == RD_EINTR && rep->status[0] != 'f')
        rep->status = "partial";
    else if (rc != RD_OK)
        rd_report_fail(rep, "%s", sim ? rd_rotor_sim_errmsg(sim) : rd_strerror(rc));
}
