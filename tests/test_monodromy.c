/* test_monodromy.c - the sensitivity monodromy provider (shooting_sens.h,
 * docs/periodic.md §2) on the Jeffcott rotor of tests/data/cubic_jeffcott.yaml:
 * - the multipliers of the radial law's orbits against the closed form: an
 *   isotropic rotor's synchronous circular orbit is an equilibrium in the
 *   rotating frame, so its multipliers are exp(lambda T) with lambda the
 *   eigenvalues of the rotating-frame linearisation (below), on all three
 *   coexisting branches at 122 rad/s;
 * - the same multipliers from `monodromy: differences` (the independent
 *   finite-difference provider) on the linear and Duffing cases of
 *   test_periodic, within the sum of the two tolerances;
 * - a netlist error for an unknown `monodromy`. */
#define _DEFAULT_SOURCE /* M_PI */
#include <check.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"
#include "solvers/linalg.h"
#include "support/rd_test.h"

#define DATA RD_SOURCE_DIR "/tests/data/"
#define TMPDIR RD_BINARY_DIR "/tests/monodromy_tmp"

/* The rotor of cubic_jeffcott.yaml (kept in step with the file by hand). */
static const double M = 1.0, K = 1e4, K3 = 4e9, C = 10.0, MU_E = 1e-4;

static int run(const char *name, const char *const *subs, const char *analyses)
{
    return rd_test_run_netlist(DATA "cubic_jeffcott.yaml", TMPDIR, name, subs, analyses);
}

static double num(const char *js, const char *key)
{
    return strtod(rd_test_json_at(js, key), NULL);
}

/* The multipliers CSV rows (re, im) of run name, largest |mu| first. */
static size_t read_mult(const char *name, double complex *mu, size_t cap)
{
    char *text = rd_test_read_out(TMPDIR, name, "periodic_multipliers.csv"), *save = NULL;
    size_t n = 0;
    strtok_r(text, "\n", &save); /* the comment */
    strtok_r(NULL, "\n", &save); /* header */
    for (char *l; n < cap && (l = strtok_r(NULL, "\n", &save)) != NULL; n++) {
        char *end;
        double re = strtod(l, &end);
        mu[n] = re + I * strtod(end + 1, NULL);
    }
    free(text);
    return n;
}

/* max over a of the distance to the nearest b (each list n long) */
static double match(const double complex *a, const double complex *b, size_t n)
{
    double worst = 0;
    for (size_t i = 0; i < n; i++) {
        double best = INFINITY;
        for (size_t j = 0; j < n; j++)
            best = fmin(best, cabs(a[i] - b[j]));
        worst = fmax(worst, best);
    }
    return worst;
}

static double G(double u, double w)
{
    double D = K - M * w * w, F = MU_E * w * w;
    return ((K3 * K3 * u + 2 * K3 * D) * u + D * D + C * C * w * w) * u - F * F;
}

/* The rotating-frame multipliers of the circular orbit of radius R at w:
 * with d = Rot(w t) u, m (u'' + 2 w J u' - w^2 u) + c (u' + w J u) +
 * (k + k3 |u|^2) u = f (constant), J = [0 -1; 1 0]; about u0 = (R, 0):
 * K_r = (k + k3 R^2 - m w^2) I + 2 k3 u0 u0^T + c w J, C_r = c I + 2 m w J.
 * Rot(w T) = I, so the fixed-frame monodromy is similar to exp(A T). */
static void closed_multipliers(double R, double w, double complex *mu)
{
    double a = K + K3 * R * R - M * w * w;
    double Kr[2][2] = {{a + 2 * K3 * R * R, -C * w}, {C * w, a}};
    double Cr[2][2] = {{C, -2 * M * w}, {2 * M * w, C}};
    double A[16] = {0}, re[4], im[4];
    A[0 * 4 + 2] = A[1 * 4 + 3] = 1.0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            A[(2 + i) * 4 + j] = -Kr[i][j] / M;
            A[(2 + i) * 4 + 2 + j] = -Cr[i][j] / M;
        }
    ck_assert_int_eq(rd_dense_eig(4, A, re, im), RD_OK);
    for (int i = 0; i < 4; i++)
        mu[i] = cexp((re[i] + I * im[i]) * 2 * M_PI / w);
}

/* The three roots u = R^2 of G at w, by bisection on sign changes. */
static int radial_roots(double w, double *R)
{
    int n = 0;
    const int N = 20000;
    const double umax = 1e-5;
    for (int i = 1; i <= N && n < 3; i++) {
        double lo = umax * (i - 1) / N, hi = umax * i / N;
        if ((G(lo, w) > 0) == (G(hi, w) > 0))
            continue;
        for (int k = 0; k < 200; k++) {
            double mid = 0.5 * (lo + hi);
            if ((G(mid, w) > 0) == (G(lo, w) > 0))
                lo = mid;
            else
                hi = mid;
        }
        R[n++] = sqrt(0.5 * (lo + hi));
    }
    return n;
}

/* All three branches of law radial at 122 rad/s (lower and upper stable, the
 * middle one unstable with a real multiplier > 1), each shot from its exact
 * circle 1 % off with settle 0: the 4 multipliers against the closed form
 * within the run's multiplier_tolerance (sensitivity error estimate + 300
 * rtol, docs/periodic.md §2), and the Newton residual below tol. */
START_TEST(test_radial_branches_closed_form)
{
    const double w = 122;
    double R[3];
    ck_assert_int_eq(radial_roots(w, R), 3);
    for (int b = 0; b < 3; b++) {
        double lag = atan2(C * w, K + K3 * R[b] * R[b] - M * w * w), R0 = 1.01 * R[b];
        char st[1024], name[32], an[256];
        snprintf(st, sizeof st,
                 "# rotordyn state 1: t=0 s, phi=0 rad, omega=%g rad/s, unknowns=8\n"
                 "unknown,net,dof,y,yp\n0,disc.at,x,%.17g,0\n1,disc.at,vx,%.17g,0\n"
                 "2,disc.at,y,%.17g,0\n3,disc.at,vy,%.17g,0\n4,disc.at,tx,0,0\n"
                 "5,disc.at,vtx,0,0\n6,disc.at,ty,0,0\n7,disc.at,vty,0,0\n",
                 w, R0 * cos(-lag), -R0 * w * sin(-lag), R0 * sin(-lag), R0 * w * cos(-lag));
        snprintf(name, sizeof name, "branch%d", b);
        snprintf(an, sizeof an, "%s_state.csv", name);
        rd_test_write(TMPDIR, an, st);
        snprintf(an, sizeof an,
                 "  - {name: po, type: periodic, speed: 122 rad/s, settle: 0 rev, initial: "
                 "%s_state.csv}\n",
                 name);
        ck_assert_int_eq(run(name, NULL, an), 0);
        char *js = rd_test_read_out(TMPDIR, name, "summary.json");
        ck_assert(strncmp(rd_test_json_at(js, "monodromy"), "\"sensitivity\"", 13) == 0);
        ck_assert(strncmp(rd_test_json_at(js, "converged"), "\"true\"", 6) == 0);
        double complex mu[4], ex[4];
        ck_assert_uint_eq(read_mult(name, mu, 4), 4);
        closed_multipliers(R[b], w, ex);
        double err = match(mu, ex, 4), tol = num(js, "multiplier_tolerance");
        fprintf(stderr,
                "radial branch %d (R %.6g m): |mu|max %.7f, worst multiplier error %.2e, "
                "tol %.2e (estimate %.2e); history %.50s\n",
                b, R[b], cabs(mu[0]), err, tol, num(js, "multiplier_error_estimate"),
                rd_test_json_at(js, "residual_history"));
        ck_assert(err < tol);
        ck_assert(tol < 1e-3);
        ck_assert(strncmp(rd_test_json_at(js, "stable"), b == 1 ? "\"false\"" : "\"true\"",
                          b == 1 ? 7 : 6) == 0);
        free(js);
    }
}
END_TEST

/* The two providers on the cases of test_periodic (linear rotor at rtol 1e-8,
 * Duffing law x at 125 rad/s): the multiplier lists agree within the sum of
 * their multiplier_tolerance values, and the sensitivity run needs fewer
 * integrations (1 + 1 per Newton step + 2 for the multipliers + 1 orbit,
 * against 1 + (n_s + 1) per step + 2 n_s + 1). */
START_TEST(test_providers_agree)
{
    const char *const lin[] = {"type: spring.cubic, params: {k: 1e4 N/m, k3: $k3}",
                               "type: spring.linear, params: {kxx: 1e4 N/m, kyy: 1e4 N/m}",
                               "rtol: 1e-7", "rtol: 1e-8", NULL};
    const char *const duf[] = {"k3: $k3}", "k3: $k3, law: x}", NULL};
    const char *const *subs[] = {lin, duf};
    const char *speed[] = {"80 rad/s", "125 rad/s"};
    for (int c = 0; c < 2; c++) {
        double complex mu[2][8];
        double tol[2], runs[2];
        for (int p = 0; p < 2; p++) {
            char name[32], an[200];
            snprintf(name, sizeof name, "agree%d%d", c, p);
            snprintf(an, sizeof an,
                     "  - {name: po, type: periodic, speed: %s, settle: 10 rev, monodromy: %s}\n",
                     speed[c], p ? "differences" : "sensitivity");
            ck_assert_int_eq(run(name, subs[c], an), 0);
            char *js = rd_test_read_out(TMPDIR, name, "summary.json");
            tol[p] = num(js, "multiplier_tolerance");
            runs[p] = num(js, "integrations");
            ck_assert_uint_eq(read_mult(name, mu[p], 8), 4);
            free(js);
        }
        double d = match(mu[0], mu[1], 4);
        fprintf(stderr,
                "providers, case %d: |mu|max %.7f vs %.7f, max distance %.2e, tolerances %.2e "
                "(sensitivity) + %.2e (differences); integrations %g vs %g\n",
                c, cabs(mu[0][0]), cabs(mu[1][0]), d, tol[0], tol[1], runs[0], runs[1]);
        ck_assert(d < tol[0] + tol[1]);
        ck_assert(runs[0] < runs[1]);
    }
}
END_TEST

START_TEST(test_bad_key)
{
    ck_assert_int_ne(
        run("bad", NULL, "  - {name: po, type: periodic, speed: 80 rad/s, monodromy: adjoint}\n"),
        0);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("monodromy");
    TCase *tc = tcase_create("sensitivity");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_radial_branches_closed_form);
    tcase_add_test(tc, test_providers_agree);
    tcase_add_test(tc, test_bad_key);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return rd_test_run(suite(), CK_FORK_GETENV) != 0;
}
