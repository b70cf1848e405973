/* timoshenko.h - Timoshenko rotor element and rigid disc (physics-spec §3).
 *
 * Pure physics. Per plane the element DOFs are [w_a, w'_a, w_b, w'_b] with
 * w = x (plane 1) or y (plane 2) and w' = dw/dz (a slope). The same matrices
 * serve both planes; the gyroscopic coupling is
 *     M q1'' + omega J q2' + K q1 = Q1,   M q2'' - omega J q1' + K q2 = Q2
 * with q1 = x-plane DOFs, q2 = y-plane DOFs (spin positive from +x to +y).
 */
#ifndef RD_TIMOSHENKO_H
#define RD_TIMOSHENKO_H

typedef struct rd_timo_section {
    double length;    /* element length l [m] > 0 */
    double d_outer;   /* outer diameter [m] > 0 */
    double d_inner;   /* inner diameter [m], 0 <= d_inner < d_outer */
    double E;         /* Young's modulus [Pa] > 0 */
    double poisson;   /* nu, 0 <= nu < 0.5 */
    double rho;       /* density [kg/m^3] >= 0 */
    double kappa;     /* shear coefficient (> 0); <= 0 selects Cowper's value */
    double G;         /* shear modulus [Pa] > 0, used instead of poisson (then nu = E/(2G) - 1
                         only enters Cowper's kappa and is not range-checked); 0: from poisson */
    double d_outer_b; /* tapered element: outer diameter at end b [m] (d_outer is at end a);
                         0: uniform (d_outer, d_inner all along) */
    double d_inner_b; /* tapered element: inner diameter at end b [m], < d_outer_b */
} rd_timo_section;

typedef struct rd_timo_element {
    double K[4][4]; /* stiffness [N/m, N, N m] */
    double M[4][4]; /* translational + rotary inertia, m_e + j_e/2 [kg, kg m, kg m^2] */
    double J[4][4]; /* gyroscopic matrix j_e (multiplied by omega) [kg m^2 ...] */
    double phi;     /* shear parameter 12 E I / (kappa G A l^2) */
    double mass;    /* rho A l [kg] (the integral of rho A(z) when tapered) */
    double load[4]; /* consistent weight load per unit gravity, the integral of rho A N_w
                       [kg, kg m, kg, kg m]; mass [1/2, l/12, 1/2, -l/12] when uniform */
    double rhoA[3]; /* rho A(s) = rhoA[0] + rhoA[1] s + rhoA[2] s^2, s from end a
                       [kg/m, kg/m^2, kg/m^3] (for the internal loads) */
} rd_timo_element;

/* rd_timoshenko_cowper - Cowper's shear coefficient of a circular tube with
 * diameter ratio m = d_inner/d_outer: 6(1+nu)(1+m^2)^2 /
 * ((7+6nu)(1+m^2)^2 + (20+12nu) m^2); solid (m = 0): 6(1+nu)/(7+6nu). */
double rd_timoshenko_cowper(double poisson, double diameter_ratio);

/* rd_timoshenko_element - element matrices of physics-spec §3 (Nelson 1980).
 * A uniform section has the closed forms; a tapered one (d_outer_b > 0:
 * diameters linear in z) the same shape functions, at the element's mean
 * shear parameter, integrated against A(z), I(z) and kappa G A(z) by 5-point
 * Gauss-Legendre quadrature (docs/shaft.md §3). Returns 0, or -1 when the
 * section is not physical (then e is untouched). */
int rd_timoshenko_element(const rd_timo_section *s, rd_timo_element *e);

/* rd_disc_properties - rigid disc of diameter d, width w, density rho, bore
 * d_inner: mass [kg], diametral Id = m (3 (r^2 + r_i^2) + w^2)/12 and polar
 * Ip = m (r^2 + r_i^2)/2 [kg m^2]. Returns 0 or -1 if not physical. */
int rd_disc_properties(double d, double w, double rho, double d_inner, double *mass, double *Id,
                       double *Ip);

#endif
