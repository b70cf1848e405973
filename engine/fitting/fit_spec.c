/* fit_spec.c - read a fit spec (netlist-schema §6) into SI data and an
 * rd_fit_problem; see fit_spec.h. Data errors name file:line:col of the cell. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fitting/fit_spec.h"
#include "io/csv.h"
#include "base/fileio.h"
#include "io/node.h"
#include "base/rd_status.h"
#include "base/rd_string.h"
#include "base/units.h"

enum { R_FIELD, R_FLUX, R_CURRENT, R_YIELD, R_RATE, R_STRESS, R_WEIGHT, R_N };
static const char *const role_names[] = {"field",      "flux_density", "current", "yield_stress",
                                         "shear_rate", "shear_stress", "weight",  NULL};
static rd_dim role_dim(int r)
{
    switch (r) {
    case R_FIELD: return RD_FIELD;
    case R_FLUX: return RD_FLUX;
    case R_CURRENT: return RD_CURRENT;
    case R_YIELD:
    case R_STRESS: return RD_PRESSURE;
    case R_RATE: return RD_SHEAR_RATE;
    default: return RD_DIMLESS;
    }
}

static const char *scalar_text(const rd_node *n, const char *what, rd_diag *d)
{
    if (n && n->kind == RD_NODE_SCALAR)
        return n->text;
    rd_node_error(d, n, "%s must be a scalar", what);
    return NULL;
}

/* The scalar text of parent's key `key`; a missing key is an error at parent
 * (so it has a place: issue 19 item 5), a non-scalar one at the value. */
static const char *required_text(const rd_node *parent, const char *key, const char *what,
                                 rd_diag *d)
{
    const rd_node *n = rd_node_get(parent, key);
    if (!n) {
        rd_node_error(d, parent, "%s is required", what);
        return NULL;
    }
    return scalar_text(n, what, d);
}

/* Role -> column index, and unit factors (SI per unit; 1 when absent). */
typedef struct columns {
    int col[R_N];
    double factor[R_N];
} columns;

static int map_columns(const rd_node *data, const rd_csv *c, columns *cm, rd_diag *d)
{
    int bad = 0;
    for (int r = 0; r < R_N; r++) {
        cm->col[r] = -1;
        cm->factor[r] = 1.0;
    }
    const rd_node *cols = rd_node_get(data, "columns"), *units = rd_node_get(data, "units");
    if (!cols || cols->kind != RD_NODE_MAP) {
        rd_node_error(d, cols ? cols : data, "data.columns must map roles to column names");
        return RD_EINVAL;
    }
    bad |= rd_node_check_keys(cols, role_names, "data.columns", d) > 0;
    if (units && units->kind != RD_NODE_MAP) {
        rd_node_error(d, units, "data.units must map roles to units");
        bad = 1;
        units = NULL;
    }
    if (units)
        bad |= rd_node_check_keys(units, role_names, "data.units", d) > 0;
    for (int r = 0; r < R_N; r++) {
        const rd_node *n = rd_node_get(cols, role_names[r]);
        const char *t = n ? scalar_text(n, role_names[r], d) : NULL;
        if (n && !t)
            bad = 1;
        if (t && (cm->col[r] = rd_csv_find(c, t)) < 0) {
            rd_node_error(d, n, "column '%s' not found in %s (line %d)", t, c->path,
                          c->header_line);
            bad = 1;
        }
        const rd_node *u = units ? rd_node_get(units, role_names[r]) : NULL;
        const char *ut = u ? scalar_text(u, "unit", d) : NULL;
        if (ut && rd_unit_factor(ut, role_dim(r), &cm->factor[r]) != RD_OK) {
            char buf[64];
            rd_node_error(d, u, "unit '%s' of %s is not a unit of %s", ut, role_names[r],
                          rd_dim_name(role_dim(r), buf, sizeof buf));
            bad = 1;
        }
    }
    return bad ? RD_EINVAL : RD_OK;
}

/* `where: {COLUMN: VALUE or [VALUES]}`: the row's cell must equal one value
 * (as text, or as numbers when both parse). */
static bool cell_matches(const char *cell, const rd_node *v)
{
    if (v->kind == RD_NODE_SEQ) {
        for (size_t k = 0; k < v->n; k++)
            if (cell_matches(cell, v->items[k]))
                return true;
        return false;
    }
    if (v->kind != RD_NODE_SCALAR)
        return false;
    if (strcmp(cell, v->text) == 0)
        return true;
    char *e1, *e2;
    double a = strtod(cell, &e1), b = strtod(v->text, &e2);
    return e1 != cell && *e1 == '\0' && e2 != v->text && *e2 == '\0' && a == b;
}

static int where_columns(const rd_node *where, const rd_csv *c, int *wcol, rd_diag *d)
{
    if (!where)
        return RD_OK;
    if (where->kind != RD_NODE_MAP) {
        rd_node_error(d, where, "data.where must map column names to values");
        return RD_EINVAL;
    }
    int bad = 0;
    for (size_t k = 0; k < where->n; k++)
        if ((wcol[k] = rd_csv_find(c, where->pairs[k].key)) < 0) {
            rd_node_error(d, where->pairs[k].val, "where: column '%s' not found in %s",
                          where->pairs[k].key, c->path);
            bad = 1;
        }
    return bad ? RD_EINVAL : RD_OK;
}

static bool row_selected(const rd_node *where, const int *wcol, const rd_csv *c, size_t i)
{
    for (size_t k = 0; where && k < where->n; k++)
        if (!cell_matches(rd_csv_cell(c, i, (size_t)wcol[k]), where->pairs[k].val))
            return false;
    return true;
}

/* Monotone (Fritsch-Carlson) cubic interpolation of H(B) from a B-H curve. */
typedef struct bh_curve {
    size_t n;
    double *B, *H, *dH;
} bh_curve;

static double bh_eval(const bh_curve *bh, double B)
{
    size_t k = 0;
    while (k + 2 < bh->n && B > bh->B[k + 1])
        k++;
    double h = bh->B[k + 1] - bh->B[k], t = (B - bh->B[k]) / h, t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * bh->H[k] + (t3 - 2 * t2 + t) * h * bh->dH[k] +
           (-2 * t3 + 3 * t2) * bh->H[k + 1] + (t3 - t2) * h * bh->dH[k + 1];
}

static void bh_slopes(bh_curve *bh)
{
    size_t n = bh->n;
    for (size_t k = 0; k < n; k++) {
        double dl = k > 0 ? (bh->H[k] - bh->H[k - 1]) / (bh->B[k] - bh->B[k - 1]) : NAN;
        double dr = k + 1 < n ? (bh->H[k + 1] - bh->H[k]) / (bh->B[k + 1] - bh->B[k]) : NAN;
        if (k == 0)
            bh->dH[k] = dr;
        else if (k + 1 == n)
            bh->dH[k] = dl;
        else /* harmonic mean keeps the interpolant monotone (Fritsch-Butland) */
            bh->dH[k] = dl * dr > 0 ? 2.0 * dl * dr / (dl + dr) : 0.0;
    }
}

static int bh_load(const rd_node *spec, const char *dir, bh_curve *bh, rd_diag *d)
{
    memset(bh, 0, sizeof *bh);
    const rd_node *n = rd_node_get(spec, "bh_curve");
    if (!n) {
        rd_node_error(d, spec,
                      "the data give flux_density: a 'bh_curve: {file, columns: {field, "
                      "flux_density}, units}' is needed to get H");
        return RD_EINVAL;
    }
    static const char *const keys[] = {"file", "columns", "units", NULL};
    if (n->kind != RD_NODE_MAP || rd_node_check_keys(n, keys, "bh_curve", d) > 0) {
        if (n->kind != RD_NODE_MAP)
            rd_node_error(d, n, "bh_curve must be a mapping");
        return RD_EINVAL;
    }
    const char *file = required_text(n, "file", "bh_curve.file", d);
    if (!file)
        return RD_EINVAL;
    char *path = rd_path_join(dir, file);
    rd_csv c;
    int rc = path ? rd_csv_read(path, &c, d) : RD_ENOMEM;
    free(path);
    if (rc != RD_OK)
        return rc;
    columns cm;
    rc = map_columns(n, &c, &cm, d);
    if (rc == RD_OK && (cm.col[R_FIELD] < 0 || cm.col[R_FLUX] < 0)) {
        rd_node_error(d, n, "bh_curve.columns needs 'field' and 'flux_density'");
        rc = RD_EINVAL;
    }
    bh->n = c.nrows;
    bh->B = malloc(3 * (c.nrows + 1) * sizeof *bh->B);
    if (rc == RD_OK && !bh->B)
        rc = RD_ENOMEM;
    if (rc == RD_OK && c.nrows < 2) {
        rd_diag_add(d, RD_SEV_ERROR, c.path, c.header_line, 0, "a B-H curve needs two points");
        rc = RD_EINVAL;
    }
    if (rc == RD_OK) {
        bh->H = bh->B + c.nrows;
        bh->dH = bh->H + c.nrows;
        for (size_t i = 0; i < c.nrows && rc == RD_OK; i++) {
            if (rd_csv_number(&c, i, (size_t)cm.col[R_FLUX], &bh->B[i], d) != RD_OK ||
                rd_csv_number(&c, i, (size_t)cm.col[R_FIELD], &bh->H[i], d) != RD_OK)
                rc = RD_EINVAL;
            bh->B[i] *= cm.factor[R_FLUX];
            bh->H[i] *= cm.factor[R_FIELD];
            if (rc == RD_OK && i > 0 && !(bh->B[i] > bh->B[i - 1] && bh->H[i] > bh->H[i - 1])) {
                rd_diag_add(d, RD_SEV_ERROR, c.path, c.line[i], c.col[i * c.ncols],
                            "B-H curve must increase strictly in B and H");
                rc = RD_EINVAL;
            }
        }
    }
    if (rc == RD_OK)
        bh_slopes(bh);
    rd_csv_free(&c);
    return rc;
}

/* Needed roles for the model, and which field role the data give. */
static int check_roles(const rd_node *data, const columns *cm, bool flow, rd_diag *d)
{
    int nfield = (cm->col[R_FIELD] >= 0) + (cm->col[R_FLUX] >= 0) + (cm->col[R_CURRENT] >= 0);
    int bad = 0;
    if (nfield != 1) {
        rd_node_error(d, data, "data.columns needs exactly one of field, flux_density, current");
        bad = 1;
    }
    if (flow && (cm->col[R_RATE] < 0 || cm->col[R_STRESS] < 0)) {
        rd_node_error(d, data, "a flow-curve fit needs the columns shear_rate and shear_stress");
        bad = 1;
    }
    if (!flow && cm->col[R_YIELD] < 0) {
        rd_node_error(d, data,
                      "constitutive: none fits yield stresses: data.columns needs "
                      "yield_stress");
        bad = 1;
    }
    return bad ? RD_EINVAL : RD_OK;
}

static int alloc_points(rd_fit_spec *s, size_t n, bool flow, bool weight)
{
    s->H = malloc((n + 1) * sizeof *s->H);
    s->tau = malloc((n + 1) * sizeof *s->tau);
    s->line = malloc((n + 1) * sizeof *s->line);
    s->gdot = flow ? malloc((n + 1) * sizeof *s->gdot) : NULL;
    s->w = weight ? malloc((n + 1) * sizeof *s->w) : NULL;
    return (s->H && s->tau && s->line && (!flow || s->gdot) && (!weight || s->w)) ? RD_OK
                                                                                  : RD_ENOMEM;
}

/* Convert one row; checks physical ranges (shear rate > 0, weight >= 0). */
static int convert_row(rd_fit_spec *s, const rd_csv *c, const columns *cm, size_t i, bool flow,
                       rd_diag *d)
{
    size_t k = s->m;
    int fr = cm->col[R_FIELD] >= 0 ? R_FIELD : cm->col[R_FLUX] >= 0 ? R_FLUX : R_CURRENT;
    int sr = flow ? R_STRESS : R_YIELD;
    double v;
    int bad = 0;
    bad |= rd_csv_number(c, i, (size_t)cm->col[fr], &v, d) != RD_OK;
    s->H[k] = v * cm->factor[fr];
    if (!bad && s->H[k] < 0) {
        rd_diag_add(d, RD_SEV_ERROR, c->path, c->line[i], c->col[i * c->ncols + cm->col[fr]],
                    "%s must be >= 0, got %g", role_names[fr], v);
        bad = 1;
    }
    bad |= rd_csv_number(c, i, (size_t)cm->col[sr], &v, d) != RD_OK;
    s->tau[k] = v * cm->factor[sr];
    if (flow) {
        int rc = rd_csv_number(c, i, (size_t)cm->col[R_RATE], &v, d);
        s->gdot[k] = v * cm->factor[R_RATE];
        if (rc == RD_OK && !(s->gdot[k] > 0)) {
            rd_diag_add(d, RD_SEV_ERROR, c->path, c->line[i],
                        c->col[i * c->ncols + cm->col[R_RATE]], "shear_rate must be > 0, got %g",
                        v);
            rc = RD_EINVAL;
        }
        bad |= rc != RD_OK;
    }
    if (s->w) {
        int rc = rd_csv_number(c, i, (size_t)cm->col[R_WEIGHT], &s->w[k], d);
        if (rc == RD_OK && !(s->w[k] >= 0)) {
            rd_diag_add(d, RD_SEV_ERROR, c->path, c->line[i],
                        c->col[i * c->ncols + cm->col[R_WEIGHT]], "weight must be >= 0, got %g",
                        s->w[k]);
            rc = RD_EINVAL;
        }
        bad |= rc != RD_OK;
    }
    s->line[k] = c->line[i];
    s->m++;
    return bad ? RD_EINVAL : RD_OK;
}

/* Field from current: H = I N / (2 gap) (physics-spec §2.9). */
static int current_to_field(const rd_node *spec, rd_fit_spec *s, rd_diag *d)
{
    const rd_node *g = rd_node_get(spec, "gap"), *t = rd_node_get(spec, "coil_turns");
    double gap = 0, turns = 0;
    const char *gt = g ? scalar_text(g, "gap", d) : NULL,
               *tt = t ? scalar_text(t, "coil_turns", d) : NULL;
    if (!gt || !tt) {
        rd_node_error(d, spec,
                      "the data give current: 'gap' and 'coil_turns' are needed "
                      "(H = I N/(2 gap))");
        return RD_EINVAL;
    }
    if (rd_quantity_parse(gt, RD_LENGTH, &gap, NULL, NULL, NULL) != RD_OK || !(gap > 0)) {
        rd_node_error(d, g, "gap must be a length > 0, got '%s'", gt);
        return RD_EINVAL;
    }
    char *end;
    turns = strtod(tt, &end);
    /* the bound of mrd.squeeze_film's coil_turns (blocks/mrd_squeeze_film.c) */
    if (*end || !(turns >= 1 && turns <= 1e6) || turns != floor(turns)) {
        rd_node_error(d, t, "coil_turns must be an integer in [1, 1e6], got '%s'", tt);
        return RD_EINVAL;
    }
    for (size_t i = 0; i < s->m; i++)
        s->H[i] = rd_field_in_gap(s->H[i], turns, gap);
    return RD_OK;
}

static int flux_to_field(const rd_node *spec, const char *dir, rd_fit_spec *s, const char *file,
                         rd_diag *d)
{
    bh_curve bh;
    int rc = bh_load(spec, dir, &bh, d);
    for (size_t i = 0; rc == RD_OK && i < s->m; i++) {
        if (s->H[i] < bh.B[0] || s->H[i] > bh.B[bh.n - 1]) {
            rd_diag_add(d, RD_SEV_ERROR, file, s->line[i], 0,
                        "flux density %g T lies outside the B-H curve [%g, %g] T", s->H[i], bh.B[0],
                        bh.B[bh.n - 1]);
            rc = RD_EINVAL;
        } else {
            s->H[i] = bh_eval(&bh, s->H[i]);
        }
    }
    free(bh.B);
    return rc;
}

static int load_data(const rd_node *spec, const char *dir, rd_fit_spec *s, bool flow, rd_diag *d)
{
    static const char *const keys[] = {"file", "columns", "units", "where", NULL};
    const rd_node *data = rd_node_get(spec, "data");
    if (!data || data->kind != RD_NODE_MAP) {
        rd_node_error(d, data ? data : spec, "'data: {file, columns, units}' is required");
        return RD_EINVAL;
    }
    if (rd_node_check_keys(data, keys, "data", d) > 0)
        return RD_EINVAL;
    const char *file = required_text(data, "file", "data.file", d);
    if (!file)
        return RD_EINVAL;
    char *path = rd_path_join(dir, file);
    rd_csv c;
    int rc = path ? rd_csv_read(path, &c, d) : RD_ENOMEM;
    free(path);
    if (rc != RD_OK)
        return rc;
    columns cm;
    const rd_node *where = rd_node_get(data, "where");
    int wcol[64];
    if (where && where->kind == RD_NODE_MAP && where->n > 64)
        rc = RD_EINVAL;
    if (rc == RD_OK)
        rc = map_columns(data, &c, &cm, d);
    if (rc == RD_OK)
        rc = check_roles(data, &cm, flow, d);
    if (rc == RD_OK)
        rc = where_columns(where, &c, wcol, d);
    if (rc == RD_OK)
        rc = alloc_points(s, c.nrows, flow, cm.col[R_WEIGHT] >= 0);
    int bad = 0; /* go on after a bad cell: report every one */
    for (size_t i = 0; rc == RD_OK && i < c.nrows; i++)
        if (row_selected(where, wcol, &c, i) && convert_row(s, &c, &cm, i, flow, d) != RD_OK)
            bad = 1;
    if (rc == RD_OK && bad)
        rc = RD_EINVAL;
    if (rc == RD_OK && s->m == 0) {
        rd_node_error(d, where ? where : data, "no data rows selected from %s", c.path);
        rc = RD_EINVAL;
    }
    if (rc == RD_OK && cm.col[R_CURRENT] >= 0)
        rc = current_to_field(spec, s, d);
    if (rc == RD_OK && cm.col[R_FLUX] >= 0)
        rc = flux_to_field(spec, dir, s, c.path, d);
    if (rc == RD_OK) {
        size_t len = strlen(c.path) + (c.ncomments ? strlen(c.comments[0]) : 0) + 32;
        s->source = malloc(len);
        if (s->source)
            snprintf(s->source, len, "rotordyn fit of %s%s%s", c.path, c.ncomments ? "; " : "",
                     c.ncomments ? c.comments[0] : "");
    }
    rd_csv_free(&c);
    return rc;
}

/* --- model and parameter settings --- */

/* The model as the spec states it (netlist-schema §6, §9). */
typedef struct model_choice {
    rd_fit_kind kind;
    rd_yield_law yl;
    rd_constitutive cl;
    rd_field_law_kind klaw, nlaw;
    double gdot_ref; /* [1/s] */
    size_t ncompare;
    rd_constitutive compare[RD_FIT_SPEC_MAX_COMPARE];
} model_choice;

static const char *const claws[] = {"bilinear", "bingham", "herschel_bulkley",
                                    "casson",   "none",    NULL};
static const rd_constitutive claw_of[] = {RD_CONST_BILINEAR, RD_CONST_BINGHAM, RD_CONST_HB,
                                          RD_CONST_CASSON};
#define CLAW_NONE 4

/* Index of t in names, or an error at n with a suggestion (-1). */
static int pick(const rd_node *n, const char *t, const char *const *names, const char *what,
                rd_diag *d)
{
    for (int k = 0; names[k]; k++)
        if (strcmp(names[k], t) == 0)
            return k;
    const char *sg = rd_suggest(t, names);
    char list[160] = "";
    for (int k = 0; names[k]; k++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", k ? ", " : "", names[k]);
    rd_node_error(d, n, "unknown %s '%s'%s%s%s (%s)", what, t, sg ? "; did you mean '" : "",
                  sg ? sg : "", sg ? "'?" : "", list);
    return -1;
}

static int field_law_key(const rd_node *m, const char *key, rd_field_law_kind *out, rd_diag *d)
{
    static const char *const laws[] = {"constant", "power", "saturating", NULL};
    const rd_node *n = rd_node_get(m, key);
    *out = RD_FLAW_CONSTANT;
    if (!n)
        return RD_OK;
    const char *t = scalar_text(n, key, d);
    int k = t ? pick(n, t, laws, "field law", d) : -1;
    if (k < 0)
        return RD_EINVAL;
    *out = (rd_field_law_kind)k; /* same order as rd_field_law_kind */
    return RD_OK;
}

/* `compare: [LAWS]`: distinct flow laws; not with `constitutive:`. */
static int parse_compare(const rd_node *cmp, const rd_node *c, model_choice *mc, rd_diag *d)
{
    if (c) {
        rd_node_error(d, c, "give either model.constitutive or model.compare, not both");
        return RD_EINVAL;
    }
    if (cmp->kind != RD_NODE_SEQ || cmp->n < 2 || cmp->n > RD_FIT_SPEC_MAX_COMPARE) {
        rd_node_error(d, cmp,
                      "model.compare must list 2 to %d of bilinear, bingham, herschel_bulkley, "
                      "casson",
                      RD_FIT_SPEC_MAX_COMPARE);
        return RD_EINVAL;
    }
    for (size_t k = 0; k < cmp->n; k++) {
        const char *t = scalar_text(cmp->items[k], "model.compare", d);
        int i = t ? pick(cmp->items[k], t, claws, "constitutive law", d) : -1;
        if (i < 0)
            return RD_EINVAL;
        if (i == CLAW_NONE) {
            rd_node_error(d, cmp->items[k], "model.compare lists flow laws, not 'none'");
            return RD_EINVAL;
        }
        for (size_t j = 0; j < mc->ncompare; j++)
            if (mc->compare[j] == claw_of[i]) {
                rd_node_error(d, cmp->items[k], "'%s' is listed twice in model.compare", t);
                return RD_EINVAL;
            }
        mc->compare[mc->ncompare++] = claw_of[i];
    }
    return RD_OK;
}

static int parse_model(const rd_node *spec, model_choice *mc, rd_diag *d)
{
    static const char *const keys[] = {
        "yield_stress",   "constitutive", "consistency", "flow_index",
        "shear_rate_ref", "compare",      NULL};
    static const char *const ylaws[] = {"rational", "power", "saturating", NULL};
    const rd_node *m = rd_node_get(spec, "model");
    if (!m || m->kind != RD_NODE_MAP) {
        rd_node_error(d, m ? m : spec,
                      "'model: {yield_stress: rational|power|saturating, constitutive: "
                      "bilinear|bingham|herschel_bulkley|casson|none}' is required");
        return RD_EINVAL;
    }
    if (rd_node_check_keys(m, keys, "model", d) > 0)
        return RD_EINVAL;
    const rd_node *y = rd_node_get(m, "yield_stress"), *c = rd_node_get(m, "constitutive");
    int yi = -1, ci = CLAW_NONE;
    const char *t;
    if (y && (!(t = scalar_text(y, "model.yield_stress", d)) ||
              (yi = pick(y, t, ylaws, "yield-stress law", d)) < 0))
        return RD_EINVAL;
    if (c && (!(t = scalar_text(c, "model.constitutive", d)) ||
              (ci = pick(c, t, claws, "constitutive law", d)) < 0))
        return RD_EINVAL;
    const rd_node *cmp = rd_node_get(m, "compare");
    if (cmp && parse_compare(cmp, c, mc, d) != RD_OK)
        return RD_EINVAL;
    if (mc->ncompare > 0)
        ci = (int)(mc->compare[0] == RD_CONST_BILINEAR  ? 0
                   : mc->compare[0] == RD_CONST_BINGHAM ? 1
                   : mc->compare[0] == RD_CONST_HB      ? 2
                                                        : 3);
    if (ci == CLAW_NONE && yi < 0) {
        rd_node_error(d, m, "nothing to fit: give model.yield_stress, model.constitutive or both");
        return RD_EINVAL;
    }
    mc->yl = yi < 0 ? RD_YIELD_ZERO : (rd_yield_law)yi;
    mc->cl = ci == CLAW_NONE ? RD_CONST_BILINEAR : claw_of[ci];
    mc->kind = ci == CLAW_NONE ? RD_FIT_YIELD : yi < 0 ? RD_FIT_LEVELS : RD_FIT_JOINT;
    int bad = field_law_key(m, "consistency", &mc->klaw, d) != RD_OK;
    bad |= field_law_key(m, "flow_index", &mc->nlaw, d) != RD_OK;
    const rd_node *hbk[] = {rd_node_get(m, "consistency"), rd_node_get(m, "flow_index"),
                            rd_node_get(m, "shear_rate_ref")};
    bool has_hb = mc->cl == RD_CONST_HB;
    for (size_t k = 0; k < mc->ncompare; k++)
        has_hb = has_hb || mc->compare[k] == RD_CONST_HB;
    for (int k = 0; k < 3; k++)
        if (hbk[k] && (!has_hb || (k < 2 && mc->kind != RD_FIT_JOINT))) {
            rd_node_error(d, hbk[k], "model.%s belongs to a joint herschel_bulkley fit",
                          keys[k + 2]);
            bad = 1;
        }
    if (hbk[2] && has_hb) {
        const char *gt = scalar_text(hbk[2], "shear_rate_ref", d);
        if (!gt || rd_quantity_parse(gt, RD_SHEAR_RATE, &mc->gdot_ref, NULL, NULL, NULL) != RD_OK ||
            !(mc->gdot_ref > 0)) {
            rd_node_error(d, hbk[2], "shear_rate_ref must be a shear rate > 0 (e.g. \"1 1/s\")");
            bad = 1;
        }
    }
    return bad ? RD_EINVAL : RD_OK;
}

/* A parameter value: yield coefficients as plain numbers in the fluid file's
 * units (kA/m, kPa); tau_sat and h_sat also as "50 kPa", "200 kA/m";
 * viscosity and tau_y_l as quantities (plain = SI: Pa*s, Pa). */
static int param_value(const rd_node *n, const char *name, double *out, rd_diag *d)
{
    const char *t = scalar_text(n, name, d);
    if (!t)
        return RD_EINVAL;
    char *end;
    double v = strtod(t, &end);
    bool plain = end != t && *end == '\0' && isfinite(v);
    rd_dim dim = RD_DIMLESS;
    double scale = 1.0;
    if (strcmp(name, "tau_sat") == 0 || strncmp(name, "tau_y_", 6) == 0)
        dim = RD_PRESSURE, scale = name[4] == 's' ? 1000.0 : 1.0;
    else if (strncmp(name, "K_", 2) == 0 || strcmp(name, "K0") == 0 || strcmp(name, "Ks") == 0)
        dim = RD_PRESSURE;
    else if (strcmp(name, "h_sat") == 0 || strcmp(name, "Kh") == 0 || strcmp(name, "nh") == 0)
        dim = RD_FIELD, scale = 1000.0;
    else if (strcmp(name, "viscosity") == 0)
        dim = RD_VISCOSITY;
    if (plain) {
        *out = v;
        return RD_OK;
    }
    if (rd_dim_eq(dim, RD_DIMLESS) || rd_quantity_parse(t, dim, &v, NULL, NULL, NULL) != RD_OK) {
        rd_node_error(d, n, "%s: expected a number%s, got '%s'", name,
                      rd_dim_eq(dim, RD_DIMLESS) ? "" : " or a quantity with a unit", t);
        return RD_EINVAL;
    }
    *out = v / scale;
    return RD_OK;
}

/* The parameter called by the key at pair k, or an error with a suggestion. */
static rd_fit_param *param_of(rd_fit_problem *prob, const char *key, const rd_node *at,
                              const char *what, rd_diag *d)
{
    rd_fit_param *p = rd_fit_param_find(prob, key);
    if (p)
        return p;
    const char *names[RD_FIT_MAX_PARAMS + 1];
    for (size_t j = 0; j < prob->np; j++)
        names[j] = prob->p[j].name;
    names[prob->np] = NULL;
    const char *sg = rd_suggest(key, names);
    rd_node_error(d, at, "%s: '%s' is not a parameter of this model%s%s%s", what, key,
                  sg ? "; did you mean '" : "", sg ? sg : "", sg ? "'?" : "");
    return NULL;
}

static int apply_initial(const rd_node *spec, rd_fit_problem *prob, rd_fit_spec *s, rd_diag *d)
{
    const rd_node *ini = rd_node_get(spec, "initial");
    if (!ini)
        return RD_OK;
    if (ini->kind != RD_NODE_MAP) {
        rd_node_error(d, ini, "initial must map parameter names to values");
        return RD_EINVAL;
    }
    int bad = 0;
    for (size_t k = 0; k < ini->n; k++) {
        const char *key = ini->pairs[k].key;
        const rd_node *v = ini->pairs[k].val;
        double x;
        if (prob->kind == RD_FIT_YIELD &&
            (strcmp(key, "viscosity") == 0 || strcmp(key, "core_viscosity_ratio") == 0)) {
            /* not fitted here: written into the fluid file as given */
            if (param_value(v, key, &x, d) != RD_OK || !(x > (key[0] == 'c' ? 1.0 : 0.0))) {
                rd_node_error(d, v, "%s must be > %s", key, key[0] == 'c' ? "1" : "0");
                bad = 1;
            } else if (key[0] == 'c')
                s->out_core_ratio = x;
            else
                s->out_viscosity = x;
            continue;
        }
        rd_fit_param *p = param_of(prob, key, v, "initial", d);
        if (!p || param_value(v, key, &x, d) != RD_OK) {
            bad = 1;
            continue;
        }
        p->value = x;
        p->given = true;
    }
    return bad ? RD_EINVAL : RD_OK;
}

static int apply_fixed(const rd_node *spec, rd_fit_problem *prob, rd_diag *d)
{
    const rd_node *fx = rd_node_get(spec, "fixed");
    if (!fx)
        return RD_OK;
    if (fx->kind != RD_NODE_SEQ) {
        rd_node_error(d, fx, "fixed must be a list of parameter names");
        return RD_EINVAL;
    }
    int bad = 0;
    for (size_t k = 0; k < fx->n; k++) {
        const char *t = scalar_text(fx->items[k], "fixed", d);
        rd_fit_param *p = t ? param_of(prob, t, fx->items[k], "fixed", d) : NULL;
        if (!p)
            bad = 1;
        else
            p->fixed = true;
    }
    return bad ? RD_EINVAL : RD_OK;
}

static int apply_bounds(const rd_node *spec, rd_fit_problem *prob, rd_diag *d)
{
    const rd_node *b = rd_node_get(spec, "bounds");
    if (!b)
        return RD_OK;
    if (b->kind != RD_NODE_MAP) {
        rd_node_error(d, b, "bounds must map parameter names to [lo, hi]");
        return RD_EINVAL;
    }
    int bad = 0;
    for (size_t k = 0; k < b->n; k++) {
        const rd_node *v = b->pairs[k].val;
        rd_fit_param *p = param_of(prob, b->pairs[k].key, v, "bounds", d);
        double lo, hi;
        if (!p) {
            bad = 1;
        } else if (v->kind != RD_NODE_SEQ || v->n != 2) {
            rd_node_error(d, v, "bounds of '%s' must be [lo, hi]", p->name);
            bad = 1;
        } else if (param_value(v->items[0], p->name, &lo, d) != RD_OK ||
                   param_value(v->items[1], p->name, &hi, d) != RD_OK) {
            bad = 1;
        } else if (!(lo < hi) || (p->positive && !(lo > 0)) ||
                   (strcmp(p->name, "core_viscosity_ratio") == 0 && !(lo > 1))) {
            rd_node_error(d, v, "bounds of '%s' need lo < hi%s", p->name,
                          p->positive ? " and lo > 0" : "");
            bad = 1;
        } else {
            p->bounded = true;
            p->lo = lo;
            p->hi = hi;
        }
    }
    return bad ? RD_EINVAL : RD_OK;
}

static int apply_loss(const rd_node *spec, rd_fit_problem *prob, rd_diag *d)
{
    static const char *const keys[] = {"type", "scale", NULL};
    static const char *const types[] = {"none", "huber", "cauchy", "softl1", NULL};
    const rd_node *l = rd_node_get(spec, "loss");
    if (!l)
        return RD_OK;
    if (l->kind != RD_NODE_MAP || rd_node_check_keys(l, keys, "loss", d) > 0) {
        if (l->kind != RD_NODE_MAP)
            rd_node_error(d, l, "loss must be {type: huber|cauchy|softl1|none, scale}");
        return RD_EINVAL;
    }
    const char *t = required_text(l, "type", "loss.type", d);
    if (!t)
        return RD_EINVAL;
    int k = 0;
    while (types[k] && strcmp(types[k], t) != 0)
        k++;
    if (!types[k]) {
        const char *sg = rd_suggest(t, types);
        rd_node_error(d, rd_node_get(l, "type"), "unknown loss '%s'%s%s%s", t,
                      sg ? "; did you mean '" : " (huber, cauchy, softl1 or none)", sg ? sg : "",
                      sg ? "'?" : "");
        return RD_EINVAL;
    }
    prob->loss = (rd_fit_loss)k; /* same order as rd_fit_loss */
    if (prob->loss == RD_FIT_LOSS_NONE)
        return RD_OK;
    const rd_node *sc = rd_node_get(l, "scale");
    const char *st = sc ? scalar_text(sc, "loss.scale", d) : NULL;
    if (!st || rd_quantity_parse(st, RD_PRESSURE, &prob->loss_scale, NULL, NULL, NULL) != RD_OK ||
        !(prob->loss_scale > 0)) {
        rd_node_error(d, sc ? sc : l, "loss.scale must be a stress > 0 (e.g. \"500 Pa\")");
        return RD_EINVAL;
    }
    return RD_OK;
}

static int spec_strings(const rd_node *spec, rd_fit_spec *s, rd_diag *d)
{
    const rd_node *n;
    const char *t;
    if ((n = rd_node_get(spec, "file"))) {
        if (!(t = scalar_text(n, "file", d)) || !(s->fluid_file = rd_strdup(t)))
            return RD_EINVAL;
    }
    if ((n = rd_node_get(spec, "name"))) {
        if (!(t = scalar_text(n, "name", d)) || !(s->name = rd_strdup(t)))
            return RD_EINVAL;
    }
    return RD_OK;
}

static int load_root(const rd_node *root, const char *dir, rd_fit_spec *s, rd_fit_problem *prob,
                     rd_diag *d)
{
    static const char *const keys[] = {"fit",    "title",      "name",  "data",    "bh_curve",
                                       "gap",    "coil_turns", "model", "initial", "fixed",
                                       "bounds", "loss",       "file",  NULL};
    if (root->kind != RD_NODE_MAP) {
        rd_node_error(d, root, "a fit spec must be a mapping");
        return RD_EINVAL;
    }
    int bad = rd_node_check_keys(root, keys, "fit spec", d) > 0;
    const rd_node *v = rd_node_get(root, "fit");
    if (!v || v->kind != RD_NODE_SCALAR || strcmp(v->text, "1") != 0) {
        rd_node_error(d, v ? v : root, "a fit spec starts with 'fit: 1'");
        bad = 1;
    }
    model_choice mc = {RD_FIT_YIELD,
                       RD_YIELD_ZERO,
                       RD_CONST_BILINEAR,
                       RD_FLAW_CONSTANT,
                       RD_FLAW_CONSTANT,
                       1.0,
                       0,
                       {RD_CONST_BILINEAR}};
    if (parse_model(root, &mc, d) != RD_OK || bad)
        return RD_EINVAL;
    s->ncompare = mc.ncompare;
    memcpy(s->compare, mc.compare, sizeof s->compare);
    s->compare_yield = mc.yl;
    s->compare_klaw = mc.klaw, s->compare_nlaw = mc.nlaw;
    s->compare_gdot_ref = mc.gdot_ref;
    static const char *const single[] = {"initial", "fixed", "bounds", "file"};
    for (int k = 0; mc.ncompare > 0 && k < 4; k++)
        if (rd_node_get(root, single[k])) {
            rd_node_error(d, rd_node_get(root, single[k]),
                          "'%s' is not available with model.compare (the laws have different "
                          "parameters; fit one law to set it)",
                          single[k]);
            bad = 1;
        }
    if (bad)
        return RD_EINVAL;
    rd_fit_kind kind = mc.kind;
    int rc = load_data(root, dir, s, kind != RD_FIT_YIELD, d);
    if (rc == RD_OK)
        rc = spec_strings(root, s, d);
    if (rc != RD_OK)
        return rc;
    rd_fit_data data = {s->m, s->H, s->gdot, s->tau, s->w};
    rc = rd_fit_init_laws(prob, kind, mc.yl, mc.cl, mc.klaw, mc.nlaw, &data);
    if (rc == RD_OK)
        prob->fluid.shear_rate_ref = mc.gdot_ref;
    if (rc != RD_OK) {
        rd_node_error(d, root, "cannot set up the fit (%s)", rd_strerror(rc));
        return rc;
    }
    bad = apply_initial(root, prob, s, d) != RD_OK;
    bad |= apply_fixed(root, prob, d) != RD_OK;
    bad |= apply_bounds(root, prob, d) != RD_OK;
    bad |= apply_loss(root, prob, d) != RD_OK;
    for (size_t j = 0; j < prob->np; j++)
        if (prob->p[j].fixed && !prob->p[j].given) {
            rd_node_error(d, rd_node_get(root, "fixed"),
                          "fixed parameter '%s' needs a value in "
                          "'initial:'",
                          prob->p[j].name);
            bad = 1;
        }
    if (bad) {
        rd_fit_free(prob);
        return RD_EINVAL;
    }
    return RD_OK;
}

int rd_fit_spec_load(const char *path, rd_fit_spec *s, rd_fit_problem *prob, rd_diag *d)
{
    memset(s, 0, sizeof *s);
    memset(prob, 0, sizeof *prob);
    s->out_constitutive = RD_CONST_BILINEAR;
    s->out_viscosity = 0.3; /* the seed paper's values (physics-spec §7) */
    s->out_core_ratio = 500.0;
    s->spec_path = rd_strdup(path);
    char *dir = rd_path_dir(path);
    rd_node *root = rd_yaml_load_file(path, d);
    int rc = (!s->spec_path || !dir) ? RD_ENOMEM : !root ? RD_EINVAL : RD_OK;
    if (rc == RD_OK)
        rc = load_root(root, dir, s, prob, d);
    rd_node_free(&root);
    free(dir);
    if (rc == RD_OK && s->m < prob->np - 0) {
        size_t nfree = 0;
        for (size_t j = 0; j < prob->np; j++)
            nfree += !prob->p[j].fixed;
        if (s->m < nfree) {
            rd_diag_add(d, RD_SEV_ERROR, path, 0, 0,
                        "%zu data points for %zu free parameters: fewer points than parameters",
                        s->m, nfree);
            rd_fit_free(prob);
            rc = RD_EINVAL;
        }
    }
    return rc;
}

int rd_fit_spec_problem(const rd_fit_spec *s, rd_constitutive cl, rd_fit_loss loss,
                        double loss_scale, rd_fit_problem *prob)
{
    rd_fit_data data = {s->m, s->H, s->gdot, s->tau, s->w};
    rd_fit_kind kind = s->compare_yield == RD_YIELD_ZERO ? RD_FIT_LEVELS : RD_FIT_JOINT;
    int rc =
        rd_fit_init_laws(prob, kind, s->compare_yield, cl, s->compare_klaw, s->compare_nlaw, &data);
    if (rc != RD_OK)
        return rc;
    prob->fluid.shear_rate_ref = s->compare_gdot_ref;
    prob->loss = loss;
    prob->loss_scale = loss_scale;
    return RD_OK;
}

void rd_fit_spec_free(rd_fit_spec *s)
{
    if (!s)
        return;
    free(s->spec_path);
    free(s->name);
    free(s->source);
    free(s->fluid_file);
    free(s->H);
    free(s->gdot);
    free(s->tau);
    free(s->w);
    free(s->line);
    memset(s, 0, sizeof *s);
}
