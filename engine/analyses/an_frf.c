/* an_frf.c - the `frequency_response` analysis (netlist-schema §9): the
 * receptance of the linearised rotor to a non-rotating harmonic force (on a
 * translation) or moment (on a tilt) at one DOF, at every output DOF, over
 * excitation frequencies at one or several spin speeds (solvers/frf.c). The
 * CSV feeds a Bode plot and a polar plot; every peak of |H| on the grid is
 * refined by re-solving (NAME_peaks.csv). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/an_linear.h"
#include "analyses/analysis.h"
#include "base/fileio.h"
#include "base/rd_status.h"
#include "model/linearise.h"
#include "solvers/modal.h"

#define FR_PI 3.14159265358979323846
#define FR_GOLDEN 0.61803398874989484820

typedef struct fr_cfg {
    const rd_node *an;
    double *freq, *speeds;
    size_t nfreq, nspeeds;
    int about;
    rd_signal in;
    rd_signal *sig;
    size_t nsig;
    char *file, *peaks_file;
} fr_cfg;

static const char *const fr_keys[] = {"input", "frequency", "speed", "about", NULL};

static void fr_free(void *p)
{
    fr_cfg *c = p;
    if (!c)
        return;
    free(c->freq);
    free(c->speeds);
    free(c->sig);
    free(c->file);
    free(c->peaks_file);
    free(c);
}

/* A displacement signal on a free DOF (input or output). */
static int check_dof(const rd_an_env *env, const rd_node *at, const rd_signal *s, const char *what,
                     rd_diag *d)
{
    if (s->kind != RD_SIG_Q) {
        rd_node_error(d, at,
                      "frequency_response %s must be a displacement (x, y, tx, ty), got '%s'", what,
                      s->name);
        return RD_EINVAL;
    }
    if (s->dof >= env->m->ndof) {
        rd_node_error(d, at, "'%s' is grounded: it does not move", s->name);
        return RD_EINVAL;
    }
    return RD_OK;
}

static int parse_input(const rd_an_env *env, const rd_node *an, fr_cfg *c, rd_diag *d)
{
    const rd_node *n = rd_node_get(an, "input");
    if (!n || n->kind != RD_NODE_SCALAR) {
        rd_node_error(d, n ? n : an,
                      "frequency_response needs 'input: SIGNAL', the DOF the harmonic load acts "
                      "on (disc.at.y: a force in y; shaft.n2.tx: a moment about the x tilt)");
        return RD_EINVAL;
    }
    rd_diag_at at = {n->file, n->line, n->col, NULL, NULL};
    if (rd_signal_parse(env->m, n->text, &c->in, d, &at) != RD_OK)
        return RD_EINVAL;
    return check_dof(env, n, &c->in, "input", d);
}

static int fr_parse(const rd_an_env *env, const rd_node *an, void **out, rd_diag *d)
{
    fr_cfg *c = calloc(1, sizeof(*c));
    if (!c)
        return RD_ENOMEM;
    *out = c;
    c->an = an;
    int rc = rd_an_check_keys(an, fr_keys, d);
    rc |= parse_input(env, an, c, d);
    rc |= rd_an_values(env, an, "frequency", RD_ANG_SPEED, true, &c->freq, &c->nfreq, d);
    rc |= rd_an_values(env, an, "speed", RD_ANG_SPEED, false, &c->speeds, &c->nspeeds, d);
    for (size_t i = 1; rc == RD_OK && i < c->nfreq; i++)
        if (!(c->freq[i] > c->freq[i - 1])) {
            rd_node_error(d, rd_node_get(an, "frequency"),
                          "frequency must be ascending, got %g after %g rad/s", c->freq[i],
                          c->freq[i - 1]);
            rc = RD_EINVAL;
        }
    if (rc == RD_OK && c->nspeeds == 0) {
        c->speeds = calloc(1, sizeof(double));
        c->nspeeds = c->speeds ? 1 : 0;
    }
    static const char *const about[] = {"rest", "static", NULL};
    rc |= rd_an_choice(an, "about", about, 0, &c->about, d);
    if (rc == RD_OK)
        rc = rd_an_check_linear_speeds(env, an, "speed", c->speeds, c->nspeeds, c->about == 1, d);
    rc |= rd_an_signals(env, an, "outputs", &c->sig, &c->nsig, d);
    if (rc == RD_OK && c->nsig == 0 && (c->sig = calloc(1, sizeof(*c->sig))) != NULL) {
        c->sig[0] = c->in; /* the driving-point receptance */
        c->nsig = 1;
    }
    for (size_t k = 0; rc == RD_OK && k < c->nsig; k++)
        rc |= check_dof(env, rd_node_get(an, "outputs"), &c->sig[k], "outputs", d);
    c->file = rd_an_outfile(env, an, "frequency_response.csv");
    c->peaks_file = c->file ? rd_an_sibling(c->file, "_peaks") : NULL;
    return rc == RD_OK && c->file && c->peaks_file && c->speeds ? RD_OK : RD_EINVAL;
}

/* The unit of the receptance of output s to the input: "m/N", "rad/(N*m)", ... */
static void frf_unit(const rd_model *m, const fr_cfg *c, const rd_signal *s, char *u, size_t len)
{
    const rd_dof_kind k = m->dof_kind[c->in.dof];
    const bool moment = k == RD_DOF_TX || k == RD_DOF_TY;
    snprintf(u, len, "%s/%s", s->unit, moment ? "(N*m)" : "N");
}

/* The solves of one run: the workspace, the unit load, the response. */
typedef struct fr_ctx {
    rd_frf_ws *ws;
    double complex *f, *x; /* n each */
    int n;
} fr_ctx;

/* H_dof(W) at spin speed w; NaN when the solve fails (then rc is set). */
static double complex frf_at(fr_ctx *fc, double w, double W, size_t dof, int *rc)
{
    int r = rd_frf_solve(fc->ws, w, W, fc->f, fc->x);
    if (r != RD_OK) {
        *rc = r;
        return NAN;
    }
    return fc->x[dof];
}

/* The lag -arg H, wrapped into (-pi/2, 3 pi/2] at the first frequency and
 * then kept within pi of the previous one (continuous through resonances). */
static double lag_of(double complex h, bool first, double prev)
{
    double lag = -carg(h), target = first ? 0.5 * FR_PI : prev;
    lag -= 2.0 * FR_PI * floor((lag - target + FR_PI) / (2.0 * FR_PI));
    if (first && lag <= -0.5 * FR_PI)
        lag += 2.0 * FR_PI;
    return lag;
}

/* Golden-section maximisation of |H_dof| on [a, b] at speed w, to 1e-10 of
 * the frequency. */
static void refine_peak(fr_ctx *fc, double w, size_t dof, double a, double b, double *Wp,
                        double *Hp, int *rc)
{
    double x1 = b - FR_GOLDEN * (b - a), x2 = a + FR_GOLDEN * (b - a);
    double f1 = cabs(frf_at(fc, w, x1, dof, rc)), f2 = cabs(frf_at(fc, w, x2, dof, rc));
    for (int it = 0; it < 200 && *rc == RD_OK && b - a > 1e-10 * b; it++) {
        if (f1 < f2) {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + FR_GOLDEN * (b - a);
            f2 = cabs(frf_at(fc, w, x2, dof, rc));
        } else {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - FR_GOLDEN * (b - a);
            f1 = cabs(frf_at(fc, w, x1, dof, rc));
        }
    }
    *Wp = f1 > f2 ? x1 : x2;
    *Hp = fmax(f1, f2);
}

/* The grid of one speed: amp[i * nsig + k] = |H_k(W_i)|, the CSV rows. */
static int speed_rows(const rd_an_env *env, const fr_cfg *c, fr_ctx *fc, double w, double *amp,
                      FILE *fp)
{
    int rc = RD_OK;
    double *lag = calloc(c->nsig + 1, sizeof(double));
    if (!lag)
        return RD_ENOMEM;
    (void)env;
    for (size_t i = 0; rc == RD_OK && i < c->nfreq; i++) {
        rc = rd_frf_solve(fc->ws, w, c->freq[i], fc->f, fc->x);
        if (rc != RD_OK)
            break;
        fprintf(fp, "%.10g,%.10g", w, c->freq[i]);
        for (size_t k = 0; k < c->nsig; k++) {
            const double complex h = fc->x[c->sig[k].dof];
            /* no response (an uncoupled output): the phase means nothing */
            const bool none = cabs(h) == 0.0;
            if (!none)
                lag[k] = lag_of(h, i == 0 || isnan(lag[k]), lag[k]);
            amp[i * c->nsig + k] = cabs(h);
            fprintf(fp, ",%.10g,%.10g,%.10g,%.10g", cabs(h), none ? NAN : lag[k], creal(h),
                    cimag(h));
        }
        fputc('\n', fp);
    }
    free(lag);
    return rc;
}

/* The refined interior maxima of |H| of every output at speed index j: rows
 * of the peaks file, and results (first speed, first two peaks per output). */
static int speed_peaks(const rd_an_env *env, const fr_cfg *c, fr_ctx *fc, size_t j,
                       const double *amp, FILE *fp, rd_an_report *rep)
{
    int rc = RD_OK;
    const double w = c->speeds[j];
    for (size_t k = 0; k < c->nsig; k++) {
        int np = 0;
        for (size_t i = 1; rc == RD_OK && i + 1 < c->nfreq; i++) {
            const double a0 = amp[(i - 1) * c->nsig + k], a1 = amp[i * c->nsig + k],
                         a2 = amp[(i + 1) * c->nsig + k];
            if (!(a1 > a0 && a1 >= a2))
                continue;
            double Wp, Hp;
            refine_peak(fc, w, c->sig[k].dof, c->freq[i - 1], c->freq[i + 1], &Wp, &Hp, &rc);
            np++;
            fprintf(fp, "%.10g,%s,%d,%.10g,%.10g,%.10g,%s\n", w, c->sig[k].name, np, Wp, Hp, a1,
                    a1 >= Hp / sqrt(2.0) ? "true" : "false");
            /* the grid misses the half-power band: its curve understates the peak */
            if (a1 < Hp / sqrt(2.0))
                rd_report_warn(rep, &env->sink,
                               "%s at %.6g rad/s: the peak at %.6g rad/s (%.4g refined) is "
                               "narrower than the frequency grid, whose largest value is %.4g "
                               "(%.0f %% low); see %s or refine the grid",
                               c->sig[k].name, w, Wp, Hp, a1, 100 * (1 - a1 / Hp), c->peaks_file);
            if (j > 0 || np > 2)
                continue;
            char key[200], u[48];
            snprintf(key, sizeof(key), "%s.peak_frequency_%d", c->sig[k].name, np);
            rd_report_num(rep, key, Wp, "rad/s");
            snprintf(key, sizeof(key), "%s.peak_receptance_%d", c->sig[k].name, np);
            frf_unit(env->m, c, &c->sig[k], u, sizeof(u));
            rd_report_num(rep, key, Hp, u);
        }
    }
    return rc;
}

static void header(const rd_model *m, const fr_cfg *c, FILE *fp)
{
    fprintf(fp, "speed[rad/s],frequency[rad/s]");
    for (size_t k = 0; k < c->nsig; k++) {
        char u[48];
        frf_unit(m, c, &c->sig[k], u, sizeof(u));
        const char *nm = c->sig[k].name;
        fprintf(fp, ",%s.amplitude[%s],%s.phase[rad],%s.re[%s],%s.im[%s]", nm, u, nm, nm, u, nm, u);
    }
    fputc('\n', fp);
}

/* Every speed's rows and peaks. */
static int sweep(const rd_an_env *env, const fr_cfg *c, fr_ctx *fc, rd_an_report *rep)
{
    rd_afile f, pk;
    double *amp = calloc(c->nfreq * c->nsig + 1, sizeof(double));
    int rc = amp ? rd_afile_open(&f, c->file, &env->sink) : RD_ENOMEM;
    if (rc != RD_OK) {
        free(amp);
        return rc;
    }
    if ((rc = rd_afile_open(&pk, c->peaks_file, &env->sink)) != RD_OK) {
        rd_afile_abort(&f);
        free(amp);
        return rc;
    }
    header(env->m, c, f.fp);
    fprintf(pk.fp,
            "speed[rad/s],output,peak,frequency[rad/s],receptance,grid_receptance,resolved\n");
    for (size_t j = 0; rc == RD_OK && j < c->nspeeds; j++) {
        rc = speed_rows(env, c, fc, c->speeds[j], amp, f.fp);
        if (rc == RD_OK)
            rc = speed_peaks(env, c, fc, j, amp, pk.fp, rep);
    }
    free(amp);
    if (rc != RD_OK) {
        rd_afile_abort(&f);
        rd_afile_abort(&pk);
        return rc;
    }
    rc = rd_afile_commit(&f);
    int rc2 = rd_afile_commit(&pk);
    if (rc == RD_OK)
        rd_report_add_file(rep, c->file, "frequency_response");
    if (rc2 == RD_OK)
        rd_report_add_file(rep, c->peaks_file, "peaks");
    return rc != RD_OK ? rc : rc2;
}

static int fr_run(const rd_an_env *env, void *p, rd_an_report *rep)
{
    fr_cfg *c = p;
    rd_linear lin;
    int rc = rd_linearise(env->m, c->about == 1, &lin);
    if (rc != RD_OK) {
        rd_report_fail(rep, "linearisation failed: %s", rd_linear_errmsg(&lin));
        return rc;
    }
    rd_an_linear_point(env, &lin, rep);
    char *err = NULL;
    fr_ctx fc = {NULL, calloc((size_t)lin.n + 1, sizeof(double complex)),
                 calloc((size_t)lin.n + 1, sizeof(double complex)), lin.n};
    rc = fc.f && fc.x ? rd_frf_create(&fc.ws, &lin.sys, &err) : RD_ENOMEM;
    if (rc != RD_OK) {
        rd_report_fail(rep, "%s", err ? err : "out of memory");
        goto cleanup;
    }
    fc.f[c->in.dof] = 1.0; /* a unit load: X is the receptance */
    rc = sweep(env, c, &fc, rep);
    if (rc != RD_OK)
        rd_report_fail(rep, "%s",
                       rd_frf_errmsg(fc.ws)[0] ? rd_frf_errmsg(fc.ws) : "cannot write the results");
    else
        rd_an_plot(env, c->an, c->file, "frf", rep);
cleanup:
    free(err);
    rd_frf_free(&fc.ws);
    free(fc.f);
    free(fc.x);
    rd_linear_free(&lin);
    return rc;
}

const rd_analysis_type rd_analysis_frequency_response = {
    .name = "frequency_response",
    .keys = fr_keys,
    .parse = fr_parse,
    .run = fr_run,
    .free_cfg = fr_free,
    .doc = "receptance to a non-rotating harmonic force or moment at one DOF over excitation "
           "frequencies, at one or several spin speeds",
};
