/* test_events.c - discrete events of signal blocks (netlist-schema §9, events;
 * blocks/sig_onoff.c, source_step.c, engine/model/events.c, the event loop of
 * solvers/ida_driver.c), and the control metrics of a `transient`
 * (engine/analyses/control_metrics.c) on closed forms.
 *
 * onoff on a piecewise-linear input switches at the closed-form crossing
 * times to IDA's root-finding tolerance, and the coil it drives follows the
 * closed-form RL response from each switch; on an input with a ripple it
 * switches exactly as often as the hysteresis state machine run on the
 * analytic input; source.step jumps at its time exactly (a lag behind it
 * meets the closed form); the once-per-revolution root still reaches
 * on_root alone when events share the root functions.
 *
 * Tolerances: rtol = 1e-9 runs, closed forms met to 3000 rtol times the
 * signal's scale (as test_control.c, solver-defaults.md); a switch time to
 * IDA's root tolerance 100 uround (|t| + |h|) (IDAS's ttol), taken with the
 * largest step h of the run.
 */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "analyses/analysis.h"
#include "blocks/blocks.h"
#include "model/model.h"
#include "model/rotor_sim.h"
#include "model/signals.h"
#include "model/state_file.h"
#include "base/rd_math.h"
#include "base/rd_status.h"
#include "support/rd_test.h"

static char tmpdir[256];
#define RTOL 1e-9
#define ALLOW (3000 * RTOL)

static void setup(void)
{
    rd_test_tmpdir(tmpdir, sizeof tmpdir, "events");
}

static void teardown(void)
{
    rd_test_rm_rf(tmpdir); /* our own mkdtemp folder */
}

static rd_model *build_ok(const char *text)
{
    return rd_test_model_tight(tmpdir, text);
}

/* ---- a recorder of named signals and revolution roots ---- */

#define MAXS 4
#define MAXT 8192
typedef struct rec {
    rd_model *m;
    rd_signal sig[MAXS];
    size_t ns, nt;
    double t[MAXT], v[MAXT][MAXS];
    int nroots;
    double root_t[16];
    rd_sim_stats st;
} rec;

static int on_out(void *user, const rd_ctx *c, const double *y, const double *yp)
{
    rec *r = user;
    if (r->nt >= MAXT)
        return 1;
    ck_assert_int_eq(rd_signals_eval(r->m, r->sig, r->ns, c, y, yp, r->v[r->nt]), 0);
    r->t[r->nt++] = c->t;
    return 0;
}

static int on_rev(void *user, const rd_ctx *c, const double *y, const double *yp)
{
    (void)y, (void)yp;
    rec *r = user;
    if (r->nroots < 16)
        r->root_t[r->nroots] = c->t;
    r->nroots++;
    return 0;
}

/* Run m from rest at speed sp (poincare: with the revolution root) to t_end,
 * recording names[] every dt. */
static void run(rec *r, rd_model *m, const char *const *names, size_t ns, const rd_speed *sp,
                bool poincare, double t_end, double dt)
{
    memset(r, 0, sizeof(*r));
    r->m = m;
    r->ns = ns;
    for (size_t k = 0; k < ns; k++)
        ck_assert_int_eq(rd_signal_parse(m, names[k], &r->sig[k], NULL, NULL), RD_OK);
    rd_rotor_sim *s = NULL;
    int rc = rd_rotor_sim_create(&s, m, sp, 0.0, RD_INIT_REST, NULL, NULL, poincare);
    ck_assert_msg(rc == RD_OK, "create: %s", s ? rd_rotor_sim_errmsg(s) : "");
    rc = rd_rotor_sim_run(s, t_end, dt, true, on_out, poincare ? on_rev : NULL, r);
    ck_assert_msg(rc == RD_OK, "run: %s", rd_rotor_sim_errmsg(s));
    rd_rotor_sim_stats(s, &r->st);
    rd_rotor_sim_free(&s);
}

/* IDA's root tolerance at t with the run's largest step (IDAS: ttol =
 * 100 uround (|t| + |h|)); the root returned is within it of the crossing. */
static double root_tol(const rec *r, double t)
{
    return 100 * DBL_EPSILON * (fabs(t) + r->st.h_max);
}

/* ---- onoff ---- */

START_TEST(test_onoff_triangle)
{
    /* u = triangle 0 -> 1 -> 0 -> 1 over [0, 3] s (source.table, exact), on =
     * 0.7, off = 0.3: on at 0.7 s, off at 2 - 0.3 = 1.7 s, on at 2.7 s. out
     * (0 / 12 V) drives a coil L = 0.3 H, R = 6 Ohm: from each switch ts,
     * i = i(ts) e^{-(t - ts)/tL} + (u/R)(1 - e^{-(t - ts)/tL}), tL = L/R. At
     * 2 pi rad/s with the revolution root: roots at t = 1, 2, 3 s only. */
    rd_model *m = build_ok("netlist: 1\n"
                           "blocks:\n"
                           "  - {name: tri, type: source.table, params: {points: "
                           "[[0 s, 0], [1 s, 1], [2 s, 0], [3 s, 1]]}}\n"
                           "  - {name: sw, type: onoff, params: {on: 0.7, off: 0.3, high: 12}}\n"
                           "  - {name: coil, type: coil.rl, params: {inductance: 0.3 H, "
                           "resistance: 6 Ohm}}\n"
                           "signals: [[tri.out, sw.u], [sw.out, coil.u]]\n");
    static const char *const names[] = {"sw.t_switch", "sw.switches", "sw.state", "coil.current"};
    rd_speed sp = {.w0 = 2 * M_PI};
    rec r;
    run(&r, m, names, 4, &sp, true, 3.5, 0.005);
    static const double ts[3] = {0.7, 1.7, 2.7}, tl = 0.05;
    int seen = 0;
    double worst_t = 0, worst_i = 0, i0 = 0, t0 = 0, u = 0;
    for (size_t k = 0; k < r.nt; k++) {
        double t = r.t[k];
        while (seen < 3 && t > ts[seen]) { /* the closed form crosses a switch */
            i0 = i0 * exp(-(ts[seen] - t0) / tl) + u / 6.0 * (1 - exp(-(ts[seen] - t0) / tl));
            t0 = ts[seen];
            u = 12.0 - u;
            seen++;
        }
        double i = i0 * exp(-(t - t0) / tl) + u / 6.0 * (1 - exp(-(t - t0) / tl));
        worst_i = fmax(worst_i, fabs(r.v[k][3] - i));
        ck_assert_double_eq(r.v[k][1], (double)seen);
        ck_assert_double_eq(r.v[k][2], (double)(seen % 2));
        if (seen > 0) {
            double e = fabs(r.v[k][0] - ts[seen - 1]);
            worst_t = fmax(worst_t, e);
            ck_assert_msg(e <= root_tol(&r, ts[seen - 1]),
                          "switch %d at %.17g s, not %g s (tol %g)", seen, r.v[k][0], ts[seen - 1],
                          root_tol(&r, ts[seen - 1]));
        }
    }
    fprintf(stderr,
            "onoff: switch times off by %.3g s at most (root tolerance %.3g s); coil %.3g A "
            "(allowed %.3g); %ld re-initialisations\n",
            worst_t, root_tol(&r, 2.7), worst_i, ALLOW * 2.0, r.st.events);
    ck_assert_msg(worst_i <= ALLOW * 2.0, "coil after switches: max error %g A", worst_i);
    ck_assert_int_eq(r.st.events, 3);
    ck_assert_int_eq(r.nroots, 3);
    for (int k = 0; k < 3; k++)
        ck_assert_msg(fabs(r.root_t[k] - (k + 1)) <= root_tol(&r, k + 1), "revolution root %g",
                      r.root_t[k]);
    rd_model_free(&m);
}
END_TEST

/* The hysteresis state machine on u(t) = tri(t) + A cos(wn t) sampled every
 * dt: the number of switches it makes. */
static int schmitt_count(double on, double off, double A, double wn, double t_end, double dt)
{
    int state = 0, n = 0;
    for (double t = 0; t <= t_end; t += dt) {
        double tri = t <= 1 ? t : 2 - t, u = tri + A * cos(wn * t);
        if (!state && u >= on)
            state = 1, n++;
        else if (state && u <= off)
            state = 0, n++;
    }
    return n;
}

START_TEST(test_onoff_hysteresis)
{
    /* u = triangle 0 -> 1 -> 0 over [0, 2] s plus the free vibration x = A
     * cos(wn t) of a mass-spring (A = 0.05 m, wn = 200 rad/s): the ripple (peak
     * to peak 0.1, slope up to 10) crosses each threshold several times. A
     * band of 0.2 (0.4 .. 0.6) switches twice, a band of 0.02 chatters: both
     * counts equal the state machine run on the analytic input. */
    static const char *const blocks =
        "netlist: 1\n"
        "blocks:\n"
        "  - {name: tri, type: source.table, params: {points: [[0 s, 0], [1 s, 1], [2 s, 0]]}}\n"
        "  - {name: mass, type: mass.point2, params: {mass: 1 kg}}\n"
        "  - {name: spr, type: spring.linear, params: {kxx: 40000 N/m, kyy: 40000 N/m}}\n"
        "  - {name: s, type: sum}\n"
        "  - {name: sw, type: onoff, params: {on: %g, off: %g}}\n"
        "connections: [[mass.p, spr.a], [spr.b, ground]]\n"
        "signals: [[tri.out, s.a], [mass.x, s.b], [s.out, sw.u]]\n";
    static const double bands[2][2] = {{0.6, 0.4}, {0.51, 0.49}};
    for (int b = 0; b < 2; b++) {
        char text[2048];
        snprintf(text, sizeof text, blocks, bands[b][0], bands[b][1]);
        rd_model *m = build_ok(text);
        static const char *const names[] = {"sw.switches"};
        rd_rotor_sim *s = NULL;
        rd_speed sp = {0};
        double *y0 = calloc(2 * m->ndof + 1, sizeof(double));
        y0[2 * rd_model_port_dof(m, rd_model_find_block(m, "mass"), 0, 0)] = 0.05;
        rec r;
        memset(&r, 0, sizeof(r));
        r.m = m, r.ns = 1;
        ck_assert_int_eq(rd_signal_parse(m, names[0], &r.sig[0], NULL, NULL), RD_OK);
        ck_assert_int_eq(rd_rotor_sim_create(&s, m, &sp, 0, RD_INIT_STATE, y0, NULL, false), RD_OK);
        ck_assert_int_eq(rd_rotor_sim_run(s, 2.0, 0.01, true, on_out, NULL, &r), RD_OK);
        rd_rotor_sim_stats(s, &r.st);
        int want = schmitt_count(bands[b][0], bands[b][1], 0.05, 200.0, 2.0, 1e-7);
        fprintf(stderr, "onoff band %g..%g: %g switches (state machine: %d), %ld events\n",
                bands[b][1], bands[b][0], r.v[r.nt - 1][0], want, r.st.events);
        ck_assert_double_eq(r.v[r.nt - 1][0], (double)want);
        ck_assert_int_eq(r.st.events, want);
        if (b == 0)
            ck_assert_int_eq(want, 2);
        else
            ck_assert_int_gt(want, 2);
        rd_rotor_sim_free(&s);
        free(y0);
        rd_model_free(&m);
    }
}
END_TEST

START_TEST(test_onoff_needs_hysteresis)
{
    rd_diag d;
    rd_diag_init(&d);
    rd_netlist *nl =
        rd_netlist_load(rd_test_write(tmpdir, "bad.yaml",
                                      "netlist: 1\n"
                                      "blocks:\n"
                                      "  - {name: c, type: constant, params: {value: 1}}\n"
                                      "  - {name: sw, type: onoff, params: {on: 0.5, off: 0.5}}\n"
                                      "signals: [[c.out, sw.u]]\n"),
                        rd_blocks_builtin(), rd_analysis_names(), NULL, 0, &d);
    rd_model *m = nl ? rd_model_build(nl, &d) : NULL;
    ck_assert_ptr_null(m);
    ck_assert(rd_test_diag_has(&d, "sw: off (0.5) must be below on (0.5)"));
    rd_diag_free(&d);
}
END_TEST

/* ---- source.step ---- */

START_TEST(test_step_lag)
{
    /* out = 1 before 0.2 s, 3 from it; lag tau = 50 ms from y(0) = 0:
     * y = 1 - e^{-t/tau} up to 0.2 s, then 3 + (y(0.2) - 3) e^{-(t - 0.2)/tau}.
     * A step at 0.9 s after the end (1 s) would be at 2 s: none here. */
    rd_model *m = build_ok("netlist: 1\n"
                           "blocks:\n"
                           "  - {name: st, type: source.step, params: {time: 200 ms, initial: 1, "
                           "final: 3}}\n"
                           "  - {name: late, type: source.step, params: {time: 2 s, final: 5}}\n"
                           "  - {name: s, type: sum}\n"
                           "  - {name: f, type: lag, params: {tau: 50 ms}}\n"
                           "signals: [[st.out, s.a], [late.out, s.b], [s.out, f.u]]\n");
    static const char *const names[] = {"f.out", "st.out"};
    rd_speed sp = {0};
    rec r;
    run(&r, m, names, 2, &sp, false, 1.0, 0.01);
    double worst = 0, y02 = 1 - exp(-0.2 / 0.05);
    for (size_t k = 0; k < r.nt; k++) {
        double t = r.t[k];
        double y = t <= 0.2 ? 1 - exp(-t / 0.05) : 3 + (y02 - 3) * exp(-(t - 0.2) / 0.05);
        worst = fmax(worst, fabs(r.v[k][0] - y));
        if (fabs(t - 0.2) > 1e-12)
            ck_assert_double_eq(r.v[k][1], t < 0.2 ? 1.0 : 3.0);
    }
    fprintf(stderr, "step: lag max error %.3g (allowed %.3g), %ld events\n", worst, ALLOW * 3,
            r.st.events);
    ck_assert_msg(worst <= ALLOW * 3.0, "lag behind the step: max error %g", worst);
    ck_assert_int_eq(r.st.events, 1);
    rd_model_free(&m);
}
END_TEST

/* ---- control metrics of a transient ---- */

START_TEST(test_transient_metrics)
{
    /* A damped isotropic mass-spring (m = 1 kg, k = 400 N/m, c = 4 N s/m) from
     * the state file of the circular eigen-whirl z = R e^{lambda t}, lambda =
     * -s + i w_d (s = c/2m = 2/s, w_d = sqrt(k/m - s^2)): its radius is R
     * e^{-s t} exactly, so peak_amplitude = R at peak_time 0 and the time
     * above R/2 is ln 2 / s; the spring transmits k R and the damper c |lambda|
     * R at most (at t = 0). A coil (L = 0.3 H, R_c = 6 Ohm) behind a
     * source.step 0 -> 12 V at ts = 0.1 s drives the current of an MR damper
     * at rest: i = I (1 - e^{-(t - ts)/tau}), I = 2 A, tau = 50 ms, so over
     * [0, T = 0.5 s] current_max = i(T), current_rms = sqrt(S/T) and
     * coil_energy = R_c S with S = I^2 (T' - 2 tau (1 - e^{-T'/tau}) + tau/2
     * (1 - e^{-2T'/tau})), T' = T - ts. Tolerances: the trapezoid rule on the
     * rows (dt = 0.5 ms) errs by (dt/tau)^2/12 = 8e-6 relative (5e-5 allowed),
     * the linear interpolation of the crossing by (s dt)^2/8 = 1.3e-7 of it
     * (1e-5 s allowed), the values at t = 0 are the state file's (1e-12). */
    static const char *const net =
        "netlist: 1\n"
        "blocks:\n"
        "  - {name: mass, type: mass.point2, params: {mass: 1 kg}}\n"
        "  - {name: spr, type: spring.linear, params: {kxx: 400 N/m, kyy: 400 N/m}}\n"
        "  - {name: dmp, type: damper.linear, params: {cxx: 4 N*s/m, cyy: 4 N*s/m}}\n"
        "  - name: mrd\n"
        "    type: mrd.squeeze_film\n"
        "    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, coil_turns: 100}\n"
        "  - {name: ring, type: mass.point2, params: {mass: 0.23 kg}}\n"
        "  - {name: st, type: source.step, params: {time: 0.1 s, final: 12}}\n"
        "  - {name: coil, type: coil.rl, params: {inductance: 0.3 H, resistance: 6 Ohm}}\n"
        "connections:\n"
        "  - [mass.p, spr.a, dmp.a]\n"
        "  - [spr.b, dmp.b, ground]\n"
        "  - [mrd.journal, ring.p]\n"
        "  - [mrd.housing, ground]\n"
        "signals: [[st.out, coil.u], [coil.current, mrd.current]]\n"
        "solver: {rtol: 1e-9, atol: {displacement: 1e-13 m, velocity: 1e-10 m/s}}\n";
    const char *src = rd_test_write(tmpdir, "whirl.yaml", net);
    char src_path[512];
    snprintf(src_path, sizeof src_path, "%s", src);
    rd_model *m = rd_test_model(src_path, NULL, 0);
    double R = 1e-3, s = 2.0, wd = sqrt(400.0 - 4.0);
    double *y = calloc(2 * m->ndof + 1, sizeof(double)),
           *yp = calloc(2 * m->ndof + 1, sizeof(double));
    int mb = rd_model_find_block(m, "mass");
    size_t dx = rd_model_port_dof(m, mb, 0, 0), dy = rd_model_port_dof(m, mb, 0, 1);
    /* z = R, z' = lambda R, z'' = lambda^2 R */
    y[2 * dx] = R, y[2 * dx + 1] = -s * R, y[2 * dy + 1] = wd * R;
    yp[2 * dx] = -s * R, yp[2 * dy] = wd * R;
    yp[2 * dx + 1] = (s * s - wd * wd) * R, yp[2 * dy + 1] = -2 * s * wd * R;
    char state[600];
    snprintf(state, sizeof state, "%s/whirl_state.csv", tmpdir);
    ck_assert_int_eq(rd_state_write(state, m, 0, 0, 0, y, yp, NULL), RD_OK);
    free(y);
    free(yp);
    rd_model_free(&m);
    char an[1024];
    snprintf(an, sizeof an,
             "  - {name: tr, type: transient, speed: 0 rad/s, t_stop: 0.5 s, dt_out: 0.5 ms, "
             "initial: %s, node: [mass.x, mass.y], limit: 0.5 mm, outputs: [coil.current]}\n",
             state);
    ck_assert_int_eq(rd_test_run_netlist(src_path, tmpdir, "tr", NULL, an), 0);
    char *js = rd_test_read_out(tmpdir, "tr", "summary.json");
    double peak = strtod(rd_test_json_at(js, "peak_amplitude"), NULL);
    double tpk = strtod(rd_test_json_at(js, "peak_time"), NULL);
    double above = strtod(rd_test_json_at(js, "time_above_limit"), NULL);
    double fs = strtod(rd_test_json_at(js, "support_force_max_spr"), NULL);
    double fd = strtod(rd_test_json_at(js, "support_force_max_dmp"), NULL);
    double imax = strtod(rd_test_json_at(js, "current_max_mrd"), NULL);
    double irms = strtod(rd_test_json_at(js, "current_rms_mrd"), NULL);
    double E = strtod(rd_test_json_at(js, "coil_energy_coil"), NULL);
    double T = 0.5, Tp = T - 0.1, tau = 0.05, I = 2.0;
    double S = I * I * (Tp - 2 * tau * (1 - exp(-Tp / tau)) + 0.5 * tau * (1 - exp(-2 * Tp / tau)));
    fprintf(stderr,
            "transient metrics: peak %.9g m at %g s, above %.9g s (ln2/s %.9g), spring %.9g N "
            "(%.9g), damper %.9g N (%.9g), i_max %.9g A (%.9g), i_rms %.9g A (%.9g), E %.9g J "
            "(%.9g)\n",
            peak, tpk, above, log(2) / s, fs, 400 * R, fd, 4 * 20 * R, imax,
            I * (1 - exp(-Tp / tau)), irms, sqrt(S / T), E, 6 * S);
    ck_assert_double_le(fabs(peak - R), 1e-12 * R);
    ck_assert_double_eq(tpk, 0.0);
    ck_assert_double_le(fabs(above - log(2) / s), 1e-5);
    ck_assert_double_le(fabs(fs - 400 * R), 1e-12 * fs);
    ck_assert_double_le(fabs(fd - 4 * 20 * R), 1e-12 * fd);
    ck_assert_double_le(fabs(imax - I * (1 - exp(-Tp / tau))), ALLOW * I);
    ck_assert_double_le(fabs(irms - sqrt(S / T)), 5e-5 * irms);
    ck_assert_double_le(fabs(E - 6 * S), 5e-5 * E);
    free(js);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("events");
    TCase *tc = tcase_create("core");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, test_onoff_triangle);
    tcase_add_test(tc, test_onoff_hysteresis);
    tcase_add_test(tc, test_onoff_needs_hysteresis);
    tcase_add_test(tc, test_step_lag);
    tcase_add_test(tc, test_transient_metrics);
    tcase_set_timeout(tc, 60);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return rd_test_run(suite(), CK_NOFORK) ? EXIT_FAILURE : EXIT_SUCCESS;
}
