/* solver_auto.c - integration settings chosen from the model (solver_auto.h). */
#include "model/solver_auto.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_math.h"
#include "base/rd_status.h"
#include "model/linearise.h"
#include "solvers/modal.h"

/* The defaults of this file; docs/solver-defaults.md derives and measures them. */
#define AUTO_RTOL 1e-4   /* relative tolerance when none is given */
#define AUTO_RESOLVE 0.1 /* atol = rtol x AUTO_RESOLVE x L */
#define AUTO_AMPL 2.0    /* rtol = AUTO_RTOL / max(1, D / AUTO_AMPL), D the amplification */
#define AUTO_FAST 10.0   /* a mode is fast above AUTO_FAST x the excitation frequency */

/* cos(alpha_k) of the A(alpha)-stability wedge of BDF order k = 3, 4, 5
 * (alpha = 86.03, 73.35, 51.84 deg; Hairer & Wanner, Solving ODEs II, Table V.2.3). */
static const double bdf_cos_alpha[6] = {0, 0, 0, 0.069245, 0.286600, 0.617860};

struct rd_solver_cache {
    bool lin_ok;
    rd_linear lin;
    char lin_err[160];
    int nmodes;
    double *wn, *zeta; /* natural frequency |lambda| [rad/s] and damping ratio per mode */
    rd_unbalance_load *loads;
    int nload;
};

void rd_solver_cache_free(rd_model *m)
{
    struct rd_solver_cache *c = m ? m->solver_cache : NULL;
    if (!c)
        return;
    if (c->lin_ok)
        rd_linear_free(&c->lin);
    free(c->wn);
    free(c->zeta);
    free(c->loads);
    free(c);
    m->solver_cache = NULL;
}

/* The unbalance loads of m as the harmonic solver takes them: m e sampled at
 * omega = 1 rad/s (mass = m e, eccentricity = 1), on free nodes only. */
static void collect_loads(const rd_model *m, struct rd_solver_cache *c)
{
    c->loads = calloc(m->nblocks + 1, sizeof(*c->loads));
    for (size_t i = 0; c->loads && i < m->nblocks; i++) {
        const rd_block *b = &m->blocks[i].b;
        rd_harmonic_load f;
        if (!b->type->harmonic_load || b->type->harmonic_load(b, 1.0, &f) != RD_OK ||
            f.port >= b->nports)
            continue;
        size_t ix = rd_model_port_dof(m, (int)i, f.port, 0);
        size_t iy = rd_model_port_dof(m, (int)i, f.port, 1);
        if (ix >= m->ndof || iy >= m->ndof)
            continue;
        c->loads[c->nload++] = (rd_unbalance_load){.ix = (int)ix,
                                                   .iy = (int)iy,
                                                   .mass = f.amplitude,
                                                   .eccentricity = 1.0,
                                                   .phase = f.phase};
    }
}

/* Natural frequencies and damping ratios of the system at rest (omega = 0). */
static void rest_modes(struct rd_solver_cache *c)
{
    rd_modal_result res = {0};
    if (rd_modal_solve(&c->lin.sys, 0.0, c->lin.n, NULL, &res) == RD_OK && res.count > 0) {
        c->wn = malloc((size_t)res.count * sizeof(double));
        c->zeta = malloc((size_t)res.count * sizeof(double));
        if (c->wn && c->zeta) {
            for (int k = 0; k < res.count; k++) {
                c->wn[k] = hypot(res.modes[k].re, res.modes[k].im);
                c->zeta[k] = res.modes[k].zeta;
            }
            c->nmodes = res.count;
        }
    } else {
        snprintf(c->lin_err, sizeof(c->lin_err), "modal analysis at rest failed: %s",
                 rd_modal_result_errmsg(&res));
        c->lin_ok = false;
        rd_linear_free(&c->lin);
    }
    rd_modal_result_free(&res);
}

static struct rd_solver_cache *cache_get(rd_model *m)
{
    if (m->solver_cache)
        return m->solver_cache;
    struct rd_solver_cache *c = calloc(1, sizeof(*c));
    if (!c)
        return NULL;
    int rc = rd_linearise(m, false, &c->lin);
    c->lin_ok = rc == RD_OK;
    if (!c->lin_ok)
        snprintf(c->lin_err, sizeof(c->lin_err), "linearisation at rest failed: %s",
                 rc == RD_ENOMEM ? "out of memory" : rd_linear_errmsg(&c->lin));
    else
        rest_modes(c);
    collect_loads(m, c);
    m->solver_cache = c;
    return c;
}

/* The smallest positive value of the real parameter `name` over the blocks. */
static void min_block_length(const rd_model *m, const char *name, const char *what, double *L,
                             char *from, size_t len)
{
    for (size_t i = 0; i < m->nblocks; i++) {
        double v;
        if (rd_block_param(&m->blocks[i].b, name, &v) && v > 0 && isfinite(v) && v < *L) {
            *L = v;
            snprintf(from, len, "%s of %s", what, m->blocks[i].b.name);
        }
    }
}

/* Translating mass: the sum of M over the x rows and x columns (a consistent
 * mass matrix keeps the total), and the unbalance m e over the loads. */
static double unbalance_ratio(const struct rd_solver_cache *c)
{
    double mt = 0, me = 0;
    int n = c->lin.n;
    for (int i = 0; i < n; i++)
        for (int j = 0; c->lin.dofs[i].kind == 'x' && j < n; j++)
            if (c->lin.dofs[j].kind == 'x')
                mt += c->lin.M[(size_t)i * (size_t)n + (size_t)j];
    for (int k = 0; k < c->nload; k++)
        me += fabs(c->loads[k].mass * c->loads[k].eccentricity);
    return mt > 0 ? me / mt : 0;
}

/* Largest translation amplitude of the linear unbalance response at w [rad/s]. */
static double unbalance_amplitude(const struct rd_solver_cache *c, double w)
{
    if (!c->lin_ok || c->nload == 0 || !(w > 0))
        return 0;
    int n = c->lin.n;
    double complex *x = malloc((size_t)n * sizeof(*x));
    double a = 0;
    if (x && rd_unbalance_solve(&c->lin.sys, c->loads, c->nload, w, x, NULL) == RD_OK)
        for (int i = 0; i < n; i++)
            if (c->lin.dofs[i].kind == 'x' || c->lin.dofs[i].kind == 'y')
                a = fmax(a, cabs(x[i]));
    free(x);
    return isfinite(a) ? a : 0;
}

static double axial_span(const struct rd_solver_cache *c)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; c->lin_ok && i < c->lin.n; i++)
        if (isfinite(c->lin.dofs[i].z)) {
            lo = fmin(lo, c->lin.dofs[i].z);
            hi = fmax(hi, c->lin.dofs[i].z);
        }
    return hi > lo ? hi - lo : 0;
}

/* max_order from the least damped fast mode (solver_auto.h). */
static int choose_order(const struct rd_solver_cache *c, double wx, rd_solver_auto *a)
{
    a->fast_freq = 0;
    a->fast_zeta = NAN;
    if (!c || !c->lin_ok) {
        snprintf(a->order_reason, sizeof(a->order_reason),
                 "2: the modes are unknown (%s), so the A-stable BDF2",
                 c ? c->lin_err : "out of memory");
        return 2;
    }
    for (int k = 0; k < c->nmodes; k++)
        if (c->wn[k] > AUTO_FAST * wx && (isnan(a->fast_zeta) || c->zeta[k] < a->fast_zeta)) {
            a->fast_zeta = c->zeta[k];
            a->fast_freq = c->wn[k];
        }
    if (isnan(a->fast_zeta)) {
        snprintf(a->order_reason, sizeof(a->order_reason),
                 "5: no mode above %g x the excitation %.4g rad/s", AUTO_FAST, wx);
        return 5;
    }
    int k = 5;
    while (k > 2 && a->fast_zeta < bdf_cos_alpha[k])
        k--;
    snprintf(a->order_reason, sizeof(a->order_reason),
             "%d: the least damped mode above %g x the excitation %.4g rad/s is at %.4g rad/s "
             "with damping ratio %.3g%s",
             k, AUTO_FAST, wx, a->fast_freq, a->fast_zeta,
             k < 5 ? ", outside the stability wedge of the higher BDF orders" : "");
    return k;
}

void rd_solver_auto_choose(rd_model *m, double w_max, rd_solver_auto *a)
{
    memset(a, 0, sizeof(*a));
    a->opts = m->nl->solver;
    rd_solver_opts *o = &a->opts;
    unsigned given = o->given;
    struct rd_solver_cache *c = cache_get(m);
    /* the excitation: the run's speed, else the slowest mode, else 1 rad/s */
    double wx = fabs(w_max);
    for (int k = 0; !(wx > 0) && c && c->lin_ok && k < c->nmodes; k++)
        wx = c->wn[k] > 0 ? c->wn[k] : wx;
    if (!(wx > 0))
        wx = 1.0;
    a->excitation = wx;
    if (!(given & RD_SOLVER_GIVEN_MAX_ORDER)) {
        o->max_order = choose_order(c, wx, a);
        a->chosen |= RD_SOLVER_GIVEN_MAX_ORDER;
    } else
        snprintf(a->order_reason, sizeof(a->order_reason), "given");
    /* the dynamic amplification D = |X| / (m e / m_total) of the linear response at
     * the excitation: the steady amplitude error measures ~ rtol x D (docs) */
    double au = c ? unbalance_amplitude(c, wx) : 0;
    double ue = c && c->lin_ok ? unbalance_ratio(c) : 0;
    a->amplification = au > 0 && ue > 0 ? au / ue : 0;
    if (!(given & RD_SOLVER_GIVEN_RTOL)) {
        o->rtol = AUTO_RTOL / fmax(1.0, a->amplification / AUTO_AMPL);
        a->chosen |= RD_SOLVER_GIVEN_RTOL;
    }
    /* L: clearances, then the linear unbalance amplitude, then eccentricities */
    double L = INFINITY;
    min_block_length(m, "clearance", "clearance", &L, a->length_from, sizeof(a->length_from));
    if (au > 0 && au < L) {
        L = au;
        snprintf(a->length_from, sizeof(a->length_from), "linear unbalance response at %.4g rad/s",
                 wx);
    }
    if (!isfinite(L))
        min_block_length(m, "eccentricity", "eccentricity", &L, a->length_from,
                         sizeof(a->length_from));
    a->span = c ? axial_span(c) : 0;
    if (!isfinite(L))
        return; /* nothing to scale by: the schema's absolute defaults stay */
    a->length = L;
    double ad = o->rtol * AUTO_RESOLVE * L;
    double ar = ad * M_PI / (a->span > 0 ? a->span : 1.0);
    /* velocities: no mode's velocity held tighter than its displacement
     * (a velocity error dv on a mode of frequency w is a displacement error
     * dv/w), so the scale is the highest natural frequency at rest (docs) */
    double wv = wx;
    for (int k = 0; c && c->lin_ok && k < c->nmodes; k++)
        wv = isfinite(c->wn[k]) && c->wn[k] > wv ? c->wn[k] : wv;
    a->velocity_freq = wv;
    const struct {
        unsigned bit;
        double *dst, val;
    } set[] = {{RD_SOLVER_GIVEN_ATOL_DISP, &o->atol_disp, ad},
               {RD_SOLVER_GIVEN_ATOL_ROT, &o->atol_rot, ar},
               {RD_SOLVER_GIVEN_ATOL_VEL, &o->atol_vel, ad * wv},
               {RD_SOLVER_GIVEN_ATOL_ANGVEL, &o->atol_angvel, ar * wv}};
    for (size_t i = 0; i < sizeof(set) / sizeof(set[0]); i++)
        if (!(given & set[i].bit)) {
            *set[i].dst = set[i].val;
            a->chosen |= set[i].bit;
        }
}
