/* test_dae.c - the IDA driver (solvers/ida_driver.h) on a DAE of its own, with
 * no model behind it: the interface of solvers/dae.h is all it needs.
 *
 * The system (n = 2, one differential and one algebraic unknown):
 *     F0 = y0' + k y0 = 0        y0(t) = exp(-k t)
 *     F1 = y1 - 2 y0  = 0        y1(t) = 2 exp(-k t)
 * from y(0) = (1, 0): IDACalcIC must find y1(0) = 2 and y0'(0) = -k. The root
 * function g = y0 - 1/2 falls through 0 at t* = ln 2 / k.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"
#include "solvers/ida_driver.h"
#include "support/rd_test.h"

#define K 3.0

typedef struct decay {
    double t_bad; /* the residual fails (fatally) from here on */
    long outputs;
    double worst; /* largest |y0 - exp(-k t)| at the outputs */
    double t_root;
    int nroots;
} decay;

static int residual(void *user, double t, const double *y, const double *yp, double *F)
{
    const decay *d = user;
    if (t > d->t_bad)
        return -1; /* fatal: a recoverable failure would only shrink the steps towards t_bad */
    F[0] = yp[0] + K * y[0];
    F[1] = y[1] - 2 * y[0];
    return 0;
}

/* CSC over columns 0 (rows 0, 1) and 1 (row 1): dF/dy + cj dF/dy' */
static const size_t colptr[] = {0, 2, 3}, rowind[] = {0, 1, 1};

static int jacobian(void *user, double t, double cj, const double *y, const double *yp,
                    double *values)
{
    (void)user, (void)t, (void)y, (void)yp;
    values[0] = K + cj;
    values[1] = -2.0;
    values[2] = 1.0;
    return 0;
}

static int roots(void *user, double t, const double *y, const double *yp, double *g)
{
    (void)user, (void)t, (void)yp;
    g[0] = y[0] - 0.5;
    return 0;
}

static void describe(void *user, char *buf, size_t len)
{
    const decay *d = user;
    snprintf(buf, len, "the decay is undefined after t = %g s", d->t_bad);
}

static int on_out(void *user, double t, const double *y, const double *yp)
{
    (void)yp;
    decay *d = user;
    d->outputs++;
    d->worst = fmax(d->worst, fabs(y[0] - exp(-K * t)));
    return 0;
}

static int on_root(void *user, double t, const double *y, const double *yp)
{
    (void)y, (void)yp;
    decay *d = user;
    d->t_root = t;
    d->nroots++;
    return 0;
}

static const double id[] = {1.0, 0.0}, abstol[] = {1e-12, 1e-12};
static const int dir[] = {-1};

static rd_dae decay_dae(decay *d)
{
    return (rd_dae){.n = 2,
                    .user = d,
                    .residual = residual,
                    .jacobian = jacobian,
                    .colptr = colptr,
                    .rowind = rowind,
                    .nnz = 3,
                    .bandwidth = 1,
                    .id = id,
                    .atol = abstol,
                    .nroots = 1,
                    .root_dir = dir,
                    .roots = roots,
                    .describe_failure = describe};
}

/* Values and the root time against the closed form. IDA keeps each step's local
 * error below rtol |y| + atol (weighted RMS); in a decaying system earlier
 * errors shrink, so the global error is at most steps (rtol + atol) with
 * |y0| <= 1, and the root time is off by that over |y0'(t*)| = k/2. The three
 * linear solvers solve the same 2 x 2 Newton systems (auto: dense, since
 * 4 x bandwidth > n). */
START_TEST(test_decay)
{
    static const rd_sim_linear kinds[] = {RD_SIM_LINEAR_AUTO, RD_SIM_LINEAR_BAND,
                                          RD_SIM_LINEAR_KLU};
    for (size_t i = 0; i < 3; i++) {
        decay d = {.t_bad = INFINITY};
        rd_dae dae = decay_dae(&d);
        rd_sim_opts o = rd_sim_opts_default();
        o.rtol = 1e-8;
        o.linear = kinds[i];
        const double y0[2] = {1.0, 0.0};
        rd_sim *s = NULL;
        ck_assert_int_eq(rd_sim_create(&s, &dae, &o, 0.0, RD_SIM_IC_ALGEBRAIC, y0, NULL), RD_OK);
        const double *y, *yp;
        ck_assert_double_eq(rd_sim_state(s, &y, &yp), 0.0);
        ck_assert_double_eq_tol(y[1], 2.0, 1e-10);
        ck_assert_double_eq_tol(yp[0], -K, 1e-8);
        int rc = rd_sim_run(s, 1.0, 0.1, true, on_out, on_root, &d);
        ck_assert_msg(rc == RD_OK, "%s", rd_sim_errmsg(s));
        ck_assert_str_eq(rd_sim_errmsg(s), "");
        rd_sim_stats st;
        rd_sim_stats_get(s, &st);
        double err = (double)st.steps * (o.rtol + abstol[0]);
        fprintf(stderr, "decay (%s): %ld steps, worst error %.3e (bound %.3e), root %.12f (%.3e)\n",
                st.linear, st.steps, d.worst, err, d.t_root, d.t_root - log(2.0) / K);
        ck_assert_str_eq(st.linear, i == 0 ? "dense" : i == 1 ? "band" : "klu");
        ck_assert_uint_eq(st.unknowns, 2);
        ck_assert_uint_eq(st.nnz, 3);
        ck_assert_int_eq(d.outputs, 11); /* t = 0, 0.1, ..., 1 */
        ck_assert_int_eq(d.nroots, 1);
        ck_assert_double_le(d.worst, err);
        ck_assert_double_eq_tol(d.t_root, log(2.0) / K, err / (0.5 * K));
        ck_assert_double_eq_tol(rd_sim_state(s, &y, &yp), 1.0, 1e-12);
        rd_sim_free(&s);
        ck_assert_ptr_null(s);
    }
}
END_TEST

/* A residual that fails: the message names the time, IDA's flag and
 * the DAE's own description of the culprit. */
START_TEST(test_failure_message)
{
    decay d = {.t_bad = 0.25};
    rd_dae dae = decay_dae(&d);
    dae.nroots = 0;
    rd_sim *s = NULL;
    const double y0[2] = {1.0, 2.0}, yp0[2] = {-K, -2 * K};
    ck_assert_int_eq(rd_sim_create(&s, &dae, NULL, 0.0, RD_SIM_IC_GIVEN, y0, yp0), RD_OK);
    ck_assert_int_eq(rd_sim_run(s, 1.0, 0, false, NULL, NULL, NULL), RD_ESOLVER);
    const char *msg = rd_sim_errmsg(s);
    fprintf(stderr, "failure: %s\n", msg);
    ck_assert_ptr_nonnull(strstr(msg, "integration failed at t = "));
    ck_assert_ptr_nonnull(strstr(msg, "IDA_RES_FAIL"));
    ck_assert_ptr_nonnull(strstr(msg, "; the decay is undefined after t = 0.25 s"));
    double t_fail = atof(strstr(msg, "t = ") + 4);
    ck_assert_double_le(t_fail, 0.25);
    rd_sim_free(&s);
    rd_dae empty = {.n = 0};
    ck_assert_int_eq(rd_sim_create(&s, &empty, NULL, 0.0, RD_SIM_IC_GIVEN, NULL, NULL), RD_EINVAL);
    ck_assert_ptr_null(s);
}
END_TEST

static Suite *dae_suite(void)
{
    Suite *s = suite_create("dae");
    TCase *tc = tcase_create("dae");
    tcase_add_test(tc, test_decay);
    tcase_add_test(tc, test_failure_message);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    int failed = rd_test_run(dae_suite(), CK_FORK_GETENV);
    return failed ? 1 : 0;
}
