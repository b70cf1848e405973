/* an_stability_map.c - the `stability_map` analysis (netlist-schema §9,
 * docs/periodic.md §6): the periodic orbit and its stability on a grid of
 * (top-level parameter, speed), e.g. (MRD current, speed).
 *
 * For each parameter value the model is rebuilt (`--set PARAM=VALUE`, as
 * parameter_sweep), the first orbit is found at the first speed by `settle`
 * revolutions and Newton, and the orbit is then continued along the speeds in
 * the order given, each Newton starting from the orbit of the previous speed
 * (natural-parameter continuation). So a row follows one branch as a slow
 * run-up would; past a fold Newton lands on the remaining branch, as the
 * run-up jumps. At each grid point: the multipliers (shooting.c), stability,
 * the kind of the critical multiplier. The summary names the bifurcation
 * kind at which the stable region ends along the speed for each value, and
 * the one that bounds it most often.
 */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* M_PI */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/an_common.h"
#include "analyses/points.h"
#include "analyses/analysis.h"
#include "analyses/branch.h"
#include "analyses/shooting.h"
#include "base/fileio.h"
#include "base/rd_status.h"
#include "base/rd_string.h"

typedef struct sm_cfg {
    const rd_node *an;
    char *param;
    char unit[96];
    double *values, *speeds;
    size_t nvalues, nspeeds;
    rd_shoot_opts so;
    int initial;
    double settle;
    rd_signal *node;
    size_t nnode;
    char *file, *bearing;
} sm_cfg;

static const char *const sm_keys[] = {
    "parameter", "values",          "speeds",         "period",       "tol",  "settle",
    "initial",   "samples_per_rev", "max_iterations", "perturbation", "node", NULL};

static void sm_free(void *p)
{
    sm_cfg *c = p;
    if (!c)
        return;
    free(c->param);
    free(c->values);
    free(c->speeds);
    free(c->node);
    free(c->file);
    free(c->bearing);
    free(c);
}

static int sm_parse(const rd_an_env *env, const rd_node *an, void **out, rd_diag *d)
{
    sm_cfg *c = calloc(1, sizeof(*c));
    if (!c)
        return RD_ENOMEM;
    *out = c;
    c->an = an;
    int rc = rd_an_check_keys(an, sm_keys, d);
    const char *name = rd_an_string(an, "parameter", NULL);
    for (size_t i = 0; name && i < env->nl->nparams && !c->param; i++)
        if (strcmp(env->nl->params[i].name, name) == 0) {
            rd_dim dim =
                rd_points_param_dim(env->nl, env->nl->params[i].value, c->unit, sizeof c->unit);
            if (!(c->param = rd_strdup(name)))
                return RD_ENOMEM;
            rc |= rd_an_values(env, an, "values", dim, true, &c->values, &c->nvalues, d);
        }
    if (!c->param) {
        rd_node_error(d, rd_node_get(an, "parameter") ? rd_node_get(an, "parameter") : an,
                      "stability_map: `parameter` must name a top-level parameter");
        rc = RD_EINVAL;
    }
    rc |= rd_an_values(env, an, "speeds", RD_ANG_SPEED, true, &c->speeds, &c->nspeeds, d);
    for (size_t i = 0; i < c->nspeeds; i++)
        if (!(c->speeds[i] > 0)) {
            rd_node_error(d, rd_node_get(an, "speeds"), "stability_map: speeds must be > 0");
            rc = RD_EINVAL;
            break;
        }
    const double rtol = rd_rotor_sim_opts(env->m).rtol;
    int k = 1, spr = 64, it = 20;
    rc |= rd_an_count(env, an, "periodic.period", 1, &k, d);
    rc |= rd_an_count(env, an, "periodic.samples_per_rev", 64, &spr, d);
    rc |= rd_an_quantity(env, an, "tol", RD_DIMLESS, false, 100 * rtol, &c->so.tol, NULL, d);
    rc |= rd_an_count(env, an, "periodic.max_iterations", 20, &it, d);
    rc |= rd_an_quantity(env, an, "perturbation", RD_DIMLESS, false,
                         fmin(1e-2, fmax(1e-6, sqrt(rtol))), &c->so.pert, NULL, d);
    rc |= rd_an_quantity(env, an, "settle", RD_DIMLESS, false, 20, &c->settle, NULL, d);
    if (!(c->so.tol > 0) || !(c->so.pert > 0 && c->so.pert < 1) || c->settle < 0) {
        rd_node_error(d, an,
                      "stability_map: tol > 0, 0 < perturbation < 1, settle >= 0 (revolutions)");
        rc = RD_EINVAL;
    }
    c->so = (rd_shoot_opts){k, spr, c->so.tol, it, c->so.pert, true};
    rc |= rd_an_init_kind(an, &c->initial, d);
    rc |= rd_an_node(env, an, &c->node, &c->nnode, d);
    rc |= rd_shoot_spin_models(env->m, an, "stability_map", &c->bearing, d);
    if (!(c->file = rd_an_outfile(env, an, "stability_map.csv")))
        rc = RD_ENOMEM;
    return rc == RD_OK ? RD_OK : rc == RD_ENOMEM ? RD_ENOMEM : RD_EINVAL;
}

/* One grid point's results. */
typedef struct cell {
    bool converged, stable;
    double mu_abs, mu_re, mu_im, mu_tol, amp;
    const char *cls; /* static */
} cell;

typedef struct amp_rec {
    rd_shoot *sh;
    const rd_signal *node;
    double *xy;
    size_t n, cap;
    int err;
} amp_rec;

static int on_amp(void *user, const rd_ctx *cx, const double *y, const double *yp)
{
    amp_rec *a = user;
    if (cx->t >= a->sh->sp.t0 + a->sh->T * (1 - 1e-9) || a->n >= a->cap)
        return 0;
    a->err = rd_signals_eval(a->sh->m, a->node, 2, cx, y, yp, a->xy + 2 * a->n);
    a->n++;
    return a->err ? 1 : 0;
}

static const char *class_of(const cell *g)
{
    if (!g->converged)
        return "no orbit";
    if (g->stable)
        return "stable";
    if (fabs(g->mu_im) > g->mu_tol)
        return "unstable: Neimark-Sacker";
    return g->mu_re < 0 ? "unstable: period doubling" : "unstable: fold or branch point (+1)";
}

/* The orbit at the speed of sh from y (updated) and its stability. */
static int grid_point(const sm_cfg *c, rd_shoot *sh, double *y, double *yT, double *xy, cell *g)
{
    rd_shoot_iter it = {0};
    rd_shoot_floquet fl = {0};
    int rc = rd_shoot_newton(sh, y, yT, &it);
    *g = (cell){.converged = rc == RD_OK && it.converged};
    if (rc == RD_OK && g->converged)
        rc = rd_shoot_multipliers(sh, y, yT, &fl);
    if (rc == RD_OK && g->converged) {
        g->mu_re = fl.re[0], g->mu_im = fl.im[0], g->mu_tol = fl.tol;
        g->mu_abs = hypot(fl.re[0], fl.im[0]);
        g->stable = g->mu_abs < 1;
        amp_rec a = {sh, c->node, xy, 0, (size_t)c->so.samples * (size_t)c->so.k + 1, 0};
        rc = rd_shoot_flow(sh, y, yT, on_amp, &a);
        if (rc == RD_OK && !a.err && a.n)
            g->amp = rd_shoot_amplitudes(xy, a.n, sh->sp.w0, sh->T / (double)a.n).peak;
    }
    g->cls = class_of(g);
    rd_shoot_floquet_clear(&fl);
    return rc == RD_ENOMEM ? rc : RD_OK; /* a failed run is a point with no orbit */
}

/* One row of the map (parameter value v) into g[nspeeds]. */
static int map_row(const rd_an_env *env, const sm_cfg *c, double v, cell *g, long *runs,
                   rd_an_report *rep)
{
    char *why = NULL;
    rd_model *m = rd_branch_model_at(env, c->param, v, &why);
    size_t n = 2 * env->m->ndof, nfree = 0;
    double *y = malloc(3 * n * sizeof(double));
    double *xy = malloc(2 * ((size_t)c->so.samples * (size_t)c->so.k + 2) * sizeof(double));
    rd_shoot *sh = NULL;
    rd_speed sp;
    int rc = m ? (y && xy ? RD_OK : RD_ENOMEM) : RD_EINVAL;
    if (rc == RD_OK)
        rc = rd_shoot_settle(m, c->speeds[0], c->initial, NULL, 0, 0, c->settle, y, y + 2 * n, &sp,
                             &why);
    if (rc == RD_OK)
        rc = rd_shoot_create(&sh, m, &sp, &c->so);
    if (rc == RD_OK)
        rc = rd_shoot_unknowns(sh, y, y + 2 * n, &nfree);
    for (size_t j = 0; rc == RD_OK && j < c->nspeeds; j++) {
        double *y0 = malloc(n * sizeof(double));
        if (!y0) {
            rc = RD_ENOMEM;
            break;
        }
        memcpy(y0, y, n * sizeof(double));
        rd_shoot_set_speed(sh, c->speeds[j]);
        rc = grid_point(c, sh, y, y + n, xy, &g[j]);
        if (!g[j].converged) /* keep the last orbit as the next guess */
            memcpy(y, y0, n * sizeof(double));
        free(y0);
    }
    if (rc != RD_OK)
        rd_report_fail(rep, "stability_map: %s = %g: %s", c->param, v,
                       why             ? why
                       : sh && sh->err ? sh->err
                                       : "the first orbit failed");
    if (sh)
        *runs += sh->runs;
    rd_shoot_free(&sh);
    rd_model_free(&m);
    free(why);
    free(y);
    free(xy);
    return rc;
}

static int write_map(const rd_an_env *env, const sm_cfg *c, const cell *g)
{
    rd_afile f;
    int rc = rd_afile_open(&f, c->file, &env->sink);
    if (rc != RD_OK)
        return rc;
    fprintf(f.fp, "# rotordyn stability_map: period %d rev; %s\n", c->so.k, c->bearing);
    fprintf(f.fp,
            "%s[%s],speed[rad/s],converged,stable,multiplier_max_abs,critical_multiplier_re,"
            "critical_multiplier_im,multiplier_tolerance,amplitude[m],class\n",
            c->param, c->unit);
    for (size_t i = 0; i < c->nvalues; i++)
        for (size_t j = 0; j < c->nspeeds; j++) {
            const cell *x = &g[i * c->nspeeds + j];
            fprintf(f.fp, "%.10g,%.10g,%d,%d,%.10g,%.10g,%.10g,%.3g,%.10g,%s\n", c->values[i],
                    c->speeds[j], x->converged, x->stable, x->mu_abs, x->mu_re, x->mu_im, x->mu_tol,
                    x->amp, x->cls);
        }
    return rd_afile_commit(&f);
}

/* Per value: where along the speeds the stable region ends and the kind of
 * the critical multiplier there; the kind that bounds it most often. */
static void report_bounds(const sm_cfg *c, const cell *g, rd_an_report *rep)
{
    static const char *const kinds[] = {"unstable: Neimark-Sacker", "unstable: period doubling",
                                        "unstable: fold or branch point (+1)", "no orbit"};
    size_t count[4] = {0}, nst = 0;
    for (size_t i = 0; i < c->nvalues; i++) {
        const cell *row = g + i * c->nspeeds;
        char key[64], text[160] = "stable at every speed";
        for (size_t j = 0; j < c->nspeeds; j++)
            nst += row[j].stable;
        for (size_t j = 1; j < c->nspeeds; j++)
            if (row[j - 1].stable && !row[j].stable) {
                snprintf(text, sizeof text, "%s between %.6g and %.6g rad/s", row[j].cls + 0,
                         c->speeds[j - 1], c->speeds[j]);
                for (size_t k = 0; k < 4; k++)
                    count[k] += strcmp(row[j].cls, kinds[k]) == 0;
                break;
            }
        if (!row[0].stable && c->nspeeds)
            snprintf(text, sizeof text, "%s at the first speed", row[0].cls);
        snprintf(key, sizeof key, "bound_%zu", i + 1);
        rd_report_str(rep, key, text);
    }
    size_t best = 0;
    for (size_t k = 1; k < 4; k++)
        if (count[k] > count[best])
            best = k;
    rd_report_num(rep, "grid_points", (double)(c->nvalues * c->nspeeds), NULL);
    rd_report_num(rep, "stable_points", (double)nst, NULL);
    rd_report_str(rep, "stable_region_bounded_by",
                  count[best] ? kinds[best] + (best < 3 ? 10 : 0) : "none on the grid");
}

static int sm_run(const rd_an_env *env, void *p, rd_an_report *rep)
{
    sm_cfg *c = p;
    cell *g = calloc(c->nvalues * c->nspeeds + 1, sizeof(*g));
    long runs = 0;
    int rc = g ? RD_OK : RD_ENOMEM;
    rd_progress prog;
    rd_progress_start(&prog, &env->progress, rd_an_string(c->an, "name", "stability_map"),
                      (double)c->nvalues, "values");
    for (size_t i = 0; rc == RD_OK && i < c->nvalues; i++) {
        rc = map_row(env, c, c->values[i], g + i * c->nspeeds, &runs, rep);
        rd_progress_update(&prog, (double)(i + 1));
    }
    rd_progress_finish(&prog);
    if (rc == RD_OK && (rc = write_map(env, c, g)) == RD_OK)
        rd_report_add_file(rep, c->file, "stability_map");
    if (rc == RD_OK) {
        rd_report_str(rep, "parameter", c->param);
        report_bounds(c, g, rep);
        rd_report_num(rep, "integrations", (double)runs, NULL);
        rd_report_str(rep, "bearing_model", c->bearing);
    } else if (!rep->message) {
        rd_report_fail(rep, "%s", rc == RD_ENOMEM ? "out of memory" : "cannot write the map");
    }
    free(g);
    if (rep->status[0] != 'f')
        rd_an_plot(env, c->an, c->file, "stability_map", rep);
    return rc;
}

const rd_analysis_type rd_analysis_stability_map = {
    .name = "stability_map",
    .keys = sm_keys,
    .parse = sm_parse,
    .run = sm_run,
    .free_cfg = sm_free,
    .doc = "stability of the periodic orbit on a grid of (parameter, speed), continued along the "
           "speed, and the bifurcation that bounds the stable region",
};
