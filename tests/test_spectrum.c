/* test_spectrum.c - Hann spectrum of x + i y and dominant components (solvers/spectrum.h).
 *
 * Signals are synthetic whirls whose spectrum is known in closed form. Tolerances follow from
 * the window: a single tone is recovered to round-off because the refinement inverts the exact
 * finite-n Hann kernel; several tones disturb each other only through leakage, bounded by the
 * kernel itself (see leakage_bound below and docs/postprocessing.md §1).
 */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"
#include "solvers/spectrum.h"
#include "support/rd_test.h"

static const double pi = 3.14159265358979323846;

/* Round-off: an n-point FFT loses ~log2(n) eps relative to the largest component; 1e-12
 * allows n up to 2^16 with a factor of >100 to spare. */
#define ROUNDOFF 1e-12

typedef struct tone {
    double w; /* rad/s, negative = backward whirl */
    double a; /* m */
} tone;

typedef struct wave {
    size_t n;
    double dt, omega;
    double *x, *y;
} wave;

static wave make_signal(size_t n, double dt, double omega, const tone *t, size_t nt)
{
    wave s = {n, dt, omega, malloc(n * sizeof(double)), malloc(n * sizeof(double))};
    ck_assert(s.x && s.y);
    for (size_t k = 0; k < n; k++) {
        s.x[k] = s.y[k] = 0.0;
        for (size_t i = 0; i < nt; i++) {
            double ph = t[i].w * (double)k * dt + 0.3 * (double)i; /* arbitrary phases */
            s.x[k] += t[i].a * cos(ph);
            s.y[k] += t[i].a * sin(ph);
        }
    }
    return s;
}

static void free_signal(wave *s)
{
    free(s->x);
    free(s->y);
}

/* Row of the bin nearest frequency w. */
static size_t row_of(const rd_spectrum *sp, double w)
{
    double r = w / sp->dw + (double)(sp->n_bins / 2);
    return (size_t)lround(r);
}

START_TEST(test_kernel_values)
{
    /* Periodic Hann = 3-term cosine window: exact values 1, 1/2 and 0 at d = 0, 1, 2. */
    for (size_t n = 8; n <= 4096; n *= 8) {
        ck_assert_double_eq_tol(rd_hann_kernel(0.0, n), 1.0, ROUNDOFF);
        ck_assert_double_eq_tol(rd_hann_kernel(1.0, n), 0.5, ROUNDOFF);
        ck_assert_double_eq_tol(rd_hann_kernel(-1.0, n), 0.5, ROUNDOFF);
        ck_assert_double_le(rd_hann_kernel(2.0, n), ROUNDOFF);
    }
    /* Large n: the continuous kernel sin(pi d)/(pi d (1 - d^2)) = 0.848826 at d = 1/2; the
     * finite-n correction is O(1/n^2) = 6e-8 at n = 4096. */
    double k = rd_hann_kernel(0.5, 4096);
    ck_assert_double_eq_tol(k, 1.0 / (pi * 0.5 * 0.75), 1e-6);
}
END_TEST

START_TEST(test_grid_and_order)
{
    tone t = {350.0, 1e-4};
    double dt = 2.0 * pi / 350.0 / 16.0;
    wave s = make_signal(256, dt, 350.0, &t, 1);
    rd_spectrum_opts o = {3, false};
    rd_spectrum sp;
    ck_assert_int_eq(rd_spectrum_compute(s.x, s.y, s.n, dt, 350.0, &o, &sp), RD_OK);
    ck_assert_uint_eq(sp.n_bins, 768);
    ck_assert_str_eq(sp.why, "");
    ck_assert_double_eq_tol(sp.dw, 2.0 * pi / (768 * dt), ROUNDOFF * sp.dw);
    ck_assert_double_eq_tol(sp.frequency[0], -pi / dt, ROUNDOFF * pi / dt);
    for (size_t r = 1; r < sp.n_bins; r++) {
        ck_assert_double_gt(sp.frequency[r], sp.frequency[r - 1]);
        ck_assert(sp.order[r] == sp.frequency[r] / 350.0); /* same division */
    }
    rd_spectrum_free(&sp);
    ck_assert_ptr_null(sp.amplitude);
    rd_spectrum_free(&sp); /* a freed (zeroed) spectrum frees again harmlessly */
    free_signal(&s);
}
END_TEST

/* Forward and backward whirl of radius A on a bin read exactly A at +w or -w, nothing at the
 * mirror frequency (no real-wave image for a complex transform). */
START_TEST(test_whirl_sense_on_bin)
{
    double omega = 400.0, A = 2.5e-4;
    size_t n = 1024;
    double dt = 2.0 * pi / omega / 16.0; /* 64 revolutions: omega on bin 64 */
    for (int sense = -1; sense <= 1; sense += 2) {
        tone t = {sense * omega, A};
        wave s = make_signal(n, dt, omega, &t, 1);
        rd_spectrum sp;
        ck_assert_int_eq(rd_spectrum_compute(s.x, s.y, n, dt, omega, NULL, &sp), RD_OK);
        ck_assert_double_eq_tol(sp.amplitude[row_of(&sp, sense * omega)], A, ROUNDOFF * A);
        ck_assert_double_le(sp.amplitude[row_of(&sp, -sense * omega)], ROUNDOFF * A);
        /* Hann main lobe: half amplitude on the neighbours, zero beyond (periodic window). */
        ck_assert_double_eq_tol(sp.amplitude[row_of(&sp, sense * omega) + 1], A / 2, ROUNDOFF * A);
        ck_assert_double_le(sp.amplitude[row_of(&sp, sense * omega) + 2], ROUNDOFF * A);
        rd_spectral_peak p[4];
        size_t np = 0;
        ck_assert_int_eq(rd_spectrum_peaks(&sp, 4, 0.0, p, &np), RD_OK);
        ck_assert_uint_eq(np, 1);
        ck_assert_double_eq_tol(p[0].order, sense, ROUNDOFF);
        rd_spectrum_free(&sp);
        free_signal(&s);
    }
}
END_TEST

/* x = a cos wt, y = b sin wt = (a+b)/2 e^{iwt} + (a-b)/2 e^{-iwt}. */
START_TEST(test_elliptical_orbit)
{
    double omega = 300.0, a = 3e-4, b = 1e-4, dt = 2.0 * pi / omega / 20.0;
    size_t n = 20 * 50;
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    ck_assert(x && y);
    for (size_t k = 0; k < n; k++) {
        x[k] = a * cos(omega * (double)k * dt);
        y[k] = b * sin(omega * (double)k * dt);
    }
    rd_spectrum sp;
    ck_assert_int_eq(rd_spectrum_compute(x, y, n, dt, omega, NULL, &sp), RD_OK);
    ck_assert_double_eq_tol(sp.amplitude[row_of(&sp, omega)], (a + b) / 2, ROUNDOFF * a);
    ck_assert_double_eq_tol(sp.amplitude[row_of(&sp, -omega)], (a - b) / 2, ROUNDOFF * a);
    rd_spectrum_free(&sp);
    free(x);
    free(y);
}
END_TEST

/* A single tone between bins: the raw reading is scalloped (K(0.37) = 0.92) but the refined
 * peak inverts the exact kernel, so only FFT round-off (1e-15 relative, amplified by the
 * kernel's log slope, ~3 per bin) remains; 1e-9 bins / 1e-9 relative leave a wide margin. */
START_TEST(test_off_bin_refinement)
{
    unsigned pads[] = {1, 2, 3, 8};
    size_t n = 600;
    double omega = 350.0, dt = 1e-3, A = 7e-5;
    double bin = 2.0 * pi / ((double)n * dt);
    tone t = {-37.37 * bin, A}; /* backward whirl, 0.37 bin off the grid */
    wave s = make_signal(n, dt, omega, &t, 1);
    for (size_t i = 0; i < sizeof pads / sizeof pads[0]; i++) {
        rd_spectrum_opts o = {pads[i], false};
        rd_spectrum sp;
        ck_assert_int_eq(rd_spectrum_compute(s.x, s.y, n, dt, omega, &o, &sp), RD_OK);
        rd_spectral_peak p[3];
        size_t np = 0;
        ck_assert_int_eq(rd_spectrum_peaks(&sp, 3, 0.0, p, &np), RD_OK);
        /* With padding the sidelobes become local maxima; the leakage mask removes them. */
        ck_assert_uint_eq(np, 1);
        ck_assert_double_eq_tol(p[0].frequency, t.w, 1e-9 * bin);
        ck_assert_double_eq_tol(p[0].amplitude, A, 1e-9 * A);
        ck_assert_double_eq_tol(p[0].order, t.w / omega, 1e-9 * bin / omega);
        if (pads[i] == 1) /* the correction is needed: the bin reads ~8 % low */
            ck_assert_double_lt(sp.amplitude[p[0].bin], 0.95 * A);
        rd_spectrum_free(&sp);
    }
    free_signal(&s);
}
END_TEST

/* Largest kernel value over the three bins a tone d native bins away can touch (|e| <= 1.5):
 * the absolute disturbance each neighbouring tone adds to the bins used for refinement. */
static double leakage_bound(const tone *t, size_t nt, size_t j, double bin, size_t n)
{
    double sum = 0.0;
    for (size_t i = 0; i < nt; i++) {
        if (i == j)
            continue;
        double d = fabs(t[i].w - t[j].w) / bin, worst = 0.0;
        for (double e = -1.5; e <= 1.5; e += 0.01)
            worst = fmax(worst, rd_hann_kernel(d + e, n));
        sum += t[i].a * worst;
    }
    return sum;
}

/* Multi-sine: unbalance whirl 1x, backward 1x, ball-pass 3.64x, a backward subharmonic and a
 * static offset; the window holds 61.3 revolutions so that no tone sits on a bin.
 * Error budget (docs/postprocessing.md §1), L the leakage bound, A the tone, P the padding:
 * the neighbours read >= K(1.5/P) A (0.17 A at P = 1, 0.91 A at P = 4), so each moves by
 * <= L/(K(1.5/P) A) relative and their log ratio g by twice that; g rises by >= 3.0 (P = 1) or
 * 0.65 (P = 4) per native bin, so the offset moves by <= 3.9 or 3.4 L/A bins. The amplitude
 * moves by <= L/(K(0.5/P) A) plus |d ln K/dd| <= 0.7 per bin of offset: <= 3.9 or 1.6 L/A.
 * Hence 5 L/A for both; ROUNDOFF * A_max/A covers the FFT. */
START_TEST(test_multisine)
{
    double omega = 350.0;
    tone t[] = {
        {omega, 1e-4}, {-omega, 3e-5}, {3.64 * omega, 1e-6}, {-0.47 * omega, 2e-5}, {0.0, 2e-5}};
    size_t nt = sizeof t / sizeof t[0];
    double dt = 2.0 * pi / omega / 24.0;
    size_t n = (size_t)(61.3 * 24.0);
    wave s = make_signal(n, dt, omega, t, nt);
    double bin = 2.0 * pi / ((double)n * dt);
    unsigned pads[] = {1, 4};
    for (size_t ip = 0; ip < 2; ip++) {
        rd_spectrum_opts o = {pads[ip], false};
        rd_spectrum sp;
        ck_assert_int_eq(rd_spectrum_compute(s.x, s.y, n, dt, omega, &o, &sp), RD_OK);
        rd_spectral_peak p[10];
        size_t np = 0;
        ck_assert_int_eq(rd_spectrum_peaks(&sp, 10, 1e-6, p, &np), RD_OK);
        ck_assert_uint_eq(np, nt); /* no leakage maximum reported as a tone */
        for (size_t j = 0; j < nt; j++) {
            double eps = leakage_bound(t, nt, j, bin, n) / t[j].a + ROUNDOFF * 1e-4 / t[j].a;
            size_t k = 0;
            while (k < np && fabs(p[k].frequency - t[j].w) > 0.5 * bin)
                k++;
            ck_assert_msg(k < np, "tone %zu (%g rad/s) not found", j, t[j].w);
            ck_assert_double_eq_tol(p[k].frequency, t[j].w, 5.0 * eps * bin);
            ck_assert_double_eq_tol(p[k].amplitude, t[j].a, 5.0 * eps * t[j].a);
        }
        ck_assert_double_eq_tol(p[0].order, 1.0, 1e-4); /* largest first */
        rd_spectrum_free(&sp);
    }
    free_signal(&s);
}
END_TEST

START_TEST(test_remove_mean)
{
    double omega = 350.0, dt = 2.0 * pi / omega / 16.0;
    tone t[] = {{omega, 1e-4}, {0.0, 5e-4}};
    wave s = make_signal(512, dt, omega, t, 2);
    rd_spectrum_opts o = {1, true};
    rd_spectrum sp;
    ck_assert_int_eq(rd_spectrum_compute(s.x, s.y, s.n, dt, omega, &o, &sp), RD_OK);
    /* 32 whole revolutions: the whirl has zero mean, so only the offset is removed. */
    ck_assert_double_le(sp.amplitude[row_of(&sp, 0.0)], ROUNDOFF * 5e-4);
    ck_assert_double_eq_tol(sp.amplitude[row_of(&sp, omega)], 1e-4, ROUNDOFF * 5e-4);
    rd_spectrum_free(&sp);
    free_signal(&s);
}
END_TEST

START_TEST(test_zero_signal)
{
    double z[16] = {0};
    rd_spectrum sp;
    ck_assert_int_eq(rd_spectrum_compute(z, z, 16, 1e-3, 100.0, NULL, &sp), RD_OK);
    rd_spectral_peak p[2];
    size_t np = 7;
    ck_assert_int_eq(rd_spectrum_peaks(&sp, 2, 0.0, p, &np), RD_OK);
    ck_assert_uint_eq(np, 0);
    rd_spectrum_free(&sp);
}
END_TEST

static void expect_einval(const double *x, const double *y, size_t n, double dt, double om,
                          unsigned pad)
{
    rd_spectrum sp;
    rd_spectrum_opts o = {pad, false};
    ck_assert_int_eq(rd_spectrum_compute(x, y, n, dt, om, &o, &sp), RD_EINVAL);
    ck_assert_ptr_null(sp.amplitude);
    ck_assert_ptr_null(sp.frequency);
    ck_assert_int_gt((int)strlen(sp.why), 0);
}

START_TEST(test_bad_input)
{
    double x[16] = {0}, y[16] = {0};
    expect_einval(x, y, 7, 1e-3, 100.0, 1); /* n < 8 */
    expect_einval(x, y, 16, 0.0, 100.0, 1);
    expect_einval(x, y, 16, NAN, 100.0, 1);
    expect_einval(x, y, 16, 1e-3, -5.0, 1);
    expect_einval(x, y, 16, 1e-3, 0.0, 1);
    expect_einval(x, y, 16, 1e-3, 100.0, 65);
    expect_einval(NULL, y, 16, 1e-3, 100.0, 1);
    y[5] = NAN;
    expect_einval(x, y, 16, 1e-3, 100.0, 1);
    x[3] = INFINITY;
    y[5] = 0.0;
    expect_einval(x, y, 16, 1e-3, 100.0, 1);
    rd_spectrum empty;
    memset(&empty, 0, sizeof empty);
    rd_spectral_peak p[1];
    size_t np = 0;
    ck_assert_int_eq(rd_spectrum_peaks(&empty, 1, 0.0, p, &np), RD_EINVAL);
    ck_assert_int_eq(rd_spectrum_peaks(NULL, 1, 0.0, p, &np), RD_EINVAL);
}
END_TEST

static Suite *spectrum_suite(void)
{
    Suite *s = suite_create("spectrum");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_kernel_values);
    tcase_add_test(tc, test_grid_and_order);
    tcase_add_test(tc, test_whirl_sense_on_bin);
    tcase_add_test(tc, test_elliptical_orbit);
    tcase_add_test(tc, test_off_bin_refinement);
    tcase_add_test(tc, test_multisine);
    tcase_add_test(tc, test_remove_mean);
    tcase_add_test(tc, test_zero_signal);
    tcase_add_test(tc, test_bad_input);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    int failed = rd_test_run(spectrum_suite(), CK_FORK_GETENV);
    return failed != 0;
}
