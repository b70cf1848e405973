/* test_bearings.c - `bearing.linear` with speed-dependent coefficients
 * (docs/bearings.md): the linear analyses and the time domain of a rotor on
 * tabulated bearings against the same rotor on constant-coefficient bearings
 * with the table's values at each speed; the interpolation itself; the
 * located error of a speed outside the table.
 */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "base/rd_status.h"
#include "blocks/blocks.h"
#include "cli/cli_out.h"
#include "model/linearise.h"
#include "support/rd_test.h"

#define TMPDIR RD_BINARY_DIR "/tests/bearings_tmp"

/* A 1 m steel shaft in 6 elements, a disc at n3 (with an unbalance), two
 * bearings to ground; the shaft's extra params, BRG the bearing's params,
 * ANALYSES the analyses. */
static const char *rotor_fmt =
    "netlist: 1\n"
    "blocks:\n"
    "  - {name: shaft, type: shaft.timoshenko, params: {length: 1 m, diameter: 50 mm,\n"
    "     segments: 6, E: 211 GPa, poisson: 0.3, rho: 7810 kg/m^3%s}}\n"
    "  - {name: disc, type: disc.rigid, params: {mass: 20 kg, Id: 0.2 kg*m^2, Ip: 0.4 "
    "kg*m^2}}\n"
    "  - {name: unb, type: unbalance, params: {mass: 20 kg, eccentricity: 0.05 mm}}\n"
    "  - {name: brg_l, type: bearing.linear, params: {%s}}\n"
    "  - {name: brg_r, type: bearing.linear, params: {%s}}\n"
    "connections:\n"
    "  - [shaft.n3, disc.at, unb.at]\n"
    "  - [shaft.n0, brg_l.a]\n"
    "  - [shaft.n6, brg_r.a]\n"
    "  - [ground, brg_l.b, brg_r.b]\n"
    "analyses:\n%s";

/* The table: knots 100, 300, 500 rad/s; at 200 and 400 rad/s the linear
 * interpolation gives the values of at200 / at400 exactly (binary fractions
 * of the knot values: t = 1/2). */
static const char *tabled =
    "speeds: [100 rad/s, 300 rad/s, 500 rad/s], kxx: [1e7 N/m, 2e7 N/m, 4e7 N/m], "
    "kyy: [2e7 N/m, 3e7 N/m, 5e7 N/m], kxy: [0 N/m, 2e6 N/m, 6e6 N/m], "
    "kyx: [0 N/m, -2e6 N/m, -6e6 N/m], cxx: [1000 N*s/m, 1500 N*s/m, 2500 N*s/m], "
    "cyy: [1000 N*s/m, 2000 N*s/m, 3000 N*s/m], cxy: 50 N*s/m, mxx: [0 kg, 0.5 kg, 1.5 kg], "
    "myy: [0 kg, 0.5 kg, 1.5 kg]";
static const char *at200 = "kxx: 1.5e7 N/m, kyy: 2.5e7 N/m, kxy: 1e6 N/m, kyx: -1e6 N/m, "
                           "cxx: 1250 N*s/m, cyy: 1500 N*s/m, cxy: 50 N*s/m, mxx: 0.25 kg, "
                           "myy: 0.25 kg";
static const char *at400 = "kxx: 3e7 N/m, kyy: 4e7 N/m, kxy: 4e6 N/m, kyx: -4e6 N/m, "
                           "cxx: 2000 N*s/m, cyy: 2500 N*s/m, cxy: 50 N*s/m, mxx: 1 kg, "
                           "myy: 1 kg";

static int run_rotor_ex(const char *name, const char *shaft, const char *brg, const char *analyses)
{
    char text[4096], dir[512];
    snprintf(text, sizeof(text), rotor_fmt, shaft, brg, brg, analyses);
    char path[512], file[128];
    snprintf(file, sizeof(file), "%s.yaml", name);
    snprintf(path, sizeof(path), "%s", rd_test_write(TMPDIR, file, text));
    snprintf(dir, sizeof(dir), "%s/%s", TMPDIR, name);
    rd_run_opts o = {.types = rd_blocks_builtin(),
                     .netlist_path = path,
                     .outdir = dir,
                     .no_plots = true,
                     .quiet = true};
    return rd_cli_run(&o);
}

static int run_rotor(const char *name, const char *brg, const char *analyses)
{
    return run_rotor_ex(name, "", brg, analyses);
}

/* Up to cap numbers of every row of a CSV (header skipped; text fields NaN),
 * row-major with *cols per row; returns the rows. */
static size_t read_csv(const char *name, const char *file, double *v, size_t cap, size_t *cols)
{
    char *text = rd_test_read_out(TMPDIR, name, file), *save = NULL;
    char *line = strtok_r(text, "\n", &save);
    size_t n = 0, rows = 0;
    *cols = 1;
    for (const char *h = line; h && *h; h++)
        *cols += *h == ',';
    while ((line = strtok_r(NULL, "\n", &save)) != NULL && n + *cols <= cap) {
        char *p = line;
        for (size_t k = 0; k < *cols; k++) {
            char *end = NULL;
            double x = strtod(p, &end);
            v[n++] = end == p ? NAN : x;
            p += strcspn(p, ",");
            if (*p == ',')
                p++;
        }
        rows++;
    }
    free(text);
    return rows;
}

static double rel(double a, double b)
{
    return fabs(a - b) / fmax(fabs(b), 1e-300);
}

/* The Campbell of the tabled rotor at 200 and 400 rad/s equals the
 * constant-coefficient rotor's at each speed: the same matrices (the
 * interpolation is exact at these speeds), assembled by the other path
 * (C0 + omega G extraction vs evaluation at the speed); tolerance: the
 * eigen-solver's rounding, 1e-9. */
START_TEST(test_campbell_tabled_vs_constant)
{
    ck_assert_int_eq(run_rotor("tab", tabled,
                               "  - {name: modal, type: modal, speeds: [200 rad/s, 400 rad/s], "
                               "modes: 8, file: modal.csv}\n"),
                     0);
    ck_assert_int_eq(
        run_rotor("c200", at200,
                  "  - {name: modal, type: modal, speed: 200 rad/s, modes: 8, file: modal.csv}\n"),
        0);
    ck_assert_int_eq(
        run_rotor("c400", at400,
                  "  - {name: modal, type: modal, speed: 400 rad/s, modes: 8, file: modal.csv}\n"),
        0);
    static double t[512], a[256], b[256];
    size_t ct, ca, cb;
    size_t nt = read_csv("tab", "modal.csv", t, 512, &ct);
    size_t na = read_csv("c200", "modal.csv", a, 256, &ca);
    size_t nb = read_csv("c400", "modal.csv", b, 256, &cb);
    ck_assert_uint_eq(nt, na + nb);
    ck_assert_uint_ge(na, 6);
    for (size_t i = 0; i < nt; i++) {
        const double *r = t + i * ct, *s = i < na ? a + i * ca : b + (i - na) * cb;
        ck_assert_double_eq(r[0], s[0]); /* speed */
        ck_assert_double_eq(r[1], s[1]); /* mode */
        ck_assert_msg(rel(r[2], s[2]) < 1e-9, "frequency %g vs %g", r[2], s[2]);
        ck_assert_msg(fabs(r[4] - s[4]) < 1e-9 * fmax(1.0, fabs(s[4])), "log dec %g vs %g", r[4],
                      s[4]);
    }
    /* the table matters: the two speeds differ by more than the tolerance */
    ck_assert(rel(a[2], b[2]) > 1e-3);
}
END_TEST

/* Tabled bearings on a shaft with internal damping: the speed-dependent
 * copies of the system keep the circulatory stiffness omega K1
 * (docs/shaft.md §4); the modes at 200 rad/s equal the constant-coefficient
 * rotor's to the eigen-solver's rounding, 1e-9. Without K1 in the copies the
 * frequencies differ by 2e-5. */
START_TEST(test_campbell_tabled_internal_damping)
{
    const char *eta = ", internal_damping: 1e-6 s";
    const char *an =
        "  - {name: modal, type: modal, speed: 200 rad/s, modes: 8, file: modal.csv}\n";
    ck_assert_int_eq(run_rotor_ex("tab_eta", eta, tabled, an), 0);
    ck_assert_int_eq(run_rotor_ex("c200_eta", eta, at200, an), 0);
    static double t[256], a[256];
    size_t ct, ca;
    size_t nt = read_csv("tab_eta", "modal.csv", t, 256, &ct);
    size_t na = read_csv("c200_eta", "modal.csv", a, 256, &ca);
    ck_assert_uint_eq(nt, na);
    ck_assert_uint_ge(na, 6);
    for (size_t i = 0; i < nt; i++) {
        const double *r = t + i * ct, *s = a + i * ca;
        ck_assert_msg(rel(r[2], s[2]) < 1e-9, "frequency %g vs %g", r[2], s[2]);
        ck_assert_msg(fabs(r[4] - s[4]) < 1e-9 * fmax(1.0, fabs(s[4])), "log dec %g vs %g", r[4],
                      s[4]);
    }
}
END_TEST

/* unbalance_response and frequency_response go through the same speed
 * evaluation: tabled vs constant at each speed, 1e-9 (LU rounding). */
START_TEST(test_forced_tabled_vs_constant)
{
    const char *an = "  - {name: ub, type: unbalance_response, speed: [200 rad/s, 400 rad/s], "
                     "outputs: [disc.at.x, disc.at.y], file: ub.csv}\n"
                     "  - {name: fr, type: frequency_response, input: disc.at.y, outputs: "
                     "[disc.at.y], speed: [200 rad/s, 400 rad/s], frequency: [150 rad/s, 350 "
                     "rad/s], file: fr.csv}\n";
    ck_assert_int_eq(run_rotor("ftab", tabled, an), 0);
    char a2[1024], a4[1024];
    snprintf(a2, sizeof(a2),
             "  - {name: ub, type: unbalance_response, speed: 200 rad/s, outputs: [disc.at.x, "
             "disc.at.y], file: ub.csv}\n"
             "  - {name: fr, type: frequency_response, input: disc.at.y, outputs: [disc.at.y], "
             "speed: 200 rad/s, frequency: [150 rad/s, 350 rad/s], file: fr.csv}\n");
    snprintf(a4, sizeof(a4), "%s", a2);
    for (char *p = strstr(a4, "200"); p; p = strstr(p, "200"))
        memcpy(p, "400", 3);
    ck_assert_int_eq(run_rotor("f200", at200, a2), 0);
    ck_assert_int_eq(run_rotor("f400", at400, a4), 0);
    static double t[256], a[128], b[128];
    size_t ct, ca, cb;
    const char *files[] = {"ub.csv", "fr.csv"};
    for (int f = 0; f < 2; f++) {
        size_t nt = read_csv("ftab", files[f], t, 256, &ct);
        size_t na = read_csv("f200", files[f], a, 128, &ca);
        size_t nb = read_csv("f400", files[f], b, 128, &cb);
        ck_assert_uint_eq(nt, na + nb);
        ck_assert_uint_eq(ct, ca);
        for (size_t i = 0; i < nt; i++)
            for (size_t k = 0; k < ct; k++) {
                double x = t[i * ct + k], y = i < na ? a[i * ca + k] : b[(i - na) * cb + k];
                if (isnan(y))
                    continue;
                double dx = fabs(x - y);
                if (f == 0 && k >= 2 && k % 2 == 0) /* a phase: each sweep unwraps its own */
                    dx = fabs(remainder(x - y, 6.283185307179586));
                ck_assert_msg(dx <= 1e-9 * fmax(fabs(y), 1e-12),
                              "%s row %zu col %zu: "
                              "%g vs %g",
                              files[f], i, k, x, y);
            }
    }
}
END_TEST

/* In the time domain the block follows the current speed: a transient at
 * 400 rad/s on the table against the constant rotor. The coefficients at
 * 400 rad/s are exact binary fractions, so the residuals are the same; the
 * automatic solver options (from the modes at rest, where the table holds
 * its 100 rad/s values) differ, so the traces agree to the integration
 * error: rtol 1e-8 given, 1e-6 of the largest amplitude allowed. */
START_TEST(test_transient_tabled_vs_constant)
{
    const char *an = "  - {name: tr, type: transient, speed: 400 rad/s, t_stop: 0.02 s, "
                     "dt_out: 1 ms, outputs: [disc.x, disc.y], file: tr.csv}\n"
                     "solver: {rtol: 1e-8}\n";
    ck_assert_int_eq(run_rotor("ttab", tabled, an), 0);
    ck_assert_int_eq(run_rotor("t400", at400, an), 0);
    static double a[1024], b[1024];
    size_t ca, cb;
    size_t na = read_csv("ttab", "tr.csv", a, 1024, &ca);
    size_t nb = read_csv("t400", "tr.csv", b, 1024, &cb);
    ck_assert_uint_eq(na, nb);
    ck_assert_uint_ge(na, 20);
    double big = 0, diff = 0;
    for (size_t k = 0; k < na * ca; k++)
        if (k % ca) {
            big = fmax(big, fabs(b[k]));
            diff = fmax(diff, fabs(a[k] - b[k]));
        }
    ck_assert(big > 1e-7);
    ck_assert_msg(diff <= 1e-6 * big, "traces differ by %g of %g", diff, big);
}
END_TEST

/* The interpolation: knots exact, linear between, end values outside. */
START_TEST(test_interpolation)
{
    char text[4096];
    snprintf(text, sizeof(text), rotor_fmt, "", tabled, "kxx: 1e7 N/m, kyy: 1e7 N/m", "");
    rd_model *m = rd_test_model(rd_test_write(TMPDIR, "interp.yaml", text), NULL, 0);
    rd_linear lin;
    ck_assert_int_eq(rd_linearise(m, false, &lin), RD_OK);
    ck_assert_int_eq(lin.ntabled, 1);
    /* brg_l sits on shaft.n0: find its x DOF as the one whose K changes with speed */
    int n = lin.n, ix = -1;
    ck_assert_int_eq(rd_linear_at_speed(&lin, 100.0), RD_OK);
    double *k100 = malloc((size_t)n * (size_t)n * sizeof(double));
    memcpy(k100, lin.K, (size_t)n * (size_t)n * sizeof(double));
    ck_assert_int_eq(rd_linear_at_speed(&lin, 300.0), RD_OK);
    for (int i = 0; i < n && ix < 0; i++)
        if (lin.dofs[i].kind == 'x' && lin.K[i * n + i] != k100[i * n + i])
            ix = i;
    ck_assert_int_ge(ix, 0);
    int iy = ix + 1;
    ck_assert_int_eq(lin.dofs[iy].kind, 'y');
    double base = k100[ix * n + ix] - 1e7; /* the shaft's own stiffness there */
    static const struct {
        double w, kxx, kxy, cxx, mxx;
    } pts[] = {{100, 1e7, 0, 1000, 0},
               {300, 2e7, 2e6, 1500, 0.5},
               {500, 4e7, 6e6, 2500, 1.5},
               {150, 1.25e7, 5e5, 1125, 0.125},
               {437.5, 3.375e7, 4.75e6, 2187.5, 1.1875},
               {50, 1e7, 0, 1000, 0},
               {0, 1e7, 0, 1000, 0},
               {900, 4e7, 6e6, 2500, 1.5}};
    double m_shaft = 0, c_shaft = 0;
    ck_assert_int_eq(rd_linear_at_speed(&lin, 100.0), RD_OK);
    m_shaft = lin.M[ix * n + ix];
    c_shaft = lin.C0[ix * n + ix];
    for (size_t p = 0; p < sizeof(pts) / sizeof(pts[0]); p++) {
        ck_assert_int_eq(rd_linear_at_speed(&lin, pts[p].w), RD_OK);
        ck_assert_msg(rel(lin.K[ix * n + ix] - base, pts[p].kxx) < 1e-15, "kxx at %g: %.17g",
                      pts[p].w, lin.K[ix * n + ix] - base);
        ck_assert_double_eq_tol(lin.K[ix * n + iy], pts[p].kxy, 1e-9);
        ck_assert_double_eq_tol(lin.K[iy * n + ix], -pts[p].kxy, 1e-9);
        ck_assert_double_eq_tol(lin.C0[ix * n + ix] - c_shaft, pts[p].cxx - 1000, 1e-9);
        ck_assert_double_eq_tol(lin.M[ix * n + ix] - m_shaft, pts[p].mxx, 1e-12);
    }
    free(k100);
    rd_linear_free(&lin);
    rd_model_free(&m);
}
END_TEST

static char captured[8192];

static void capture(void *ctx, const rd_diag_item *it)
{
    (void)ctx;
    size_t n = strlen(captured);
    rd_diag_format(it, captured + n, sizeof(captured) - n);
}

/* A speed outside the table with extrapolate: error is a check-time error at
 * the analysis's speeds (file:line:col), naming the block and its table's
 * position; with extrapolate: clamp the same netlist passes. */
START_TEST(test_extrapolate_error)
{
    char text[4096], brg[1024];
    snprintf(text, sizeof(text), rotor_fmt, "", tabled, tabled,
             "  - {name: modal, type: modal, speeds: [200 rad/s, 600 rad/s]}\n"
             "  - {name: st, type: static}\n");
    char path[512];
    snprintf(path, sizeof(path), "%s", rd_test_write(TMPDIR, "extrap.yaml", text));
    captured[0] = '\0';
    rd_run_opts o = {.types = rd_blocks_builtin(),
                     .netlist_path = path,
                     .outdir = TMPDIR "/extrap",
                     .no_plots = true,
                     .quiet = true,
                     .check_only = true,
                     .sink = {capture, NULL}};
    ck_assert_int_eq(rd_run(&o), 2);
    /* line 15 (the modal entry), column 40: its speeds list */
    ck_assert_msg(strstr(captured, "extrap.yaml:15:40: error: speeds: 600 rad/s"), "%s", captured);
    ck_assert_msg(strstr(captured, "speeds: 600 rad/s is outside the speeds 100..500 rad/s of "
                                   "block 'brg_l' (its speeds: at line 7"),
                  "%s", captured);
    ck_assert_msg(strstr(captured, "static (at rest): 0 rad/s is outside"), "%s", captured);
    snprintf(brg, sizeof(brg), "extrapolate: clamp, %s", tabled);
    snprintf(text, sizeof(text), rotor_fmt, "", brg, brg,
             "  - {name: modal, type: modal, speeds: [200 rad/s, 600 rad/s]}\n"
             "  - {name: st, type: static}\n");
    snprintf(path, sizeof(path), "%s", rd_test_write(TMPDIR, "clamp.yaml", text));
    captured[0] = '\0';
    o.netlist_path = path;
    ck_assert_msg(rd_run(&o) == 0, "%s", captured);
    /* a list without speeds, and a length mismatch */
    snprintf(text, sizeof(text), rotor_fmt, "", "kxx: [1 N/m, 2 N/m]",
             "speeds: [1 rad/s, 2 rad/s], kxx: [1 N/m]", "");
    snprintf(path, sizeof(path), "%s", rd_test_write(TMPDIR, "bad.yaml", text));
    captured[0] = '\0';
    o.netlist_path = path;
    ck_assert_int_eq(rd_run(&o), 2);
    ck_assert_msg(strstr(captured, "brg_l.kxx: a list needs `speeds:`"), "%s", captured);
    ck_assert_msg(strstr(captured, "brg_r.kxx: 1 values for 2 speeds"), "%s", captured);
}
END_TEST

/* A uniform slender shaft (L = 1 m, d = 2 mm, E = 210 GPa, nu = 0.3, kappa
 * 0.9, 40 elements) on two end supports: the map's ends are the closed forms. */
static const char *map_fmt =
    "netlist: 1\n"
    "blocks:\n"
    "  - {name: shaft, type: shaft.timoshenko, params: {length: 1 m, diameter: 2 mm,\n"
    "     segments: 40, E: 210 GPa, poisson: 0.3, rho: 7810 kg/m^3, shear_coefficient: 0.9}}\n"
    "  - {name: brg_l, type: bearing.linear, params: {%s}}\n"
    "  - {name: brg_r, type: bearing.linear, params: {%s}}\n"
    "connections:\n"
    "  - [shaft.n0, brg_l.a]\n"
    "  - [shaft.n40, brg_r.a]\n"
    "  - [ground, brg_l.b, brg_r.b]\n"
    "analyses:\n%s";

static double summary_num(const char *name, const char *key)
{
    char *js = rd_test_read_out(TMPDIR, name, "summary.json");
    double v = strtod(rd_test_json_at(js, key), NULL);
    free(js);
    return v;
}

static int run_map(const char *name, const char *brg, const char *analyses)
{
    char text[4096], dir[512], path[512], file[128];
    snprintf(text, sizeof(text), map_fmt, brg, brg, analyses);
    snprintf(file, sizeof(file), "%s.yaml", name);
    snprintf(path, sizeof(path), "%s", rd_test_write(TMPDIR, file, text));
    snprintf(dir, sizeof(dir), "%s/%s", TMPDIR, name);
    rd_run_opts o = {.types = rd_blocks_builtin(),
                     .netlist_path = path,
                     .outdir = dir,
                     .no_plots = true,
                     .quiet = true};
    return rd_cli_run(&o);
}

/* critical_speed_map limits: at k = 1e9 N/m (support compliance 1e-8 of the
 * shaft's) the four modes are the pinned-pinned Timoshenko beam's
 * (rd_test_timo_pinned, tolerance rd_test_fe_tol of 40 elements plus 1e-7);
 * at k = 1e-4 N/m modes 1, 2 are the rigid bounce and rock, sqrt(2k/m) and
 * sqrt(6k/m) (m = rho A L; rounding-limited, see below), modes 3, 4 the free-free beam's (beta L =
 * 4.7300, 7.8532) with Euler-Bernoulli closed form, to the bound of
 * Timoshenko's correction (beta r)^2 (1 + E/(kappa G)) (r = d/4) plus the
 * mesh and the supports' k/(m w^2). */
START_TEST(test_map_limits)
{
    ck_assert_int_eq(run_map("map", "kxx: 1 N/m, kyy: 1 N/m",
                             "  - {name: map, type: critical_speed_map, stiffness: {from: 1e-4 "
                             "N/m, to: 1e9 N/m, points: 14}, modes: 4}\n"),
                     0);
    const double pi = 3.14159265358979323846, L = 1, d = 2e-3, rho = 7810, E = 210e9, nu = 0.3,
                 kap = 0.9;
    const double A = pi * d * d / 4, Ia = pi * pow(d, 4) / 64, m = rho * A * L,
                 G = E / (2 * (1 + nu));
    ck_assert_double_eq(summary_num("map", "planar"), 1);
    for (int i = 1; i <= 4; i++) {
        char key[64];
        snprintf(key, sizeof(key), "frequency_%d_at_highest_stiffness", i);
        double w = summary_num("map", key), ref = rd_test_timo_pinned(i * pi / L, d, kap, rho, nu);
        double tol = rd_test_fe_tol(i * pi / 40) + 1e-7;
        ck_assert_msg(rel(w, ref) < tol, "pinned mode %d: %.10g vs %.10g (tol %g)", i, w, ref, tol);
    }
    double w1 = summary_num("map", "frequency_1_at_lowest_stiffness");
    double w2 = summary_num("map", "frequency_2_at_lowest_stiffness");
    /* the rigid modes sit 14 orders below the top of the spectrum (w^2 ~ 1e12 of the
     * shear branch): the eigen-solve's rounding eps w_max^2 ~ 1e-4 (rad/s)^2 is ~1e-2 of
     * w_b^2 = 8e-3, so 1e-3 in w (measured 4.8e-5) */
    ck_assert_msg(rel(w1, sqrt(2e-4 / m)) < 1e-3, "bounce %.10g vs %.10g", w1, sqrt(2e-4 / m));
    ck_assert_msg(rel(w2, sqrt(6e-4 / m)) < 1e-3, "rock %.10g vs %.10g", w2, sqrt(6e-4 / m));
    static const double bl[2] = {4.730040744862704, 7.853204624095838};
    for (int i = 0; i < 2; i++) {
        char key[64];
        snprintf(key, sizeof(key), "frequency_%d_at_lowest_stiffness", i + 3);
        double w = summary_num("map", key),
               ref = bl[i] * bl[i] * sqrt(E * Ia / (rho * A)) / (L * L);
        double br = bl[i] / L * d / 4;
        double tol =
            br * br * (1 + E / (kap * G)) + rd_test_fe_tol(bl[i] / 40) + 1e-4 / (m * w * w);
        ck_assert_msg(rel(w, ref) < tol, "free-free mode %d: %.10g vs %.10g (tol %g)", i + 3, w,
                      ref, tol);
    }
}
END_TEST

/* The intersections of the map with tabulated bearings are the undamped
 * critical speeds on them: a direct modal analysis of the shaft at rest on
 * constant bearings of the intersection stiffness has its mode there. The
 * root is refined to 1e-12 of the speed, so the tolerance is the rounding of
 * the two eigen-solves, LAPACK's bound p(n) eps ||A|| for an eigenvalue of
 * the balanced state matrix (LAPACK Users' Guide §4.8, p(n) taken as n, the
 * condition as 1): ||A|| ~ w_top, the top of the spectrum, here the shear
 * cutoff sqrt(kappa G A / (rho I)) = 4 sqrt(kappa G / rho) / d = 6.1e6
 * rad/s; n = 164 states for the map's planar solve plus 328 for the direct
 * one, so (164 + 328) eps w_top / w (2.8e-8 at the first intersection,
 * measured 1.1e-9; g(omega) = w(k(omega)) - omega jitters by ~1e-8 rad/s). */
START_TEST(test_map_intersections)
{
    const char *brg = "speeds: [1 rad/s, 400 rad/s], kxx: [10 N/m, 1000 N/m], kyy: [20 N/m, "
                      "2000 N/m], extrapolate: clamp";
    ck_assert_int_eq(run_map("mapx", brg,
                             "  - {name: map, type: critical_speed_map, stiffness: {from: 1e-4 "
                             "N/m, to: 1e4 N/m, points: 9}, modes: 3}\n"),
                     0);
    int nh = (int)summary_num("mapx", "intersections");
    ck_assert_int_ge(nh, 2);
    for (int h = 1; h <= nh && h <= 4; h++) {
        char key[64], bk[160], an[256];
        snprintf(key, sizeof(key), "intersection_%d", h);
        double w = summary_num("mapx", key);
        snprintf(key, sizeof(key), "intersection_%d_stiffness", h);
        double k = summary_num("mapx", key);
        snprintf(key, sizeof(key), "intersection_%d_mode", h);
        int mode = (int)summary_num("mapx", key);
        snprintf(bk, sizeof(bk), "kxx: %.17g N/m, kyy: %.17g N/m", k, k);
        snprintf(an, sizeof(an),
                 "  - {name: modal, type: modal, speed: 0 rad/s, modes: %d, frequency_floor: "
                 "1e-9 rad/s}\n",
                 2 * mode);
        char name[32];
        snprintf(name, sizeof(name), "mapd%d", h);
        ck_assert_int_eq(run_map(name, bk, an), 0);
        snprintf(key, sizeof(key), "frequency_%d_at_first_speed", 2 * mode);
        double wd = summary_num(name, key);
        const double G = 210e9 / 2.6, w_top = 4 * sqrt(0.9 * G / 7810) / 2e-3;
        double tol = (164 + 328) * DBL_EPSILON * w_top / w;
        ck_assert_msg(rel(wd, w) < tol,
                      "intersection %d (mode %d, k %g): %.12g vs modal %.12g (tol %g)", h, mode, k,
                      w, wd, tol);
    }
}
END_TEST

int main(void)
{
    rd_test_rm_rf(TMPDIR);
    Suite *s = suite_create("bearings");
    TCase *tc = tcase_create("bearings");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_campbell_tabled_vs_constant);
    tcase_add_test(tc, test_campbell_tabled_internal_damping);
    tcase_add_test(tc, test_forced_tabled_vs_constant);
    tcase_add_test(tc, test_interpolation);
    tcase_add_test(tc, test_extrapolate_error);
    tcase_add_test(tc, test_transient_tabled_vs_constant);
    tcase_add_test(tc, test_map_limits);
    tcase_add_test(tc, test_map_intersections);
    suite_add_tcase(s, tc);
    return rd_test_run(s, CK_FORK_GETENV) != 0;
}
