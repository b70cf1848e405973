/* test_mr_fluid.c - yield-stress laws, derivatives, flow curves (mr_fluid.h).
 *
 * Derivatives are checked against central differences with step
 * d = cbrt(eps) * scale: truncation (d^2 f'''/6) and round-off (eps f/d) are
 * then both ~eps^(2/3) ~ 4e-11 relative to f/scale; the tolerance 1e-6 leaves
 * a margin for f''' up to 1e4 times (f/scale^3), which covers the rational
 * law (its poles are complex, |pole| ~ 160 kA/m, far from the test points).
 */
#include <check.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "models/mr_fluid.h"
#include "support/rd_test.h"

#define FD_TOL 1e-6

static rd_yield_stress law_power(void)
{
    rd_yield_stress y;
    memset(&y, 0, sizeof y);
    y.law = RD_YIELD_POWER, y.field_unit = 1000.0, y.stress_unit = 1000.0;
    y.k = 0.8, y.n = 0.9;
    return y;
}

static rd_yield_stress law_saturating(void)
{
    rd_yield_stress y;
    memset(&y, 0, sizeof y);
    y.law = RD_YIELD_SATURATING, y.field_unit = 1000.0, y.stress_unit = 1000.0;
    y.tau_sat = 55.0, y.h_sat = 120.0;
    return y;
}

START_TEST(test_sg_mrf2035_values)
{
    rd_yield_stress y = rd_yield_stress_sg_mrf2035();
    /* physics-spec §7.3: 11 significant digits printed, so 1e-9 relative
     * covers the rounding (5e-11) with the evaluation's round-off (~1e-15). */
    double t1 = rd_yield_stress_eval(&y, rd_field_in_gap(0.5, 100.0, 4e-4));
    double t2 = rd_yield_stress_eval(&y, rd_field_in_gap(2.0, 100.0, 4e-4));
    ck_assert_double_eq_tol(t1, 2.6235884534e4, 1e-9 * 2.6235884534e4);
    ck_assert_double_eq_tol(t2, 5.3397045968e4, 1e-9 * 5.3397045968e4);
    ck_assert_double_eq(rd_field_in_gap(0.5, 100.0, 4e-4), 62500.0);
    /* Clip: tau_y(0) = max(0, a4/c2) = 0; unclipped a4/c2 kPa = -954.248 Pa. */
    ck_assert_double_eq(rd_yield_stress_eval(&y, 0.0), 0.0);
    ck_assert_double_eq(rd_yield_stress_dH(&y, 0.0), 0.0);
    y.clip = false;
    ck_assert_double_eq_tol(rd_yield_stress_eval(&y, 0.0), -2.482e7 / 2.601e4, 1e-10);
    /* physics-spec §2.9: zero crossing at 2.25 kA/m, 38.6 kPa at 100 kA/m. */
    ck_assert(rd_yield_stress_eval(&y, 2200.0) < 0.0);
    ck_assert(rd_yield_stress_eval(&y, 2300.0) > 0.0);
    ck_assert_double_eq_tol(rd_yield_stress_eval(&y, 1e5), 38.6e3, 0.05e3);
    ck_assert_double_eq_tol(rd_yield_stress_eval(&y, 2.5e5), 53.4e3, 0.05e3);
    /* The field's direction does not matter. */
    ck_assert_double_eq(rd_yield_stress_eval(&y, -1e5), rd_yield_stress_eval(&y, 1e5));
}
END_TEST

static void check_dH(const rd_yield_stress *y, double H)
{
    double d = cbrt(DBL_EPSILON) * fabs(H);
    double fd = (rd_yield_stress_eval(y, H + d) - rd_yield_stress_eval(y, H - d)) / (2.0 * d);
    double an = rd_yield_stress_dH(y, H);
    double scale = fabs(an) + fabs(rd_yield_stress_eval(y, H)) / fabs(H);
    ck_assert_msg(fabs(an - fd) <= FD_TOL * scale, "law %d H %g: dH %.12g fd %.12g", y->law, H, an,
                  fd);
}

START_TEST(test_dH_fd)
{
    rd_yield_stress laws[3] = {rd_yield_stress_sg_mrf2035(), law_power(), law_saturating()};
    const double H[] = {3e3, 2e4, 62500.0, 1.5e5, 3e5, 8e5, -62500.0};
    for (int l = 0; l < 3; l++)
        for (size_t i = 0; i < sizeof H / sizeof H[0]; i++)
            check_dH(&laws[l], H[i]);
    rd_yield_stress y = rd_yield_stress_sg_mrf2035();
    y.clip = false;
    check_dH(&y, 1000.0); /* negative branch, unclipped */
    y.clip = true;
    ck_assert_double_eq(rd_yield_stress_dH(&y, 1000.0), 0.0); /* clipped */
}
END_TEST

static void check_param_grad(rd_yield_stress y, double H)
{
    const char *const *names = rd_yield_param_names(y.law);
    double g[8];
    size_t n = rd_yield_param_grad(&y, H, g);
    for (size_t i = 0; i < n; i++) {
        ck_assert_ptr_nonnull(names[i]);
        double *p = rd_yield_param_ptr(&y, names[i]), p0 = *p;
        double d = cbrt(DBL_EPSILON) * (fabs(p0) > 1.0 ? fabs(p0) : 1.0);
        *p = p0 + d;
        double tp = rd_yield_stress_eval(&y, H);
        *p = p0 - d;
        double tm = rd_yield_stress_eval(&y, H);
        *p = p0;
        double fd = (tp - tm) / (2.0 * d);
        double scale = fabs(g[i]) + fabs(rd_yield_stress_eval(&y, H)) / fmax(fabs(p0), 1.0);
        ck_assert_msg(fabs(g[i] - fd) <= FD_TOL * scale, "%s at H %g: %.12g vs fd %.12g", names[i],
                      H, g[i], fd);
    }
    ck_assert_ptr_null(names[n]);
}

START_TEST(test_param_grad_fd)
{
    const double H[] = {1e4, 62500.0, 2e5, 6e5};
    for (size_t i = 0; i < sizeof H / sizeof H[0]; i++) {
        check_param_grad(rd_yield_stress_sg_mrf2035(), H[i]);
        check_param_grad(law_power(), H[i]);
        check_param_grad(law_saturating(), H[i]);
    }
    rd_yield_stress y = rd_yield_stress_sg_mrf2035();
    double g[6];
    ck_assert_uint_eq(rd_yield_param_grad(&y, 500.0, g), 6); /* clipped point */
    for (int i = 0; i < 6; i++)
        ck_assert_double_eq(g[i], 0.0);
}
END_TEST

START_TEST(test_param_names)
{
    rd_yield_stress y = rd_yield_stress_sg_mrf2035();
    ck_assert_str_eq(rd_yield_param_names(RD_YIELD_RATIONAL)[5], "c2");
    ck_assert_ptr_eq(rd_yield_param_ptr(&y, "a3"), &y.a3);
    ck_assert_ptr_eq(rd_yield_param_ptr(&y, "c1"), &y.c1);
    ck_assert_ptr_null(rd_yield_param_ptr(&y, "k")); /* not a rational-law name */
    ck_assert_ptr_null(rd_yield_param_ptr(&y, "bogus"));
    ck_assert_ptr_null(rd_yield_param_ptr(&y, NULL));
    rd_yield_stress s = law_saturating();
    ck_assert_ptr_eq(rd_yield_param_ptr(&s, "h_sat"), &s.h_sat);
    ck_assert_ptr_null(rd_yield_param_names(RD_YIELD_ZERO)[0]);
    rd_yield_stress z = {.law = RD_YIELD_ZERO, .field_unit = 1.0, .stress_unit = 1.0};
    ck_assert_double_eq(rd_yield_stress_eval(&z, 1e5), 0.0);
}
END_TEST

START_TEST(test_shear_stress)
{
    rd_mr_fluid f = {.law = RD_CONST_BILINEAR,
                     .viscosity = 0.3,
                     .core_ratio = 500.0,
                     .yield = rd_yield_stress_sg_mrf2035()};
    double ty = 2e4, tc = rd_fluid_core_stress(ty, 500.0);
    ck_assert_double_eq_tol(tc, 500.0 * ty / 499.0, 1e-15 * tc);
    /* Continuity at the core boundary |gdot| = tau_c/eta_c (physics-spec §2.2):
     * both branches meet to round-off (a few ulps of tau_c). */
    double gc = tc / (500.0 * 0.3);
    double below = rd_fluid_shear_stress(&f, ty, gc * (1.0 - 1e-12));
    double above = rd_fluid_shear_stress(&f, ty, gc * (1.0 + 1e-12));
    ck_assert_double_eq_tol(below, tc, 1e-9 * tc);
    ck_assert_double_eq_tol(above, tc, 1e-9 * tc);
    ck_assert_double_eq(rd_fluid_shear_stress(&f, ty, -5.0), -rd_fluid_shear_stress(&f, ty, 5.0));
    ck_assert_double_eq_tol(rd_fluid_shear_stress(&f, ty, 1e3), ty + 300.0, 1e-9);
    f.law = RD_CONST_BINGHAM;
    ck_assert_double_eq(rd_fluid_shear_stress(&f, ty, 0.0), 0.0);
    ck_assert_double_eq_tol(rd_fluid_shear_stress(&f, ty, 1.0), ty + 0.3, 1e-9);
    f.law = RD_CONST_NEWTONIAN;
    ck_assert_double_eq_tol(rd_fluid_shear_stress(&f, ty, -2.0), -0.6, 1e-15);
}
END_TEST

static void check_shear_grad(rd_mr_fluid f, double ty, double gdot)
{
    double g[3];
    rd_fluid_shear_stress_grad(&f, ty, gdot, g);
    double *par[3] = {&f.viscosity, &f.core_ratio, &ty};
    for (int i = 0; i < 3; i++) {
        double p0 = *par[i], d = cbrt(DBL_EPSILON) * fabs(p0);
        *par[i] = p0 + d;
        double tp = rd_fluid_shear_stress(&f, ty, gdot);
        *par[i] = p0 - d;
        double tm = rd_fluid_shear_stress(&f, ty, gdot);
        *par[i] = p0;
        double fd = (tp - tm) / (2.0 * d);
        double scale = fabs(g[i]) + fabs(rd_fluid_shear_stress(&f, ty, gdot)) / fabs(p0);
        ck_assert_msg(fabs(g[i] - fd) <= FD_TOL * scale, "law %d param %d gdot %g: %g vs %g", f.law,
                      i, gdot, g[i], fd);
    }
}

START_TEST(test_shear_grad_fd)
{
    const double gd[] = {-3e3, -0.1, 0.05, 100.0, 5e4};
    rd_mr_fluid f = {.law = RD_CONST_BILINEAR,
                     .viscosity = 0.3,
                     .core_ratio = 500.0,
                     .yield = rd_yield_stress_sg_mrf2035()};
    for (int law = 0; law < 3; law++) {
        f.law = (rd_constitutive)law;
        for (size_t i = 0; i < sizeof gd / sizeof gd[0]; i++)
            check_shear_grad(f, 2e4, gd[i]);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("mr_fluid");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_sg_mrf2035_values);
    tcase_add_test(tc, test_dH_fd);
    tcase_add_test(tc, test_param_grad_fd);
    tcase_add_test(tc, test_param_names);
    tcase_add_test(tc, test_shear_stress);
    tcase_add_test(tc, test_shear_grad_fd);
    suite_add_tcase(s, tc);
    int failed = rd_test_run(s, CK_FORK_GETENV);
    return failed != 0 ? EXIT_FAILURE : EXIT_SUCCESS;
}
