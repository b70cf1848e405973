/* test_paper_continuation.c - issue 13's acceptance test on the paper rotor
 * (tests/data/paper_rotor_averaged.yaml: examples/paper/rotor_mrd.yaml with
 * `cage: averaged` on both bearings). At 0, 0.3 and 0.5 A a continuation of
 * periodic orbits and a time-marching sweep of the same model over the
 * resonance band 440-620 rad/s must agree on omega_c and A_Pc within 0.5 %
 * (the requirement), and each method's own error estimate must be
 * below it: the continuation's peak_speed_error, and for the sweep the
 * Richardson estimate of its parabola vertex (O(h^2): |v(h) - v(2h)| / 3 from
 * the refined rows at h = 5 rad/s) and the settling change of its at_peak
 * run. Then the shooting Newton residual history of a `periodic` analysis
 * from a 5-revolution transient at 0.3 A, 520 rad/s: it must fall from the
 * transient's residual to the integration floor (<= tol = 10 rtol) within 3
 * iterations (docs/periodic.md §2, §8). Labelled `paper` (about 90 s CPU,
 * two jobs at a time): left out of `make sanitize` (docs/testing.md). */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/an_common.h"
#include "analyses/analysis.h"
#include "blocks/blocks.h"
#include "cli/cli_out.h"
#include "support/rd_test.h"

#define DATA RD_SOURCE_DIR "/tests/data/"
#define TMPDIR RD_BINARY_DIR "/tests/paper_continuation_tmp"
#define REQ 0.005 /* the 0.5 % */
#define RTOL 1e-4 /* the netlist's */
#define MAXROW 256

static const char *const currents[] = {"0", "0.3", "0.5"};

/* Column `col` (its name before the unit's `[`) of the row of file whose
 * first cell is `first` (a parameter_sweep table: the current). */
static double cell(const char *file, const char *first, const char *col)
{
    char *text = rd_test_read_out(TMPDIR, "run", file), *save = NULL;
    int want = -1;
    double out = NAN;
    for (char *l = strtok_r(text, "\n", &save); l; l = strtok_r(NULL, "\n", &save)) {
        if (l[0] == '#')
            continue;
        char *s2 = NULL, *c = strtok_r(l, ",", &s2);
        if (want < 0) {
            for (int i = 0; c; i++, c = strtok_r(NULL, ",", &s2))
                if (strncmp(c, col, strlen(col)) == 0 &&
                    (c[strlen(col)] == '[' || c[strlen(col)] == '\0'))
                    want = i;
            ck_assert_msg(want >= 0, "%s: no column %s", file, col);
            continue;
        }
        if (strcmp(c, first) != 0)
            continue;
        for (int i = 0; c && i < want; i++)
            c = strtok_r(NULL, ",", &s2);
        ck_assert_ptr_nonnull(c);
        out = strtod(c, NULL);
        break;
    }
    free(text);
    ck_assert_msg(isfinite(out), "%s: no row %s", file, first);
    return out;
}

/* The sweep's rows (speed, amplitude) of sw/I=VALUE/sweep.csv, sorted by speed. */
static size_t sweep_rows(const char *cur, double *w, double *a)
{
    char file[128];
    snprintf(file, sizeof file, "sw/I=%s/sweep.csv", cur);
    char *text = rd_test_read_out(TMPDIR, "run", file), *save = NULL;
    size_t n = 0;
    for (char *l = strtok_r(text, "\n", &save); l && n < MAXROW; l = strtok_r(NULL, "\n", &save)) {
        if (l[0] == '#' || l[0] == 's')
            continue;
        char *e = NULL;
        w[n] = strtod(l, &e);
        a[n] = strtod(e + 1, NULL);
        n++;
    }
    free(text);
    for (size_t i = 1; i < n; i++) /* insertion sort: a few dozen rows */
        for (size_t j = i; j > 0 && w[j - 1] > w[j]; j--) {
            double t = w[j];
            w[j] = w[j - 1], w[j - 1] = t, t = a[j], a[j] = a[j - 1], a[j - 1] = t;
        }
    return n;
}

/* The sweep's parabola-vertex error: the vertex through the largest row and
 * its neighbours at the refined step h against the one through the rows 2h
 * away (both uniform only inside the refined band); O(h^2), so the error of
 * the first is about |v(h) - v(2h)| / 3. */
static double sweep_vertex_error(const char *cur)
{
    double w[MAXROW], a[MAXROW], v1, v2, y;
    size_t n = sweep_rows(cur, w, a), k = 0;
    for (size_t i = 1; i < n; i++)
        if (a[i] > a[k])
            k = i;
    ck_assert_msg(k >= 2 && k + 2 < n, "I=%s: the sweep's maximum is at an end", cur);
    ck_assert(fabs((w[k + 2] - w[k]) - 2 * (w[k + 1] - w[k])) < 1e-6);
    ck_assert(fabs((w[k] - w[k - 2]) - 2 * (w[k] - w[k - 1])) < 1e-6);
    rd_peak_parabola(w + k - 1, a + k - 1, 3, &v1, &y);
    double w2[3] = {w[k - 2], w[k], w[k + 2]}, a2[3] = {a[k - 2], a[k], a[k + 2]};
    rd_peak_parabola(w2, a2, 3, &v2, &y);
    return fabs(v1 - v2) / 3;
}

START_TEST(test_paper_continuation_vs_sweep)
{
    rd_test_rm_rf(TMPDIR);
    double t0 = rd_test_now_s();
    rd_run_opts o = {.types = rd_blocks_builtin(),
                     .netlist_path = DATA "paper_rotor_averaged.yaml",
                     .outdir = TMPDIR "/run",
                     .no_plots = true,
                     .quiet = true};
    ck_assert_int_eq(rd_cli_run(&o), 0);
    fprintf(stderr, "paper rotor, cage averaged, 440-620 rad/s: %.1f s wall\n",
            rd_test_now_s() - t0);
    for (size_t i = 0; i < sizeof currents / sizeof *currents; i++) {
        const char *I = currents[i];
        double wc = cell("continuation.csv", I, "peak_speed");
        double ac = cell("continuation.csv", I, "peak_amplitude");
        double ec = cell("continuation.csv", I, "peak_speed_error");
        double refined = cell("continuation.csv", I, "peak_refined");
        double ws = cell("sweep.csv", I, "peak_speed");
        double as = cell("sweep.csv", I, "peak_amplitude");
        double settle = cell("sweep.csv", I, "peak_run_settle_change");
        double es = sweep_vertex_error(I);
        fprintf(stderr,
                "I = %s A: omega_c %.3f (continuation, +-%.3f) vs %.3f rad/s (sweep, +-%.3f): "
                "%.2e; A_Pc %.5f vs %.5f mm: %.2e; sweep settle change %.1e\n",
                I, wc, ec, ws, es, wc / ws - 1, ac * 1e3, as * 1e3, ac / as - 1, settle);
        ck_assert_int_eq((int)refined, 1);
        ck_assert_msg(fabs(wc / ws - 1) <= REQ, "I = %s A: omega_c differs", I);
        ck_assert_msg(fabs(ac / as - 1) <= REQ, "I = %s A: A_Pc differs", I);
        ck_assert(ec / wc < REQ && es / ws < REQ && settle < REQ);
    }
    /* the shooting from a 5-revolution transient */
    char *js = rd_test_read_out(TMPDIR, "run", "summary.json");
    const char *h = rd_test_json_at(js, "residual_history");
    double r[64];
    int n = 0;
    for (const char *p = h + 1; n < 64 && *p && *p != '"';) {
        char *e = NULL;
        r[n] = strtod(p, &e);
        if (e == p)
            break;
        n++;
        p = e;
    }
    fprintf(stderr, "Newton residual history (0.3 A, 520 rad/s, settle 5 rev): %.*s\n",
            (int)(strchr(h + 1, '"') - h - 1), h + 1);
    ck_assert(strncmp(rd_test_json_at(js, "converged"), "\"true\"", 6) == 0);
    ck_assert_msg(n >= 2 && n <= 4, "%d residuals: 1-3 iterations expected", n);
    ck_assert_msg(r[0] > 10 * (10 * RTOL), "the transient is already converged: the test is void");
    ck_assert(r[n - 1] <= 10 * RTOL);
    free(js);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("paper_continuation");
    TCase *tc = tcase_create("acceptance");
    tcase_set_timeout(tc, 900);
    tcase_add_test(tc, test_paper_continuation_vs_sweep);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return rd_test_run(suite(), CK_FORK_GETENV) != 0;
}
