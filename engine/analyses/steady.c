/* steady.c - constant-speed run to steady state with recording (steady.h). */
#include "analyses/steady.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/interrupt.h"
#include "base/rd_math.h"
#include "base/rd_status.h"

typedef struct rec {
    const rd_steady_opts *o;
    rd_steady_result *r;
    rd_model *m;
    double t_settle;
    size_t cap_s, cap_p;
    double *val; /* 2 + nout */
    int err;
} rec;

static int grow(double **a, double **b, size_t *cap, size_t need)
{
    if (need <= *cap)
        return RD_OK;
    size_t nc = *cap ? 2 * *cap : 1024;
    while (nc < need)
        nc *= 2;
    double *na = realloc(*a, nc * sizeof(double));
    if (!na)
        return RD_ENOMEM;
    *a = na;
    double *nb = realloc(*b, nc * sizeof(double));
    if (!nb)
        return RD_ENOMEM;
    *b = nb;
    *cap = nc;
    return RD_OK;
}

static int on_sample(void *user, const rd_ctx *c, const double *y, const double *yp)
{
    rec *k = user;
    if (rd_interrupted())
        return 1;
    /* half a sample of slack so that the first record sample is not lost to round-off */
    if (c->t < k->t_settle - 0.5 * k->r->dt)
        return 0;
    const rd_steady_opts *o = k->o;
    rd_signal all[2 + 64];
    size_t n = 2 + (o->nout < 64 ? o->nout : 64);
    all[0] = o->node[0];
    all[1] = o->node[1];
    for (size_t i = 2; i < n; i++)
        all[i] = o->outs[i - 2];
    k->err = rd_signals_eval(k->m, all, n, c, y, yp, k->val);
    if (k->err)
        return 1;
    double rad = hypot(k->val[0], k->val[1]);
    if (rad > k->r->amplitude)
        k->r->amplitude = rad;
    for (size_t i = 2; i < n; i++)
        if (fabs(k->val[i]) > k->r->out_peak[i - 2])
            k->r->out_peak[i - 2] = fabs(k->val[i]);
    if (o->keep_samples) {
        if (grow(&k->r->x, &k->r->y, &k->cap_s, k->r->ns + 1) != RD_OK) {
            k->err = RD_ENOMEM;
            return 1;
        }
        k->r->x[k->r->ns] = k->val[0];
        k->r->y[k->r->ns] = k->val[1];
        k->r->ns++;
    }
    return 0;
}

static int on_root(void *user, const rd_ctx *c, const double *y, const double *yp)
{
    rec *k = user;
    if (c->t < k->t_settle - 0.25 * k->r->dt)
        return 0;
    double v[2];
    k->err = rd_signals_eval(k->m, k->o->node, 2, c, y, yp, v);
    if (k->err)
        return 1;
    if (grow(&k->r->px, &k->r->py, &k->cap_p, k->r->np + 1) != RD_OK) {
        k->err = RD_ENOMEM;
        return 1;
    }
    k->r->px[k->r->np] = v[0];
    k->r->py[k->r->np] = v[1];
    k->r->np++;
    return 0;
}

int rd_steady_run(rd_model *m, const rd_steady_opts *o, rd_steady_result *r)
{
    memset(r, 0, sizeof(*r));
    if (!(o->speed > 0) || !(o->record_rev > 0) || o->settle_rev < 0) {
        snprintf(r->err, sizeof(r->err), "steady run needs speed > 0 and record > 0");
        return RD_EINVAL;
    }
    int spr = o->samples_per_rev >= 8 ? o->samples_per_rev : 64;
    double T = 2 * M_PI / o->speed;
    r->dt = T / spr;
    r->out_peak = calloc(o->nout + 1, sizeof(double));
    r->y_final = calloc(2 * m->ndof + 1, sizeof(double));
    r->yp_final = calloc(2 * m->ndof + 1, sizeof(double));
    /* Continuation: ramp from the previous speed, where y0 is consistent, so
     * IDACalcIC starts from a consistent state (a jump in speed would leave
     * stiff, nearly massless DOFs far from equilibrium). The ramp lasts 2
     * revolutions at the mean speed and ends on a whole revolution of phase. */
    bool ramp = o->init == RD_INIT_STATE && o->from_speed > 0 && o->from_speed != o->speed;
    double t_ramp = ramp ? 2.0 * 2 * M_PI / (0.5 * (o->from_speed + o->speed)) : 0.0;
    rec k = {.o = o, .r = r, .m = m, .t_settle = o->t0 + t_ramp + o->settle_rev * T};
    k.val = calloc(2 + o->nout + 1, sizeof(double));
    if (!r->out_peak || !r->y_final || !r->yp_final || !k.val) {
        free(k.val);
        return RD_ENOMEM;
    }
    rd_speed sp = {.w0 = o->speed, .t0 = o->t0, .phi0 = o->phi0};
    if (ramp)
        sp = (rd_speed){.w0 = o->from_speed,
                        .w1 = o->speed,
                        .rate = (o->speed - o->from_speed) / t_ramp,
                        .t0 = o->t0,
                        .phi0 = o->phi0};
    rd_rotor_sim *sim = NULL;
    int rc = rd_rotor_sim_create(&sim, m, &sp, o->t0, o->init, o->y0, o->yp0, o->poincare);
    double t_end = k.t_settle + o->record_rev * T;
    if (rc == RD_OK)
        rc =
            rd_rotor_sim_run(sim, t_end, r->dt, false, on_sample, o->poincare ? on_root : NULL, &k);
    if (rc == RD_EINTR && k.err) {
        rc = k.err == RD_ENOMEM ? RD_ENOMEM : RD_ESOLVER;
        snprintf(r->err, sizeof(r->err), "a block failed while evaluating the outputs");
    } else if (rc == RD_EINTR) {
        r->interrupted = true;
    } else if (rc != RD_OK) {
        snprintf(r->err, sizeof(r->err), "%s", sim ? rd_rotor_sim_errmsg(sim) : rd_strerror(rc));
    }
    /* whole periods only: drop the sample at the window's end */
    size_t want = (size_t)llround(o->record_rev * spr);
    if (r->ns > want)
        r->ns = want;
    if (sim) {
        const double *y, *yp;
        r->t_final = rd_rotor_sim_state(sim, &y, &yp);
        double w_end, wd_end;
        rd_speed_eval(&sp, r->t_final, &w_end, &wd_end, &r->phi_final);
        memcpy(r->y_final, y, 2 * m->ndof * sizeof(double));
        memcpy(r->yp_final, yp, 2 * m->ndof * sizeof(double));
        rd_rotor_sim_stats(sim, &r->stats);
    }
    rd_rotor_sim_free(&sim);
    free(k.val);
    return rc;
}

void rd_steady_free(rd_steady_result *r)
{
    if (!r)
        return;
    free(r->out_peak);
    free(r->x);
    free(r->y);
    free(r->px);
    free(r->py);
    free(r->y_final);
    free(r->yp_final);
    memset(r, 0, sizeof(*r));
}
