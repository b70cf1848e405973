/* test_mrd_film_gn.c - the squeeze film with Herschel-Bulkley and Casson
 * fluids (models/mrd_film_gn.c, physics-spec §2.13): the Newtonian and
 * bilinear limits of the existing film, a fine quadrature of the velocity
 * profile, and the analytic Jacobian. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "models/mrd_film.h"
#include "support/rd_test.h"

/* The seed paper's damper with a HB fluid of constant K, n (gdot_ref 1/s). */
static void hb_params(rd_mrd_params *p, double K, double n)
{
    rd_mrd_params_default(p);
    p->law = RD_CONST_HB;
    p->shear_rate_ref = 1.0;
    p->consistency = (rd_field_law){RD_FLAW_CONSTANT, 1000.0, {K, 0, 0}};
    p->flow_index = (rd_field_law){RD_FLAW_CONSTANT, 1000.0, {n, 0, 0}};
}

/* n = 1, tau_y = 0 is the Newtonian film: I_p = 4 eta s hl^3/h^3, p_mid =
 * 6 eta s hl^2/h^3 (physics-spec §2.8). The quadrature starts at 1e-17 of
 * the end stress (GN_FLOOR), which drops a part of relative size 1e-51; the
 * rest is Gauss-Legendre on exponentials, so round-off: 1e-13. */
START_TEST(newtonian_limit)
{
    rd_mrd_params p;
    hb_params(&p, 0.3, 1.0);
    p.yield.law = RD_YIELD_ZERO;
    rd_mrd_film f;
    ck_assert_int_eq(rd_mrd_film_init(&f, &p), 0);
    double hl = 0.5 * p.length;
    for (int k = 0; k < 20; k++) {
        double h = 1e-4 + 9e-5 * k, s = 1e-4 * pow(10.0, k / 4.0);
        rd_flow_params q = {0.0, 0.3, 1.0, 0.3, p.core_ratio, 1.0};
        rd_mrd_gn_station_out o;
        ck_assert_int_eq(rd_mrd_gn_station(&f, RD_CONST_HB, &q, h, s, &o), 0);
        double ip = 4.0 * 0.3 * s * hl * hl * hl / (h * h * h),
               pm = 6.0 * 0.3 * s * hl * hl / (h * h * h);
        ck_assert_msg(fabs(o.ip - ip) <= 1e-13 * ip, "h %g s %g: %.15g vs %.15g", h, s, o.ip, ip);
        ck_assert_double_le(fabs(o.p_mid - pm), 1e-13 * pm);
        ck_assert_double_le(fabs(o.gamma - 1.0), 1e-13);
    }
    rd_mrd_film_free(&f);
}
END_TEST

/* n = 1 with a yield stress is the bilinear film (eta = K/gdot_ref, same
 * alpha): stations against rd_mrd_station_ip over 4 decades of the squeeze
 * number, and forces and Jacobians of whole films. The bilinear station is
 * closed form to ~1e-15; ours is Gauss-Legendre (24 points per panel of
 * width 2) and Newton: 1e-11. */
START_TEST(bilinear_limit)
{
    rd_mrd_params pb, ph;
    rd_mrd_params_default(&pb);
    hb_params(&ph, pb.viscosity, 1.0);
    rd_mrd_film fb, fh;
    ck_assert_int_eq(rd_mrd_film_init(&fb, &pb), 0);
    ck_assert_int_eq(rd_mrd_film_init(&fh, &ph), 0);
    for (int k = 0; k < 40; k++) {
        double h = 2e-4 + 4e-5 * (k % 10), s = 1e-5 * pow(10.0, k / 8.0), ty = 50.0 * (1 + k);
        rd_flow_params q = {ty, pb.viscosity, 1.0, pb.viscosity, pb.core_ratio, 1.0};
        rd_mrd_gn_station_out o;
        ck_assert_int_eq(rd_mrd_gn_station(&fh, RD_CONST_HB, &q, h, s, &o), 0);
        double pm, gam, ip = rd_mrd_station_ip(&fb, h, s, ty, &pm, &gam);
        ck_assert_msg(fabs(o.ip - ip) <= 1e-11 * ip, "k %d: I_p %.15g vs %.15g", k, o.ip, ip);
        ck_assert_msg(fabs(o.p_mid - pm) <= 1e-11 * pm, "k %d: p_mid %.15g vs %.15g", k, o.p_mid,
                      pm);
        ck_assert_msg(fabs(o.gamma - gam) <= 1e-9, "k %d: gamma %.15g vs %.15g", k, o.gamma, gam);
    }
    rd_mrd_state st = {3e-4, -2e-4, 0.05, 0.12, 1.5};
    rd_mrd_force a, b;
    double ja[2][4], jb[2][4];
    rd_mrd_force_eval_jac(&fb, RD_MRD_PATH_TIME, &st, &a, ja);
    rd_mrd_force_eval_jac(&fh, RD_MRD_PATH_TIME, &st, &b, jb);
    double fmag = hypot(a.fx, a.fy), jmax = 0;
    ck_assert_double_le(hypot(a.fx - b.fx, a.fy - b.fy), 1e-11 * fmag);
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 4; j++)
            jmax = fmax(jmax, fabs(ja[i][j]));
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 4; j++)
            ck_assert_msg(fabs(ja[i][j] - jb[i][j]) <= 1e-9 * jmax, "J[%d][%d] %.12g vs %.12g", i,
                          j, ja[i][j], jb[i][j]);
    rd_mrd_film_free(&fb);
    rd_mrd_film_free(&fh);
}
END_TEST

/* ---- reference: the velocity profile by fine quadrature ---- */

typedef struct ref_law {
    rd_constitutive law;
    rd_flow_params q;
    double tc, eta_c;
} ref_law;

/* Simpson on [a, b] with n (even) intervals of t gdot(t). */
static double simpson_tg(const ref_law *r, double a, double b, int n)
{
    double hs = (b - a) / n, s = 0;
    for (int i = 0; i <= n; i++) {
        double t = a + i * hs, w = i == 0 || i == n ? 1 : (i % 2 ? 4 : 2);
        s += w * t * rd_flow_rate(r->law, &r->q, r->tc, t);
    }
    return s * hs / 3.0;
}

/* Flow rate per unit width at gradient x: q = 2 int_0^{h/2} y u'(y) dy, by
 * y = t/x the stress across the half gap, split at the yield surface. */
static double ref_q(const ref_law *r, double h, double x)
{
    double tw = 0.5 * x * h, s;
    if (tw <= r->tc)
        s = simpson_tg(r, 0.0, tw, 64);
    else
        s = simpson_tg(r, 0.0, r->tc, 64) + simpson_tg(r, r->tc, tw, 2000);
    return 2.0 * s / (x * x);
}

/* x(Z) from q(x) = s Z by bisection. */
static double ref_x(const ref_law *r, double h, double s, double Z)
{
    double lo = 0.0, hi = 1.0;
    while (ref_q(r, h, hi) < s * Z)
        lo = hi, hi *= 2.0;
    for (int it = 0; it < 80; it++) {
        double mid = 0.5 * (lo + hi);
        if (ref_q(r, h, mid) < s * Z)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* I_p = int_0^hl Z x(Z) dZ by Simpson, split at the end of the full core. */
static double ref_ip(const ref_law *r, double h, double s, double hl)
{
    double zc = fmin(hl, h * h * r->tc / (6.0 * r->eta_c * s)), ip = 0;
    double a[2] = {0.0, zc}, b[2] = {zc, hl};
    for (int piece = 0; piece < 2; piece++) {
        int n = 200;
        double hz = (b[piece] - a[piece]) / n;
        if (!(hz > 0))
            continue;
        for (int i = 0; i <= n; i++) {
            double Z = a[piece] + i * hz, w = i == 0 || i == n ? 1 : (i % 2 ? 4 : 2);
            ip += w * Z * (Z > 0 ? ref_x(r, h, s, Z) : 0.0) * hz / 3.0;
        }
    }
    return ip;
}

/* HB (n = 0.6) and Casson stations against the reference. Its error: Simpson
 * in t with 2000 intervals on a smooth piece (~1e-12), bisection to 2^-80,
 * Simpson in Z with 200 intervals per smooth piece (~1e-9): 1e-7. */
START_TEST(velocity_profile_quadrature)
{
    rd_mrd_params p;
    hb_params(&p, 0.4, 0.6);
    rd_mrd_film f;
    ck_assert_int_eq(rd_mrd_film_init(&f, &p), 0);
    double hl = 0.5 * p.length;
    rd_constitutive laws[2] = {RD_CONST_HB, RD_CONST_CASSON};
    for (int l = 0; l < 2; l++)
        for (int k = 0; k < 3; k++) {
            double h = 3e-4 + 2e-4 * k, s = 0.002 * pow(10.0, k), ty = 200.0 * (k + 1);
            ref_law r = {laws[l], {ty, 0.4, 0.6, 0.1, 300.0, 1.0}, 0, 0};
            r.tc = rd_flow_core_stress(r.law, &r.q);
            r.eta_c = l == 0 ? r.q.alpha * r.q.K / r.q.gdot_ref : r.q.alpha * r.q.eta;
            rd_mrd_gn_station_out o;
            ck_assert_int_eq(rd_mrd_gn_station(&f, laws[l], &r.q, h, s, &o), 0);
            double ip = ref_ip(&r, h, s, hl);
            ck_assert_msg(fabs(o.ip - ip) <= 1e-7 * ip, "law %d k %d: %.12g vs %.12g", l, k, o.ip,
                          ip);
        }
    rd_mrd_film_free(&f);
}
END_TEST

/* The analytic Jacobian of a HB film whose K(H), n(H) and tau_y(H) depend on
 * the field (so on h) against central differences (steps cbrt(eps) c:
 * truncation and round-off ~1e-10 of the entries): 1e-6 of the largest. */
START_TEST(jacobian_fd_hb)
{
    rd_mrd_params p;
    hb_params(&p, 0.4, 0.7);
    p.consistency = (rd_field_law){RD_FLAW_SATURATING, 1000.0, {0.4, 0.9, 60.0}};
    p.flow_index = (rd_field_law){RD_FLAW_SATURATING, 1000.0, {0.8, -0.2, 80.0}};
    rd_mrd_film f;
    ck_assert_int_eq(rd_mrd_film_init(&f, &p), 0);
    rd_mrd_state sts[] = {{3e-4, -2e-4, 0.05, 0.12, 1.5}, {-5e-4, 1e-4, -0.2, 0.03, 0.3}};
    for (int k = 0; k < 2; k++) {
        double ja[2][4], jf[2][4], jmax = 0;
        rd_mrd_force out;
        rd_mrd_force_eval_jac(&f, RD_MRD_PATH_TIME, &sts[k], &out, ja);
        rd_mrd_force_jacobian_fd(&f, RD_MRD_PATH_TIME, &sts[k], jf);
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 4; j++)
                jmax = fmax(jmax, fabs(jf[i][j]));
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 4; j++)
                ck_assert_msg(fabs(ja[i][j] - jf[i][j]) <= 1e-6 * jmax,
                              "state %d J[%d][%d] %.10g vs %.10g", k, i, j, ja[i][j], jf[i][j]);
    }
    rd_mrd_film_free(&f);
}
END_TEST

Suite *mrd_film_gn_suite(void)
{
    Suite *s = suite_create("mrd_film_gn");
    TCase *tc = tcase_create("film");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, newtonian_limit);
    tcase_add_test(tc, bilinear_limit);
    tcase_add_test(tc, velocity_profile_quadrature);
    tcase_add_test(tc, jacobian_fd_hb);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    int failed = rd_test_run(mrd_film_gn_suite(), CK_FORK_GETENV);
    return failed != 0;
}
