/* linearise.c - linearised system of a model (linearise.h). */
#include "model/linearise.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"
#include "solvers/linalg.h"

static void net_positions(const rd_model *m, double *z)
{
    for (size_t k = 0; k < m->nnets; k++)
        z[k] = NAN;
    for (size_t i = 0; i < m->nblocks; i++) {
        const rd_mblock *mb = &m->blocks[i];
        if (!mb->b.type->port_position)
            continue;
        for (size_t p = 0; p < mb->b.nports; p++) {
            double zp;
            if (mb->b.type->port_position(&mb->b, p, &zp) == 0 && isnan(z[mb->port_net[p]]))
                z[mb->port_net[p]] = zp;
        }
    }
}

/* The smoothness hook of every block at the state (q0, v = 0). */
static int collect_notes(rd_model *m, const rd_ctx *c, rd_linear *lin)
{
    lin->notes = calloc(m->nblocks + 1, sizeof(*lin->notes));
    if (!lin->notes)
        return RD_ENOMEM;
    for (size_t i = 0; i < m->nblocks; i++) {
        rd_mblock *mb = &m->blocks[i];
        if (!mb->b.type->smoothness)
            continue;
        for (size_t k = 0; k < mb->b.ndof; k++) {
            mb->q[k] = mb->map[k] < m->ndof ? lin->q0[mb->map[k]] : 0.0;
            mb->v[k] = 0.0;
        }
        const char *why = mb->b.type->smoothness(&mb->b, c, mb->q, mb->v);
        if (why)
            lin->notes[lin->nnotes++] = (rd_linear_note){mb->b.name, why};
    }
    return RD_OK;
}

int rd_linearise(rd_model *m, bool about_static, rd_linear *lin)
{
    memset(lin, 0, sizeof(*lin));
    int n = (int)m->ndof;
    size_t nn = (size_t)n * (size_t)n;
    lin->n = n;
    lin->M = calloc(nn, sizeof(double));
    lin->K = calloc(nn, sizeof(double));
    lin->C0 = calloc(nn, sizeof(double));
    lin->G = calloc(nn, sizeof(double));
    lin->dofs = calloc((size_t)n + 1, sizeof(*lin->dofs));
    lin->q0 = calloc((size_t)n + 1, sizeof(double));
    double *C1 = calloc(nn, sizeof(double)), *z = calloc(m->nnets + 1, sizeof(double));
    int rc = (lin->M && lin->K && lin->C0 && lin->G && lin->dofs && lin->q0 && C1 && z) ? RD_OK
                                                                                        : RD_ENOMEM;
    rd_ctx c = {0};
    c.gravity[0] = m->gravity[0];
    c.gravity[1] = m->gravity[1];
    lin->about_static = about_static;
    if (rc == RD_OK && about_static) {
        rc = rd_static_solve(m, &c, lin->q0, &lin->stat, lin->errbuf, sizeof(lin->errbuf));
        if (rc != RD_OK)
            lin->errmsg = lin->errbuf;
    }
    if (rc == RD_OK)
        rc = collect_notes(m, &c, lin);
    if (rc == RD_OK && rd_model_linearise(m, &c, lin->q0, NULL, NULL, lin->K, lin->C0, lin->M))
        rc = RD_ESOLVER;
    c.omega = 1.0;
    if (rc == RD_OK && rd_model_linearise(m, &c, lin->q0, NULL, NULL, lin->K, C1, lin->M))
        rc = RD_ESOLVER;
    if (rc == RD_OK) {
        for (size_t k = 0; k < nn; k++)
            lin->G[k] = C1[k] - lin->C0[k];
        net_positions(m, z);
        static const char kinds[] = {'x', 'y', 'a', 'b'};
        for (int i = 0; i < n; i++) {
            lin->dofs[i].node = (int)m->dof_net[i];
            lin->dofs[i].kind = kinds[m->dof_kind[i]];
            lin->dofs[i].z = z[m->dof_net[i]];
        }
        lin->sys = (rd_modal_system){
            .n = n, .M = lin->M, .K = lin->K, .C0 = lin->C0, .G = lin->G, .dofs = lin->dofs};
    } else if (rc == RD_ESOLVER && !lin->errmsg) {
        lin->errmsg = "a block failed to evaluate its Jacobian";
    }
    free(C1);
    free(z);
    if (rc != RD_OK) {
        char buf[sizeof(lin->errbuf)];
        snprintf(buf, sizeof(buf), "%s", lin->errmsg ? lin->errmsg : "");
        bool had = lin->errmsg != NULL;
        rd_linear_free(lin);
        memcpy(lin->errbuf, buf, sizeof(buf));
        lin->errmsg = had ? lin->errbuf : NULL;
    }
    return rc;
}

const char *rd_linear_errmsg(const rd_linear *lin)
{
    return lin->errmsg ? lin->errmsg : "";
}

void rd_linear_free(rd_linear *lin)
{
    if (!lin)
        return;
    free(lin->M);
    free(lin->K);
    free(lin->C0);
    free(lin->G);
    free(lin->dofs);
    free(lin->q0);
    free(lin->notes);
    memset(lin, 0, sizeof(*lin));
}
