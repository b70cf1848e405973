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

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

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

/* ---- K_eq and C_eq on a circular centred orbit (physics-spec §2.10) ---- */

/* n-point Gauss-Legendre nodes and weights on [0, 1] (Newton on P_n from
 * Chebyshev guesses; written here so the references share no code with the
 * film). */
static void gauss01(int n, double *t, double *w)
{
    for (int i = 0; i < n; i++) {
        double x = cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = x;
            for (int k = 2; k <= n; k++) {
                double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                p0 = p1, p1 = p2;
            }
            dp = n * (x * p1 - p0) / (x * x - 1.0);
            double dx = p1 / dp;
            x -= dx;
            if (fabs(dx) < 1e-16)
                break;
        }
        t[i] = 0.5 * (1.0 - x);
        w[i] = 1.0 / ((1.0 - x * x) * dp * dp);
    }
}

#define REF_GAUSS 20

/* I_p of an ideal Bingham station (alpha -> inf), independent of the film:
 * x(Z) is the largest root of Zapomel's cubic h^3 x^3 - 3 (h^2 tau_y + 4 eta
 * s Z) x^2 + 4 tau_y^3 = 0 (Buckingham-Reiner slot flow), so Z(x) = (h^3 x -
 * 3 h^2 tau_y + g/x^2)/k, g = 4 tau_y^3, k = 12 eta s, and I_p = int Z x dZ
 * = int_{x0}^{x_L} x Z Z' dx from x0 = 2 tau_y/h, by Gauss-Legendre on
 * doubling panels [x0 2^j, x0 2^(j+1)] (the only pole, x = 0, lies a panel
 * width away: 20 points reach round-off). Newton from 3B/h^3, where the
 * cubic is convex and positive, falls monotonically onto x_L. */
static double bingham_ip(double h, double s, double ty, double eta, double hl)
{
    if (!(ty > 0.0))
        return 4.0 * eta * s * hl * hl * hl / (h * h * h);
    double h3 = h * h * h, B = h * h * ty + 4.0 * eta * s * hl, g = 4.0 * ty * ty * ty;
    double k = 12.0 * eta * s, x = 3.0 * B / h3, x0 = 2.0 * ty / h;
    for (int it = 0; it < 200; it++) {
        double f = (h3 * x - 3.0 * B) * x * x + g, dx = f / ((3.0 * h3 * x - 6.0 * B) * x);
        x -= dx;
        if (fabs(dx) <= 1e-16 * x)
            break;
    }
    double t[REF_GAUSS], w[REF_GAUSS], ip = 0.0;
    gauss01(REF_GAUSS, t, w);
    for (double a = x0; a < x; a *= 2.0) {
        double b = fmin(2.0 * a, x);
        for (int i = 0; i < REF_GAUSS; i++) {
            double y = a + (b - a) * t[i];
            double Z = (h3 * y - 3.0 * h * h * ty + g / (y * y)) / k,
                   dZ = (h3 - 2.0 * g / (y * y * y)) / k;
            ip += w[i] * (b - a) * y * Z * dZ;
        }
    }
    return ip;
}

/* F_r, F_t of the pi-film on the orbit (e, Omega > 0, current I): -2R int_0^pi
 * I_p(theta) (cos, sin) dtheta with h = c - e cos theta, s = e Omega sin
 * theta (physics-spec §2.7). I_p has sqrt(s) terms at both ends, so each half
 * is mapped by theta = (pi/2) u^2 (mirrored on the second half), which
 * makes the integrand smooth in u; 8 panels of 20 points. */
static void bingham_orbit(const rd_mrd_params *p, double e, double Om, double I, double *fr,
                          double *ft)
{
    double t[REF_GAUSS], w[REF_GAUSS], hl = 0.5 * p->length;
    gauss01(REF_GAUSS, t, w);
    *fr = *ft = 0.0;
    for (int half = 0; half < 2; half++)
        for (int pn = 0; pn < 8; pn++)
            for (int i = 0; i < REF_GAUSS; i++) {
                double u = (pn + t[i]) / 8.0, th = 0.5 * M_PI * u * u;
                th = half ? M_PI - th : th;
                double h = p->clearance - e * cos(th), s = e * Om * sin(th);
                double ty = rd_yield_stress_eval(&p->yield, rd_field_in_gap(I, p->turns, h));
                double ip = bingham_ip(h, s, ty, p->viscosity, hl), wt = w[i] / 8.0 * M_PI * u;
                *fr -= 2.0 * p->radius * wt * ip * cos(th);
                *ft -= 2.0 * p->radius * wt * ip * sin(th);
            }
}

/* The Newtonian limit of K_eq and C_eq for both laws (HB with n = 1, Casson,
 * both tau_y = 0) against the pi-film's closed forms (physics-spec §2.8),
 * eps = 0.3, 0.6, 0.8; the reference quadrature is checked against them too.
 * With 400 cosine-clustered nodes the midpoint rule leaves ~2e-10 at eps =
 * 0.6 (test_mrd_film) and ~4e-9 at eps = 0.8 (O(n^-4), a larger fourth
 * derivative): 2e-8. */
START_TEST(orbit_newtonian_keq)
{
    const double eta = 0.3, eps[3] = {0.3, 0.6, 0.8};
    for (int l = 0; l < 2; l++) {
        rd_mrd_params p;
        hb_params(&p, eta, 1.0);
        p.yield.law = RD_YIELD_ZERO;
        if (l == 1)
            p.law = RD_CONST_CASSON;
        rd_mrd_film f;
        ck_assert_int_eq(rd_mrd_film_init(&f, &p), 0);
        double kk = eta * p.radius * pow(p.length, 3) / (p.clearance * p.clearance);
        for (int k = 0; k < 3; k++) {
            double e = eps[k] * p.clearance, Om = 350.0, q = 1.0 - eps[k] * eps[k];
            double keq = kk * Om * 2.0 * eps[k] * eps[k] / (q * q) / e;
            double ceq = kk * M_PI * eps[k] / (2.0 * pow(q, 1.5)) / e;
            rd_mrd_orbit o = {e, Om, 1.0};
            rd_mrd_orbit_result r;
            ck_assert(rd_mrd_orbit_characterise(&f, &o, &r));
            ck_assert_msg(fabs(r.k_eq - keq) <= 2e-8 * keq, "law %d eps %g: K_eq %.12g vs %.12g", l,
                          eps[k], r.k_eq, keq);
            ck_assert_msg(fabs(r.c_eq - ceq) <= 2e-8 * ceq, "law %d eps %g: C_eq %.12g vs %.12g", l,
                          eps[k], r.c_eq, ceq);
            double fr, ft;
            bingham_orbit(&p, e, Om, 1.0, &fr, &ft);
            ck_assert_double_le(fabs(-fr / e - keq), 1e-12 * keq);
            ck_assert_double_le(fabs(-ft / (e * Om) - ceq), 1e-12 * ceq);
        }
        rd_mrd_film_free(&f);
    }
}
END_TEST

/* The Bingham limit: HB with n = 1 and the SG-MRF2035 yield law against the
 * ideal Bingham pi-film above (0.5 and 2 A, eps = 0.6). The bi-viscous core
 * flows, which adds O(1/alpha): measured -0.69/alpha (K_eq) and -0.19/alpha
 * (C_eq) at 0.5 A, -0.54 and -0.59 at 2 A. So (a) the error is below
 * 1/alpha, and (b) Richardson's extrapolation in 1/alpha from alpha = 1e4
 * and 1e5 matches the closed form to 1e-7 (the O(1/alpha^2) remainder and
 * the error of 6400 nodes at the arc ends, where the Bingham pressure jumps,
 * together measured at 2e-9..2.4e-8; 400 nodes would leave 4e-6). */
START_TEST(orbit_bingham_keq)
{
    const double cur[2] = {0.5, 2.0};
    for (int ic = 0; ic < 2; ic++) {
        rd_mrd_params p;
        hb_params(&p, 0.3, 1.0);
        p.table_nodes = 6400;
        double e = 0.6 * p.clearance, Om = 350.0, fr, ft;
        bingham_orbit(&p, e, Om, cur[ic], &fr, &ft);
        double keq = -fr / e, ceq = -ft / (e * Om), ek[2], ec[2];
        for (int a = 0; a < 2; a++) {
            p.core_ratio = a == 0 ? 1e4 : 1e5;
            rd_mrd_film f;
            ck_assert_int_eq(rd_mrd_film_init(&f, &p), 0);
            rd_mrd_orbit o = {e, Om, cur[ic]};
            rd_mrd_orbit_result r;
            ck_assert(rd_mrd_orbit_characterise(&f, &o, &r));
            ek[a] = r.k_eq / keq - 1.0, ec[a] = r.c_eq / ceq - 1.0;
            ck_assert_msg(fabs(ek[a]) < 1.0 / p.core_ratio && fabs(ec[a]) < 1.0 / p.core_ratio,
                          "I %g alpha %g: K_eq %.3e C_eq %.3e off", cur[ic], p.core_ratio, ek[a],
                          ec[a]);
            rd_mrd_film_free(&f);
        }
        double xk = (10.0 * ek[1] - ek[0]) / 9.0, xc = (10.0 * ec[1] - ec[0]) / 9.0;
        ck_assert_msg(fabs(xk) < 1e-7 && fabs(xc) < 1e-7, "I %g: extrapolated %.3e %.3e", cur[ic],
                      xk, xc);
    }
}
END_TEST

/* The wall shear rate of the Newtonian film, 6 s hl/h^2 at Z = L/2, from
 * both film paths (bilinear with tau_y = 0, HB with n = 1): per station to
 * round-off (HB), and its largest value on the orbit against the maximum of
 * 6 e Omega sin(theta) hl/(c - e cos theta)^2 by dense sampling (1e6 points:
 * ~1e-11). The orbit value is the largest on the 400 table nodes, so it may
 * lie below the true maximum by half a node spacing squared times the
 * curvature: |f''/f| ~ 10, spacing <= pi^2/800 rad, so < 1e-3. */
START_TEST(wall_shear_rate)
{
    rd_mrd_params p;
    hb_params(&p, 0.3, 1.0);
    p.yield.law = RD_YIELD_ZERO;
    rd_mrd_film fh, fb;
    ck_assert_int_eq(rd_mrd_film_init(&fh, &p), 0);
    double hl = 0.5 * p.length, c = p.clearance, e = 0.6 * c, Om = 350.0;
    rd_flow_params q = {0.0, 0.3, 1.0, 0.3, p.core_ratio, 1.0};
    for (int k = 0; k < 5; k++) {
        double h = 2e-4 + 3e-4 * k, s = 1e-3 * pow(10.0, k / 2.0);
        rd_mrd_gn_station_out o;
        ck_assert_int_eq(rd_mrd_gn_station(&fh, RD_CONST_HB, &q, h, s, &o), 0);
        double want = 6.0 * s * hl / (h * h);
        ck_assert_double_le(fabs(o.gdot_w - want), 1e-12 * want);
    }
    double gmax = 0.0;
    for (int i = 1; i < 1000000; i++) {
        double th = M_PI * i / 1e6, h = c - e * cos(th);
        gmax = fmax(gmax, 6.0 * e * Om * sin(th) * hl / (h * h));
    }
    rd_mrd_params pb;
    rd_mrd_params_default(&pb);
    pb.yield.law = RD_YIELD_ZERO;
    ck_assert_int_eq(rd_mrd_film_init(&fb, &pb), 0);
    rd_mrd_film *films[2] = {&fh, &fb};
    for (int k = 0; k < 2; k++) {
        rd_mrd_orbit o = {e, Om, 1.0};
        rd_mrd_orbit_result r;
        ck_assert(rd_mrd_orbit_characterise(films[k], &o, &r));
        double d = (gmax - r.gdot_wall_max) / gmax;
        ck_assert_msg(d >= -1e-10 && d < 1e-3, "film %d: %.10g vs %.10g", k, r.gdot_wall_max, gmax);
    }
    rd_mrd_film_free(&fh);
    rd_mrd_film_free(&fb);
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
    tcase_add_test(tc, orbit_newtonian_keq);
    tcase_add_test(tc, orbit_bingham_keq);
    tcase_add_test(tc, wall_shear_rate);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    int failed = rd_test_run(mrd_film_gn_suite(), CK_FORK_GETENV);
    return failed != 0;
}
