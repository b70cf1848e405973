/* mrd_film.h - short magnetorheological squeeze-film damper (physics-spec §2).
 *
 * Bilinear MR fluid (core viscosity eta_c = alpha eta below tau_c), short
 * damper (no circumferential pressure gradient), pi-film cavitation, local
 * field H = I N / (2 h). Pure physics: SI units, libm only, no engine types.
 *
 * Three levels:
 *  - a column: one circumferential station (h, s = -hdot, tau_y), solved in
 *    closed form (physics-spec §2.4-§2.5): core length Z_c, gradient at the
 *    end x_L, mid-plane pressure, axial pressure integral I_p, core thickness
 *    integral V_c, plus p(Z), |p'|(Z) and the yield surfaces Y(Z);
 *  - the film force on the journal for any state (physics-spec §2.7), on the
 *    cheap time-integration node set or on the accurate table node set;
 *  - the circular-centred-orbit characterisation (physics-spec §2.10).
 *
 * Pressures are gauge (p_A = 0). rd_mrd_film_init is the only call that
 * allocates; every other call is allocation-free and re-entrant.
 */
#ifndef RD_MRD_FILM_H
#define RD_MRD_FILM_H

#include <stdbool.h>
#include <stddef.h>

#include "models/mr_fluid.h"

#define RD_MRD_GAUSS 24  /* Gauss-Legendre points per panel in u = ln(x/p_c) */
#define RD_MRD_NODES 64  /* default circumferential nodes, time path */
#define RD_MRD_TABLE 400 /* default circumferential nodes, table path */
#define RD_MRD_MAX_NODES 100000
#define RD_MRD_SERIES 21 /* Taylor terms of the closed-form I_p shape in u (U < 0.4) */
/* station table: Hermite intervals per octave of lambda/lambda_0 - 1 */
#define RD_MRD_ITAB_SUB 32
#define RD_MRD_ITAB_LO (-36) /* station table: lambda/lambda_0 - 1 from 2^LO ... */
#define RD_MRD_ITAB_HI 40    /* ... to 2^HI (exact stations outside) */
/* Damper geometry and fluid (physics-spec §1). */
typedef struct rd_mrd_params {
    double length;         /* L, axial length [m] (film spans -L/2..L/2) */
    double radius;         /* R, mean radius of the clearance [m] */
    double clearance;      /* c, mean radial clearance [m] */
    double viscosity;      /* eta, post-yield viscosity [Pa s] */
    double core_ratio;     /* alpha_eta = eta_c/eta > 1 (RD_BINGHAM_RATIO ~ Bingham) */
    double turns;          /* N, coil turns [-] */
    rd_yield_stress yield; /* tau_y(H), H in A/m */
    int nodes;             /* circumferential nodes of the time path [64] */
    int table_nodes;       /* circumferential nodes of the table path [400] */
    double h_min;          /* film-thickness guard [m]; <= 0 means 1e-3 c */
    /* The fluid's law [RD_CONST_BILINEAR, which Bingham and Newtonian fluids
     * use too]; RD_CONST_HB and RD_CONST_CASSON are solved by mrd_film_gn.c
     * (physics-spec §2.13) with these (HB) and viscosity = eta_C (Casson). */
    rd_constitutive law;
    double shear_rate_ref;           /* HB gdot_ref [1/s] */
    rd_field_law consistency;        /* HB K_ref(H) [Pa] */
    rd_field_law flow_index;         /* HB n(H) [-], 0 < n <= 1 */
    double fit_gdot_lo, fit_gdot_hi; /* the fluid's fitted shear rates [1/s] (0: unknown) */
    bool station_table; /* time path: partially cored stations from the Hermite table [false] */
} rd_mrd_params;

/* A damper ready for evaluation: parameters plus quadrature tables. Treat the
 * fields as read-only; build with rd_mrd_film_init, release with _free. */
typedef struct rd_mrd_arc {
    int n;                         /* node count */
    double *cos_psi, *sin_psi, *w; /* node offsets from phi_v and weights [rad] */
} rd_mrd_arc;

/* The station table (mrd_film_table.c, docs/mrd-model.md §8): a partially
 * cored bilinear station depends on (h, s, tau_y) only through the scaled
 * squeeze number lambda = 2 eta s L/(h^2 tau_c), I_p = tau_c L^2 G(lambda)/(18 h)
 * and p_mid = tau_c L P(lambda)/h. G and P are tabulated with their
 * derivatives in x = lambda/lambda_0 - 1 (lambda_0 = 2/(3 alpha), the
 * full-core boundary) on RD_MRD_ITAB_SUB equal intervals per octave of x and
 * interpolated by cubic Hermite polynomials. */
typedef struct rd_mrd_itab {
    double lam0, inv_lam0; /* lambda_0 and 1/lambda_0 */
    double x_lo, x_hi;     /* 2^RD_MRD_ITAB_LO, 2^RD_MRD_ITAB_HI: exact stations outside */
    double *node;          /* per node: G, x dG/dx, P, x dP/dx; NULL: no table */
    double err_ip;         /* largest relative error of I_p at the interval midpoints (init) */
    double err_pm;         /* the same for p_mid */
    double rel[RD_MRD_ITAB_SUB + 1]; /* 1/(SUB + j): interval length / x of node j */
} rd_mrd_itab;
typedef struct rd_mrd_film {
    rd_mrd_params p;
    rd_mrd_itab itab;                /* built when p.station_table and the law is bilinear */
    double h_guard;                  /* effective h_min [m] */
    double gl_t[RD_MRD_GAUSS];       /* Gauss-Legendre nodes on [0, 1] */
    double gl_w[RD_MRD_GAUSS];       /* and weights (sum 1) */
    rd_mrd_arc time_arc, table_arc;  /* cosine-clustered midpoint rules */
    double *store;                   /* the single allocation behind the arcs */
    double ip_series[RD_MRD_SERIES]; /* Taylor coefficients of Q(U), see mrd_film.c */
} rd_mrd_film;

typedef enum {
    RD_MRD_PATH_TIME, /* p.nodes circumferential nodes */
    RD_MRD_PATH_TABLE /* p.table_nodes circumferential nodes */
} rd_mrd_path;

typedef enum {
    RD_MRD_COL_NEWTONIAN, /* tau_y == 0: no core */
    RD_MRD_COL_FULL_CORE, /* Z_c >= L/2: the core fills the whole column */
    RD_MRD_COL_PARTIAL,   /* core for |Z| <= Z_c, yielded film beyond */
    RD_MRD_COL_NEGATIVE   /* tau_y < 0 (paper-compat, clip off): no core */
} rd_mrd_col_kind;

/* Solution of one circumferential station (physics-spec §2.5). */
typedef struct rd_mrd_column {
    rd_mrd_col_kind kind;
    double h, s, tau_y, tau_c; /* inputs [m, m/s, Pa] and tau_c [Pa] */
    double z_c;                /* end of the fully cored zone, min(Z_c, L/2) [m]; 0 if none */
    double x_c;                /* |p'| where the cubic branch starts: p_c (partial) or the
                                  root at Z = 0 (negative); 0 otherwise [Pa/m] */
    double x_l;                /* |p'| at Z = L/2 [Pa/m] */
    double p_zc;               /* p(Z_c) (partial), else p_mid [Pa] */
    double p_mid;              /* p(0) [Pa] */
    double i_p;                /* integral of p over 0 <= Z <= L/2 [Pa m] */
    double v_c;                /* integral of the core thickness over 0 <= Z <= L/2 [m^2] */
    bool full_core;            /* kind == RD_MRD_COL_FULL_CORE */
} rd_mrd_column;

/* Journal state in the fixed frame: displacement [m], velocity [m/s], coil
 * current [A]. */
typedef struct rd_mrd_state {
    double x, y, vx, vy, current;
} rd_mrd_state;

/* Film force on the journal (physics-spec §2.7). */
typedef struct rd_mrd_force {
    double fx, fy;   /* [N] */
    bool contact;    /* some node had h < h_guard (h clamped there) */
    double h_least;  /* smallest unclamped film thickness met on the arc [m] */
    double p_max;    /* largest nodal mid-plane pressure [Pa] (0 if v = 0) */
    double phi_pmax; /* its fixed-frame angle [rad] */
} rd_mrd_force;

/* Circular centred orbit x = e cos(Omega t), y = e sin(Omega t). */
typedef struct rd_mrd_orbit {
    double e;       /* orbit radius [m], 0 < e < c */
    double whirl;   /* Omega [rad/s], != 0 */
    double current; /* I [A] */
} rd_mrd_orbit;

/* Table row of physics-spec §2.10 (angles from the line of centres,
 * positive in the whirl direction). */
typedef struct rd_mrd_orbit_result {
    double core_fraction;      /* V_core / V_gap over the squeeze half [-] */
    double full_core_fraction; /* fully cored (|Z| <= Z_c) volume / V_gap [-] */
    double p_max, theta_pmax;  /* max mid-plane pressure [Pa] and angle [rad] */
    double tau_y_max;          /* largest yield stress on the squeeze half [Pa] */
    double f_r, f_t;           /* radial and tangential force [N] */
    double k_eq, c_eq;         /* -F_r/e [N/m], -F_t/(e |Omega|) [N s/m] */
    double gdot_wall_max;      /* largest wall shear rate (at Z = +-L/2) on the nodes [1/s] */
    bool contact;              /* the orbit touched the h guard */
} rd_mrd_orbit_result;

/* rd_mrd_params_default - the seed paper's Sec. 3.1 damper: L = 0.05 m,
 * R = 0.075 m, c = 1e-3 m, eta = 0.3 Pa s, alpha = 500, N = 100, SG-MRF2035
 * variant R with clip on, 64/400 nodes, h_min = 1e-3 c. */
void rd_mrd_params_default(rd_mrd_params *p);

/* rd_mrd_params_valid - true if p is usable; otherwise *why (if non-NULL)
 * points to a static sentence naming the bad field and its allowed range. */
bool rd_mrd_params_valid(const rd_mrd_params *p, const char **why);

/* rd_mrd_film_init - validate p, copy it into f and build the quadrature
 * tables (one allocation). Returns 0, -EINVAL for bad parameters (f is left
 * empty) or -ENOMEM (<errno.h> codes: models/ knows no engine header; the
 * block maps them to RD_* codes). Release with _free. */
int rd_mrd_film_init(rd_mrd_film *f, const rd_mrd_params *p);

/* rd_mrd_film_free - release f's tables; f may be zeroed or freed twice. */
void rd_mrd_film_free(rd_mrd_film *f);

/* rd_mrd_tau_y - yield stress [Pa] at current I [A] in a film of thickness
 * h [m] (local field H = I N / (2h), physics-spec §2.9). */
double rd_mrd_tau_y(const rd_mrd_film *f, double current, double h);

/* rd_mrd_cubic_root - |p'| [Pa/m] at axial position z [m] of a station with
 * h [m] > 0, s = -hdot [m/s] > 0 and tau_y [Pa] != 0 (physics-spec §2.4):
 * tau_y > 0: the largest root of h^3 x^3 - 3 B x^2 + 4 tau_y tau_c^2 (valid
 * for z > Z_c), closed form plus safeguarded Newton (never below 2 beta);
 * tau_y < 0: the unique positive root (physics-spec §2.11). */
double rd_mrd_cubic_root(const rd_mrd_film *f, double h, double s, double tau_y, double z);

/* rd_mrd_column_solve - solve one station (physics-spec §2.5): h [m] > 0,
 * s = -hdot >= 0 [m/s], tau_y [Pa] (any sign; < 0 only with clip off). */
void rd_mrd_column_solve(const rd_mrd_film *f, double h, double s, double tau_y,
                         rd_mrd_column *col);

/* rd_mrd_column_gradient - |dp/dZ| [Pa/m] at axial position z [m], |z| <= L/2.
 */
double rd_mrd_column_gradient(const rd_mrd_film *f, const rd_mrd_column *col, double z);

/* rd_mrd_column_z_of_x - explicit inverse Z(x) [m] of the cubic branch
 * (physics-spec §2.4) for a partial or negative column; x [Pa/m]. */
double rd_mrd_column_z_of_x(const rd_mrd_film *f, const rd_mrd_column *col, double x);

/* rd_mrd_column_pressure - gauge pressure p(z) [Pa]; 0 for |z| >= L/2. */
double rd_mrd_column_pressure(const rd_mrd_film *f, const rd_mrd_column *col, double z);

/* rd_mrd_column_yield_surface - the core layer y_lo <= Y <= y_hi [m] at z
 * (Y = h/2 -+ tau_c/x(Z), the whole gap for |z| <= Z_c). Returns false (and
 * y_lo = y_hi = h/2) where there is no core. */
bool rd_mrd_column_yield_surface(const rd_mrd_film *f, const rd_mrd_column *col, double z,
                                 double *y_lo, double *y_hi);

/* rd_mrd_force_eval - film force on the journal for state st (physics-spec
 * §2.7): cosine-clustered midpoint rule over the squeeze half-arc around
 * phi_v = atan2(vy, vx), pi-film, local field; F = 0 at v = 0. Never NaN
 * for finite input: thin films are clamped to h_guard and flagged. */
void rd_mrd_force_eval(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *st,
                       rd_mrd_force *out);

/* rd_mrd_force_jacobian - J[i][j] = dF_i/d(x, y, vx, vy)_j [N/m, N s/m] of
 * the force rd_mrd_force_eval computes, on the given path: analytic (exact
 * derivative of the discrete node sum, about the cost of one force call).
 * Films whose arc meets tau_y < 0 (clip off) fall back to
 * rd_mrd_force_jacobian_fd. */
void rd_mrd_force_jacobian(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *st,
                           double jac[2][4]);

/* rd_mrd_force_eval_jac - rd_mrd_force_eval and rd_mrd_force_jacobian in one
 * pass over the nodes (out and jac as there). */
void rd_mrd_force_eval_jac(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *st,
                           rd_mrd_force *out, double jac[2][4]);

/* rd_mrd_force_jacobian_fd - the same Jacobian by central differences of
 * rd_mrd_force_eval (steps cbrt(eps) times c and times max(|v|, c * 1/s));
 * 8 force evaluations. Kept as the check of the analytic one. */
void rd_mrd_force_jacobian_fd(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *st,
                              double jac[2][4]);

/* rd_mrd_force_eval_reference - the force by rd_mrd_column_solve at every node
 * (24-point Gauss-Legendre in u per partially cored station), the original
 * algorithm; same result as rd_mrd_force_eval to ~1e-13. Slow: for checks and
 * benchmarks only. */
void rd_mrd_force_eval_reference(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *st,
                                 rd_mrd_force *out);

/* rd_mrd_station_ip - closed-form station used by the force: returns I_p
 * [Pa m] at h [m] > 0, s = -hdot >= 0 [m/s], tau_y [Pa] (any sign), and
 * optionally p_mid [Pa] and gamma = d ln I_p / d ln s at fixed h and tau_y
 * (then d ln I_p/d ln h = -1 - 2 gamma, d ln I_p/d ln tau_y = 1 - gamma;
 * gamma = 1 without a partial core). NULL pointers are skipped. Returns
 * I_p; *gamma is NaN for tau_y < 0 (quadrature fallback, no derivative). */
double rd_mrd_station_ip(const rd_mrd_film *f, double h, double s, double tau_y, double *p_mid,
                         double *gamma);

/* --- Herschel-Bulkley and Casson films (mrd_film_gn.c, physics-spec §2.13) --- */

/* One station of a generalised film: I_p, p_mid and their derivatives. */
typedef struct rd_mrd_gn_station_out {
    double ip, p_mid;     /* [Pa m], [Pa] */
    double dip_ds, gamma; /* dI_p/ds [Pa s], d ln I_p/d ln s */
    double dip_dtheta[3]; /* dI_p/d(tau_y [Pa], K [Pa], n [-]) at fixed h, s */
    double x_l, tau_c;    /* |p'| at Z = L/2 [Pa/m], core stress [Pa] */
    double z_c, v_c;      /* fully cored length [m], core thickness integral [m^2] */
    double gdot_w;        /* wall shear rate at Z = L/2 [1/s] */
    bool full_core;
} rd_mrd_gn_station_out;

/* rd_mrd_itab_size - doubles of the station table (0 without one). */
size_t rd_mrd_itab_size(const rd_mrd_params *p);
/* rd_mrd_itab_build - fill f->itab.node (mem, rd_mrd_itab_size(&f->p) doubles,
 * owned by the caller) from the exact stations and measure err_ip, err_pm at
 * every interval midpoint. Called by rd_mrd_film_init. */
void rd_mrd_itab_build(rd_mrd_film *f, double *mem);
/* rd_mrd_itab_eval - G, gamma = d ln G/d ln lambda and P at x = lambda/lambda_0
 * - 1 by the table's Hermite cubics. Returns false (nothing written) when x is
 * outside [x_lo, x_hi): the caller solves that station exactly. */
bool rd_mrd_itab_eval(const rd_mrd_itab *t, double x, double *G, double *gamma, double *P);
/* rd_mrd_film_is_gn - true when f's fluid is Herschel-Bulkley or Casson. */
bool rd_mrd_film_is_gn(const rd_mrd_film *f);

/* rd_mrd_gn_station - the station of gap h [m] > 0 squeezed at s = -hdot
 * >= 0 [m/s] with law (RD_CONST_HB or RD_CONST_CASSON) and local parameters
 * q: closed-form core, Gauss-Legendre yielded part, Newton for the end
 * stress. Returns 0, or -1 when the law has no core stress (o zeroed). */
int rd_mrd_gn_station(const rd_mrd_film *f, rd_constitutive law, const rd_flow_params *q, double h,
                      double s, rd_mrd_gn_station_out *o);

/* rd_mrd_gn_force - rd_mrd_force_eval for a generalised film, and if jac
 * is not NULL its analytic Jacobian (as rd_mrd_force_eval_jac). */
void rd_mrd_gn_force(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *st,
                     rd_mrd_force *out, double jac[2][4]);

/* rd_mrd_gn_orbit - rd_mrd_orbit_characterise for a generalised film (p_max
 * at the table nodes, not refined). */
bool rd_mrd_gn_orbit(const rd_mrd_film *f, const rd_mrd_orbit *o, rd_mrd_orbit_result *r);

/* rd_mrd_orbit_valid - true if 0 < e < c, whirl != 0, all finite. */
bool rd_mrd_orbit_valid(const rd_mrd_film *f, const rd_mrd_orbit *o);

/* rd_mrd_orbit_characterise - one table row of physics-spec §2.10 on the
 * table path; p_max refined by golden-section search in theta. Returns false
 * (r untouched) if the orbit is invalid. */
bool rd_mrd_orbit_characterise(const rd_mrd_film *f, const rd_mrd_orbit *o, rd_mrd_orbit_result *r);

/* rd_mrd_orbit_station - column at angle theta [rad] from the line of centres
 * (positive in the whirl direction). Returns false in the cavitated half
 * (col then describes a column with s = 0 and zero pressure). */
bool rd_mrd_orbit_station(const rd_mrd_film *f, const rd_mrd_orbit *o, double theta,
                          rd_mrd_column *col);

/* rd_mrd_orbit_pressure - gauge pressure [Pa] at (theta [rad], z [m]);
 * z = 0 gives the mid-plane distribution. 0 in the cavitated half. */
double rd_mrd_orbit_pressure(const rd_mrd_film *f, const rd_mrd_orbit *o, double theta, double z);

/* rd_mrd_orbit_yield_surface - core layer [y_lo, y_hi] [m] at (theta, z);
 * false where there is no core (including the cavitated half). */
bool rd_mrd_orbit_yield_surface(const rd_mrd_film *f, const rd_mrd_orbit *o, double theta, double z,
                                double *y_lo, double *y_hi);

#endif
