/* mr_fluid.h - magnetorheological fluid laws (physics-spec §2.2, §2.9).
 *
 * Pure physics: no engine types, SI units at the interface (H in A/m, tau in
 * Pa). The yield-stress laws carry the units their coefficients were fitted
 * in (field_unit, stress_unit as SI factors), exactly as a fluid file states
 * them (netlist-schema §6), so coefficients are stored as written.
 */
#ifndef RD_MR_FLUID_H
#define RD_MR_FLUID_H

#include <stdbool.h>
#include <stddef.h>

typedef enum {
    RD_YIELD_RATIONAL,   /* tau = (a1 H^3 + a2 H^2 + a3 H + a4)/(H^2 + c1 H + c2), clip at 0 */
    RD_YIELD_POWER,      /* tau = k H^n */
    RD_YIELD_SATURATING, /* tau = tau_sat tanh(H/h_sat) */
    RD_YIELD_ZERO        /* tau = 0 (Newtonian fluid) */
} rd_yield_law;

typedef struct rd_yield_stress {
    rd_yield_law law;
    double field_unit;             /* A/m per field unit of the coefficients (1000 for kA/m) */
    double stress_unit;            /* Pa per stress unit (1000 for kPa) */
    double a1, a2, a3, a4, c1, c2; /* rational, in (field_unit, stress_unit) */
    bool clip;                     /* rational: max(0, .) [true] */
    double k, n;                   /* power */
    double tau_sat, h_sat;         /* saturating: stress_unit, field_unit */
} rd_yield_stress;

typedef enum {
    RD_CONST_BILINEAR,
    RD_CONST_BINGHAM,
    RD_CONST_NEWTONIAN,
    RD_CONST_HB,    /* bi-viscous Herschel-Bulkley: tau_y + K (gdot/gdot_ref)^n above tau_c */
    RD_CONST_CASSON /* bi-viscous Casson: sqrt(tau) = sqrt(tau_y) + sqrt(eta gdot) above tau_c */
} rd_constitutive;

typedef enum { RD_FLAW_CONSTANT, RD_FLAW_POWER, RD_FLAW_SATURATING } rd_field_law_kind;

/* A material parameter as a law of the field, h = |H|/field_unit:
 *   constant    v = c0
 *   power       v = c0 + c1 h^c2
 *   saturating  v = c0 + c1 tanh(h/c2)   (c2 > 0)
 * c0, c1 in the parameter's SI unit (Pa for K, - for n), c2 as the law says. */
typedef struct rd_field_law {
    rd_field_law_kind law;
    double field_unit; /* A/m per field unit (1000 for kA/m); <= 0 means 1000 */
    double c[3];
} rd_field_law;

typedef struct rd_mr_fluid {
    rd_constitutive law;
    double viscosity;  /* eta, post-yield (zero-field) viscosity [Pa s]; Casson: eta_C */
    double core_ratio; /* alpha_eta = eta_c/eta (> 1); Bingham uses RD_BINGHAM_RATIO */
    rd_yield_stress yield;
    /* Herschel-Bulkley only (RD_CONST_HB): K_ref(H) [Pa] at gdot_ref, n(H) [-];
     * the core viscosity is alpha K_ref/gdot_ref, so n = 1 is the bilinear law
     * with eta = K_ref/gdot_ref. */
    double shear_rate_ref;    /* gdot_ref [1/s] (> 0) */
    rd_field_law consistency; /* K_ref(H) [Pa] */
    rd_field_law flow_index;  /* n(H) [-] */
    /* Shear rates of the flow curves a fit was made from [1/s] (0, 0: not
     * known): a film sheared beyond them extrapolates the law (an_mrd.c). */
    double fit_gdot_lo, fit_gdot_hi;
} rd_mr_fluid;

/* Local constitutive parameters at one field level (SI). */
typedef struct rd_flow_params {
    double tau_y;    /* yield stress [Pa] */
    double K;        /* HB consistency at gdot_ref [Pa] */
    double n;        /* HB flow index [-] */
    double eta;      /* post-yield viscosity (bilinear, Bingham, Newtonian), Casson eta_C [Pa s] */
    double alpha;    /* core viscosity ratio [-] (> 1) */
    double gdot_ref; /* HB reference shear rate [1/s] */
} rd_flow_params;

#define RD_FLOW_NGRAD 5 /* d tau / d(tau_y, K, n, eta, alpha) */

#define RD_BINGHAM_RATIO 1e6 /* alpha_eta standing for infinity (physics-spec §2.8) */

/* rd_yield_stress_sg_mrf2035 - the seed paper's SG-MRF2035 rational law,
 * "variant R" signs, H in kA/m, tau in kPa, clip on (physics-spec §2.9). */
rd_yield_stress rd_yield_stress_sg_mrf2035(void);

/* rd_yield_stress_eval - yield stress [Pa] at field H [A/m] (H >= 0).
 * With clip off the rational law may return a negative value (paper-compat). */
double rd_yield_stress_eval(const rd_yield_stress *y, double H);

/* rd_yield_stress_dH - d tau_y / d H [Pa/(A/m)] at H; 0 where clipped. */
double rd_yield_stress_dH(const rd_yield_stress *y, double H);

/* Parameter access by name for the fitter and the fluid-file reader/writer.
 * Names as in the fluid file: a1..a4, c1, c2 (rational), k, n (power),
 * tau_sat, h_sat (saturating). */
/* rd_yield_param_names - NULL-ended names of law's fitted parameters. */
const char *const *rd_yield_param_names(rd_yield_law law);
/* rd_yield_param_ptr - address of the named coefficient in y, or NULL. */
double *rd_yield_param_ptr(rd_yield_stress *y, const char *name);
/* rd_yield_param_grad - d tau_y/d p for every parameter of the law at H [A/m],
 * in rd_yield_param_names order, written to g (Pa per coefficient unit).
 * Returns the count. Clipped points give 0. */
size_t rd_yield_param_grad(const rd_yield_stress *y, double H, double *g);

/* rd_field_in_gap - H = I N / (2 h) [A/m]: flux through two film gaps in
 * series, no leakage (physics-spec §2.9). h > 0. */
double rd_field_in_gap(double current, double turns, double h);

/* rd_fluid_core_stress - tau_c = alpha tau_y / (alpha - 1) (physics-spec §2.2). */
double rd_fluid_core_stress(double tau_y, double alpha);

/* rd_fluid_shear_stress - steady simple-shear stress [Pa] of the bilinear law
 * at shear rate gdot [1/s] (any sign) and yield stress tau_y:
 * |tau| = eta_c |gdot| below |gdot| = tau_c/eta_c, else tau_y + eta |gdot|.
 * Bingham: tau_y + eta |gdot| for gdot != 0; Newtonian: eta gdot. HB and
 * Casson: rd_flow_stress with K and n the constant terms c0 of their laws. */
double rd_fluid_shear_stress(const rd_mr_fluid *f, double tau_y, double gdot);

/* rd_fluid_shear_stress_grad - d tau / d(eta, alpha, tau_y) at (tau_y, gdot). */
void rd_fluid_shear_stress_grad(const rd_mr_fluid *f, double tau_y, double gdot, double g[3]);

/* rd_field_law_eval - v(H) of law l at field H [A/m] (even in H). */
double rd_field_law_eval(const rd_field_law *l, double H);

/* rd_field_law_dH - dv/dH [unit per A/m] at H. */
double rd_field_law_dH(const rd_field_law *l, double H);

/* rd_field_law_ncoef - coefficient count of the law (1 or 3). */
size_t rd_field_law_ncoef(rd_field_law_kind law);

/* rd_field_law_grad - dv/dc_k at H for the law's coefficients into g (up to
 * 3); returns the count. */
size_t rd_field_law_grad(const rd_field_law *l, double H, double *g);

/* rd_fluid_flow_params - the local parameters of fluid f at field H [A/m]
 * (tau_y from the yield law, K and n from their field laws). */
rd_flow_params rd_fluid_flow_params(const rd_mr_fluid *f, double H);

/* rd_flow_stress - steady simple-shear stress [Pa] of law at shear rate gdot
 * [1/s] (odd in gdot) with the local parameters q, and if g is not NULL its
 * derivatives d tau/d(tau_y, K, n, eta, alpha) (RD_FLOW_NGRAD values; 0 for
 * parameters the law does not use). The bi-viscous laws (bilinear, HB,
 * Casson) follow the core line eta_c |gdot| until it meets the post-yield
 * branch: HB eta_c = alpha K/gdot_ref, Casson and bilinear eta_c = alpha
 * eta. Bingham and Newtonian as rd_fluid_shear_stress. */
double rd_flow_stress(rd_constitutive law, const rd_flow_params *q, double gdot, double *g);

/* rd_flow_core_stress - tau_c [Pa], the stress where the core line meets the
 * post-yield branch (the smallest such stress): bilinear alpha tau_y/(alpha -
 * 1), Casson alpha tau_y/(sqrt(alpha) - 1)^2, HB by Newton on eta_c gdot =
 * tau_y + K (gdot/gdot_ref)^n (closed form for tau_y = 0: 0 when n >= 1).
 * NAN when the lines never meet (HB with n > 1 and alpha too small), 0 for
 * Bingham and Newtonian. */
double rd_flow_core_stress(rd_constitutive law, const rd_flow_params *q);

/* rd_flow_rate - shear rate [1/s] at shear stress t >= 0 [Pa]: the inverse of
 * rd_flow_stress for the bi-viscous laws, t/eta_c up to tau_c (given, from
 * rd_flow_core_stress), the post-yield branch beyond. */
double rd_flow_rate(rd_constitutive law, const rd_flow_params *q, double tau_c, double t);

#endif
