/* plot_mrd.c - figures of frequency-response, MRD and study results (schema
 * §7): unbalance (Bode + polar), mrd characteristics, midplane pressure,
 * pressure field maps, yield surfaces and parameter sweeps (fits: plot_fit.c).
 */
#include "plot/plot_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

#define MAX_SIGNALS 16 /* unbalance signals per figure */

/* Close fig on success, abort it on failure; returns the first error. */
static int finish(rd_plot_ctx *c, rd_plot_fig *fig, int rc)
{
    if (rc == RD_OK)
        return rd_plot_close_fig(c, fig);
    rd_plot_fig_abort(fig);
    return rc;
}

/* ---- unbalance --------------------------------------------------------- */

static size_t unbalance_signals(const rd_plot_table *t, int *amp, int *ph)
{
    size_t n = 0;
    for (int k = rd_plot_col_suffix(t, ".amplitude", 0); k >= 0 && n < MAX_SIGNALS;
         k = rd_plot_col_suffix(t, ".amplitude", k + 1)) {
        char name[RD_PLOT_NAME_MAX + 8];
        size_t len = strlen(t->col[k].name) - strlen(".amplitude");
        snprintf(name, sizeof(name), "%.*s.phase", (int)len, t->col[k].name);
        int p = rd_plot_col_find(t, name);
        if (p >= 0 && t->col[k].v && t->col[p].v && !t->col[k].deselected) {
            amp[n] = k;
            ph[n++] = p;
        }
    }
    return n;
}

/* The refined peaks of NAME_peaks.csv next to the result (an_unbalance.c), as
 * markers on the amplitude panel: a grid too coarse for a peak then shows the
 * true top above the curve. Absent or unreadable: no markers (a CSV plotted by
 * itself has none). x, y get the display values (malloc'ed). */
static size_t refined_peaks(const rd_plot_ctx *c, const int *amp, size_t namp, double **x,
                            double **y)
{
    *x = *y = NULL;
    size_t len = c->csv_path ? strlen(c->csv_path) : 0;
    if (len < 5 || strcmp(c->csv_path + len - 4, ".csv") != 0)
        return 0;
    char *path = malloc(len + 8);
    if (!path)
        return 0;
    snprintf(path, len + 8, "%.*s_peaks.csv", (int)(len - 4), c->csv_path);
    FILE *fp = fopen(path, "r");
    rd_plot_table t;
    size_t n = 0;
    if (fp) {
        fclose(fp);
        rd_sink quiet = {0};
        if (rd_plot_table_read(&t, path, &quiet) == RD_OK) {
            int sc = rd_plot_col_find(&t, "speed"), ac = rd_plot_col_find(&t, "amplitude");
            *x = malloc((t.nrow + 1) * sizeof(double));
            *y = malloc((t.nrow + 1) * sizeof(double));
            if (sc >= 0 && ac >= 0 && t.col[sc].v && t.col[ac].v && *x && *y) {
                const char *shown;
                double xs = rd_plot_disp_scale(c->opts, "rad/s", 0.0, &shown);
                double ys = rd_plot_cols_scale(c, amp, namp, &shown);
                for (size_t r = 0; r < t.nrow; r++) {
                    (*x)[n] = t.col[sc].v[r] * xs;
                    (*y)[n++] = t.col[ac].v[r] * ys;
                }
            }
            rd_plot_table_free(&t);
        }
    }
    free(path);
    return n;
}

/* The Bode panels (amplitude with the refined peaks' markers, phase lag) of
 * the signals amp, ph of c's table; lines through NAME_curve.csv when it is
 * there, so that the drawn maximum is the refined one, not the grid's. */
static int bode(rd_plot_ctx *c, const int *amp, const int *ph, size_t n)
{
    rd_plot_table curve;
    int camp[MAX_SIGNALS], cph[MAX_SIGNALS];
    bool have = rd_plot_unbalance_curve(c, amp, ph, n, &curve, camp, cph);
    rd_plot_ctx cc = *c;
    if (have) {
        cc.t = &curve;
        amp = camp;
        ph = cph;
    }
    rd_plot_fig fig;
    char title[RD_PLOT_LABEL_MAX];
    int rc = rd_plot_open_fig(c, &fig, NULL, 1, 2);
    if (rc == RD_OK) {
        rd_plot_title(c,
                      have ? "unbalance response (Bode; refined at the peaks)"
                           : "unbalance response (Bode)",
                      title, sizeof(title));
        int sc = rd_plot_col_find(cc.t, "speed");
        rd_plot_panel_spec p = {.xcol = sc, .ycols = amp, .nyc = n, .style = RD_PLOT_LINE};
        p.ax.title = title;
        double *px, *py;
        size_t npk = refined_peaks(&cc, amp, n, &px, &py);
        rd_plot_series pk = {px, py, npk, "refined peaks", RD_PLOT_POINTS, 1};
        p.extra = npk ? &pk : NULL;
        p.nextra = npk ? 1 : 0;
        p.ax.legend = npk > 0;
        rc = rd_plot_cols_panel(&cc, &fig, &p);
        free(px);
        free(py);
        p.extra = NULL;
        p.nextra = 0;
        p.ax.legend = false;
        if (rc == RD_OK) {
            p.ycols = ph;
            p.ax.title = NULL;
            p.ax.ylabel = "phase lag [deg]";
            rc = rd_plot_cols_panel(&cc, &fig, &p);
        }
        rc = finish(c, &fig, rc);
    }
    if (have)
        rd_plot_table_free(&curve);
    return rc;
}

int rd_plot_draw_unbalance(rd_plot_ctx *c)
{
    int sc = rd_plot_col_need(c->t, "speed");
    int amp[MAX_SIGNALS], ph[MAX_SIGNALS];
    size_t n = unbalance_signals(c->t, amp, ph);
    if (sc < 0 || n == 0) {
        if (n == 0)
            rd_plot_table_msg(c->t, RD_SEV_ERROR, "no SIGNAL.amplitude / SIGNAL.phase column pair");
        return RD_EINVAL;
    }
    int rc = bode(c, amp, ph, n);
    return rc == RD_OK ? rd_plot_unbalance_polar(c, amp, ph, n) : rc;
}

/* ---- mrd characteristics ------------------------------------------------ */

static size_t distinct(const rd_plot_table *t, int col)
{
    rd_plot_rows *g = NULL;
    size_t ng = 0;
    if (rd_plot_group(t, &col, 1, &g, &ng) != RD_OK)
        return 0;
    rd_plot_rows_free(g, ng);
    return ng;
}

int rd_plot_draw_mrd(rd_plot_ctx *c)
{
    int ic = rd_plot_col_need(c->t, "current"), ec = rd_plot_col_need(c->t, "eccentricity_ratio");
    if (ic < 0 || ec < 0)
        return RD_EINVAL;
    /* Abscissa: whichever of current / eccentricity ratio varies more; one
     * curve per value of the other. */
    bool by_current = distinct(c->t, ic) >= distinct(c->t, ec);
    int xc = by_current ? ic : ec, kc = by_current ? ec : ic;
    static const char *const panels[4][2] = {
        {"p_max", NULL}, {"core_fraction", "full_core_fraction"}, {"K_eq", NULL}, {"C_eq", NULL}};
    rd_plot_rows *g = NULL;
    size_t ng = 0;
    int rc = rd_plot_group(c->t, &kc, 1, &g, &ng);
    rd_plot_fig fig;
    if (rc == RD_OK)
        rc = rd_plot_open_fig(c, &fig, NULL, 2, 2);
    if (rc != RD_OK) {
        rd_plot_rows_free(g, ng);
        return rc;
    }
    char title[RD_PLOT_LABEL_MAX];
    rd_plot_title(c, "MR damper characteristics", title, sizeof(title));
    for (int k = 0; k < 4 && rc == RD_OK; k++) {
        int ys[2];
        size_t ny = 0;
        for (int j = 0; j < 2; j++) {
            int col = panels[k][j] ? rd_plot_col_find(c->t, panels[k][j]) : -1;
            if (col >= 0 && c->t->col[col].v)
                ys[ny++] = col;
        }
        rd_plot_panel_spec p = {.xcol = xc,
                                .ycols = ys,
                                .nyc = ny,
                                .groups = g,
                                .ng = ng,
                                .keys = &kc,
                                .nkeys = 1,
                                .style = RD_PLOT_LINE_POINTS};
        p.ax.title = k == 0 ? title : NULL;
        if (ny == 2 && ng > 1)
            p.ax.ylabel = "core fraction (dashed: full core)";
        rc = rd_plot_cols_panel(c, &fig, &p);
    }
    rd_plot_rows_free(g, ng);
    return finish(c, &fig, rc);
}

/* Columns before `name` (the case keys of MRD distributions). */
static size_t keys_before(const rd_plot_table *t, const char *name, int *keys)
{
    int end = rd_plot_col_find(t, name);
    size_t n = 0;
    for (int k = 0; k < end; k++)
        keys[n++] = k;
    return n;
}

int rd_plot_draw_midplane(rd_plot_ctx *c)
{
    int tc = rd_plot_col_need(c->t, "theta"), pc = rd_plot_col_need(c->t, "p");
    if (tc < 0 || pc < 0)
        return RD_EINVAL;
    int keys[16];
    size_t nk = keys_before(c->t, "theta", keys);
    nk = nk > 16 ? 16 : nk;
    rd_plot_rows *g = NULL;
    size_t ng = 0;
    int rc = nk ? rd_plot_group(c->t, keys, nk, &g, &ng) : RD_OK;
    if (rc != RD_OK)
        return rc;
    rd_plot_panel_spec p = {.xcol = tc,
                            .ycols = &pc,
                            .nyc = 1,
                            .groups = g,
                            .ng = ng,
                            .keys = keys,
                            .nkeys = nk,
                            .style = RD_PLOT_LINE};
    rc = rd_plot_single(c, NULL, &p, "film pressure at the midplane");
    rd_plot_rows_free(g, ng);
    return rc;
}

int rd_plot_draw_yield_surface(rd_plot_ctx *c)
{
    int zc = rd_plot_col_need(c->t, "z"), lo = rd_plot_col_need(c->t, "y_lower");
    int hi = rd_plot_col_need(c->t, "y_upper");
    if (zc < 0 || lo < 0 || hi < 0)
        return RD_EINVAL;
    int keys[16], ys[2] = {lo, hi};
    static const rd_plot_style styles[2] = {RD_PLOT_LINE, RD_PLOT_DASHED};
    size_t nk = keys_before(c->t, "z", keys);
    nk = nk > 16 ? 16 : nk;
    rd_plot_rows *g = NULL;
    size_t ng = 0;
    int rc = nk ? rd_plot_group(c->t, keys, nk, &g, &ng) : RD_OK;
    if (rc != RD_OK)
        return rc;
    rd_plot_panel_spec p = {.xcol = zc,
                            .ycols = ys,
                            .nyc = 2,
                            .groups = g,
                            .ng = ng,
                            .keys = keys,
                            .nkeys = nk,
                            .col_style = styles};
    char yl[RD_PLOT_LABEL_MAX];
    const char *shown;
    rd_plot_cols_scale(c, ys, 2, &shown);
    snprintf(yl, sizeof(yl), "y [%s] (solid: lower, dashed: upper)", shown);
    p.ax.ylabel = yl;
    rc = rd_plot_single(c, NULL, &p, "yield surfaces across the film");
    rd_plot_rows_free(g, ng);
    return rc;
}

/* ---- parameter sweep ---------------------------------------------------- */

#define GRID_NX 2 /* panels of a parameter sweep page: 2 x 3, each 500 x 250 px */
#define GRID_NY 3

/* One panel per y column against column 0 on pages of GRID_NX x GRID_NY
 * (BASE, BASE_2, ...); one to three columns: stacked on one page. */
static int psweep_pages(rd_plot_ctx *c, const int *ys, size_t ny)
{
    rd_plot_panel_spec p = {.xcol = 0, .style = RD_PLOT_LINE_POINTS};
    if (ny <= GRID_NY)
        return rd_plot_stacked(c, &p, ys, ny, "parameter sweep");
    const size_t per = GRID_NX * GRID_NY;
    int rc = RD_OK;
    char title[RD_PLOT_LABEL_MAX], suffix[32];
    for (size_t first = 0; rc == RD_OK && first < ny; first += per) {
        rd_plot_fig fig;
        snprintf(suffix, sizeof(suffix), "%zu", first / per + 1);
        rc = rd_plot_open_fig(c, &fig, first ? suffix : NULL, GRID_NX, GRID_NY);
        if (rc != RD_OK)
            return rc;
        snprintf(suffix, sizeof(suffix), "parameter sweep (%zu/%zu)", first / per + 1,
                 (ny + per - 1) / per);
        rd_plot_title(c, suffix, title, sizeof(title));
        for (size_t k = first; rc == RD_OK && k < ny && k < first + per; k++) {
            p.ycols = &ys[k];
            p.nyc = 1;
            p.ax.title = k == first ? title : NULL;
            rc = rd_plot_cols_panel(c, &fig, &p);
        }
        rc = finish(c, &fig, rc);
    }
    return rc;
}

int rd_plot_draw_parameter_sweep(rd_plot_ctx *c)
{
    if (!c->t->col[0].v) {
        rd_plot_table_msg(c->t, RD_SEV_ERROR, "the first column (the parameter) must be numeric");
        return RD_EINVAL;
    }
    int *ys = malloc((c->t->ncol + 1) * sizeof(int));
    if (!ys)
        return RD_ENOMEM;
    /* Every numeric result column (docs/plots.md); a sweep wrapped in a
     * parameter sweep has omega_c and A_Pc vs the parameter (the paper's
     * Fig. 12) first, then the rest in file order. */
    int ws = rd_plot_col_find(c->t, "peak_speed"), wa = rd_plot_col_find(c->t, "peak_amplitude");
    size_t ny = 0;
    for (int k = 0; k < 2; k++) {
        int col = k ? wa : ws;
        if (col > 0 && c->t->col[col].v && !c->t->col[col].deselected)
            ys[ny++] = col;
    }
    const char *const skip[] = {c->t->col[0].name, "peak_speed", "peak_amplitude"};
    ny += rd_plot_numeric_cols(c->t, skip, 3, ys + ny);
    int rc = ny ? psweep_pages(c, ys, ny) : RD_EINVAL;
    if (!ny)
        rd_plot_table_msg(c->t, RD_SEV_ERROR, "no result columns to plot");
    free(ys);
    return rc;
}
