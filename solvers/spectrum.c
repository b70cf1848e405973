/* spectrum.c - Hann-windowed FFT of x + i y and dominant whirl components (spectrum.h).
 *
 * Normalisation, kernel inversion and leakage mask are derived in docs/postprocessing.md §1.
 */
#define _POSIX_C_SOURCE 200809L

#include "solvers/spectrum.h"

#include <assert.h>
#include <fftw3.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

/* FFTW's planner keeps global state; only fftw_execute is thread-safe (FFTW manual §5.4). */
static pthread_mutex_t planner_lock = PTHREAD_MUTEX_INITIALIZER;

/* M_PI is not in strict C11. */
static const double pi = 3.14159265358979323846264338327950;
static const double two_pi = 6.283185307179586476925286766559;

/* Dirichlet ratio sin(n phi/2)/sin(phi/2) = sum_k e^{-i phi k} without its phase; n at phi = 0.
 * Only |phi| < 2 pi occurs here (|d| <= a few bins), so phi = 0 is the one removable point. */
static double dirichlet(double phi, size_t n)
{
    double s = sin(0.5 * phi);
    if (fabs(s) < 1e-300)
        return (double)n;
    return sin(0.5 * (double)n * phi) / s;
}

double rd_hann_kernel(double d, size_t n)
{
    /* w_k = 1/2 - (e^{iak} + e^{-iak})/4 with a = 2 pi/n, so the window's transform is
     * D(th)/2 - D(th - a)/4 - D(th + a)/4; pulling out the common phase e^{-i th (n-1)/2}
     * leaves phases e^{+-i a (n-1)/2} = -e^{-+i pi/n} on the shifted terms. */
    assert(n >= 2);
    double a = two_pi / (double)n;
    double th = a * d;
    double c = cos(pi / (double)n), sn = sin(pi / (double)n);
    double dm = dirichlet(th - a, n), dp = dirichlet(th + a, n);
    double re = 0.5 * dirichlet(th, n) + 0.25 * c * (dm + dp);
    double im = 0.25 * sn * (dp - dm);
    return hypot(re, im) / (0.5 * (double)n);
}

static int fail(rd_spectrum *out, int code, const char *msg)
{
    rd_spectrum_free(out);
    snprintf(out->why, sizeof out->why, "%s", msg);
    return code;
}

static int check_input(const double *x, const double *y, size_t n, double dt, double omega,
                       unsigned pad, rd_spectrum *out)
{
    if (!x || !y)
        return fail(out, RD_EINVAL, "spectrum: no samples");
    if (n < RD_SPECTRUM_MIN_SAMPLES)
        return fail(out, RD_EINVAL, "spectrum: fewer than 8 samples in the record window");
    if (!(dt > 0.0) || !isfinite(dt))
        return fail(out, RD_EINVAL, "spectrum: sample interval dt must be finite and > 0");
    if (!(omega > 0.0) || !isfinite(omega))
        return fail(out, RD_EINVAL, "spectrum: spin speed must be finite and > 0");
    if (pad > RD_SPECTRUM_MAX_PAD)
        return fail(out, RD_EINVAL, "spectrum: zero-padding factor above 64");
    /* fftw_plan_dft_1d takes an int length. */
    if (n > (size_t)INT32_MAX / pad)
        return fail(out, RD_EINVAL, "spectrum: padded length too large for FFTW");
    for (size_t k = 0; k < n; k++)
        if (!isfinite(x[k]) || !isfinite(y[k]))
            return fail(out, RD_EINVAL, "spectrum: non-finite sample (NaN or Inf)");
    return RD_OK;
}

static int alloc_arrays(rd_spectrum *out)
{
    size_t m = out->n_bins;
    out->frequency = malloc(m * sizeof *out->frequency);
    out->order = malloc(m * sizeof *out->order);
    out->amplitude = malloc(m * sizeof *out->amplitude);
    if (!out->frequency || !out->order || !out->amplitude)
        return RD_ENOMEM;
    return RD_OK;
}

/* Windowed, padded input: z_k w_k for k < n, zeros after (the pad only refines the grid). */
static void fill_input(fftw_complex *in, const double *x, const double *y, size_t n, size_t m,
                       bool remove_mean)
{
    double mx = 0.0, my = 0.0;
    if (remove_mean) {
        for (size_t k = 0; k < n; k++) {
            mx += x[k];
            my += y[k];
        }
        mx /= (double)n;
        my /= (double)n;
    }
    for (size_t k = 0; k < n; k++) {
        double w = 0.5 * (1.0 - cos(two_pi * (double)k / (double)n));
        in[k][0] = w * (x[k] - mx);
        in[k][1] = w * (y[k] - my);
    }
    for (size_t k = n; k < m; k++)
        in[k][0] = in[k][1] = 0.0;
}

/* Rows in ascending frequency: row r holds signed bin j = r - floor(m/2) (fftshift). */
static void store_rows(rd_spectrum *out, fftw_complex *X)
{
    size_t m = out->n_bins;
    size_t half = m / 2;
    double gain = 0.5 * (double)out->n_samples; /* sum of the periodic Hann window */
    for (size_t r = 0; r < m; r++) {
        long j = (long)r - (long)half;
        size_t src = (size_t)(j < 0 ? j + (long)m : j);
        out->frequency[r] = (double)j * out->dw;
        out->order[r] = out->frequency[r] / out->omega;
        out->amplitude[r] = hypot(X[src][0], X[src][1]) / gain;
    }
}

int rd_spectrum_compute(const double *x, const double *y, size_t n, double dt, double omega,
                        const rd_spectrum_opts *opts, rd_spectrum *out)
{
    assert(out);
    memset(out, 0, sizeof *out);
    unsigned pad = (opts && opts->pad > 1) ? opts->pad : 1;
    int rc = check_input(x, y, n, dt, omega, pad, out);
    if (rc != RD_OK)
        return rc;
    out->n_samples = n;
    out->pad = pad;
    out->n_bins = n * pad;
    out->dt = dt;
    out->omega = omega;
    out->dw = two_pi / ((double)out->n_bins * dt);

    fftw_complex *in = NULL, *X = NULL;
    fftw_plan plan = NULL;
    rc = alloc_arrays(out);
    if (rc != RD_OK)
        goto cleanup;
    in = fftw_malloc(out->n_bins * sizeof *in);
    X = fftw_malloc(out->n_bins * sizeof *X);
    rc = RD_ENOMEM;
    if (!in || !X)
        goto cleanup;
    /* Plan before filling: planning may scribble on the arrays (toolchain.md, FFTW3). */
    pthread_mutex_lock(&planner_lock);
    plan = fftw_plan_dft_1d((int)out->n_bins, in, X, FFTW_FORWARD, FFTW_ESTIMATE);
    pthread_mutex_unlock(&planner_lock);
    if (!plan)
        goto cleanup;
    fill_input(in, x, y, n, out->n_bins, opts && opts->remove_mean);
    fftw_execute(plan);
    store_rows(out, X);
    rc = RD_OK;

cleanup:
    if (plan) {
        pthread_mutex_lock(&planner_lock);
        fftw_destroy_plan(plan);
        pthread_mutex_unlock(&planner_lock);
    }
    fftw_free(in);
    fftw_free(X);
    if (rc != RD_OK)
        return fail(out, rc, "spectrum: out of memory (arrays or FFTW plan)");
    return RD_OK;
}

void rd_spectrum_free(rd_spectrum *s)
{
    if (!s)
        return;
    free(s->frequency);
    free(s->order);
    free(s->amplitude);
    memset(s, 0, sizeof *s);
}

/* ---- dominant components ---------------------------------------------------------------- */

/* g(u) = ln K((1-u)/P) - ln K((1+u)/P) is the log ratio of the right and left neighbours of a
 * bin for a tone u padded bins to its right; it increases with u, so bisection inverts it. */
static double log_ratio(double u, unsigned pad, size_t n)
{
    double p = (double)pad;
    return log(rd_hann_kernel((1.0 - u) / p, n)) - log(rd_hann_kernel((1.0 + u) / p, n));
}

/* Offset u in [-1/2, 1/2] padded bins of the tone from bin r, from the neighbour ratio. */
static double refine_offset(const rd_spectrum *s, size_t r)
{
    size_t m = s->n_bins;
    double left = s->amplitude[(r + m - 1) % m];
    double right = s->amplitude[(r + 1) % m];
    if (!(left > 0.0) || !(right > 0.0))
        return 0.0;
    double target = log(right / left);
    double lo = -0.5, hi = 0.5;
    if (target <= log_ratio(lo, s->pad, s->n_samples))
        return lo;
    if (target >= log_ratio(hi, s->pad, s->n_samples))
        return hi;
    /* 52 halvings shrink the unit bracket to 2^-52 bins: round-off, not the loop, decides. */
    for (int it = 0; it < 52; it++) {
        double mid = 0.5 * (lo + hi);
        if (log_ratio(mid, s->pad, s->n_samples) < target)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

static bool is_local_max(const rd_spectrum *s, size_t r)
{
    size_t m = s->n_bins;
    double a = s->amplitude[r];
    return a > s->amplitude[(r + m - 1) % m] && a >= s->amplitude[(r + 1) % m];
}

/* Upper envelope of rd_hann_kernel for |d| >= 2: every term of the kernel carries the common
 * factor |sin(pi d)| (the shifted Dirichlet numerators differ by a sign), so dropping it leaves
 * a smooth bound that holds for finite n, including the wrap-around near d = n. */
static double hann_envelope(double d, size_t n)
{
    double a = two_pi / (double)n;
    double th = a * d;
    double c = cos(pi / (double)n), sn = sin(pi / (double)n);
    double r0 = 1.0 / sin(0.5 * th);
    double rm = -1.0 / sin(0.5 * (th - a)), rp = -1.0 / sin(0.5 * (th + a));
    double re = 0.5 * r0 + 0.25 * c * (rm + rp);
    double im = 0.25 * sn * (rp - rm);
    return hypot(re, im) / (0.5 * (double)n);
}

/* Hann leakage: inside a main lobe (< 2 native bins of a larger accepted peak) or below twice
 * the summed leakage envelopes of the accepted peaks, the maximum is their skirt, not a tone. */
static bool masked(const rd_spectral_peak *c, const rd_spectral_peak *acc, size_t n_acc,
                   const rd_spectrum *s)
{
    double native_bin = s->dw * (double)s->pad;
    double n = (double)s->n_samples;
    double leak = 0.0;
    for (size_t i = 0; i < n_acc; i++) {
        double d = fmod(fabs(c->frequency - acc[i].frequency) / native_bin, n);
        d = fmin(d, n - d); /* circular distance on the DFT grid */
        if (d < 2.0)
            return true;
        leak += acc[i].amplitude * hann_envelope(d, s->n_samples);
    }
    return c->amplitude < 2.0 * leak;
}

typedef struct candidate {
    size_t bin;
    double raw; /* amplitude read at the bin */
} candidate;

static int by_raw_desc(const void *pa, const void *pb)
{
    const candidate *a = pa, *b = pb;
    return (a->raw < b->raw) - (a->raw > b->raw);
}

static int by_amplitude_desc(const void *pa, const void *pb)
{
    const rd_spectral_peak *a = pa, *b = pb;
    return (a->amplitude < b->amplitude) - (a->amplitude > b->amplitude);
}

static size_t collect_candidates(const rd_spectrum *s, candidate *cand)
{
    size_t nc = 0;
    for (size_t r = 0; r < s->n_bins; r++)
        if (is_local_max(s, r))
            cand[nc++] = (candidate){r, s->amplitude[r]};
    qsort(cand, nc, sizeof *cand, by_raw_desc);
    return nc;
}

static rd_spectral_peak refine(const rd_spectrum *s, size_t r)
{
    double u = refine_offset(s, r);
    rd_spectral_peak p;
    p.bin = r;
    p.frequency = ((double)((long)r - (long)(s->n_bins / 2)) + u) * s->dw;
    p.order = p.frequency / s->omega;
    p.amplitude = s->amplitude[r] / rd_hann_kernel(u / (double)s->pad, s->n_samples);
    return p;
}

static size_t smallest(const rd_spectral_peak *acc, size_t na)
{
    size_t k = 0;
    for (size_t i = 1; i < na; i++)
        if (acc[i].amplitude < acc[k].amplitude)
            k = i;
    return k;
}

/* Refining costs ~100 kernel evaluations, so candidates are refined in order of their raw
 * reading and the scan stops once even the largest possible refined amplitude, raw/kmin with
 * kmin the worst scalloping K(1/(2 pad)), cannot enter the list. */
static size_t select_peaks(const rd_spectrum *s, const candidate *cand, size_t nc, size_t max_peaks,
                           double floor_rel, rd_spectral_peak *acc)
{
    double kmin = rd_hann_kernel(0.5 / (double)s->pad, s->n_samples);
    double top = nc ? refine(s, cand[0].bin).amplitude : 0.0;
    size_t na = 0, low = 0;
    for (size_t i = 0; i < nc; i++) {
        double bound = cand[i].raw / kmin;
        if (bound <= floor_rel * top || (na == max_peaks && bound <= acc[low].amplitude))
            break;
        rd_spectral_peak p = refine(s, cand[i].bin);
        if (p.amplitude <= floor_rel * top || masked(&p, acc, na, s))
            continue;
        if (na < max_peaks)
            acc[na++] = p;
        else if (p.amplitude > acc[low].amplitude)
            acc[low] = p;
        low = smallest(acc, na);
    }
    qsort(acc, na, sizeof *acc, by_amplitude_desc);
    return na;
}

int rd_spectrum_peaks(const rd_spectrum *s, size_t max_peaks, double floor_rel,
                      rd_spectral_peak *peaks, size_t *n_peaks)
{
    if (!s || !s->amplitude || s->n_bins < RD_SPECTRUM_MIN_SAMPLES || !n_peaks ||
        (max_peaks > 0 && !peaks))
        return RD_EINVAL;
    *n_peaks = 0;
    if (max_peaks == 0)
        return RD_OK;
    if (!(floor_rel > 0.0))
        floor_rel = 1e-9;
    /* Two local maxima are never adjacent, so there are at most n_bins/2. */
    candidate *cand = malloc((s->n_bins / 2 + 1) * sizeof *cand);
    if (!cand)
        return RD_ENOMEM;
    size_t nc = collect_candidates(s, cand);
    *n_peaks = select_peaks(s, cand, nc, max_peaks, floor_rel, peaks);
    free(cand);
    return RD_OK;
}
