/* linearise.c - linearised system of a model (linearise.h). */
#include "model/linearise.h"

#include <math.h>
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

/* Newton on r(q, 0, 0) = 0 with the tangent K: the static equilibrium. */
static int static_point(rd_model *m, rd_linear *lin, double *C)
{
    int n = lin->n;
    double *r = calloc((size_t)n, sizeof(double));
    double *J = malloc((size_t)n * (size_t)n * sizeof(double));
    double *y = calloc(2 * (size_t)n, sizeof(double)), *yp = calloc(2 * (size_t)n, sizeof(double));
    double *F = calloc(2 * (size_t)n, sizeof(double));
    int rc = (r && J && y && yp && F) ? RD_ESOLVER : RD_ENOMEM;
    rd_ctx c = {0};
    c.gravity[0] = m->gravity[0];
    c.gravity[1] = m->gravity[1];
    for (int it = 0; it < 50 && rc == RD_ESOLVER; it++) {
        for (int i = 0; i < n; i++)
            y[2 * i] = lin->q0[i];
        if (rd_model_residual(m, &c, y, yp, F) != 0)
            break;
        double norm = 0, scale = 0;
        for (int i = 0; i < n; i++) {
            r[i] = -F[2 * i + 1];
            norm = fmax(norm, fabs(r[i]));
        }
        if (rd_model_linearise(m, &c, lin->q0, NULL, NULL, J, C, lin->M) != 0)
            break;
        if (rd_dense_solve((size_t)n, J, r) != RD_OK)
            break;
        for (int i = 0; i < n; i++) {
            lin->q0[i] += r[i];
            scale = fmax(scale, fabs(lin->q0[i]));
        }
        double step = 0;
        for (int i = 0; i < n; i++)
            step = fmax(step, fabs(r[i]));
        if (step <= 1e-12 * fmax(scale, 1e-9) || norm == 0)
            rc = RD_OK;
    }
    if (rc == RD_ESOLVER)
        lin->errmsg = "no static equilibrium found (Newton did not converge in 50 "
                      "iterations; a rotor inside its bearing clearances has none)";
    free(r);
    free(J);
    free(y);
    free(yp);
    free(F);
    return rc;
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
    if (rc == RD_OK && about_static)
        rc = static_point(m, lin, C1);
    rd_ctx c = {0};
    c.gravity[0] = m->gravity[0];
    c.gravity[1] = m->gravity[1];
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
        const char *why = lin->errmsg;
        rd_linear_free(lin);
        lin->errmsg = why;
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
    memset(lin, 0, sizeof(*lin));
}
