/* sampling.c - xoshiro256**, splitmix64, AS 241 and Latin hypercubes
 * (sampling.h). */
#include "solvers/sampling.h"

#include <math.h>
#include <stdlib.h>

#include "base/rd_status.h"

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

void rd_rng_seed(rd_rng *r, uint64_t seed)
{
    for (int k = 0; k < 4; k++)
        r->s[k] = splitmix64(&seed);
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

uint64_t rd_rng_next(rd_rng *r)
{
    uint64_t *s = r->s;
    uint64_t out = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return out;
}

double rd_rng_uniform(rd_rng *r)
{
    return ((double)(rd_rng_next(r) >> 11) + 0.5) * 0x1.0p-53;
}

uint64_t rd_rng_below(rd_rng *r, uint64_t n)
{
    /* accept x below the largest multiple of n that fits in 2^64 */
    uint64_t lim = UINT64_MAX - UINT64_MAX % n, x;
    do
        x = rd_rng_next(r);
    while (x >= lim);
    return x % n;
}

/* Horner's rule for the degree-7 polynomials of AS 241. */
static double poly7(const double *c, double x)
{
    double v = c[7];
    for (int k = 6; k >= 0; k--)
        v = v * x + c[k];
    return v;
}

double rd_norm_quantile(double p)
{
    /* AS 241 coefficients, Wichura (1988), Table of PPND16: |q| <= 0.425 ... */
    static const double a[8] = {3.3871328727963666080e0,  1.3314166789178437745e+2,
                                1.9715909503065514427e+3, 1.3731693765509461125e+4,
                                4.5921953931549871457e+4, 6.7265770927008700853e+4,
                                3.3430575583588128105e+4, 2.5090809287301226727e+3};
    static const double b[8] = {1.0,
                                4.2313330701600911252e+1,
                                6.8718700749205790830e+2,
                                5.3941960214247511077e+3,
                                2.1213794301586595867e+4,
                                3.9307895800092710610e+4,
                                2.8729085735721942674e+4,
                                5.2264952788528545610e+3};
    /* ... r = sqrt(-log(min(p, 1-p))) <= 5 ... */
    static const double c[8] = {1.42343711074968357734e0,  4.63033784615654529590e0,
                                5.76949722146069140550e0,  3.64784832476320460504e0,
                                1.27045825245236838258e0,  2.41780725177450611770e-1,
                                2.27238449892691845833e-2, 7.74545014278341407640e-4};
    static const double d[8] = {1.0,
                                2.05319162663775882187e0,
                                1.67638483018380384940e0,
                                6.89767334985100004550e-1,
                                1.48103976427480074590e-1,
                                1.51986665636164571966e-2,
                                5.47593808499534494600e-4,
                                1.05075007164441684324e-9};
    /* ... and r > 5 (the far tails, p < 1.4e-11) */
    static const double e[8] = {6.65790464350110377720e0,  5.46378491116411436990e0,
                                1.78482653991729133580e0,  2.96560571828504891230e-1,
                                2.65321895265761230930e-2, 1.24266094738807843860e-3,
                                2.71155556874348757815e-5, 2.01033439929228813265e-7};
    static const double f[8] = {1.0,
                                5.99832206555887937690e-1,
                                1.36929880922735805310e-1,
                                1.48753612908506148525e-2,
                                7.86869131145613259100e-4,
                                1.84631831751005468180e-5,
                                1.42151175831644588870e-7,
                                2.04426310338993978564e-15};
    if (!(p >= 0 && p <= 1))
        return NAN;
    if (p == 0)
        return -INFINITY;
    if (p == 1)
        return INFINITY;
    double q = p - 0.5;
    if (fabs(q) <= 0.425) {
        double r = 0.180625 - q * q;
        return q * poly7(a, r) / poly7(b, r);
    }
    double r = sqrt(-log(q < 0 ? p : 1 - p)), x;
    if (r <= 5) {
        r -= 1.6;
        x = poly7(c, r) / poly7(d, r);
    } else {
        r -= 5;
        x = poly7(e, r) / poly7(f, r);
    }
    return q < 0 ? -x : x;
}

int rd_lhs(rd_rng *r, size_t n, size_t d, double *u)
{
    size_t *perm = malloc((n + 1) * sizeof(*perm));
    if (!perm)
        return RD_ENOMEM;
    for (size_t j = 0; j < d; j++) {
        for (size_t i = 0; i < n; i++)
            perm[i] = i;
        for (size_t i = n; i > 1; i--) { /* Fisher-Yates: swap i-1 with a uniform k <= i-1 */
            size_t k = (size_t)rd_rng_below(r, i), t = perm[i - 1];
            perm[i - 1] = perm[k];
            perm[k] = t;
        }
        for (size_t i = 0; i < n; i++) {
            /* perm + U may round up to perm + 1: keep u inside its stratum */
            double hi = ((double)perm[i] + 1) / (double)n,
                   v = ((double)perm[i] + rd_rng_uniform(r)) / (double)n;
            u[i * d + j] = v < hi ? v : nextafter(hi, 0);
        }
    }
    free(perm);
    return RD_OK;
}
