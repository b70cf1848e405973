/* rd_test_block.c - blocks built by hand (no netlist) and the finite-difference
 * Jacobian check, shared by the block-level test runners (rd_test_block.h). */
#include <check.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"
#include "support/rd_test.h"
#include "support/rd_test_block.h"

size_t rd_test_block_nparams(const rd_block_type *t)
{
    size_t n = 0;
    while (t->params && t->params[n].name)
        n++;
    return n;
}

/* A block with the defaults written as rd_params_apply would (no netlist). */
rd_block *rd_test_block_new(const rd_block_type *t)
{
    rd_block *b = calloc(1, sizeof *b);
    ck_assert_ptr_nonnull(b);
    b->type = t;
    b->name = "test";
    b->inst = calloc(1, t->inst_size);
    b->given = calloc(rd_test_block_nparams(t) + 1, 1);
    ck_assert(b->inst && b->given);
    for (size_t i = 0; i < rd_test_block_nparams(t); i++) {
        const rd_param_spec *s = &t->params[i];
        if (s->flags & (RD_PF_REQUIRED | RD_PF_OPTIONAL))
            continue;
        if (s->type == RD_PARAM_REAL)
            *(double *)((char *)b->inst + s->offset) = s->def;
        else if (s->type == RD_PARAM_INT)
            *(int *)((char *)b->inst + s->offset) = (int)s->def;
    }
    return b;
}

void rd_test_block_set(rd_block *b, const char *name, double v)
{
    for (size_t i = 0; i < rd_test_block_nparams(b->type); i++) {
        const rd_param_spec *s = &b->type->params[i];
        if (strcmp(s->name, name) != 0)
            continue;
        if (s->type == RD_PARAM_INT)
            *(int *)((char *)b->inst + s->offset) = (int)v;
        else
            *(double *)((char *)b->inst + s->offset) = v;
        b->given[i] = 1;
        return;
    }
    ck_abort_msg("no parameter %s in %s", name, b->type->name);
}

/* Ports from the spec, setup(), ndof. Returns setup's code. */
int rd_test_block_finish(rd_block *b)
{
    ck_assert_int_eq(rd_block_spec_ports(b), RD_OK);
    rd_diag d;
    rd_diag_init(&d);
    int rc = b->type->setup ? b->type->setup(b, NULL, &d) : 0;
    rd_diag_free(&d);
    b->ndof = 0;
    for (size_t k = 0; k < b->nports; k++)
        b->ndof += (size_t)b->port_kind[k];
    return rc;
}

void rd_test_block_free(rd_block *b)
{
    if (b->type->destroy)
        b->type->destroy(b);
    rd_block_free_ports(b);
    free(b->inst);
    free(b->given);
    free(b);
}

/* ---- finite-difference Jacobian check ------------------------------------ */

/* Central differences of the residual in q, v, a with step h_j = 1e-6 max(|x_j|,
 * scale). Truncation h^2 r'''/6 is ~1e-12 of the entries for these smooth (or C^1
 * with bounded r''' away from onset) residuals; round-off is bounded by the ~24
 * products summed per entry: 24 eps sum|terms|, sum|terms| <~ 10 max|r|, so
 * 500 eps max|r| / h per difference. 1e-6 of the largest entry plus that bound still
 * catches any wrong coefficient. */
void rd_test_check_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                            const double *a, double scale)
{
    const size_t n = b->ndof;
    double *J[3], *R = calloc(2 * n, sizeof(double));
    for (int k = 0; k < 3; k++)
        J[k] = calloc(n * n, sizeof(double));
    double *x[3] = {calloc(n, sizeof(double)), calloc(n, sizeof(double)),
                    calloc(n, sizeof(double))};
    ck_assert(R && J[0] && J[1] && J[2] && x[0] && x[1] && x[2]);
    memcpy(x[0], q, n * sizeof(double));
    memcpy(x[1], v, n * sizeof(double));
    memcpy(x[2], a, n * sizeof(double));
    ck_assert_int_eq(b->type->jacobian(b, c, q, v, a, J[0], J[1], J[2]), 0);
    for (int k = 0; k < 3; k++) {
        double big = 0.0;
        for (size_t i = 0; i < n * n; i++)
            big = fmax(big, fabs(J[k][i]));
        for (size_t j = 0; j < n; j++) {
            const double x0 = x[k][j], h = 1e-6 * fmax(fabs(x0), scale);
            memset(R, 0, 2 * n * sizeof(double));
            x[k][j] = x0 + h;
            ck_assert_int_eq(b->type->residual(b, c, x[0], x[1], x[2], R), 0);
            x[k][j] = x0 - h;
            ck_assert_int_eq(b->type->residual(b, c, x[0], x[1], x[2], R + n), 0);
            x[k][j] = x0;
            double rmax = 0.0;
            for (size_t i = 0; i < 2 * n; i++)
                rmax = fmax(rmax, fabs(R[i]));
            for (size_t i = 0; i < n; i++) {
                const double fd = (R[i] - R[n + i]) / (2 * h);
                ck_assert_msg(fabs(fd - J[k][i * n + j]) <=
                                  1e-6 * big + 500 * DBL_EPSILON * rmax / h,
                              "%s: d r%zu/d %c%zu analytic %.10g fd %.10g", b->type->name, i,
                              "qva"[k], j, J[k][i * n + j], fd);
            }
        }
    }
    if (b->type->pattern) { /* entries outside the pattern are zero */
        unsigned char *P = calloc(n * n, 1);
        ck_assert_ptr_nonnull(P);
        b->type->pattern(b, P);
        for (size_t i = 0; i < n * n; i++)
            if (!P[i])
                ck_assert(J[0][i] == 0.0 && J[1][i] == 0.0 && J[2][i] == 0.0);
        free(P);
    }
    for (int k = 0; k < 3; k++)
        free(J[k]), free(x[k]);
    free(R);
}

rd_ctx rd_test_random_ctx(uint64_t *seed)
{
    rd_ctx c = {0.0, 0.0, 0.0, 0.0, {0.0, 0.0}};
    c.t = 0.01 * (1 + rd_test_urand(seed, -1, 1));
    c.omega = 500.0 * (1.2 + rd_test_urand(seed, -1, 1));
    c.omega_dot = 300.0 * rd_test_urand(seed, -1, 1);
    c.phi = 10.0 * rd_test_urand(seed, -1, 1);
    c.gravity[0] = 3.0 * rd_test_urand(seed, -1, 1);
    c.gravity[1] = -9.81;
    return c;
}
