/* mrd_orbit.c - the MRD film on a circular centred orbit: stations, pressure,
 * yield surfaces and the characterisation row of the `mrd` analysis
 * (physics-spec §2.10, docs/mrd-model.md). Split from mrd_film.c; only the
 * public model API is used. */
#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "models/mrd_film.h"

static const double pi = 3.14159265358979323846;

/* --------------------------------------------------------------- orbits */

bool rd_mrd_orbit_valid(const rd_mrd_film *f, const rd_mrd_orbit *o)
{
    return o != NULL && isfinite(o->e) && o->e > 0.0 && o->e < f->p.clearance &&
           isfinite(o->whirl) && o->whirl != 0.0 && isfinite(o->current);
}

/* Station at theta: h = c - e cos(theta), -hdot = e |Omega| sin(theta) (§2.1).
 */
bool rd_mrd_orbit_station(const rd_mrd_film *f, const rd_mrd_orbit *o, double theta,
                          rd_mrd_column *col)
{
    double h = f->p.clearance - o->e * cos(theta), s = o->e * fabs(o->whirl) * sin(theta);
    h = h < f->h_guard ? f->h_guard : h;
    bool squeezed = s > 0.0;
    rd_mrd_column_solve(f, h, squeezed ? s : 0.0, rd_mrd_tau_y(f, o->current, h), col);
    if (!squeezed) { /* pi-film: the cavitated half carries ambient pressure */
        col->p_mid = col->p_zc = col->i_p = col->v_c = 0.0;
    }
    return squeezed;
}

double rd_mrd_orbit_pressure(const rd_mrd_film *f, const rd_mrd_orbit *o, double theta, double z)
{
    rd_mrd_column col;
    if (!rd_mrd_orbit_station(f, o, theta, &col))
        return 0.0;
    return rd_mrd_column_pressure(f, &col, z);
}

bool rd_mrd_orbit_yield_surface(const rd_mrd_film *f, const rd_mrd_orbit *o, double theta, double z,
                                double *y_lo, double *y_hi)
{
    rd_mrd_column col;
    if (!rd_mrd_orbit_station(f, o, theta, &col)) {
        *y_lo = *y_hi = 0.5 * col.h;
        return false;
    }
    return rd_mrd_column_yield_surface(f, &col, z, y_lo, y_hi);
}

/* Golden-section search for the maximum of p_mid(theta) on [a, b]. */
static void refine_pmax(const rd_mrd_film *f, const rd_mrd_orbit *o, double a, double b,
                        rd_mrd_orbit_result *r)
{
    const double gr = 0.5 * (sqrt(5.0) - 1.0);
    double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
    double f1 = rd_mrd_orbit_pressure(f, o, x1, 0.0), f2 = rd_mrd_orbit_pressure(f, o, x2, 0.0);
    while (b - a > 1e-12) {
        if (f1 >= f2) {
            b = x2, x2 = x1, f2 = f1, x1 = b - gr * (b - a);
            f1 = rd_mrd_orbit_pressure(f, o, x1, 0.0);
        } else {
            a = x1, x1 = x2, f1 = f2, x2 = a + gr * (b - a);
            f2 = rd_mrd_orbit_pressure(f, o, x2, 0.0);
        }
    }
    double fm = f1 >= f2 ? f1 : f2;
    if (fm > r->p_max) {
        r->p_max = fm;
        r->theta_pmax = f1 >= f2 ? x1 : x2;
    }
}

/* Running sums over the squeeze half 0 < theta < pi (table path). */
typedef struct orbit_sums {
    double fr, ft, vcore, vfull, vgap;
    int jmax;
} orbit_sums;

/* The wall shear rate of a squeezed station: wall stress tau_w = x_L h/2 on
 * the bilinear law (physics-spec §2.2), core line below tau_c. */
static double wall_rate(const rd_mrd_film *f, const rd_mrd_column *col)
{
    if (!(col->s > 0.0))
        return 0.0;
    double tw = 0.5 * col->x_l * col->h, eta = f->p.viscosity;
    return tw <= col->tau_c ? tw / (f->p.core_ratio * eta) : (tw - col->tau_y) / eta;
}

static void orbit_accumulate(const rd_mrd_film *f, const rd_mrd_orbit *o, orbit_sums *sum,
                             rd_mrd_orbit_result *r)
{
    const rd_mrd_arc *a = &f->table_arc;
    double two_r = 2.0 * f->p.radius, hl = 0.5 * f->p.length;
    for (int j = 0; j < a->n; j++) {
        /* phi_v = pi/2 at t = 0: theta = pi/2 + psi. */
        double ct = -a->sin_psi[j], theta = 0.5 * pi + atan2(a->sin_psi[j], a->cos_psi[j]);
        rd_mrd_column col;
        rd_mrd_orbit_station(f, o, theta, &col);
        double w = two_r * a->w[j];
        sum->fr -= w * col.i_p * ct;
        sum->ft -= w * col.i_p * a->cos_psi[j];
        sum->vcore += w * col.v_c;
        sum->vfull += w * col.h * col.z_c;
        sum->vgap += w * col.h * hl;
        r->tau_y_max = col.tau_y > r->tau_y_max ? col.tau_y : r->tau_y_max;
        r->gdot_wall_max = fmax(r->gdot_wall_max, wall_rate(f, &col));
        if (col.p_mid > r->p_max) {
            r->p_max = col.p_mid, r->theta_pmax = theta;
            sum->jmax = j;
        }
    }
}

bool rd_mrd_orbit_characterise(const rd_mrd_film *f, const rd_mrd_orbit *o, rd_mrd_orbit_result *r)
{
    assert(f != NULL && r != NULL && f->store != NULL);
    if (rd_mrd_film_is_gn(f)) /* Herschel-Bulkley, Casson: mrd_film_gn.c */
        return rd_mrd_gn_orbit(f, o, r);
    if (!rd_mrd_orbit_valid(f, o))
        return false;
    memset(r, 0, sizeof *r);
    orbit_sums sum = {0.0, 0.0, 0.0, 0.0, 0.0, -1};
    orbit_accumulate(f, o, &sum, r);
    /* The thinnest film (theta = 0) bounds tau_y for the usual rising laws. */
    double h0 = f->p.clearance - o->e;
    h0 = h0 < f->h_guard ? f->h_guard : h0;
    double ty0 = rd_mrd_tau_y(f, o->current, h0);
    r->tau_y_max = ty0 > r->tau_y_max ? ty0 : r->tau_y_max;
    if (sum.jmax >= 0) {
        const rd_mrd_arc *a = &f->table_arc;
        int lo = sum.jmax > 0 ? sum.jmax - 1 : -1, hi = sum.jmax + 1;
        double tlo = lo < 0 ? 0.0 : 0.5 * pi + atan2(a->sin_psi[lo], a->cos_psi[lo]);
        double thi = hi >= a->n ? pi : 0.5 * pi + atan2(a->sin_psi[hi], a->cos_psi[hi]);
        refine_pmax(f, o, tlo, thi, r);
    }
    r->f_r = sum.fr, r->f_t = sum.ft;
    r->k_eq = -sum.fr / o->e;
    r->c_eq = -sum.ft / (o->e * fabs(o->whirl));
    r->core_fraction = sum.vgap > 0.0 ? sum.vcore / sum.vgap : 0.0;
    r->full_core_fraction = sum.vgap > 0.0 ? sum.vfull / sum.vgap : 0.0;
    r->contact = h0 <= f->h_guard;
    return true;
}
