/* quadrature.h - Gauss-Legendre rules (pure numerics for the models layer). */
#ifndef RD_QUADRATURE_H
#define RD_QUADRATURE_H

/* rd_gauss_legendre01 - the n-point Gauss-Legendre rule on [0, 1]: nodes t
 * (ascending) and weights w (n values each, caller-owned, n >= 1), by
 * Newton's method on P_n from Chebyshev-like first guesses (Press et al.,
 * Numerical Recipes, 3rd ed., sec. 4.6). Exact for polynomials of degree
 * 2n - 1; for an integrand analytic in a Bernstein ellipse with semi-axis
 * sum r its error falls like r^(-2n). */
void rd_gauss_legendre01(double *t, double *w, int n);

#endif
