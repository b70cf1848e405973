/* mrd_film_gn.c - the short MR squeeze film with a bi-viscous Herschel-Bulkley
 * or Casson fluid (physics-spec §2.13; mrd_film.h).
 *
 * Each circumferential station is a parallel-plate channel of gap h with the
 * axial flow rate q(Z) = s Z (continuity, s = -dh/dt). With the wall stress
 * T = |p'| h/2 the flow rate of any law with shear rate gdot(t) is
 *     q = (h^2/2) G(T),   G = F(T)/T^2,   F(T) = int_0^T t gdot(t) dt
 * (integrate the velocity profile by parts; Rabinowitsch's relation), a
 * plug (core) for t <= tau_c and the law's post-yield branch above. F is
 * closed form for both laws. The end of the station, T_L, solves
 * (h^2/2) G(T_L) = s L/2 (Newton in the quadrature variable, safeguarded by
 * a bracket), and by parts (c = h^2/2, hl = L/2)
 *     I_p = int_0^hl Z |p'| dZ = T_L hl^2/h - c^2 B/(h s^2),   B = int_0^T_L G^2 dT,
 *     p_mid = (2/(h s)) (T_L s hl - c A),                       A = int_0^T_L G dT,
 *     dI_p/ds = 2 c^2 B/(h s^3),  d ln I_p/d ln h = -1 - 2 d ln I_p/d ln s,
 *     dI_p/dtheta = -(2 c^2/(h s^2)) int_0^T_L G F_theta/T^2 dT
 * for the material parameters theta (tau_y, K, n), F_theta closed form (the
 * boundary terms at tau_c vanish because gdot is continuous there). The
 * core part [0, tau_c] is closed form (G = T/(3 eta_c)); the yielded part is
 * Gauss-Legendre in v with T = T0 + (tau_c - T0) e^v, T0 = tau_y (HB) or 0
 * (Casson): there the integrands are entire in v but for a pole of 1/T^2 at
 * distance pi from the real axis, so panels of width <= 2 with 24 points
 * reach round-off (docs/mrd-model.md).
 */
#include "models/mrd_film.h"

#include <assert.h>
#include <float.h>
#include <math.h>
#include <string.h>

#define GN_PANEL 2.0   /* max panel width in v */
#define GN_FLOOR 1e-17 /* W below GN_FLOOR W_L contributes below round-off */

static const double pi = 3.14159265358979323846;

/* One station's law: the local parameters and derived constants. */
typedef struct gn_law {
    rd_constitutive law;
    rd_flow_params q;
    double ty, eta_c, tau_c, t0, m; /* m = 1/n (HB) */
    double fc;                      /* F(tau_c) = tau_c^3/(3 eta_c) */
} gn_law;

static void gn_law_init(gn_law *g, rd_constitutive law, const rd_flow_params *q)
{
    g->law = law, g->q = *q;
    g->ty = q->tau_y > 0.0 ? q->tau_y : 0.0;
    g->q.tau_y = g->ty;
    g->eta_c = law == RD_CONST_HB ? q->alpha * q->K / q->gdot_ref : q->alpha * q->eta;
    g->tau_c = rd_flow_core_stress(law, &g->q);
    g->t0 = law == RD_CONST_HB ? g->ty : 0.0;
    g->m = law == RD_CONST_HB ? 1.0 / q->n : 2.0;
    g->fc = g->tau_c * g->tau_c * g->tau_c / (3.0 * g->eta_c);
}

/* ln-derivative helper: u^(a+1) (ln u/(a+1) - 1/(a+1)^2) */
static double lint(double a, double u)
{
    double b = a + 1.0;
    return pow(u, b) * (log(u) / b - 1.0 / (b * b));
}

/* F(T) for T >= tau_c and, if dF is not NULL, F_theta for theta = (tau_y,
 * K, n) (HB) or (tau_y, -, -) (Casson); gdot(T) into *gd. */
static double gn_F(const gn_law *g, double T, double *gd, double *dF)
{
    const rd_flow_params *q = &g->q;
    double ty = g->ty, tc = g->tau_c;
    if (g->law == RD_CONST_HB) {
        double K = q->K, m = g->m, gr = q->gdot_ref;
        double U = (T - ty) / K, Uc = (tc - ty) / K;
        double Um = pow(U, m), Ucm = Uc > 0.0 ? pow(Uc, m) : 0.0;
        double f2 = (U * U * Um - Uc * Uc * Ucm) / (m + 2.0);
        double f1 = (U * Um - Uc * Ucm) / (m + 1.0);
        double Fh = gr * (K * K * f2 + K * ty * f1);
        if (gd)
            *gd = gr * Um;
        if (dF) {
            double e1 = Uc > 0.0 ? Ucm : 0.0;
            /* F_ty = -m gr int (w + ty) (w/K)^(m-1)/K dw */
            dF[0] = -m * gr * (K * f1 + ty * (Um - e1) / m);
            dF[1] = -(g->fc + m * Fh) / K;
            double l2 = lint(m + 1.0, U) - (Uc > 0.0 ? lint(m + 1.0, Uc) : 0.0);
            double l1 = lint(m, U) - (Uc > 0.0 ? lint(m, Uc) : 0.0);
            dF[2] = -m * m * gr * (K * K * l2 + K * ty * l1);
        }
        return g->fc + Fh;
    }
    double rt = sqrt(ty), r = sqrt(T), rc = sqrt(tc), eta = q->eta;
    double t52 = T * T * r - tc * tc * rc, t2 = T * T - tc * tc, t3 = T * T * T - tc * tc * tc;
    if (gd)
        *gd = (r - rt) * (r - rt) / eta;
    if (dF) {
        dF[0] = rt > 0.0 ? -(0.4 * t52 - 0.5 * rt * t2) / (eta * rt) : 0.0;
        dF[1] = dF[2] = 0.0;
    }
    return g->fc + (t3 / 3.0 - 0.8 * rt * t52 + 0.5 * ty * t2) / eta;
}

/* G = F/T^2 and dG/dT at T >= tau_c. */
static double gn_G(const gn_law *g, double T, double *dG)
{
    double gd, F = gn_F(g, T, &gd, NULL);
    if (dG)
        *dG = gd / T - 2.0 * F / (T * T * T);
    return F / (T * T);
}

/* T_L of a station with a yielded part: c G(T_L) = s hl, T_L > tau_c.
 * Newton in v = ln((T - t0)/(tau_c - t0)), bracketed. */
static double gn_end(const gn_law *g, double target)
{
    double w0 = g->tau_c - g->t0, lo = 0.0, hi = 1.0;
    while (gn_G(g, g->t0 + w0 * exp(hi), NULL) < target && hi < 700.0)
        lo = hi, hi *= 2.0;
    double v = 0.5 * (lo + hi);
    for (int it = 0; it < 100; it++) {
        double W = w0 * exp(v), dG, G = gn_G(g, g->t0 + W, &dG), f = G - target;
        if (f > 0.0)
            hi = v;
        else
            lo = v;
        double vn = v - f / (dG * W);
        if (!(vn > lo && vn < hi))
            vn = 0.5 * (lo + hi);
        double d = fabs(vn - v);
        v = vn;
        if (d <= 4.0 * DBL_EPSILON * (1.0 + fabs(v)) || hi - lo <= 4.0 * DBL_EPSILON * hi)
            break;
    }
    return g->t0 + w0 * exp(v);
}

/* T_L without a core (tau_c = 0: HB with tau_y = 0 and n >= 1, Casson with
 * tau_y = 0): G = F/T^2 is a power law, G = g_ref (T/K)^m/(m + 2) (HB) or
 * T/(3 eta) (Casson), inverted in closed form. */
static double gn_end_nocore(const gn_law *g, double target)
{
    if (g->law == RD_CONST_HB)
        return g->q.K * pow((g->m + 2.0) * target / g->q.gdot_ref, 1.0 / g->m);
    return 3.0 * g->q.eta * target;
}

/* The station integrals A, B and C_theta = int G F_theta/T^2 dT. */
typedef struct gn_sums {
    double A, B, C[3], D; /* D = int G'/T dT over the yielded part (core thickness) */
} gn_sums;

static void gn_core_sums(const gn_law *g, double Tm, gn_sums *s)
{
    double e = g->eta_c;
    s->A = Tm * Tm / (6.0 * e);
    s->B = Tm * Tm * Tm / (27.0 * e * e);
    s->C[0] = s->C[2] = 0.0;
    /* core F = T^3/(3 eta_c), eta_c proportional to K (HB) */
    s->C[1] = g->law == RD_CONST_HB ? -s->B / g->q.K : 0.0;
    s->D = 0.0;
}

static void gn_yield_sums(const rd_mrd_film *f, const gn_law *g, double TL, bool deriv, gn_sums *s)
{
    double w0 = g->tau_c - g->t0, wl = TL - g->t0, v0 = 0.0;
    if (!(w0 >= GN_FLOOR * wl)) /* no core or a negligible one: start where W counts */
        w0 = GN_FLOOR * wl;
    double V = log(wl / w0);
    if (!(V > v0))
        return;
    int panels = (int)ceil((V - v0) / GN_PANEL);
    double width = (V - v0) / panels;
    for (int p = 0; p < panels; p++)
        for (int i = 0; i < RD_MRD_GAUSS; i++) {
            double v = v0 + (p + f->gl_t[i]) * width, W = w0 * exp(v), T = g->t0 + W;
            double dF[3], gd, F = gn_F(g, T, &gd, deriv ? dF : NULL), G = F / (T * T);
            double wgt = f->gl_w[i] * width * W; /* dT = W dv */
            s->A += wgt * G;
            s->B += wgt * G * G;
            s->D += wgt * (gd / T - 2.0 * F / (T * T * T)) / T;
            for (int k = 0; deriv && k < 3; k++)
                s->C[k] += wgt * G * dF[k] / (T * T);
        }
}

int rd_mrd_gn_station(const rd_mrd_film *f, rd_constitutive law, const rd_flow_params *q, double h,
                      double s, rd_mrd_gn_station_out *o)
{
    assert(f != NULL && q != NULL && o != NULL && h > 0.0 && s >= 0.0);
    memset(o, 0, sizeof *o);
    gn_law g;
    gn_law_init(&g, law, q);
    if (!(g.tau_c >= 0.0) || !(g.eta_c > 0.0))
        return -1;
    double hl = 0.5 * f->p.length, c = 0.5 * h * h, target = s * hl / c;
    if (!(s > 0.0)) {
        o->gamma = 1.0;
        return 0;
    }
    gn_sums sm;
    double TL;
    /* core at the end: G(T) = T/(3 eta_c) reaches the target before tau_c */
    if (g.tau_c > 0.0 && g.tau_c / (3.0 * g.eta_c) >= target) {
        TL = 3.0 * g.eta_c * target;
        gn_core_sums(&g, TL, &sm);
        o->gdot_w = TL / g.eta_c;
        o->full_core = true;
        o->z_c = hl, o->v_c = h * hl;
    } else {
        TL = g.tau_c > 0.0 ? gn_end(&g, target) : gn_end_nocore(&g, target);
        gn_core_sums(&g, g.tau_c, &sm);
        gn_yield_sums(f, &g, TL, true, &sm);
        gn_F(&g, TL, &o->gdot_w, NULL);
        o->z_c = c * g.tau_c / (3.0 * g.eta_c * s);
        o->v_c = h * o->z_c + g.tau_c * h * c * sm.D / s;
    }
    o->ip = TL * hl * hl / h - c * c * sm.B / (h * s * s);
    o->p_mid = 2.0 / (h * s) * (TL * s * hl - c * sm.A);
    o->dip_ds = 2.0 * c * c * sm.B / (h * s * s * s);
    o->gamma = o->ip > 0.0 ? s * o->dip_ds / o->ip : 1.0;
    for (int k = 0; k < 3; k++)
        o->dip_dtheta[k] = -2.0 * c * c / (h * s * s) * sm.C[k];
    o->x_l = 2.0 * TL / h;
    o->tau_c = g.tau_c;
    return 0;
}

/* The fluid of film f as an rd_mr_fluid (its law's local parameters). */
static rd_mr_fluid film_fluid(const rd_mrd_film *f)
{
    rd_mr_fluid fl;
    memset(&fl, 0, sizeof fl);
    fl.law = f->p.law;
    fl.viscosity = f->p.viscosity;
    fl.core_ratio = f->p.core_ratio;
    fl.yield = f->p.yield;
    fl.shear_rate_ref = f->p.shear_rate_ref;
    fl.consistency = f->p.consistency;
    fl.flow_index = f->p.flow_index;
    return fl;
}

bool rd_mrd_film_is_gn(const rd_mrd_film *f)
{
    return f->p.law == RD_CONST_HB || f->p.law == RD_CONST_CASSON;
}

/* d I_p/d h at fixed s, current and position: the explicit h (d ln I_p/d ln
 * h = -1 - 2 gamma) plus the material parameters through H = I N/(2h), dH/dh
 * = -H/h (physics-spec §2.9). */
static double dip_dh(const rd_mr_fluid *fl, double H, double h, const rd_mrd_gn_station_out *o)
{
    double d = o->ip / h * (-1.0 - 2.0 * o->gamma), dHdh = -H / h;
    double dth[3] = {rd_yield_stress_dH(&fl->yield, H), 0.0, 0.0};
    if (fl->law == RD_CONST_HB) {
        dth[1] = rd_field_law_dH(&fl->consistency, H);
        dth[2] = rd_field_law_dH(&fl->flow_index, H);
    }
    if (rd_yield_stress_eval(&fl->yield, H) <= 0.0)
        dth[0] = 0.0; /* clipped at 0 */
    for (int k = 0; k < 3; k++)
        d += o->dip_dtheta[k] * dth[k] * dHdh;
    return d;
}

void rd_mrd_gn_force(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *st,
                     rd_mrd_force *out, double jac[2][4])
{
    memset(out, 0, sizeof *out);
    out->h_least = f->p.clearance - hypot(st->x, st->y);
    out->contact = out->h_least < f->h_guard;
    double v = hypot(st->vx, st->vy);
    if (jac)
        memset(jac, 0, 8 * sizeof(double));
    if (!(v > 0.0 && isfinite(v))) {
        if (jac)
            rd_mrd_force_jacobian_fd(f, path, st, jac);
        return;
    }
    const rd_mrd_arc *a = path == RD_MRD_PATH_TABLE ? &f->table_arc : &f->time_arc;
    rd_mr_fluid fl = film_fluid(f);
    double c = f->p.clearance, two_r = 2.0 * f->p.radius, cv = st->vx / v, sv = st->vy / v;
    double fx = 0, fy = 0, cmax = 1, smax = 0, hxx = 0, hxy = 0, hyy = 0, ax = 0, ay = 0, bx = 0,
           by = 0;
    for (int j = 0; j < a->n; j++) {
        double cp = cv * a->cos_psi[j] - sv * a->sin_psi[j];
        double sp = sv * a->cos_psi[j] + cv * a->sin_psi[j];
        double h = c - st->x * cp - st->y * sp;
        bool clamped = h < f->h_guard;
        h = clamped ? f->h_guard : h;
        double H = rd_field_in_gap(st->current, f->p.turns, h);
        rd_flow_params q = rd_fluid_flow_params(&fl, H);
        rd_mrd_gn_station_out o;
        rd_mrd_gn_station(f, fl.law, &q, h, v * a->cos_psi[j], &o);
        double W = two_r * a->w[j], wi = W * o.ip;
        fx -= wi * cp, fy -= wi * sp;
        if (o.p_mid > out->p_max)
            out->p_max = o.p_mid, cmax = cp, smax = sp;
        if (!jac)
            continue;
        double dh = clamped ? 0.0 : W * dip_dh(&fl, H, h, &o);
        double hphi = st->x * sp - st->y * cp, ds = W * o.dip_ds * a->cos_psi[j];
        hxx += dh * cp * cp, hxy += dh * cp * sp, hyy += dh * sp * sp;
        ax += dh * hphi * cp - wi * sp, ay += dh * hphi * sp + wi * cp;
        bx += ds * cp, by += ds * sp;
    }
    out->fx = fx, out->fy = fy;
    out->phi_pmax = out->p_max > 0.0 ? atan2(smax, cmax) : 0.0;
    if (!jac)
        return;
    /* as rd_mrd_force_eval_jac: h moves with phi_v, s = |v| cos psi_j */
    jac[0][0] = hxx, jac[0][1] = hxy, jac[1][0] = hxy, jac[1][1] = hyy;
    jac[0][2] = ax * sv / v - bx * cv, jac[0][3] = -ax * cv / v - bx * sv;
    jac[1][2] = ay * sv / v - by * cv, jac[1][3] = -ay * cv / v - by * sv;
}

bool rd_mrd_gn_orbit(const rd_mrd_film *f, const rd_mrd_orbit *o, rd_mrd_orbit_result *r)
{
    if (!rd_mrd_orbit_valid(f, o))
        return false;
    memset(r, 0, sizeof *r);
    const rd_mrd_arc *a = &f->table_arc;
    rd_mr_fluid fl = film_fluid(f);
    double two_r = 2.0 * f->p.radius, hl = 0.5 * f->p.length, v = o->e * fabs(o->whirl);
    double fr = 0, ft = 0, vcore = 0, vfull = 0, vgap = 0;
    for (int j = 0; j < a->n; j++) {
        /* as orbit_accumulate (mrd_orbit.c): theta = pi/2 + psi from the line of centres */
        double ct = -a->sin_psi[j], theta = 0.5 * pi + atan2(a->sin_psi[j], a->cos_psi[j]);
        double h = f->p.clearance - o->e * cos(theta);
        h = h < f->h_guard ? f->h_guard : h;
        double H = rd_field_in_gap(o->current, f->p.turns, h);
        rd_flow_params q = rd_fluid_flow_params(&fl, H);
        rd_mrd_gn_station_out so;
        rd_mrd_gn_station(f, fl.law, &q, h, v * a->cos_psi[j], &so);
        double w = two_r * a->w[j];
        fr -= w * so.ip * ct;
        ft -= w * so.ip * a->cos_psi[j];
        vcore += w * so.v_c;
        vfull += w * h * so.z_c;
        vgap += w * h * hl;
        r->tau_y_max = q.tau_y > r->tau_y_max ? q.tau_y : r->tau_y_max;
        r->gdot_wall_max = fmax(r->gdot_wall_max, so.gdot_w);
        if (so.p_mid > r->p_max)
            r->p_max = so.p_mid, r->theta_pmax = theta;
    }
    r->f_r = fr, r->f_t = ft;
    r->k_eq = -fr / o->e;
    r->c_eq = -ft / (o->e * fabs(o->whirl));
    r->core_fraction = vgap > 0 ? vcore / vgap : 0.0;
    r->full_core_fraction = vgap > 0 ? vfull / vgap : 0.0;
    r->contact = f->p.clearance - o->e <= f->h_guard;
    return true;
}
