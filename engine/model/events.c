/* events.c - the discrete events of a model's blocks (events.h). */
#include "model/events.h"

#include <math.h>

#include "model/signals.h"
#include "model/wiring.h"

int rd_model_event_nroots(const rd_model *m)
{
    int n = 0;
    for (size_t i = 0; i < m->nblocks; i++)
        n += m->blocks[i].b.type->event_nroots;
    return n;
}

int rd_model_event_roots(rd_model *m, const rd_ctx *c, const double *y, const double *yp, double *g)
{
    rd_model_set_state(m, y, yp);
    int rc = m->nwires ? rd__wires_fill(m, c, m->qbuf, m->vbuf, m->abuf) : 0;
    for (size_t i = 0; i < m->nblocks && rc == 0; i++) {
        rd_mblock *mb = &m->blocks[i];
        const rd_block_type *t = mb->b.type;
        if (t->event_nroots <= 0)
            continue;
        for (size_t k = 0; k < mb->b.ndof; k++) {
            mb->q[k] = m->qbuf[mb->map[k]];
            mb->v[k] = m->vbuf[mb->map[k]];
            mb->a[k] = m->abuf[mb->map[k]];
        }
        rc = t->event_roots(&mb->b, c, mb->q, mb->v, mb->a, g);
        g += t->event_nroots;
    }
    return rc;
}

double rd_model_event_next(const rd_model *m)
{
    double next = INFINITY;
    for (size_t i = 0; i < m->nblocks; i++) {
        const rd_block *b = &m->blocks[i].b;
        if (b->type->event_time)
            next = fmin(next, b->type->event_time(b));
    }
    return next;
}

int rd_model_event_apply(rd_model *m, const rd_ctx *c, const int *found)
{
    int changed = 0;
    for (size_t i = 0; i < m->nblocks; i++) {
        rd_block *b = &m->blocks[i].b;
        const rd_block_type *t = b->type;
        if (!found) {
            if (t->event_time && t->event_time(b) <= c->t)
                changed += t->event_apply(b, c, -1, 0);
            continue;
        }
        bool hit = false;
        for (int k = 0; k < t->event_nroots; k++)
            if (found[k] != 0)
                hit |= t->event_apply(b, c, k, found[k] > 0 ? 1 : -1);
        changed += hit;
        found += t->event_nroots;
    }
    return changed;
}

void rd_model_events_reset(rd_model *m, double t0)
{
    for (size_t i = 0; i < m->nblocks; i++) {
        rd_block *b = &m->blocks[i].b;
        if (b->type->event_reset)
            b->type->event_reset(b, t0);
    }
}
