/* test_linear.c - linearisation about the operating point (issue 12): the
 * static equilibrium on ball bearings under gravity against the hand check,
 * `initial: static`, the message when there is none, the smoothness warnings
 * at rest and after the static solve, the automatic frequency floor with
 * 1e20 N/m supports, and the unbalance grid warning. docs/testing.md lists
 * them with their tolerances.
 */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "base/fileio.h"
#include "base/rd_status.h"
#include "blocks/blocks.h"
#include "cli/cli_out.h"
#include "model/linearise.h"
#include "model/model.h"
#include "model/rotor_sim.h"
#include "model/static_eq.h"
#include "solvers/modal.h"
#include "support/rd_test.h"

#define DATA RD_SOURCE_DIR "/tests/data/"
#define TMPDIR RD_BINARY_DIR "/tests/linear_tmp"
#define PI 3.14159265358979323846

static size_t dof_of(const rd_model *m, const char *block, size_t port, size_t k)
{
    int b = rd_model_find_block(m, block);
    ck_assert_int_ge(b, 0);
    return rd_model_port_dof(m, b, port, k);
}

/* The Hertz ball law written out (physics-spec §4, not models/hertz_ball.c):
 * the y force of the balls on the journal displaced by (dx, dy), cage at 0. */
static double ball_fy(int nb, double cb, double c, double dx, double dy)
{
    double f = 0;
    for (int j = 0; j < nb; j++) {
        double th = 2 * PI * j / nb, d = dx * cos(th) + dy * sin(th) - c;
        if (d > 0)
            f -= cb * pow(d, 1.5) * sin(th);
    }
    return f;
}

/* tests/data/rotor_gravity.yaml: a shaft (0.6 m, 50 mm) with a disc (0.4 m x 30 mm) at mid-span
 * on two 8-ball bearings (C_b = 1.33e10 N/m^1.5, c = 30 um), outer rings 0.23 kg on 1e7 N/m cages.
 * By symmetry each bearing carries half the rotor's weight,
 *     W = (rho pi/4 (D_s^2 L + D_d^2 w)) g / 2,
 * which must equal sum_j C_b (delta cos psi_j - c)_+^1.5 cos psi_j at the solved journal
 * displacement relative to the ring, and the ring sags by (W + m_o g)/k. Tolerance: the solve
 * stops at max |r_i| <= RD_STATIC_FTOL x load on every DOF; the bearing load is the sum of the
 * residuals of the rotor's y rows (at most ndof of them), so |error| <= ndof x that. */
START_TEST(test_static_hand_check)
{
    rd_model *m = rd_test_model(DATA "rotor_gravity.yaml", NULL, 0);
    rd_ctx c = {.gravity = {0, -9.81}};
    double *q = calloc(m->ndof, sizeof(double));
    rd_static_info info;
    char why[400];
    ck_assert_int_eq(rd_static_solve(m, &c, q, &info, why, sizeof(why)), RD_OK);
    const double g = 9.81, rho = 7850;
    const double mass = rho * PI / 4 * (0.05 * 0.05 * 0.6 + 0.4 * 0.4 * 0.03);
    const double W = mass * g / 2, tol = (double)m->ndof * RD_STATIC_FTOL * info.load;
    static const char *const brg[] = {"brg_l", "brg_r"}, *const ring[] = {"ring_l", "ring_r"};
    for (int s = 0; s < 2; s++) {
        size_t ix = dof_of(m, brg[s], 0, 0), iy = dof_of(m, brg[s], 0, 1);
        size_t ox = dof_of(m, ring[s], 0, 0), oy = dof_of(m, ring[s], 0, 1);
        double dx = q[ix] - q[ox], dy = q[iy] - q[oy];
        double fb = ball_fy(8, 1.33e10, 30e-6, dx, dy);
        double sag = -(W + 0.23 * g) / 1e7;
        fprintf(stderr,
                "static %s: journal %.6e m below the ring, ball load %.9g N vs W = %.9g N "
                "(err %.2e, tol %.2e); ring %.9e m vs %.9e m; %d steps, %d iterations\n",
                brg[s], -dy, fb, W, fb - W, tol, q[oy], sag, info.steps, info.iterations);
        ck_assert_double_eq_tol(fb, W, tol);
        ck_assert_double_eq_tol(q[oy], sag, tol / 1e7);
        /* dx is free: one ball (at 270 deg) carries the load, so x has no stiffness there */
        ck_assert_double_lt(dy, -30e-6); /* seated beyond the clearance */
    }
    ck_assert_double_le(info.residual, RD_STATIC_FTOL * info.load);
    free(q);
    rd_model_free(&m);
}
END_TEST

/* `initial: static` starts the DAE at that equilibrium: at zero speed nothing moves, so
 * after 20 ms the journal is where the static solve put it, to IDA's tolerance (rtol 1e-6
 * of the sag, plus atol 1e-10 m... taken as 1e-4 of the sag). */
START_TEST(test_initial_static)
{
    rd_model *m = rd_test_model(DATA "rotor_gravity.yaml", NULL, 0);
    rd_ctx c = {.gravity = {0, -9.81}};
    double *q = calloc(m->ndof, sizeof(double));
    char why[400];
    ck_assert_int_eq(rd_static_solve(m, &c, q, NULL, why, sizeof(why)), RD_OK);
    rd_speed sp = {0};
    rd_rotor_sim *sim = NULL;
    ck_assert_int_eq(rd_rotor_sim_create(&sim, m, &sp, 0.0, RD_INIT_STATIC, NULL, NULL, false),
                     RD_OK);
    ck_assert_int_eq(rd_rotor_sim_run(sim, 0.02, 0.0, false, NULL, NULL, NULL), RD_OK);
    const double *y;
    rd_rotor_sim_state(sim, &y, NULL);
    size_t iy = dof_of(m, "disc", 0, 1);
    fprintf(stderr, "initial static: disc y %.9e m at t = 20 ms, static %.9e m\n", y[2 * iy],
            q[iy]);
    ck_assert_double_eq_tol(y[2 * iy], q[iy], 1e-4 * fabs(q[iy]));
    rd_rotor_sim_free(&sim);
    free(q);
    rd_model_free(&m);
}
END_TEST

/* A disc with nothing under it has no equilibrium: the message says the load is not
 * carried and names the net that runs away; `initial: static` fails with it too. */
START_TEST(test_static_none)
{
    const char *path = rd_test_write(TMPDIR, "free_disc.yaml",
                                     "netlist: 1\n"
                                     "environment: {gravity: [0, -9.81 m/s^2]}\n"
                                     "blocks:\n"
                                     "  - {name: d, type: disc.rigid, params: {mass: 2 kg, Id: "
                                     "0.01 kg*m^2, Ip: 0.02 kg*m^2}}\n"
                                     "  - {name: k, type: spring.linear, params: {kxx: 1e6 N/m}}\n"
                                     "connections:\n"
                                     "  - [d.at, k.a]\n"
                                     "  - [ground, k.b]\n");
    rd_model *m = rd_test_model(path, NULL, 0);
    rd_linear lin;
    ck_assert_int_eq(rd_linearise(m, true, &lin), RD_ESOLVER);
    fprintf(stderr, "no equilibrium: %s\n", rd_linear_errmsg(&lin));
    ck_assert_ptr_nonnull(strstr(rd_linear_errmsg(&lin), "the load is not carried"));
    ck_assert_ptr_nonnull(strstr(rd_linear_errmsg(&lin), "'d.at' y"));
    rd_speed sp = {0};
    rd_rotor_sim *sim = NULL;
    ck_assert_int_eq(rd_rotor_sim_create(&sim, m, &sp, 0.0, RD_INIT_STATIC, NULL, NULL, false),
                     RD_ESOLVER);
    ck_assert_ptr_nonnull(sim);
    ck_assert_ptr_nonnull(strstr(rd_rotor_sim_errmsg(sim), "the load is not carried"));
    rd_rotor_sim_free(&sim);
    rd_model_free(&m);
}
END_TEST

/* The new user's rotor on a 10-ball bearing (tests/data/rotor_ball_seated.yaml): at rest
 * the bearing is inside its clearance and the smoothness hook says so; at the static
 * equilibrium under gravity two balls carry the load and it says nothing. */
START_TEST(test_clearance_warning)
{
    rd_model *m = rd_test_model(DATA "rotor_ball_seated.yaml", NULL, 0);
    rd_linear lin;
    ck_assert_int_eq(rd_linearise(m, false, &lin), RD_OK);
    ck_assert_int_eq(lin.nnotes, 1);
    ck_assert_str_eq(lin.notes[0].block, "brg_b");
    ck_assert_ptr_nonnull(strstr(lin.notes[0].reason, "inside its clearance"));
    rd_linear_free(&lin);
    ck_assert_int_eq(rd_linearise(m, true, &lin), RD_OK);
    ck_assert_int_eq(lin.nnotes, 0);
    rd_linear_free(&lin);
    rd_model_free(&m);
}
END_TEST

/* A uniform shaft (L = 1 m, D = 50 mm, 20 elements) on 1e20 N/m supports at both ends is a
 * pinned-pinned beam: its first frequency is the Timoshenko closed form (rd_test_timo_pinned)
 * to the elements' error (as test_limits: the shear-interpolation term c_T (k h)^2/6 plus
 * rd_test_fe_tol at k h = pi/20), lowered by the
 * support compliance by at most w^2 m/(4 k) relative (~1e-14). The automatic floor used to be
 * 1e-6 of the largest |lambda| (~1e10 rad/s from the stiff supports on the end nodes' small
 * masses) and dropped this mode; with no rigid-body direction it is 0 and drops nothing. */
START_TEST(test_floor_stiff_supports)
{
    const char *path = rd_test_write(
        TMPDIR, "stiff.yaml",
        "netlist: 1\n"
        "blocks:\n"
        "  - {name: s, type: shaft.timoshenko, params: {length: 1 m, diameter: 50 mm, segments: "
        "20, E: 210 GPa, poisson: 0.3, rho: 7850 kg/m^3, shear_coefficient: 0.9}}\n"
        "  - {name: a, type: spring.linear, params: {kxx: 1e20 N/m, kyy: 1e20 N/m}}\n"
        "  - {name: b, type: spring.linear, params: {like: a}}\n"
        "connections:\n"
        "  - [s.n0, a.a]\n"
        "  - [s.n20, b.a]\n"
        "  - [ground, a.b, b.b]\n");
    rd_model *m = rd_test_model(path, NULL, 0);
    rd_linear lin;
    ck_assert_int_eq(rd_linearise(m, false, &lin), RD_OK);
    ck_assert_int_eq(rd_modal_rigid_count(&lin.sys), 0);
    double speed = 0;
    rd_campbell cb;
    rd_modal_opts o = rd_modal_opts_default();
    ck_assert_int_eq(rd_modal_campbell(&lin.sys, &speed, 1, 4, &o, &cb), RD_OK);
    const double k = PI / 1.0, w = rd_test_timo_pinned(k, 0.05, 0.9, 7850, 0.3);
    const double rg = 0.05 / 4, kh = k / 20;
    const double cT = 0.5 * (k * rg) * (k * rg) * (1 + 2 * (1 + 0.3) / 0.9);
    const double tol = cT * kh * kh / 6 + rd_test_fe_tol(kh);
    double f = cb.sorted[0].freq;
    fprintf(stderr,
            "1e20 N/m supports: lowest %.8f rad/s, Timoshenko pinned %.8f (rel %.2e, tol "
            "%.2e); floor %g rad/s, %d dropped\n",
            f, w, f / w - 1, tol, cb.floor_max, cb.dropped);
    ck_assert_double_eq_tol(f / w, 1.0, tol);
    ck_assert_int_eq(cb.dropped, 0);
    rd_campbell_free(&cb);
    rd_linear_free(&lin);
    rd_model_free(&m);
}
END_TEST

/* The new user's two-disc rotor (damping ratio 0.0013 at its first peak, half-power
 * bandwidth 0.70 rad/s): a 1 rad/s grid does not resolve the peak and the run says so in
 * summary.json; a 0.1 rad/s grid does, and says nothing. Both list the peak in the peaks
 * file. */
/* The rotor of the issue: ROSS's conical test rotor (ross/tests/test_rotor_assembly.py,
 * rotor_conical: 0.5 m, 4 elements tapering from 100 mm to 10 mm, 1e20 N/m supports) with
 * each tapered element replaced by a cylinder of its mean diameter, so not ROSS's rotor:
 * ROSS's tapered elements give 1630.75 rad/s (test_rotor_conical_frequencies), this stepped
 * shaft 1333.58 rad/s. The old automatic floor reported 64,044 rad/s as its lowest mode.
 * The automatic floor must find the modes of an explicit 1 rad/s floor, and drop nothing.
 * The two solves differ only in rounding (LAPACK's kernels and the Campbell threads), which
 * the 1e20 N/m entries amplify: two runs of the same solve differ by 4e-10 relative in the
 * lowest mode (measured, also under valgrind); 1e-6 keeps the test about selection. */
START_TEST(test_floor_conical_stepped)
{
    const char *path = rd_test_write(TMPDIR, "conical.yaml",
                                     "netlist: 1\n"
                                     "blocks:\n"
                                     "  - name: s\n"
                                     "    type: shaft.timoshenko\n"
                                     "    params:\n"
                                     "      E: 211 GPa\n"
                                     "      poisson: 0.2992610837\n"
                                     "      rho: 7810 kg/m^3\n"
                                     "      sections:\n"
                                     "        - {length: 0.125 m, diameter: 88.75 mm}\n"
                                     "        - {length: 0.125 m, diameter: 66.25 mm}\n"
                                     "        - {length: 0.125 m, diameter: 43.75 mm}\n"
                                     "        - {length: 0.125 m, diameter: 21.25 mm}\n"
                                     "  - {name: a, type: spring.linear, params: {kxx: 1e20 N/m, "
                                     "kyy: 1e20 N/m}}\n"
                                     "  - {name: b, type: spring.linear, params: {like: a}}\n"
                                     "connections:\n"
                                     "  - [s.n0, a.a]\n"
                                     "  - [s.n4, b.a]\n"
                                     "  - [ground, a.b, b.b]\n");
    rd_model *m = rd_test_model(path, NULL, 0);
    rd_linear lin;
    ck_assert_int_eq(rd_linearise(m, false, &lin), RD_OK);
    double speed = 0;
    rd_campbell a, b;
    rd_modal_opts o = rd_modal_opts_default();
    ck_assert_int_eq(rd_modal_campbell(&lin.sys, &speed, 1, 4, &o, &a), RD_OK);
    o.freq_floor = 1.0;
    ck_assert_int_eq(rd_modal_campbell(&lin.sys, &speed, 1, 4, &o, &b), RD_OK);
    fprintf(stderr, "stepped conical rotor, 1e20 N/m: lowest %.6f rad/s (1 rad/s floor: %.6f)\n",
            a.sorted[0].freq, b.sorted[0].freq);
    ck_assert_int_eq(a.sorted_count[0], b.sorted_count[0]);
    for (int k = 0; k < a.sorted_count[0]; k++)
        ck_assert_msg(fabs(a.sorted[k].freq / b.sorted[k].freq - 1) <= 1e-6,
                      "mode %d: %.17g vs %.17g", k + 1, a.sorted[k].freq, b.sorted[k].freq);
    ck_assert_int_eq(a.dropped, 0);
    ck_assert_double_lt(a.sorted[0].freq, 2000.0); /* not the 64,044 rad/s of the old floor */
    rd_campbell_free(&a);
    rd_campbell_free(&b);
    rd_linear_free(&lin);
    rd_model_free(&m);
}
END_TEST

static char *run_bode(const char *name, const char *step)
{
    char *base = rd_file_read(DATA "rotor_linear_user.yaml", NULL);
    ck_assert_ptr_nonnull(base);
    char text[8192], out[512], sum[600];
    snprintf(text, sizeof(text),
             "%sanalyses:\n  - {name: bode, type: unbalance_response, speed: {from: 250 rad/s, "
             "to: 300 rad/s, step: %s}, outputs: [disc1.x], file: bode.csv}\n",
             base, step);
    free(base);
    const char *path = rd_test_write(TMPDIR, name, text);
    snprintf(out, sizeof(out), "%s/%s.out", TMPDIR, name);
    rd_run_opts o = {.types = rd_blocks_builtin(),
                     .netlist_path = path,
                     .outdir = out,
                     .no_plots = true,
                     .quiet = true};
    ck_assert_int_eq(rd_cli_run(&o), 0);
    snprintf(sum, sizeof(sum), "%s/bode_peaks.csv", out);
    char *peaks = rd_file_read(sum, NULL);
    ck_assert_ptr_nonnull(peaks);
    ck_assert_ptr_nonnull(strstr(peaks, "\n275.44"));
    free(peaks);
    snprintf(sum, sizeof(sum), "%s/summary.json", out);
    return rd_file_read(sum, NULL);
}

START_TEST(test_unbalance_grid_warning)
{
    char *coarse = run_bode("coarse.yaml", "1 rad/s"), *fine = run_bode("fine.yaml", "0.1 rad/s");
    ck_assert_ptr_nonnull(coarse);
    ck_assert_ptr_nonnull(fine);
    ck_assert_ptr_nonnull(strstr(coarse, "narrower than the speed grid"));
    ck_assert_ptr_null(strstr(fine, "narrower than the speed grid"));
    free(coarse);
    free(fine);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("linear");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_static_hand_check);
    tcase_add_test(tc, test_initial_static);
    tcase_add_test(tc, test_static_none);
    tcase_add_test(tc, test_clearance_warning);
    tcase_add_test(tc, test_floor_stiff_supports);
    tcase_add_test(tc, test_floor_conical_stepped);
    tcase_add_test(tc, test_unbalance_grid_warning);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return rd_test_run(suite(), CK_FORK_GETENV) ? EXIT_FAILURE : EXIT_SUCCESS;
}
