/* mr_fluid_gn.c - Herschel-Bulkley and Casson laws, field laws of material
 * parameters, and the bi-viscous simple-shear flow curve of every law
 * (physics-spec §2.2, §2.12; mr_fluid.h).
 *
 * The bi-viscous form follows the core line eta_c |gdot| below tau_c and the
 * post-yield branch above, as the bilinear law does; tau_c is where the two
 * meet. For Casson the meeting point is closed form: with r = sqrt(eta gdot),
 * alpha r^2 = (sqrt(tau_y) + r)^2 gives r_c = sqrt(tau_y)/(sqrt(alpha) - 1).
 * For HB it is the smallest root of f(g) = eta_c g - tau_y - K (g/g_ref)^n,
 * which is convex for n <= 1 and concave for n > 1 (f(0) = -tau_y <= 0).
 */
#include "models/mr_fluid.h"

#include <assert.h>
#include <float.h>
#include <math.h>

static double field_h(const rd_field_law *l, double H)
{
    return fabs(H) / (l->field_unit > 0.0 ? l->field_unit : 1000.0);
}

double rd_field_law_eval(const rd_field_law *l, double H)
{
    assert(l != NULL);
    double h = field_h(l, H);
    switch (l->law) {
    case RD_FLAW_CONSTANT: return l->c[0];
    case RD_FLAW_POWER: return l->c[0] + (h > 0.0 ? l->c[1] * pow(h, l->c[2]) : 0.0);
    case RD_FLAW_SATURATING: return l->c[0] + l->c[1] * tanh(h / l->c[2]);
    }
    return l->c[0];
}

double rd_field_law_dH(const rd_field_law *l, double H)
{
    assert(l != NULL);
    double fu = l->field_unit > 0.0 ? l->field_unit : 1000.0, h = field_h(l, H), d = 0.0;
    switch (l->law) {
    case RD_FLAW_CONSTANT: d = 0.0; break;
    case RD_FLAW_POWER:
        d = h > 0.0 ? l->c[1] * l->c[2] * pow(h, l->c[2] - 1.0)
                    : (l->c[2] == 1.0 ? l->c[1] : 0.0); /* at H = 0 as the yield power law */
        break;
    case RD_FLAW_SATURATING: {
        double c = cosh(h / l->c[2]);
        d = l->c[1] / (l->c[2] * c * c);
        break;
    }
    }
    d /= fu;
    return H < 0.0 ? -d : d;
}

size_t rd_field_law_ncoef(rd_field_law_kind law)
{
    return law == RD_FLAW_CONSTANT ? 1 : 3;
}

size_t rd_field_law_grad(const rd_field_law *l, double H, double *g)
{
    assert(l != NULL && g != NULL);
    double h = field_h(l, H);
    g[0] = 1.0;
    switch (l->law) {
    case RD_FLAW_CONSTANT: return 1;
    case RD_FLAW_POWER: {
        double hp = h > 0.0 ? pow(h, l->c[2]) : 0.0;
        g[1] = hp;
        g[2] = h > 0.0 ? l->c[1] * hp * log(h) : 0.0;
        return 3;
    }
    case RD_FLAW_SATURATING: {
        double r = h / l->c[2], c = cosh(r);
        g[1] = tanh(r);
        g[2] = -l->c[1] * r / (l->c[2] * c * c);
        return 3;
    }
    }
    return 1;
}

rd_flow_params rd_fluid_flow_params(const rd_mr_fluid *f, double H)
{
    assert(f != NULL);
    rd_flow_params q;
    q.tau_y = rd_yield_stress_eval(&f->yield, H);
    q.eta = f->viscosity;
    q.alpha = f->core_ratio;
    q.gdot_ref = f->shear_rate_ref > 0.0 ? f->shear_rate_ref : 1.0;
    q.K = f->law == RD_CONST_HB ? rd_field_law_eval(&f->consistency, H) : 0.0;
    q.n = f->law == RD_CONST_HB ? rd_field_law_eval(&f->flow_index, H) : 1.0;
    return q;
}

static double sgn(double v)
{
    return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

/* HB: on the core line iff f(g) <= 0 left of the first root; for n > 1 (f
 * concave) also f'(g) > 0, so that a second crossing does not count. */
static bool hb_in_core(const rd_flow_params *q, double g)
{
    double eta_c = q->alpha * q->K / q->gdot_ref, r = g / q->gdot_ref;
    if (!(g > 0.0))
        return true;
    double rn = pow(r, q->n), f = eta_c * g - q->tau_y - q->K * rn;
    if (f > 0.0)
        return false;
    return q->n <= 1.0 || eta_c - q->n * q->K * rn / g > 0.0;
}

static double hb_stress(const rd_flow_params *q, double gdot, double *g)
{
    double a = fabs(gdot), s = sgn(gdot);
    if (hb_in_core(q, a)) {
        double eta_c = q->alpha * q->K / q->gdot_ref;
        if (g) {
            g[1] = q->alpha * gdot / q->gdot_ref;
            g[4] = q->K * gdot / q->gdot_ref;
        }
        return eta_c * gdot;
    }
    double r = a / q->gdot_ref, rn = pow(r, q->n);
    if (g) {
        g[0] = s;
        g[1] = s * rn;
        g[2] = s * q->K * rn * log(r);
    }
    return s * (q->tau_y + q->K * rn);
}

/* Casson with the yield stress clipped at 0 (a fitted law may dip below). */
static double casson_stress(const rd_flow_params *q, double gdot, double *g)
{
    double a = fabs(gdot), s = sgn(gdot), ty = q->tau_y > 0.0 ? q->tau_y : 0.0;
    double sa = sqrt(q->alpha), rc = sqrt(ty) / (sa - 1.0), r = sqrt(q->eta * a);
    if (r <= rc) {
        if (g) {
            g[3] = q->alpha * gdot;
            g[4] = q->eta * gdot;
        }
        return q->alpha * q->eta * gdot;
    }
    double st = sqrt(ty) + r;
    if (g) {
        g[0] = ty > 0.0 ? s * st / sqrt(ty) : 0.0;
        g[3] = s * st * a / r;
    }
    return s * st * st;
}

double rd_flow_stress(rd_constitutive law, const rd_flow_params *q, double gdot, double *g)
{
    assert(q != NULL);
    if (g)
        for (int k = 0; k < RD_FLOW_NGRAD; k++)
            g[k] = 0.0;
    switch (law) {
    case RD_CONST_HB: return hb_stress(q, gdot, g);
    case RD_CONST_CASSON: return casson_stress(q, gdot, g);
    case RD_CONST_BILINEAR:
    case RD_CONST_BINGHAM:
    case RD_CONST_NEWTONIAN: {
        rd_mr_fluid f = {0};
        f.law = law;
        f.viscosity = q->eta;
        f.core_ratio = q->alpha;
        double g3[3];
        if (g) {
            rd_fluid_shear_stress_grad(&f, q->tau_y, gdot, g3);
            g[0] = g3[2], g[3] = g3[0], g[4] = law == RD_CONST_BILINEAR ? g3[1] : 0.0;
        }
        return rd_fluid_shear_stress(&f, q->tau_y, gdot);
    }
    }
    return 0.0;
}

/* Smallest root of f(g) = eta_c g - tau_y - K (g/g_ref)^n, tau_y > 0. n <= 1:
 * f convex, so Newton from a point right of the root decreases monotonically
 * onto it; n > 1: f concave and increasing left of its maximum, so Newton from
 * g = 0 increases monotonically onto it (or f' reaches 0: no root). */
static double hb_core_rate(const rd_flow_params *q)
{
    double eta_c = q->alpha * q->K / q->gdot_ref, gr = q->gdot_ref, n = q->n;
    double g = 0.0;
    if (n <= 1.0) { /* double until f > 0 */
        g = q->tau_y / eta_c;
        for (int it = 0; it < 2000; it++) {
            double f = eta_c * g - q->tau_y - q->K * pow(g / gr, n);
            if (f > 0.0)
                break;
            g *= 2.0;
        }
    }
    for (int it = 0; it < 200; it++) {
        double rn = g > 0.0 ? pow(g / gr, n) : 0.0;
        double f = eta_c * g - q->tau_y - q->K * rn;
        double fp = eta_c - (g > 0.0 ? n * q->K * rn / g : (n < 1.0 ? INFINITY : 0.0));
        if (n > 1.0 && !(fp > 0.0))
            return NAN; /* the core line never meets the HB branch */
        if (!(fp > 0.0))
            break;
        double gn = g - f / fp;
        if (!(gn > 0.0))
            gn = 0.5 * g;
        double d = fabs(gn - g);
        g = gn;
        if (d <= 4.0 * DBL_EPSILON * g)
            break;
    }
    return g;
}

double rd_flow_core_stress(rd_constitutive law, const rd_flow_params *q)
{
    assert(q != NULL);
    double ty = q->tau_y > 0.0 ? q->tau_y : 0.0;
    switch (law) {
    case RD_CONST_BILINEAR: return ty > 0.0 ? rd_fluid_core_stress(ty, q->alpha) : 0.0;
    case RD_CONST_CASSON: {
        double sa = sqrt(q->alpha) - 1.0;
        return q->alpha * ty / (sa * sa);
    }
    case RD_CONST_HB: {
        double eta_c = q->alpha * q->K / q->gdot_ref;
        if (ty == 0.0) { /* alpha r = r^n: r_c = alpha^(-1/(1-n)) for n < 1, none else */
            if (q->n >= 1.0)
                return 0.0;
            return eta_c * q->gdot_ref * pow(q->alpha, -1.0 / (1.0 - q->n));
        }
        rd_flow_params p = *q;
        p.tau_y = ty;
        return eta_c * hb_core_rate(&p);
    }
    case RD_CONST_BINGHAM:
    case RD_CONST_NEWTONIAN: return 0.0;
    }
    return 0.0;
}

double rd_flow_rate(rd_constitutive law, const rd_flow_params *q, double tau_c, double t)
{
    assert(q != NULL && t >= 0.0);
    double ty = q->tau_y > 0.0 ? q->tau_y : 0.0;
    switch (law) {
    case RD_CONST_HB: {
        double eta_c = q->alpha * q->K / q->gdot_ref;
        if (t <= tau_c)
            return t / eta_c;
        return q->gdot_ref * pow((t - ty) / q->K, 1.0 / q->n);
    }
    case RD_CONST_CASSON: {
        if (t <= tau_c)
            return t / (q->alpha * q->eta);
        double r = sqrt(t) - sqrt(ty);
        return r * r / q->eta;
    }
    case RD_CONST_BILINEAR:
        if (t <= tau_c)
            return t / (q->alpha * q->eta);
        return (t - ty) / q->eta;
    case RD_CONST_BINGHAM: return t > ty ? (t - ty) / q->eta : 0.0;
    case RD_CONST_NEWTONIAN: return t / q->eta;
    }
    return 0.0;
}
