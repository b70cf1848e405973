/* spectrum.h - whirl spectrum of an orbit z = x + i y (netlist-schema §7 `spectrum`,
 * physics-spec §6 item 5).
 *
 * Pure numerics on arrays of samples: no engine types. The complex signal z(t_k), t_k = k dt,
 * k = 0..n-1, is multiplied by a periodic Hann window w_k = (1 - cos(2 pi k/n))/2, zero padded
 * to nfft = pad * n and transformed with FFTW (forward sign e^{-i w t}). Amplitudes are divided
 * by the window's coherent gain sum(w) = n/2, so a pure whirl z = A e^{i w t} on a bin reads
 * amplitude A at +w (forward whirl) and z = A e^{-i w t} reads A at -w (backward whirl). An
 * elliptical orbit x = a cos wt, y = b sin wt reads (a + b)/2 at +w and |a - b|/2 at -w.
 *
 * Between bins the Hann main lobe scallops the reading (down to 0.85 A half-way); the dominant
 * components of rd_spectrum_peaks() undo this by inverting the exact finite-n Hann kernel (see
 * docs/postprocessing.md), which recovers a single tone's frequency and amplitude to round-off.
 *
 * FFTW's planner is not thread-safe; plan creation and destruction are serialised by a mutex
 * inside spectrum.c, so the functions below may be called from several threads.
 */
#ifndef RD_SPECTRUM_H
#define RD_SPECTRUM_H

#include <stdbool.h>
#include <stddef.h>

#define RD_SPECTRUM_MIN_SAMPLES 8 /* fewer samples cannot hold a Hann main lobe */
#define RD_SPECTRUM_MAX_PAD 64    /* zero-padding factors above this buy nothing */

typedef struct rd_spectrum_opts {
    unsigned pad;     /* zero-padding factor, nfft = pad * n; 0 or 1 = none [1] */
    bool remove_mean; /* subtract the mean of z before windowing (drops the static offset) */
} rd_spectrum_opts;

typedef struct rd_spectrum {
    size_t n_samples;  /* n, samples of the steady window */
    size_t n_bins;     /* nfft = pad * n, rows of the arrays below */
    unsigned pad;      /* zero-padding factor used */
    double dt;         /* sample interval [s] */
    double omega;      /* spin speed the orders refer to [rad/s] */
    double dw;         /* bin spacing 2 pi/(nfft dt) [rad/s] */
    double *frequency; /* [n_bins] ascending, negative = backward whirl [rad/s] (owned) */
    double *order;     /* [n_bins] frequency/omega (owned) */
    double *amplitude; /* [n_bins] window-corrected whirl radius at the bin [m] (owned) */
    char why[128];     /* reason of the last RD_EINVAL / RD_ENOMEM, "" on success */
} rd_spectrum;

typedef struct rd_spectral_peak {
    double frequency; /* refined frequency [rad/s], negative = backward */
    double order;     /* frequency/omega */
    double amplitude; /* refined whirl radius [m] */
    size_t bin;       /* row of the local maximum in the rd_spectrum arrays */
} rd_spectral_peak;

/* rd_spectrum_compute - Hann-windowed, amplitude-corrected spectrum of z = x + i y.
 *
 * x, y: n samples each [m] at the fixed interval dt [s] > 0 over the steady window;
 * n >= RD_SPECTRUM_MIN_SAMPLES. omega: spin speed [rad/s] > 0 for the order column.
 * opts: NULL for the defaults (no padding, mean kept). out: filled on success with arrays the
 * analysis writes as the CSV `frequency[rad/s],order,amplitude[m]`, rows in ascending
 * frequency from -pi/dt; the caller releases them with rd_spectrum_free().
 *
 * Returns RD_OK; RD_EINVAL for n too small, a non-finite sample, dt or omega <= 0 or non-finite,
 * pad > RD_SPECTRUM_MAX_PAD or an nfft that overflows (out->why says which); RD_ENOMEM when an
 * allocation or the FFTW plan fails. On error out holds no memory (arrays NULL). */
int rd_spectrum_compute(const double *x, const double *y, size_t n, double dt, double omega,
                        const rd_spectrum_opts *opts, rd_spectrum *out);

/* rd_spectrum_free - release the arrays of s and zero it; NULL or a zeroed s is a no-op. */
void rd_spectrum_free(rd_spectrum *s);

/* rd_spectrum_peaks - the dominant components: up to max_peaks largest local maxima of
 * s->amplitude, largest first.
 *
 * Each local maximum is refined by inverting the Hann kernel on its two neighbours (frequency)
 * and dividing out the kernel at the refined offset (amplitude). A maximum is dropped when it
 * lies inside the main lobe (< 2 native bins) of a larger accepted peak, or below twice the
 * summed Hann leakage envelopes (-> 1/(pi d (d^2 - 1)) at d native bins) of the accepted peaks
 * (leakage, not a tone), or below floor_rel times the largest one (floor_rel <= 0: 1e-9, the FFT
 * round-off level). peaks: caller's array of max_peaks entries; *n_peaks receives the count.
 *
 * Returns RD_OK (possibly with *n_peaks = 0 for an all-zero signal), RD_EINVAL for a NULL or
 * empty spectrum or NULL outputs, RD_ENOMEM. */
int rd_spectrum_peaks(const rd_spectrum *s, size_t max_peaks, double floor_rel,
                      rd_spectral_peak *peaks, size_t *n_peaks);

/* rd_hann_kernel - |sum_k w_k e^{-i 2 pi d k/n}| / (n/2): the periodic Hann window's normalised
 * response at d native bins (fractional) from a tone, exact for finite n (1 at d = 0, 0.5 at
 * d = 1, 0 at integers |d| >= 2). Exposed for tests and for leakage bounds. */
double rd_hann_kernel(double d, size_t n);

#endif
