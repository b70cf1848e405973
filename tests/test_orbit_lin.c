/* test_orbit_lin.c - `about: orbit` of `modal` (docs/modal.md): the
 * describing-function linearisation about the settled orbit, on the
 * spring.cubic Jeffcott rotor of tests/data/cubic_jeffcott.yaml against the
 * closed form of its circular orbit, and unchanged linear blocks.
 * docs/testing.md lists what each test checks. */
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
#define TMPDIR RD_BINARY_DIR "/tests/orbit_lin_tmp"

/* The rotor of cubic_jeffcott.yaml (kept in step with the file by hand). */
static const double M = 1.0, K = 1e4, K3 = 4e9, C = 10.0, MU_E = 1e-4;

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

/* modal.csv: frequency and damping ratio of mode `mode` at speed w. */
static void mode_at(const char *name, double w, int mode, double *freq, double *zeta)
{
    char *text = out_file(name, "modal.csv"), *save = NULL;
    bool found = false;
    strtok_r(text, "\n", &save);
    for (char *l; !found && (l = strtok_r(NULL, "\n", &save)) != NULL;) {
        char *end;
        double s = strtod(l, &end);
        int k = (int)strtol(end + 1, &end, 10);
        if (fabs(s - w) > 1e-9 * w || k != mode)
            continue;
        *freq = strtod(end + 1, &end);
        *zeta = strtod(end + 1, &end);
        found = true;
    }
    free(text);
    ck_assert_msg(found, "no mode %d at %g rad/s in %s", mode, w, name);
}

/* The radius R of the synchronous circular orbit of the radial law below
 * the fold region (one branch): the root of
 * [(k + k3 R^2) - m w^2]^2 R^2 + (c w R)^2 = (m_u e w^2)^2 by bisection. */
static double radial_R(double w)
{
    double lo = 0, hi = 1e-2;
    for (int it = 0; it < 200; it++) {
        double R = 0.5 * (lo + hi), s = K + K3 * R * R - M * w * w;
        double g = (s * s + C * C * w * w) * R * R - MU_E * MU_E * w * w * w * w;
        if (g > 0)
            hi = R;
        else
            lo = R;
    }
    return 0.5 * (lo + hi);
}

/* On a forward circle d = R (cos wt, sin wt) the radial law's residual
 * r_a = (k + k3 R^2) d is a pure first harmonic in phase with d, so its
 * describing function is H = k + k3 R^2 exactly (the secant, not the radial
 * tangent k + 3 k3 R^2 nor the averaged tangent k + 2 k3 R^2), C_eq = 0: the
 * modes are the roots of m s^2 + c s + k + k3 R^2. Error budget: R from the
 * run (rtol 1e-7, settle_tol 1e-7) to ~1e-6 relative; the frequency moves by
 * (k3 R^2 / K_eq) dR/R < 1e-6: tolerance 1e-5. */
START_TEST(test_radial_secant)
{
    ck_assert_int_eq(run("radial", NULL,
                         "  - {name: m, type: modal, about: orbit, speed: [60 rad/s, 90 rad/s, "
                         "105 rad/s], modes: 2, settle: 100 rev, record: 10 rev, "
                         "settle_tol: 1e-7, settle_max: 400 rev, file: modal.csv}\n"),
                     0);
    static const double ws[] = {60, 90, 105};
    for (int i = 0; i < 3; i++) {
        double R = radial_R(ws[i]), keq = K + K3 * R * R;
        double wn = sqrt(keq / M), zeta = C / (2 * sqrt(keq * M));
        double wd = wn * sqrt(1 - zeta * zeta);
        for (int mode = 1; mode <= 2; mode++) {
            double f, z;
            mode_at("radial", ws[i], mode, &f, &z);
            fprintf(stderr,
                    "radial %g rad/s mode %d: R %.6g m, K_eq %.8g N/m: w_d %.10g vs %.10g "
                    "(%.2e), zeta %.8g vs %.8g (%.2e); tangent would give %.6g\n",
                    ws[i], mode, R, keq, f, wd, f / wd - 1, z, zeta, z / zeta - 1,
                    sqrt((K + 3 * K3 * R * R) / M));
            ck_assert(fabs(f / wd - 1) < 1e-5);
            ck_assert(fabs(z / zeta - 1) < 1e-5);
        }
    }
    char *js = out_file("radial", "summary.json");
    ck_assert_ptr_nonnull(strstr(js, "\"about\": \"orbit\""));
    ck_assert_ptr_nonnull(strstr(js, "\"settled\": \"true\""));
    ck_assert(strtod(rd_test_json_at(js, "describing_function_blocks"), NULL) == 1);
    free(js);
}
END_TEST

/* Linear blocks (k3 = 0: every block linear, the disc gyroscopic) enter with
 * their own tangent: the eigenvalues equal those about rest to 1e-9. */
START_TEST(test_linear_unchanged)
{
    static const char *const subs[] = {"k3: 4e9 N/m^3", "k3: 0 N/m^3", NULL};
    ck_assert_int_eq(run("linear", subs,
                         "  - {name: o, type: modal, about: orbit, speed: [50 rad/s, 150 rad/s], "
                         "modes: 4, settle: 20 rev, record: 4 rev, file: modal.csv}\n"
                         "  - {name: r, type: modal, speed: [50 rad/s, 150 rad/s], modes: 4, "
                         "file: rest.csv}\n"),
                     0);
    char *a = out_file("linear", "modal.csv"), *b = out_file("linear", "rest.csv");
    char *sa = NULL, *sb = NULL, *la = strtok_r(a, "\n", &sa), *lb;
    int rows = 0;
    while ((la = strtok_r(NULL, "\n", &sa)) != NULL) {
        lb = strtok_r(rows ? NULL : b, "\n", &sb);
        if (!rows)
            lb = strtok_r(NULL, "\n", &sb);
        ck_assert_ptr_nonnull(lb);
        char *ea, *eb;
        for (int col = 0; col < 5; col++) {
            double x = strtod(la, &ea), y = strtod(lb, &eb);
            if (col >= 2)
                ck_assert_msg(fabs(x - y) <= 1e-9 * fmax(fabs(y), 1e-300) || x == y,
                              "row %d col %d: %.15g vs %.15g", rows, col, x, y);
            la = ea + 1;
            lb = eb + 1;
        }
        rows++;
    }
    ck_assert_int_ge(rows, 6); /* 3 modes a speed: the pair and the forward tilt */
    free(a);
    free(b);
    char *js = out_file("linear", "summary.json");
    ck_assert(strtod(rd_test_json_at(js, "describing_function_blocks"), NULL) == 0);
    free(js);
}
END_TEST

/* An orbit that settle_max does not let settle is used but flagged: settled
 * false, unsettled_points, a warning in summary.json. */
START_TEST(test_unsettled_flagged)
{
    ck_assert_int_eq(run("unsettled", NULL,
                         "  - {name: m, type: modal, about: orbit, speed: 90 rad/s, modes: 2, "
                         "settle: 2 rev, settle_max: 2 rev, record: 2 rev, file: modal.csv}\n"),
                     0);
    char *js = out_file("unsettled", "summary.json");
    ck_assert_ptr_nonnull(strstr(js, "\"settled\": \"false\""));
    ck_assert(strtod(rd_test_json_at(js, "unsettled_points"), NULL) == 1);
    ck_assert_ptr_nonnull(strstr(js, "not settled within settle_max"));
    free(js);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("orbit_lin");
    TCase *tc = tcase_create("cubic");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_radial_secant);
    tcase_add_test(tc, test_linear_unchanged);
    tcase_add_test(tc, test_unsettled_flagged);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return rd_test_run(suite(), CK_FORK_GETENV) != 0;
}
