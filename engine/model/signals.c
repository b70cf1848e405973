/* signals.c - resolving and evaluating named outputs (signals.h). */
#include "model/signals.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/node.h"
#include "base/rd_status.h"

static const char *const dof_names[] = {"x", "y", "tx", "ty", "vx", "vy", "vtx", "vty", NULL};

void rd_model_set_state(rd_model *m, const double *y, const double *yp)
{
    size_t N = m->ndof;
    for (size_t i = 0; i < N; i++) {
        m->qbuf[i] = y[2 * i];
        m->vbuf[i] = y[2 * i + 1];
        m->abuf[i] = yp ? yp[2 * i + 1] : 0.0;
    }
    m->qbuf[N] = m->vbuf[N] = m->abuf[N] = 0.0;
}

static int dof_index(const char *s)
{
    for (int i = 0; dof_names[i]; i++)
        if (strcmp(s, dof_names[i]) == 0)
            return i;
    return -1;
}

static void set_dof_signal(const rd_model *m, int bi, size_t port, int di, rd_signal *s)
{
    s->block = bi;
    s->kind = di >= 4 ? RD_SIG_V : RD_SIG_Q;
    s->dof = rd_model_port_dof(m, bi, port, (size_t)(di % 4));
    bool rot = (di % 4) >= 2;
    snprintf(s->unit, sizeof(s->unit), "%s",
             di >= 4 ? (rot ? "rad/s" : "m/s") : (rot ? "rad" : "m"));
}

static int parse_block_signal(const rd_model *m, int bi, const char *rest, rd_signal *s, rd_diag *d,
                              const rd_diag_at *at)
{
    const rd_block *b = &m->blocks[bi].b;
    const char *dot = strchr(rest, '.');
    if (dot) { /* PORT.DOF */
        char port[32];
        size_t n = (size_t)(dot - rest);
        if (n >= sizeof(port))
            n = sizeof(port) - 1;
        memcpy(port, rest, n);
        port[n] = '\0';
        const int pi = rd_block_port_index(b, port);
        if (pi >= 0) {
            const size_t p = (size_t)pi;
            int di = dof_index(dot + 1);
            if (di < 0 || (b->port_kind[p] == RD_PORT_RING2 && di % 4 >= 2)) {
                rd_diag_add_at(
                    d, RD_SEV_ERROR, at, "'%s': port %s.%s has no DOF '%s' (expected x, y%s)",
                    s->name, b->name, port, dot + 1,
                    b->port_kind[p] == RD_PORT_ROTOR4 ? ", tx, ty, vx, vy, vtx, vty" : ", vx, vy");
                return RD_EINVAL;
            }
            set_dof_signal(m, bi, p, di, s);
            return RD_OK;
        }
        rd_diag_add_at(d, RD_SEV_ERROR, at, "'%s': block '%s' has no port '%s'", s->name, b->name,
                       port);
        return RD_EINVAL;
    }
    int di = dof_index(rest);
    if (di >= 0 && b->nports > 0) {
        set_dof_signal(m, bi, 0, di, s);
        return RD_OK;
    }
    if (strcmp(rest, "fx") == 0 || strcmp(rest, "fy") == 0) {
        s->kind = RD_SIG_FORCE;
        s->block = bi;
        s->local = rest[1] == 'x' ? 0 : 1;
        snprintf(s->unit, sizeof(s->unit), "N");
        return RD_OK;
    }
    const char *cands[40];
    size_t nc = 0;
    for (int i = 0; dof_names[i] && nc < 30; i++)
        cands[nc++] = dof_names[i];
    cands[nc++] = "fx";
    cands[nc++] = "fy";
    for (size_t k = 0; b->type->signals && b->type->signals[k].name; k++) {
        if (strcmp(b->type->signals[k].name, rest) == 0) {
            s->kind = RD_SIG_EXTRA;
            s->block = bi;
            s->local = k;
            snprintf(s->unit, sizeof(s->unit), "%s", b->type->signals[k].unit);
            return RD_OK;
        }
        if (nc < 39)
            cands[nc++] = b->type->signals[k].name;
    }
    cands[nc] = NULL;
    const char *sug = rd_suggest(rest, cands);
    rd_diag_add_at(d, RD_SEV_ERROR, at, "'%s': block '%s' (%s) has no signal '%s'%s%s%s", s->name,
                   b->name, b->type->name, rest, sug ? "; did you mean '" : "", sug ? sug : "",
                   sug ? "'?" : "");
    return RD_EINVAL;
}

int rd_signal_parse(const rd_model *m, const char *text, rd_signal *s, rd_diag *d,
                    const rd_diag_at *at)
{
    memset(s, 0, sizeof(*s));
    snprintf(s->name, sizeof(s->name), "%s", text);
    const char *dot = strchr(text, '.');
    if (!dot) {
        rd_diag_add_at(d, RD_SEV_ERROR, at, "'%s': expected BLOCK.SIGNAL or BLOCK.PORT.DOF", text);
        return RD_EINVAL;
    }
    char bname[64];
    size_t n = (size_t)(dot - text);
    if (n >= sizeof(bname))
        n = sizeof(bname) - 1;
    memcpy(bname, text, n);
    bname[n] = '\0';
    int bi = rd_model_find_block(m, bname);
    if (bi < 0 && rd_model_block_removed(m, bname))
        return RD_EINVAL; /* a block in error, told already */
    if (bi < 0) {
        const char **cands = calloc(m->nblocks + 1, sizeof(*cands));
        for (size_t i = 0; cands && i < m->nblocks; i++)
            cands[i] = m->blocks[i].b.name;
        const char *sug = cands ? rd_suggest(bname, cands) : NULL;
        rd_diag_add_at(d, RD_SEV_ERROR, at, "'%s': no block named '%s'%s%s%s", text, bname,
                       sug ? "; did you mean '" : "", sug ? sug : "", sug ? "'?" : "");
        free(cands);
        return RD_EINVAL;
    }
    return parse_block_signal(m, bi, dot + 1, s, d, at);
}

int rd_signals_eval(rd_model *m, const rd_signal *s, size_t n, const rd_ctx *c, const double *y,
                    const double *yp, double *out)
{
    rd_model_set_state(m, y, yp);
    int last_block = -1;
    double extra[32];
    for (size_t i = 0; i < n; i++) {
        const rd_signal *g = &s[i];
        if (g->kind == RD_SIG_Q) {
            out[i] = m->qbuf[g->dof];
            continue;
        }
        if (g->kind == RD_SIG_V) {
            out[i] = m->vbuf[g->dof];
            continue;
        }
        rd_mblock *mb = &m->blocks[g->block];
        if (last_block != g->block) {
            int rc = rd_model_block_eval(m, g->block, c, m->qbuf, m->vbuf, m->abuf);
            if (rc != 0)
                return rc;
            memset(extra, 0, sizeof(extra));
            if (mb->b.type->output) {
                rc = mb->b.type->output(&mb->b, c, mb->q, mb->v, mb->a, extra);
                if (rc != 0)
                    return rc;
            }
            last_block = g->block;
        }
        out[i] = g->kind == RD_SIG_FORCE ? -mb->r[g->local] : extra[g->local];
    }
    return 0;
}
