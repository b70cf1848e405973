/* plot_fit.c - figures of fits (schema §6): `fit` (data and the fitted model,
 * residuals) and `fit_compare` (data and every compared law, residuals).
 *
 * The model is drawn as the smooth curve it is from NAME_curve.csv next to
 * the result (fitting/fit_curve.c: the model on a fine grid inside the data),
 * not as straight lines joining its values at the data points; without that
 * file (a table plotted by itself) the model's values at the data points are
 * joined, as before. In `fit_compare` every law has its colour, the same in
 * both panels, and the data are black markers.
 */
#include "plot/plot_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

#define FIT_MAX_SERIES 64 /* as rd_plot_cols_panel: laws x levels + data */
#define FIT_MAX_LAWS 8
#define FIT_DATA_COLOR 9 /* black (palette 9) */

static int finish(rd_plot_ctx *c, rd_plot_fig *fig, int rc)
{
    if (rc == RD_OK)
        return rd_plot_close_fig(c, fig);
    rd_plot_fig_abort(fig);
    return rc;
}

/* ---- series built here (display units) ---------------------------------- */

typedef struct fit_series {
    rd_plot_series s[FIT_MAX_SERIES];
    char label[FIT_MAX_SERIES][RD_PLOT_LABEL_MAX];
    double *mem[2 * FIT_MAX_SERIES];
    size_t n, nmem;
} fit_series;

static void fs_free(fit_series *f)
{
    for (size_t k = 0; k < f->nmem; k++)
        free(f->mem[k]);
    f->n = f->nmem = 0;
}

/* Append (x, y) of the rows of g (NULL: every row of t) scaled by sx, sy;
 * label is copied (NULL: not in the legend). RD_OK (also when the panel is
 * full: further curves are dropped) or RD_ENOMEM. */
static int fs_add(fit_series *f, const rd_plot_table *t, int xc, int yc, const rd_plot_rows *g,
                  double sx, double sy, rd_plot_style style, int color, const char *label)
{
    if (f->n >= FIT_MAX_SERIES)
        return RD_OK;
    size_t n = g ? g->n : t->nrow;
    double *x = malloc((n + 1) * sizeof(double)), *y = malloc((n + 1) * sizeof(double));
    if (x)
        f->mem[f->nmem++] = x;
    if (y)
        f->mem[f->nmem++] = y;
    if (!x || !y)
        return RD_ENOMEM;
    for (size_t i = 0; i < n; i++) {
        size_t r = g ? g->row[i] : i;
        x[i] = t->col[xc].v[r] * sx;
        y[i] = t->col[yc].v[r] * sy;
    }
    rd_plot_series *s = &f->s[f->n];
    s->x = x, s->y = y, s->n = n, s->style = style, s->color = color, s->label = NULL;
    if (label) {
        snprintf(f->label[f->n], RD_PLOT_LABEL_MAX, "%s", label);
        s->label = f->label[f->n];
    }
    f->n++;
    return RD_OK;
}

/* ---- NAME_curve.csv ----------------------------------------------------- */

/* The curve table next to the result, grouped by its field column (flow
 * fits; a yield-stress fit has one curve over the field). */
typedef struct fit_curves {
    rd_plot_table t;
    int xc, fc;           /* abscissa, field (-1: one curve) */
    int mc[FIT_MAX_LAWS]; /* model columns */
    size_t nm;
    rd_plot_rows *g;
    size_t ng;
} fit_curves;

static void curves_free(fit_curves *cv)
{
    rd_plot_rows_free(cv->g, cv->ng);
    rd_plot_table_free(&cv->t);
}

/* Columns of t named `name` or starting with prefix, in order. */
static size_t model_cols(const rd_plot_table *t, const char *name, const char *prefix, int *out,
                         size_t max)
{
    size_t n = 0, lp = strlen(prefix);
    for (size_t k = 0; k < t->ncol && n < max; k++)
        if (t->col[k].v &&
            (strcmp(t->col[k].name, name) == 0 || strncmp(t->col[k].name, prefix, lp) == 0))
            out[n++] = (int)k;
    return n;
}

/* Read NAME_curve.csv with abscissa column xname; false (nothing to free)
 * when it is absent, unreadable or lacks the columns. */
static bool curves_load(const rd_plot_ctx *c, const char *xname, fit_curves *cv)
{
    memset(cv, 0, sizeof(*cv));
    size_t len = c->csv_path ? strlen(c->csv_path) : 0;
    if (len < 5 || strcmp(c->csv_path + len - 4, ".csv") != 0)
        return false;
    char *path = malloc(len + 8);
    if (!path)
        return false;
    snprintf(path, len + 8, "%.*s_curve.csv", (int)(len - 4), c->csv_path);
    FILE *fp = fopen(path, "r");
    rd_sink quiet = {0};
    bool ok = fp && (fclose(fp), rd_plot_table_read(&cv->t, path, &quiet) == RD_OK);
    free(path);
    if (!ok)
        return false;
    cv->xc = rd_plot_col_find(&cv->t, xname);
    cv->fc = strcmp(xname, "field") == 0 ? -1 : rd_plot_col_find(&cv->t, "field");
    cv->nm = model_cols(&cv->t, "model", "model_", cv->mc, FIT_MAX_LAWS);
    ok = cv->xc >= 0 && cv->t.col[cv->xc].v && cv->nm > 0 && (cv->fc < 0 || cv->t.col[cv->fc].v) &&
         (strcmp(xname, "field") == 0 || cv->fc >= 0);
    if (ok && cv->fc >= 0)
        ok = rd_plot_group(&cv->t, &cv->fc, 1, &cv->g, &cv->ng) == RD_OK;
    if (!ok)
        curves_free(cv);
    return ok;
}

/* The data group (of ng, keyed by column key of the result) at field H:
 * its index, or -1. Both files print the same double with 17 digits. */
static int group_at_field(const rd_plot_ctx *c, int key, const rd_plot_rows *g, size_t ng, double H)
{
    for (size_t k = 0; key >= 0 && k < ng; k++)
        if (c->t->col[key].v[g[k].row[0]] == H)
            return (int)k;
    return -1;
}

/* ---- fit ---------------------------------------------------------------- */

/* Column roles of fit_data.csv (fitting/): x column(s), data, model,
 * residual. The data column is `data`/`measured` or the one before `model`;
 * the abscissa is the last numeric column before it, earlier ones (field
 * levels of flow curves) name the curves. */
static int fit_roles(const rd_plot_table *t, int *xc, int *dc, int *mc, int *rc, int *keys,
                     size_t *nk)
{
    *mc = rd_plot_col_need(t, "model");
    *rc = rd_plot_col_need(t, "residual");
    if (*mc < 0 || *rc < 0)
        return RD_EINVAL;
    *dc = rd_plot_col_find(t, "data");
    if (*dc < 0)
        *dc = rd_plot_col_find(t, "measured");
    if (*dc < 0)
        *dc = *mc - 1;
    *xc = -1;
    *nk = 0;
    for (int k = 0; k < *dc; k++) {
        if (!t->col[k].v || k == *mc || k == *rc)
            continue;
        if (*xc >= 0 && *nk < 8)
            keys[(*nk)++] = *xc;
        *xc = k;
    }
    if (*xc < 0 || *dc < 0 || !t->col[*dc].v) {
        rd_plot_table_msg(t, RD_SEV_ERROR, "fit data needs x, data, model and residual columns");
        return RD_EINVAL;
    }
    return RD_OK;
}

/* Data markers per group in the group's colour, and the curves of cv in the
 * colour of the group at their field. */
static int fit_series_build(const rd_plot_ctx *c, const rd_plot_panel_spec *p, int dc,
                            const fit_curves *cv, fit_series *fs)
{
    const char *shown;
    double sx = rd_plot_cols_scale(c, &p->xcol, 1, &shown),
           sy = rd_plot_cols_scale(c, &dc, 1, &shown);
    size_t ng = p->groups ? p->ng : 1;
    int key = p->nkeys == 1 ? p->keys[0] : -1, rc = RD_OK;
    for (size_t g = 0; rc == RD_OK && g < ng; g++) {
        char lab[RD_PLOT_LABEL_MAX] = "data";
        if (ng > 1)
            rd_plot_group_label(c, p->keys, p->nkeys, p->groups[g].row[0], lab, sizeof(lab));
        rc = fs_add(fs, c->t, p->xcol, dc, p->groups ? &p->groups[g] : NULL, sx, sy, RD_PLOT_POINTS,
                    ng > 1 ? (int)(g % 9) + 1 : 1, lab);
    }
    size_t ncv = cv->g ? cv->ng : 1;
    for (size_t k = 0; rc == RD_OK && k < ncv; k++) {
        const rd_plot_rows *cg = cv->g ? &cv->g[k] : NULL;
        int g = ng > 1 && cg
                    ? group_at_field(c, key, p->groups, ng, cv->t.col[cv->fc].v[cg->row[0]])
                    : 0;
        if (g < 0)
            continue; /* a level the result does not have */
        rc = fs_add(fs, &cv->t, cv->xc, cv->mc[0], cg, sx, sy, RD_PLOT_LINE, ng > 1 ? g % 9 + 1 : 1,
                    ng > 1 || k > 0 ? NULL : "model");
    }
    return rc;
}

/* The data-and-model panel: from cv when loaded, else the model column
 * joined at the data points. */
static int fit_top_panel(rd_plot_ctx *c, rd_plot_fig *fig, rd_plot_panel_spec *p, int dc, int mc,
                         const fit_curves *cv, bool have)
{
    if (!have) {
        static const rd_plot_style styles[2] = {RD_PLOT_POINTS, RD_PLOT_LINE};
        int ys[2] = {dc, mc};
        p->ycols = ys, p->nyc = 2, p->col_style = styles;
        return rd_plot_cols_panel(c, fig, p);
    }
    fit_series *fs = calloc(1, sizeof(*fs));
    char xl[RD_PLOT_LABEL_MAX], yl[RD_PLOT_LABEL_MAX];
    int rc = fs ? fit_series_build(c, p, dc, cv, fs) : RD_ENOMEM;
    if (rc == RD_OK) {
        rd_plot_label(c, p->xcol, xl);
        rd_plot_label(c, dc, yl);
        p->ax.xlabel = xl, p->ax.ylabel = yl;
        p->nyc = 0, p->extra = fs->s, p->nextra = fs->n;
        rc = rd_plot_cols_panel(c, fig, p);
    }
    if (fs)
        fs_free(fs);
    free(fs);
    return rc;
}

int rd_plot_draw_fit(rd_plot_ctx *c)
{
    int xc, dc, mc, resc, keys[8];
    size_t nk;
    int rc = fit_roles(c->t, &xc, &dc, &mc, &resc, keys, &nk);
    if (rc != RD_OK)
        return rc;
    fit_curves cv;
    bool have = curves_load(c, c->t->col[xc].name, &cv);
    rd_plot_rows *g = NULL;
    size_t ng = 0;
    rc = nk ? rd_plot_group(c->t, keys, nk, &g, &ng) : RD_OK;
    rd_plot_fig fig;
    if (rc == RD_OK)
        rc = rd_plot_open_fig(c, &fig, NULL, 1, 2);
    if (rc != RD_OK) {
        rd_plot_rows_free(g, ng);
        if (have)
            curves_free(&cv);
        return rc;
    }
    char title[RD_PLOT_LABEL_MAX];
    rd_plot_title(c, "fit: data (markers) and model (lines)", title, sizeof(title));
    rd_plot_panel_spec p = {.xcol = xc, .groups = g, .ng = ng, .keys = keys, .nkeys = nk};
    p.ax.title = title;
    rc = fit_top_panel(c, &fig, &p, dc, mc, &cv, have);
    if (rc == RD_OK) {
        rd_plot_panel_spec r = {.xcol = xc,
                                .ycols = &resc,
                                .nyc = 1,
                                .groups = g,
                                .ng = ng,
                                .keys = keys,
                                .nkeys = nk,
                                .style = RD_PLOT_POINTS};
        r.ax.title = "residuals";
        rc = rd_plot_cols_panel(c, &fig, &r);
    }
    rd_plot_rows_free(g, ng);
    if (have)
        curves_free(&cv);
    return finish(c, &fig, rc);
}

/* ---- fit_compare -------------------------------------------------------- */

/* Data (black markers) and each law in its colour: law k of ncols model
 * columns mcol of table t (grouped by g, one curve per field level),
 * colour k + 1 as the residual panel's column k. */
static int compare_series(const rd_plot_ctx *c, int xc, int dc, const rd_plot_table *t, int txc,
                          const int *mcol, size_t nm, const rd_plot_rows *g, size_t ng,
                          fit_series *fs)
{
    const char *shown;
    double sx = rd_plot_cols_scale(c, &xc, 1, &shown), sy = rd_plot_cols_scale(c, &dc, 1, &shown);
    int rc = fs_add(fs, c->t, xc, dc, NULL, sx, sy, RD_PLOT_POINTS, FIT_DATA_COLOR, "data");
    for (size_t k = 0; rc == RD_OK && k < nm; k++) {
        const char *name = t->col[mcol[k]].name;
        name += strncmp(name, "model_", 6) == 0 ? 6 : 0;
        for (size_t l = 0; rc == RD_OK && l < ng; l++)
            rc = fs_add(fs, t, txc, mcol[k], &g[l], sx, sy, RD_PLOT_LINE, (int)(k % 9) + 1,
                        l == 0 ? name : NULL);
    }
    return rc;
}

static int compare_top(rd_plot_ctx *c, rd_plot_fig *fig, int xc, int dc, int key, const char *title)
{
    fit_curves cv;
    bool have = curves_load(c, "shear_rate", &cv);
    rd_plot_rows *g = NULL;
    size_t ng = 0;
    int mcol[FIT_MAX_LAWS];
    size_t nm = 0;
    int rc = RD_OK;
    if (!have) { /* the laws at the data points, joined */
        nm = model_cols(c->t, "", "model_", mcol, FIT_MAX_LAWS);
        rc = rd_plot_group(c->t, &key, 1, &g, &ng);
    }
    fit_series *fs = calloc(1, sizeof(*fs));
    if (rc == RD_OK)
        rc = !fs    ? RD_ENOMEM
             : have ? compare_series(c, xc, dc, &cv.t, cv.xc, cv.mc, cv.nm, cv.g, cv.ng, fs)
                    : compare_series(c, xc, dc, c->t, xc, mcol, nm, g, ng, fs);
    char xl[RD_PLOT_LABEL_MAX], yl[RD_PLOT_LABEL_MAX];
    if (rc == RD_OK) {
        rd_plot_label(c, xc, xl);
        rd_plot_label(c, dc, yl);
        rd_plot_panel_spec p = {.xcol = xc, .nyc = 0, .extra = fs->s, .nextra = fs->n};
        p.ax.title = title, p.ax.xlabel = xl, p.ax.ylabel = yl;
        p.ax.logx = p.ax.logy = true;
        rc = rd_plot_cols_panel(c, fig, &p);
    }
    if (fs)
        fs_free(fs);
    free(fs);
    rd_plot_rows_free(g, ng);
    if (have)
        curves_free(&cv);
    return rc;
}

/* Data (markers) and every law's model (lines) against the shear rate on log
 * axes, a curve per field level; the residuals of every law below. */
int rd_plot_draw_fit_compare(rd_plot_ctx *c)
{
    int xc = rd_plot_col_need(c->t, "shear_rate"), dc = rd_plot_col_need(c->t, "shear_stress");
    int key = rd_plot_col_need(c->t, "field"), ys[FIT_MAX_LAWS], rs[FIT_MAX_LAWS];
    if (xc < 0 || dc < 0 || key < 0)
        return RD_EINVAL;
    size_t nm = model_cols(c->t, "", "model_", ys, FIT_MAX_LAWS),
           nr = model_cols(c->t, "", "residual_", rs, FIT_MAX_LAWS);
    if (nm == 0 || nr == 0) {
        rd_plot_table_msg(c->t, RD_SEV_ERROR,
                          "fit_compare needs model_LAW and residual_LAW columns");
        return RD_EINVAL;
    }
    rd_plot_fig fig;
    int rc = rd_plot_open_fig(c, &fig, NULL, 1, 2);
    if (rc != RD_OK)
        return rc;
    char title[RD_PLOT_LABEL_MAX];
    rd_plot_title(c, "model comparison: data (markers), each law (lines)", title, sizeof(title));
    rc = compare_top(c, &fig, xc, dc, key, title);
    if (rc == RD_OK) {
        rd_plot_panel_spec r = {.xcol = xc, .ycols = rs, .nyc = nr, .style = RD_PLOT_POINTS};
        const char *shown;
        char yl[RD_PLOT_LABEL_MAX];
        rd_plot_cols_scale(c, rs, nr, &shown); /* the unit the panel shows */
        snprintf(yl, sizeof yl, "residual%s%s%s", *shown ? " [" : "", shown, *shown ? "]" : "");
        r.ax.ylabel = yl; /* not the first law's column name */
        r.ax.title = "residuals of each law";
        r.ax.logx = true;
        r.ax.legend = true;
        rc = rd_plot_cols_panel(c, &fig, &r);
    }
    return finish(c, &fig, rc);
}
