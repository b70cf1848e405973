/* test_sun_fast.c - the compiled SUNDIALS kernels (solvers/sun_fast.h) give
 * bitwise the results of the library's own: every vector operation on
 * random data with the coefficient cases the library treats apart, the band
 * LU (factors, pivots, solutions, a zero pivot), and 3 revolutions of the
 * paper rotor through the driver (every counter and the final state). A single rounding difference
 * fails these tests: they compare with memcmp, not with a tolerance. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include "base/rd_status.h"
#include "solvers/ida_driver.h"
#include "solvers/sun_fast.h"
#include "blocks/blocks.h"
#include "model/model.h"
#include "model/rotor_sim.h"
#include "netlist/netlist.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define N 97

static unsigned long long rng = 88172645463325252ull;

/* xorshift64: values in [-1, 1) times 10^(-3..3), a few exact zeros */
static double rnd(void)
{
    rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
    double u = (double)(rng >> 11) / 9007199254740992.0;
    if (u < 0.03)
        return 0.0;
    double mag = pow(10.0, floor(7.0 * fmod(u * 1e3, 1.0)) - 3.0);
    return (2.0 * u - 1.0) * mag;
}

typedef struct pair {
    SUNContext ctx;
    N_Vector lib[4], fast[4]; /* x, y, z, w on each side, the same data */
} pair;

static void pair_make(pair *p)
{
    ck_assert_int_eq(SUNContext_Create(NULL, &p->ctx), 0);
    N_Vector l = N_VNew_Serial(N, p->ctx), f = N_VNew_Serial(N, p->ctx);
    ck_assert_int_eq(rd_nvec_fast_ops(f), 0);
    for (int k = 0; k < 4; k++) {
        p->lib[k] = k ? N_VClone(l) : l;
        p->fast[k] = k ? N_VClone(f) : f; /* clones inherit the operations */
        for (int i = 0; i < N; i++)
            NV_Ith_S(p->lib[k], i) = NV_Ith_S(p->fast[k], i) = k == 3 ? fabs(rnd()) + 0.1 : rnd();
    }
    ck_assert(p->fast[1]->ops->nvlinearsum != p->lib[1]->ops->nvlinearsum);
}

static void pair_free(pair *p)
{
    for (int k = 0; k < 4; k++) {
        N_VDestroy(p->lib[k]);
        N_VDestroy(p->fast[k]);
    }
    SUNContext_Free(&p->ctx);
}

static void same_vec(N_Vector a, N_Vector b, const char *what)
{
    ck_assert_msg(memcmp(NV_DATA_S(a), NV_DATA_S(b), N * sizeof(double)) == 0, "%s differs", what);
}

static void same_num(double a, double b, const char *what)
{
    ck_assert_msg(memcmp(&a, &b, sizeof a) == 0, "%s: %.17g vs %.17g", what, a, b);
}

/* N_VLinearSum with every special case of the library (a, b = +-1, 0, a = b,
 * a = -b, in place on x and on y) */
START_TEST(test_linear_sum)
{
    static const double c[][2] = {{1, 1},    {1, -1},    {-1, 1},  {-1, -1},  {2.5, 2.5},
                                  {3, -3},   {0.3, 0.7}, {1, 0.3}, {0.3, 1},  {-1, 0.3},
                                  {0.3, -1}, {0, 0},     {1, 0},   {0, -2.5}, {-0.0, 0.0}};
    pair p;
    pair_make(&p);
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++)
        for (int alias = 0; alias < 3; alias++) { /* z separate, z = x, z = y */
            int zi = alias == 0 ? 2 : alias - 1;
            N_VLinearSum(c[k][0], p.lib[0], c[k][1], p.lib[1], p.lib[zi]);
            N_VLinearSum(c[k][0], p.fast[0], c[k][1], p.fast[1], p.fast[zi]);
            for (int v = 0; v < 3; v++)
                ck_assert_msg(
                    memcmp(NV_DATA_S(p.lib[v]), NV_DATA_S(p.fast[v]), N * sizeof(double)) == 0,
                    "linear sum %zu alias %d vec %d", k, alias, v);
        }
    pair_free(&p);
}
END_TEST

START_TEST(test_elementwise_and_norms)
{
    pair p;
    pair_make(&p);
    N_Vector *L = p.lib, *F = p.fast;
    static const double cs[] = {1.0, -1.0, 0.0, 2.75, -1e-3};
    for (size_t k = 0; k < sizeof cs / sizeof cs[0]; k++) {
        N_VScale(cs[k], L[0], L[2]), N_VScale(cs[k], F[0], F[2]);
        same_vec(L[2], F[2], "scale");
        N_VScale(cs[k], L[2], L[2]), N_VScale(cs[k], F[2], F[2]);
        same_vec(L[2], F[2], "scale in place");
        N_VConst(cs[k], L[2]), N_VConst(cs[k], F[2]);
        same_vec(L[2], F[2], "const");
        N_VAddConst(L[0], cs[k], L[2]), N_VAddConst(F[0], cs[k], F[2]);
        same_vec(L[2], F[2], "addconst");
    }
    N_VProd(L[0], L[1], L[2]), N_VProd(F[0], F[1], F[2]);
    same_vec(L[2], F[2], "prod");
    N_VDiv(L[0], L[3], L[2]), N_VDiv(F[0], F[3], F[2]);
    same_vec(L[2], F[2], "div");
    N_VAbs(L[0], L[2]), N_VAbs(F[0], F[2]);
    same_vec(L[2], F[2], "abs");
    N_VInv(L[3], L[2]), N_VInv(F[3], F[2]);
    same_vec(L[2], F[2], "inv");
    same_num(N_VDotProd(L[0], L[1]), N_VDotProd(F[0], F[1]), "dotprod");
    same_num(N_VMaxNorm(L[0]), N_VMaxNorm(F[0]), "maxnorm");
    same_num(N_VMin(L[0]), N_VMin(F[0]), "min");
    same_num(N_VWrmsNorm(L[0], L[3]), N_VWrmsNorm(F[0], F[3]), "wrmsnorm");
    same_num(N_VWSqrSumLocal(L[0], L[3]), N_VWSqrSumLocal(F[0], F[3]), "wsqrsum");
    same_num(N_VWrmsNormMask(L[0], L[3], L[1]), N_VWrmsNormMask(F[0], F[3], F[1]), "mask");
    same_num(N_VWSqrSumMaskLocal(L[0], L[3], L[1]), N_VWSqrSumMaskLocal(F[0], F[3], F[1]),
             "wsqrsummask");
    pair_free(&p);
}
END_TEST

/* A random n x n band matrix (ml, mu) into the library's and the fast band
 * solver; factors, pivots and two solves must agree bitwise. */
static void band_case(sunindextype n, sunindextype ml, sunindextype mu, bool singular)
{
    SUNContext ctx;
    ck_assert_int_eq(SUNContext_Create(NULL, &ctx), 0);
    SUNMatrix A = SUNBandMatrix(n, mu, ml, ctx), B = SUNBandMatrix(n, mu, ml, ctx);
    N_Vector y = N_VNew_Serial(n, ctx), b = N_VClone(y), x1 = N_VClone(y), x2 = N_VClone(y);
    SUNLinearSolver lib = SUNLinSol_Band(y, A, ctx), fast = rd_linsol_band_fast(y, B, ctx);
    ck_assert_ptr_nonnull(fast);
    ck_assert_int_eq(rd_band_fast_zero(B), 0);
    SUNMatZero(A), SUNMatZero(B);
    for (sunindextype j = 0; j < n; j++)
        for (sunindextype i = j - mu < 0 ? 0 : j - mu; i <= j + ml && i < n; i++) {
            double v = singular && j == n / 2 ? 0.0 : rnd();
            SM_ELEMENT_B(A, i, j) = SM_ELEMENT_B(B, i, j) = v;
        }
    int fl = SUNLinSolSetup(lib, A), ff = SUNLinSolSetup(fast, B);
    ck_assert_int_eq(fl, ff);
    ck_assert_int_eq(SUNLinSolLastFlag(lib), SUNLinSolLastFlag(fast));
    if (singular) {
        ck_assert_int_eq(fl, SUNLS_LUFACT_FAIL);
    } else {
        ck_assert_int_eq(fl, SUNLS_SUCCESS);
        ck_assert(memcmp(SM_DATA_B(A), SM_DATA_B(B), (size_t)SM_LDATA_B(A) * sizeof(double)) == 0);
        for (int r = 0; r < 2; r++) {
            for (sunindextype i = 0; i < n; i++)
                NV_Ith_S(b, i) = rnd();
            ck_assert_int_eq(SUNLinSolSolve(lib, A, x1, b, 0.0), SUNLS_SUCCESS);
            ck_assert_int_eq(SUNLinSolSolve(fast, B, x2, b, 0.0), SUNLS_SUCCESS);
            ck_assert(memcmp(NV_DATA_S(x1), NV_DATA_S(x2), (size_t)n * sizeof(double)) == 0);
        }
    }
    SUNLinSolFree(lib), SUNLinSolFree(fast);
    SUNMatDestroy(A), SUNMatDestroy(B);
    N_VDestroy(y), N_VDestroy(b), N_VDestroy(x1), N_VDestroy(x2);
    SUNContext_Free(&ctx);
}

START_TEST(test_band_lu)
{
    band_case(96, 15, 15, false); /* the paper rotor's shape */
    band_case(40, 3, 5, false);
    band_case(7, 6, 6, false); /* the band covers the whole matrix */
    band_case(1, 0, 0, false);
    band_case(30, 2, 2, true); /* a zero column: recoverable failure at the same step */
}
END_TEST

/* The paper rotor without solver keys (tests/data/paper_rotor_defaults.yaml,
 * 96 unknowns, band solver) at 0.3 A, 500 rad/s, 3 revolutions from rest. */
static void rotor_run(bool library, rd_sim_stats *st, double *yend, size_t *n)
{
    rd_override ov[1] = {{"I", "0.3 A"}};
    rd_diag d;
    rd_diag_init(&d);
    rd_netlist *nl = rd_netlist_load(RD_SOURCE_DIR "/tests/data/paper_rotor_defaults.yaml",
                                     rd_blocks_builtin(), NULL, ov, 1, &d);
    ck_assert_ptr_nonnull(nl);
    nl->solver.library_kernels = library;
    rd_model *m = rd_model_build(nl, &d);
    ck_assert_ptr_nonnull(m);
    rd_diag_free(&d);
    rd_speed sp = {.w0 = 500.0};
    rd_rotor_sim *s = NULL;
    ck_assert_int_eq(rd_rotor_sim_create(&s, m, &sp, 0.0, RD_INIT_REST, NULL, NULL, false), RD_OK);
    int rc = rd_rotor_sim_run(s, 3 * 2 * M_PI / 500.0, 0.0, false, NULL, NULL, NULL);
    ck_assert_msg(rc == RD_OK, "%s", rd_rotor_sim_errmsg(s));
    rd_rotor_sim_stats(s, st);
    ck_assert_str_eq(st->linear, "band");
    const double *y;
    rd_rotor_sim_state(s, &y, NULL);
    *n = st->unknowns;
    memcpy(yend, y, sizeof(double) * *n);
    rd_rotor_sim_free(&s);
    rd_model_free(&m);
}

START_TEST(test_integration_bitwise)
{
    rd_sim_stats a, b;
    static double ya[512], yb[512];
    size_t na, nb;
    rotor_run(true, &a, ya, &na);
    rotor_run(false, &b, yb, &nb);
    ck_assert_int_eq(na, nb);
    ck_assert_int_gt(a.steps, 1000);
    ck_assert_int_eq(a.steps, b.steps);
    ck_assert_int_eq(a.res_evals, b.res_evals);
    ck_assert_int_eq(a.jac_evals, b.jac_evals);
    ck_assert_int_eq(a.err_fails, b.err_fails);
    ck_assert_int_eq(a.nl_iters, b.nl_iters);
    ck_assert(memcmp(a.order_hist, b.order_hist, sizeof a.order_hist) == 0);
    ck_assert(memcmp(ya, yb, sizeof(double) * na) == 0);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("sun_fast");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_linear_sum);
    tcase_add_test(tc, test_elementwise_and_norms);
    tcase_add_test(tc, test_band_lu);
    tcase_add_test(tc, test_integration_bitwise);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    SRunner *sr = srunner_create(suite());
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
