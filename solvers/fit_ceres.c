/* fit_ceres.c - the Ceres C-API wrapper of the fitter (fit.h).
 *
 * ceres_solve() takes no options, hard-codes 100 iterations, prints its
 * progress table and FullReport to stdout and returns nothing
 * (toolchain.md, Ceres C API). So fd 1 and fd 2 are redirected into a
 * temporary file around the call, the text is handed back as the fit log and
 * the report is parsed from it. ceres_init() is never called: it only sets up
 * glog, leaves files in /tmp and aborts when called twice. */
#define _POSIX_C_SOURCE 200809L

#include "solvers/fit.h"

#include <assert.h>
#include <ceres/c_api.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "base/fileio.h"
#include "base/rd_status.h"

int rd_capture_output(void (*fn)(void *), void *arg, char **text)
{
    assert(fn && text);
    *text = NULL;
    fflush(NULL); /* every stdio stream: nothing written before lands in the capture */
    FILE *cap = tmpfile();
    if (!cap)
        return RD_EIO;
    int s1 = dup(1), s2 = dup(2), rc = RD_OK;
    if (s1 < 0 || s2 < 0 || dup2(fileno(cap), 1) < 0 || dup2(fileno(cap), 2) < 0) {
        rc = RD_EIO;
    } else {
        fn(arg);
        fflush(NULL); /* fds 1 and 2 too; std::cout is stdio-synced: this flushes it */
    }
    if (s1 >= 0) {
        dup2(s1, 1);
        close(s1);
    }
    if (s2 >= 0) {
        dup2(s2, 2);
        close(s2);
    }
    if (rc == RD_OK)
        rc = fseek(cap, 0, SEEK_SET) == 0 ? rd_file_read_stream(cap, 0, text, NULL) : RD_EIO;
    fclose(cap);
    return rc;
}

/* The value after "key" on its line, as a number; false if absent. */
static bool report_number(const char *log, const char *key, double *v)
{
    const char *p = NULL, *q = log;
    while ((q = strstr(q, key)) != NULL) { /* the FullReport comes last */
        p = q;
        q += strlen(key);
    }
    if (!p)
        return false;
    char *end;
    *v = strtod(p + strlen(key), &end);
    return end != p + strlen(key);
}

int rd_ceres_report_parse(const char *log, rd_ceres_report *rep)
{
    assert(log && rep);
    memset(rep, 0, sizeof *rep);
    rep->iterations = -1;
    rep->initial_cost = rep->final_cost = NAN;
    const char *t = strstr(log, "Termination:");
    if (!t) {
        strcpy(rep->termination, "UNKNOWN");
        return RD_EINVAL;
    }
    t += strlen("Termination:");
    while (*t == ' ')
        t++;
    size_t n = 0;
    while (t[n] && t[n] != ' ' && t[n] != '\n' && n + 1 < sizeof rep->termination)
        n++;
    memcpy(rep->termination, t, n);
    rep->termination[n] = '\0';
    const char *why = strchr(t, '(');
    const char *eol = strchr(t, '\n');
    if (why && (!eol || why < eol)) {
        size_t k = 0;
        why++;
        while (why[k] && why[k] != ')' && why[k] != '\n' && k + 1 < sizeof rep->reason)
            k++;
        memcpy(rep->reason, why, k);
        rep->reason[k] = '\0';
    }
    double v;
    if (report_number(log, "Minimizer iterations", &v))
        rep->iterations = (int)v;
    if (report_number(log, "\nInitial ", &v))
        rep->initial_cost = v;
    if (report_number(log, "\nFinal ", &v))
        rep->final_cost = v;
    return RD_OK;
}

/* One residual block per data point, so that a robust loss acts per point. */
typedef struct point_ctx {
    const rd_lsq *p;
    size_t i;
} point_ctx;

static int cost_cb(void *user, double **params, double *residuals, double **jacobians)
{
    const point_ctx *pc = user;
    double *jrow = jacobians ? jacobians[0] : NULL;
    if (pc->p->eval(pc->p->ctx, pc->i, params[0], residuals, jrow) != RD_OK)
        return 0;
    if (!isfinite(residuals[0]))
        return 0;
    if (jrow)
        for (size_t j = 0; j < pc->p->n; j++)
            if (!isfinite(jrow[j]))
                return 0;
    return 1;
}

static void *make_loss(rd_fit_loss type, double scale)
{
    switch (type) {
    case RD_FIT_LOSS_HUBER: return ceres_create_huber_loss_function_data(scale);
    case RD_FIT_LOSS_CAUCHY: return ceres_create_cauchy_loss_function_data(scale);
    case RD_FIT_LOSS_SOFTL1: return ceres_create_softl1_loss_function_data(scale);
    case RD_FIT_LOSS_NONE: return NULL;
    }
    return NULL;
}

static void solve_thunk(void *arg)
{
    ceres_solve(arg);
}

int rd_ceres_solve(const rd_lsq *p, double *u, rd_ceres_report *rep, char **log)
{
    assert(p && u && rep && log && p->n > 0 && p->m > 0);
    *log = NULL;
    int rc = RD_OK;
    point_ctx *pcs = malloc(p->m * sizeof *pcs);
    ceres_problem_t *prob = ceres_create_problem();
    void *loss = p->loss == RD_FIT_LOSS_NONE ? NULL : make_loss(p->loss, p->loss_scale);
    if (!pcs || !prob || (p->loss != RD_FIT_LOSS_NONE && !loss)) {
        rc = RD_ENOMEM;
        goto out;
    }
    int size = (int)p->n;
    double *blocks[1] = {u};
    for (size_t i = 0; i < p->m; i++) {
        pcs[i] = (point_ctx){p, i};
        ceres_problem_add_residual_block(prob, cost_cb, &pcs[i],
                                         loss ? ceres_stock_loss_function : NULL, loss, 1, 1, &size,
                                         blocks);
    }
    rc = rd_capture_output(solve_thunk, prob, log);
    if (rc == RD_OK && rd_ceres_report_parse(*log, rep) != RD_OK)
        rc = RD_ESOLVER;
out:
    if (prob)
        ceres_free_problem(prob);
    if (loss)
        ceres_free_stock_loss_function_data(loss);
    free(pcs);
    return rc;
}
