/* test_mrd_table.c - the station table of the film's time path
 * (models/mrd_film_table.c, docs/mrd-model.md §8) against the exact
 * closed-form stations and the exact-station film.
 *
 * Bounds: the table's own error estimate err_ip (err_pm) is the largest
 * relative Hermite error at the interval midpoints; twice it bounds the
 * error anywhere (the remainder f''''(xi) (x-a)^2 (x-b)^2/24 is largest at
 * the midpoint and f'''' changes by O(1/RD_MRD_ITAB_SUB) over an interval).
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "models/mrd_film.h"
#include "support/rd_test.h"

static const double pi = 3.14159265358979323846;

static rd_mrd_film make_film(double alpha, bool table)
{
    rd_mrd_params p;
    rd_mrd_params_default(&p);
    p.core_ratio = alpha, p.station_table = table;
    rd_mrd_film f;
    ck_assert_int_eq(rd_mrd_film_init(&f, &p), 0);
    ck_assert(table ? f.itab.node != NULL : f.itab.node == NULL);
    return f;
}

/* The exact station at lambda on film f (no table) as G, gamma, P. */
static void exact_station(const rd_mrd_film *f, double lam, double *G, double *gamma, double *P)
{
    double h = f->p.clearance, ty = 2.5e4, L = f->p.length;
    double tc = ty * f->p.core_ratio / (f->p.core_ratio - 1.0), pm;
    double ip =
        rd_mrd_station_ip(f, h, lam * h * h * tc / (2.0 * f->p.viscosity * L), ty, &pm, gamma);
    *G = 18.0 * h * ip / (tc * L * L), *P = pm * h / (tc * L);
}

START_TEST(test_table_stations)
{
    /* alpha = 2, the paper's 500 and a near-Bingham 1e6: the midpoint
     * estimate is small (1e-8 is the block's documented bound) and twice it
     * bounds 2e5 log-uniform random lambdas over the whole table and 2e4 in
     * the first octave (the full-core boundary). gamma from the Hermite
     * derivative (the Jacobian's; test_table_jacobian checks that it is
     * the derivative of the table force): the derivative remainder is at most
     * 3.1/D times the value remainder's midpoint size (max of |d/dx
     * (x-a)^2(x-b)^2| = 0.192 D^3 against D^4/16) and x/D <= 2 SUB, so
     * |d(x dG/dx)| <= 2 x 3.1 x 2 SUB err_ip G = 400 err_ip G and
     * |dgamma| <= 400 err_ip (1 + x)/x (large only next to the boundary,
     * where the table's intervals are short). */
    const double alphas[3] = {2.0, 500.0, 1e6};
    for (int a = 0; a < 3; a++) {
        rd_mrd_film ft = make_film(alphas[a], true), fe = make_film(alphas[a], false);
        const rd_mrd_itab *t = &ft.itab;
        ck_assert_msg(t->err_ip > 0 && t->err_ip < 1e-8 && t->err_pm < 1e-8,
                      "alpha %g: err_ip %g err_pm %g", alphas[a], t->err_ip, t->err_pm);
        uint64_t st = 4242 + (uint64_t)a;
        double worst = 0, worst_p = 0, worst_g = 0;
        for (int i = 0; i < 220000; i++) {
            double span = i < 200000 ? log(t->x_hi / t->x_lo) : log(2.0) * 20;
            double x = t->x_lo * exp(rd_test_urand(&st, 0.0, span)), lam = t->lam0 * (1 + x);
            if (!(x < t->x_hi))
                continue;
            double G, g, P, Ge, ge, Pe;
            ck_assert(rd_mrd_itab_eval(t, x, &G, &g, &P));
            exact_station(&fe, lam, &Ge, &ge, &Pe);
            worst = fmax(worst, fabs(G / Ge - 1)), worst_p = fmax(worst_p, fabs(P / Pe - 1));
            worst_g = fmax(worst_g, fabs(g - ge) * x / (1 + x));
        }
        printf(
            "alpha %g: err_ip %.3g err_pm %.3g; random: I_p %.3g p_mid %.3g gamma x/(1+x) %.3g\n",
            alphas[a], t->err_ip, t->err_pm, worst, worst_p, worst_g);
        ck_assert_msg(worst <= 2 * t->err_ip, "alpha %g: %g > 2 x %g", alphas[a], worst, t->err_ip);
        ck_assert_msg(worst_p <= 2 * t->err_pm, "alpha %g: p_mid %g", alphas[a], worst_p);
        ck_assert_msg(worst_g <= 400 * t->err_ip, "alpha %g: gamma %g", alphas[a], worst_g);
        rd_mrd_film_free(&ft);
        rd_mrd_film_free(&fe);
    }
}
END_TEST

static rd_mrd_state random_state(uint64_t *st)
{
    double r = rd_test_urand(st, 0.0, 0.9e-3), a = rd_test_urand(st, 0.0, 2.0 * pi);
    double v = exp(rd_test_urand(st, log(1e-6), 0.0)), b = rd_test_urand(st, 0.0, 2.0 * pi);
    return (rd_mrd_state){r * cos(a), r * sin(a), v * cos(b), v * sin(b),
                          rd_test_urand(st, 0.0, 3.0)};
}

/* F_abs = 2R sum_j w_j I_p,j over the time arc (the size the force error is
 * relative to: every I_p >= 0), from the exact stations of f. */
static double force_abs(const rd_mrd_film *f, const rd_mrd_state *s)
{
    double v = hypot(s->vx, s->vy), cv = s->vx / v, sv = s->vy / v, sum = 0;
    const rd_mrd_arc *a = &f->time_arc;
    for (int j = 0; j < a->n; j++) {
        double cp = cv * a->cos_psi[j] - sv * a->sin_psi[j];
        double sp = sv * a->cos_psi[j] + cv * a->sin_psi[j];
        double h = fmax(f->p.clearance - s->x * cp - s->y * sp, f->h_guard);
        double ty = rd_mrd_tau_y(f, s->current, h);
        sum += a->w[j] * rd_mrd_station_ip(f, h, v * a->cos_psi[j], ty, NULL, NULL);
    }
    return 2.0 * f->p.radius * sum;
}

START_TEST(test_table_force)
{
    /* The force is a positive-weight sum of stations, so |F_table - F_exact|
     * <= 2 err_ip F_abs (plus the sum's rounding, ~64 eps F_abs); the table
     * path (mrd analysis) never uses the table: bitwise the exact film's. */
    rd_mrd_film ft = make_film(500.0, true), fe = make_film(500.0, false);
    uint64_t st = 1618;
    double worst = 0;
    for (int i = 0; i < 3000; i++) {
        rd_mrd_state s = random_state(&st);
        rd_mrd_force a, b, c, d;
        rd_mrd_force_eval(&ft, RD_MRD_PATH_TIME, &s, &a);
        rd_mrd_force_eval(&fe, RD_MRD_PATH_TIME, &s, &b);
        double fa = force_abs(&fe, &s), e = hypot(a.fx - b.fx, a.fy - b.fy) / fa;
        worst = fmax(worst, e);
        ck_assert_msg(e <= 2 * ft.itab.err_ip + 64 * 2.2e-16, "state %d: %g", i, e);
        ck_assert(fabs(a.p_max / b.p_max - 1) <= 2 * ft.itab.err_pm + 1e-15 || b.p_max == 0);
        rd_mrd_force_eval(&ft, RD_MRD_PATH_TABLE, &s, &c);
        rd_mrd_force_eval(&fe, RD_MRD_PATH_TABLE, &s, &d);
        ck_assert(c.fx == d.fx && c.fy == d.fy && c.p_max == d.p_max);
    }
    printf("force: worst |dF|/F_abs %.3g (bound %.3g)\n", worst, 2 * ft.itab.err_ip);
    rd_mrd_film_free(&ft);
    rd_mrd_film_free(&fe);
}
END_TEST

START_TEST(test_table_jacobian)
{
    /* The analytic Jacobian of the table film (gamma from the Hermite
     * derivative) is the derivative of its own force: central differences
     * (relative steps 1e-5; truncation ~1e-10, round-off ~2e-11, C1 kinks
     * where a node crosses the full-core boundary O(step)) within 1e-6 of the
     * column norm, as test_mrd_film's analytic_jacobian. */
    rd_mrd_film f = make_film(500.0, true);
    uint64_t st = 2718;
    for (int i = 0; i < 100; i++) {
        rd_mrd_state s = random_state(&st);
        double ja[2][4], jf[2][4], v = hypot(s.vx, s.vy);
        double step[4] = {1e-8, 1e-8, 1e-5 * v, 1e-5 * v};
        rd_mrd_force out;
        rd_mrd_force_eval_jac(&f, RD_MRD_PATH_TIME, &s, &out, ja);
        for (int k = 0; k < 4; k++) {
            rd_mrd_state sp = s, sm = s;
            double *vp[4] = {&sp.x, &sp.y, &sp.vx, &sp.vy}, *vm[4] = {&sm.x, &sm.y, &sm.vx, &sm.vy};
            *vp[k] += step[k], *vm[k] -= step[k];
            rd_mrd_force fp, fm;
            rd_mrd_force_eval(&f, RD_MRD_PATH_TIME, &sp, &fp);
            rd_mrd_force_eval(&f, RD_MRD_PATH_TIME, &sm, &fm);
            jf[0][k] = (fp.fx - fm.fx) / (2.0 * step[k]);
            jf[1][k] = (fp.fy - fm.fy) / (2.0 * step[k]);
            double mag = fabs(ja[0][k]) + fabs(ja[1][k]);
            double e = fmax(fabs(ja[0][k] - jf[0][k]), fabs(ja[1][k] - jf[1][k])) / mag;
            ck_assert_msg(e < 1e-6, "state %d column %d: %g", i, k, e);
        }
    }
    rd_mrd_film_free(&f);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("mrd_table");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_table_stations);
    tcase_add_test(tc, test_table_force);
    tcase_add_test(tc, test_table_jacobian);
    suite_add_tcase(s, tc);
    int failed = rd_test_run(s, CK_FORK_GETENV);
    return failed != 0 ? EXIT_FAILURE : EXIT_SUCCESS;
}
