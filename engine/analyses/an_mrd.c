/* an_mrd.c - the `mrd` analysis (netlist-schema §7): characterise an
 * mrd.squeeze_film block on circular centred orbits (physics-spec §2.10) over
 * currents and eccentricity ratios, on the film's accurate table path, and
 * write the pressure and yield-surface distributions (paper Figs. 5-11).
 * Nothing is integrated in time: the block's geometry and fluid are used with
 * the analysis's currents and orbits. Numerics in models/mrd_film.c. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "base/fileio.h"
#include "models/mrd_film.h"
#include "base/rd_status.h"

#define MR_PI 3.14159265358979323846
#define MR_MID_POINTS 361 /* theta 0..2 pi in 1 degree steps */
#define MR_FIELD_THETA 73 /* 5 degree steps */
#define MR_FIELD_Z 21
#define MR_YS_Z 101
#define MR_SAT_TOL 0.01 /* "within 1 % of the maximum" (saturation current) */

typedef struct mr_cfg {
    const rd_node *an;
    const rd_mrd_film *film; /* owned by the block */
    double block_current;    /* the block's own current [A], default of `current:` */
    double whirl;            /* Omega [rad/s] */
    double *cur, *eps, *ang; /* currents [A], eccentricity ratios, angles [rad] */
    size_t ncur, neps, nang; /* nang = 0: the angle of maximum pressure */
    bool distributions;
    char *file, *mid_file, *field_file, *ys_file;
} mr_cfg;

/* One table row (current i, eccentricity ratio k) and its orbit. */
typedef struct mr_row {
    double current, eps;
    rd_mrd_orbit o;
    rd_mrd_orbit_result r;
} mr_row;

static const char *const mr_keys[] = {"block",  "orbit",         "current", "eccentricity_ratio",
                                      "angles", "distributions", NULL};

static void mr_free(void *p)
{
    mr_cfg *c = p;
    if (!c)
        return;
    free(c->cur);
    free(c->eps);
    free(c->ang);
    free(c->file);
    free(c->mid_file);
    free(c->field_file);
    free(c->ys_file);
    free(c);
}

/* ---------------------------------------------------------------- parsing */

/* The squeeze-film model of b and its current, when b's type has the hook. */
static const rd_mrd_film *film_of(const rd_block *b, double *current)
{
    return b->type->film_model ? b->type->film_model(b, current) : NULL;
}

/* The block named by `block:`, or the model's only mrd.squeeze_film. */
static int parse_block(const rd_an_env *env, const rd_node *an, mr_cfg *c, rd_diag *d)
{
    const rd_node *bn = rd_node_get(an, "block");
    const rd_model *m = env->m;
    if (bn) {
        int bi = bn->kind == RD_NODE_SCALAR ? rd_model_find_block(m, bn->text) : -1;
        c->film = bi >= 0 ? film_of(&m->blocks[bi].b, &c->block_current) : NULL;
        if (!c->film && bi < 0 && bn->kind == RD_NODE_SCALAR && rd_model_block_removed(m, bn->text))
            return RD_EINVAL; /* a block in error, told already */
        if (!c->film)
            rd_node_error(d, bn, "block: '%s' is not an mrd.squeeze_film block of this netlist",
                          bn->kind == RD_NODE_SCALAR ? bn->text : "?");
        return c->film ? RD_OK : RD_EINVAL;
    }
    size_t found = 0;
    for (size_t i = 0; i < m->nblocks; i++) {
        double current = 0.0;
        const rd_mrd_film *f = film_of(&m->blocks[i].b, &current);
        if (f && found++ == 0) {
            c->film = f;
            c->block_current = current;
        }
    }
    if (found != 1 && rd_model_removed_any(m))
        return RD_EINVAL; /* the damper may be a block in error (told already) */
    if (found != 1) {
        rd_node_error(d, an, "analysis '%s': %s; name it with 'block:'",
                      rd_an_string(an, "name", "?"),
                      found ? "the netlist has several mrd.squeeze_film blocks"
                            : "the netlist has no mrd.squeeze_film block");
        c->film = NULL;
        return RD_EINVAL;
    }
    return RD_OK;
}

static int parse_orbit(const rd_an_env *env, const rd_node *an, mr_cfg *c, rd_diag *d)
{
    static const char *const keys[] = {"eccentricity_ratio", "eccentricity", "whirl", NULL};
    const rd_node *o = rd_node_get(an, "orbit");
    if (!o || o->kind != RD_NODE_MAP) {
        rd_node_error(d, o ? o : an,
                      "analysis '%s': 'orbit' must be a mapping {eccentricity_ratio"
                      " | eccentricity, whirl}",
                      rd_an_string(an, "name", "?"));
        return RD_EINVAL;
    }
    if (rd_node_check_keys(o, keys, "orbit", d) > 0)
        return RD_EINVAL;
    const rd_node *w = rd_node_get(o, "whirl"), *er = rd_node_get(o, "eccentricity_ratio");
    const rd_node *e = rd_node_get(o, "eccentricity");
    if (!w) {
        rd_node_error(d, o, "orbit: missing 'whirl' (angular speed of the orbit)");
        return RD_EINVAL;
    }
    int rc = rd_netlist_quantity_named(env->nl, w, "orbit.whirl", RD_ANG_SPEED, &c->whirl, NULL, d);
    if (rc == RD_OK && c->whirl == 0.0) {
        rd_node_error(d, w, "orbit.whirl: must be non-zero");
        rc = RD_EINVAL;
    }
    if (er && e) {
        rd_node_error(d, o, "orbit: give either 'eccentricity_ratio' or 'eccentricity'");
        return RD_EINVAL;
    }
    if (c->neps > 0 || (!er && !e)) { /* the top-level list overrides (schema §7) */
        if (c->neps == 0)
            rd_node_error(d, o, "orbit: missing 'eccentricity_ratio' or 'eccentricity'");
        return c->neps == 0 ? RD_EINVAL : rc;
    }
    double v = 0.0;
    if (rd_netlist_quantity_named(env->nl, er ? er : e,
                                  er ? "orbit.eccentricity_ratio" : "orbit.eccentricity",
                                  er ? RD_DIMLESS : RD_LENGTH, &v, NULL, d) != RD_OK)
        return RD_EINVAL;
    if (!(c->eps = malloc(sizeof(double))))
        return RD_ENOMEM;
    c->eps[0] = er || !c->film ? v : v / c->film->p.clearance; /* no film: already reported */
    c->neps = 1;
    return rc;
}

/* The node of value i of a list-or-range key (the item of a list). */
static const rd_node *value_node(const rd_node *an, const char *key, size_t i)
{
    const rd_node *n = rd_node_get(an, key);
    return n && n->kind == RD_NODE_SEQ && i < n->n ? n->items[i] : n;
}

/* Ranges: 0 <= I, 0 < eps < 1 (a circular orbit inside the clearance). */
static int check_values(const rd_node *an, const mr_cfg *c, rd_diag *d)
{
    int rc = RD_OK;
    for (size_t i = 0; i < c->ncur && rc == RD_OK; i++)
        if (!(c->cur[i] >= 0.0)) {
            const rd_node *n = value_node(an, "current", i);
            rd_node_error(d, n ? n : an, "current: must be >= 0 A, got %g A", c->cur[i]);
            rc = RD_EINVAL;
        }
    for (size_t k = 0; k < c->neps && rc == RD_OK; k++)
        if (!(c->eps[k] > 0.0 && c->eps[k] < 1.0)) {
            const rd_node *at = value_node(an, "eccentricity_ratio", k);
            at = at ? at : rd_node_get(an, "orbit");
            rd_node_error(d, at ? at : an,
                          "eccentricity ratio must lie in (0, 1) (0 < e < c), got %g", c->eps[k]);
            rc = RD_EINVAL;
        }
    return rc;
}

static int mr_parse(const rd_an_env *env, const rd_node *an, void **out, rd_diag *d)
{
    mr_cfg *c = calloc(1, sizeof(*c));
    if (!c)
        return RD_ENOMEM;
    *out = c;
    c->an = an;
    int rc = rd_an_check_keys(an, mr_keys, d);
    rc |= parse_block(env, an, c, d);
    rc |= rd_an_values(env, an, "eccentricity_ratio", RD_DIMLESS, false, &c->eps, &c->neps, d);
    rc |= parse_orbit(env, an, c, d);
    rc |= rd_an_values(env, an, "current", RD_CURRENT, false, &c->cur, &c->ncur, d);
    rc |= rd_an_values(env, an, "angles", RD_ANGLE, false, &c->ang, &c->nang, d);
    static const char *const tf[] = {"false", "true", NULL};
    int dist = 1;
    rc |= rd_an_choice(an, "distributions", tf, 1, &dist, d);
    c->distributions = dist == 1;
    if (c->distributions && c->film && rd_mrd_film_is_gn(c->film)) {
        rd_node_error(d, rd_node_get(an, "distributions") ? rd_node_get(an, "distributions") : an,
                      "distributions (pressure fields, yield surfaces) are drawn for the bilinear "
                      "film only; this block's fluid is Herschel-Bulkley or Casson: set "
                      "'distributions: false'");
        rc |= RD_EINVAL;
    }
    if (rc == RD_OK && c->ncur == 0) {
        if (!(c->cur = malloc(sizeof(double))))
            return RD_ENOMEM;
        c->ncur = 1;
        c->cur[0] = c->block_current;
    }
    if (rc == RD_OK)
        rc = check_values(an, c, d);
    c->file = rd_an_outfile(env, an, "mrd.csv");
    if (c->file) {
        c->mid_file = rd_an_sibling(c->file, "_midplane");
        c->field_file = rd_an_sibling(c->file, "_field");
        c->ys_file = rd_an_sibling(c->file, "_yield_surface");
    }
    if (!c->file || !c->mid_file || !c->field_file || !c->ys_file)
        return RD_ENOMEM;
    return rc == RD_OK ? RD_OK : RD_EINVAL;
}

/* ---------------------------------------------------------------- writers */

typedef void (*mr_writer)(FILE *fp, const mr_cfg *c, const mr_row *rows, size_t nrows);

static void write_table(FILE *fp, const mr_cfg *c, const mr_row *rows, size_t nrows)
{
    (void)c;
    fprintf(fp, "current[A],eccentricity_ratio,core_fraction,full_core_fraction,p_max[Pa],"
                "theta_pmax[rad],tau_y_max[Pa],F_r[N],F_t[N],K_eq[N/m],C_eq[N*s/m],"
                "gdot_wall_max[1/s]\n");
    for (size_t i = 0; i < nrows; i++) {
        const rd_mrd_orbit_result *r = &rows[i].r;
        fprintf(fp, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n",
                rows[i].current, rows[i].eps, r->core_fraction, r->full_core_fraction, r->p_max,
                r->theta_pmax, r->tau_y_max, r->f_r, r->f_t, r->k_eq, r->c_eq, r->gdot_wall_max);
    }
}

/* Mid-plane pressure p(theta, z = 0), theta from the line of centres. */
static void write_midplane(FILE *fp, const mr_cfg *c, const mr_row *rows, size_t nrows)
{
    fprintf(fp, "current[A],eccentricity_ratio,theta[rad],p[Pa]\n");
    for (size_t i = 0; i < nrows; i++)
        for (int j = 0; j < MR_MID_POINTS; j++) {
            double th = 2.0 * MR_PI * j / (MR_MID_POINTS - 1);
            fprintf(fp, "%.10g,%.10g,%.10g,%.10g\n", rows[i].current, rows[i].eps, th,
                    rd_mrd_orbit_pressure(c->film, &rows[i].o, th, 0.0));
        }
}

/* The pressure field on a theta x z grid over the whole film. */
static void write_field(FILE *fp, const mr_cfg *c, const mr_row *rows, size_t nrows)
{
    double hl = 0.5 * c->film->p.length;
    fprintf(fp, "current[A],eccentricity_ratio,theta[rad],z[m],p[Pa]\n");
    for (size_t i = 0; i < nrows; i++)
        for (int j = 0; j < MR_FIELD_THETA; j++) {
            double th = 2.0 * MR_PI * j / (MR_FIELD_THETA - 1);
            for (int k = 0; k < MR_FIELD_Z; k++) {
                double z = -hl + 2.0 * hl * k / (MR_FIELD_Z - 1);
                fprintf(fp, "%.10g,%.10g,%.10g,%.10g,%.10g\n", rows[i].current, rows[i].eps, th, z,
                        rd_mrd_orbit_pressure(c->film, &rows[i].o, th, z));
            }
        }
}

/* Yield surfaces Y = h/2 -+ tau_c/|p'| (physics-spec §2.5) across the film at
 * the requested angles (default: the angle of maximum pressure). Where there
 * is no core both surfaces are at mid-gap (a core of zero thickness). */
static void write_yield(FILE *fp, const mr_cfg *c, const mr_row *rows, size_t nrows)
{
    double hl = 0.5 * c->film->p.length;
    size_t na = c->nang ? c->nang : 1;
    fprintf(fp, "current[A],eccentricity_ratio,theta[rad],z[m],y_lower[m],y_upper[m]\n");
    for (size_t i = 0; i < nrows; i++)
        for (size_t a = 0; a < na; a++) {
            double th = c->nang ? c->ang[a] : rows[i].r.theta_pmax;
            for (int k = 0; k < MR_YS_Z; k++) {
                double z = -hl + 2.0 * hl * k / (MR_YS_Z - 1), lo, hi;
                rd_mrd_orbit_yield_surface(c->film, &rows[i].o, th, z, &lo, &hi);
                fprintf(fp, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", rows[i].current, rows[i].eps,
                        th, z, lo, hi);
            }
        }
}

static int write_file(const rd_an_env *env, const char *path, mr_writer w, const mr_cfg *c,
                      const mr_row *rows, size_t nrows)
{
    rd_afile f;
    int rc = rd_afile_open(&f, path, &env->sink);
    if (rc != RD_OK)
        return rc;
    w(f.fp, c, rows, nrows);
    if (ferror(f.fp)) {
        rd_afile_abort(&f);
        return RD_EIO;
    }
    return rd_afile_commit(&f);
}

/* ---------------------------------------------------------------- results */

/* First index of series v[0], v[stride], ... (n values) within MR_SAT_TOL of
 * its maximum. */
static size_t saturation_index(const mr_row *rows, size_t n, size_t stride, bool core)
{
    double vmax = 0.0;
    for (size_t i = 0; i < n; i++) {
        const rd_mrd_orbit_result *r = &rows[i * stride].r;
        vmax = fmax(vmax, core ? r->core_fraction : r->p_max);
    }
    for (size_t i = 0; i < n; i++) {
        const rd_mrd_orbit_result *r = &rows[i * stride].r;
        if ((core ? r->core_fraction : r->p_max) >= (1.0 - MR_SAT_TOL) * vmax)
            return i;
    }
    return 0;
}

/* Results along the current at the first eccentricity ratio when several
 * currents are given, else along the eccentricity ratio at the first current. */
/* The largest wall shear rate of all rows, and a warning when it lies beyond
 * the shear rates the fluid was fitted to (fluid file `fitted_shear_rate`):
 * the law is then extrapolated, and the choice of law decides the result
 * (docs/fitting.md). */
static void report_shear(const rd_an_env *env, const mr_cfg *c, const mr_row *rows,
                         rd_an_report *rep)
{
    double g = 0.0;
    for (size_t i = 0; i < c->ncur * c->neps; i++)
        g = fmax(g, rows[i].r.gdot_wall_max);
    rd_report_num(rep, "gdot_wall_max", g, "1/s");
    const rd_mrd_params *p = &c->film->p;
    if (p->fit_gdot_hi > 0.0 && g > p->fit_gdot_hi)
        rd_report_warn(rep, &env->sink,
                       "the wall shear rate reaches %.3g 1/s, beyond the fluid's fitted flow "
                       "curves (%.3g to %.3g 1/s): K_eq, C_eq and the pressures extrapolate its "
                       "law",
                       g, p->fit_gdot_lo, p->fit_gdot_hi);
}

static void report_results(const mr_cfg *c, const mr_row *rows, rd_an_report *rep)
{
    bool by_cur = c->ncur > 1;
    size_t n = by_cur ? c->ncur : c->neps, stride = by_cur ? c->neps : 1;
    const rd_mrd_orbit_result *f = &rows[0].r, *l = &rows[(n - 1) * stride].r;
    rd_report_num(rep, "p_max_first", f->p_max, "Pa");
    rd_report_num(rep, "p_max_last", l->p_max, "Pa");
    rd_report_num(rep, "theta_pmax_first", f->theta_pmax, "rad");
    rd_report_num(rep, "theta_pmax_last", l->theta_pmax, "rad");
    rd_report_num(rep, "core_fraction_first", f->core_fraction, "1");
    rd_report_num(rep, "core_fraction_last", l->core_fraction, "1");
    rd_report_num(rep, "K_eq_first", f->k_eq, "N/m");
    rd_report_num(rep, "K_eq_last", l->k_eq, "N/m");
    rd_report_num(rep, "C_eq_first", f->c_eq, "N*s/m");
    rd_report_num(rep, "C_eq_last", l->c_eq, "N*s/m");
    if (by_cur) {
        size_t ip = saturation_index(rows, n, stride, false);
        size_t ic = saturation_index(rows, n, stride, true);
        double pmax = 0.0;
        for (size_t i = 0; i < n; i++)
            pmax = fmax(pmax, rows[i * stride].r.p_max);
        rd_report_num(rep, "p_max_peak", pmax, "Pa");
        rd_report_num(rep, "saturation_current", c->cur[ip], "A");
        rd_report_num(rep, "core_saturation_current", c->cur[ic], "A");
    }
    size_t ncontact = 0;
    for (size_t i = 0; i < c->ncur * c->neps; i++)
        ncontact += rows[i].r.contact;
    if (ncontact)
        rd_report_num(rep, "contact_rows", (double)ncontact, "1");
}

/* ---------------------------------------------------------------- run */

static int characterise(const mr_cfg *c, mr_row *rows)
{
    for (size_t i = 0; i < c->ncur; i++)
        for (size_t k = 0; k < c->neps; k++) {
            mr_row *w = &rows[i * c->neps + k];
            w->current = c->cur[i], w->eps = c->eps[k];
            w->o = (rd_mrd_orbit){c->eps[k] * c->film->p.clearance, c->whirl, c->cur[i]};
            if (!rd_mrd_orbit_characterise(c->film, &w->o, &w->r))
                return RD_EINVAL;
        }
    return RD_OK;
}

static int write_all(const rd_an_env *env, const mr_cfg *c, const mr_row *rows, size_t nrows,
                     rd_an_report *rep)
{
    const char *paths[4] = {c->file, c->mid_file, c->field_file, c->ys_file};
    static const char *const roles[4] = {"mrd", "midplane", "field", "yield_surface"};
    static const mr_writer writers[4] = {write_table, write_midplane, write_field, write_yield};
    size_t nfiles = c->distributions ? 4 : 1;
    for (size_t k = 0; k < nfiles; k++) {
        int rc = write_file(env, paths[k], writers[k], c, rows, nrows);
        if (rc != RD_OK) {
            rd_report_fail(rep, "cannot write %s", paths[k]);
            return rc;
        }
        rd_report_add_file(rep, paths[k], roles[k]);
    }
    for (size_t k = 0; k < nfiles; k++)
        rd_an_plot(env, c->an, paths[k], roles[k], rep);
    return RD_OK;
}

static int mr_run(const rd_an_env *env, void *p, rd_an_report *rep)
{
    mr_cfg *c = p;
    size_t nrows = c->ncur * c->neps;
    mr_row *rows = calloc(nrows, sizeof(*rows));
    if (!rows)
        return RD_ENOMEM;
    int rc = characterise(c, rows);
    if (rc != RD_OK)
        rd_report_fail(rep, "invalid orbit (0 < e < c and whirl != 0 are required)");
    else
        rc = write_all(env, c, rows, nrows, rep);
    if (rc == RD_OK) {
        report_results(c, rows, rep);
        report_shear(env, c, rows, rep);
    }
    free(rows);
    return rc;
}

const rd_analysis_type rd_analysis_mrd = {
    .name = "mrd",
    .keys = mr_keys,
    .parse = mr_parse,
    .run = mr_run,
    .free_cfg = mr_free,
    .doc = "the MR damper alone on circular orbits: pressure, yield surfaces, K_eq, C_eq",
};
