/* test_solver_auto.c - settings chosen from the model for the `solver:` keys a
 * netlist leaves out (model/solver_auto.h, docs/solver-defaults.md):
 *  - the paper rotor with no solver keys against the example's tuned settings;
 *  - a written key wins over the automatic choice;
 *  - a small rotor's amplitude with the defaults against the closed form, at
 *    mm-scale and um-scale amplitudes (the tolerances scale with the model).
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileio.h"
#include "base/rd_math.h"
#include "base/rd_status.h"
#include "model/model.h"
#include "model/rotor_sim.h"
#include "model/solver_auto.h"
#include "support/rd_test.h"

#define DATA RD_SOURCE_DIR "/tests/data/"
#define TMP RD_BINARY_DIR "/tests/solver_auto_tmp"

/* Peak disc radius over the last `record` of nrev revolutions from rest at w
 * (64 samples a revolution), the steps, and the choices of the run. */
typedef struct probe {
    size_t ix, iy;
    double t_from, peak;
    double w, ax, bx, n; /* first-harmonic fit of x over the record */
} probe;

static int on_out(void *user, const rd_ctx *c, const double *y, const double *yp)
{
    (void)yp;
    probe *p = user;
    if (c->t < p->t_from)
        return 0;
    p->peak = fmax(p->peak, hypot(y[2 * p->ix], y[2 * p->iy]));
    p->ax += y[2 * p->ix] * cos(p->w * c->t);
    p->bx += y[2 * p->ix] * sin(p->w * c->t);
    p->n += 1;
    return 0;
}

typedef struct run_out {
    double peak, harmonic; /* peak radius; |first harmonic of x| over the record [m] */
    rd_sim_stats st;
    rd_solver_auto sa;
} run_out;

static run_out run(rd_model *m, double w, double nrev, double record)
{
    int disc = rd_model_find_block(m, "disc");
    ck_assert_int_ge(disc, 0);
    const double T = 2 * M_PI / w;
    /* the samples at t_from + T/64 ... t_end: whole periods for the fit */
    probe p = {.ix = rd_model_port_dof(m, disc, 0, 0),
               .iy = rd_model_port_dof(m, disc, 0, 1),
               .t_from = (nrev - record) * T + 0.5 * T / 64,
               .w = w};
    rd_speed sp = {.w0 = w};
    rd_rotor_sim *s = NULL;
    int rc = rd_rotor_sim_create(&s, m, &sp, 0.0, RD_INIT_REST, NULL, NULL, false);
    if (rc == RD_OK)
        rc = rd_rotor_sim_run(s, nrev * T, T / 64, false, on_out, NULL, &p);
    if (rc != RD_OK)
        fprintf(stderr, "run failed: %s\n", s ? rd_rotor_sim_errmsg(s) : rd_strerror(rc));
    ck_assert_int_eq(rc, RD_OK);
    run_out r = {.peak = p.peak, .harmonic = 2 * hypot(p.ax, p.bx) / p.n};
    rd_rotor_sim_stats(s, &r.st);
    r.sa = *rd_rotor_sim_auto(s);
    rd_rotor_sim_free(&s);
    return r;
}

/* The paper rotor with its solver block deleted, against the example's tuned
 * settings (rtol 1e-4, its atols, max_order 2) in the same process. Before the
 * automatic choice the default BDF order 5 was held at ~2 us steps by the
 * undamped high shaft modes (~5000 steps a revolution; 200 revolutions used up
 * solver.max_steps = 1e6): the steps-per-revolution bound below fails for a run
 * of any length, so 60 revolutions (40 settling, 20 recorded) show the failure
 * mode at ctest cost. Both runs integrate the same initial-value problem, so
 * their peaks compare at the same time, transient remnant included; the bound
 * is the 0.5 % (bench/bench_solver_auto measures ~5e-5). */
static void paper_case(const char *current, double w)
{
    rd_override ov = {"I", current};
    rd_model *tuned = rd_test_model(RD_SOURCE_DIR "/examples/paper/rotor_mrd.yaml", &ov, 1);
    rd_model *aut = rd_test_model(DATA "paper_rotor_defaults.yaml", &ov, 1);
    run_out a = run(tuned, w, 60, 20), b = run(aut, w, 60, 20);
    double spr_a = (double)a.st.steps / 60, spr_b = (double)b.st.steps / 60;
    fprintf(stderr,
            "paper D %.3g %s %g rad/s: tuned %.9e m (%.0f steps/rev), auto %.9e m (%.0f steps/rev, "
            "order %d: %s)\n",
            b.sa.amplification, current, w, a.peak, spr_a, b.peak, spr_b, b.sa.opts.max_order,
            b.sa.order_reason);
    ck_assert_uint_eq(b.sa.chosen & RD_SOLVER_GIVEN_MAX_ORDER, RD_SOLVER_GIVEN_MAX_ORDER);
    ck_assert_int_eq(b.sa.opts.max_order, 2);
    ck_assert_double_le(spr_b, 2 * spr_a);
    ck_assert_double_eq_tol(b.peak / a.peak, 1.0, 5e-3);
    rd_model_free(&tuned);
    rd_model_free(&aut);
}

START_TEST(test_paper_defaults_03A)
{
    paper_case("0.3 A", 500);
}
END_TEST

START_TEST(test_paper_defaults_0A)
{
    paper_case("0 A", 490);
}
END_TEST

static rd_model *jeff_with_solver(const char *name, const char *solver)
{
    char *base = rd_file_read(DATA "jeffcott_defaults.yaml", NULL);
    ck_assert_ptr_nonnull(base);
    size_t len = strlen(base) + strlen(solver) + 1;
    char *text = malloc(len);
    snprintf(text, len, "%s%s", base, solver);
    const char *path = rd_test_write(TMP, name, text);
    free(base);
    free(text);
    return rd_test_model(path, NULL, 0);
}

/* A written key wins; the keys not written are still chosen (the atols from the written
 * rtol). The disc on springs has no mode far above the speed: order 5 is chosen. */
START_TEST(test_given_wins)
{
    rd_model *m = jeff_with_solver("none.yaml", "");
    rd_solver_auto a;
    rd_solver_auto_choose(m, 300, &a);
    ck_assert_int_eq(a.opts.max_order, 5);
    ck_assert_double_eq_tol(a.opts.rtol, 1e-4 / fmax(1.0, a.amplification / 2), 1e-15);
    ck_assert_uint_eq(a.opts.given, 0);
    rd_model_free(&m);

    m = jeff_with_solver("given.yaml",
                         "solver: {rtol: 1e-6, max_order: 3, atol: {velocity: 1e-3 m/s}}\n");
    rd_solver_auto_choose(m, 300, &a);
    ck_assert_int_eq(a.opts.max_order, 3);
    ck_assert_double_eq(a.opts.rtol, 1e-6);
    ck_assert_double_eq(a.opts.atol_vel, 1e-3);
    ck_assert_uint_eq(
        a.chosen & (RD_SOLVER_GIVEN_MAX_ORDER | RD_SOLVER_GIVEN_RTOL | RD_SOLVER_GIVEN_ATOL_VEL),
        0);
    /* displacement atol chosen from the written rtol: rtol x L / 10 */
    ck_assert(a.chosen & RD_SOLVER_GIVEN_ATOL_DISP);
    ck_assert_double_eq_tol(a.opts.atol_disp, 1e-6 * 0.1 * a.length, 1e-12 * a.opts.atol_disp);
    rd_model_free(&m);

    /* the paper rotor with max_order written: kept although its fast modes would give 2 */
    m = rd_test_model(RD_SOURCE_DIR "/examples/paper/rotor_mrd.yaml", NULL, 0);
    m->nl->solver.max_order = 5; /* as if written `max_order: 5` */
    rd_solver_auto_choose(m, 500, &a);
    ck_assert_int_eq(a.opts.max_order, 5);
    ck_assert_str_eq(a.order_reason, "given");
    m->nl->solver.given &= ~RD_SOLVER_GIVEN_MAX_ORDER; /* as if not written */
    rd_solver_auto_choose(m, 500, &a);
    ck_assert_int_eq(a.opts.max_order, 2);
    rd_model_free(&m);
}
END_TEST

/* The disc on springs with the defaults, at e = 0.1 mm (|X| ~ 0.72 mm) and e = 0.1 um
 * (~0.72 um), near resonance (r = 0.95, zeta = 0.04: amplification D = 7.2), and lightly
 * damped (zeta = 0.005, c = 31.6 N s/m: D = 9.5 at r = 0.95... and 100 at resonance, r = 1).
 * The model is linear, so with tolerances scaled from the model the mm and um runs are the
 * same problem in other units: their relative amplitudes agree to roundoff (the schema's
 * absolute 1e-9 m would control the um case 1000x more loosely than the mm case). Against
 * the closed form: settle remnant e^(-zeta w_n t) < 1e-8, and the integration error, which
 * measures up to ~4.2 rtol x D at the resonance (docs/solver-defaults.md): bound
 * 6 rtol max(1, D), and 1e-3 overall
 * ("well under 0.5 %"). */
static double small_case(const char *ecc, double e, double c, double w, double nrev)
{
    const double m = 10, k = 1e6;
    char cs[32];
    snprintf(cs, sizeof cs, "%g N*s/m", c);
    rd_override ov[3] = {{"ecc", ecc}, {"damper.cxx", cs}, {"damper.cyy", cs}};
    rd_model *md = rd_test_model(DATA "jeffcott_defaults.yaml", ov, 3);
    run_out r = run(md, w, nrev, 4);
    double exact = m * e * w * w / hypot(k - m * w * w, c * w);
    double err = r.harmonic / exact - 1, tol = 6 * r.sa.opts.rtol * fmax(1.0, r.sa.amplification);
    fprintf(stderr,
            "small rotor e = %s, c = %s, %g rad/s: |X| %.9e m, closed %.9e m, error %.2e "
            "(D %.3g, order %d, rtol %.3g, atol %.3g m, %.0f steps/rev; tolerance %.2e)\n",
            ecc, cs, w, r.harmonic, exact, err, r.sa.amplification, r.sa.opts.max_order,
            r.sa.opts.rtol, r.sa.opts.atol_disp, r.st.steps / nrev, tol);
    ck_assert_double_le(fabs(err), tol);
    ck_assert_double_le(fabs(err), 1e-3);
    rd_model_free(&md);
    return r.harmonic / exact;
}

START_TEST(test_small_rotor_scales)
{
    double mm = small_case("0.1 mm", 1e-4, 253, 300, 120);
    double um = small_case("0.1 um", 1e-7, 253, 300, 120);
    ck_assert_double_eq_tol(um, mm, 1e-8);
}
END_TEST

START_TEST(test_small_rotor_light)
{
    small_case("0.1 mm", 1e-4, 31.6, 300, 900);
    small_case("0.1 mm", 1e-4, 31.6, 316.2, 1000);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("solver_auto");
    TCase *tc = tcase_create("solver_auto");
    tcase_add_test(tc, test_given_wins);
    tcase_add_test(tc, test_small_rotor_scales);
    tcase_add_test(tc, test_small_rotor_light);
    tcase_add_test(tc, test_paper_defaults_03A);
    tcase_add_test(tc, test_paper_defaults_0A);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return rd_test_run(suite(), CK_FORK_GETENV) ? EXIT_FAILURE : EXIT_SUCCESS;
}
