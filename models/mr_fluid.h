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

typedef enum { RD_CONST_BILINEAR, RD_CONST_BINGHAM, RD_CONST_NEWTONIAN } rd_constitutive;

typedef struct rd_mr_fluid {
    rd_constitutive law;
    double viscosity;  /* eta, post-yield (zero-field) viscosity [Pa s] */
    double core_ratio; /* alpha_eta = eta_c/eta (> 1); Bingham uses RD_BINGHAM_RATIO */
    rd_yield_stress yield;
} rd_mr_fluid;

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
 * Bingham: tau_y + eta |gdot| for gdot != 0; Newtonian: eta gdot. */
double rd_fluid_shear_stress(const rd_mr_fluid *f, double tau_y, double gdot);

/* rd_fluid_shear_stress_grad - d tau / d(eta, alpha, tau_y) at (tau_y, gdot). */
void rd_fluid_shear_stress_grad(const rd_mr_fluid *f, double tau_y, double gdot, double g[3]);

#endif
