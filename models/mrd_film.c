/* mrd_film.c - short MR squeeze-film damper: columns, forces, orbits.
 *
 * Implements physics-spec §2.3-§2.11. Every station is solved without
 * iteration except a 1-3 step Newton polish of a closed-form cubic root
 * (§2.4); axial integrals use Gauss-Legendre in u = ln(x/x_c), where the
 * integrands are sums of exponentials in u (entire functions), so panels of
 * width <= 4 in u give round-off accuracy with 24 points (see
 * docs/mrd-model.md). Expressions are written in u with expm1 so that the
 * near-cancellations at the core boundary (relative size 1/alpha) are done
 * analytically rather than in floating point.
 */
#include "models/mrd_film.h"
#include "models/quadrature.h"

#include <assert.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PANEL_WIDTH 4.0 /* max width in u of one Gauss panel (§2.5 quadrature) */

static const double pi = 3.14159265358979323846;

static void build_ip_series(double *q, double ia);

/* ---------------------------------------------------------------- setup */

void rd_mrd_params_default(rd_mrd_params *p)
{
    assert(p != NULL);
    memset(p, 0, sizeof *p);
    p->length = 0.05;
    p->radius = 0.075;
    p->clearance = 1e-3;
    p->viscosity = 0.3;
    p->core_ratio = 500.0;
    p->turns = 100.0;
    p->yield = rd_yield_stress_sg_mrf2035();
    p->nodes = RD_MRD_NODES;
    p->table_nodes = RD_MRD_TABLE;
    p->h_min = 1e-6;
}

static bool positive(double v)
{
    return isfinite(v) && v > 0.0;
}

static bool yield_valid(const rd_yield_stress *y, const char **why)
{
    if (!positive(y->field_unit) || !positive(y->stress_unit))
        return *why = "yield_stress units must be > 0", false;
    if (y->law == RD_YIELD_SATURATING && (!positive(y->h_sat) || !isfinite(y->tau_sat)))
        return *why = "saturating law needs h_sat > 0 and a finite tau_sat", false;
    if (y->law == RD_YIELD_POWER && (!isfinite(y->k) || !(y->n >= 0.0) || !isfinite(y->n)))
        return *why = "power law needs a finite k and n >= 0", false;
    return true;
}

/* K > 0 and 0 < n <= 1 on a log grid of fields (the core line then meets the
 * HB branch once, physics-spec §2.12). */
static bool hb_valid(const rd_mrd_params *p)
{
    if (!positive(p->shear_rate_ref))
        return false;
    for (int k = 0; k <= 100; k++) {
        double H = k == 0 ? 0.0 : 10.0 * pow(10.0, 6.0 * k / 100.0);
        double K = rd_field_law_eval(&p->consistency, H), n = rd_field_law_eval(&p->flow_index, H);
        if (!positive(K) || !positive(n) || n > 1.0)
            return false;
    }
    return true;
}

bool rd_mrd_params_valid(const rd_mrd_params *p, const char **why)
{
    const char *dummy;
    why = why != NULL ? why : &dummy;
    *why = NULL;
    if (!positive(p->length) || !positive(p->radius) || !positive(p->clearance))
        return *why = "length, radius and clearance must be > 0", false;
    if (!positive(p->viscosity))
        return *why = "viscosity must be > 0", false;
    if (!isfinite(p->core_ratio) || !(p->core_ratio > 1.0))
        return *why = "core_viscosity_ratio must be > 1", false;
    if (!isfinite(p->turns) || p->turns < 0.0)
        return *why = "coil_turns must be >= 0", false;
    if (p->nodes < 1 || p->nodes > RD_MRD_MAX_NODES || p->table_nodes < 1 ||
        p->table_nodes > RD_MRD_MAX_NODES)
        return *why = "nodes and table_nodes must lie in 1..100000", false;
    if (!isfinite(p->h_min) || p->h_min >= p->clearance)
        return *why = "h_min must be finite and below the clearance", false;
    if (p->law == RD_CONST_HB && !hb_valid(p))
        return *why = "a Herschel-Bulkley film needs K > 0 and 0 < n <= 1 at every field "
                      "(checked 0..10 MA/m) and shear_rate_ref > 0",
               false;
    return yield_valid(&p->yield, why);
}

/* Cosine-clustered midpoint rule on the squeeze half-arc (physics-spec §2.7):
 * phi = phi_v + psi, psi = -(pi/2) cos(pi t), dphi = (pi^2/2) sin(pi t) dt. */
static void build_arc(rd_mrd_arc *a, int n, double *mem)
{
    a->n = n;
    a->cos_psi = mem;
    a->sin_psi = mem + n;
    a->w = mem + 2 * n;
    for (int j = 0; j < n; j++) {
        double t = (j + 0.5) / n, psi = -0.5 * pi * cos(pi * t);
        a->cos_psi[j] = cos(psi);
        a->sin_psi[j] = sin(psi);
        a->w[j] = 0.5 * pi * pi * sin(pi * t) / n;
    }
}

int rd_mrd_film_init(rd_mrd_film *f, const rd_mrd_params *p)
{
    assert(f != NULL && p != NULL);
    memset(f, 0, sizeof *f);
    if (!rd_mrd_params_valid(p, NULL))
        return -EINVAL;
    size_t arcs = 3 * ((size_t)p->nodes + (size_t)p->table_nodes);
    f->store = malloc((arcs + rd_mrd_itab_size(p)) * sizeof *f->store);
    if (f->store == NULL)
        return -ENOMEM;
    f->p = *p;
    f->h_guard = p->h_min > 0.0 ? p->h_min : 1e-3 * p->clearance;
    rd_gauss_legendre01(f->gl_t, f->gl_w, RD_MRD_GAUSS);
    build_arc(&f->time_arc, p->nodes, f->store);
    build_arc(&f->table_arc, p->table_nodes, f->store + 3 * (size_t)p->nodes);
    build_ip_series(f->ip_series, 1.0 / p->core_ratio);
    if (rd_mrd_itab_size(p) > 0)
        rd_mrd_itab_build(f, f->store + arcs);
    return 0;
}

void rd_mrd_film_free(rd_mrd_film *f)
{
    if (f == NULL)
        return;
    free(f->store);
    memset(f, 0, sizeof *f);
}

double rd_mrd_tau_y(const rd_mrd_film *f, double current, double h)
{
    return rd_yield_stress_eval(&f->p.yield, rd_field_in_gap(current, f->p.turns, h));
}

/* ---------------------------------------------------------- cubic roots */

/* Largest root of f(x) = h^3 x^3 - 3 B x^2 + g, g = 4 tau_y tau_c^2 > 0
 * (physics-spec §2.4): trigonometric closed form with acos(1 - w) written as
 * 2 asin(sqrt(w/2)) (accurate for small w, the nearly Newtonian case), then
 * Newton, which is monotone on the convex increasing part x >= 2 beta. */
static double root_positive(double h3, double B, double g)
{
    double beta = B / h3;
    double w = g / (2.0 * h3 * beta * beta * beta);
    w = w < 0.0 ? 0.0 : (w > 2.0 ? 2.0 : w);
    double x = beta * (1.0 + 2.0 * cos(2.0 * asin(sqrt(0.5 * w)) / 3.0));
    for (int it = 0; it < 8; it++) {
        double fx = x * x * (h3 * x - 3.0 * B) + g;
        double fp = 3.0 * x * (h3 * x - 2.0 * B);
        if (!(fp > 0.0))
            break;
        double xn = x - fx / fp;
        xn = xn < 2.0 * beta ? 2.0 * beta : xn;
        double dx = fabs(xn - x);
        x = xn;
        if (dx <= 4.0 * DBL_EPSILON * x)
            break;
    }
    return x;
}

/* Unique positive root for g < 0 (negative tau_y, physics-spec §2.11).
 * x_hi = max(3 beta, 0) + cbrt(-g)/h has f(x_hi) >= 0 and f is convex and
 * increasing right of the root, so Newton from x_hi decreases monotonically. */
static double root_unique(double h, double h3, double B, double g)
{
    double beta = B / h3;
    double x = (beta > 0.0 ? 3.0 * beta : 0.0) + cbrt(-g) / h;
    for (int it = 0; it < 200; it++) {
        double fx = x * x * (h3 * x - 3.0 * B) + g;
        double fp = 3.0 * x * (h3 * x - 2.0 * B);
        if (!(fx > 0.0) || !(fp > 0.0))
            break;
        double dx = fx / fp;
        x -= dx;
        if (dx <= 2.0 * DBL_EPSILON * x)
            break;
    }
    return x;
}

double rd_mrd_cubic_root(const rd_mrd_film *f, double h, double s, double tau_y, double z)
{
    double h3 = h * h * h, eta = f->p.viscosity;
    double B = h * h * tau_y + 4.0 * eta * s * fabs(z);
    if (tau_y == 0.0)
        return 3.0 * B / h3;
    double tc = rd_fluid_core_stress(tau_y, f->p.core_ratio);
    double g = 4.0 * tau_y * tc * tc;
    return tau_y > 0.0 ? root_positive(h3, B, g) : root_unique(h, h3, B, g);
}

/* -------------------------------------------------------------- columns */

static void column_newtonian(const rd_mrd_film *f, double eta, rd_mrd_column *c)
{
    double hl = 0.5 * f->p.length, h3 = c->h * c->h * c->h;
    c->x_l = 12.0 * eta * c->s * hl / h3;
    c->p_mid = 6.0 * eta * c->s * hl * hl / h3;
    c->p_zc = c->p_mid;
    c->i_p = 4.0 * eta * c->s * hl * hl * hl / h3;
}

/* Z(x) - Z_c on the yielded branch, x = p_c e^u (physics-spec §2.4, written
 * in u = ln(x/p_c), r = e^-u, so that no term cancels). */
static double dz_partial(double em, double ia, double pc, double h3k)
{
    double ex = 1.0 + em, r = 1.0 / ex, om = em / ex;
    return pc * em * h3k * (om * (1.0 + 0.5 * r) + 0.5 * r * (1.0 + r) * ia);
}

static double zprime_partial(double em, double ia, double h3k)
{
    double ex = 1.0 + em, r = 1.0 / ex, om = em / ex;
    return h3k * (om * (1.0 + r + r * r) + r * r * r * ia);
}

/* p(x) - p_A for Z >= Z_c (physics-spec §2.5, factored form in u, U). */
static double p_partial(const rd_mrd_column *c, double ia, double h3k, double u, double U)
{
    double x = c->x_c * exp(u), e2 = exp(-(u + U));
    double brk = 0.5 * (expm1(u) + expm1(U)) - expm1(-(u + U)) + e2 * ia;
    return (c->x_l - x) * h3k * c->x_c * brk;
}

static void column_partial(const rd_mrd_film *f, rd_mrd_column *c)
{
    double h = c->h, h3 = h * h * h, ia = 1.0 / f->p.core_ratio;
    double eta_c = f->p.core_ratio * f->p.viscosity, k = 12.0 * f->p.viscosity * c->s;
    double h3k = h3 / k, pc = 2.0 * c->tau_c / h, zc = c->tau_c * h * h / (6.0 * eta_c * c->s);
    double g = 4.0 * c->tau_y * c->tau_c * c->tau_c;
    double xl = root_positive(h3, h * h * c->tau_y + 2.0 * f->p.viscosity * c->s * f->p.length, g);
    xl = xl < pc ? pc : xl;
    double U = log(xl / pc);
    c->z_c = zc, c->x_c = pc, c->x_l = xl;
    c->p_zc = p_partial(c, ia, h3k, 0.0, U);
    c->p_mid = c->p_zc + c->tau_c * c->tau_c * h / (6.0 * eta_c * c->s);
    int panels = (int)ceil(U / PANEL_WIDTH);
    panels = panels < 1 ? 1 : panels;
    double width = U / panels, ip = 0.0, vc = 0.0;
    for (int m = 0; m < panels; m++) {
        for (int i = 0; i < RD_MRD_GAUSS; i++) {
            double u = (m + f->gl_t[i]) * width, em = expm1(u), x = pc * (1.0 + em);
            double z = zc + dz_partial(em, ia, pc, h3k), zp = zprime_partial(em, ia, h3k);
            ip += f->gl_w[i] * x * x * z * zp; /* x Z Z' dx, dx = x du */
            vc += f->gl_w[i] * zp;             /* (2 tau_c/x) Z' dx */
        }
    }
    c->i_p = 4.0 * eta_c * c->s * zc * zc * zc / h3 + width * ip;
    c->v_c = zc * h + 2.0 * c->tau_c * width * vc;
}

/* D(a, b) = (N(a) - N(b))/(a - b), N(x) = h^3 x - 3 h^2 tau_y + g/x^2; > 0 for
 * g < 0. */
static double ddiff(double h3, double g, double a, double b)
{
    return h3 - g * (a + b) / (a * a * b * b);
}

/* p(x) = int_Z^{L/2} x dZ = (L/2 - Z) [h^3 (x_L + x)/2 - 2g/(x_L x)] / D(x_L,
 * x): N(x_L) - N(x) = k (L/2 - Z) removes the division by k (s -> 0 is finite).
 */
static double p_negative(double h3, double g, double xl, double x, double dz)
{
    return dz * (0.5 * h3 * (xl + x) - 2.0 * g / (xl * x)) / ddiff(h3, g, xl, x);
}

static void column_negative(const rd_mrd_film *f, rd_mrd_column *c)
{
    double h = c->h, h3 = h * h * h, hl = 0.5 * f->p.length;
    double g = 4.0 * c->tau_y * c->tau_c * c->tau_c, B0 = h * h * c->tau_y;
    double x0 = root_unique(h, h3, B0, g);
    double xl = root_unique(h, h3, B0 + 4.0 * f->p.viscosity * c->s * hl, g);
    xl = xl < x0 ? x0 : xl;
    c->x_c = x0, c->x_l = xl;
    c->p_mid = p_negative(h3, g, xl, x0, hl);
    c->p_zc = c->p_mid;
    double U = log(xl / x0);
    if (!(U > 0.0)) { /* s = 0: x is constant along Z */
        c->i_p = 0.5 * x0 * hl * hl;
        return;
    }
    double emU = expm1(U), dl = ddiff(h3, g, xl, x0), ip = 0.0;
    int panels = (int)ceil(U / PANEL_WIDTH);
    panels = panels < 1 ? 1 : panels;
    double width = U / panels;
    for (int m = 0; m < panels; m++) {
        for (int i = 0; i < RD_MRD_GAUSS; i++) {
            double u = (m + f->gl_t[i]) * width, em = expm1(u), x = x0 * (1.0 + em);
            double zeta = em / emU * ddiff(h3, g, x, x0) / dl; /* Z/(L/2) */
            double dzeta = (h3 - 2.0 * g / (x * x * x)) * (1.0 + em) / (emU * dl);
            ip += f->gl_w[i] * zeta * x * dzeta;
        }
    }
    c->i_p = hl * hl * width * ip;
}

void rd_mrd_column_solve(const rd_mrd_film *f, double h, double s, double tau_y, rd_mrd_column *col)
{
    assert(f != NULL && col != NULL && h > 0.0 && s >= 0.0);
    memset(col, 0, sizeof *col);
    col->h = h, col->s = s, col->tau_y = tau_y;
    double hl = 0.5 * f->p.length, alpha = f->p.core_ratio;
    if (tau_y == 0.0) {
        col->kind = RD_MRD_COL_NEWTONIAN;
        column_newtonian(f, f->p.viscosity, col);
        return;
    }
    col->tau_c = rd_fluid_core_stress(tau_y, alpha);
    if (tau_y < 0.0) {
        col->kind = RD_MRD_COL_NEGATIVE;
        column_negative(f, col);
        return;
    }
    /* Full core iff Z_c >= L/2, tested without division (covers s -> 0). */
    if (6.0 * alpha * f->p.viscosity * s * hl <= col->tau_c * h * h) {
        col->kind = RD_MRD_COL_FULL_CORE;
        col->full_core = true;
        col->z_c = hl;
        col->v_c = h * hl;
        column_newtonian(f, alpha * f->p.viscosity, col);
        return;
    }
    col->kind = RD_MRD_COL_PARTIAL;
    column_partial(f, col);
}

double rd_mrd_column_gradient(const rd_mrd_film *f, const rd_mrd_column *col, double z)
{
    double az = fabs(z), h3 = col->h * col->h * col->h, eta = f->p.viscosity;
    switch (col->kind) {
    case RD_MRD_COL_NEWTONIAN: return 12.0 * eta * col->s * az / h3;
    case RD_MRD_COL_FULL_CORE: return 12.0 * f->p.core_ratio * eta * col->s * az / h3;
    case RD_MRD_COL_PARTIAL:
        if (az <= col->z_c)
            return 12.0 * f->p.core_ratio * eta * col->s * az / h3;
        return rd_mrd_cubic_root(f, col->h, col->s, col->tau_y, az);
    case RD_MRD_COL_NEGATIVE: return rd_mrd_cubic_root(f, col->h, col->s, col->tau_y, az);
    }
    return 0.0;
}

double rd_mrd_column_z_of_x(const rd_mrd_film *f, const rd_mrd_column *col, double x)
{
    double h3 = col->h * col->h * col->h, k = 12.0 * f->p.viscosity * col->s;
    if (!(k > 0.0))
        return 0.0;
    switch (col->kind) {
    case RD_MRD_COL_NEWTONIAN: return x * h3 / k;
    case RD_MRD_COL_FULL_CORE: return x * h3 / (k * f->p.core_ratio);
    case RD_MRD_COL_PARTIAL:
        return col->z_c + dz_partial(x / col->x_c - 1.0, 1.0 / f->p.core_ratio, col->x_c, h3 / k);
    case RD_MRD_COL_NEGATIVE: {
        double g = 4.0 * col->tau_y * col->tau_c * col->tau_c;
        return (x - col->x_c) * ddiff(h3, g, x, col->x_c) / k;
    }
    }
    return 0.0;
}

double rd_mrd_column_pressure(const rd_mrd_film *f, const rd_mrd_column *col, double z)
{
    double az = fabs(z), hl = 0.5 * f->p.length, h3 = col->h * col->h * col->h;
    double eta = f->p.viscosity;
    if (az >= hl)
        return 0.0;
    switch (col->kind) {
    case RD_MRD_COL_NEWTONIAN: return 6.0 * eta * col->s * (hl * hl - az * az) / h3;
    case RD_MRD_COL_FULL_CORE:
        return 6.0 * f->p.core_ratio * eta * col->s * (hl * hl - az * az) / h3;
    case RD_MRD_COL_PARTIAL: {
        double eta_c = f->p.core_ratio * eta;
        if (az <= col->z_c)
            return col->p_zc + 6.0 * eta_c * col->s * (col->z_c - az) * (col->z_c + az) / h3;
        double x = rd_mrd_cubic_root(f, col->h, col->s, col->tau_y, az);
        x = x < col->x_c ? col->x_c : (x > col->x_l ? col->x_l : x);
        double U = log(col->x_l / col->x_c), u = log(x / col->x_c);
        return p_partial(col, 1.0 / f->p.core_ratio, h3 / (12.0 * eta * col->s), u, U);
    }
    case RD_MRD_COL_NEGATIVE: {
        double g = 4.0 * col->tau_y * col->tau_c * col->tau_c;
        double x = rd_mrd_cubic_root(f, col->h, col->s, col->tau_y, az);
        return p_negative(h3, g, col->x_l, x, hl - az);
    }
    }
    return 0.0;
}

bool rd_mrd_column_yield_surface(const rd_mrd_film *f, const rd_mrd_column *col, double z,
                                 double *y_lo, double *y_hi)
{
    double az = fabs(z), h = col->h;
    *y_lo = *y_hi = 0.5 * h;
    if (col->kind == RD_MRD_COL_NEWTONIAN || col->kind == RD_MRD_COL_NEGATIVE)
        return false;
    if (col->kind == RD_MRD_COL_FULL_CORE || az <= col->z_c) {
        *y_lo = 0.0, *y_hi = h;
        return true;
    }
    double half = col->tau_c / rd_mrd_column_gradient(f, col, az);
    half = half > 0.5 * h ? 0.5 * h : half;
    *y_lo = 0.5 * h - half, *y_hi = 0.5 * h + half;
    return true;
}

/* ------------------------------------------------ closed-form stations */

/* The force needs only I_p per station (physics-spec §2.7). In scaled form
 * (x = p_c r, Z = Z0 zeta(r), Z0 = tau_c h^2/k, ia = 1/alpha, tau_y/tau_c =
 * 1 - ia) the branch of §2.4 is zeta(r) = 2r - 3(1 - ia) + (1 - ia)/r^2, the
 * end x_L = p_c R solves zeta(R) = 3 lambda, i.e. the scaled cubic
 *     2R^3 - 3(1 - ia + lambda) R^2 + (1 - ia) = 0,   lambda = 2 eta s L/(h^2 tau_c)
 * (lambda > 2 ia/3 <=> partial core), and the axial integral of §2.5 is
 *     I_p = p_c Z0^2 Q(U) = tau_c L^2 Q(U)/(18 h lambda^2),   U = ln R,
 *     Q = (4/3) ia^2 + 2 (T1 + ia T2 + ia^2 T3),
 * the first term being the fully cored zone and, grouped by powers of ia so
 * that every integrand is O((r-1)^3), O(r-1), O(1) at r = 1:
 *     T1 = int_1^R (2r^2 - 3r - 1/r + 3/r^2 - 1/r^4) dr   ~ (9/4) U^4,
 *     T2 = int_1^R (3r + 1/r - 6/r^2 + 2/r^4) dr          ~ 3 U^2,
 *     T3 = int_1^R (3/r^2 - 1/r^4) dr                     ~ 2 U.
 * As functions of U these are sums of e^{mU} (|m| <= 3) and U. For U >= 0.4
 * the antiderivatives lose at most ~1.5e-15 to cancellation; below, Q is
 * summed as its Taylor series (coefficients exact integers / n!, see
 * build_ip_series), truncated at 21 terms: <= 3e-16 at U = 0.4 (both
 * measured against long double for 1/alpha in 1e-6..0.9, docs/mrd-model.md). */
#define SERIES_MAX 0.4
_Static_assert(RD_MRD_SERIES % 2 == 1, "ip_shape pairs even and odd coefficients");
#define LAMBDA_NEWTONIAN 1e25 /* core correction O(1/lambda): Newtonian to round-off */

/* Taylor coefficients of Q(U) at U = 0. With 6 T1 = 4e^{3U} - 9e^{2U} - 6U -
 * 18e^{-U} + 2e^{-3U} + C1, 6 T2 = 9e^{2U} + 6U + 36e^{-U} - 4e^{-3U} + C2,
 * 6 T3 = -18e^{-U} + 2e^{-3U} + C3, the n-th coefficient of 6 T is an
 * integer combination of m^n (exact in double for n < 34) over n!. */
static void build_ip_series(double *q, double ia)
{
    double fact = 1.0, p3 = 1.0, p2 = 1.0, m1 = 1.0, m3 = 1.0;
    q[0] = 4.0 / 3.0 * ia * ia;
    for (int n = 1; n < RD_MRD_SERIES; n++) {
        fact *= n, p3 *= 3.0, p2 *= 2.0, m1 = -m1, m3 *= -3.0;
        double lin = n == 1 ? 6.0 : 0.0; /* the -/+ 6U terms */
        double n1 = 4.0 * p3 - 9.0 * p2 - 18.0 * m1 + 2.0 * m3 - lin;
        double n2 = 9.0 * p2 + 36.0 * m1 - 4.0 * m3 + lin;
        double n3 = -18.0 * m1 + 2.0 * m3;
        q[n] = (n1 + ia * (n2 + ia * n3)) / (3.0 * fact); /* 2/6 n! */
    }
}

/* Per-call constants of the fast path (saves a dozen divisions per node). */
typedef struct fast_ctx {
    const rd_mrd_film *f;
    double eta, eta_c, hl, ia, bp; /* bp = 1 - ia = tau_y/tau_c */
    double kc, lam_k;              /* tau_c/tau_y, 2 eta L */
    bool want_gamma;
    bool reference;         /* every station by rd_mrd_column_solve (quadrature) */
    const rd_mrd_itab *tab; /* partial cores from the station table (time path), or NULL */
} fast_ctx;

static void fast_ctx_init(fast_ctx *x, const rd_mrd_film *f, bool want_gamma)
{
    x->reference = false;
    x->tab = NULL;
    double a = f->p.core_ratio;
    x->f = f, x->eta = f->p.viscosity, x->eta_c = a * f->p.viscosity, x->hl = 0.5 * f->p.length;
    x->ia = 1.0 / a, x->bp = 1.0 - x->ia, x->kc = a / (a - 1.0);
    x->lam_k = 2.0 * f->p.viscosity * f->p.length, x->want_gamma = want_gamma;
}

/* Q(U), d = R - 1 = expm1(U), iR = 1/R (see above); the series is summed
 * as even and odd halves in U^2, two independent Horner chains. */
static double ip_shape(const fast_ctx *x, double d, double iR, double U)
{
    if (U < SERIES_MAX) {
        const double *q = x->f->ip_series;
        double u2 = U * U, ev = q[RD_MRD_SERIES - 1], od = q[RD_MRD_SERIES - 2];
        for (int n = RD_MRD_SERIES - 3; n >= 0; n -= 2) { /* even q[n], odd q[n - 1] */
            ev = ev * u2 + q[n];
            od = n >= 1 ? od * u2 + q[n - 1] : od;
        }
        return ev + U * od;
    }
    double e3 = d * (d * (d + 3.0) + 3.0), e2 = d * (d + 2.0); /* R^3 - 1, R^2 - 1 */
    double r1 = d * iR, r3 = e3 * iR * iR * iR;                /* 1 - 1/R, 1 - R^-3 */
    double t1 = 2.0 / 3.0 * e3 - 1.5 * e2 - U + 3.0 * r1 - r3 / 3.0;
    double t2 = 1.5 * e2 + U - 6.0 * r1 + 2.0 / 3.0 * r3;
    double t3 = 3.0 * r1 - r3 / 3.0;
    return 4.0 / 3.0 * x->ia * x->ia + 2.0 * (t1 + x->ia * (t2 + x->ia * t3));
}

/* Largest root R of g(R) = 2R^3 - 3bR^2 + bp (the scaled §2.4 cubic; in
 * (max(1, b), 1.5 b), g convex increasing there). Start right of the root
 * at the smaller of: one Newton step from 1.5 b (g(1.5 b) = bp, g' = 4.5 b^2;
 * Newton from the right stays right for a convex g), and the root of g
 * without its 2d^3 term (d = R - 1, mu = 3 lambda - 2 ia; that quadratic lies
 * below g for d > 0). Then Halley steps (one division each), kept inside the
 * bracket, until the predicted next error K step^3, K <= g''^2/(4g'^2) +
 * 2/g', is below 1e-18 R. The result is limited by the conditioning of the
 * root, ~eps alpha/2 at the full-core boundary (docs/mrd-model.md). */
static double root_scaled(const fast_ctx *x, double lam)
{
    double b = x->bp + lam, mu = 3.0 * lam - 2.0 * x->ia, a2 = 3.0 + 2.0 * x->ia - mu;
    double r = 1.5 * b - x->bp / (4.5 * b * b), lo = b > 1.0 ? b : 1.0;
    if (a2 > 0.0) {
        double p = x->ia - mu, dq = (sqrt(p * p + mu * a2) - p) / a2;
        r = 1.0 + dq < r ? 1.0 + dq : r;
    }
    for (int it = 0; it < 30; it++) {
        double g = r * r * (2.0 * r - 3.0 * b) + x->bp, g1 = 6.0 * r * (r - b);
        double g2 = 12.0 * r - 6.0 * b, den = 2.0 * g1 * g1 - g * g2;
        if (!(den > 0.0))
            break;
        double rn = r - 2.0 * g * g1 / den;
        rn = rn < lo ? 0.5 * (r + lo) : rn;
        double st = fabs(rn - r);
        r = rn;
        if (st * st * st * (0.25 * g2 * g2 + 2.0 * fabs(g1)) <= 1e-18 * r * g1 * g1)
            break;
    }
    return r > 1.0 ? r : 1.0;
}

typedef struct station {
    double ip, p_mid; /* [Pa m], [Pa] */
    double gamma;     /* d ln I_p / d ln s (NaN: no analytic derivative) */
} station;

/* Newtonian (viscosity eta) column, §2.5 items 1-2: I_p ~ s/h^3, gamma = 1. */
static void station_newtonian(double hl, double eta, double h, double s, station *o)
{
    double q = eta * s * hl * hl / (h * h * h);
    o->ip = 4.0 * q * hl, o->p_mid = 6.0 * q, o->gamma = 1.0;
}

/* Partial core. I_p = tau_c L^2 G(lambda)/(18 h), G = Q/lambda^2, and
 * dU/dlambda = 3/(R zeta'(R)), dQ/dU = R^2 zeta zeta' = 3 lambda R^2 zeta'
 * give gamma = d ln G/d ln lambda = 9 lambda^2 R/Q - 2 (= 1 at the full-core
 * boundary and in the Newtonian limit, so I_p is C1 across both). p_mid:
 * §2.5 factored p(Z_c) at x = p_c plus the core term, written in d. */
static void station_partial(const fast_ctx *x, double h, double s, double tc, station *o)
{
    double lam = x->lam_k * s / (h * h * tc);
    if (lam > LAMBDA_NEWTONIAN) {
        station_newtonian(x->hl, x->eta, h, s, o);
        return;
    }
    double G, P, L = 2.0 * x->hl, *gp = x->want_gamma ? &o->gamma : NULL;
    if (x->tab != NULL && rd_mrd_itab_eval(x->tab, lam * x->tab->inv_lam0 - 1.0, &G, gp, &P)) {
        o->ip = tc * L * L * G / (18.0 * h), o->p_mid = tc * L * P / h; /* mrd_film_table.c */
        o->gamma = gp ? o->gamma : 1.0;
        return;
    }
    double R = root_scaled(x, lam), d = R - 1.0, iR = 1.0 / R, U = log1p(d);
    double q = ip_shape(x, d, iR, U), c = tc * L / (h * lam * lam);
    o->ip = c * L * q / 18.0;
    /* h tau_c^2/(3 eta s) = (2/3) tau_c L/(h lambda) */
    o->p_mid = 2.0 / 3.0 * c * lam * (d * (0.5 * d + (d + x->ia) * iR) + 0.5 * x->ia);
    o->gamma = x->want_gamma ? 9.0 * lam * lam * R / q - 2.0 : 1.0;
}

static void station_solve(const fast_ctx *x, double h, double s, double ty, station *o)
{
    if (ty == 0.0) {
        station_newtonian(x->hl, x->eta, h, s, o);
        return;
    }
    if (ty < 0.0 || x->reference) { /* paper-compat (clip off, §2.11) or reference */
        rd_mrd_column c;
        rd_mrd_column_solve(x->f, h, s, ty, &c);
        o->ip = c.i_p, o->p_mid = c.p_mid, o->gamma = NAN;
        return;
    }
    double tc = x->kc * ty;
    if (6.0 * x->eta_c * s * x->hl <= tc * h * h) /* full core, as in column_solve */
        station_newtonian(x->hl, x->eta_c, h, s, o);
    else
        station_partial(x, h, s, tc, o);
}

double rd_mrd_station_ip(const rd_mrd_film *f, double h, double s, double tau_y, double *p_mid,
                         double *gamma)
{
    assert(f != NULL && h > 0.0 && s >= 0.0);
    fast_ctx x;
    fast_ctx_init(&x, f, true);
    station o;
    station_solve(&x, h, s, tau_y, &o);
    if (p_mid != NULL)
        *p_mid = o.p_mid;
    if (gamma != NULL)
        *gamma = o.gamma;
    return o.ip;
}

/* --------------------------------------------------------------- forces */

static const rd_mrd_arc *arc_of(const rd_mrd_film *f, rd_mrd_path path)
{
    return path == RD_MRD_PATH_TABLE ? &f->table_arc : &f->time_arc;
}

/* Node sums of the Jacobian: with W = 2R w_j, wi = W I_p and dh = W dI_p/dh
 * (total, through tau_y(h) too; 0 where h is clamped),
 *   hh = sum dh (cos, sin)(cos, sin)^T, a = d(sum wi (cos, sin))/d phi_v,
 *   b = d(sum wi (cos, sin))/d|v|. */
typedef struct jac_sums {
    double hxx, hxy, hyy, ax, ay, bx, by;
    bool analytic; /* every node had a derivative */
} jac_sums;

/* d ln I_p/d ln h at fixed s: -1 - 2 gamma at fixed tau_y, plus (1 - gamma)
 * d ln tau_y/d ln h with H = I N/(2h), d ln H/d ln h = -1 (physics-spec §2.9). */
static double dlog_h(const rd_mrd_film *f, double current, double h, double ty, double gamma)
{
    double d = -1.0 - 2.0 * gamma;
    if (ty > 0.0 && gamma != 1.0) {
        double H = rd_field_in_gap(current, f->p.turns, h);
        d -= (1.0 - gamma) * H * rd_yield_stress_dH(&f->p.yield, H) / ty;
    }
    return d;
}

/* One node's Jacobian terms. phi = phi_v + psi_j with psi_j fixed, so h
 * moves with phi_v (dh/dphi = x sin phi - y cos phi) and s = |v| cos psi_j
 * with |v|: dI/d|v| = gamma I/|v|. */
static void jac_node(const rd_mrd_film *f, const rd_mrd_state *st, double v, double cp, double sp,
                     double h, bool clamped, double ty, const station *o, double wi, jac_sums *js)
{
    js->analytic = js->analytic && !isnan(o->gamma);
    double dh = clamped ? 0.0 : wi / h * dlog_h(f, st->current, h, ty, o->gamma);
    double hphi = st->x * sp - st->y * cp, ds = o->gamma * wi / v;
    js->hxx += dh * cp * cp, js->hxy += dh * cp * sp, js->hyy += dh * sp * sp;
    js->ax += dh * hphi * cp - wi * sp, js->ay += dh * hphi * sp + wi * cp;
    js->bx += ds * cp, js->by += ds * sp;
}

/* The node sum of physics-spec §2.7 for |v| = v > 0 (cos, sin phi_v) = (cv,
 * sv); Jacobian sums into js if non-NULL. */
static void force_sum(const fast_ctx *x, const rd_mrd_arc *a, const rd_mrd_state *st, double v,
                      rd_mrd_force *out, jac_sums *js)
{
    const rd_mrd_film *f = x->f;
    double c = f->p.clearance, two_r = 2.0 * f->p.radius, cv = st->vx / v, sv = st->vy / v;
    double fx = 0.0, fy = 0.0, cmax = 1.0, smax = 0.0;
    for (int j = 0; j < a->n; j++) {
        /* phi = phi_v + psi: rotate the tabulated offsets, no trig per node. */
        double cp = cv * a->cos_psi[j] - sv * a->sin_psi[j];
        double sp = sv * a->cos_psi[j] + cv * a->sin_psi[j];
        double h = c - st->x * cp - st->y * sp;
        bool clamped = h < f->h_guard;
        h = clamped ? f->h_guard : h;
        double ty = rd_mrd_tau_y(f, st->current, h);
        station o;
        station_solve(x, h, v * a->cos_psi[j], ty, &o);
        double wi = two_r * a->w[j] * o.ip;
        fx -= wi * cp, fy -= wi * sp;
        if (o.p_mid > out->p_max)
            out->p_max = o.p_mid, cmax = cp, smax = sp;
        if (js != NULL)
            jac_node(f, st, v, cp, sp, h, clamped, ty, &o, wi, js);
    }
    out->fx = fx, out->fy = fy;
    out->phi_pmax = out->p_max > 0.0 ? atan2(smax, cmax) : 0.0;
}

/* Common prologue: contact flags and |v|; false if there is no squeeze. */
static bool force_begin(const rd_mrd_film *f, const rd_mrd_state *st, rd_mrd_force *out, double *v)
{
    assert(f != NULL && st != NULL && out != NULL && f->store != NULL);
    memset(out, 0, sizeof *out);
    out->h_least = f->p.clearance - hypot(st->x, st->y); /* thinnest film anywhere (§2.1) */
    out->contact = out->h_least < f->h_guard;
    *v = hypot(st->vx, st->vy);
    return *v > 0.0 && isfinite(*v); /* no squeeze, no force (§2.7) */
}

void rd_mrd_force_eval(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *st,
                       rd_mrd_force *out)
{
    if (rd_mrd_film_is_gn(f)) { /* Herschel-Bulkley, Casson: mrd_film_gn.c */
        rd_mrd_gn_force(f, path, st, out, NULL);
        return;
    }
    double v;
    fast_ctx x;
    fast_ctx_init(&x, f, false);
    x.tab = path == RD_MRD_PATH_TIME && f->itab.node != NULL ? &f->itab : NULL;
    if (force_begin(f, st, out, &v))
        force_sum(&x, arc_of(f, path), st, v, out, NULL);
}

void rd_mrd_force_eval_reference(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *st,
                                 rd_mrd_force *out)
{
    if (rd_mrd_film_is_gn(f)) {
        rd_mrd_gn_force(f, path, st, out, NULL);
        return;
    }
    double v;
    fast_ctx x;
    fast_ctx_init(&x, f, false);
    x.reference = true;
    if (force_begin(f, st, out, &v))
        force_sum(&x, arc_of(f, path), st, v, out, NULL);
}

void rd_mrd_force_eval_jac(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *st,
                           rd_mrd_force *out, double jac[2][4])
{
    if (rd_mrd_film_is_gn(f)) {
        rd_mrd_gn_force(f, path, st, out, jac);
        return;
    }
    double v;
    jac_sums js = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, true};
    fast_ctx x;
    fast_ctx_init(&x, f, true);
    x.tab = path == RD_MRD_PATH_TIME && f->itab.node != NULL ? &f->itab : NULL;
    if (force_begin(f, st, out, &v))
        force_sum(&x, arc_of(f, path), st, v, out, &js);
    if (!(v > 0.0 && isfinite(v)) || !js.analytic) { /* v = 0: F is not smooth; tau_y < 0 */
        rd_mrd_force_jacobian_fd(f, path, st, jac);
        return;
    }
    /* dphi_v = (-sv dvx + cv dvy)/|v|, d|v| = cv dvx + sv dvy; F = -sum wi (cos, sin). */
    double cv = st->vx / v, sv = st->vy / v;
    jac[0][0] = js.hxx, jac[0][1] = js.hxy, jac[1][0] = js.hxy, jac[1][1] = js.hyy;
    jac[0][2] = js.ax * sv / v - js.bx * cv, jac[0][3] = -js.ax * cv / v - js.bx * sv;
    jac[1][2] = js.ay * sv / v - js.by * cv, jac[1][3] = -js.ay * cv / v - js.by * sv;
}

void rd_mrd_force_jacobian(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *st,
                           double jac[2][4])
{
    rd_mrd_force out;
    rd_mrd_force_eval_jac(f, path, st, &out, jac);
}

void rd_mrd_force_jacobian_fd(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *st,
                              double jac[2][4])
{
    /* Central differences: truncation ~ step^2, round-off ~ eps/step, both
     * balanced at step ~ cbrt(eps) times the variable's scale. */
    double d = cbrt(DBL_EPSILON), v = hypot(st->vx, st->vy);
    double vs = v > f->p.clearance ? v : f->p.clearance; /* c * 1/s floor */
    double step[4] = {d * f->p.clearance, d * f->p.clearance, d * vs, d * vs};
    for (int j = 0; j < 4; j++) {
        rd_mrd_state sp = *st, sm = *st;
        double *vp[4] = {&sp.x, &sp.y, &sp.vx, &sp.vy}, *vm[4] = {&sm.x, &sm.y, &sm.vx, &sm.vy};
        *vp[j] += step[j];
        *vm[j] -= step[j];
        rd_mrd_force fp, fm;
        rd_mrd_force_eval(f, path, &sp, &fp);
        rd_mrd_force_eval(f, path, &sm, &fm);
        jac[0][j] = (fp.fx - fm.fx) / (2.0 * step[j]);
        jac[1][j] = (fp.fy - fm.fy) / (2.0 * step[j]);
    }
}
