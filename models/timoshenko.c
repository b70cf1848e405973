/* timoshenko.c - Timoshenko rotor element and rigid disc (physics-spec §3).
 *
 * The element matrices are the shear-deformable cubic ones of Nelson (1980)
 * as restated in physics-spec §3 (m4 restored, m10 with the sign of the
 * (2,4) entry made explicit). Per plane the DOFs are [w_a, w'_a, w_b, w'_b].
 */
#include "models/timoshenko.h"

#include <assert.h>
#include <math.h>
#include <stddef.h>

#define RD_PI 3.14159265358979323846

double rd_timoshenko_cowper(double poisson, double diameter_ratio)
{
    const double m2 = diameter_ratio * diameter_ratio;
    const double s = (1.0 + m2) * (1.0 + m2);
    return 6.0 * (1.0 + poisson) * s / ((7.0 + 6.0 * poisson) * s + (20.0 + 12.0 * poisson) * m2);
}

static int section_ok(const rd_timo_section *s)
{
    const int tapered = s->d_outer_b != 0.0;
    const int nu_ok =
        s->G > 0.0 ? isfinite(s->G)
                   : s->G == 0.0 && isfinite(s->poisson) && s->poisson >= 0.0 && s->poisson < 0.5;
    const int taper_ok =
        !tapered || (isfinite(s->d_outer_b) && s->d_outer_b > 0.0 && isfinite(s->d_inner_b) &&
                     s->d_inner_b >= 0.0 && s->d_inner_b < s->d_outer_b);
    return isfinite(s->length) && s->length > 0.0 && isfinite(s->d_outer) && s->d_outer > 0.0 &&
           isfinite(s->d_inner) && s->d_inner >= 0.0 && s->d_inner < s->d_outer && isfinite(s->E) &&
           s->E > 0.0 && nu_ok && taper_ok && isfinite(s->rho) && s->rho >= 0.0 &&
           isfinite(s->kappa);
}

/* The shear modulus of s and the Poisson ratio that goes into Cowper's kappa:
 * G given, nu = E/(2G) - 1 (any value, nu > -1 keeps Cowper's denominators
 * positive); else G = E/(2(1+nu)). */
static double shear_modulus(const rd_timo_section *s, double *nu)
{
    if (s->G > 0.0) {
        *nu = s->E / (2.0 * s->G) - 1.0;
        return s->G;
    }
    *nu = s->poisson;
    return s->E / (2.0 * (1.0 + s->poisson));
}

/* A = f * P for a 4x4 pattern P. */
static void scale4(double A[4][4], double f, const double P[4][4])
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            A[i][j] = f * P[i][j];
}

/* Stiffness k_e of physics-spec §3. */
static void stiffness(double K[4][4], double EI, double l, double phi)
{
    const double a = (4.0 + phi) * l * l, b = (2.0 - phi) * l * l;
    /* clang-format off */
    const double P[4][4] = {{ 12.0,     6.0 * l, -12.0,     6.0 * l},
                            {  6.0 * l, a,        -6.0 * l, b      },
                            {-12.0,    -6.0 * l,  12.0,    -6.0 * l},
                            {  6.0 * l, b,        -6.0 * l, a      }};
    /* clang-format on */
    scale4(K, EI / (l * l * l * (1.0 + phi)), P);
}

/* Translational mass m_e of physics-spec §3 (m1..m6). */
static void trans_mass(double Mt[4][4], double mass, double l, double phi)
{
    const double p2 = phi * phi;
    const double m1 = 13.0 / 35.0 + 7.0 * phi / 10.0 + p2 / 3.0;
    const double m2 = l * (11.0 / 210.0 + 11.0 * phi / 120.0 + p2 / 24.0);
    const double m3 = 9.0 / 70.0 + 3.0 * phi / 10.0 + p2 / 6.0;
    const double m4 = l * (13.0 / 420.0 + 3.0 * phi / 40.0 + p2 / 24.0);
    const double m5 = l * l * (1.0 / 105.0 + phi / 60.0 + p2 / 120.0);
    const double m6 = l * l * (1.0 / 140.0 + phi / 60.0 + p2 / 120.0);
    /* clang-format off */
    const double P[4][4] = {{ m1,  m2,  m3, -m4},
                            { m2,  m5,  m4, -m6},
                            { m3,  m4,  m1, -m2},
                            {-m4, -m6, -m2,  m5}};
    /* clang-format on */
    scale4(Mt, mass / ((1.0 + phi) * (1.0 + phi)), P);
}

/* Gyroscopic matrix j_e of physics-spec §3 (m7..m10); rotary inertia = j_e/2.
 * The (2,4) entry is -m10 with m10 = l^2 (1/30 + phi/6 - phi^2/6). */
static void gyro(double J[4][4], double rhoI, double l, double phi)
{
    const double p2 = phi * phi;
    const double m7 = 6.0 / 5.0;
    const double m8 = l * (1.0 / 10.0 - phi / 2.0);
    const double m9 = l * l * (2.0 / 15.0 + phi / 6.0 + p2 / 3.0);
    const double m10 = l * l * (1.0 / 30.0 + phi / 6.0 - p2 / 6.0);
    /* clang-format off */
    const double P[4][4] = {{ m7,  m8,  -m7,  m8 },
                            { m8,  m9,  -m8, -m10},
                            {-m7, -m8,   m7, -m8 },
                            { m8, -m10, -m8,  m9 }};
    /* clang-format on */
    scale4(J, 2.0 * rhoI / (l * (1.0 + phi) * (1.0 + phi)), P);
}

/* Nelson's (1980) shape functions of the shear-deformable element at
 * x = z/l: deflection N_w and its z-derivative, section rotation N_b and its
 * z-derivative; the shear strain N_w' - N_b is the constant
 * [-phi/l, -phi/2, phi/l, -phi/2] / (1 + phi). */
static void shapes(double x, double l, double phi, double Nw[4], double Nb[4], double dNb[4])
{
    const double c = 1.0 / (1.0 + phi), x2 = x * x, x3 = x2 * x;
    Nw[0] = c * (1.0 - 3.0 * x2 + 2.0 * x3 + phi * (1.0 - x));
    Nw[1] = c * l * (x - 2.0 * x2 + x3 + 0.5 * phi * (x - x2));
    Nw[2] = c * (3.0 * x2 - 2.0 * x3 + phi * x);
    Nw[3] = c * l * (-x2 + x3 + 0.5 * phi * (x2 - x));
    Nb[0] = c * 6.0 * (x2 - x) / l;
    Nb[1] = c * (1.0 - 4.0 * x + 3.0 * x2 + phi * (1.0 - x));
    Nb[2] = c * 6.0 * (x - x2) / l;
    Nb[3] = c * (-2.0 * x + 3.0 * x2 + phi * x);
    dNb[0] = c * 6.0 * (2.0 * x - 1.0) / (l * l);
    dNb[1] = c * (-4.0 + 6.0 * x - phi) / l;
    dNb[2] = c * 6.0 * (1.0 - 2.0 * x) / (l * l);
    dNb[3] = c * (-2.0 + 6.0 * x + phi) / l;
}

/* 5-point Gauss-Legendre on [0, 1]: exact to degree 9, which covers every
 * integrand below for a constant kappa (rho A N_w N_w and rho I N_b N_b have
 * degree 8, E I N_b' N_b' degree 6). */
static const double gx[5] = {0.5 - 0.4530899229693320, 0.5 - 0.2692346550528416, 0.5,
                             0.5 + 0.2692346550528416, 0.5 + 0.4530899229693320};
static const double gw[5] = {0.1184634425280945, 0.2393143352496832, 0.2844444444444444,
                             0.2393143352496832, 0.1184634425280945};

/* The section of a tapered element at x = z/l: A, I and kappa G A. */
static void tapered_at(const rd_timo_section *s, double x, double G, double nu, double *A,
                       double *Ia, double *kGA)
{
    const double ro = s->d_outer + (s->d_outer_b - s->d_outer) * x;
    const double ri = s->d_inner + (s->d_inner_b - s->d_inner) * x;
    const double kappa = s->kappa > 0.0 ? s->kappa : rd_timoshenko_cowper(nu, ri / ro);
    *A = RD_PI * (ro * ro - ri * ri) / 4.0;
    *Ia = RD_PI * (ro * ro * ro * ro - ri * ri * ri * ri) / 64.0;
    *kGA = kappa * G * *A;
}

/* The flexibility of a tapered element clamped at end a, under a force P and a
 * moment Q at end b: (w_b, b_b) = F (P, Q) with
 *     F = [[int (l-z)^2/EI + int 1/kGA, int (l-z)/EI], [int (l-z)/EI, int 1/EI]]
 * (Timoshenko statics, exact for any E I(z), kappa G A(z)), by composite
 * 5-point Gauss over NSUB parts (the integrands 1/d^4 are smooth, not
 * polynomial). *shear = int 1/kGA. */
#define NSUB 4
static void flexibility(const rd_timo_section *s, double G, double nu, double F[2][2],
                        double *shear)
{
    const double l = s->length;
    F[0][0] = F[0][1] = F[1][1] = *shear = 0.0;
    for (int k = 0; k < NSUB; k++)
        for (int g = 0; g < 5; g++) {
            const double x = (k + gx[g]) / NSUB, w = gw[g] * l / NSUB, r = l * (1.0 - x);
            double A, Ia, kGA;
            tapered_at(s, x, G, nu, &A, &Ia, &kGA);
            const double fe = w / (s->E * Ia);
            F[0][0] += r * r * fe;
            F[0][1] += r * fe;
            F[1][1] += fe;
            *shear += w / kGA;
        }
    F[0][0] += *shear;
    F[1][0] = F[0][1];
}

/* The tapered element. Stiffness: K = H^T F^-1 H with H q = (w_b - w_a - l b_a,
 * b_b - b_a) the end-b motion relative to the rigid motion of end a: the exact
 * Timoshenko stiffness of the varying section (Przemieniecki 1968, Theory of
 * Matrix Structural Analysis, ch. 5, the flexibility method); it is Nelson's
 * k_e when the section is uniform. Mass and gyroscopic matrices: M_t = int rho A
 * N_w^T N_w, J = 2 int rho I N_b^T N_b with Nelson's shape functions at the
 * equivalent shear parameter phi = 12 int(1/kGA) / (l^2 int(1/EI)) (the uniform
 * element with the same bending and shear flexibilities), in the manner of the
 * conical element of Greenhill, Bickford and Nelson (1985, J. Vib. Acoust.
 * 107:421). */
static void tapered(const rd_timo_section *s, rd_timo_element *e)
{
    const double l = s->length;
    double nu, G = shear_modulus(s, &nu), F[2][2], S;
    flexibility(s, G, nu, F, &S);
    const double phi = 12.0 * S / (l * l * F[1][1]);
    const double det = F[0][0] * F[1][1] - F[0][1] * F[1][0];
    const double Kb[2][2] = {{F[1][1] / det, -F[0][1] / det}, {-F[1][0] / det, F[0][0] / det}};
    const double H[2][4] = {{-1.0, -l, 1.0, 0.0}, {0.0, -1.0, 0.0, 1.0}};
    double Mt[4][4] = {{0}};
    *e = (rd_timo_element){.phi = phi};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            for (int a = 0; a < 2; a++)
                for (int b = 0; b < 2; b++)
                    e->K[i][j] += H[a][i] * Kb[a][b] * H[b][j];
    for (int g = 0; g < 5; g++) {
        double A, Ia, kGA, Nw[4], Nb[4], dNb[4];
        tapered_at(s, gx[g], G, nu, &A, &Ia, &kGA);
        shapes(gx[g], l, phi, Nw, Nb, dNb);
        const double w = gw[g] * l;
        e->mass += w * s->rho * A;
        for (int i = 0; i < 4; i++) {
            e->load[i] += w * s->rho * A * Nw[i];
            for (int j = 0; j < 4; j++) {
                Mt[i][j] += w * s->rho * A * Nw[i] * Nw[j];
                e->J[i][j] += w * 2.0 * s->rho * Ia * Nb[i] * Nb[j];
            }
        }
    }
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            e->M[i][j] = Mt[i][j] + 0.5 * e->J[i][j];
    const double a0 = s->d_outer, a1 = (s->d_outer_b - s->d_outer) / l;
    const double b0 = s->d_inner, b1 = (s->d_inner_b - s->d_inner) / l;
    e->rhoA[0] = s->rho * RD_PI / 4.0 * (a0 * a0 - b0 * b0);
    e->rhoA[1] = s->rho * RD_PI / 4.0 * 2.0 * (a0 * a1 - b0 * b1);
    e->rhoA[2] = s->rho * RD_PI / 4.0 * (a1 * a1 - b1 * b1);
}

int rd_timoshenko_element(const rd_timo_section *s, rd_timo_element *e)
{
    assert(s != NULL && e != NULL);
    if (!section_ok(s))
        return -1;
    if (s->d_outer_b != 0.0) {
        tapered(s, e);
        return 0;
    }
    const double ro = s->d_outer, ri = s->d_inner, l = s->length;
    const double A = RD_PI * (ro * ro - ri * ri) / 4.0;
    const double Ia = RD_PI * (ro * ro * ro * ro - ri * ri * ri * ri) / 64.0;
    double nu;
    const double G = shear_modulus(s, &nu);
    const double kappa = s->kappa > 0.0 ? s->kappa : rd_timoshenko_cowper(nu, ri / ro);
    const double phi = 12.0 * s->E * Ia / (kappa * G * A * l * l);
    double Mt[4][4];

    stiffness(e->K, s->E * Ia, l, phi);
    trans_mass(Mt, s->rho * A * l, l, phi);
    gyro(e->J, s->rho * Ia, l, phi);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            e->M[i][j] = Mt[i][j] + 0.5 * e->J[i][j];
    e->phi = phi;
    e->mass = s->rho * A * l;
    /* the consistent load of a uniform weight is independent of phi */
    e->load[0] = e->load[2] = e->mass * 0.5;
    e->load[1] = e->mass * (l / 12.0);
    e->load[3] = e->mass * (-l / 12.0);
    e->rhoA[0] = e->mass / l;
    e->rhoA[1] = e->rhoA[2] = 0.0;
    return 0;
}

int rd_disc_properties(double d, double w, double rho, double d_inner, double *mass, double *Id,
                       double *Ip)
{
    assert(mass != NULL && Id != NULL && Ip != NULL);
    if (!(isfinite(d) && d > 0.0 && isfinite(w) && w > 0.0 && isfinite(rho) && rho >= 0.0 &&
          isfinite(d_inner) && d_inner >= 0.0 && d_inner < d))
        return -1;
    const double r = d / 2.0, ri = d_inner / 2.0;
    const double m = rho * RD_PI * (r * r - ri * ri) * w;
    *mass = m;
    *Id = m * (3.0 * (r * r + ri * ri) + w * w) / 12.0;
    *Ip = m * (r * r + ri * ri) / 2.0;
    return 0;
}
