/* control_metrics.c - control metrics of a time-domain run (control_metrics.h). */
#include "analyses/control_metrics.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/signals.h"
#include "base/rd_status.h"

static int push(rd_ctrl_item **list, size_t *n, int block, size_t index)
{
    rd_ctrl_item *nl = realloc(*list, (*n + 1) * sizeof(**list));
    if (!nl)
        return RD_ENOMEM;
    *list = nl;
    nl[*n] = (rd_ctrl_item){.block = block, .index = index};
    (*n)++;
    return RD_OK;
}

int rd_ctrl_init(rd_ctrl_metrics *cm, rd_model *m, double limit)
{
    memset(cm, 0, sizeof(*cm));
    cm->m = m;
    cm->amplitude = true;
    cm->limit = limit;
    int rc = RD_OK;
    for (size_t i = 0; i < m->nblocks && rc == RD_OK; i++) {
        const rd_mblock *mb = &m->blocks[i];
        const rd_block_type *t = mb->b.type;
        for (size_t j = 0; j < mb->b.ninputs && rc == RD_OK; j++)
            if (strcmp(t->inputs[j].name, "current") == 0)
                rc = push(&cm->cur, &cm->ncur, (int)i, j);
        for (size_t k = 0; t->signals && t->signals[k].name && rc == RD_OK; k++)
            if (strcmp(t->signals[k].name, "power") == 0)
                rc = push(&cm->coil, &cm->ncoil, (int)i, k);
        size_t off = 0;
        for (size_t p = 0; p < mb->b.nports && rc == RD_OK; p++) {
            if (mb->b.port_kind[p] != RD_PORT_STATE && m->nets[mb->port_net[p]].grounded) {
                rc = push(&cm->sup, &cm->nsup, (int)i, off);
                break; /* one support force per block: its first grounded port */
            }
            off += (size_t)mb->b.port_kind[p];
        }
    }
    if (rc != RD_OK)
        rd_ctrl_free(cm);
    return rc;
}

static double current_of(const rd_mblock *mb, size_t j)
{
    double fallback = 0;
    const char *param = mb->b.type->inputs[j].param;
    if (!param || !rd_block_param(&mb->b, param, &fallback))
        fallback = mb->b.type->inputs[j].def;
    return rd_block_in(&mb->b, j, fallback);
}

/* Trapezoid step of the integral of f between the last row and this one. */
static void accumulate(rd_ctrl_item *it, double f, double dt, bool first)
{
    if (!first)
        it->integral += 0.5 * dt * (it->last + f);
    it->last = f;
}

int rd_ctrl_row(rd_ctrl_metrics *cm, const rd_ctx *c, const double *y, const double *yp, double a)
{
    rd_model *m = cm->m;
    bool first = cm->rows == 0;
    double dt = first ? 0 : c->t - cm->t_last;
    if (first)
        cm->t_first = c->t;
    if (a > cm->peak || first)
        cm->peak = a, cm->peak_speed = c->omega, cm->peak_time = c->t;
    /* time above the limit: the part of each interval where the linear
     * interpolation of a is above it */
    if (!first && cm->limit > 0) {
        double a0 = cm->a_last, a1 = a, L = cm->limit;
        if (a0 > L && a1 > L)
            cm->time_above += dt;
        else if ((a0 > L) != (a1 > L))
            cm->time_above += dt * (fmax(a0, a1) - L) / fabs(a1 - a0);
    }
    rd_model_set_state(m, y, yp);
    for (size_t k = 0; k < cm->ncur; k++) {
        rd_ctrl_item *it = &cm->cur[k];
        int rc = rd_model_block_eval(m, it->block, c, m->qbuf, m->vbuf, m->abuf);
        if (rc != 0)
            return rc;
        double i = current_of(&m->blocks[it->block], it->index);
        it->max = first ? fabs(i) : fmax(it->max, fabs(i));
        accumulate(it, i * i, dt, first);
    }
    for (size_t k = 0; k < cm->ncoil; k++) {
        rd_ctrl_item *it = &cm->coil[k];
        rd_signal s = {.kind = RD_SIG_EXTRA, .block = it->block, .local = it->index};
        double p = 0;
        int rc = rd_signals_eval(m, &s, 1, c, y, yp, &p);
        if (rc != 0)
            return rc;
        it->max = first ? p : fmax(it->max, p);
        accumulate(it, p, dt, first);
    }
    for (size_t k = 0; k < cm->nsup; k++) {
        rd_ctrl_item *it = &cm->sup[k];
        int rc = rd_model_block_eval(m, it->block, c, m->qbuf, m->vbuf, m->abuf);
        if (rc != 0)
            return rc;
        const double *r = m->blocks[it->block].r;
        double f = hypot(r[it->index], r[it->index + 1]); /* r = -(force on the ground side) */
        it->max = first ? f : fmax(it->max, f);
    }
    cm->a_last = a;
    cm->t_last = c->t;
    cm->rows++;
    return 0;
}

void rd_ctrl_report(const rd_ctrl_metrics *cm, rd_an_report *rep)
{
    if (cm->rows == 0)
        return;
    if (cm->amplitude) {
        rd_report_num(rep, "peak_amplitude", cm->peak, "m");
        rd_report_num(rep, "peak_speed", cm->peak_speed, "rad/s");
        rd_report_num(rep, "peak_time", cm->peak_time, "s");
    }
    if (cm->amplitude && cm->limit > 0) {
        rd_report_num(rep, "amplitude_limit", cm->limit, "m");
        rd_report_num(rep, "time_above_limit", cm->time_above, "s");
    }
    double span = cm->t_last - cm->t_first;
    char key[160];
    for (size_t k = 0; k < cm->ncur; k++) {
        const rd_ctrl_item *it = &cm->cur[k];
        const char *b = cm->m->blocks[it->block].b.name;
        snprintf(key, sizeof key, "current_max_%s", b);
        rd_report_num(rep, key, it->max, "A");
        snprintf(key, sizeof key, "current_rms_%s", b);
        rd_report_num(rep, key, span > 0 ? sqrt(it->integral / span) : fabs(it->last), "A");
    }
    for (size_t k = 0; k < cm->ncoil; k++) {
        snprintf(key, sizeof key, "coil_energy_%s", cm->m->blocks[cm->coil[k].block].b.name);
        rd_report_num(rep, key, cm->coil[k].integral, "J");
    }
    for (size_t k = 0; k < cm->nsup; k++) {
        snprintf(key, sizeof key, "support_force_max_%s", cm->m->blocks[cm->sup[k].block].b.name);
        rd_report_num(rep, key, cm->sup[k].max, "N");
    }
}

void rd_ctrl_free(rd_ctrl_metrics *cm)
{
    free(cm->cur);
    free(cm->coil);
    free(cm->sup);
    cm->cur = cm->coil = cm->sup = NULL;
    cm->ncur = cm->ncoil = cm->nsup = 0;
}
