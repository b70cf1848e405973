/* schedule.c - run-up objective and derivative-free minimisers of the current
 * schedule (schedule.h). */
#include "analyses/schedule.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/control_metrics.h"
#include "base/rd_status.h"

int rd_sched_init(rd_sched *s, rd_model *m, const rd_speed *sp, const rd_signal node[2], int table,
                  size_t n, double lower, double upper, double p, double dt_out)
{
    memset(s, 0, sizeof(*s));
    s->m = m, s->sp = *sp, s->table = table, s->n = n;
    s->node[0] = node[0], s->node[1] = node[1];
    s->lower = lower, s->upper = upper, s->p = p, s->dt_out = dt_out;
    s->a_ref = s->f_ref = s->e_ref = 1.0;
    s->lambda_f = s->lambda_e = 0.0;
    s->t_end = (sp->w1 - sp->w0) / sp->rate;
    const rd_block *tb = &m->blocks[table].b;
    bool of_speed = false;
    const double *x0, *y0;
    if (!tb->type->table_get || !tb->type->table_set ||
        (tb->type->table_get(tb, &x0, &y0, &of_speed), !of_speed)) {
        snprintf(s->err, sizeof s->err, "block '%s' is not a table of the speed", tb->name);
        return RD_EINVAL;
    }
    s->table_out = (rd_signal){.kind = RD_SIG_EXTRA, .block = table, .local = 0};
    if (n < 2 || !(upper > lower) || !(p >= 1) || !(s->t_end > 0)) {
        snprintf(s->err, sizeof s->err, "needs knots >= 2, upper > lower, p >= 1, a rising ramp");
        return RD_EINVAL;
    }
    s->x = malloc(n * sizeof(double));
    if (!s->x)
        return RD_ENOMEM;
    for (size_t k = 0; k < n; k++)
        s->x[k] = sp->w0 + (sp->w1 - sp->w0) * (double)k / (double)(n - 1);
    return RD_OK;
}

void rd_sched_free(rd_sched *s)
{
    free(s->x);
    s->x = NULL;
}

typedef struct run_acc {
    rd_sched *s;
    rd_ctrl_metrics cm;
    double ap_int, u2_int, t_last, ap_last, u2_last;
    long rows;
    int err;
} run_acc;

static int on_row(void *user, const rd_ctx *c, const double *y, const double *yp)
{
    run_acc *r = user;
    rd_sched *s = r->s;
    double xy[2];
    int rc = rd_signals_eval(s->m, s->node, 2, c, y, yp, xy);
    if (rc == 0)
        rc = rd_ctrl_row(&r->cm, c, y, yp, hypot(xy[0], xy[1]));
    if (rc != 0) {
        r->err = rc;
        return 1;
    }
    double ap = pow(hypot(xy[0], xy[1]), s->p);
    double u = 0;
    rc = rd_signals_eval(s->m, &s->table_out, 1, c, y, yp, &u);
    if (rc != 0) {
        r->err = rc;
        return 1;
    }
    if (s->also && s->also(s->also_ctx, c, y, yp) != 0)
        return 1;
    if (r->rows > 0) {
        double dt = c->t - r->t_last;
        r->ap_int += 0.5 * dt * (ap + r->ap_last);
        r->u2_int += 0.5 * dt * (u * u + r->u2_last);
    }
    r->t_last = c->t, r->ap_last = ap, r->u2_last = u * u;
    r->rows++;
    return 0;
}

int rd_sched_eval(rd_sched *s, const double *u, rd_sched_terms *t)
{
    double *v = malloc(s->n * sizeof(double));
    if (!v)
        return RD_ENOMEM;
    for (size_t k = 0; k < s->n; k++)
        v[k] = fmin(fmax(u[k], s->lower), s->upper);
    rd_block *tb = &s->m->blocks[s->table].b;
    int rc = tb->type->table_set(tb, s->x, v, s->n);
    free(v);
    if (rc != RD_OK)
        return rc;
    run_acc r = {.s = s};
    if ((rc = rd_ctrl_init(&r.cm, s->m, s->limit)) != RD_OK)
        return rc;
    rd_rotor_sim *sim = NULL;
    rc = rd_rotor_sim_create(&sim, s->m, &s->sp, 0.0, RD_INIT_REST, NULL, NULL, false);
    if (rc == RD_OK)
        rc = rd_rotor_sim_run(sim, s->t_end, s->dt_out, true, on_row, NULL, &r);
    if (rc != RD_OK)
        snprintf(s->err, sizeof s->err, "run-up failed: %s",
                 r.err ? "a block failed to evaluate"
                 : sim ? rd_rotor_sim_errmsg(sim)
                       : "setup");
    rd_rotor_sim_free(&sim);
    s->evals++;
    if (rc == RD_OK) {
        double T = r.t_last - s->sp.t0, E = 0, F = 0;
        for (size_t k = 0; k < r.cm.ncoil; k++)
            E += r.cm.coil[k].integral;
        if (r.cm.ncoil == 0 || s->energy_u2)
            E = r.u2_int;
        for (size_t k = 0; k < r.cm.nsup; k++)
            F = fmax(F, r.cm.sup[k].max);
        t->a_norm = pow(r.ap_int / (T > 0 ? T : 1.0), 1.0 / s->p);
        t->f_max = F;
        t->energy = E;
        t->u2 = r.u2_int;
        t->J = t->a_norm / s->a_ref + s->lambda_f * F / s->f_ref + s->lambda_e * E / s->e_ref;
        if (s->metrics)
            rd_ctrl_report(&r.cm, s->metrics);
    }
    rd_ctrl_free(&r.cm);
    return rc;
}

/* ---- Nelder-Mead on the box ---- */

typedef struct vertex {
    double *u, J;
    rd_sched_terms t;
} vertex;

static void project(const rd_sched *s, double *u)
{
    for (size_t k = 0; k < s->n; k++)
        u[k] = fmin(fmax(u[k], s->lower), s->upper);
}

static int eval_at(rd_sched *s, vertex *v)
{
    project(s, v->u);
    int rc = rd_sched_eval(s, v->u, &v->t);
    v->J = v->t.J;
    return rc;
}

static int cmp_vertex(const void *a, const void *b)
{
    const vertex *x = a, *y = b;
    return (x->J > y->J) - (x->J < y->J);
}

/* p = c + f (w - c) */
static void along(size_t n, const double *c, const double *w, double f, double *p)
{
    for (size_t k = 0; k < n; k++)
        p[k] = c[k] + f * (w[k] - c[k]);
}

static double extent(const vertex *v, size_t n)
{
    double e = 0;
    for (size_t i = 1; i <= n; i++)
        for (size_t k = 0; k < n; k++)
            e = fmax(e, fabs(v[i].u[k] - v[0].u[k]));
    return e;
}

int rd_sched_minimise(rd_sched *s, double *u, double step, double ftol, double xtol, long max_evals,
                      rd_sched_terms *best, bool *converged)
{
    size_t n = s->n;
    vertex *v = calloc(n + 4, sizeof(*v));
    double *mem = calloc((n + 4) * n, sizeof(double));
    if (!v || !mem) {
        free(v);
        free(mem);
        return RD_ENOMEM;
    }
    for (size_t i = 0; i < n + 4; i++)
        v[i].u = mem + i * n;
    vertex *c = &v[n + 1], *tr = &v[n + 2], *tr2 = &v[n + 3]; /* centroid, trials */
    int rc = RD_OK;
    for (size_t i = 0; i <= n && rc == RD_OK; i++) {
        memcpy(v[i].u, u, n * sizeof(double));
        if (i > 0) { /* step into the box */
            double up = v[i].u[i - 1] + step;
            v[i].u[i - 1] = up <= s->upper ? up : v[i].u[i - 1] - step;
        }
        rc = eval_at(s, &v[i]);
    }
    long e0 = s->evals;
    *converged = false;
    while (rc == RD_OK && s->evals - e0 < max_evals) {
        qsort(v, n + 1, sizeof(*v), cmp_vertex);
        if (fabs(v[n].J - v[0].J) <= ftol * fabs(v[0].J) && extent(v, n) <= xtol) {
            *converged = true;
            break;
        }
        memset(c->u, 0, n * sizeof(double));
        for (size_t i = 0; i < n; i++)
            for (size_t k = 0; k < n; k++)
                c->u[k] += v[i].u[k] / (double)n;
        along(n, c->u, v[n].u, -1.0, tr->u); /* reflection */
        if ((rc = eval_at(s, tr)) != RD_OK)
            break;
        vertex *take = NULL;
        if (tr->J < v[0].J) {
            along(n, c->u, v[n].u, -2.0, tr2->u); /* expansion */
            if ((rc = eval_at(s, tr2)) != RD_OK)
                break;
            take = tr2->J < tr->J ? tr2 : tr;
        } else if (tr->J < v[n - 1].J) {
            take = tr;
        } else {
            bool outside = tr->J < v[n].J;
            along(n, c->u, outside ? tr->u : v[n].u, 0.5, tr2->u); /* contraction */
            if ((rc = eval_at(s, tr2)) != RD_OK)
                break;
            if (tr2->J < (outside ? tr->J : v[n].J)) {
                take = tr2;
            } else { /* shrink towards the best */
                for (size_t i = 1; i <= n && rc == RD_OK; i++) {
                    along(n, v[0].u, v[i].u, 0.5, v[i].u);
                    rc = eval_at(s, &v[i]);
                }
                continue;
            }
        }
        memcpy(v[n].u, take->u, n * sizeof(double));
        v[n].J = take->J;
        v[n].t = take->t;
    }
    if (rc == RD_OK) {
        qsort(v, n + 1, sizeof(*v), cmp_vertex);
        memcpy(u, v[0].u, n * sizeof(double));
        *best = v[0].t;
        rc = rd_sched_eval(s, u, best); /* leave the table at the result */
    }
    free(v);
    free(mem);
    return rc;
}

int rd_sched_best_constant(rd_sched *s, double xtol, double *u_best, rd_sched_terms *best)
{
    const double g = 0.5 * (sqrt(5.0) - 1.0);
    double *u = malloc(s->n * sizeof(double));
    if (!u)
        return RD_ENOMEM;
    double a = s->lower, b = s->upper;
    rd_sched_terms ta, tb, t1, t2;
    int rc = RD_OK;
#define EVAL_CONST(val, out)                                                                       \
    do {                                                                                           \
        for (size_t k = 0; k < s->n; k++)                                                          \
            u[k] = (val);                                                                          \
        if (rc == RD_OK)                                                                           \
            rc = rd_sched_eval(s, u, &(out));                                                      \
    } while (0)
    EVAL_CONST(a, ta);
    EVAL_CONST(b, tb);
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    EVAL_CONST(x1, t1);
    EVAL_CONST(x2, t2);
    while (rc == RD_OK && b - a > xtol) {
        if (t1.J <= t2.J) {
            b = x2, x2 = x1, t2 = t1;
            x1 = b - g * (b - a);
            EVAL_CONST(x1, t1);
        } else {
            a = x1, x1 = x2, t1 = t2;
            x2 = a + g * (b - a);
            EVAL_CONST(x2, t2);
        }
    }
    if (rc == RD_OK) {
        *u_best = t1.J <= t2.J ? x1 : x2;
        *best = t1.J <= t2.J ? t1 : t2;
        if (ta.J < best->J)
            *u_best = s->lower, *best = ta;
        if (tb.J < best->J)
            *u_best = s->upper, *best = tb;
    }
#undef EVAL_CONST
    free(u);
    return rc;
}
