/* bench_util.c - the benchmarks' shared helpers (bench_util.h). */
#define _POSIX_C_SOURCE 200809L
#include "bench_util.h"

#include <math.h>
#include <string.h>
#include <time.h>

#include "model/model.h"

double rd_bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int rd_bench_peak_out(void *user, const rd_ctx *c, const double *y, const double *yp)
{
    (void)yp;
    rd_bench_peak *p = user;
    if (c->t >= p->t_from)
        p->peak = fmax(p->peak, hypot(y[2 * p->ix], y[2 * p->iy]));
    return 0;
}

double rd_bench_cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const rd_block_type *mrd_orig;
static rd_block_type mrd_timed;
static rd_bench_mrd *mrd_acc;

static int timed_residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                          const double *a, double *r)
{
    double t0 = rd_bench_now();
    int rc = mrd_orig->residual(b, c, q, v, a, r);
    mrd_acc->time += rd_bench_now() - t0;
    mrd_acc->res_calls++;
    return rc;
}

static int timed_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                          const double *a, double *K, double *C, double *M)
{
    double t0 = rd_bench_now();
    int rc = mrd_orig->jacobian(b, c, q, v, a, K, C, M);
    mrd_acc->time += rd_bench_now() - t0;
    mrd_acc->jac_calls++;
    return rc;
}

/* The model's finite-difference choice was made at build time from the
 * original type (it has a Jacobian), and the copy keeps every other entry. */
void rd_bench_wrap_mrd(struct rd_model *m, rd_bench_mrd *acc)
{
    memset(acc, 0, sizeof(*acc));
    mrd_acc = acc;
    for (size_t i = 0; i < m->nblocks; i++) {
        const rd_block_type *t = m->blocks[i].b.type;
        if (strcmp(t->name, "mrd.squeeze_film") != 0)
            continue;
        mrd_orig = t;
        mrd_timed = *t;
        mrd_timed.residual = timed_residual;
        mrd_timed.jacobian = t->jacobian ? timed_jacobian : NULL;
        m->blocks[i].b.type = &mrd_timed;
    }
}
