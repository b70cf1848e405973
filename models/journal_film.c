/* journal_film.c - short plain journal bearing (journal_film.h). */
#include "models/journal_film.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <string.h>

static const double pi = 3.14159265358979323846;

static bool positive(double v)
{
    return isfinite(v) && v > 0.0;
}

int rd_journal_film_init(rd_journal_film *j, const rd_journal_params *p)
{
    assert(j != NULL && p != NULL);
    memset(j, 0, sizeof *j);
    if (!positive(p->length) || !positive(p->radius) || !positive(p->clearance) ||
        !positive(p->viscosity) || p->nodes < 1 || p->nodes > RD_MRD_MAX_NODES ||
        (p->cavitation != RD_JOURNAL_PI && p->cavitation != RD_JOURNAL_2PI))
        return -EINVAL;
    /* A Newtonian film: zero yield stress, no coil; core_ratio is unused then
     * but must pass the film's check. One node set serves both paths. */
    rd_mrd_params m;
    memset(&m, 0, sizeof m);
    m.length = p->length;
    m.radius = p->radius;
    m.clearance = p->clearance;
    m.viscosity = p->viscosity;
    m.core_ratio = 2.0;
    m.turns = 0.0;
    m.yield.law = RD_YIELD_ZERO;
    m.yield.field_unit = m.yield.stress_unit = 1.0;
    m.law = RD_CONST_NEWTONIAN;
    m.nodes = m.table_nodes = p->nodes;
    m.h_min = 0.0; /* the film's guard: 1e-3 c */
    int rc = rd_mrd_film_init(&j->film, &m);
    if (rc != 0)
        return rc;
    j->p = *p;
    return 0;
}

void rd_journal_film_free(rd_journal_film *j)
{
    if (j != NULL)
        rd_mrd_film_free(&j->film);
}

/* The pi film at (d, ve): force into f, d f / d (d, ve) into jac when not NULL.
 * At ve = 0 the pi film is not differentiable in ve (the arc flips); its
 * one-sided tangent along +x is taken, exact at d = 0 where f = -C0 ve. */
static bool pi_film(const rd_journal_film *j, const double d[2], const double ve[2], double f[2],
                    double jac[2][4])
{
    rd_mrd_state st = {d[0], d[1], ve[0], ve[1], 0.0};
    rd_mrd_force out;
    if (jac != NULL && st.vx == 0.0 && st.vy == 0.0) {
        rd_mrd_state s1 = st;
        s1.vx = 1e-9 * j->p.clearance; /* [m/s]: far below |ve| of any real motion */
        rd_mrd_force_jacobian(&j->film, RD_MRD_PATH_TIME, &s1, jac);
        rd_mrd_force_eval(&j->film, RD_MRD_PATH_TIME, &st, &out);
    } else if (jac != NULL) {
        rd_mrd_force_eval_jac(&j->film, RD_MRD_PATH_TIME, &st, &out, jac);
    } else {
        rd_mrd_force_eval(&j->film, RD_MRD_PATH_TIME, &st, &out);
    }
    f[0] = out.fx;
    f[1] = out.fy;
    return out.contact;
}

bool rd_journal_force(const rd_journal_film *j, double omega, const double d[2], const double v[2],
                      double f[2], double jac[2][4])
{
    assert(j != NULL && d != NULL && v != NULL && f != NULL);
    const double w2 = 0.5 * omega;
    const double ve[2] = {v[0] + w2 * d[1], v[1] - w2 * d[0]};
    double J[2][4], Jm[2][4];
    bool contact = pi_film(j, d, ve, f, jac ? J : NULL);
    if (j->p.cavitation == RD_JOURNAL_2PI) {
        /* the other half-arc: its pressure at ve is minus the pi film's at -ve */
        const double vm[2] = {-ve[0], -ve[1]};
        double fm[2];
        contact = pi_film(j, d, vm, fm, jac ? Jm : NULL) || contact;
        f[0] -= fm[0];
        f[1] -= fm[1];
        if (jac)
            for (int i = 0; i < 2; i++) {
                J[i][0] -= Jm[i][0], J[i][1] -= Jm[i][1];
                J[i][2] += Jm[i][2], J[i][3] += Jm[i][3];
            }
    }
    if (jac)
        for (int i = 0; i < 2; i++) {
            /* chain rule through ve = (vx + w2 dy, vy - w2 dx) */
            jac[i][0] = J[i][0] - w2 * J[i][3];
            jac[i][1] = J[i][1] + w2 * J[i][2];
            jac[i][2] = J[i][2];
            jac[i][3] = J[i][3];
        }
    return contact;
}

double rd_journal_short_load(rd_journal_cavitation cav, double eps)
{
    double e2 = eps * eps, o = 1.0 - e2;
    if (cav == RD_JOURNAL_2PI)
        return pi * eps / (2.0 * o * sqrt(o));
    return eps * sqrt(16.0 * e2 + pi * pi * o) / (4.0 * o * o);
}

/* The closed-form equilibrium of the pi film as the first guess: eps from the
 * load by bisection on the monotonic W(eps), the journal at the attitude angle
 * phi from the load line, turned with the spin (tan phi = pi sqrt(1 - eps^2) /
 * (4 eps); 90 degrees for the 2pi film). */
static void guess(const rd_journal_film *j, double omega, const double w[2], double d[2])
{
    const rd_journal_params *p = &j->p;
    double scale =
        p->viscosity * omega * p->radius * pow(p->length, 3) / (p->clearance * p->clearance);
    double W = hypot(w[0], w[1]) / scale, lo = 0.0, hi = 0.999;
    for (int k = 0; k < 60; k++) {
        double mid = 0.5 * (lo + hi);
        if (rd_journal_short_load(p->cavitation, mid) < W)
            lo = mid;
        else
            hi = mid;
    }
    double eps = 0.5 * (lo + hi);
    double phi =
        p->cavitation == RD_JOURNAL_2PI ? 0.5 * pi : atan2(pi * sqrt(1.0 - eps * eps), 4.0 * eps);
    /* the journal moves along the load, turned by phi in the spin's sense */
    double ang = atan2(w[1], w[0]) + (omega > 0.0 ? phi : -phi);
    d[0] = eps * p->clearance * cos(ang);
    d[1] = eps * p->clearance * sin(ang);
}

int rd_journal_equilibrium(const rd_journal_film *j, double omega, const double w[2], double d[2])
{
    assert(j != NULL && w != NULL && d != NULL);
    const double c = j->p.clearance, W = hypot(w[0], w[1]), zero[2] = {0.0, 0.0};
    if (!(omega > 0.0) || !(W > 0.0) || !isfinite(W))
        return -1;
    guess(j, omega, w, d);
    double f[2], J[2][4], r[2], norm;
    rd_journal_force(j, omega, d, zero, f, J);
    r[0] = f[0] + w[0], r[1] = f[1] + w[1], norm = hypot(r[0], r[1]);
    for (int it = 0; it < 50 && norm > 1e-12 * W; it++) {
        double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
        if (!(fabs(det) > 0.0))
            return -1;
        double dx = -(J[1][1] * r[0] - J[0][1] * r[1]) / det;
        double dy = -(-J[1][0] * r[0] + J[0][0] * r[1]) / det;
        double lam = 1.0, t[2], tn = INFINITY;
        for (int ls = 0; ls < 40; ls++, lam *= 0.5) {
            t[0] = d[0] + lam * dx, t[1] = d[1] + lam * dy;
            if (hypot(t[0], t[1]) >= 0.999 * c)
                continue;
            rd_journal_force(j, omega, t, zero, f, NULL);
            tn = hypot(f[0] + w[0], f[1] + w[1]);
            if (tn < norm)
                break;
        }
        if (!(tn < norm))
            break;
        d[0] = t[0], d[1] = t[1];
        rd_journal_force(j, omega, d, zero, f, J);
        r[0] = f[0] + w[0], r[1] = f[1] + w[1], norm = hypot(r[0], r[1]);
    }
    return norm <= 1e-9 * W && hypot(d[0], d[1]) < 0.999 * c ? 0 : -1;
}
