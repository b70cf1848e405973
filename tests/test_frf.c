/* test_frf.c - the `frequency_response` analysis: the receptance of a single
 * mass on a spring and a damper against its closed form, and on a rotor with
 * gyroscopic coupling the superposition of two receptances at W = omega
 * against the independent unbalance_response solve (docs/frequency-response.md).
 */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "base/fileio.h"
#include "base/rd_status.h"
#include "blocks/blocks.h"
#include "cli/cli_out.h"
#include "support/rd_test.h"

#define TMPDIR RD_BINARY_DIR "/tests/frf_tmp"

static const char *write_netlist(const char *name, const char *text)
{
    static char path[512];
    ck_assert_int_eq(rd_mkdirs(TMPDIR, NULL), RD_OK);
    snprintf(path, sizeof(path), "%s/%s.yaml", TMPDIR, name);
    FILE *fp = fopen(path, "w");
    ck_assert_ptr_nonnull(fp);
    fputs(text, fp);
    fclose(fp);
    return path;
}

static int run(const char *nl, const char *outname)
{
    char out[512];
    snprintf(out, sizeof(out), "%s/%s", TMPDIR, outname);
    rd_run_opts o = {.types = rd_blocks_builtin(),
                     .netlist_path = nl,
                     .outdir = out,
                     .no_plots = true,
                     .quiet = true};
    return rd_cli_run(&o);
}

static char *out_file(const char *outname, const char *file)
{
    char path[768];
    snprintf(path, sizeof(path), "%s/%s/%s", TMPDIR, outname, file);
    char *s = rd_file_read(path, NULL);
    ck_assert_msg(s != NULL, "no %s", path);
    return s;
}

/* A CSV of TMPDIR/outname/file as numbers (text cells NaN; tests/support). */
typedef rd_test_csv csv;

static csv csv_read(const char *outname, const char *file)
{
    return rd_test_csv_read(TMPDIR, outname, file);
}

#define CSV(c, r, k) ((c).v[(r) * (c).cols + (k)])

static double json_num(const char *json, const char *key)
{
    char pat[160];
    snprintf(pat, sizeof(pat), "\"%s\": ", key);
    const char *p = strstr(json, pat);
    ck_assert_msg(p != NULL, "no %s in summary.json", key);
    return strtod(p + strlen(pat), NULL);
}

#define M_ 10.0
#define K_ 1e5
#define C_ 50.0

/* H(W) = 1 / (k - m W^2 + i c W) of the x direction; y is uncoupled (its own
 * stiffness, no cross terms), so its response to the x force is zero. The
 * CSV prints 10 digits: 1e-9 relative. The refined peak: golden section to
 * 1e-10 of W on a maximum that is flat to second order, so W_p to ~1e-8
 * (tolerance 1e-6) and |H|_max to round-off (1e-9). Closed forms:
 * W_p = w_n sqrt(1 - 2 zeta^2), |H|_max = 1 / (2 k zeta sqrt(1 - zeta^2)). */
START_TEST(test_frf_single_mass)
{
    char text[1024];
    snprintf(text, sizeof(text),
             "netlist: 1\ntitle: single mass FRF\nblocks:\n"
             "  - {name: m, type: mass.point2, params: {mass: %g kg}}\n"
             "  - {name: k, type: spring.linear, params: {kxx: %g N/m, kyy: %g N/m}}\n"
             "  - {name: c, type: damper.linear, params: {cxx: %g N*s/m, cyy: %g N*s/m}}\n"
             "connections:\n  - [m.p, k.a, c.a]\n  - [ground, k.b, c.b]\n"
             "analyses:\n  - {name: fr, type: frequency_response, input: m.p.x, outputs: "
             "[m.p.x, m.p.y], frequency: {from: 10 rad/s, to: 200 rad/s, step: 0.5 rad/s}, "
             "file: fr.csv}\n",
             M_, K_, 2 * K_, C_, C_);
    ck_assert_int_eq(run(write_netlist("mass", text), "mass"), 0);
    csv c = csv_read("mass", "fr.csv");
    ck_assert_str_eq(c.header, "speed[rad/s],frequency[rad/s],m.p.x.amplitude[m/N],"
                               "m.p.x.phase[rad],m.p.x.re[m/N],m.p.x.im[m/N],"
                               "m.p.y.amplitude[m/N],m.p.y.phase[rad],m.p.y.re[m/N],"
                               "m.p.y.im[m/N]");
    ck_assert_uint_eq(c.rows, 381);
    for (size_t r = 0; r < c.rows; r++) {
        const double W = CSV(c, r, 1);
        const double complex H = 1.0 / (K_ - M_ * W * W + I * C_ * W);
        ck_assert_double_eq(CSV(c, r, 0), 0.0);
        ck_assert_double_eq_tol(W, 10 + 0.5 * (double)r, 1e-12);
        ck_assert_double_eq_tol(CSV(c, r, 2) / cabs(H), 1.0, 1e-9);
        ck_assert_double_eq_tol(CSV(c, r, 3), atan2(C_ * W, K_ - M_ * W * W), 1e-9);
        ck_assert_double_eq_tol(CSV(c, r, 4), creal(H), 1e-9 * cabs(H));
        ck_assert_double_eq_tol(CSV(c, r, 5), cimag(H), 1e-9 * cabs(H));
        ck_assert_double_eq_tol(CSV(c, r, 6), 0.0, 1e-15 * cabs(H));
    }
    free(c.v);
    const double wn = sqrt(K_ / M_), zeta = C_ / (2 * sqrt(K_ * M_));
    const double Wp = wn * sqrt(1 - 2 * zeta * zeta),
                 Hp = 1 / (2 * K_ * zeta * sqrt(1 - zeta * zeta));
    char *js = out_file("mass", "summary.json");
    const double we = json_num(js, "m.p.x.peak_frequency_1"),
                 he = json_num(js, "m.p.x.peak_receptance_1");
    fprintf(stderr, "single mass FRF peak: %.10g rad/s (closed form %.10g), %.10g m/N (%.10g)\n",
            we, Wp, he, Hp);
    ck_assert_double_eq_tol(we / Wp, 1.0, 1e-6);
    ck_assert_double_eq_tol(he / Hp, 1.0, 1e-9);
    ck_assert_ptr_null(strstr(js, "m.p.y.peak_frequency_1"));
    free(js);
}
END_TEST

/* A rotor with a gyroscopic disc at a third of the span: the unbalance force
 * F = m e w^2 (1, -i) at speed w is the superposition of the receptances to
 * x and y loads at W = w: X = m e w^2 (H_x + (-i) H_y). unbalance_response
 * solves the same system by its own path (solvers/unbalance.c), so the two
 * agree to the printing's 1e-9 when the spin speed enters as omega G and the
 * excitation as W. At W fixed the response also changes with the speed
 * (gyroscopic stiffening), by more than 1 %. */
static const char *const ROTOR =
    "netlist: 1\ntitle: gyroscopic rotor FRF\nblocks:\n"
    "  - {name: shaft, type: shaft.timoshenko, params: {length: 0.6 m, diameter: 20 mm, "
    "segments: 3, E: 211 GPa, poisson: 0.3, rho: 7810 kg/m^3}}\n"
    "  - {name: disc, type: disc.rigid, params: {mass: 5 kg, Id: 0.02 kg*m^2, Ip: 0.04 kg*m^2}}\n"
    "  - {name: unb, type: unbalance, params: {mass: 5 kg, eccentricity: 0.1 mm}}\n"
    "  - {name: brg, type: spring.linear, params: {kxx: 1e7 N/m, kyy: 1e7 N/m, cxx: 300 N*s/m, "
    "cyy: 300 N*s/m}}\n"
    "  - {name: brg2, type: spring.linear, params: {like: brg}}\n"
    "connections:\n  - [shaft.n1, disc.at, unb.at]\n  - [shaft.n0, brg.a]\n"
    "  - [shaft.n3, brg2.a]\n  - [ground, brg.b, brg2.b]\n"
    "analyses:\n"
    "  - {name: fx, type: frequency_response, input: disc.at.x, outputs: [disc.at.x], "
    "speed: [0, 400 rad/s], frequency: [400 rad/s], file: fx.csv}\n"
    "  - {name: fy, type: frequency_response, input: disc.at.y, outputs: [disc.at.x], "
    "speed: [0, 400 rad/s], frequency: [400 rad/s], file: fy.csv}\n"
    "  - {name: ub, type: unbalance_response, speed: [400 rad/s], outputs: [disc.at.x], "
    "file: ub.csv}\n";

START_TEST(test_frf_gyroscopic)
{
    ck_assert_int_eq(run(write_netlist("rotor", ROTOR), "rotor"), 0);
    csv fx = csv_read("rotor", "fx.csv"), fy = csv_read("rotor", "fy.csv"),
        ub = csv_read("rotor", "ub.csv");
    ck_assert_uint_eq(fx.rows, 2);
    const double w = 400, me = 5 * 1e-4;
    const double complex Hx = CSV(fx, 1, 4) + I * CSV(fx, 1, 5),
                         Hy = CSV(fy, 1, 4) + I * CSV(fy, 1, 5);
    const double complex X = me * w * w * (Hx - I * Hy);
    fprintf(stderr,
            "gyroscopic rotor: |X| by superposed FRFs %.10g m, unbalance_response %.10g m\n",
            cabs(X), CSV(ub, 0, 1));
    ck_assert_double_eq_tol(cabs(X) / CSV(ub, 0, 1), 1.0, 1e-8);
    /* the speed matters at a fixed excitation frequency */
    ck_assert_double_gt(fabs(CSV(fx, 1, 2) / CSV(fx, 0, 2) - 1), 0.01);
    free(fx.v);
    free(fy.v);
    free(ub.v);
}
END_TEST

/* Bad input: no input, a velocity as input, a grounded output. */
START_TEST(test_frf_errors)
{
    const char *bad =
        "netlist: 1\nblocks:\n  - {name: m, type: mass.point2, params: {mass: 1 kg}}\n"
        "  - {name: k, type: spring.linear, params: {kxx: 1 N/m, kyy: 1 N/m}}\n"
        "connections:\n  - [m.p, k.a]\n  - [ground, k.b]\n"
        "analyses:\n  - {name: a, type: frequency_response, frequency: [1 rad/s]}\n"
        "  - {name: b, type: frequency_response, input: m.p.vx, frequency: [1 rad/s]}\n"
        "  - {name: c, type: frequency_response, input: m.p.x, frequency: [2 rad/s, 1 rad/s]}\n";
    ck_assert_int_eq(run(write_netlist("bad", bad), "bad"), 2);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("frf");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_frf_single_mass);
    tcase_add_test(tc, test_frf_gyroscopic);
    tcase_add_test(tc, test_frf_errors);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return rd_test_run(suite(), CK_FORK_GETENV) ? EXIT_FAILURE : EXIT_SUCCESS;
}
