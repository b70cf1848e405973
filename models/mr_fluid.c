/* mr_fluid.c - magnetorheological fluid laws (physics-spec §2.2, §2.9).
 *
 * Yield-stress laws tau_y(H) with their derivatives (field and parameters,
 * for the least-squares fitter) and the simple-shear flow curve of the
 * bilinear / Bingham / Newtonian constitutive laws. Pure libm, SI at the
 * interface; the coefficients keep the units they were fitted in.
 */
#include "models/mr_fluid.h"

#include <assert.h>
#include <math.h>
#include <string.h>

static const char *const rational_names[] = {"a1", "a2", "a3", "a4", "c1", "c2", NULL};
static const char *const power_names[] = {"k", "n", NULL};
static const char *const saturating_names[] = {"tau_sat", "h_sat", NULL};
static const char *const zero_names[] = {NULL};

rd_yield_stress rd_yield_stress_sg_mrf2035(void)
{
    /* physics-spec §2.9, variant R: H in kA/m, tau in kPa, clip on. */
    rd_yield_stress y;
    memset(&y, 0, sizeof y);
    y.law = RD_YIELD_RATIONAL;
    y.field_unit = 1000.0;
    y.stress_unit = 1000.0;
    y.a1 = 0.0297;
    y.a2 = 19.75;
    y.a3 = 1.102e4;
    y.a4 = -2.482e4;
    y.c1 = -22.29;
    y.c2 = 2.601e4;
    y.clip = true;
    return y;
}

/* Field in coefficient units. The laws are even in H (the yield stress does
 * not depend on the field's direction), so a negative current is accepted. */
static double field_units(const rd_yield_stress *y, double H)
{
    double fu = y->field_unit > 0.0 ? y->field_unit : 1.0;
    return fabs(H) / fu;
}

static double stress_units(const rd_yield_stress *y)
{
    return y->stress_unit > 0.0 ? y->stress_unit : 1.0;
}

/* Rational law in coefficient units: numerator, denominator. */
static void rational_parts(const rd_yield_stress *y, double h, double *num, double *den)
{
    *num = ((y->a1 * h + y->a2) * h + y->a3) * h + y->a4;
    *den = (h + y->c1) * h + y->c2;
}

static bool rational_clipped(const rd_yield_stress *y, double val)
{
    return y->clip && val < 0.0;
}

double rd_yield_stress_eval(const rd_yield_stress *y, double H)
{
    assert(y != NULL);
    double h = field_units(y, H), su = stress_units(y);
    switch (y->law) {
    case RD_YIELD_RATIONAL: {
        double num, den;
        rational_parts(y, h, &num, &den);
        double val = num / den;
        return rational_clipped(y, val) ? 0.0 : su * val;
    }
    case RD_YIELD_POWER: return h > 0.0 ? su * y->k * pow(h, y->n) : 0.0;
    case RD_YIELD_SATURATING: return su * y->tau_sat * tanh(h / y->h_sat);
    case RD_YIELD_ZERO: return 0.0;
    }
    return 0.0;
}

/* d tau / d h in (stress units per field unit), h = |H| in field units. */
static double dtau_dh_units(const rd_yield_stress *y, double h)
{
    switch (y->law) {
    case RD_YIELD_RATIONAL: {
        double num, den;
        rational_parts(y, h, &num, &den);
        if (rational_clipped(y, num / den))
            return 0.0;
        double dnum = (3.0 * y->a1 * h + 2.0 * y->a2) * h + y->a3;
        double dden = 2.0 * h + y->c1;
        return (dnum * den - num * dden) / (den * den);
    }
    case RD_YIELD_POWER:
        if (h > 0.0)
            return y->k * y->n * pow(h, y->n - 1.0);
        /* At H = 0 the slope is 0 (n > 1), k (n = 1) or unbounded (n < 1). */
        return y->n > 1.0 ? 0.0 : (y->n == 1.0 ? y->k : HUGE_VAL);
    case RD_YIELD_SATURATING: {
        double c = cosh(h / y->h_sat);
        return y->tau_sat / (y->h_sat * c * c);
    }
    case RD_YIELD_ZERO: return 0.0;
    }
    return 0.0;
}

double rd_yield_stress_dH(const rd_yield_stress *y, double H)
{
    assert(y != NULL);
    double fu = y->field_unit > 0.0 ? y->field_unit : 1.0;
    double d = dtau_dh_units(y, field_units(y, H)) * stress_units(y) / fu;
    return H < 0.0 ? -d : d;
}

const char *const *rd_yield_param_names(rd_yield_law law)
{
    switch (law) {
    case RD_YIELD_RATIONAL: return rational_names;
    case RD_YIELD_POWER: return power_names;
    case RD_YIELD_SATURATING: return saturating_names;
    case RD_YIELD_ZERO: return zero_names;
    }
    return zero_names;
}

double *rd_yield_param_ptr(rd_yield_stress *y, const char *name)
{
    assert(y != NULL);
    if (name == NULL)
        return NULL;
    double *slots[6] = {NULL};
    switch (y->law) {
    case RD_YIELD_RATIONAL:
        slots[0] = &y->a1, slots[1] = &y->a2, slots[2] = &y->a3;
        slots[3] = &y->a4, slots[4] = &y->c1, slots[5] = &y->c2;
        break;
    case RD_YIELD_POWER: slots[0] = &y->k, slots[1] = &y->n; break;
    case RD_YIELD_SATURATING: slots[0] = &y->tau_sat, slots[1] = &y->h_sat; break;
    case RD_YIELD_ZERO: break;
    }
    const char *const *names = rd_yield_param_names(y->law);
    for (size_t i = 0; names[i] != NULL; i++)
        if (strcmp(names[i], name) == 0)
            return slots[i];
    return NULL;
}

static size_t rational_grad(const rd_yield_stress *y, double h, double su, double *g)
{
    double num, den;
    rational_parts(y, h, &num, &den);
    double val = num / den;
    bool clipped = rational_clipped(y, val);
    double basis[6] = {h * h * h, h * h, h, 1.0, -val * h, -val};
    for (size_t i = 0; i < 6; i++)
        g[i] = clipped ? 0.0 : su * basis[i] / den;
    return 6;
}

size_t rd_yield_param_grad(const rd_yield_stress *y, double H, double *g)
{
    assert(y != NULL && g != NULL);
    double h = field_units(y, H), su = stress_units(y);
    switch (y->law) {
    case RD_YIELD_RATIONAL: return rational_grad(y, h, su, g);
    case RD_YIELD_POWER: {
        double hn = h > 0.0 ? pow(h, y->n) : 0.0;
        g[0] = su * hn;
        g[1] = h > 0.0 ? su * y->k * hn * log(h) : 0.0;
        return 2;
    }
    case RD_YIELD_SATURATING: {
        double r = h / y->h_sat, c = cosh(r);
        g[0] = su * tanh(r);
        g[1] = -su * y->tau_sat * r / (y->h_sat * c * c);
        return 2;
    }
    case RD_YIELD_ZERO: return 0;
    }
    return 0;
}

double rd_field_in_gap(double current, double turns, double h)
{
    /* physics-spec §2.9: flux crosses two film gaps in series, no leakage. */
    assert(h > 0.0);
    return current * turns / (2.0 * h);
}

double rd_fluid_core_stress(double tau_y, double alpha)
{
    /* physics-spec §2.2: continuity of the bilinear branches at |tau| = tau_c. */
    assert(alpha > 1.0);
    return alpha * tau_y / (alpha - 1.0);
}

static double sign_of(double v)
{
    return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

/* True when the bilinear law is on its core (pre-yield) branch. A negative
 * yield stress (paper-compat, clip off) has no core (physics-spec §2.11). */
static bool bilinear_in_core(const rd_mr_fluid *f, double tau_y, double gdot)
{
    double eta_c = f->core_ratio * f->viscosity;
    return eta_c * fabs(gdot) <= rd_fluid_core_stress(tau_y, f->core_ratio);
}

double rd_fluid_shear_stress(const rd_mr_fluid *f, double tau_y, double gdot)
{
    assert(f != NULL);
    double eta = f->viscosity;
    switch (f->law) {
    case RD_CONST_BILINEAR:
        if (bilinear_in_core(f, tau_y, gdot))
            return f->core_ratio * eta * gdot;
        return sign_of(gdot) * (tau_y + eta * fabs(gdot));
    case RD_CONST_BINGHAM: return sign_of(gdot) * (tau_y + eta * fabs(gdot));
    case RD_CONST_NEWTONIAN: return eta * gdot;
    case RD_CONST_HB:
    case RD_CONST_CASSON:
        return rd_flow_stress(f->law,
                              &(rd_flow_params){tau_y, f->consistency.c[0], f->flow_index.c[0], eta,
                                                f->core_ratio,
                                                f->shear_rate_ref > 0.0 ? f->shear_rate_ref : 1.0},
                              gdot, NULL);
    }
    return 0.0;
}

void rd_fluid_shear_stress_grad(const rd_mr_fluid *f, double tau_y, double gdot, double g[3])
{
    assert(f != NULL && g != NULL);
    g[0] = gdot; /* post-yield and Newtonian branches: d tau / d eta */
    g[1] = 0.0;
    g[2] = sign_of(gdot);
    switch (f->law) {
    case RD_CONST_BILINEAR:
        if (bilinear_in_core(f, tau_y, gdot)) {
            g[0] = f->core_ratio * gdot;
            g[1] = f->viscosity * gdot;
            g[2] = 0.0;
        }
        break;
    case RD_CONST_BINGHAM: break;
    case RD_CONST_NEWTONIAN: g[2] = 0.0; break;
    case RD_CONST_HB:
    case RD_CONST_CASSON: {
        double g5[RD_FLOW_NGRAD];
        rd_flow_stress(f->law,
                       &(rd_flow_params){tau_y, f->consistency.c[0], f->flow_index.c[0],
                                         f->viscosity, f->core_ratio,
                                         f->shear_rate_ref > 0.0 ? f->shear_rate_ref : 1.0},
                       gdot, g5);
        g[0] = g5[3], g[1] = g5[4], g[2] = g5[0];
        break;
    }
    }
}
