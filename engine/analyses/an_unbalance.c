/* an_unbalance.c - the `unbalance_response` analysis (netlist-schema §7):
 * steady harmonic response of the linearised system to every block that
 * forces the rotor synchronously (the harmonic_load hook of block.h: the
 * `unbalance` block), one complex solve per speed (solvers/unbalance.c). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/an_common.h"
#include "analyses/an_linear.h"
#include "analyses/analysis.h"
#include "base/fileio.h"
#include "model/linearise.h"
#include "solvers/modal.h"
#include "base/rd_status.h"

typedef struct ub_cfg {
    const rd_node *an;
    double *speeds;
    size_t nspeeds;
    int about;
    rd_signal *sig;
    size_t nsig;
    char *file, *peaks_file;
} ub_cfg;

static const char *const ub_keys[] = {"speed", "about", NULL};

static void ub_free(void *p)
{
    ub_cfg *c = p;
    if (!c)
        return;
    free(c->speeds);
    free(c->sig);
    free(c->file);
    free(c->peaks_file);
    free(c);
}

static int ub_parse(const rd_an_env *env, const rd_node *an, void **out, rd_diag *d)
{
    ub_cfg *c = calloc(1, sizeof(*c));
    if (!c)
        return RD_ENOMEM;
    *out = c;
    c->an = an;
    int rc = rd_an_check_keys(an, ub_keys, d);
    rc |= rd_an_values(env, an, "speed", RD_ANG_SPEED, true, &c->speeds, &c->nspeeds, d);
    static const char *const about[] = {"rest", "static", NULL};
    rc |= rd_an_choice(an, "about", about, 0, &c->about, d);
    rc |= rd_an_signals(env, an, "outputs", &c->sig, &c->nsig, d);
    if (rc == RD_OK && c->nsig == 0)
        rc = rd_an_default_outputs(env->m, an, &c->sig, &c->nsig, d);
    for (size_t i = 0; rc == RD_OK && i < c->nsig; i++)
        if (c->sig[i].kind != RD_SIG_Q) {
            rd_node_error(d, rd_node_get(an, "outputs"),
                          "unbalance_response outputs must be displacements (x, y, tx, ty), "
                          "got '%s'",
                          c->sig[i].name);
            rc = RD_EINVAL;
        } else if (c->sig[i].dof >= env->m->ndof) {
            rd_node_error(d, rd_node_get(an, "outputs"), "'%s' is grounded: it does not move",
                          c->sig[i].name);
            rc = RD_EINVAL;
        }
    c->file = rd_an_outfile(env, an, "unbalance_response.csv");
    c->peaks_file = c->file ? rd_an_sibling(c->file, "_peaks") : NULL;
    return rc == RD_OK && c->file && c->peaks_file ? RD_OK : RD_EINVAL;
}

/* The harmonic solver (solvers/unbalance.c) scales every load as m e omega^2,
 * so a block's load is sampled at omega = 1 rad/s, which gives m e, and
 * checked to scale so at omega = 2 rad/s. It is passed as mass = m e,
 * eccentricity = 1: the solver's product m e omega^2 is then the same number
 * as with m and e apart (multiplying by 1 is exact). */
static int block_load(const rd_model *m, size_t i, rd_unbalance_load *l)
{
    const rd_block *b = &m->blocks[i].b;
    rd_harmonic_load f1, f2;
    if (b->type->harmonic_load(b, 1.0, &f1) != RD_OK ||
        b->type->harmonic_load(b, 2.0, &f2) != RD_OK)
        return RD_EINVAL;
    if (!(fabs(f2.amplitude - 4.0 * f1.amplitude) <= 1e-12 * fabs(f2.amplitude)) ||
        f1.phase != f2.phase || f1.port != f2.port || f1.port >= b->nports)
        return RD_EUNSUP;
    size_t ix = rd_model_port_dof(m, (int)i, f1.port, 0),
           iy = rd_model_port_dof(m, (int)i, f1.port, 1);
    if (ix >= m->ndof || iy >= m->ndof)
        return RD_EINVAL; /* a load on a clamped node does nothing */
    l->ix = (int)ix;
    l->iy = (int)iy;
    l->mass = f1.amplitude;
    l->eccentricity = 1.0;
    l->phase = f1.phase;
    return RD_OK;
}

/* Unbalance loads of the model: every block with a harmonic_load hook whose
 * node is free. A failure is reported in rep. */
static int collect_loads(const rd_model *m, rd_unbalance_load **loads, int *n, rd_an_report *rep)
{
    *loads = calloc(m->nblocks + 1, sizeof(**loads));
    *n = 0;
    if (!*loads) {
        rd_report_fail(rep, "out of memory");
        return RD_ENOMEM;
    }
    for (size_t i = 0; i < m->nblocks; i++) {
        if (!m->blocks[i].b.type->harmonic_load)
            continue;
        int rc = block_load(m, i, &(*loads)[*n]);
        if (rc == RD_OK)
            (*n)++;
        else if (rc == RD_EUNSUP) {
            rd_report_fail(rep,
                           "block '%s': its harmonic load is not a mass unbalance "
                           "(m e omega^2 at a fixed phase)",
                           m->blocks[i].b.name);
            return rc;
        }
    }
    if (*n == 0)
        rd_report_fail(rep, "the model has no unbalance block on a free node");
    return *n > 0 ? RD_OK : RD_EINVAL;
}

static int write_csv(const rd_an_env *env, const ub_cfg *c, const rd_unbalance_result *r)
{
    rd_afile f;
    int rc = rd_afile_open(&f, c->file, &env->sink);
    if (rc != RD_OK)
        return rc;
    fprintf(f.fp, "speed[rad/s]");
    for (size_t k = 0; k < c->nsig; k++)
        fprintf(f.fp, ",%s.amplitude[%s],%s.phase[rad]", c->sig[k].name, c->sig[k].unit,
                c->sig[k].name);
    fputc('\n', f.fp);
    for (int i = 0; i < r->nspeeds; i++) {
        fprintf(f.fp, "%.10g", r->speeds[i]);
        for (int k = 0; k < r->nout; k++)
            fprintf(f.fp, ",%.10g,%.10g", r->amplitude[i * r->nout + k], r->phase[i * r->nout + k]);
        fputc('\n', f.fp);
    }
    return rd_afile_commit(&f);
}

/* |X| of one output DOF at one speed, for the half-power search. */
typedef struct amp_ctx {
    const rd_modal_system *sys;
    const rd_unbalance_load *loads;
    int nload, dof;
    double complex *x; /* n */
} amp_ctx;

static double amp_at(void *user, double w)
{
    amp_ctx *a = user;
    if (rd_unbalance_solve(a->sys, a->loads, a->nload, w, a->x, NULL) != RD_OK)
        return NAN;
    return cabs(a->x[a->dof]);
}

/* The grid step around speed w: the larger of the two intervals next to it. */
static double grid_step(const ub_cfg *c, double w)
{
    double h = 0;
    for (size_t i = 1; i < c->nspeeds; i++)
        if (c->speeds[i - 1] <= w && w <= c->speeds[i]) {
            h = c->speeds[i] - c->speeds[i - 1];
            if (i >= 2)
                h = fmax(h, c->speeds[i - 1] - c->speeds[i - 2]);
            if (i + 1 < c->nspeeds)
                h = fmax(h, c->speeds[i + 1] - c->speeds[i]);
        }
    return h;
}

/* NAME_peaks.csv: every refined peak of every output with its half-power
 * bandwidth, and a warning where the grid step exceeds it (the grid's own
 * maximum then understates the peak). */
static int write_peaks(const rd_an_env *env, const ub_cfg *c, const rd_unbalance_result *r,
                       amp_ctx *a, rd_an_report *rep)
{
    rd_afile f;
    int rc = rd_afile_open(&f, c->peaks_file, &env->sink);
    if (rc != RD_OK)
        return rc;
    fprintf(f.fp, "speed[rad/s],output,peak,amplitude,unit,grid_amplitude,half_power_bandwidth"
                  "[rad/s],damping_ratio,grid_step[rad/s],resolved\n");
    for (size_t k = 0; k < c->nsig; k++)
        for (int j = 0; j < r->npeaks[k]; j++) {
            size_t at = k * (size_t)r->max_peaks + (size_t)j;
            double wp = r->peak_speed[at], ap = r->peak_amp[at], grid = 0;
            for (int i = 0; i < r->nspeeds; i++)
                if (fabs(r->speeds[i] - wp) <= grid_step(c, wp))
                    grid = fmax(grid, r->amplitude[i * r->nout + (int)k]);
            a->dof = (int)c->sig[k].dof;
            double bw = rd_an_half_power(wp, ap, amp_at, a), h = grid_step(c, wp);
            bool ok = !(h > bw);
            fprintf(f.fp, "%.10g,%s,%d,%.10g,%s,%.10g,%.10g,%.10g,%.10g,%s\n", wp, c->sig[k].name,
                    j + 1, ap, c->sig[k].unit, grid, bw, bw / (2 * wp), h, ok ? "true" : "false");
            if (!ok)
                rd_report_warn(rep, &env->sink,
                               "%s: the peak at %.6g rad/s (%.4g %s refined) is narrower than the "
                               "speed grid: half-power bandwidth %.3g rad/s < step %.3g rad/s, "
                               "so the grid's largest value is %.4g %s (%.0f %% low); see %s or "
                               "refine the grid",
                               c->sig[k].name, wp, ap, c->sig[k].unit, bw, h, grid, c->sig[k].unit,
                               100 * (1 - grid / ap), c->peaks_file);
        }
    return rd_afile_commit(&f);
}

static int ub_run(const rd_an_env *env, void *p, rd_an_report *rep)
{
    ub_cfg *c = p;
    rd_unbalance_load *loads = NULL;
    int nload = 0;
    int rc = collect_loads(env->m, &loads, &nload, rep);
    if (rc != RD_OK) {
        free(loads);
        return RD_EINVAL;
    }
    rd_linear lin;
    rc = rd_linearise(env->m, c->about == 1, &lin);
    if (rc != RD_OK) {
        free(loads);
        rd_report_fail(rep, "linearisation failed: %s", rd_linear_errmsg(&lin));
        return rc;
    }
    int *out = calloc(c->nsig + 1, sizeof(int));
    rd_an_linear_point(env, &lin, rep);
    rd_unbalance_result r;
    memset(&r, 0, sizeof(r));
    amp_ctx ac = {&lin.sys, loads, nload, 0, calloc((size_t)lin.n + 1, sizeof(double complex))};
    rc = out && ac.x ? RD_OK : RD_ENOMEM;
    for (size_t k = 0; out && k < c->nsig; k++)
        out[k] = (int)c->sig[k].dof;
    if (rc == RD_OK)
        rc = rd_unbalance_sweep(&lin.sys, loads, nload, c->speeds, (int)c->nspeeds, out,
                                (int)c->nsig, 16, &r);
    if (rc != RD_OK)
        rd_report_fail(rep, "harmonic solve failed: %s", rd_unbalance_result_errmsg(&r));
    else if ((rc = write_csv(env, c, &r)) != RD_OK)
        rd_report_fail(rep, "cannot write %s", c->file);
    else {
        rd_report_add_file(rep, c->file, "unbalance_response");
        int npk = 0;
        for (size_t k = 0; k < c->nsig; k++)
            npk += r.npeaks[k];
        if (npk > 0 && write_peaks(env, c, &r, &ac, rep) == RD_OK)
            rd_report_add_file(rep, c->peaks_file, "peaks");
        for (size_t k = 0; k < c->nsig; k++)
            for (int j = 0; j < r.npeaks[k] && j < 2; j++) {
                char key[200];
                snprintf(key, sizeof(key), "%s.peak_speed_%d", c->sig[k].name, j + 1);
                rd_report_num(rep, key, r.peak_speed[k * (size_t)r.max_peaks + (size_t)j], "rad/s");
                snprintf(key, sizeof(key), "%s.peak_amplitude_%d", c->sig[k].name, j + 1);
                rd_report_num(rep, key, r.peak_amp[k * (size_t)r.max_peaks + (size_t)j],
                              c->sig[k].unit);
            }
        rd_an_plot(env, c->an, c->file, "unbalance", rep);
    }
    rd_unbalance_result_free(&r);
    free(ac.x);
    free(out);
    free(loads);
    rd_linear_free(&lin);
    return rc;
}

const rd_analysis_type rd_analysis_unbalance_response = {
    .name = "unbalance_response",
    .keys = ub_keys,
    .parse = ub_parse,
    .run = ub_run,
    .free_cfg = ub_free,
    .doc = "steady harmonic response to the synchronous loads, one complex solve per speed",
};
