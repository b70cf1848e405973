/* mrd_film_table.c - the station table of the time path (mrd_film.h,
 * docs/mrd-model.md §8).
 *
 * A partially cored bilinear station is a function of one number: with
 * lambda = 2 eta s L/(h^2 tau_c) (mrd_film.c, "closed-form stations"),
 *     I_p = tau_c L^2 G(lambda)/(18 h),   p_mid = tau_c L P(lambda)/h,
 * G = Q(U(lambda))/lambda^2 and U = ln R(lambda) from the scaled cubic. G
 * and P are analytic for lambda > lambda_0 = 2/(3 alpha) (R - 1 is linear in
 * lambda - lambda_0 at the boundary, where the cubic's slope is 2/alpha > 0),
 * but vary on the scale lambda - lambda_0 near the boundary (the cubic's
 * slope there is only 2/alpha: R - 1 turns from linear to square-root-like
 * in lambda - lambda_0 at ~1/alpha^2), so the table's variable is
 * x = lambda/lambda_0 - 1 and its nodes are geometric in x. Cubic Hermite
 * interpolation has the classical remainder
 *     f(x) - H(x) = f''''(xi)/4! (x - a)^2 (x - b)^2,  |.| <= f''''(xi) D^4/384
 * on an interval [a, b] of length D (e.g. Burden & Faires, Numerical
 * Analysis, Thm. 3.9). The nodes are RD_MRD_ITAB_SUB equal intervals per
 * octave of x, 2^LO <= x < 2^HI, so D/x <= 1/SUB; G's nearest complex
 * singularity is no closer to x than x itself, so d^4G/dx^4 is of order
 * G/x^4 and the relative error is of one size on every octave (measured:
 * largest in the octaves x ~ 1e-3..1, docs/mrd-model.md §8). rd_mrd_itab_build measures it at every
 * interval midpoint, where (x - a)^2 (x - b)^2 is largest; across one
 * interval f'''' changes by O(D/lambda) = 3 %, so twice the largest midpoint
 * error bounds the error anywhere (the test samples 2e5 points against it).
 * The node values are the exact stations (rd_mrd_station_ip, ~1e-13);
 * x dG/dx = gamma G x/(1 + x) is exact; x dP/dx is a Richardson central
 * difference in ln x (error ~1e-11, P only feeds p_max). Outside the table
 * (x < 2^-36: within 1e-11 of the full-core boundary; x >= 2^40, nearly
 * Newtonian) the stations are solved exactly.
 */
#include "models/mrd_film.h"

#include <math.h>
#include <stddef.h>

#define OCTAVES (RD_MRD_ITAB_HI - RD_MRD_ITAB_LO)
#define NODES ((size_t)OCTAVES * RD_MRD_ITAB_SUB + 1)

size_t rd_mrd_itab_size(const rd_mrd_params *p)
{
    return p->station_table && p->law == RD_CONST_BILINEAR ? 4 * NODES : 0;
}

/* One exact station at x = lambda/lambda_0 - 1 (G, gamma, P), by
 * rd_mrd_station_ip on f's exact path at h = c and tau_y = 1e4 Pa (any
 * values: the scaling is exact up to round-off). */
static void exact(const rd_mrd_film *f, double x, double *G, double *gamma, double *P)
{
    const double h = f->p.clearance, ty = 1e4, L = f->p.length;
    const double tc = ty * f->p.core_ratio / (f->p.core_ratio - 1.0);
    double lam = f->itab.lam0 * (1.0 + x), pm = 0.0, g = 1.0;
    double ip = rd_mrd_station_ip(f, h, lam * h * h * tc / (2.0 * f->p.viscosity * L), ty, &pm, &g);
    *G = 18.0 * h * ip / (tc * L * L);
    *P = pm * h / (tc * L);
    if (gamma)
        *gamma = g;
}

static double P_at(const rd_mrd_film *f, double x)
{
    double G, P;
    exact(f, x, &G, NULL, &P);
    return P;
}

/* x dP/dx: central differences in ln x at steps d and d/2, Richardson-
 * combined (truncation O(d^4) ~ 1e-12, round-off ~eps/d ~ 1e-13). */
static double x_dP(const rd_mrd_film *f, double x)
{
    const double d = 1e-3;
    double D1 = (P_at(f, x * exp(d)) - P_at(f, x * exp(-d))) / (2.0 * d);
    double D2 = (P_at(f, x * exp(0.5 * d)) - P_at(f, x * exp(-0.5 * d))) / d;
    return (4.0 * D2 - D1) / 3.0;
}

static double node_x(size_t i)
{
    size_t k = i / RD_MRD_ITAB_SUB, j = i % RD_MRD_ITAB_SUB;
    return ldexp(1.0 + (double)j / RD_MRD_ITAB_SUB, (int)k + RD_MRD_ITAB_LO);
}

void rd_mrd_itab_build(rd_mrd_film *f, double *mem)
{
    rd_mrd_itab *t = &f->itab;
    t->node = NULL; /* the exact stations below must not see a half-built table */
    t->lam0 = 2.0 / (3.0 * f->p.core_ratio), t->inv_lam0 = 1.0 / t->lam0;
    t->x_lo = ldexp(1.0, RD_MRD_ITAB_LO), t->x_hi = ldexp(1.0, RD_MRD_ITAB_HI);
    for (int j = 0; j <= RD_MRD_ITAB_SUB; j++)
        t->rel[j] = 1.0 / (RD_MRD_ITAB_SUB + j);
    for (size_t i = 0; i < NODES; i++) {
        double x = node_x(i), G, g, P;
        exact(f, x, &G, &g, &P);
        double *n = mem + 4 * i;
        n[0] = G, n[1] = g * G * x / (1.0 + x), n[2] = P, n[3] = x_dP(f, x);
    }
    t->node = mem;
    t->err_ip = t->err_pm = 0.0;
    for (size_t i = 0; i + 1 < NODES; i++) {
        double x = 0.5 * (node_x(i) + node_x(i + 1)), G, P, Ge, Pe, g;
        rd_mrd_itab_eval(t, x, &G, &g, &P);
        exact(f, x, &Ge, NULL, &Pe);
        t->err_ip = fmax(t->err_ip, fabs(G / Ge - 1.0));
        t->err_pm = fmax(t->err_pm, fabs(P / Pe - 1.0));
    }
}

bool rd_mrd_itab_eval(const rd_mrd_itab *t, double x, double *G, double *gamma, double *P)
{
    if (!(x >= t->x_lo && x < t->x_hi))
        return false;
    int e;
    double m = frexp(x, &e); /* x = m 2^e, m in [1/2, 1) */
    double u = (2.0 * m - 1.0) * RD_MRD_ITAB_SUB;
    int j = (int)u;
    double th = u - j, th2 = th * th, th3 = th2 * th;
    size_t i = (size_t)(e - 1 - RD_MRD_ITAB_LO) * RD_MRD_ITAB_SUB + (size_t)j;
    const double *a = t->node + 4 * i, *b = a + 4;
    double ra = t->rel[j], rb = t->rel[j + 1]; /* D/x_a, D/x_b */
    /* the Hermite basis on [0, 1] and its derivative (d01 = -d00) */
    double h00 = 2 * th3 - 3 * th2 + 1, h10 = th3 - 2 * th2 + th, h01 = 3 * th2 - 2 * th3,
           h11 = th3 - th2;
    double ga = a[0], gb = b[0], sa = ra * a[1], sb = rb * b[1];
    *G = h00 * ga + h10 * sa + h01 * gb + h11 * sb;
    if (gamma) { /* lambda dG/dlambda = (1 + x) dG/dx, x/D = SUB + j + th */
        double d00 = 6 * th2 - 6 * th, d10 = 3 * th2 - 4 * th + 1, d11 = 3 * th2 - 2 * th;
        double xdg = (RD_MRD_ITAB_SUB + j + th) * (d00 * (ga - gb) + d10 * sa + d11 * sb);
        *gamma = (1.0 + x) / x * xdg / *G;
    }
    if (P)
        *P = h00 * a[2] + h10 * ra * a[3] + h01 * b[2] + h11 * rb * b[3];
    return true;
}
