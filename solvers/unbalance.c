/* unbalance.c - steady unbalance response in the frequency domain
 * (netlist-schema §7 `unbalance_response`, physics-spec §3 "Unbalance").
 *
 * With q = Re(X e^{i w t}) and F_x = m e w^2 cos(w t + psi) = Re(m e w^2 e^{i psi} e^{i w t}),
 * F_y = m e w^2 sin(w t + psi) = Re(-i m e w^2 e^{i psi} e^{i w t}), the steady state of
 * M q'' + C(w) q' + K q = F solves (K - w^2 M + i w C(w)) X = F, C(w) = C0 + w G.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "solvers/modal_impl.h"
#include "base/interrupt.h"
#include "base/rd_status.h"

#define RD_PI 3.14159265358979323846
#define RD_GOLDEN 0.61803398874989484820 /* (sqrt(5) - 1)/2 */

/* Scratch of the harmonic solves of one sweep. A sweep factors the dynamic stiffness
 * with the banded LU (modal_band.c: the engine's matrices are banded, and with partial
 * pivoting inside the band this is the elimination of zgesv with the same pivots);
 * rd_unbalance_solve keeps the dense zgesv as the reference. */
typedef struct harm_ws {
    lapack_complex_double *d; /* n x n dynamic stiffness (dense path) */
    double complex *x;        /* n: right-hand side, then the solution */
    lapack_int *ipiv;         /* n */
    rd_band band;             /* banded path (sweeps), unused when band.a is NULL */
} harm_ws;

static void harm_free(harm_ws *h)
{
    free(h->d);
    free(h->x);
    free(h->ipiv);
    rd_band_free(&h->band);
    memset(h, 0, sizeof(*h));
}

static int harm_alloc(harm_ws *h, int n)
{
    memset(h, 0, sizeof(*h));
    h->d = malloc(sizeof(*h->d) * (size_t)n * (size_t)n);
    h->x = malloc(sizeof(*h->x) * (size_t)n);
    h->ipiv = malloc(sizeof(*h->ipiv) * (size_t)n);
    if (!h->d || !h->x || !h->ipiv) {
        harm_free(h);
        return RD_ENOMEM;
    }
    return RD_OK;
}

static int check_loads(const rd_modal_system *sys, const rd_unbalance_load *loads, int nload,
                       char **err)
{
    if (!loads || nload < 1) {
        rd_modal_set_err(err, "unbalance: need at least one unbalance load");
        return RD_EINVAL;
    }
    for (int k = 0; k < nload; ++k) {
        const rd_unbalance_load *l = &loads[k];
        if (l->ix < 0 || l->ix >= sys->n || l->iy < 0 || l->iy >= sys->n || l->ix == l->iy) {
            rd_modal_set_err(err, "unbalance: load %d has DOFs (%d, %d) outside 0..%d", k, l->ix,
                             l->iy, sys->n - 1);
            return RD_EINVAL;
        }
        if (!isfinite(l->mass) || !isfinite(l->eccentricity) || !isfinite(l->phase) ||
            l->mass < 0.0 || l->eccentricity < 0.0) {
            rd_modal_set_err(err, "unbalance: load %d needs finite mass, eccentricity >= 0", k);
            return RD_EINVAL;
        }
    }
    return RD_OK;
}

/* Banded factorisation of K - w^2 M + i w C(w) and solve for h->x. */
static lapack_int band_solve(const rd_modal_system *sys, double w, harm_ws *h)
{
    rd_band_fill(&h->band, sys, w, -w * w, I * w);
    if (rd_band_factor(&h->band, 0.0) != RD_OK)
        return 1; /* exact zero pivot, as zgesv's info > 0 */
    rd_band_solve(&h->band, h->x);
    return 0;
}

/* One harmonic solve at w into h->x (all n DOFs). */
static int harm_solve(const rd_modal_system *sys, const rd_unbalance_load *loads, int nload,
                      double w, harm_ws *h, char **err)
{
    int n = sys->n;
    if (sys->at_speed && sys->at_speed(sys->user, w) != RD_OK) {
        rd_modal_set_err(err, "unbalance: the system at %.9g rad/s cannot be built", w);
        return RD_ESOLVER;
    }
    for (int i = 0; i < n; ++i)
        h->x[i] = 0.0;
    for (int i = 0; i < n && !h->band.a; ++i) {
        for (int j = 0; j < n; ++j) {
            size_t ij = (size_t)i * n + j;
            double c = (sys->C0 ? sys->C0[ij] : 0.0) + (sys->G ? w * sys->G[ij] : 0.0);
            const double k = sys->K[ij] + (sys->K1 ? w * sys->K1[ij] : 0.0);
            h->d[ij] = k - w * w * sys->M[ij] + I * (w * c);
        }
    }
    for (int k = 0; k < nload; ++k) {
        double complex f = loads[k].mass * loads[k].eccentricity * w * w * cexp(I * loads[k].phase);
        h->x[loads[k].ix] += f;
        h->x[loads[k].iy] += -I * f;
    }
    lapack_int info = h->band.a ? band_solve(sys, w, h)
                                : LAPACKE_zgesv(LAPACK_ROW_MAJOR, n, 1, h->d, n, h->ipiv, h->x, 1);
    if (info > 0) {
        rd_modal_set_err(err,
                         "unbalance: dynamic stiffness singular at %.9g rad/s (undamped "
                         "resonance or unsupported rigid-body motion)",
                         w);
        return RD_ESOLVER;
    }
    if (info < 0) {
        rd_modal_set_err(err, "unbalance: zgesv argument %d invalid", (int)-info);
        return RD_ESOLVER;
    }
    for (int i = 0; i < n; ++i)
        if (!isfinite(creal(h->x[i])) || !isfinite(cimag(h->x[i]))) {
            rd_modal_set_err(err, "unbalance: non-finite response at %.9g rad/s", w);
            return RD_ESOLVER;
        }
    return RD_OK;
}

int rd_unbalance_solve(const rd_modal_system *sys, const rd_unbalance_load *loads, int nload,
                       double omega, double complex *x, char **err)
{
    harm_ws h;
    if (err)
        *err = NULL;
    int rc = rd_modal_check_system(sys, err);
    if (rc == RD_OK)
        rc = check_loads(sys, loads, nload, err);
    if (rc == RD_OK && (!x || !isfinite(omega))) {
        rd_modal_set_err(err, "unbalance: need an output vector and a finite speed");
        rc = RD_EINVAL;
    }
    if (rc != RD_OK)
        return rc;
    if (harm_alloc(&h, sys->n) != RD_OK) {
        rd_modal_set_err(err, "unbalance: out of memory");
        return RD_ENOMEM;
    }
    rc = harm_solve(sys, loads, nload, omega, &h, err);
    if (rc == RD_OK)
        memcpy(x, h.x, sizeof(double complex) * (size_t)sys->n);
    harm_free(&h);
    return rc;
}

void rd_unbalance_result_free(rd_unbalance_result *res)
{
    if (!res)
        return;
    free(res->speeds);
    free(res->amp);
    free(res->amplitude);
    free(res->phase);
    free(res->npeaks);
    free(res->peak_speed);
    free(res->peak_amp);
    free(res->errmsg);
    memset(res, 0, sizeof(*res));
}

const char *rd_unbalance_result_errmsg(const rd_unbalance_result *res)
{
    return rd_modal_errmsg(res->errmsg);
}

/* Phase of the first load's force along output o: in the plane of a single DOF's kind
 * ('y'/'b': F_y = -i F_x), or along a probe direction a, where
 * F_x cos a + F_y sin a = m e w^2 e^{i psi} (cos a - i sin a) = m e w^2 e^{i (psi - a)}. */
static double ref_phase(const rd_modal_system *sys, const rd_unbalance_load *l0,
                        const rd_unbalance_output *o)
{
    if (o->iy >= 0)
        return l0->phase - o->angle;
    char kind = sys->dofs ? sys->dofs[o->ix].kind : 'x';
    return l0->phase - ((kind == 'y' || kind == 'b') ? 0.5 * RD_PI : 0.0);
}

/* The complex amplitude of output o in the solution x. */
static double complex out_value(const rd_unbalance_output *o, const double complex *x)
{
    if (o->iy < 0)
        return x[o->ix];
    return x[o->ix] * cos(o->angle) + x[o->iy] * sin(o->angle);
}

/* Lag arg(F_ref) - arg(X): wrapped into (-pi/2, 3pi/2] at the first speed, then
 * unwrapped to within pi of the previous speed's value. */
static double phase_lag(double ref, double complex x, bool first, double prev)
{
    double lag = ref - carg(x);
    double target = first ? 0.5 * RD_PI : prev;
    lag -= 2.0 * RD_PI * floor((lag - target + RD_PI) / (2.0 * RD_PI));
    if (first && lag <= -0.5 * RD_PI)
        lag += 2.0 * RD_PI;
    return lag;
}

/* |X_o(w)| by a fresh harmonic solve (rc gets the first failure). */
static double amp_at(const rd_modal_system *sys, const rd_unbalance_load *loads, int nload,
                     const rd_unbalance_output *o, double w, harm_ws *h, rd_unbalance_result *res,
                     int *rc)
{
    if (*rc != RD_OK)
        return 0.0;
    *rc = harm_solve(sys, loads, nload, w, h, &res->errmsg);
    return *rc == RD_OK ? cabs(out_value(o, h->x)) : 0.0;
}

/* Golden-section maximisation of |X_o| on [a, b], stopping when the bracket is below
 * 1e-9 of the speed: a smooth peak then has a relative amplitude error ~ (1e-9 w)^2
 * times its curvature, negligible; the speed error is <= 1e-9 w. */
static int refine_peak(const rd_modal_system *sys, const rd_unbalance_load *loads, int nload,
                       const rd_unbalance_output *dof, double a, double b, harm_ws *h,
                       rd_unbalance_result *res, double *ws, double *amax)
{
    int rc = RD_OK;
    double c = b - RD_GOLDEN * (b - a), d = a + RD_GOLDEN * (b - a);
    double fc = amp_at(sys, loads, nload, dof, c, h, res, &rc);
    double fd = amp_at(sys, loads, nload, dof, d, h, res, &rc);
    for (int it = 0; it < 200 && rc == RD_OK && (b - a) > 1e-9 * fabs(b); ++it) {
        if (fc >= fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - RD_GOLDEN * (b - a);
            fc = amp_at(sys, loads, nload, dof, c, h, res, &rc);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + RD_GOLDEN * (b - a);
            fd = amp_at(sys, loads, nload, dof, d, h, res, &rc);
        }
    }
    *ws = fc >= fd ? c : d;
    *amax = fmax(fc, fd);
    return rc;
}

static int sweep_alloc(rd_unbalance_result *res, int ns, int nout, int max_peaks)
{
    size_t cells = (size_t)ns * (size_t)nout, pk = (size_t)nout * (size_t)max_peaks;
    res->nspeeds = ns;
    res->nout = nout;
    res->max_peaks = max_peaks;
    res->speeds = malloc(sizeof(double) * (size_t)ns);
    res->amp = malloc(sizeof(double complex) * cells);
    res->amplitude = malloc(sizeof(double) * cells);
    res->phase = malloc(sizeof(double) * cells);
    res->npeaks = calloc((size_t)nout, sizeof(int));
    res->peak_speed = calloc(pk ? pk : 1, sizeof(double));
    res->peak_amp = calloc(pk ? pk : 1, sizeof(double));
    if (!res->speeds || !res->amp || !res->amplitude || !res->phase || !res->npeaks ||
        !res->peak_speed || !res->peak_amp)
        return RD_ENOMEM;
    return RD_OK;
}

static int check_sweep(const rd_modal_system *sys, const double *speeds, int ns,
                       const rd_unbalance_output *out, int nout, int max_peaks, char **err)
{
    if (!speeds || ns < 1 || !out || nout < 1 || max_peaks < 0) {
        rd_modal_set_err(err, "unbalance: need speeds, output DOFs and max_peaks >= 0");
        return RD_EINVAL;
    }
    for (int i = 0; i < ns; ++i)
        if (!isfinite(speeds[i]) || (i > 0 && speeds[i] <= speeds[i - 1])) {
            rd_modal_set_err(err,
                             "unbalance: speeds must be finite and strictly ascending "
                             "(speed %d)",
                             i);
            return RD_EINVAL;
        }
    for (int o = 0; o < nout; ++o)
        if (out[o].ix < 0 || out[o].ix >= sys->n || out[o].iy >= sys->n || out[o].iy == out[o].ix ||
            !isfinite(out[o].angle)) {
            rd_modal_set_err(err, "unbalance: output %d is DOFs (%d, %d), outside 0..%d", o,
                             out[o].ix, out[o].iy, sys->n - 1);
            return RD_EINVAL;
        }
    return RD_OK;
}

/* Interior grid maxima of output o, refined (the first max_peaks). */
static int find_peaks(const rd_modal_system *sys, const rd_unbalance_load *loads, int nload,
                      const rd_unbalance_output *out, int o, harm_ws *h, rd_unbalance_result *res)
{
    int ns = res->nspeeds, nout = res->nout;
    const double *a = res->amplitude;
    for (int i = 1; i + 1 < ns && res->npeaks[o] < res->max_peaks; ++i) {
        double am = a[(size_t)(i - 1) * nout + o], a0 = a[(size_t)i * nout + o];
        double ap = a[(size_t)(i + 1) * nout + o];
        if (!(a0 > am && a0 >= ap))
            continue;
        double ws, amax;
        int rc = refine_peak(sys, loads, nload, &out[o], res->speeds[i - 1], res->speeds[i + 1], h,
                             res, &ws, &amax);
        if (rc != RD_OK)
            return rc;
        if (amax < a0) { /* bracket not unimodal: keep the grid point */
            ws = res->speeds[i];
            amax = a0;
        }
        size_t k = (size_t)o * res->max_peaks + res->npeaks[o]++;
        res->peak_speed[k] = ws;
        res->peak_amp[k] = amax;
    }
    return RD_OK;
}

int rd_unbalance_sweep_outputs(const rd_modal_system *sys, const rd_unbalance_load *loads,
                               int nload, const double *speeds, int nspeeds,
                               const rd_unbalance_output *out, int nout, int max_peaks,
                               rd_unbalance_result *res)
{
    harm_ws h = {0};
    memset(res, 0, sizeof(*res));
    int rc = rd_modal_check_system(sys, &res->errmsg);
    if (rc == RD_OK)
        rc = check_loads(sys, loads, nload, &res->errmsg);
    if (rc == RD_OK)
        rc = check_sweep(sys, speeds, nspeeds, out, nout, max_peaks, &res->errmsg);
    if (rc != RD_OK)
        return rc;
    rc = sweep_alloc(res, nspeeds, nout, max_peaks);
    if (rc == RD_OK)
        rc = harm_alloc(&h, sys->n);
    if (rc == RD_OK)
        rc = rd_band_alloc(&h.band, sys);
    if (rc != RD_OK) {
        rd_modal_set_err(&res->errmsg, "unbalance: out of memory");
        goto out;
    }
    memcpy(res->speeds, speeds, sizeof(double) * (size_t)nspeeds);
    for (int i = 0; i < nspeeds && rc == RD_OK; ++i) {
        if (rd_interrupted()) { /* Ctrl-C, or the embedding host's cancel */
            rd_modal_set_err(&res->errmsg, "interrupted");
            rc = RD_EINTR;
            break;
        }
        rc = harm_solve(sys, loads, nload, speeds[i], &h, &res->errmsg);
        for (int o = 0; o < nout && rc == RD_OK; ++o) {
            size_t k = (size_t)i * nout + o;
            res->amp[k] = out_value(&out[o], h.x);
            res->amplitude[k] = cabs(res->amp[k]);
            res->phase[k] = phase_lag(ref_phase(sys, &loads[0], &out[o]), res->amp[k], i == 0,
                                      i > 0 ? res->phase[k - nout] : 0.0);
        }
    }
    for (int o = 0; o < nout && rc == RD_OK; ++o)
        if (!out[o].no_peaks)
            rc = find_peaks(sys, loads, nload, out, o, &h, res);
out:
    harm_free(&h);
    if (rc != RD_OK) {
        char *keep = res->errmsg;
        res->errmsg = NULL;
        rd_unbalance_result_free(res);
        res->errmsg = keep;
    }
    return rc;
}

int rd_unbalance_sweep(const rd_modal_system *sys, const rd_unbalance_load *loads, int nload,
                       const double *speeds, int nspeeds, const int *out, int nout, int max_peaks,
                       rd_unbalance_result *res)
{
    memset(res, 0, sizeof(*res));
    if (!out || nout < 1) {
        rd_modal_set_err(&res->errmsg, "unbalance: need speeds, output DOFs and max_peaks >= 0");
        return RD_EINVAL;
    }
    rd_unbalance_output *o = calloc((size_t)nout, sizeof(*o));
    if (!o) {
        rd_modal_set_err(&res->errmsg, "unbalance: out of memory");
        return RD_ENOMEM;
    }
    for (int k = 0; k < nout; k++)
        o[k] = (rd_unbalance_output){.ix = out[k], .iy = -1};
    int rc =
        rd_unbalance_sweep_outputs(sys, loads, nload, speeds, nspeeds, o, nout, max_peaks, res);
    free(o);
    return rc;
}
