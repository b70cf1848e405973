/* modal_band.c - banded complex LU for the n x n matrices s2 M + s1 C(omega) + K: the
 * quadratic pencil P(lambda) = lambda^2 M + lambda C + K, whose null vectors are the
 * displacement eigenvectors (found by inverse iteration once lambda is known), and the
 * dynamic stiffness K - w^2 M + i w C of the unbalance response (docs/modal.md, "Speed").
 *
 * The engine's DOF order makes M, K, C0 and G banded (an element couples neighbouring
 * nodes only); dense input just has kl = ku = n - 1 and this is plain Gaussian
 * elimination with partial pivoting, the algorithm of zgetrf, with the same pivots.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "solvers/modal_impl.h"
#include "base/rd_status.h"

/* Infinity norm (largest row sum of |a_ij|) of an n x n row-major matrix; 0 for NULL. */
static double norm_inf(const double *a, int n)
{
    double big = 0.0;
    for (int i = 0; a && i < n; ++i) {
        double s = 0.0;
        for (int j = 0; j < n; ++j)
            s += fabs(a[(size_t)i * n + j]);
        big = fmax(big, s);
    }
    return big;
}

/* Widen *kl, *ku to cover the non-zeros of a (NULL: nothing). */
static void widen(const double *a, int n, int *kl, int *ku)
{
    for (int i = 0; a && i < n; ++i)
        for (int j = 0; j < n; ++j) {
            if (a[(size_t)i * n + j] == 0.0)
                continue;
            if (i - j > *kl)
                *kl = i - j;
            if (j - i > *ku)
                *ku = j - i;
        }
}

int rd_band_alloc(rd_band *b, const rd_modal_system *sys)
{
    int n = sys->n;
    memset(b, 0, sizeof(*b));
    b->n = n;
    widen(sys->M, n, &b->kl, &b->ku);
    widen(sys->K, n, &b->kl, &b->ku);
    widen(sys->C0, n, &b->kl, &b->ku);
    widen(sys->G, n, &b->kl, &b->ku);
    widen(sys->K1, n, &b->kl, &b->ku);
    if (sys->at_speed) /* entries may appear at other speeds: the full band */
        b->kl = b->ku = n - 1;
    b->nm = norm_inf(sys->M, n);
    b->nk = norm_inf(sys->K, n);
    b->nc0 = norm_inf(sys->C0, n);
    b->ng = norm_inf(sys->G, n);
    b->a = malloc(sizeof(double complex) * (size_t)n * (size_t)n);
    b->piv = malloc(sizeof(int) * (size_t)n);
    b->x = malloc(sizeof(double complex) * (size_t)n);
    if (!b->a || !b->piv || !b->x) {
        rd_band_free(b);
        return RD_ENOMEM;
    }
    return RD_OK;
}

void rd_band_free(rd_band *b)
{
    free(b->a);
    free(b->piv);
    free(b->x);
    memset(b, 0, sizeof(*b));
}

/* Last column row i of the factors can touch: the band plus kl fill diagonals of U. */
static int last_col(const rd_band *b, int i)
{
    int j = i + b->kl + b->ku;
    return j < b->n ? j : b->n - 1;
}

void rd_band_fill(rd_band *b, const rd_modal_system *sys, double omega, double complex s2,
                  double complex s1)
{
    int n = b->n;
    for (int i = 0; i < n; ++i) {
        int j0 = i - b->kl > 0 ? i - b->kl : 0, j1 = last_col(b, i);
        double complex *row = b->a + (size_t)i * n;
        for (int j = j0; j <= j1; ++j) {
            size_t ij = (size_t)i * n + j;
            if (j > i + b->ku) {
                row[j] = 0.0; /* room for the fill-in of the row exchanges */
                continue;
            }
            double c = (sys->C0 ? sys->C0[ij] : 0.0) + (sys->G ? omega * sys->G[ij] : 0.0);
            const double k = sys->K[ij] + (sys->K1 ? omega * sys->K1[ij] : 0.0);
            row[j] = s2 * sys->M[ij] + s1 * c + k;
        }
    }
}

static double cabs1(double complex z)
{
    return fabs(creal(z)) + fabs(cimag(z));
}

int rd_band_factor(rd_band *b, double tiny)
{
    int n = b->n;
    bool singular = false;
    for (int k = 0; k < n; ++k) {
        int r1 = k + b->kl < n ? k + b->kl : n - 1, c1 = last_col(b, k), p = k;
        double big = cabs1(b->a[(size_t)k * n + k]);
        for (int i = k + 1; i <= r1; ++i)
            if (cabs1(b->a[(size_t)i * n + k]) > big) {
                big = cabs1(b->a[(size_t)i * n + k]);
                p = i;
            }
        b->piv[k] = p;
        if (p != k)
            for (int j = k; j <= c1; ++j) {
                double complex t = b->a[(size_t)k * n + j];
                b->a[(size_t)k * n + j] = b->a[(size_t)p * n + j];
                b->a[(size_t)p * n + j] = t;
            }
        double complex *rk = b->a + (size_t)k * n;
        if (big == 0.0) {
            singular = true; /* exactly singular: inverse iteration perturbs the pivot */
            rk[k] = tiny;
            if (tiny == 0.0)
                continue;
        }
        double complex inv = 1.0 / rk[k];
        for (int i = k + 1; i <= r1; ++i) {
            double complex *ri = b->a + (size_t)i * n, l = ri[k] * inv;
            ri[k] = l;
            if (l != 0.0)
                for (int j = k + 1; j <= c1; ++j)
                    ri[j] -= l * rk[j];
        }
    }
    return singular && tiny == 0.0 ? RD_ESOLVER : RD_OK;
}

void rd_band_solve(const rd_band *b, double complex *x)
{
    int n = b->n;
    for (int k = 0; k < n; ++k) { /* L y = P x */
        int r1 = k + b->kl < n ? k + b->kl : n - 1, p = b->piv[k];
        double complex t = x[p];
        x[p] = x[k];
        x[k] = t;
        for (int i = k + 1; i <= r1 && t != 0.0; ++i)
            x[i] -= b->a[(size_t)i * n + k] * t;
    }
    for (int i = n - 1; i >= 0; --i) { /* U x = y */
        const double complex *ri = b->a + (size_t)i * n;
        double complex s = x[i];
        for (int j = i + 1, c1 = last_col(b, i); j <= c1; ++j)
            s -= ri[j] * x[j];
        x[i] = s / ri[i];
    }
}

/* Deterministic start vector number seed: entries of a fixed linear congruential
 * sequence in (-1, 1) + i (-1, 1), generic with respect to any eigenvector. */
static void start_vector(int n, int seed, double complex *v)
{
    unsigned long s = 2654435761ul * (unsigned long)(seed + 1) + 12345ul;
    for (int i = 0; i < n; ++i) {
        double p[2];
        for (int k = 0; k < 2; ++k) {
            s = (s * 6364136223846793005ul + 1442695040888963407ul) & 0xfffffffffffful;
            p[k] = 2.0 * (double)(s >> 16) / 4294967296.0 - 1.0;
        }
        v[i] = p[0] + I * p[1];
    }
}

static double norm2(int n, const double complex *v)
{
    double s = 0.0;
    for (int i = 0; i < n; ++i)
        s += creal(v[i] * conj(v[i]));
    return sqrt(s);
}

/* v -= sum_k (u_k^H v / u_k^H u_k) u_k over the north vectors u (n each). */
static void orthogonalise(int n, double complex *v, const double complex *u, int north)
{
    for (int k = 0; k < north; ++k) {
        const double complex *uk = u + (size_t)k * n;
        double complex d = 0.0;
        double uu = 0.0;
        for (int i = 0; i < n; ++i) {
            d += conj(uk[i]) * v[i];
            uu += creal(conj(uk[i]) * uk[i]);
        }
        if (uu > 0.0)
            for (int i = 0; i < n; ++i)
                v[i] -= (d / uu) * uk[i];
    }
}

/* Inverse-iteration solves: lambda from the QR algorithm is exact to a backward error of
 * ~eps ||A||, so one solve from a generic start already amplifies the null direction by
 * ~1/eps; a neighbour at relative distance g >= 1e-8 (closer ones are a cluster,
 * orthogonalised) is damped by <= 1e-13/g per solve, below rounding after three. */
#define RD_INVIT_SOLVES 3

int rd_pencil_vector(rd_band *b, const rd_modal_system *sys, double omega, double complex lambda,
                     const double complex *orth, int north, int seed, double complex *v)
{
    int n = b->n;
    double al = cabs(lambda);
    double pnorm = al * al * b->nm + al * (b->nc0 + fabs(omega) * b->ng) + b->nk;
    rd_band_fill(b, sys, omega, lambda * lambda, lambda);
    /* an exactly zero pivot (lambda exact in floating point) becomes eps ||P||: the
     * standard inverse-iteration perturbation, harmless for the direction */
    int rc = rd_band_factor(b, DBL_EPSILON * (pnorm > 0.0 ? pnorm : 1.0));
    if (rc != RD_OK)
        return rc;
    start_vector(n, seed, v);
    for (int it = 0; it < RD_INVIT_SOLVES; ++it) {
        orthogonalise(n, v, orth, north);
        double s = norm2(n, v);
        if (!(s > 0.0) || !isfinite(s))
            return RD_ESOLVER;
        for (int i = 0; i < n; ++i)
            v[i] /= s;
        rd_band_solve(b, v);
    }
    orthogonalise(n, v, orth, north);
    double s = norm2(n, v);
    if (!(s > 0.0) || !isfinite(s))
        return RD_ESOLVER;
    for (int i = 0; i < n; ++i)
        v[i] /= s;
    return RD_OK;
}
