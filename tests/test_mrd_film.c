/* test_mrd_film.c - short MR squeeze-film damper model (mrd_film.h).
 *
 * Reference values: physics-spec §2.8 (Newtonian closed forms), §7.3 (unit
 * vectors), §0 item 3 (Sec. 3.1 peak pressures). Each tolerance is derived
 * next to its check.
 */
#include <errno.h>
#include <check.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "models/mrd_film.h"
#include "support/rd_test.h"

static const double pi = 3.14159265358979323846;

static rd_mrd_film film;

static void setup(void)
{
    rd_mrd_params p;
    rd_mrd_params_default(&p);
    ck_assert_int_eq(rd_mrd_film_init(&film, &p), 0);
}

static void teardown(void)
{
    rd_mrd_film_free(&film);
}

static rd_mrd_film make_film(int table_nodes, double alpha, bool clip)
{
    rd_mrd_params p;
    rd_mrd_params_default(&p);
    p.table_nodes = table_nodes, p.core_ratio = alpha, p.yield.clip = clip;
    rd_mrd_film f;
    ck_assert_int_eq(rd_mrd_film_init(&f, &p), 0);
    return f;
}

static double rel(double a, double b)
{
    return fabs(a - b) / fabs(b);
}

/* Random film columns and journal states (physics-spec §2.5), from the
 * reproducible sequence of rd_test_urand. */
static void random_column(uint64_t *st, double *h, double *s, double *ty)
{
    *h = rd_test_urand(st, 1e-4, 2e-3), *s = exp(rd_test_urand(st, log(1e-5), 0.0));
    *ty = exp(rd_test_urand(st, log(3.0), log(6e4)));
}

static rd_mrd_state random_orbit_state(uint64_t *st)
{
    double r = rd_test_urand(st, 0.0, 0.9e-3), a = rd_test_urand(st, 0.0, 2.0 * pi);
    double v = exp(rd_test_urand(st, log(1e-6), 0.0)), b = rd_test_urand(st, 0.0, 2.0 * pi);
    return (rd_mrd_state){r * cos(a), r * sin(a), v * cos(b), v * sin(b),
                          rd_test_urand(st, 0.0, 3.0)};
}

START_TEST(test_column_vectors)
{
    /* physics-spec §7.3, printed to 11 significant digits: 1e-9 relative
     * covers the rounding (5e-11) plus our round-off/quadrature (~1e-13). */
    rd_mrd_column c;
    rd_mrd_column_solve(&film, 4.3e-4, 0.1, 2.6e4, &c);
    ck_assert_int_eq(c.kind, RD_MRD_COL_PARTIAL);
    ck_assert(rel(c.z_c, 5.3522600757e-05) < 1e-9);
    ck_assert(rel(c.x_l, 2.8355082706e+08) < 1e-9);
    ck_assert(rel(c.p_mid, 5.4070033945e+06) < 1e-9);
    ck_assert(rel(c.i_p, 7.5154576403e+04) < 1e-9);
    ck_assert(rel(c.v_c, 6.2769240415e-06) < 1e-9);
    rd_mrd_column_solve(&film, 4.05e-4, 1e-4, 4e4, &c);
    ck_assert(c.full_core);
    ck_assert(rel(c.p_mid, 8.4675439042e+05) < 1e-9);
    ck_assert(rel(c.i_p, 1.4112573174e+04) < 1e-9);
    ck_assert_double_eq(c.v_c, 4.05e-4 * 0.025);
}
END_TEST

START_TEST(test_newtonian_limit_column)
{
    /* tau_y -> 0+: the core correction is O(tau_y/(h x_L)) ~ 1e-13 at
     * tau_y = 1e-9 Pa, so the partial branch (with ~8 u-panels here) must
     * reproduce the Newtonian closed form to quadrature round-off; 1e-8. */
    const double h[] = {1e-4, 4e-4, 1.6e-3}, s[] = {1e-4, 0.21, 1.0};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            rd_mrd_column n, c;
            rd_mrd_column_solve(&film, h[i], s[j], 0.0, &n);
            rd_mrd_column_solve(&film, h[i], s[j], 1e-9, &c);
            ck_assert_int_eq(n.kind, RD_MRD_COL_NEWTONIAN);
            double hl = 0.025, h3 = h[i] * h[i] * h[i];
            ck_assert(rel(n.p_mid, 6.0 * 0.3 * s[j] * hl * hl / h3) < 1e-15);
            ck_assert(rel(n.i_p, 4.0 * 0.3 * s[j] * hl * hl * hl / h3) < 1e-15);
            ck_assert_int_eq(c.kind, RD_MRD_COL_PARTIAL);
            ck_assert_msg(rel(c.p_mid, n.p_mid) < 1e-8, "p_mid %g %g", c.p_mid, n.p_mid);
            ck_assert_msg(rel(c.i_p, n.i_p) < 1e-8, "i_p %.15g %.15g", c.i_p, n.i_p);
            ck_assert(rel(c.x_l, n.x_l) < 1e-8);
        }
}
END_TEST

/* Residual of the cubic relative to the size of its terms (physics-spec §2.4).
 */
static double cubic_residual(double h, double s, double ty, double z, double x)
{
    double tc = rd_fluid_core_stress(ty, 500.0), h3 = h * h * h;
    double B = h * h * ty + 4.0 * 0.3 * s * z, g = 4.0 * ty * tc * tc;
    double f = x * x * (h3 * x - 3.0 * B) + g;
    return fabs(f) / (h3 * x * x * x + 3.0 * fabs(B) * x * x + fabs(g));
}

START_TEST(test_cubic_residual_grid)
{
    /* A root correct to the last bit leaves |f| at the rounding of its
     * terms: about 4 operations, so <= 16 eps of the term sum. */
    const double hs[] = {1e-4, 4e-4, 1e-3, 2e-3}, ss[] = {1e-5, 1e-3, 0.1, 1.0};
    const double ts[] = {1e-6, 3.0, 300.0, 3e4, 6e4, -954.0, -10.0};
    const double zf[] = {1e-12, 1e-9, 1e-6, 1e-3, 0.1, 1.0, 10.0, 1e3};
    int n = 0;
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 4; b++)
            for (int t = 0; t < 7; t++)
                for (int k = 0; k < 8; k++) {
                    double h = hs[a], s = ss[b], ty = ts[t];
                    double tc = rd_fluid_core_stress(ty, 500.0);
                    double zc = ty > 0.0 ? tc * h * h / (6.0 * 150.0 * s) : 0.0;
                    double z = ty > 0.0 ? zc * (1.0 + zf[k]) : 1e-3 * zf[k];
                    double x = rd_mrd_cubic_root(&film, h, s, ty, z);
                    double r = cubic_residual(h, s, ty, z, x);
                    ck_assert_msg(r <= 16.0 * DBL_EPSILON, "h %g s %g ty %g z %g: %g", h, s, ty, z,
                                  r);
                    double beta = (h * h * ty + 4.0 * 0.3 * s * z) / (h * h * h);
                    if (ty > 0.0) /* largest root: in [max(p_c, 2 beta), 3 beta] */
                        ck_assert(x >= 2.0 * beta && x <= 3.0 * beta * (1.0 + 1e-15) &&
                                  x >= 2.0 * tc / h * (1.0 - 1e-9));
                    else
                        ck_assert(x > 0.0);
                    n++;
                }
    ck_assert_int_eq(n, 896);
}
END_TEST

START_TEST(test_z_of_x_roundtrip)
{
    /* x -> Z(x) -> root: conditioning |d ln x / d ln Z| <= alpha near p_c;
     * 1e-10 allows alpha * 16 eps ~ 2e-12 with a 50x margin. */
    const double ty[] = {2.6e4, 300.0, -954.0};
    for (int i = 0; i < 3; i++) {
        rd_mrd_column c;
        rd_mrd_column_solve(&film, 4.3e-4, 0.1, ty[i], &c);
        ck_assert(rel(rd_mrd_column_z_of_x(&film, &c, c.x_l), 0.025) < 1e-10);
        if (ty[i] > 0.0)
            ck_assert(rel(rd_mrd_column_z_of_x(&film, &c, c.x_c), c.z_c) < 1e-12);
        for (int k = 1; k < 10; k++) {
            double x = c.x_c + (c.x_l - c.x_c) * k / 10.0;
            double z = rd_mrd_column_z_of_x(&film, &c, x);
            double x2 = rd_mrd_cubic_root(&film, c.h, c.s, c.tau_y, z);
            ck_assert_msg(rel(x2, x) < 1e-10, "ty %g k %d", ty[i], k);
        }
    }
}
END_TEST

/* 5-point Gauss on [a, b] of p(Z) (or of the core thickness). */
static double gauss5(const rd_mrd_column *c, double a, double b, bool core)
{
    static const double t5[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                 0.9061798459386640};
    static const double w5[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                 0.4786286704993665, 0.2369268850561891};
    double sum = 0.0;
    for (int k = 0; k < 5; k++) {
        double z = a + 0.5 * (b - a) * (1.0 + t5[k]), v, lo, hi;
        if (core) {
            rd_mrd_column_yield_surface(&film, c, z, &lo, &hi);
            v = hi - lo;
        } else {
            v = rd_mrd_column_pressure(&film, c, z);
        }
        sum += 0.5 * (b - a) * w5[k] * v;
    }
    return sum;
}

/* Integral over 0..L/2 split at Z_c. x(Z) has a square-root branch point a
 * little below Z_c (where Z'(x) = 0, physics-spec §2.4), so the yielded zone
 * uses panels graded geometrically towards Z_c (ratio 0.8: each panel's
 * half-width is <= 1/8 of its distance to the branch point, so 5-point Gauss
 * is accurate to ~1e-13 per panel) down to 1e-15 of the zone. */
static double profile_integral(const rd_mrd_column *c, bool core)
{
    double zc = c->z_c, hl = 0.025, sum = 0.0;
    for (int i = 0; i < 4; i++)
        sum += gauss5(c, zc * i / 4.0, zc * (i + 1) / 4.0, core);
    double w = hl - zc;
    for (double q = 1.0; q * w > 1e-15 * w; q *= 0.8)
        sum += gauss5(c, zc + 0.8 * q * w, zc + q * w, core);
    return sum;
}

START_TEST(test_profiles_vs_integrals)
{
    /* 300 random states as in physics-spec §2.5. I_p and V_c (u-quadrature)
     * must equal direct integrals of p(Z) and of the yield-surface gap,
     * computed by graded 5-point Gauss (error ~1e-13, see profile_integral). Tolerance 1e-9. Also
     * p(0) = p_mid, p(L/2) = 0 and continuity of p at Z_c to round-off. */
    uint64_t st = 12345;
    for (int i = 0; i < 300; i++) {
        double h, s, ty;
        random_column(&st, &h, &s, &ty);
        rd_mrd_column c;
        rd_mrd_column_solve(&film, h, s, ty, &c);
        double zc = c.z_c, ip = profile_integral(&c, false), vc = profile_integral(&c, true);
        ck_assert_msg(rel(ip, c.i_p) < 1e-9, "state %d: I_p %.15g vs %.15g", i, c.i_p, ip);
        ck_assert_msg(rel(vc, c.v_c) < 1e-9, "state %d: V_c %.15g vs %.15g", i, c.v_c, vc);
        ck_assert(rel(rd_mrd_column_pressure(&film, &c, 0.0), c.p_mid) < 1e-14);
        ck_assert_double_eq(rd_mrd_column_pressure(&film, &c, 0.025), 0.0);
        if (c.kind == RD_MRD_COL_PARTIAL) {
            double pm = rd_mrd_column_pressure(&film, &c, zc * (1.0 - 1e-13));
            double pp = rd_mrd_column_pressure(&film, &c, zc * (1.0 + 1e-13));
            ck_assert(rel(pp, pm) < 1e-9);
        }
    }
}
END_TEST

static double newt_fr(double eps)
{
    double k = 0.3 * 0.075 * pow(0.05, 3) * 350.0 / 1e-6;
    return -k * 2.0 * eps * eps / pow(1.0 - eps * eps, 2);
}

static double newt_ft(double eps)
{
    double k = 0.3 * 0.075 * pow(0.05, 3) * 350.0 / 1e-6;
    return -k * pi * eps / (2.0 * pow(1.0 - eps * eps, 1.5));
}

START_TEST(test_newtonian_forces)
{
    /* physics-spec §2.8: with 400 cosine-clustered nodes the Newtonian error
     * is ~2e-10 (F_r) and ~1e-14 (F_t) (midpoint rule, O(n^-4) here since the
     * integrand vanishes with its derivative at the arc ends); 1e-8. */
    rd_mrd_orbit o = {6e-4, 350.0, 0.0};
    rd_mrd_orbit_result r;
    ck_assert(rd_mrd_orbit_characterise(&film, &o, &r));
    ck_assert(rel(r.f_r, newt_fr(0.6)) < 1e-8);
    ck_assert(rel(r.f_t, newt_ft(0.6)) < 1e-8);
    ck_assert_double_eq_tol(r.f_r, -1730.347, 5e-4); /* printed to 3 decimals */
    ck_assert_double_eq_tol(r.f_t, -1812.015, 5e-4);
    /* Peak of p_mid = 1.5 eta L^2 e Omega sin(theta)/h^3 at 2 eps cos^2 + cos
     * - 3 eps = 0. The golden search brackets theta to 1e-12; a flat maximum
     * makes p exact to ~1e-16 and theta to ~sqrt(eps): 1e-12 / 1e-6. */
    double ct = (-1.0 + sqrt(1.0 + 24.0 * 0.36)) / 2.4, th = acos(ct);
    double h = 1e-3 - 6e-4 * ct, pm = 1.5 * 0.3 * 0.0025 * 6e-4 * 350.0 * sin(th) / pow(h, 3);
    ck_assert(rel(r.p_max, pm) < 1e-12);
    ck_assert_double_eq_tol(r.theta_pmax, th, 1e-6);
    ck_assert_double_eq_tol(r.p_max, 1.0673e6, 50.0);
    ck_assert_double_eq_tol(r.theta_pmax, 0.5012, 5e-5);
    ck_assert_double_eq(r.core_fraction, 0.0);
    ck_assert(rel(r.k_eq, -newt_fr(0.6) / 6e-4) < 1e-8);
    ck_assert(rel(r.c_eq, -newt_ft(0.6) / (6e-4 * 350.0)) < 1e-8);
}
END_TEST

START_TEST(test_force_vectors)
{
    /* physics-spec §7.3 vectors are converged values (400 nodes still leave
     * 1.2e-6 at 0.5 A): use 20000 nodes, where the discretisation error is
     * below 1e-9 (O(n^-2) from the 400-node error). Tolerance: half a unit of
     * the last printed digit plus 1e-9 relative. */
    rd_mrd_film f = make_film(20000, 500.0, true);
    const rd_mrd_state st[3] = {
        {6e-4, 0, 0, 0.21, 0.5}, {0, 0, 0.1, 0, 1.0}, {5e-4, 5e-4, -0.02, 0.01, 2.0}};
    const double ref[3][2] = {
        {-6570.1168, -5915.98123}, {-5219.73044, 0.0}, {3369.11327, -11232.6801}};
    const double tol[3][2] = {{5e-5, 5e-6}, {5e-6, 1e-8}, {5e-6, 5e-5}};
    for (int i = 0; i < 3; i++) {
        rd_mrd_force out;
        rd_mrd_force_eval(&f, RD_MRD_PATH_TABLE, &st[i], &out);
        ck_assert_msg(fabs(out.fx - ref[i][0]) <= tol[i][0] + 1e-9 * fabs(ref[i][0]),
                      "vector %d: fx %.10g", i, out.fx);
        ck_assert_msg(fabs(out.fy - ref[i][1]) <= tol[i][1] + 1e-9 * fabs(ref[i][1]),
                      "vector %d: fy %.10g", i, out.fy);
        ck_assert(!out.contact);
    }
    rd_mrd_film_free(&f);
}
END_TEST

START_TEST(test_convergence_table)
{
    /* physics-spec §2.7 table (errors vs a converged reference) at eps = 0.6;
     * here vs the 400-node path. The table has 1-2 significant digits and
     * the 400-node reference itself is off by <= 1.2e-6 (F_r at 0.5 A), so
     * the bound is 1.5 x table + 2e-6 (F_r) / 1.5 x table + 1e-8 (F_t). */
    const double cur[3] = {0.0, 0.5, 2.0};
    const int nodes[4] = {16, 32, 64, 128};
    const double tab[3][4][2] = {
        {{7e-5, 1e-6}, {4e-6, 2e-8}, {3e-7, 3e-10}, {2e-8, 4e-12}},
        {{2.8e-3, 1.5e-5}, {8.9e-4, 1.3e-6}, {2.8e-4, 1.6e-7}, {3.2e-5, 1.2e-8}},
        {{4.5e-3, 1.8e-5}, {1.3e-4, 2e-6}, {5.8e-5, 1.2e-7}, {1e-5, 5e-9}}};
    for (int i = 0; i < 3; i++) {
        rd_mrd_state st = {6e-4, 0.0, 0.0, 0.21, cur[i]};
        rd_mrd_force ref;
        rd_mrd_force_eval(&film, RD_MRD_PATH_TABLE, &st, &ref);
        for (int k = 0; k < 4; k++) {
            rd_mrd_params p = film.p;
            p.nodes = nodes[k];
            rd_mrd_film f;
            ck_assert_int_eq(rd_mrd_film_init(&f, &p), 0);
            rd_mrd_force out;
            rd_mrd_force_eval(&f, RD_MRD_PATH_TIME, &st, &out);
            ck_assert_msg(rel(out.fx, ref.fx) <= 1.5 * tab[i][k][0] + 2e-6, "I %g n %d F_r %g",
                          cur[i], nodes[k], rel(out.fx, ref.fx));
            ck_assert_msg(rel(out.fy, ref.fy) <= 1.5 * tab[i][k][1] + 1e-8, "I %g n %d F_t %g",
                          cur[i], nodes[k], rel(out.fy, ref.fy));
            rd_mrd_film_free(&f);
        }
    }
}
END_TEST

START_TEST(test_sec31_pmax)
{
    /* physics-spec §0 item 3 / §2.8, printed to 4 significant digits (in MPa):
     * half a unit of the last digit, 0.5 kPa. */
    const double cur[4] = {0.5, 2.0, 3.0, 0.0}, ref[4] = {4.616e6, 8.472e6, 8.511e6, 1.067e6};
    for (int i = 0; i < 4; i++) {
        rd_mrd_orbit o = {6e-4, 350.0, cur[i]};
        rd_mrd_orbit_result r;
        ck_assert(rd_mrd_orbit_characterise(&film, &o, &r));
        ck_assert_msg(fabs(r.p_max - ref[i]) <= 500.0, "I %g: p_max %.7g", cur[i], r.p_max);
        ck_assert(r.full_core_fraction < 0.06); /* §2.10: below 6 % */
        ck_assert(r.k_eq > 0.0 && r.c_eq > 0.0);
    }
    /* §0 item 5: line-of-centres peak at 0.5 A is 0.277 rad (3 decimals). */
    rd_mrd_orbit o = {6e-4, 350.0, 0.5};
    rd_mrd_orbit_result r;
    rd_mrd_orbit_characterise(&film, &o, &r);
    ck_assert_double_eq_tol(r.theta_pmax, 0.277, 5e-4);
    ck_assert(r.core_fraction > 0.0 && r.core_fraction < 1.0);
    /* Paper-compat (clip off): 0.931 MPa at 0 A. */
    rd_mrd_film f = make_film(400, 500.0, false);
    o.current = 0.0;
    ck_assert(rd_mrd_orbit_characterise(&f, &o, &r));
    ck_assert_msg(fabs(r.p_max - 0.931e6) <= 500.0, "clip off: %.7g", r.p_max);
    rd_mrd_film_free(&f);
    /* Bingham limit (alpha = 1e6) at 0.5 A: 4.626 MPa (§2.8). */
    f = make_film(400, RD_BINGHAM_RATIO, true);
    o.current = 0.5;
    ck_assert(rd_mrd_orbit_characterise(&f, &o, &r));
    ck_assert_msg(fabs(r.p_max - 4.626e6) <= 500.0, "Bingham: %.7g", r.p_max);
    rd_mrd_film_free(&f);
}
END_TEST

START_TEST(test_bingham_limit)
{
    /* alpha -> inf: x_L tends to the root of Zapomel's Bingham cubic
     * h^3 x^3 - 3 (h^2 tau_y + 4 eta s Z) x^2 - ... + 4 tau_y^3 (tau_c = tau_y).
     * tau_c - tau_y = tau_y/(alpha-1), so the residual is O(1/alpha): with
     * alpha = 1e6 it must be below 1e-5 of the term sum, and the distance to
     * the alpha = 1e6 result must shrink as alpha grows. */
    double h = 4.3e-4, s = 0.1, ty = 2.6e4, z = 0.025;
    rd_mrd_film fb = make_film(400, 1e6, true);
    rd_mrd_column cb;
    rd_mrd_column_solve(&fb, h, s, ty, &cb);
    double h3 = h * h * h, B = h * h * ty + 4.0 * 0.3 * s * z, x = cb.x_l;
    double f = h3 * x * x * x - 3.0 * B * x * x + 4.0 * ty * ty * ty;
    ck_assert(fabs(f) / (h3 * x * x * x + 3.0 * B * x * x) < 1e-5);
    double prev = INFINITY;
    const double alphas[4] = {50.0, 500.0, 5e3, 5e4};
    for (int i = 0; i < 4; i++) {
        rd_mrd_film fa = make_film(400, alphas[i], true);
        rd_mrd_column ca;
        rd_mrd_column_solve(&fa, h, s, ty, &ca);
        double d = rel(ca.p_mid, cb.p_mid);
        ck_assert(d < prev);
        prev = d;
        rd_mrd_film_free(&fa);
    }
    rd_mrd_film_free(&fb);
}
END_TEST

START_TEST(test_continuity_dissipation)
{
    /* F . v <= 0 for every state (I_p >= 0, s >= 0 on the arc): exact in
     * floating point up to the rounding of the sum, 1e-12 |F||v|. */
    uint64_t st = 777;
    for (int i = 0; i < 300; i++) {
        rd_mrd_state s = random_orbit_state(&st);
        double vr = hypot(s.vx, s.vy);
        rd_mrd_force out;
        rd_mrd_force_eval(&film, RD_MRD_PATH_TIME, &s, &out);
        ck_assert(isfinite(out.fx) && isfinite(out.fy));
        ck_assert(out.fx * s.vx + out.fy * s.vy <= 1e-12 * hypot(out.fx, out.fy) * vr);
    }
    /* v = 0: no force; the s -> 0 limit is continuous (viscous core, §2.5
     * item 4): |F| decreases with |v| and vanishes linearly (full core). */
    rd_mrd_state s = {6e-4, 0.0, 0.0, 0.0, 0.5};
    rd_mrd_force out;
    rd_mrd_force_eval(&film, RD_MRD_PATH_TIME, &s, &out);
    ck_assert(out.fx == 0.0 && out.fy == 0.0 && !out.contact);
    double last = INFINITY, prev = INFINITY;
    for (int k = 0; k < 8; k++) {
        s.vy = 0.21 * pow(10.0, -k);
        rd_mrd_force_eval(&film, RD_MRD_PATH_TIME, &s, &out);
        double mag = hypot(out.fx, out.fy);
        ck_assert(mag < last);
        prev = last, last = mag;
    }
    /* At |v| ~ 1e-7 m/s every station is fully cored (6 eta_c s L/2 <<
     * tau_c h^2), where F is exactly linear in v: ratio 10 to round-off. */
    ck_assert(rel(prev / last, 10.0) < 1e-12);
    /* hdot = 0 columns are finite and carry no pressure for tau_y >= 0. */
    const double tys[3] = {0.0, 2e4, -954.0};
    for (int i = 0; i < 3; i++) {
        rd_mrd_column c;
        rd_mrd_column_solve(&film, 5e-4, 0.0, tys[i], &c);
        ck_assert(isfinite(c.p_mid) && isfinite(c.i_p) && isfinite(c.v_c));
        if (tys[i] >= 0.0)
            ck_assert(c.p_mid == 0.0 && c.i_p == 0.0);
    }
}
END_TEST

START_TEST(test_contact_guard)
{
    rd_mrd_state s = {0.9999e-3, 0.0, 0.01, 0.05, 1.0};
    rd_mrd_force out;
    rd_mrd_force_eval(&film, RD_MRD_PATH_TIME, &s, &out);
    ck_assert(out.contact);
    ck_assert(isfinite(out.fx) && isfinite(out.fy) && isfinite(out.p_max));
    s.x = 2e-3; /* outside the clearance: still finite */
    rd_mrd_force_eval(&film, RD_MRD_PATH_TIME, &s, &out);
    ck_assert(out.contact && isfinite(out.fx) && isfinite(out.fy));
    s.x = 5e-4;
    rd_mrd_force_eval(&film, RD_MRD_PATH_TIME, &s, &out);
    ck_assert(!out.contact);
}
END_TEST

START_TEST(test_jacobian)
{
    /* Newtonian force is homogeneous of degree 1 in v at fixed position, so
     * J_v v = F (Euler). Central FD error ~ (cbrt eps)^2 ~ 4e-11 relative;
     * tolerance 1e-7. With current on, compare with a 10x larger FD step:
     * both O(step^2), so they agree to ~1e-8; tolerance 1e-6 of |J|. */
    rd_mrd_state s = {3e-4, -2e-4, 0.05, 0.12, 0.0};
    double j[2][4];
    rd_mrd_force out;
    rd_mrd_force_eval(&film, RD_MRD_PATH_TIME, &s, &out);
    rd_mrd_force_jacobian(&film, RD_MRD_PATH_TIME, &s, j);
    ck_assert(rel(j[0][2] * s.vx + j[0][3] * s.vy, out.fx) < 1e-7);
    ck_assert(rel(j[1][2] * s.vx + j[1][3] * s.vy, out.fy) < 1e-7);
    s.current = 0.5;
    rd_mrd_force_jacobian(&film, RD_MRD_PATH_TIME, &s, j);
    double scale[4] = {1e-3, 1e-3, 0.13, 0.13}, d = 10.0 * cbrt(DBL_EPSILON);
    for (int k = 0; k < 4; k++) {
        rd_mrd_state sp = s, sm = s;
        double *vp[4] = {&sp.x, &sp.y, &sp.vx, &sp.vy}, *vm[4] = {&sm.x, &sm.y, &sm.vx, &sm.vy};
        *vp[k] += d * scale[k];
        *vm[k] -= d * scale[k];
        rd_mrd_force fp, fm;
        rd_mrd_force_eval(&film, RD_MRD_PATH_TIME, &sp, &fp);
        rd_mrd_force_eval(&film, RD_MRD_PATH_TIME, &sm, &fm);
        double jx = (fp.fx - fm.fx) / (2.0 * d * scale[k]);
        double jy = (fp.fy - fm.fy) / (2.0 * d * scale[k]);
        double mag = fabs(j[0][k]) + fabs(j[1][k]);
        ck_assert_msg(fabs(jx - j[0][k]) < 1e-6 * mag && fabs(jy - j[1][k]) < 1e-6 * mag,
                      "column %d", k);
    }
}
END_TEST

START_TEST(test_distributions_and_input)
{
    rd_mrd_orbit o = {6e-4, 350.0, 0.5};
    ck_assert_double_eq(rd_mrd_orbit_pressure(&film, &o, -0.5, 0.0), 0.0); /* cavitated */
    double lo, hi;
    ck_assert(!rd_mrd_orbit_yield_surface(&film, &o, -0.5, 0.0, &lo, &hi));
    ck_assert(rd_mrd_orbit_yield_surface(&film, &o, 0.3, 0.02, &lo, &hi));
    ck_assert(0.0 <= lo && lo < hi && hi <= 1e-3 - 6e-4 * cos(0.3));
    ck_assert(rd_mrd_orbit_yield_surface(&film, &o, 0.3, 0.0, &lo, &hi)); /* full at Z=0 */
    ck_assert_double_eq(lo, 0.0);
    rd_mrd_orbit bad = {2e-3, 350.0, 0.5};
    rd_mrd_orbit_result r;
    ck_assert(!rd_mrd_orbit_characterise(&film, &bad, &r));
    rd_mrd_params p = film.p;
    const char *why = NULL;
    p.core_ratio = 1.0;
    ck_assert(!rd_mrd_params_valid(&p, &why));
    ck_assert_ptr_nonnull(why);
    rd_mrd_film f;
    ck_assert_int_eq(rd_mrd_film_init(&f, &p), -EINVAL);
    rd_mrd_film_free(&f);
}
END_TEST

/* ------------------------------------------- fast path (closed form) */

/* Largest relative station difference (I_p, p_mid), closed form vs
 * quadrature, over the physics-spec §2.5 sample: worst[0] over all
 * stations, worst[1] over partial cores with U = ln(x_L/p_c) >= 0.3; counts
 * the stations on each side of the series / antiderivative switch (U = 0.4). */
static void station_worst(const rd_mrd_film *f, int n, double worst[2], int *n_lo, int *n_hi)
{
    uint64_t st = 4242;
    worst[0] = worst[1] = 0.0;
    *n_lo = *n_hi = 0;
    for (int i = 0; i < n; i++) {
        double h, s, ty, pm;
        random_column(&st, &h, &s, &ty);
        rd_mrd_column c;
        rd_mrd_column_solve(f, h, s, ty, &c);
        double ip = rd_mrd_station_ip(f, h, s, ty, &pm, NULL);
        double e = fmax(rel(ip, c.i_p), rel(pm, c.p_mid));
        worst[0] = fmax(worst[0], e);
        if (c.kind != RD_MRD_COL_PARTIAL)
            continue;
        double U = log(c.x_l / c.x_c);
        *(U < 0.4 ? n_lo : n_hi) += 1;
        worst[1] = U >= 0.3 ? fmax(worst[1], e) : worst[1];
    }
}

START_TEST(test_station_closed_form)
{
    /* Both sides reach round-off in I_p given x_L (Gauss: ~1e-15; closed
     * form: <= 1.5e-15 against long double, docs/mrd-model.md), so the
     * difference is set by x_L, which the two sides find from differently
     * rounded cubics (scaled vs dimensional). Near the full-core boundary its
     * condition number is ~3 alpha (g'(1) = 2/alpha against O(1) terms), i.e.
     * ~1.7e-13 at alpha = 500 and ~3e-10 for Bingham, amplified ~3x into I_p
     * (d ln Q/dU = 3 at U = 0): bounds 1e-12 and 2e-9 for the difference
     * (200000 samples: worst 8.8e-13, 3.3e-10). For U >= 0.3 the root is
     * well conditioned (~30 eps) and the bound is 3e-14 (measured 1.3e-14);
     * this also guards the accuracy of the series just below U = 0.4. */
    int lo, hi;
    double w[2];
    station_worst(&film, 2000, w, &lo, &hi);
    ck_assert_msg(w[0] < 1e-12 && w[1] < 3e-14, "alpha 500: %g %g", w[0], w[1]);
    ck_assert(lo > 100 && hi > 100); /* both evaluation branches exercised */
    rd_mrd_film fb = make_film(400, RD_BINGHAM_RATIO, true), f2 = make_film(400, 2.0, true);
    station_worst(&fb, 500, w, &lo, &hi);
    ck_assert_msg(w[0] < 2e-9 && w[1] < 3e-14, "Bingham: %g %g", w[0], w[1]);
    station_worst(&f2, 500, w, &lo, &hi);
    ck_assert_msg(w[0] < 1e-12 && w[1] < 3e-14, "alpha 2: %g %g", w[0], w[1]);
    rd_mrd_film_free(&fb);
    rd_mrd_film_free(&f2);
    /* Limits: tau_y = 0 and full core are the closed forms themselves. */
    double pm, g;
    rd_mrd_column c;
    rd_mrd_column_solve(&film, 4.05e-4, 1e-4, 4e4, &c);
    ck_assert(c.full_core);
    ck_assert(rel(rd_mrd_station_ip(&film, 4.05e-4, 1e-4, 4e4, &pm, &g), c.i_p) < 1e-15);
    ck_assert(g == 1.0 && rel(pm, c.p_mid) < 1e-15);
    ck_assert(rd_mrd_station_ip(&film, 5e-4, 0.0, 2e4, &pm, &g) == 0.0 && pm == 0.0);
}
END_TEST

START_TEST(test_station_gamma)
{
    /* gamma = d ln I_p/d ln s (closed form) vs a central difference in ln s
     * with step 1e-5. Truncation ~ step^2 gamma''/6: gamma bends from 1 on a
     * scale eps = lambda/lambda_c - 1 near the full-core boundary, so this is
     * ~(step/eps)^2 / 6 * |1 - gamma|, ~2e-8 at eps = 3e-3 (with step 1e-4 it
     * reached 1.6e-6 there); round-off ~ 3 alpha eps/step ~ 2e-8 (root
     * conditioning). 20000 states: worst 9e-8; tolerance 1e-6. The h and
     * tau_y derivatives follow from scaling (I_p = tau_c L^2 G(lambda)/(18 h));
     * check them the same way. */
    uint64_t st = 99;
    for (int i = 0; i < 200; i++) {
        double h, s, ty, g, d = 1e-5;
        random_column(&st, &h, &s, &ty);
        double ip = rd_mrd_station_ip(&film, h, s, ty, NULL, &g);
        if (!(ip > 0.0))
            continue;
        double ls = log(rd_mrd_station_ip(&film, h, s * exp(d), ty, NULL, NULL)) -
                    log(rd_mrd_station_ip(&film, h, s * exp(-d), ty, NULL, NULL));
        double lh = log(rd_mrd_station_ip(&film, h * exp(d), s, ty, NULL, NULL)) -
                    log(rd_mrd_station_ip(&film, h * exp(-d), s, ty, NULL, NULL));
        double lt = log(rd_mrd_station_ip(&film, h, s, ty * exp(d), NULL, NULL)) -
                    log(rd_mrd_station_ip(&film, h, s, ty * exp(-d), NULL, NULL));
        ck_assert_msg(fabs(ls / (2.0 * d) - g) < 1e-6, "state %d: gamma %.12g fd %.12g", i, g,
                      ls / (2.0 * d));
        ck_assert_msg(fabs(lh / (2.0 * d) - (-1.0 - 2.0 * g)) < 1e-6, "state %d: h", i);
        ck_assert_msg(fabs(lt / (2.0 * d) - (1.0 - g)) < 1e-6, "state %d: tau_y", i);
    }
}
END_TEST

START_TEST(test_fast_vs_reference_force)
{
    /* Same nodes, same weights: the force difference is the station
     * difference (<= 1e-12, test_station_closed_form) summed with positive
     * weights, plus sum rounding ~n eps. Tolerance 1e-10 of |F| on both paths,
     * 300 random states with 0..3 A; p_max and its angle likewise. */
    uint64_t st = 31337;
    const rd_mrd_path paths[2] = {RD_MRD_PATH_TIME, RD_MRD_PATH_TABLE};
    for (int i = 0; i < 300; i++) {
        rd_mrd_state s = random_orbit_state(&st);
        for (int k = 0; k < 2; k++) {
            rd_mrd_force a, b;
            rd_mrd_force_eval(&film, paths[k], &s, &a);
            rd_mrd_force_eval_reference(&film, paths[k], &s, &b);
            double mag = hypot(b.fx, b.fy);
            ck_assert_msg(hypot(a.fx - b.fx, a.fy - b.fy) <= 1e-10 * mag, "state %d path %d", i, k);
            /* The argmax node is the same unless two nodes tie to ~1e-13. */
            ck_assert(rel(a.p_max, b.p_max) < 1e-10);
            ck_assert(a.phi_pmax == b.phi_pmax || rel(a.p_max, b.p_max) > 0.0);
            ck_assert(a.contact == b.contact && a.h_least == b.h_least);
        }
    }
    /* Clip off at 0 A (tau_y < 0 everywhere): the fast path uses the
     * quadrature station, so both agree exactly. */
    rd_mrd_film f = make_film(400, 500.0, false);
    rd_mrd_state s = {6e-4, 0.0, 0.0, 0.21, 0.0};
    rd_mrd_force a, b;
    rd_mrd_force_eval(&f, RD_MRD_PATH_TIME, &s, &a);
    rd_mrd_force_eval_reference(&f, RD_MRD_PATH_TIME, &s, &b);
    ck_assert(a.fx == b.fx && a.fy == b.fy && a.fx != 0.0);
    rd_mrd_film_free(&f);
}
END_TEST

/* Central differences with steps proportional to the state (1e-5 c for
 * positions, 1e-5 |v| for velocities). */
static void jac_central(const rd_mrd_state *s, double jac[2][4])
{
    double v = hypot(s->vx, s->vy), step[4] = {1e-8, 1e-8, 1e-5 * v, 1e-5 * v};
    for (int k = 0; k < 4; k++) {
        rd_mrd_state sp = *s, sm = *s;
        double *vp[4] = {&sp.x, &sp.y, &sp.vx, &sp.vy}, *vm[4] = {&sm.x, &sm.y, &sm.vx, &sm.vy};
        *vp[k] += step[k];
        *vm[k] -= step[k];
        rd_mrd_force fp, fm;
        rd_mrd_force_eval(&film, RD_MRD_PATH_TIME, &sp, &fp);
        rd_mrd_force_eval(&film, RD_MRD_PATH_TIME, &sm, &fm);
        jac[0][k] = (fp.fx - fm.fx) / (2.0 * step[k]);
        jac[1][k] = (fp.fy - fm.fy) / (2.0 * step[k]);
    }
}

static double jac_diff(double a[2][4], double b[2][4], int k)
{
    double mag = fabs(a[0][k]) + fabs(a[1][k]);
    return fmax(fabs(a[0][k] - b[0][k]), fabs(a[1][k] - b[1][k])) / mag;
}

START_TEST(test_analytic_jacobian)
{
    /* The analytic Jacobian is the exact derivative of the discrete node
     * sum, so it must match central differences of the same sum. With
     * relative steps 1e-5 the FD truncation is ~1e-10 relative (second
     * order; measured 2e-8 at 1e-6 c, falling as step^2, so it is FD error),
     * round-off ~eps/1e-5 ~ 2e-11: tolerance 1e-6 of the column norm. I_p is
     * only C1 where a node crosses the full-core boundary, an O(step) FD
     * error there, still < 1e-6 at these steps. The model's own FD
     * (velocity step floor c * 1/s) is as accurate only for |v| >> c * 1/s. */
    uint64_t st = 2718;
    for (int i = 0; i < 100; i++) {
        rd_mrd_state s = random_orbit_state(&st);
        double ja[2][4], jf[2][4];
        rd_mrd_force out, ref;
        rd_mrd_force_eval_jac(&film, RD_MRD_PATH_TIME, &s, &out, ja);
        rd_mrd_force_eval(&film, RD_MRD_PATH_TIME, &s, &ref);
        ck_assert(out.fx == ref.fx && out.fy == ref.fy); /* same force in one pass */
        jac_central(&s, jf);
        for (int k = 0; k < 4; k++)
            ck_assert_msg(jac_diff(ja, jf, k) < 1e-6, "state %d column %d: %g", i, k,
                          jac_diff(ja, jf, k));
        if (hypot(s.vx, s.vy) > 0.01) {
            rd_mrd_force_jacobian_fd(&film, RD_MRD_PATH_TIME, &s, jf);
            for (int k = 0; k < 4; k++)
                ck_assert_msg(jac_diff(ja, jf, k) < 1e-6, "state %d column %d (model FD)", i, k);
        }
    }
    /* Newtonian: F is homogeneous of degree 1 in v, J_v v = F to round-off
     * (gamma = 1 at every node): 1e-13. */
    rd_mrd_state s = {3e-4, -2e-4, 0.05, 0.12, 0.0};
    double j[2][4];
    rd_mrd_force out;
    rd_mrd_force_eval_jac(&film, RD_MRD_PATH_TIME, &s, &out, j);
    ck_assert(rel(j[0][2] * s.vx + j[0][3] * s.vy, out.fx) < 1e-13);
    ck_assert(rel(j[1][2] * s.vx + j[1][3] * s.vy, out.fy) < 1e-13);
    /* Clip off (tau_y < 0 nodes) falls back to central differences. */
    rd_mrd_film f = make_film(400, 500.0, false);
    double jf[2][4];
    rd_mrd_force_jacobian(&f, RD_MRD_PATH_TIME, &s, j);
    rd_mrd_force_jacobian_fd(&f, RD_MRD_PATH_TIME, &s, jf);
    for (int k = 0; k < 4; k++)
        ck_assert(j[0][k] == jf[0][k] && j[1][k] == jf[1][k]);
    rd_mrd_film_free(&f);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("mrd_film");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, test_column_vectors);
    tcase_add_test(tc, test_newtonian_limit_column);
    tcase_add_test(tc, test_cubic_residual_grid);
    tcase_add_test(tc, test_z_of_x_roundtrip);
    tcase_add_test(tc, test_profiles_vs_integrals);
    tcase_add_test(tc, test_newtonian_forces);
    tcase_add_test(tc, test_force_vectors);
    tcase_add_test(tc, test_convergence_table);
    tcase_add_test(tc, test_sec31_pmax);
    tcase_add_test(tc, test_bingham_limit);
    tcase_add_test(tc, test_continuity_dissipation);
    tcase_add_test(tc, test_contact_guard);
    tcase_add_test(tc, test_jacobian);
    tcase_add_test(tc, test_distributions_and_input);
    tcase_add_test(tc, test_station_closed_form);
    tcase_add_test(tc, test_station_gamma);
    tcase_add_test(tc, test_fast_vs_reference_force);
    tcase_add_test(tc, test_analytic_jacobian);
    suite_add_tcase(s, tc);
    int failed = rd_test_run(s, CK_FORK_GETENV);
    return failed != 0 ? EXIT_FAILURE : EXIT_SUCCESS;
}
