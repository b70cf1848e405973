/* test_fit.c - the MR-fluid fitter (solvers/fit.h, engine/cli/cmd_fit.c). */
#define _POSIX_C_SOURCE 200809L

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli_out.h"
#include "fitting/fit_app.h"
#include "fitting/fit_spec.h"
#include "solvers/fit.h"
#include "base/rd_status.h"
#include "base/fileio.h"
#include "support/rd_test.h"

#define NPT 60

/* Synthetic data: fields 0..300 kA/m (yield data) or 5 levels x 12 log-spaced
 * shear rates 0.01..100 1/s (flow data), from a known fluid. */
typedef struct synth {
    double H[NPT], g[NPT], tau[NPT];
    rd_fit_data d;
} synth;

static unsigned long long rng_state;
static double gauss(void) /* Box-Muller on a 64-bit LCG: reproducible noise */
{
    double u[2];
    for (int k = 0; k < 2; k++) {
        rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
        u[k] = ((double)(rng_state >> 11) + 0.5) / 9007199254740992.0;
    }
    return sqrt(-2.0 * log(u[0])) * cos(6.283185307179586 * u[1]);
}

static void make_yield(synth *s, const rd_yield_stress *y, double noise)
{
    for (int i = 0; i < NPT; i++) {
        s->H[i] = 5e3 * i;
        s->tau[i] = rd_yield_stress_eval(y, s->H[i]) + noise * gauss();
    }
    s->d = (rd_fit_data){NPT, s->H, NULL, s->tau, NULL};
}

static void make_flow(synth *s, const rd_mr_fluid *f, const double *tau_y, double noise)
{
    for (int i = 0; i < NPT; i++) {
        int l = i / 12, k = i % 12;
        s->H[i] = 34e3 * l;
        s->g[i] = 0.01 * pow(10.0, 4.0 * k / 11.0);
        double ty = tau_y ? tau_y[l] : rd_yield_stress_eval(&f->yield, s->H[i]);
        s->tau[i] = rd_fluid_shear_stress(f, ty, s->g[i]) + noise * gauss();
    }
    s->d = (rd_fit_data){NPT, s->H, s->g, s->tau, NULL};
}

static rd_yield_stress law(rd_yield_law l)
{
    rd_yield_stress y = {0};
    y.law = l;
    y.field_unit = y.stress_unit = 1000.0;
    if (l == RD_YIELD_RATIONAL)
        y = rd_yield_stress_sg_mrf2035(), y.clip = false;
    y.k = 2.0, y.n = 0.8;
    y.tau_sat = 50.0, y.h_sat = 120.0;
    return y;
}

static void fit_ok(rd_fit_problem *p, rd_fit_result *r)
{
    ck_assert_int_eq(rd_fit_start_values(p), RD_OK);
    int rc = rd_fit_run(p, r);
    ck_assert_msg(rc == RD_OK, "fit failed: %s", rd_fit_errmsg(p));
}

static double param(rd_fit_problem *p, const char *name)
{
    rd_fit_param *q = rd_fit_param_find(p, name);
    ck_assert_ptr_nonnull(q);
    return q->value;
}

/* Exact data: the fit must return the generating values. LM with
 * Ceres' tolerances (function 1e-6, gradient 1e-10) ends where the residual
 * is round-off-small; 1e-8 relative is far above the double round-off of
 * the model (~1e-15) yet tight enough to catch any model/Jacobian error. */
static void check_exact_yield(rd_yield_law l)
{
    rd_yield_stress y = law(l);
    synth s;
    make_yield(&s, &y, 0.0);
    rd_fit_problem p;
    rd_fit_result r;
    ck_assert_int_eq(rd_fit_init(&p, RD_FIT_YIELD, l, RD_CONST_BILINEAR, &s.d), RD_OK);
    fit_ok(&p, &r);
    const char *const *names = rd_yield_param_names(l);
    for (size_t k = 0; names[k]; k++) {
        double want = *rd_yield_param_ptr(&y, names[k]), got = param(&p, names[k]);
        ck_assert_msg(fabs(got - want) <= 1e-8 * fabs(want), "%s: %.15g vs %.15g", names[k], got,
                      want);
    }
    ck_assert(r.converged);
    ck_assert_double_le(r.rms, 1e-8 * 5e4);
    rd_fit_result_free(&r);
    rd_fit_free(&p);
}

START_TEST(exact_rational)
{
    check_exact_yield(RD_YIELD_RATIONAL);
}
END_TEST
START_TEST(exact_power)
{
    check_exact_yield(RD_YIELD_POWER);
}
END_TEST
START_TEST(exact_saturating)
{
    check_exact_yield(RD_YIELD_SATURATING);
}
END_TEST

static rd_mr_fluid flow_fluid(rd_constitutive c)
{
    rd_mr_fluid f = {0};
    f.law = c;
    f.viscosity = 0.25;
    f.core_ratio = c == RD_CONST_BINGHAM ? RD_BINGHAM_RATIO : 800.0;
    f.yield = law(RD_YIELD_SATURATING);
    f.yield.tau_sat = 0.012, f.yield.h_sat = 60.0; /* a weak lab fluid: ~10 Pa */
    return f;
}

static void check_flow(rd_fit_kind kind, rd_constitutive c)
{
    rd_mr_fluid f = flow_fluid(c);
    double ty[5] = {0.5, 4.0, 8.0, 10.0, 11.0};
    synth s;
    make_flow(&s, &f, kind == RD_FIT_LEVELS ? ty : NULL, 0.0);
    rd_fit_problem p;
    rd_fit_result r;
    ck_assert_int_eq(rd_fit_init(&p, kind, RD_YIELD_SATURATING, c, &s.d), RD_OK);
    ck_assert_uint_eq(p.nlevels, 5);
    fit_ok(&p, &r);
    /* same tolerance argument as check_exact_yield */
    ck_assert_double_le(fabs(param(&p, "viscosity") - 0.25), 1e-8 * 0.25);
    if (c == RD_CONST_BILINEAR)
        ck_assert_double_le(fabs(param(&p, "core_viscosity_ratio") - 800), 1e-8 * 800);
    for (int l = 0; kind == RD_FIT_LEVELS && l < 5; l++) {
        char nm[16];
        snprintf(nm, sizeof nm, "tau_y_%d", l + 1);
        ck_assert_double_le(fabs(param(&p, nm) - ty[l]), 1e-8 * ty[l]);
    }
    if (kind == RD_FIT_JOINT) {
        ck_assert_double_le(fabs(param(&p, "tau_sat") - 0.012), 1e-8 * 0.012);
        ck_assert_double_le(fabs(param(&p, "h_sat") - 60.0), 1e-8 * 60.0);
    }
    ck_assert(r.converged);
    rd_fit_result_free(&r);
    rd_fit_free(&p);
}

START_TEST(exact_levels_bilinear)
{
    check_flow(RD_FIT_LEVELS, RD_CONST_BILINEAR);
}
END_TEST
START_TEST(exact_levels_bingham)
{
    check_flow(RD_FIT_LEVELS, RD_CONST_BINGHAM);
}
END_TEST
START_TEST(exact_joint_bilinear)
{
    check_flow(RD_FIT_JOINT, RD_CONST_BILINEAR);
}
END_TEST

/* Seeded Gaussian noise (sigma = 1 kPa on ~50 kPa): the true values must lie
 * within 3 reported standard errors (a 3-sigma band fails with probability
 * 0.3 % per parameter for a correct error estimate; the seed is fixed). */
START_TEST(noisy_saturating)
{
    rng_state = 12345;
    rd_yield_stress y = law(RD_YIELD_SATURATING);
    synth s;
    make_yield(&s, &y, 1000.0);
    rd_fit_problem p;
    rd_fit_result r;
    ck_assert_int_eq(rd_fit_init(&p, RD_FIT_YIELD, RD_YIELD_SATURATING, 0, &s.d), RD_OK);
    fit_ok(&p, &r);
    rd_fit_param *ts = rd_fit_param_find(&p, "tau_sat"), *hs = rd_fit_param_find(&p, "h_sat");
    ck_assert(isfinite(ts->stderr_) && ts->stderr_ > 0);
    ck_assert_double_le(fabs(ts->value - 50.0), 3 * ts->stderr_);
    ck_assert_double_le(fabs(hs->value - 120.0), 3 * hs->stderr_);
    /* RMS of the residuals estimates sigma (1000 Pa) within its sampling
     * spread for 60 points (~10 %) */
    ck_assert_double_le(fabs(r.rms - 1000.0), 200.0);
    rd_fit_result_free(&r);
    rd_fit_free(&p);
}
END_TEST

START_TEST(noisy_joint_power)
{
    rng_state = 777;
    rd_mr_fluid f = flow_fluid(RD_CONST_BILINEAR);
    f.yield = law(RD_YIELD_POWER);
    f.yield.k = 0.002, f.yield.n = 0.5;
    synth s;
    make_flow(&s, &f, NULL, 0.2);
    rd_fit_problem p;
    rd_fit_result r;
    ck_assert_int_eq(rd_fit_init(&p, RD_FIT_JOINT, RD_YIELD_POWER, RD_CONST_BILINEAR, &s.d), RD_OK);
    fit_ok(&p, &r);
    const char *nm[] = {"k", "n", "viscosity"};
    double want[] = {0.002, 0.5, 0.25};
    for (int k = 0; k < 3; k++) {
        rd_fit_param *q = rd_fit_param_find(&p, nm[k]);
        ck_assert_msg(fabs(q->value - want[k]) <= 3 * q->stderr_, "%s = %g +- %g, true %g", nm[k],
                      q->value, q->stderr_, want[k]);
    }
    rd_fit_result_free(&r);
    rd_fit_free(&p);
}
END_TEST

/* Bounds by the tanh reparametrisation hold exactly; the true h_sat (120)
 * lies above the upper bound, so the fit ends on it. */
START_TEST(bounds_respected)
{
    rd_yield_stress y = law(RD_YIELD_SATURATING);
    synth s;
    make_yield(&s, &y, 0.0);
    rd_fit_problem p;
    rd_fit_result r;
    ck_assert_int_eq(rd_fit_init(&p, RD_FIT_YIELD, RD_YIELD_SATURATING, 0, &s.d), RD_OK);
    rd_fit_param *hs = rd_fit_param_find(&p, "h_sat");
    hs->bounded = true, hs->lo = 60.0, hs->hi = 100.0;
    rd_fit_param *ts = rd_fit_param_find(&p, "tau_sat");
    ts->bounded = true, ts->lo = 10.0, ts->hi = 45.0;
    fit_ok(&p, &r);
    ck_assert(hs->value >= 60.0 && hs->value <= 100.0);
    ck_assert(ts->value >= 10.0 && ts->value <= 45.0);
    ck_assert_double_gt(hs->value, 99.0); /* pushed against the bound */
    rd_fit_result_free(&r);
    rd_fit_free(&p);
}
END_TEST

/* Fixed parameters keep their value; the others are recovered. */
START_TEST(fixed_parameter)
{
    rd_yield_stress y = law(RD_YIELD_POWER);
    synth s;
    make_yield(&s, &y, 0.0);
    rd_fit_problem p;
    rd_fit_result r;
    ck_assert_int_eq(rd_fit_init(&p, RD_FIT_YIELD, RD_YIELD_POWER, 0, &s.d), RD_OK);
    rd_fit_param *n = rd_fit_param_find(&p, "n");
    n->value = 0.8, n->given = true, n->fixed = true;
    fit_ok(&p, &r);
    ck_assert_double_eq(n->value, 0.8);
    ck_assert_double_le(fabs(param(&p, "k") - 2.0), 1e-8 * 2.0);
    rd_fit_result_free(&r);
    rd_fit_free(&p);
}
END_TEST

/* Analytic Jacobian against central differences at a point away from the
 * solution. Step h = 1e-6 (1 + |u|): truncation O(h^2) ~ 1e-12 and round-off
 * eps/h ~ 1e-10 of the residual scale, so 1e-6 of the largest entry is
 * a safe bound that still catches a wrong chain-rule factor. */
static void check_jacobian(rd_fit_problem *p)
{
    ck_assert_int_eq(rd_fit_prepare(p), RD_OK);
    size_t m = p->data.m, n = p->nfree;
    double u[RD_FIT_MAX_PARAMS], *J = malloc(m * n * sizeof *J), *rp = malloc(m * sizeof *rp),
                                 *rm = malloc(m * sizeof *rm), *r0 = malloc(m * sizeof *r0);
    rd_fit_to_internal(p, u);
    for (size_t k = 0; k < n; k++)
        u[k] += 0.05; /* off the start point, so no parameter sits at a special value */
    ck_assert_int_eq(rd_fit_residuals(p, u, r0, J), RD_OK);
    double jmax = 0;
    for (size_t i = 0; i < m * n; i++)
        jmax = fmax(jmax, fabs(J[i]));
    for (size_t k = 0; k < n; k++) {
        double h = 1e-6 * (1 + fabs(u[k])), uk = u[k];
        u[k] = uk + h;
        ck_assert_int_eq(rd_fit_residuals(p, u, rp, NULL), RD_OK);
        u[k] = uk - h;
        ck_assert_int_eq(rd_fit_residuals(p, u, rm, NULL), RD_OK);
        u[k] = uk;
        for (size_t i = 0; i < m; i++) {
            double fd = (rp[i] - rm[i]) / (2 * h);
            ck_assert_msg(fabs(fd - J[i * n + k]) <= 1e-6 * jmax, "%s point %zu: %g vs %g",
                          p->p[p->free_idx[k]].name, i, J[i * n + k], fd);
        }
    }
    free(J);
    free(rp);
    free(rm);
    free(r0);
}

START_TEST(jacobian_fd)
{
    synth s;
    rd_fit_problem p;
    rd_yield_law laws[] = {RD_YIELD_RATIONAL, RD_YIELD_POWER, RD_YIELD_SATURATING};
    for (int k = 0; k < 3; k++) {
        rd_yield_stress y = law(laws[k]);
        make_yield(&s, &y, 0.0);
        rd_fit_init(&p, RD_FIT_YIELD, laws[k], 0, &s.d);
        ck_assert_int_eq(rd_fit_start_values(&p), RD_OK);
        check_jacobian(&p);
        rd_fit_free(&p);
    }
    rd_mr_fluid f = flow_fluid(RD_CONST_BILINEAR);
    make_flow(&s, &f, NULL, 0.0);
    rd_fit_kind kinds[] = {RD_FIT_LEVELS, RD_FIT_JOINT};
    for (int k = 0; k < 2; k++) {
        rd_fit_init(&p, kinds[k], RD_YIELD_SATURATING, RD_CONST_BILINEAR, &s.d);
        ck_assert_int_eq(rd_fit_start_values(&p), RD_OK);
        rd_fit_param *b = rd_fit_param_find(&p, "viscosity"); /* through the tanh map too */
        b->bounded = true, b->lo = 0.01, b->hi = 10.0;
        check_jacobian(&p);
        rd_fit_free(&p);
    }
}
END_TEST

/* Ceres prints its table and report to stdout: nothing of it may reach our
 * stdout, all of it must be in the fit log; and a second fit in the same
 * process works (ceres_init is never called). */
START_TEST(capture_and_second_fit)
{
    fflush(stdout);
    FILE *cap = tmpfile();
    ck_assert_ptr_nonnull(cap);
    int saved = dup(1);
    dup2(fileno(cap), 1);
    rd_yield_stress y = law(RD_YIELD_SATURATING);
    synth s;
    make_yield(&s, &y, 0.0);
    for (int run = 0; run < 2; run++) {
        rd_fit_problem p;
        rd_fit_result r;
        rd_fit_init(&p, RD_FIT_YIELD, RD_YIELD_SATURATING, 0, &s.d);
        fit_ok(&p, &r);
        ck_assert_ptr_nonnull(strstr(r.log, "Termination:"));
        ck_assert_ptr_nonnull(strstr(r.log, "Solver Summary"));
        ck_assert_str_eq(r.termination, "CONVERGENCE");
        ck_assert_int_gt(r.iterations, 0);
        rd_fit_result_free(&r);
        rd_fit_free(&p);
    }
    fflush(stdout);
    dup2(saved, 1);
    close(saved);
    ck_assert_int_eq(fseek(cap, 0, SEEK_END), 0);
    ck_assert_int_eq(ftell(cap), 0);
    fclose(cap);
}
END_TEST

START_TEST(report_parse)
{
    const char *log = "iter cost\n 0 1.0\nSolver Summary (v 2.1.0)\nInitial      1.0e+02\n"
                      "Final        2.5e-01\nMinimizer iterations        101\n"
                      "Termination:  NO_CONVERGENCE (Maximum number of iterations reached. "
                      "Number of iterations: 100.)\n";
    rd_ceres_report rep;
    ck_assert_int_eq(rd_ceres_report_parse(log, &rep), RD_OK);
    ck_assert_str_eq(rep.termination, "NO_CONVERGENCE");
    ck_assert_int_eq(rep.iterations, 101);
    ck_assert_double_eq(rep.initial_cost, 100.0);
    ck_assert_double_eq(rep.final_cost, 0.25);
    ck_assert_ptr_nonnull(strstr(rep.reason, "Maximum number"));
    ck_assert_int_eq(rd_ceres_report_parse("no report", &rep), RD_EINVAL);
}
END_TEST

/* Six rational coefficients on five field levels: one exact null direction,
 * reported as unidentifiable instead of a meaningless standard error. */
START_TEST(unidentifiable_rational)
{
    rd_mr_fluid f = flow_fluid(RD_CONST_BILINEAR);
    synth s;
    make_flow(&s, &f, NULL, 0.0);
    rd_fit_problem p;
    rd_fit_result r;
    ck_assert_int_eq(rd_fit_init(&p, RD_FIT_JOINT, RD_YIELD_RATIONAL, RD_CONST_BILINEAR, &s.d),
                     RD_OK);
    fit_ok(&p, &r);
    ck_assert_int_lt(r.rank, (int)p.nfree);
    int n = 0;
    for (size_t j = 0; j < p.np; j++)
        n += p.p[j].unidentifiable;
    ck_assert_int_gt(n, 0);
    ck_assert(!rd_fit_param_find(&p, "viscosity")->unidentifiable);
    rd_fit_result_free(&r);
    rd_fit_free(&p);
}
END_TEST

/* --- spec and data errors --- */

static char tmpdir[256];

/* Load spec text against data text; expect failure with msg in the diagnostics. */
static void expect_error(const char *spec, const char *csv, const char *msg)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/rd_test_fit_XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(tmpdir));
    rd_test_write(tmpdir, "d.csv", csv);
    char path[512];
    snprintf(path, sizeof path, "%s", rd_test_write(tmpdir, "s.yaml", spec));
    rd_diag d;
    rd_diag_init(&d);
    rd_fit_spec s;
    rd_fit_problem p;
    int rc = rd_fit_spec_load(path, &s, &p, &d);
    ck_assert_int_ne(rc, RD_OK);
    ck_assert_msg(rd_test_diag_has(&d, msg), "expected an error containing '%s'", msg);
    rd_fit_spec_free(&s);
    rd_diag_free(&d);
    rd_test_rm_rf(tmpdir);
}

#define YSPEC(cols, units, model)                                                                  \
    "fit: 1\ndata: {file: d.csv, columns: " cols ", units: " units "}\nmodel: " model "\n"
static const char *ycsv = "# source: test\nH,tau\n0,0\n100,10\n200,18\n300,24\n";

START_TEST(bad_missing_column)
{
    expect_error(YSPEC("{field: H, yield_stress: tauy}", "{field: kA/m}",
                       "{yield_stress: power, constitutive: none}"),
                 ycsv, "column 'tauy' not found");
}
END_TEST

START_TEST(bad_nan_cell)
{
    expect_error(YSPEC("{field: H, yield_stress: tau}", "{field: kA/m}",
                       "{yield_stress: power, constitutive: none}"),
                 "H,tau\n0,0\n100,nan\n200,18\n", "expected a finite number");
}
END_TEST

START_TEST(bad_shear_rate)
{
    expect_error(YSPEC("{field: H, shear_rate: g, shear_stress: t}", "{field: kA/m}",
                       "{constitutive: bingham}"),
                 "H,g,t\n0,1,2\n0,0,1\n0,2,3\n", "shear_rate must be > 0");
}
END_TEST

START_TEST(bad_too_few_points)
{
    expect_error(YSPEC("{field: H, yield_stress: tau}", "{field: kA/m}",
                       "{yield_stress: rational, constitutive: none}"),
                 ycsv, "fewer points than parameters");
}
END_TEST

START_TEST(bad_units)
{
    expect_error(YSPEC("{field: H, yield_stress: tau}", "{field: kPa}",
                       "{yield_stress: power, constitutive: none}"),
                 ycsv, "is not a unit of");
}
END_TEST

START_TEST(bad_unknown_key)
{
    expect_error("fit: 1\ndata: {file: d.csv, columns: {field: H, yield_stress: tau}}\n"
                 "model: {yield_stress: power, constitutive: none}\nbonds: {k: [1, 2]}\n",
                 ycsv, "did you mean 'bounds'");
}
END_TEST

START_TEST(bad_param_name)
{
    expect_error("fit: 1\ndata: {file: d.csv, columns: {field: H, yield_stress: tau}}\n"
                 "model: {yield_stress: saturating, constitutive: none}\n"
                 "initial: {tau_sta: 20}\n",
                 ycsv, "did you mean 'tau_sat'");
}
END_TEST

START_TEST(bad_flux_without_bh)
{
    expect_error(YSPEC("{flux_density: H, yield_stress: tau}", "{flux_density: T}",
                       "{yield_stress: power, constitutive: none}"),
                 ycsv, "bh_curve");
}
END_TEST

/* A flux density outside the B-H curve is located at its data row
 * (file:line; issue 19 item 5: it had no line): rows 3..6 of d.csv hold
 * 0, 0.1, 0.2 and 0.9 T, the curve ends at 0.5 T. */
START_TEST(bad_flux_outside_bh)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/rd_test_fit_XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(tmpdir));
    rd_test_write(tmpdir, "d.csv", "# source: test\nB,tau\n0,0\n0.1,10\n0.2,18\n0.9,24\n");
    rd_test_write(tmpdir, "bh.csv", "H,B\n0,0\n100,0.3\n300,0.5\n");
    char path[512];
    snprintf(path, sizeof path, "%s",
             rd_test_write(tmpdir, "s.yaml",
                           "fit: 1\ndata: {file: d.csv, columns: {flux_density: B, yield_stress: "
                           "tau}, units: {flux_density: T}}\n"
                           "bh_curve: {file: bh.csv, columns: {field: H, flux_density: B}, "
                           "units: {field: kA/m, flux_density: T}}\n"
                           "model: {yield_stress: power, constitutive: none}\n"));
    rd_diag d;
    rd_diag_init(&d);
    rd_fit_spec s;
    rd_fit_problem p;
    ck_assert_int_ne(rd_fit_spec_load(path, &s, &p, &d), RD_OK);
    ck_assert(rd_test_diag_has(&d, "flux density 0.9 T lies outside the B-H curve [0, 0.5] T"));
    bool located = false;
    for (size_t i = 0; i < d.n; i++)
        located |= strstr(d.items[i].msg, "outside the B-H curve") && d.items[i].line == 6 &&
                   strstr(d.items[i].file, "d.csv");
    ck_assert_msg(located, "the error is not at d.csv:6");
    rd_fit_spec_free(&s);
    rd_diag_free(&d);
    rd_test_rm_rf(tmpdir);
}
END_TEST

/* --- the shipped examples --- */

static double json_number(const char *text, const char *key)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(text, pat);
    ck_assert_ptr_nonnull(p);
    return strtod(p + strlen(pat), NULL);
}

/* Run an example through the fit application (fitting/fit_app.h, as `rotordyn
 * fit` does); R^2 thresholds are below the values measured at writing
 * (rational 0.99996, saturating 0.988, flow curves 0.93-0.95) by a margin
 * that allows other BLAS round-off but not a different minimum. */
static void run_example(const char *name, double r2_min)
{
    char spec[512], out[256], sum[512];
    snprintf(spec, sizeof spec, "%s/examples/fit/%s.yaml", RD_SOURCE_DIR, name);
    snprintf(out, sizeof out, "%s/test_fit_out/%s", RD_BINARY_DIR, name);
    rd_fit_app_opts o = {.spec_path = spec, .outdir = out, .sink = rd_cli_sink()};
    rd_fit_app fit;
    ck_assert_int_eq(rd_fit_app_run(&o, &fit), RD_OK);
    ck_assert(fit.fitted && fit.res.converged);
    rd_fit_app_free(&fit);
    snprintf(sum, sizeof sum, "%s/fit_summary.json", out);
    char *text = rd_file_read(sum, NULL);
    ck_assert_ptr_nonnull(text);
    ck_assert_ptr_nonnull(strstr(text, "\"termination\": \"CONVERGENCE\""));
    ck_assert_double_ge(json_number(text, "r2"), r2_min);
    free(text);
}

START_TEST(example_mrx336ag_rational)
{
    run_example("mrx336ag_rational", 0.9999);
}
END_TEST
START_TEST(example_mrx336ag_saturating)
{
    run_example("mrx336ag_saturating", 0.98);
}
END_TEST
START_TEST(example_saberi_bilinear)
{
    run_example("saberi_sam31_bilinear", 0.94);
}
END_TEST
START_TEST(example_saberi_bingham)
{
    run_example("saberi_sam31_bingham", 0.93);
}
END_TEST
START_TEST(example_saberi_joint)
{
    run_example("saberi_sam31_joint", 0.93);
}
END_TEST
START_TEST(example_saberi_joint_power)
{
    run_example("saberi_sam31_joint_power", 0.92);
}
END_TEST

static Suite *fit_suite(void)
{
    Suite *s = suite_create("fit");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, exact_rational);
    tcase_add_test(tc, exact_power);
    tcase_add_test(tc, exact_saturating);
    tcase_add_test(tc, exact_levels_bilinear);
    tcase_add_test(tc, exact_levels_bingham);
    tcase_add_test(tc, exact_joint_bilinear);
    tcase_add_test(tc, noisy_saturating);
    tcase_add_test(tc, noisy_joint_power);
    tcase_add_test(tc, bounds_respected);
    tcase_add_test(tc, fixed_parameter);
    tcase_add_test(tc, jacobian_fd);
    tcase_add_test(tc, capture_and_second_fit);
    tcase_add_test(tc, report_parse);
    tcase_add_test(tc, unidentifiable_rational);
    suite_add_tcase(s, tc);
    TCase *te = tcase_create("errors");
    tcase_set_timeout(te, 60);
    tcase_add_test(te, bad_missing_column);
    tcase_add_test(te, bad_nan_cell);
    tcase_add_test(te, bad_shear_rate);
    tcase_add_test(te, bad_too_few_points);
    tcase_add_test(te, bad_units);
    tcase_add_test(te, bad_unknown_key);
    tcase_add_test(te, bad_param_name);
    tcase_add_test(te, bad_flux_without_bh);
    tcase_add_test(te, bad_flux_outside_bh);
    suite_add_tcase(s, te);
    TCase *tx = tcase_create("examples");
    tcase_set_timeout(tx, 60);
    tcase_add_test(tx, example_mrx336ag_rational);
    tcase_add_test(tx, example_mrx336ag_saturating);
    tcase_add_test(tx, example_saberi_bilinear);
    tcase_add_test(tx, example_saberi_bingham);
    tcase_add_test(tx, example_saberi_joint);
    tcase_add_test(tx, example_saberi_joint_power);
    suite_add_tcase(s, tx);
    return s;
}

int main(void)
{
    int failed = rd_test_run(fit_suite(), CK_FORK_GETENV);
    return failed != 0;
}
