/* test_jumps.c - amplitude jumps and coexisting branches of `sweep` on the
 * spring.cubic Jeffcott rotor of tests/data/cubic_jeffcott.yaml, against
 * closed forms: law radial (exact circular orbits, both branches and both
 * fold speeds) and law x (first-order harmonic balance of the Duffing
 * oscillator). docs/testing.md lists what each test checks. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "blocks/blocks.h"
#include "analyses/analysis.h"
#include "cli/cli_out.h"
#include "base/fileio.h"
#include "base/rd_status.h"
#include "support/rd_test.h"

#define DATA RD_SOURCE_DIR "/tests/data/"
#define TMPDIR RD_BINARY_DIR "/tests/jumps_tmp"

/* The rotor of cubic_jeffcott.yaml (kept in step with the file by hand; the
 * run would not match the closed form otherwise). */
static const double M = 1.0, K = 1e4, K3 = 4e9, C = 10.0, MU_E = 1e-4;

/* ---- helpers ---- */

/* cubic_jeffcott.yaml with each pair subs[2i] -> subs[2i+1] replaced (first
 * match; subs NULL-ended, may be NULL) and `analyses` appended; run into
 * TMPDIR/name. Returns the run's code. */
static int run(const char *name, const char *const *subs, const char *analyses)
{
    return rd_test_run_netlist(DATA "cubic_jeffcott.yaml", TMPDIR, name, subs, analyses);
}

static char *out_file(const char *name, const char *file)
{
    return rd_test_read_out(TMPDIR, name, file);
}

/* The sweep CSV rows: speed, amplitude, direction (0 up, 1 down, -1 absent),
 * jump mark (0 smooth or absent, 1 jump from, 2 jump to). */
typedef struct row {
    double w, a;
    int dir, jump;
} row;

static size_t read_rows(const char *name, row *r, size_t cap)
{
    char *text = out_file(name, "sweep.csv"), *save = NULL;
    size_t n = 0;
    strtok_r(text, "\n", &save); /* header */
    for (char *l; n < cap && (l = strtok_r(NULL, "\n", &save)) != NULL; n++) {
        char *end;
        r[n].w = strtod(l, &end);
        r[n].a = strtod(end + 1, &end);
        r[n].dir = strstr(end, ",down") ? 1 : strstr(end, ",up") ? 0 : -1;
        r[n].jump = strstr(end, "jump from") ? 1 : strstr(end, "jump to") ? 2 : 0;
    }
    free(text);
    return n;
}

/* ---- the radial closed form ---- */

/* G(u) = k3^2 u^3 + 2 k3 D u^2 + (D^2 + c^2 w^2) u - (m_u e w^2)^2, u = R^2,
 * D = k - m w^2: the frequency response [(k + k3 R^2) - m w^2]^2 R^2 +
 * (c w R)^2 = (m_u e w^2)^2 multiplied out. */
static double G(double u, double w)
{
    double D = K - M * w * w, F = MU_E * w * w;
    return ((K3 * K3 * u + 2 * K3 * D) * u + D * D + C * C * w * w) * u - F * F;
}

/* The stationary points u1 < u2 of G; false when G is monotonic. */
static bool turning(double w, double *u1, double *u2)
{
    double D = K - M * w * w, a = 3 * K3 * K3, b = 4 * K3 * D, c = D * D + C * C * w * w;
    double disc = b * b - 4 * a * c;
    if (disc <= 0)
        return false;
    *u1 = (-b - sqrt(disc)) / (2 * a);
    *u2 = (-b + sqrt(disc)) / (2 * a);
    return *u1 > 0;
}

/* Three positive roots (coexisting branches) at w. */
static bool bistable(double w)
{
    double u1 = 0, u2 = 0;
    return turning(w, &u1, &u2) && G(u1, w) > 0 && G(u2, w) < 0;
}

/* The root of G in [lo, hi] (G(lo) < 0 < G(hi) or the reverse), by bisection. */
static double root(double w, double lo, double hi)
{
    bool up = G(hi, w) > 0;
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if ((G(mid, w) > 0) == up)
            hi = mid;
        else
            lo = mid;
    }
    return 0.5 * (lo + hi);
}

/* Orbit radius on the upper (upper = true) or lower branch at w; the one root
 * where there is one. */
static double radius(double w, bool upper)
{
    double u1 = 0, u2 = 0, big = 1.0; /* G(1 m^2) > 0 */
    if (!bistable(w))
        return sqrt(root(w, 0, big));
    turning(w, &u1, &u2);
    return sqrt(upper ? root(w, u2, big) : root(w, 0, u1));
}

/* A fold speed: the end of the bistable band in [lo, hi] (one end inside,
 * one outside), by bisection. */
static double fold(double lo, double hi)
{
    bool inlo = bistable(lo);
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (bistable(mid) == inlo)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* A `both` sweep over the bistable band 115.5-129.5 rad/s. Jumps: the up pass
 * leaves the upper branch at its fold w_hi, the down pass leaves the lower
 * branch at w_lo; each is reported at the midpoint of the interval where it
 * happens, and the fold lies in that interval, so |speed - fold| <= h/2; the
 * transient from the last state before a fold may already escape one step
 * early (the basin shrinks to nothing at the fold), so the tolerance is one
 * grid step h. Settled amplitudes: on rows at least h from both folds, the
 * branch the pass is on; error = transient remnant e^{-(c/2m) t_settle} of the
 * O(R) change between neighbouring speeds (40 rev at >= 98 rad/s: < 4e-6) +
 * integration, ~100 rtol over the settle window for this oscillatory run
 * (rtol = 1e-7): 2e-5 relative. The orbit is a circle, so sampling adds nothing. */
START_TEST(test_radial_both)
{
    const double h = 4.0;
    ck_assert_int_eq(run("both", NULL,
                         "  - {name: sw, type: sweep, speed: {from: 98 rad/s, to: 146 rad/s, step: "
                         "4 rad/s}, settle: 40 rev, record: 2 rev, direction: both, file: "
                         "sweep.csv}\n"),
                     0);
    const double w_lo = fold(100, 120), w_hi = fold(120, 140);
    char *js = out_file("both", "summary.json");
    double up = strtod(rd_test_json_at(js, "up_sweep_jump_speed"), NULL);
    double down = strtod(rd_test_json_at(js, "down_sweep_jump_speed"), NULL);
    fprintf(stderr, "radial both: folds %.3f %.3f; jumps up sweep %.3f, down sweep %.3f; tol %g\n",
            w_hi, w_lo, up, down, h);
    ck_assert(strtod(rd_test_json_at(js, "jumps"), NULL) == 2);
    /* bisected JUMP_BISECT = 3 times: located to within h / 8 */
    ck_assert_double_eq_tol(up, w_hi, h / 8);
    ck_assert_double_eq_tol(down, w_lo, h / 8);
    ck_assert_double_eq_tol(strtod(rd_test_json_at(js, "hysteresis_width"), NULL), up - down, 1e-9);
    ck_assert(strncmp(rd_test_json_at(js, "jump_1_direction"), "\"up\"", 4) == 0);
    free(js);
    row r[64];
    size_t n = read_rows("both", r, 64), checked = 0;
    ck_assert_uint_eq(n, 26 + 2 * 3); /* 13 speeds each way + 3 bisection rows per jump */
    double worst = 0;
    for (size_t i = 0; i < n; i++) {
        ck_assert_int_ge(r[i].dir, 0);
        if (r[i].jump || fabs(r[i].w - w_lo) < h || fabs(r[i].w - w_hi) < h)
            continue;
        /* up pass: upper branch until the jump; down pass: lower until its jump */
        double R = radius(r[i].w, r[i].dir == 0 ? r[i].w < w_hi : r[i].w < w_lo);
        worst = fmax(worst, fabs(r[i].a / R - 1));
        ck_assert_msg(fabs(r[i].a / R - 1) < 2e-5, "%s %g rad/s: %.8g m, closed form %.8g m",
                      r[i].dir ? "down" : "up", r[i].w, r[i].a, R);
        checked++;
    }
    fprintf(stderr, "radial both: %zu settled rows, worst relative error %.2e (tol 2e-5)\n",
            checked, worst);
    ck_assert_uint_ge(checked, 16);
}
END_TEST

/* A steep flank is not a jump: the linear rotor (k3 = 0) with zeta = 0.005
 * (half-power bandwidth 2 zeta w_n = 1 rad/s) swept at 2 rad/s through its
 * resonance. The grid under-resolves the peak, so the intervals 98-100 and
 * 100-102 rad/s change by 75 % with a slope six times their neighbours' (the
 * candidate test fires), but the response is continuous: bisected three
 * times, the last sub-interval keeps about 1/6 of the change, under
 * JUMP_KEEP = 1/2. No jump may be reported, and the peak is the parabola's. */
START_TEST(test_flank_not_jump)
{
    const char *const subs[] = {"k3: $k3}", "k3: 0 N/m^3}", "cxx: 10 N*s/m, cyy: 10 N*s/m",
                                "cxx: 1 N*s/m, cyy: 1 N*s/m", NULL};
    ck_assert_int_eq(run("flank", subs,
                         "  - {name: sw, type: sweep, speed: {from: 90 rad/s, to: 110 rad/s, step: "
                         "2 rad/s}, settle: 40 rev, record: 2 rev, file: sweep.csv}\n"),
                     0);
    char *js = out_file("flank", "summary.json");
    double nj = strtod(rd_test_json_at(js, "jumps"), NULL);
    fprintf(stderr, "flank: %g jumps, peak at %s", nj, rd_test_json_at(js, "peak_speed"));
    ck_assert(nj == 0);
    free(js);
}
END_TEST

/* law x: each axis a forced Duffing oscillator m x'' + c x' + k x + k3 x^3 =
 * m_u e w^2 cos(w t) (y: sin). First-order harmonic balance:
 *   [(k + 3/4 k3 A^2 - m w^2)^2 + (c w)^2] A^2 = (m_u e w^2)^2.
 * The third harmonic A3 = (k3 A^3 / 4) / (9 m w^2 - k) (to first order in
 * eps = k3 A^2 / k) makes x + iy = A e^{i th} + A3 e^{-3 i th}, whose largest
 * radius is A + |A3|; the fundamental differs from the harmonic balance by a
 * stiffness error O(eps^2 k), i.e. by eps^2 k / max(|k_eff - m w^2|, c w)
 * relative. Here e = 0.02 mm: eps <= 0.02, weakly nonlinear, no jump. Integration
 * and settle: 2e-5 as above; 64 samples per revolution miss the maximum of
 * cos 4 th by (1 - cos(pi/16)) |A3| / A < 4e-5. */
START_TEST(test_x_duffing)
{
    const double E = 0.02e-3; /* the eccentricity set here */
    const char *const subs[] = {"k3: $k3}", "k3: $k3, law: x}", "ecc: 0.1 mm", "ecc: 0.02 mm",
                                NULL};
    ck_assert_int_eq(run("duffing", subs,
                         "  - {name: sw, type: sweep, speed: [90 rad/s, 100 rad/s, 110 rad/s], "
                         "settle: 40 rev, record: 2 rev, file: sweep.csv}\n"),
                     0);
    row r[8];
    size_t n = read_rows("duffing", r, 8);
    ck_assert_uint_eq(n, 3);
    for (size_t i = 0; i < n; i++) {
        double w = r[i].w, F = MU_E / 0.1e-3 * E * w * w, A = 0;
        /* harmonic balance by bisection on A: the left side grows with A here (no jump) */
        double lo = 0, hi = 1e-2;
        for (int it = 0; it < 200; it++) {
            A = 0.5 * (lo + hi);
            double ke = K + 0.75 * K3 * A * A - M * w * w;
            if ((ke * ke + C * C * w * w) * A * A > F * F)
                hi = A;
            else
                lo = A;
        }
        double eps = K3 * A * A / K, ke = K + 0.75 * K3 * A * A - M * w * w;
        double A3 = 0.25 * K3 * A * A * A / fabs(9 * M * w * w - K);
        double tol = eps * eps * K / fmax(fabs(ke), C * w) + 2e-5 + 4e-5;
        double err = r[i].a / (A + A3) - 1;
        fprintf(stderr,
                "duffing %g rad/s: %.8g m, harmonic balance %.8g + A3 %.3g m (eps %.3g): "
                "error %.2e, tol %.2e; without A3 %.2e\n",
                w, r[i].a, A, A3, eps, err, tol, r[i].a / A - 1);
        ck_assert(fabs(err) < tol);
        ck_assert(eps < 0.03);
    }
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("jumps");
    TCase *tc = tcase_create("cubic");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_radial_both);
    tcase_add_test(tc, test_flank_not_jump);
    tcase_add_test(tc, test_x_duffing);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return rd_test_run(suite(), CK_FORK_GETENV) != 0;
}
