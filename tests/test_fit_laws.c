/* test_fit_laws.c - Herschel-Bulkley and Casson fits, runaway parameters and
 * model selection (solvers/fit.h, models/mr_fluid.h, fitting/fit_app.h). */
#define _POSIX_C_SOURCE 200809L

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "base/rd_status.h"
#include "blocks/blocks.h"
#include "model/model.h"
#include "netlist/fluid_file.h"
#include "netlist/netlist.h"
#include "fitting/fit_app.h"
#include "models/mr_fluid.h"
#include "models/mrd_film.h"
#include "solvers/fit.h"
#include "support/rd_test.h"

#define NL 5
#define NR 14
#define NPT (NL * NR)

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

/* Per-level truth: yield stress, HB K and n (a weak lab fluid, ~10 Pa). */
static const double TY[NL] = {0.5, 4.0, 8.0, 10.0, 11.0};
static const double KL[NL] = {0.4, 0.8, 1.1, 1.3, 1.35};
static const double NLV[NL] = {0.8, 0.7, 0.62, 0.6, 0.58};

/* 5 levels (0..136 kA/m) x 14 log-spaced rates 0.002..200 1/s: the lowest
 * rates lie on the core line, so the core ratio is determined. */
static void make_levels(synth *s, rd_constitutive law, double eta, double alpha, double noise)
{
    for (int i = 0; i < NPT; i++) {
        int l = i / NR, k = i % NR;
        s->H[i] = 34e3 * l;
        s->g[i] = 0.002 * pow(10.0, 5.0 * k / (NR - 1.0));
        rd_flow_params q = {TY[l], KL[l], NLV[l], eta, alpha, 1.0};
        s->tau[i] = rd_flow_stress(law, &q, s->g[i], NULL) + noise * gauss();
    }
    s->d = (rd_fit_data){NPT, s->H, s->g, s->tau, NULL};
}

/* Data from a whole fluid (yield law, field laws of K and n). */
static void make_joint(synth *s, const rd_mr_fluid *f, double noise)
{
    for (int i = 0; i < NPT; i++) {
        int l = i / NR, k = i % NR;
        s->H[i] = 34e3 * l;
        s->g[i] = 0.002 * pow(10.0, 5.0 * k / (NR - 1.0));
        rd_flow_params q = rd_fluid_flow_params(f, s->H[i]);
        s->tau[i] = rd_flow_stress(f->law, &q, s->g[i], NULL) + noise * gauss();
    }
    s->d = (rd_fit_data){NPT, s->H, s->g, s->tau, NULL};
}

static rd_mr_fluid joint_fluid(rd_constitutive law)
{
    rd_mr_fluid f = {0};
    f.law = law;
    f.viscosity = 0.08;
    f.core_ratio = 60.0;
    f.shear_rate_ref = 1.0;
    f.yield.law = RD_YIELD_SATURATING;
    f.yield.field_unit = f.yield.stress_unit = 1000.0;
    f.yield.tau_sat = 0.012, f.yield.h_sat = 60.0;
    f.consistency = (rd_field_law){RD_FLAW_SATURATING, 1000.0, {0.4, 0.9, 50.0}};
    f.flow_index = (rd_field_law){RD_FLAW_CONSTANT, 1000.0, {0.6, 0, 0}};
    return f;
}

static void fit_ok(rd_fit_problem *p, rd_fit_result *r)
{
    ck_assert_int_eq(rd_fit_start_values(p), RD_OK);
    int rc = rd_fit_run(p, r);
    ck_assert_msg(rc == RD_OK, "fit failed: %s", rd_fit_errmsg(p));
}

static rd_fit_param *param(rd_fit_problem *p, const char *name)
{
    rd_fit_param *q = rd_fit_param_find(p, name);
    ck_assert_msg(q != NULL, "no parameter %s", name);
    return q;
}

static void level_name(char *nm, const char *base, int l)
{
    snprintf(nm, 16, "%s_%d", base, l + 1);
}

/* Exact data: the fit must return the generating values to 1e-8 relative
 * (the argument of test_fit's check_exact_yield: Ceres' function tolerance
 * plus the Gauss-Newton polish end at round-off-small residuals). */
static void close_to(rd_fit_problem *p, const char *name, double want, double tol)
{
    double got = param(p, name)->value;
    ck_assert_msg(fabs(got - want) <= tol * fabs(want), "%s = %.15g, true %.15g", name, got, want);
}

START_TEST(exact_levels_hb)
{
    synth s;
    make_levels(&s, RD_CONST_HB, 0.0, 60.0, 0.0);
    rd_fit_problem p;
    rd_fit_result r;
    ck_assert_int_eq(rd_fit_init(&p, RD_FIT_LEVELS, RD_YIELD_ZERO, RD_CONST_HB, &s.d), RD_OK);
    fit_ok(&p, &r);
    for (int l = 0; l < NL; l++) {
        char nm[16];
        level_name(nm, "tau_y", l);
        close_to(&p, nm, TY[l], 1e-8);
        level_name(nm, "K", l);
        close_to(&p, nm, KL[l], 1e-8);
        level_name(nm, "n", l);
        close_to(&p, nm, NLV[l], 1e-8);
    }
    close_to(&p, "core_viscosity_ratio", 60.0, 1e-8);
    ck_assert(r.converged);
    ck_assert_str_eq(r.why, "");
    rd_fit_result_free(&r);
    rd_fit_free(&p);
}
END_TEST

START_TEST(exact_levels_casson)
{
    synth s;
    make_levels(&s, RD_CONST_CASSON, 0.08, 60.0, 0.0);
    rd_fit_problem p;
    rd_fit_result r;
    ck_assert_int_eq(rd_fit_init(&p, RD_FIT_LEVELS, RD_YIELD_ZERO, RD_CONST_CASSON, &s.d), RD_OK);
    fit_ok(&p, &r);
    for (int l = 0; l < NL; l++) {
        char nm[16];
        level_name(nm, "tau_y", l);
        close_to(&p, nm, TY[l], 1e-8);
    }
    close_to(&p, "viscosity", 0.08, 1e-8);
    close_to(&p, "core_viscosity_ratio", 60.0, 1e-8);
    ck_assert(r.converged);
    rd_fit_result_free(&r);
    rd_fit_free(&p);
}
END_TEST

static void check_joint(rd_constitutive law, double noise, double band)
{
    rng_state = 4242;
    rd_mr_fluid f = joint_fluid(law);
    synth s;
    make_joint(&s, &f, noise);
    rd_fit_problem p;
    rd_fit_result r;
    ck_assert_int_eq(rd_fit_init_laws(&p, RD_FIT_JOINT, RD_YIELD_SATURATING, law,
                                      RD_FLAW_SATURATING, RD_FLAW_CONSTANT, &s.d),
                     RD_OK);
    fit_ok(&p, &r);
    const char *nm[] = {"tau_sat", "h_sat", "core_viscosity_ratio", "K0", "Ks", "Kh", "n0"};
    double want[] = {0.012, 60.0, 60.0, 0.4, 0.9, 50.0, 0.6};
    int n = law == RD_CONST_HB ? 7 : 3;
    for (int k = 0; k < n; k++) {
        rd_fit_param *q = param(&p, nm[k]);
        double tol = noise > 0 ? band * q->stderr_ : 1e-8 * fabs(want[k]);
        ck_assert_msg(fabs(q->value - want[k]) <= tol, "%s = %.12g +- %g, true %g", nm[k], q->value,
                      q->stderr_, want[k]);
    }
    if (law == RD_CONST_CASSON) {
        rd_fit_param *q = param(&p, "viscosity");
        double tol = noise > 0 ? band * q->stderr_ : 1e-8 * 0.08;
        ck_assert_double_le(fabs(q->value - 0.08), tol);
    }
    ck_assert(r.converged);
    rd_fit_result_free(&r);
    rd_fit_free(&p);
}

START_TEST(exact_joint_hb)
{
    check_joint(RD_CONST_HB, 0.0, 0.0);
}
END_TEST
START_TEST(exact_joint_casson)
{
    check_joint(RD_CONST_CASSON, 0.0, 0.0);
}
END_TEST

/* Seeded noise of 0.05 Pa on ~1-15 Pa: the true values must lie within 3
 * reported standard errors (a 3-sigma band fails with probability 0.3 % per
 * parameter for a correct error estimate; the seed is fixed). */
START_TEST(noisy_joint_hb)
{
    check_joint(RD_CONST_HB, 0.05, 3.0);
}
END_TEST
START_TEST(noisy_joint_casson)
{
    check_joint(RD_CONST_CASSON, 0.05, 3.0);
}
END_TEST

/* Analytic Jacobian against central differences (test_fit's argument: step
 * 1e-6 (1 + |u|), truncation ~1e-12, round-off ~1e-10 of the residual
 * scale, bound 1e-6 of the largest entry). Points where a bi-viscous law
 * switches branch between u - h and u + h are skipped: there the difference
 * quotient straddles a kink. */
static void check_jacobian(rd_fit_problem *p)
{
    ck_assert_int_eq(rd_fit_prepare(p), RD_OK);
    size_t m = p->data.m, n = p->nfree;
    double u[RD_FIT_MAX_PARAMS], *J = malloc(m * n * sizeof *J), *rp = malloc(m * sizeof *rp),
                                 *rm = malloc(m * sizeof *rm), *r0 = malloc(m * sizeof *r0);
    rd_fit_to_internal(p, u);
    for (size_t k = 0; k < n; k++)
        u[k] += 0.05;
    ck_assert_int_eq(rd_fit_residuals(p, u, r0, J), RD_OK);
    double jmax = 0;
    size_t checked = 0;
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
            double fd = (rp[i] - rm[i]) / (2 * h), one = (rp[i] - r0[i]) / h;
            if (fabs(one - fd) > 1e-3 * jmax) /* a kink between the two sides */
                continue;
            checked++;
            ck_assert_msg(fabs(fd - J[i * n + k]) <= 1e-6 * jmax, "%s point %zu: %g vs %g",
                          p->p[p->free_idx[k]].name, i, J[i * n + k], fd);
        }
    }
    ck_assert_uint_gt(checked, 9 * m * n / 10);
    free(J);
    free(rp);
    free(rm);
    free(r0);
}

START_TEST(jacobian_fd_laws)
{
    synth s;
    rd_fit_problem p;
    rd_constitutive laws[] = {RD_CONST_HB, RD_CONST_CASSON};
    rd_field_law_kind fl[] = {RD_FLAW_POWER, RD_FLAW_SATURATING};
    for (int k = 0; k < 2; k++) {
        make_levels(&s, laws[k], 0.08, 60.0, 0.0);
        ck_assert_int_eq(rd_fit_init(&p, RD_FIT_LEVELS, RD_YIELD_ZERO, laws[k], &s.d), RD_OK);
        ck_assert_int_eq(rd_fit_start_values(&p), RD_OK);
        check_jacobian(&p);
        rd_fit_free(&p);
        rd_mr_fluid f = joint_fluid(laws[k]);
        make_joint(&s, &f, 0.0);
        for (int j = 0; j < 2; j++) {
            ck_assert_int_eq(rd_fit_init_laws(&p, RD_FIT_JOINT, RD_YIELD_SATURATING, laws[k], fl[j],
                                              fl[1 - j], &s.d),
                             RD_OK);
            ck_assert_int_eq(rd_fit_start_values(&p), RD_OK);
            check_jacobian(&p);
            rd_fit_free(&p);
        }
    }
}
END_TEST

/* n = 1: the HB law is the bilinear law with eta = K/gdot_ref (the core
 * viscosity alpha K/gdot_ref), to round-off at every rate. */
START_TEST(hb_n1_is_bilinear)
{
    for (int k = 0; k < 60; k++) {
        double g = 1e-4 * pow(10.0, 8.0 * k / 59.0);
        rd_flow_params q = {7.0, 0.6, 1.0, 0.3, 400.0, 2.0};
        double hb = rd_flow_stress(RD_CONST_HB, &q, g, NULL);
        q.eta = 0.3; /* K/gdot_ref */
        double bl = rd_flow_stress(RD_CONST_BILINEAR, &q, g, NULL);
        ck_assert_double_le(fabs(hb - bl), 4e-16 * fabs(bl));
        ck_assert_double_le(
            fabs(rd_flow_core_stress(RD_CONST_HB, &q) - rd_flow_core_stress(RD_CONST_BILINEAR, &q)),
            1e-14 * rd_flow_core_stress(RD_CONST_BILINEAR, &q));
    }
}
END_TEST

/* The core stress is where the lines meet, and the inverse law inverts. */
START_TEST(core_stress_and_inverse)
{
    rd_constitutive laws[] = {RD_CONST_HB, RD_CONST_CASSON, RD_CONST_BILINEAR};
    for (int k = 0; k < 3; k++) {
        rd_flow_params q = {5.0, 0.9, 0.55, 0.1, 300.0, 1.0};
        double tc = rd_flow_core_stress(laws[k], &q);
        double eta_c = laws[k] == RD_CONST_HB ? q.alpha * q.K / q.gdot_ref : q.alpha * q.eta;
        double gc = tc / eta_c;
        double above = rd_flow_stress(laws[k], &q, gc * (1 + 1e-9), NULL);
        ck_assert_msg(fabs(above - tc) <= 1e-8 * tc, "law %d: %.15g vs %.15g", k, above, tc);
        for (int j = 1; j < 40; j++) {
            double g = gc * pow(10.0, (j - 10) / 5.0), t = rd_flow_stress(laws[k], &q, g, NULL);
            ck_assert_double_le(fabs(rd_flow_rate(laws[k], &q, tc, t) - g), 1e-12 * g);
        }
    }
}
END_TEST

/* sam.40 (saturating + bilinear): h_sat runs away and only tau_sat/h_sat is
 * determined; the message agrees with Ceres' CONVERGENCE. The combination is
 * the initial slope tau_sat/h_sat of tanh, so its relative error is small
 * while those of tau_sat and h_sat exceed RD_FIT_RUNAWAY_RSE. */
START_TEST(runaway_sam40)
{
    const char *spec = "/tmp/rd_test_fit_laws_sam40.yaml";
    FILE *fp = fopen(spec, "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp,
            "fit: 1\ndata:\n  file: %s/examples/fit/data/saberi2021_flow_curves.csv\n"
            "  columns: {field: H_kA_per_m_inferred, shear_rate: shear_rate_1_per_s, "
            "shear_stress: shear_stress_Pa}\n"
            "  units: {field: kA/m, shear_rate: 1/s, shear_stress: Pa}\n"
            "  where: {sample_id: sam.40}\n"
            "model: {yield_stress: saturating, constitutive: bilinear}\n",
            RD_SOURCE_DIR);
    fclose(fp);
    rd_fit_app_opts o = {.spec_path = spec, .outdir = "/tmp/rd_test_fit_laws_sam40"};
    rd_fit_app a;
    ck_assert_int_eq(rd_fit_app_run(&o, &a), RD_OK);
    ck_assert(param(&a.prob, "tau_sat")->unidentifiable);
    ck_assert(param(&a.prob, "h_sat")->unidentifiable);
    ck_assert(!param(&a.prob, "viscosity")->unidentifiable);
    ck_assert_uint_eq(a.res.ncomb, 1);
    ck_assert_str_eq(a.res.comb[0].expr, "tau_sat/h_sat");
    ck_assert_double_le(a.res.comb[0].stderr_, 0.1 * a.res.comb[0].value);
    double slope = param(&a.prob, "tau_sat")->value / param(&a.prob, "h_sat")->value;
    ck_assert_double_le(fabs(a.res.comb[0].value - slope), 1e-3 * slope);
    if (!a.res.converged) {
        ck_assert_ptr_nonnull(strstr(a.res.why, a.res.termination));
        ck_assert_ptr_nonnull(strstr(a.res.why, "tau_sat/h_sat"));
    }
    rd_fit_app_free(&a);
}
END_TEST

/* AIC and BIC rank the generating law first on seeded synthetic data
 * (0.05 Pa noise on 1-15 Pa, 70 points): HB data (n = 0.58-0.8, which the
 * two-parameter laws cannot follow), Casson data, and bilinear data, where HB
 * nests the truth (n = 1) but pays for its ten extra parameters. */
static void check_ranking(rd_constitutive truth, const char *name)
{
    rng_state = 99;
    synth s;
    make_levels(&s, truth, 0.08, 60.0, 0.05);
    char csv[128], spec[128], dir[128];
    snprintf(csv, sizeof csv, "/tmp/rd_test_rank_%s.csv", name);
    snprintf(spec, sizeof spec, "/tmp/rd_test_rank_%s.yaml", name);
    snprintf(dir, sizeof dir, "/tmp/rd_test_rank_%s", name);
    FILE *fp = fopen(csv, "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp, "H,g,tau\n");
    for (int i = 0; i < NPT; i++)
        fprintf(fp, "%.17g,%.17g,%.17g\n", s.H[i], s.g[i], s.tau[i]);
    fclose(fp);
    fp = fopen(spec, "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp,
            "fit: 1\ndata: {file: %s, columns: {field: H, shear_rate: g, shear_stress: tau}}\n"
            "model: {compare: [bilinear, bingham, herschel_bulkley, casson]}\n",
            csv);
    fclose(fp);
    rd_fit_app_opts o = {.spec_path = spec, .outdir = dir};
    rd_fit_app a;
    ck_assert_int_eq(rd_fit_app_run(&o, &a), RD_OK);
    ck_assert(a.aic_valid);
    ck_assert_uint_eq(a.ncompare, 4);
    for (size_t i = 0; i < a.ncompare; i++) {
        ck_assert(a.cmp[i].fitted);
        if (a.cmp[i].law == truth) {
            ck_assert_int_eq(a.cmp[i].rank_aic, 1);
            ck_assert_int_eq(a.cmp[i].rank_bic, 1);
        }
    }
    rd_fit_app_free(&a);
}

START_TEST(aic_ranks_truth_first)
{
    check_ranking(RD_CONST_HB, "hb");
    check_ranking(RD_CONST_CASSON, "casson");
    check_ranking(RD_CONST_BILINEAR, "bilinear");
}
END_TEST

/* With a robust loss the criteria are not defined: written as null. */
START_TEST(compare_robust_loss)
{
    const char *spec = "/tmp/rd_test_rank_robust.yaml";
    FILE *fp = fopen(spec, "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp,
            "fit: 1\ndata:\n  file: %s/examples/fit/data/saberi2021_flow_curves.csv\n"
            "  columns: {field: H_kA_per_m_inferred, shear_rate: shear_rate_1_per_s, "
            "shear_stress: shear_stress_Pa}\n"
            "  units: {field: kA/m, shear_rate: 1/s, shear_stress: Pa}\n"
            "  where: {sample_id: sam.31}\n"
            "model: {compare: [bingham, casson]}\nloss: {type: huber, scale: 1 Pa}\n",
            RD_SOURCE_DIR);
    fclose(fp);
    rd_fit_app_opts o = {.spec_path = spec, .outdir = "/tmp/rd_test_rank_robust"};
    rd_fit_app a;
    ck_assert_int_eq(rd_fit_app_run(&o, &a), RD_OK);
    ck_assert(!a.aic_valid);
    ck_assert(isnan(a.cmp[0].aic) && isnan(a.cmp[1].bic));
    ck_assert_int_eq(a.cmp[0].rank_aic, 0);
    ck_assert_int_eq(a.cmp[1].rank_r2 + a.cmp[0].rank_r2, 3);
    rd_fit_app_free(&a);
}
END_TEST

/* The smooth model curve of a fit (fit_data_curve.csv, fit_curve.c): the
 * per-level Casson fit of sam.31, whose law is closed form: tau = (sqrt(tau_y)
 * + sqrt(eta_C gdot))^2 above the core rate gdot_c = tau_c/eta_c, with tau_c
 * = alpha tau_y/(sqrt(alpha) - 1)^2 and eta_c = alpha eta_C (physics-spec
 * §2.12), tau = eta_c gdot below. Every row against it to 1e-12 (a few
 * operations on doubles), RD_FIT_CURVE_POINTS rows per level spaced evenly in
 * ln(gdot) from the level's smallest to its largest shear rate, and
 * rd_fit_eval reproduces the model at the data points exactly. */
START_TEST(curve_file_casson)
{
    rd_fit_app_opts o = {.spec_path = RD_SOURCE_DIR "/examples/fit/saberi_sam31_casson.yaml",
                         .outdir = "/tmp/rd_test_fit_laws_curve",
                         .no_plots = true};
    rd_fit_app a;
    ck_assert_int_eq(rd_fit_app_run(&o, &a), RD_OK);
    rd_fit_problem *p = &a.prob;
    for (size_t i = 0; i < p->data.m; i++)
        ck_assert_double_eq(rd_fit_eval(p, p->level_of[i], 0.0, p->data.gdot[i]), a.res.model[i]);
    double eta = param(p, "viscosity")->value, al = param(p, "core_viscosity_ratio")->value;
    FILE *fp = fopen("/tmp/rd_test_fit_laws_curve/fit_data_curve.csv", "r");
    ck_assert_ptr_nonnull(fp);
    char head[256];
    ck_assert_ptr_nonnull(fgets(head, sizeof head, fp));
    ck_assert_str_eq(head, "field[A/m],shear_rate[1/s],model[Pa]\n");
    double H, g, tau, prev_H = NAN, prev_g = NAN, ratio = NAN;
    size_t rows = 0, in_level = 0, level = 0;
    while (fscanf(fp, "%lf,%lf,%lf", &H, &g, &tau) == 3) {
        if (!(H == prev_H)) { /* a new level: its first point is the data's smallest */
            ck_assert(rows == 0 || in_level == RD_FIT_CURVE_POINTS);
            while (level < p->nlevels && p->level_H[level] != H)
                level++;
            ck_assert_uint_lt(level, p->nlevels);
            double lo = INFINITY, hi = 0.0;
            for (size_t i = 0; i < p->data.m; i++)
                if (p->level_of[i] == level && p->data.gdot[i] > 0.0)
                    lo = fmin(lo, p->data.gdot[i]), hi = fmax(hi, p->data.gdot[i]);
            ck_assert_double_eq_tol(g, lo, 1e-14 * lo);
            ratio = pow(hi / lo, 1.0 / (RD_FIT_CURVE_POINTS - 1));
            in_level = 0;
        } else {
            ck_assert_double_eq_tol(g / prev_g, ratio, 1e-12);
        }
        char nm[16];
        snprintf(nm, sizeof nm, "tau_y_%zu", level + 1);
        double ty = param(p, nm)->value, tc = al * ty / pow(sqrt(al) - 1.0, 2);
        double want = g <= tc / (al * eta) ? al * eta * g : pow(sqrt(ty) + sqrt(eta * g), 2);
        ck_assert_msg(fabs(tau - want) <= 1e-12 * want, "H %g gdot %g: %.15g vs %.15g", H, g, tau,
                      want);
        prev_H = H, prev_g = g;
        rows++, in_level++;
    }
    fclose(fp);
    ck_assert_uint_eq(in_level, RD_FIT_CURVE_POINTS);
    ck_assert_uint_eq(rows, RD_FIT_CURVE_POINTS * p->nlevels);
    rd_fit_app_free(&a);
}
END_TEST

/* A Herschel-Bulkley fluid file is written and read back exactly (17
 * digits), and the squeeze film takes it (mrd_film_gn.c). */
START_TEST(hb_fluid_file)
{
    rd_mr_fluid f = joint_fluid(RD_CONST_HB), g;
    f.consistency.law = RD_FLAW_POWER, f.consistency.c[2] = 0.7;
    f.yield.clip = true;
    f.fit_gdot_lo = 0.01, f.fit_gdot_hi = 100.0;
    const char *path = "/tmp/rd_test_fit_laws_hb.yaml";
    ck_assert_int_eq(rd_fluid_write(path, &f, "hb", "test", NULL), RD_OK);
    rd_diag d;
    rd_diag_init(&d);
    ck_assert_int_eq(rd_fluid_load(path, &g, NULL, NULL, &d), RD_OK);
    ck_assert_int_eq(g.law, RD_CONST_HB);
    ck_assert_int_eq(g.consistency.law, RD_FLAW_POWER);
    for (int k = 0; k < 3; k++)
        ck_assert_double_eq(g.consistency.c[k], f.consistency.c[k]);
    ck_assert_double_eq(g.flow_index.c[0], 0.6);
    ck_assert_double_eq(g.core_ratio, 60.0);
    ck_assert_double_eq(g.shear_rate_ref, 1.0);
    ck_assert_double_eq(g.fit_gdot_lo, 0.01);
    ck_assert_double_eq(g.fit_gdot_hi, 100.0);
    FILE *fp = fopen("/tmp/rd_test_fit_laws_hb_net.yaml", "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp,
            "netlist: 1\nblocks:\n  - name: mrd\n    type: mrd.squeeze_film\n"
            "    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, coil_turns: 100,\n"
            "             current: 0.5 A, fluid: {file: %s}}\n"
            "  - {name: ring, type: mass.point2, params: {mass: 0.23 kg}}\n"
            "connections:\n  - [mrd.journal, ring.p]\n  - [ground, mrd.housing]\n",
            path);
    fclose(fp);
    rd_netlist *nl = rd_netlist_load("/tmp/rd_test_fit_laws_hb_net.yaml", rd_blocks_builtin(),
                                     rd_analysis_names(), NULL, 0, &d);
    rd_model *m = nl ? rd_model_build(nl, &d) : NULL;
    ck_assert_msg(m != NULL, "the squeeze film takes a HB fluid file");
    double cur;
    const rd_block *b = &m->blocks[0].b;
    const rd_mrd_film *film = b->type->film_model ? b->type->film_model(b, &cur) : NULL;
    ck_assert_ptr_nonnull(film);
    ck_assert_double_eq(film->p.fit_gdot_hi, 100.0); /* for an_mrd.c's warning */
    rd_model_free(&m);                               /* it owns nl */
    /* a reversed range is an error at its line */
    fp = fopen("/tmp/rd_test_fit_laws_bad.yaml", "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp, "fluid: 1\nconstitutive: {law: bingham, viscosity: 0.2}\n"
                "yield_stress: {law: saturating, field_unit: kA/m, stress_unit: Pa, tau_sat: 10,"
                " h_sat: 60}\nfitted_shear_rate: [100 1/s, 1 1/s]\n");
    fclose(fp);
    rd_diag_free(&d);
    rd_diag_init(&d);
    ck_assert_int_eq(rd_fluid_load("/tmp/rd_test_fit_laws_bad.yaml", &g, NULL, NULL, &d),
                     RD_EINVAL);
    ck_assert(rd_test_diag_has(&d, "fitted_shear_rate: need 0 <= lowest < highest"));
    ck_assert_int_eq(d.items[0].line, 4);
    rd_diag_free(&d);
}
END_TEST

/* The mrd analysis warns when the film is sheared beyond the shear rates the
 * fluid was fitted to (the sam.31 HB fluid, fitted on 0.01-100 1/s): at the
 * paper's orbit (wall shear rates ~1e5 1/s), not on a slow orbit (~20 1/s). */
START_TEST(mrd_warns_beyond_fit)
{
    const char *src = "/tmp/rd_test_fit_laws_warn_net.yaml";
    FILE *fp = fopen(src, "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp,
            "netlist: 1\nblocks:\n  - name: mrd\n    type: mrd.squeeze_film\n"
            "    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, coil_turns: 100,\n"
            "             current: 0.5 A, fluid: {file: %s/examples/fluids/saberi_sam31_hb.yaml}}\n"
            "  - {name: ring, type: mass.point2, params: {mass: 0.23 kg}}\n"
            "connections:\n  - [mrd.journal, ring.p]\n  - [ground, mrd.housing]\n",
            RD_SOURCE_DIR);
    fclose(fp);
    const char *an =
        "  - {name: fast, type: mrd, orbit: {eccentricity_ratio: 0.6, whirl: 350 rad/s},"
        " distributions: false}\n"
        "  - {name: slow, type: mrd, orbit: {eccentricity_ratio: 0.1, whirl: 1 rad/s},"
        " distributions: false}\n";
    ck_assert_int_eq(rd_test_run_netlist(src, "/tmp/rd_test_fit_laws_warn", "run", NULL, an), 0);
    char *js = rd_test_read_out("/tmp/rd_test_fit_laws_warn", "run", "summary.json");
    /* the analyses' records follow the resolved netlist, which names them too */
    const char *fast = NULL, *slow = NULL;
    for (const char *q = js; (q = strstr(q, "\"name\": \"fast\"")); q++)
        fast = q;
    for (const char *q = js; (q = strstr(q, "\"name\": \"slow\"")); q++)
        slow = q;
    ck_assert(fast && slow && fast < slow);
    const char *wf = strstr(fast, "\"warnings\": ["), *ws = strstr(slow, "\"warnings\": [");
    ck_assert(wf && wf < slow && ws);
    ck_assert_msg(strstr(wf, "beyond the fluid's fitted flow curves") < slow, "no warning: %.300s",
                  wf);
    ck_assert_msg(ws[strlen("\"warnings\": [")] == ']', "slow orbit warned: %.300s", ws);
    double g = strtod(rd_test_json_at(slow, "gdot_wall_max"), NULL);
    ck_assert(g > 1.0 && g < 100.0);
    free(js);
}
END_TEST

Suite *fit_laws_suite(void)
{
    Suite *s = suite_create("fit_laws");
    TCase *tc = tcase_create("laws");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, exact_levels_hb);
    tcase_add_test(tc, exact_levels_casson);
    tcase_add_test(tc, exact_joint_hb);
    tcase_add_test(tc, exact_joint_casson);
    tcase_add_test(tc, noisy_joint_hb);
    tcase_add_test(tc, noisy_joint_casson);
    tcase_add_test(tc, jacobian_fd_laws);
    tcase_add_test(tc, hb_n1_is_bilinear);
    tcase_add_test(tc, core_stress_and_inverse);
    tcase_add_test(tc, runaway_sam40);
    tcase_add_test(tc, aic_ranks_truth_first);
    tcase_add_test(tc, hb_fluid_file);
    tcase_add_test(tc, curve_file_casson);
    tcase_add_test(tc, mrd_warns_beyond_fit);
    tcase_add_test(tc, compare_robust_loss);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    int failed = rd_test_run(fit_laws_suite(), CK_FORK_GETENV);
    return failed != 0;
}
