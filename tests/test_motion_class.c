/* test_motion_class.c - Poincaré-section classes on sections whose answer is known
 * (solvers/motion_class.h, physics-spec §6 item 4).
 *
 * Thresholds under test (docs/postprocessing.md §2): spread <= tol * size with tol = 2 %;
 * quasi-periodic when the rotation coherence R >= 0.5 and the roughness L1/L4 <= 2. Metric
 * assertions use bounds derived there: a rigid rotation gives R >= cos(2 pi * 2 D_K) with D_K
 * the discrepancy of k rho mod 1 (<= 0.1 for K >= 16 and the golden mean), a smooth convex
 * curve gives L1/L4 within the inscribed-polygon defect (pi/m)^2/6 of 1 for m = K/4 vertices,
 * and independent points give R^2 K ~ Exp(1), so R < 0.5 fails with probability e^{-K/4}.
 */
#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "solvers/motion_class.h"
#include "base/rd_status.h"
#include "support/rd_test.h"

static const double two_pi = 6.283185307179586476925286766559;
static const double A = 5e-4; /* orbit radius of the physics-spec example, 0.5 mm */

#define KMAX 400

typedef struct section {
    size_t K;
    double x[KMAX], y[KMAX];
} section;

/* The reproducible sequence of the noisy tests (rd_test_urand). */
static uint64_t rng_state = 88172645463325252ull;

/* A point uniformly distributed in the disc of radius r. */
static void disc_point(double r, double *dx, double *dy)
{
    double rr = r * sqrt(rd_test_urand(&rng_state, 0.0, 1.0)),
           ph = two_pi * rd_test_urand(&rng_state, 0.0, 1.0);
    *dx = rr * cos(ph);
    *dy = rr * sin(ph);
}

static rd_motion_class classify(const section *s, double size, const rd_motion_opts *o)
{
    rd_motion_class c;
    ck_assert_int_eq(rd_motion_classify(s->x, s->y, s->K, size, o, &c), RD_OK);
    ck_assert_str_eq(c.why, "");
    return c;
}

/* Period-1 response with the cage's incommensurate ball-pass ripple: once per revolution
 * the 3.64x component advances by 0.64 turn, so the section is a circle of radius ripple
 * around the period-1 point. */
static void ripple_section(section *s, size_t K, double ripple)
{
    s->K = K;
    for (size_t k = 0; k < K; k++) {
        double ph = two_pi * 3.64 * (double)k;
        s->x[k] = 0.8 * A + ripple * A * cos(ph);
        s->y[k] = 0.6 * A + ripple * A * sin(ph);
    }
}

START_TEST(test_period1_with_ripple)
{
    section s;
    ripple_section(&s, 200, 0.01);
    rd_motion_class c = classify(&s, A, NULL);
    ck_assert_str_eq(c.label, "period-1");
    ck_assert_int_eq(c.kind, RD_MOTION_PERIODIC);
    ck_assert_uint_eq(c.period, 1);
    /* spread = ripple radius + centroid offset; 0.64 = 16/25 closes the circle every 25
     * revolutions, so 200 samples centre it exactly (round-off only). */
    ck_assert_double_eq_tol(c.rel_spread, 0.01, 1e-9);
    ck_assert_double_eq_tol(c.tolerance, 0.02 * A, 1e-15 * A);
    ck_assert_double_eq_tol(c.confidence, 0.5, 1e-6);
    /* Orbit size from the samples: |centre| + ripple cos(a), a <= 7.2 deg (half the 14.4 deg
     * grid of the 25 ripple phases), so within [1 + 0.01 cos(7.2 deg), 1.01] A. */
    c = classify(&s, 0.0, NULL);
    ck_assert_str_eq(c.label, "period-1");
    ck_assert_double_ge(c.scale, (1.0 + 0.01 * cos(7.2 * two_pi / 360.0)) * A);
    ck_assert_double_le(c.scale, 1.01 * A * (1.0 + 1e-15));
}
END_TEST

/* The same loop at 3 % of the orbit is a genuine torus section: quasi-periodic, and a
 * looser tolerance (5 %) turns it back into period-1. */
START_TEST(test_ripple_above_tolerance)
{
    section s;
    ripple_section(&s, 200, 0.03);
    rd_motion_class c = classify(&s, A, NULL);
    ck_assert_str_eq(c.label, "quasi-periodic");
    ck_assert_uint_eq(c.period, 0);
    rd_motion_opts o = {0.05, 0, 0, 0};
    c = classify(&s, A, &o);
    ck_assert_str_eq(c.label, "period-1");
}
END_TEST

START_TEST(test_period3)
{
    section s = {.K = 150};
    const double ang[3] = {0.0, 2.1, 4.0};
    for (size_t k = 0; k < s.K; k++) {
        double ph = two_pi * 3.64 * (double)k;
        s.x[k] = A * cos(ang[k % 3]) + 0.005 * A * cos(ph);
        s.y[k] = A * sin(ang[k % 3]) + 0.005 * A * sin(ph);
    }
    rd_motion_class c = classify(&s, A, NULL);
    ck_assert_str_eq(c.label, "period-3");
    ck_assert_uint_eq(c.period, 3);
    /* each class sees a 0.5 % loop (50 of its points, not a whole number of 25-periods:
     * the class centroid moves by at most the loop radius) */
    ck_assert_double_le(c.rel_spread, 0.01);
}
END_TEST

/* Period-2 with noise in a disc of 1.5 % of the orbit: below the 2 % tolerance the class
 * centroids absorb the noise (spread <= 1.5 % + centroid error ~1.5 %/sqrt(K/2) = 0.15 %). */
START_TEST(test_period2_with_noise)
{
    section s = {.K = 200};
    for (size_t k = 0; k < s.K; k++) {
        double dx, dy;
        disc_point(0.015 * A, &dx, &dy);
        s.x[k] = (k % 2 ? A : -0.6 * A) + dx;
        s.y[k] = (k % 2 ? 0.0 : 0.8 * A) + dy;
    }
    rd_motion_class c = classify(&s, A, NULL);
    ck_assert_str_eq(c.label, "period-2");
    ck_assert_double_le(c.rel_spread, 0.015 * 1.2);
}
END_TEST

/* Logistic map x' = r x (1 - x) in the delay plane (x_k, x_{k+1}): a 4-cycle at r = 3.5, a
 * 2-cycle at r = 3.2 (the smallest N wins, not 8 or 4), chaos at r = 4. */
static void logistic_section(section *s, size_t K, double r)
{
    double l = 0.3;
    for (int i = 0; i < 1000; i++)
        l = r * l * (1.0 - l);
    s->K = K;
    for (size_t k = 0; k < K; k++) {
        s->x[k] = l;
        l = r * l * (1.0 - l);
        s->y[k] = l;
    }
}

START_TEST(test_logistic)
{
    section s;
    logistic_section(&s, 200, 3.5);
    ck_assert_str_eq(classify(&s, 0.0, NULL).label, "period-4");
    logistic_section(&s, 200, 3.2);
    ck_assert_str_eq(classify(&s, 0.0, NULL).label, "period-2");
    /* r = 4: the points lie on a smooth parabola (roughness ~1, like a torus) but are visited
     * erratically: the tent-map dynamics in the rank coordinate kills the coherence (R_1 =
     * 4/(3 pi) = 0.42, R_2 ~ 0.1). */
    logistic_section(&s, 200, 4.0);
    rd_motion_class c = classify(&s, 0.0, NULL);
    ck_assert_str_eq(c.label, "chaotic");
    ck_assert_double_lt(c.roughness, 1.2);
    ck_assert_double_lt(c.rotation, 0.3);
}
END_TEST

START_TEST(test_henon)
{
    double hx = 0.1, hy = 0.1;
    for (int i = 0; i < 1000; i++) {
        double nx = 1.0 - 1.4 * hx * hx + hy;
        hy = 0.3 * hx;
        hx = nx;
    }
    size_t sizes[] = {16, 50, 400};
    for (size_t i = 0; i < 3; i++) {
        section s = {.K = sizes[i]};
        for (size_t k = 0; k < s.K; k++) {
            double nx = 1.0 - 1.4 * hx * hx + hy;
            hy = 0.3 * hx;
            hx = nx;
            s.x[k] = hx;
            s.y[k] = hy;
        }
        rd_motion_class c = classify(&s, 0.0, NULL);
        ck_assert_msg(strcmp(c.label, "chaotic") == 0, "K = %zu: %s (R %g, L1/L4 %g)", s.K, c.label,
                      c.rotation, c.roughness);
    }
}
END_TEST

/* Two incommensurate frequencies: the section of the torus is a closed, non-circular curve
 * z = A + 0.2 A e^{i th} + 0.03 A e^{-2 i th}, th = 2 pi k rho, rho the golden mean. */
START_TEST(test_quasi_periodic_torus)
{
    const double rho = 0.6180339887498949;
    size_t sizes[] = {16, 32, 100, 400};
    for (size_t i = 0; i < 4; i++) {
        section s = {.K = sizes[i]};
        for (size_t k = 0; k < s.K; k++) {
            double th = two_pi * rho * (double)k;
            s.x[k] = A + 0.2 * A * cos(th) + 0.03 * A * cos(2.0 * th);
            s.y[k] = 0.2 * A * sin(th) - 0.03 * A * sin(2.0 * th);
        }
        rd_motion_class c = classify(&s, 1.23 * A, NULL);
        ck_assert_msg(strcmp(c.label, "quasi-periodic") == 0, "K = %zu: %s", s.K, c.label);
        ck_assert_double_ge(c.rotation, cos(two_pi * 2.0 * 0.1));
        /* m = K/4 >= 4 vertices: defect (pi/4)^2/6 = 0.10, plus the curve's non-convexity */
        ck_assert_double_le(c.roughness, 1.2);
    }
}
END_TEST

/* A rotation by 2/7 on a circle is period-7, not quasi-periodic; by 16/25 (period 25 beyond
 * max_period = 16) it is a closed curve visited in rotation order: quasi-periodic. */
START_TEST(test_rational_rotations)
{
    section s = {.K = 140};
    for (size_t k = 0; k < s.K; k++) {
        s.x[k] = A * cos(two_pi * 2.0 / 7.0 * (double)k);
        s.y[k] = A * sin(two_pi * 2.0 / 7.0 * (double)k);
    }
    ck_assert_str_eq(classify(&s, A, NULL).label, "period-7");
    for (size_t k = 0; k < s.K; k++) {
        s.x[k] = A + 0.2 * A * cos(two_pi * 0.64 * (double)k);
        s.y[k] = 0.2 * A * sin(two_pi * 0.64 * (double)k);
    }
    ck_assert_str_eq(classify(&s, 1.2 * A, NULL).label, "quasi-periodic");
}
END_TEST

/* No structure: points uniform in a disc. Roughness of independent points is 4 in the mean. */
START_TEST(test_random_cloud)
{
    section s = {.K = 200};
    for (size_t k = 0; k < s.K; k++)
        disc_point(A, &s.x[k], &s.y[k]);
    rd_motion_class c = classify(&s, A, NULL);
    ck_assert_str_eq(c.label, "chaotic");
    ck_assert_double_gt(c.roughness, 3.0);
    ck_assert_double_lt(c.rotation, 0.5);
}
END_TEST

START_TEST(test_rest_and_bad_input)
{
    section s = {.K = 20};
    memset(s.x, 0, sizeof s.x);
    memset(s.y, 0, sizeof s.y);
    rd_motion_class c = classify(&s, 0.0, NULL);
    ck_assert_str_eq(c.label, "period-1"); /* rotor at rest: a fixed point */
    ck_assert_double_eq(c.spread, 0.0);

    ck_assert_int_eq(rd_motion_classify(s.x, s.y, 15, A, NULL, &c), RD_EINVAL);
    ck_assert_int_gt((int)strlen(c.why), 0);
    ck_assert_int_eq(rd_motion_classify(s.x, s.y, 20, -A, NULL, &c), RD_EINVAL);
    ck_assert_int_eq(rd_motion_classify(s.x, s.y, 20, NAN, NULL, &c), RD_EINVAL);
    ck_assert_int_eq(rd_motion_classify(NULL, s.y, 20, A, NULL, &c), RD_EINVAL);
    rd_motion_opts bad_tol = {1.5, 0, 0, 0}, bad_rot = {0, 0, 2.0, 0}, bad_rough = {0, 0, 0, 0.5};
    ck_assert_int_eq(rd_motion_classify(s.x, s.y, 20, A, &bad_tol, &c), RD_EINVAL);
    ck_assert_int_eq(rd_motion_classify(s.x, s.y, 20, A, &bad_rot, &c), RD_EINVAL);
    ck_assert_int_eq(rd_motion_classify(s.x, s.y, 20, A, &bad_rough, &c), RD_EINVAL);
    s.y[7] = NAN;
    ck_assert_int_eq(rd_motion_classify(s.x, s.y, 20, A, NULL, &c), RD_EINVAL);
    ck_assert_int_gt((int)strlen(c.why), 0);
}
END_TEST

static Suite *motion_suite(void)
{
    Suite *s = suite_create("motion_class");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_period1_with_ripple);
    tcase_add_test(tc, test_ripple_above_tolerance);
    tcase_add_test(tc, test_period3);
    tcase_add_test(tc, test_period2_with_noise);
    tcase_add_test(tc, test_logistic);
    tcase_add_test(tc, test_henon);
    tcase_add_test(tc, test_quasi_periodic_torus);
    tcase_add_test(tc, test_rational_rotations);
    tcase_add_test(tc, test_random_cloud);
    tcase_add_test(tc, test_rest_and_bad_input);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    int failed = rd_test_run(motion_suite(), CK_FORK_GETENV);
    return failed != 0;
}
