/* sampling.h - the random numbers and sampling designs of a study
 * (docs/studies.md): a specified generator and inverse-CDF transforms, so a
 * study's points depend on its seed only, not on the platform, the C library's
 * rand() or the number of processes.
 *
 * Generator: xoshiro256** (Blackman and Vigna, "Scrambled linear
 * pseudorandom number generators", ACM TOMS 47(4), 2021), its 256-bit state
 * filled from the 64-bit seed by splitmix64 (Steele, Lea and Flood, OOPSLA
 * 2014), as its authors recommend. Uniforms are the top 53 bits, shifted by
 * half a unit so that u is in the open interval (0, 1).
 *
 * Normal quantile: Wichura's algorithm AS 241 (PPND16, Applied Statistics
 * 37(3), 1988, 477-484), relative accuracy about 1e-16, from three rational
 * approximations; only sqrt and log of the C library are used. */
#ifndef RD_SAMPLING_H
#define RD_SAMPLING_H

#include <stddef.h>
#include <stdint.h>

typedef struct rd_rng {
    uint64_t s[4];
} rd_rng;

/* rd_rng_seed - the state of xoshiro256** for seed (any value), by splitmix64. */
void rd_rng_seed(rd_rng *r, uint64_t seed);

/* rd_rng_next - the next 64-bit output of xoshiro256**. */
uint64_t rd_rng_next(rd_rng *r);

/* rd_rng_uniform - a uniform number in (0, 1): ((x >> 11) + 0.5) 2^-53. */
double rd_rng_uniform(rd_rng *r);

/* rd_rng_below - a uniform integer in [0, n) (n >= 1), by rejection of the
 * top 64-bit remainder so that every value is equally likely. */
uint64_t rd_rng_below(rd_rng *r, uint64_t n);

/* rd_norm_quantile - the standard normal quantile Phi^-1(p) for p in (0, 1)
 * (AS 241); -inf / +inf at p = 0 / 1, NaN outside [0, 1]. */
double rd_norm_quantile(double p);

/* rd_lhs - a Latin hypercube of n points in d dimensions: u[i*d + j] in
 * (0, 1), with exactly one point in each of the n strata [k/n, (k+1)/n) of
 * every dimension j: u = (perm_j[i] + U)/n with perm_j a uniform random
 * permutation (Fisher-Yates) and U uniform. Draws in the order: for each j,
 * the permutation, then the n offsets. RD_OK or RD_ENOMEM. */
int rd_lhs(rd_rng *r, size_t n, size_t d, double *u);

#endif
