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
    return isfinite(s->length) && s->length > 0.0 && isfinite(s->d_outer) && s->d_outer > 0.0 &&
           isfinite(s->d_inner) && s->d_inner >= 0.0 && s->d_inner < s->d_outer && isfinite(s->E) &&
           s->E > 0.0 && isfinite(s->poisson) && s->poisson >= 0.0 && s->poisson < 0.5 &&
           isfinite(s->rho) && s->rho >= 0.0 && isfinite(s->kappa);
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

int rd_timoshenko_element(const rd_timo_section *s, rd_timo_element *e)
{
    assert(s != NULL && e != NULL);
    if (!section_ok(s))
        return -1;
    const double ro = s->d_outer, ri = s->d_inner, l = s->length;
    const double A = RD_PI * (ro * ro - ri * ri) / 4.0;
    const double Ia = RD_PI * (ro * ro * ro * ro - ri * ri * ri * ri) / 64.0;
    const double G = s->E / (2.0 * (1.0 + s->poisson));
    const double kappa = s->kappa > 0.0 ? s->kappa : rd_timoshenko_cowper(s->poisson, ri / ro);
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
