/* an_modal.c - the `modal` analysis (netlist-schema §7): damped eigenvalues
 * of the linearised system over speeds, Campbell tracks, 1x critical speeds,
 * optional mode shapes. Numerics in solvers/modal.c. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/an_linear.h"
#include "analyses/an_orbit.h"
#include "analyses/analysis.h"
#include "base/fileio.h"
#include "model/linearise.h"
#include "solvers/modal.h"
#include "base/rd_status.h"

typedef struct md_cfg {
    const rd_node *an;
    double *speeds;
    size_t nspeeds;
    int modes;
    int about;       /* 0 rest, 1 static, 2 orbit */
    rd_an_orbit orb; /* about: orbit */
    bool shapes;
    double *shapes_at; /* shapes_at: the speeds of the mode shapes (NULL = every speed) */
    size_t nshapes_at;
    double floor; /* frequency_floor [rad/s], 0 = automatic */
    char *file, *campbell_file, *modes_file, *peaks_file, *orbit_file;
} md_cfg;

static const char *const md_keys[] = {"speeds",    "speed",          "modes",
                                      "about",     "mode_shapes",    "frequency_floor",
                                      "shapes_at", RD_AN_ORBIT_KEYS, NULL};
static const char *const orbit_keys[] = {RD_AN_ORBIT_KEYS, NULL};

static void md_free(void *p)
{
    md_cfg *c = p;
    if (!c)
        return;
    free(c->speeds);
    free(c->shapes_at);
    free(c->file);
    free(c->campbell_file);
    free(c->modes_file);
    free(c->peaks_file);
    free(c->orbit_file);
    rd_an_orbit_free(&c->orb);
    free(c);
}

/* shapes_at: [SPEEDS]: the mode shapes at these speeds (any, not only the
 * sweep's), solved on their own; implies mode_shapes. Not with about: orbit,
 * whose linearisation exists only at the sweep's speeds. */
static int md_parse_shapes_at(const rd_an_env *env, const rd_node *an, md_cfg *c, rd_diag *d)
{
    const rd_node *k = rd_node_get(an, "shapes_at");
    if (!k)
        return RD_OK;
    int rc =
        rd_an_values(env, an, "shapes_at", RD_ANG_SPEED, true, &c->shapes_at, &c->nshapes_at, d);
    if (rc == RD_OK && c->about == 2) {
        rd_node_error(d, k,
                      "shapes_at needs about: rest or static (about: orbit linearises "
                      "at the sweep's speeds only: use mode_shapes: true)");
        rc = RD_EINVAL;
    }
    for (size_t i = 1; rc == RD_OK && i < c->nshapes_at; i++)
        if (!(c->shapes_at[i] > c->shapes_at[i - 1])) {
            rd_node_error(d, k, "shapes_at: speeds must be ascending");
            rc = RD_EINVAL;
        }
    if (rc == RD_OK && c->nshapes_at > 64) {
        rd_node_error(d, k, "shapes_at: %zu speeds (at most 64)", c->nshapes_at);
        rc = RD_EINVAL;
    }
    if (rc == RD_OK)
        rc = rd_an_check_linear_speeds(env, an, "shapes_at", c->shapes_at, c->nshapes_at,
                                       c->about == 1, d);
    c->shapes = rc == RD_OK;
    return rc;
}

static int md_parse(const rd_an_env *env, const rd_node *an, void **out, rd_diag *d)
{
    md_cfg *c = calloc(1, sizeof(*c));
    if (!c)
        return RD_ENOMEM;
    *out = c;
    c->an = an;
    int rc = rd_an_check_keys(an, md_keys, d);
    bool has_list = rd_node_get(an, "speeds") != NULL;
    rc |= rd_an_values(env, an, has_list ? "speeds" : "speed", RD_ANG_SPEED, true, &c->speeds,
                       &c->nspeeds, d);
    rc |= rd_an_count(env, an, "modal.modes", 6, &c->modes, d);
    /* the Campbell table holds every mode at every speed */
    if (rc == RD_OK && (double)c->nspeeds * c->modes > 1e6) {
        rd_node_error(d, an, "modal: %zu speeds x %d modes is more than 1e6 table entries",
                      c->nspeeds, c->modes);
        rc = RD_EINVAL;
    }
    static const char *const about[] = {"rest", "static", "orbit", NULL};
    static const char *const tf[] = {"false", "true", NULL};
    int shapes = 0;
    rc |= rd_an_choice(an, "about", about, 0, &c->about, d);
    if (rc == RD_OK)
        rc = rd_an_check_linear_speeds(env, an, has_list ? "speeds" : "speed", c->speeds,
                                       c->nspeeds, c->about == 1, d);
    if (c->about == 2 && c->nspeeds)
        rc |= rd_an_orbit_parse(env, an, c->speeds[0], &c->orb, d);
    for (int k = 0; c->about != 2 && orbit_keys[k]; k++)
        if (rd_node_get(an, orbit_keys[k])) {
            rd_node_error(d, rd_node_get(an, orbit_keys[k]), "'%s' applies to about: orbit only",
                          orbit_keys[k]);
            rc = RD_EINVAL;
        }
    rc |= rd_an_choice(an, "mode_shapes", tf, 0, &shapes, d);
    c->shapes = shapes == 1;
    rc |= md_parse_shapes_at(env, an, c, d);
    /* Eigenvalues below the floor are not modes. The automatic floor is 1e-6 of
     * the largest |lambda| only when K has a rigid-body direction (whose zero
     * pairs rounding splits), else 0 (solvers/modal.h); every dropped pair is
     * counted and warned about (docs/modal.md). */
    rc |= rd_an_quantity(env, an, "frequency_floor", RD_ANG_SPEED, false, 0, &c->floor, NULL, d);
    for (size_t i = 1; rc == RD_OK && i < c->nspeeds; i++)
        if (c->speeds[i] < c->speeds[i - 1]) {
            rd_node_error(d, rd_node_get(an, "speeds"), "speeds must be ascending");
            rc = RD_EINVAL;
        }
    c->file = rd_an_outfile(env, an, "modal.csv");
    c->campbell_file = c->file ? rd_an_sibling(c->file, "_campbell") : NULL;
    c->modes_file = c->file ? rd_an_sibling(c->file, "_modes") : NULL;
    c->peaks_file = c->file ? rd_an_sibling(c->file, "_peaks") : NULL;
    c->orbit_file = c->file ? rd_an_sibling(c->file, "_orbit") : NULL;
    return rc == RD_OK && c->file && c->peaks_file ? RD_OK : RD_EINVAL;
}

static int write_modal(const rd_an_env *env, const md_cfg *c, const rd_campbell *cb)
{
    rd_afile f;
    int rc = rd_afile_open(&f, c->file, &env->sink);
    if (rc != RD_OK)
        return rc;
    fprintf(f.fp, "speed[rad/s],mode,frequency[rad/s],damping_ratio,log_dec,whirl\n");
    for (int i = 0; i < cb->nspeeds; i++)
        for (int k = 0; k < cb->sorted_count[i]; k++) {
            const rd_modal_mode *md = &cb->sorted[i * cb->nmodes + k];
            fprintf(f.fp, "%.12g,%d,%.12g,%.12g,%.12g,%s\n", cb->speeds[i], k + 1, md->freq,
                    md->zeta, md->log_dec, rd_modal_whirl_name(md->whirl));
        }
    return rd_afile_commit(&f);
}

static int write_campbell(const rd_an_env *env, const md_cfg *c, const rd_campbell *cb)
{
    rd_afile f;
    int rc = rd_afile_open(&f, c->campbell_file, &env->sink);
    if (rc != RD_OK)
        return rc;
    fprintf(f.fp, "speed[rad/s],track,frequency[rad/s],whirl,log_dec\n");
    for (int t = 0; t < cb->ntracks; t++)
        for (int i = 0; i < cb->nspeeds; i++) {
            const rd_modal_mode *md = &cb->track[i * cb->nmodes + t];
            if (md->freq > 0)
                fprintf(f.fp, "%.10g,%d,%.10g,%s,%.10g\n", cb->speeds[i], t + 1, md->freq,
                        rd_modal_whirl_name(md->whirl), md->log_dec);
        }
    return rd_afile_commit(&f);
}

static int write_shapes(const rd_an_env *env, const md_cfg *c, const rd_campbell *cb,
                        const rd_linear *lin)
{
    rd_afile f;
    int rc = rd_afile_open(&f, c->modes_file, &env->sink);
    if (rc != RD_OK)
        return rc;
    fprintf(f.fp,
            "speed[rad/s],mode,node,z[m],x_re,x_im,y_re,y_im,frequency[rad/s],log_dec,whirl\n");
    int n = lin->n;
    for (int i = 0; i < cb->nspeeds; i++)
        for (int k = 0; k < cb->sorted_count[i]; k++) {
            const rd_modal_mode *md = &cb->sorted[i * cb->nmodes + k];
            const double complex *v =
                &cb->shape[((size_t)i * (size_t)cb->nmodes + (size_t)k) * (size_t)n];
            for (int a = 0; a < n; a++) {
                if (lin->dofs[a].kind != 'x')
                    continue;
                for (int b = 0; b < n; b++)
                    if (lin->dofs[b].kind == 'y' && lin->dofs[b].node == lin->dofs[a].node) {
                        fprintf(f.fp, "%.10g,%d,%d,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%s\n",
                                cb->speeds[i], k + 1, lin->dofs[a].node, lin->dofs[a].z,
                                creal(v[a]), cimag(v[a]), creal(v[b]), cimag(v[b]), md->freq,
                                md->log_dec, rd_modal_whirl_name(md->whirl));
                        break;
                    }
            }
        }
    return rd_afile_commit(&f);
}

/* NAME_peaks.csv: every refined 1x critical speed with its track and whirl,
 * the forward ones (critical_speed_K) then the backward ones
 * (critical_speed_backward_K). */
static int write_peaks(const rd_an_env *env, const md_cfg *c, const rd_campbell *cb)
{
    rd_afile f;
    int rc = rd_afile_open(&f, c->peaks_file, &env->sink);
    if (rc != RD_OK)
        return rc;
    fprintf(f.fp, "speed[rad/s],critical,track,whirl\n");
    for (int k = 0; k < cb->ncritical; k++)
        fprintf(f.fp, "%.12g,%d,%d,forward\n", cb->critical[k], k + 1, cb->critical_track[k] + 1);
    for (int k = 0; k < cb->ncritical_backward; k++)
        fprintf(f.fp, "%.12g,%d,%d,backward\n", cb->critical_backward[k], k + 1,
                cb->critical_backward_track[k] + 1);
    return rd_afile_commit(&f);
}

/* Pairs below the frequency floor are never dropped silently. */
static void report_floor(const rd_an_env *env, const rd_campbell *cb, rd_an_report *rep)
{
    rd_report_num(rep, "frequency_floor", cb->floor_max, "rad/s");
    rd_report_num(rep, "dropped_modes", cb->dropped, NULL);
    rd_report_num(rep, "dropped_max_lambda", cb->dropped_max, "rad/s");
    if (cb->dropped > 0)
        rd_report_warn(rep, &env->sink,
                       "%d eigenvalue pair(s) at or below the frequency floor %.4g rad/s were "
                       "dropped at some speed (largest |lambda| %.4g rad/s): rigid-body zeros "
                       "when the model has no support in some direction, else real modes "
                       "(set frequency_floor lower to see them)",
                       cb->dropped, cb->floor_max, cb->dropped_max);
}

/* The linear systems: one about rest or the static equilibrium, or one per
 * speed about its settled orbit (*nlin = nspeeds). */
static int md_linearise(const rd_an_env *env, const md_cfg *c, rd_linear **lins, size_t *nlin,
                        rd_an_report *rep)
{
    *nlin = c->about == 2 ? c->nspeeds : 1;
    *lins = calloc(*nlin, sizeof(**lins));
    if (!*lins) {
        rd_report_fail(rep, "out of memory");
        return RD_ENOMEM;
    }
    if (c->about == 2)
        return rd_an_orbit_linearise(env, c->an, &c->orb, c->speeds, c->nspeeds, *lins,
                                     c->orbit_file, rep);
    rd_report_str(rep, "about", c->about == 1 ? "static" : "rest");
    int rc = rd_linearise(env->m, c->about == 1, *lins);
    if (rc != RD_OK)
        rd_report_fail(rep, "linearisation failed: %s", rd_linear_errmsg(*lins));
    else
        rd_an_linear_point(env, *lins, rep);
    return rc;
}

/* The mode shapes file: from the sweep, or solved at the shapes_at speeds
 * (a Campbell table of its own, with shapes). */
static int md_shapes(const rd_an_env *env, const md_cfg *c, const rd_modal_system *sys,
                     const rd_modal_opts *o, const rd_campbell *cb, const rd_linear *lin,
                     rd_an_report *rep)
{
    if (!c->shapes_at)
        return write_shapes(env, c, cb, lin);
    rd_campbell at;
    memset(&at, 0, sizeof(at));
    rd_modal_opts oa = *o;
    oa.shapes = true;
    int rc = rd_modal_campbell(sys, c->shapes_at, (int)c->nshapes_at, c->modes, &oa, &at);
    if (rc == RD_OK)
        rc = write_shapes(env, c, &at, lin);
    else if (rc != RD_EINTR)
        rd_report_warn(rep, &env->sink, "mode shapes at shapes_at: %s", rd_campbell_errmsg(&at));
    rd_campbell_free(&at);
    return rc;
}

static int md_run(const rd_an_env *env, void *p, rd_an_report *rep)
{
    md_cfg *c = p;
    rd_linear *lins = NULL;
    rd_modal_system *sys = NULL;
    size_t nlin = 0;
    rd_campbell cb;
    memset(&cb, 0, sizeof(cb));
    int rc = md_linearise(env, c, &lins, &nlin, rep);
    if (rc == RD_OK && !(sys = calloc(nlin, sizeof(*sys))))
        rc = RD_ENOMEM;
    if (rc != RD_OK)
        goto out;
    for (size_t i = 0; i < nlin; i++)
        sys[i] = lins[i].sys;
    rd_linear lin = lins[0]; /* the DOF table (the same for every speed) */
    rd_modal_opts o = rd_modal_opts_default();
    o.shapes = c->shapes && !c->shapes_at;
    o.freq_floor = c->floor;
    rc = c->about == 2 ? rd_modal_campbell_each(sys, c->speeds, (int)c->nspeeds, c->modes, &o, &cb)
                       : rd_modal_campbell(sys, c->speeds, (int)c->nspeeds, c->modes, &o, &cb);
    if (rc == RD_EINTR) { /* the speeds are solved out of order: nothing to keep */
        rep->status = "partial";
        rd_report_warn(rep, &env->sink,
                       "interrupted before the eigen-analysis finished; "
                       "nothing written");
        goto out;
    }
    if (rc != RD_OK) {
        rd_report_fail(rep, "eigen-analysis failed: %s", rd_campbell_errmsg(&cb));
        goto out;
    }
    rc = write_modal(env, c, &cb);
    if (rc == RD_OK) {
        rd_report_add_file(rep, c->file, "modal");
        rc = write_campbell(env, c, &cb);
    }
    if (rc == RD_OK) {
        rd_report_add_file(rep, c->campbell_file, "campbell");
        if (cb.ncritical + cb.ncritical_backward > 0 && (rc = write_peaks(env, c, &cb)) == RD_OK)
            rd_report_add_file(rep, c->peaks_file, "peaks");
    }
    if (rc == RD_OK) {
        if (c->shapes) {
            rc = md_shapes(env, c, sys, &o, &cb, &lin, rep);
            if (rc == RD_OK)
                rd_report_add_file(rep, c->modes_file, "mode_shapes");
        }
    }
    for (int k = 0; k < cb.ncritical; k++) {
        char key[40];
        snprintf(key, sizeof(key), "critical_speed_%d", k + 1);
        rd_report_num(rep, key, cb.critical[k], "rad/s");
    }
    for (int k = 0; k < cb.ncritical_backward; k++) {
        char key[48];
        snprintf(key, sizeof(key), "critical_speed_backward_%d", k + 1);
        rd_report_num(rep, key, cb.critical_backward[k], "rad/s");
    }
    report_floor(env, &cb, rep);
    rd_report_num(rep, "track_jumps", cb.track_jumps, NULL);
    if (cb.track_jumps > 0)
        rd_report_warn(rep, &env->sink,
                       "%d Campbell track step(s) changed frequency by more than a factor %g "
                       "between neighbouring speeds (first at %.6g rad/s): the tracking followed "
                       "another mode or the speed grid is too coarse, so the tracks and the "
                       "critical speeds found on them are suspect; refine the speed grid or "
                       "compare modal.csv (rank order)",
                       cb.track_jumps, RD_TRACK_JUMP, cb.track_jump_speed);
    if (cb.nspeeds > 0)
        for (int k = 0; k < cb.sorted_count[0] && k < 6; k++) {
            char key[40];
            snprintf(key, sizeof(key), "frequency_%d_at_first_speed", k + 1);
            rd_report_num(rep, key, cb.sorted[k].freq, "rad/s");
        }
    if (rc != RD_OK)
        rd_report_fail(rep, "cannot write the results");
    else {
        rd_an_plot(env, c->an, c->campbell_file, "campbell", rep);
        if (c->shapes)
            rd_an_plot(env, c->an, c->modes_file, "modes", rep);
    }
out:
    rd_campbell_free(&cb);
    for (size_t i = 0; lins && i < nlin; i++)
        rd_linear_free(&lins[i]);
    free(lins);
    free(sys);
    return rc;
}

const rd_analysis_type rd_analysis_modal = {
    .name = "modal",
    .keys = md_keys,
    .parse = md_parse,
    .run = md_run,
    .free_cfg = md_free,
    .doc =
        "damped eigenvalues over speeds: whirl, Campbell tracks, 1x critical speeds, mode shapes",
};
