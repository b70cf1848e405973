/* plot_modal.c - figures of modal analyses (schema §7 `modal`): frequencies
 * and damping ratios vs speed, and mode shapes along the shaft axis (the
 * Campbell diagram is in plot_campbell.c): per speed of the file, each mode's
 * whirl orbit along the shaft, titled with its frequency, whirl and log dec.
 */
#include "plot/plot_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

#define MAX_MODE_PANELS 8

/* ---- modal: frequency and damping vs speed, one curve per mode rank ---- */

int rd_plot_draw_modal(rd_plot_ctx *c)
{
    int sc = rd_plot_col_need(c->t, "speed"), fc = rd_plot_col_need(c->t, "frequency");
    int mc = rd_plot_col_find(c->t, "mode"), dc = rd_plot_col_find(c->t, "damping_ratio");
    if (sc < 0 || fc < 0 || mc < 0)
        return RD_EINVAL;
    rd_plot_rows *g = NULL;
    size_t ng = 0;
    int rc = rd_plot_group(c->t, &mc, 1, &g, &ng);
    if (rc != RD_OK)
        return rc;
    bool damp = dc >= 0 && c->t->col[dc].v;
    rd_plot_fig fig;
    char title[RD_PLOT_LABEL_MAX];
    rc = rd_plot_open_fig(c, &fig, NULL, 1, damp ? 2 : 1);
    if (rc == RD_OK) {
        rd_plot_title(c, "natural frequencies vs speed", title, sizeof(title));
        rd_plot_panel_spec p = {.xcol = sc,
                                .ycols = &fc,
                                .nyc = 1,
                                .groups = g,
                                .ng = ng,
                                .keys = &mc,
                                .nkeys = 1,
                                .style = RD_PLOT_LINE_POINTS};
        p.ax.title = title;
        rc = rd_plot_cols_panel(c, &fig, &p);
        if (rc == RD_OK && damp) {
            p.ycols = &dc;
            p.ax.title = NULL;
            rc = rd_plot_cols_panel(c, &fig, &p);
        }
        if (rc == RD_OK)
            rc = rd_plot_close_fig(c, &fig);
        else
            rd_plot_fig_abort(&fig);
    }
    rd_plot_rows_free(g, ng);
    return rc;
}

/* ---- modes: shapes along z, a figure per speed of the file ---------------- */

#define MODES_PER_FIG 4 /* stacked panels a page: a shaft's shape is wide */
#define MAX_SHAPE_SPEEDS 8

/* The whirl orbit of a station from the phasors X = x_re + i x_im,
 * Y = y_re + i y_im of x(t) = Re(X e^{i w t}), y(t) likewise: x + i y =
 * F e^{i w t} + B e^{-i w t} with |F| = |X + iY| / 2 (forward) and |B| =
 * |X - iY| / 2 (backward); the ellipse's semi-major axis is |F| + |B|, its
 * semi-minor |F| - |B| (signed: > 0 forward whirl, < 0 backward). */
static void whirl_axes(double xr, double xi, double yr, double yi, double *a, double *b)
{
    double f = 0.5 * hypot(xr - yi, xi + yr), bk = 0.5 * hypot(xr + yi, xi - yr);
    *a = f + bk;
    *b = f - bk;
}

typedef struct modes_cols {
    int speed, mode, z, ys[4];
    int freq, logdec, whirl; /* -1 when the file has none (before shapes_at) */
} modes_cols;

/* "mode K at W rad/s: F rad/s, forward, log dec L" of the group's first row. */
static void mode_title(const rd_plot_ctx *c, const modes_cols *mc, size_t row, bool first,
                       char *out, size_t len)
{
    const rd_plot_table *t = c->t;
    const char *su;
    double ws = rd_plot_disp_scale(c->opts, "rad/s", 0.0, &su);
    char what[RD_PLOT_LABEL_MAX];
    int n =
        snprintf(what, sizeof(what), "mode %s at %.4g %s",
                 rd_csv_cell(&t->csv, row, (size_t)mc->mode), t->col[mc->speed].v[row] * ws, su);
    if (mc->freq >= 0 && n > 0 && (size_t)n < sizeof(what))
        n += snprintf(what + n, sizeof(what) - (size_t)n, ": %.4g %s", t->col[mc->freq].v[row] * ws,
                      su);
    if (mc->whirl >= 0 && n > 0 && (size_t)n < sizeof(what))
        n += snprintf(what + n, sizeof(what) - (size_t)n, ", %s",
                      rd_csv_cell(&t->csv, row, (size_t)mc->whirl));
    if (mc->logdec >= 0 && n > 0 && (size_t)n < sizeof(what))
        snprintf(what + n, sizeof(what) - (size_t)n, ", log dec %.3g", t->col[mc->logdec].v[row]);
    if (first)
        rd_plot_title(c, what, out, len);
    else
        snprintf(out, len, "%s", what);
}

/* One panel: the semi-major axis (line) and signed semi-minor axis (markers)
 * of the whirl orbit along z, normalised by the largest semi-major axis. */
static int shape_panel(rd_plot_ctx *c, rd_plot_fig *fig, const modes_cols *mc,
                       const rd_plot_rows *g, const char *title)
{
    const rd_plot_table *t = c->t;
    double *z = malloc((g->n + 1) * sizeof(double)), *a = malloc((g->n + 1) * sizeof(double)),
           *b = malloc((g->n + 1) * sizeof(double));
    char zl[RD_PLOT_LABEL_MAX];
    const char *shown;
    double zs =
        rd_plot_disp_scale(c->opts, t->col[mc->z].unit, rd_plot_col_maxabs(t, mc->z), &shown);
    snprintf(zl, sizeof(zl), "%s [%s]", t->col[mc->z].name, shown);
    int rc = z && a && b ? RD_OK : RD_ENOMEM;
    double top = 0;
    for (size_t i = 0; rc == RD_OK && i < g->n; i++) {
        size_t r = g->row[i];
        z[i] = t->col[mc->z].v[r] * zs;
        whirl_axes(t->col[mc->ys[0]].v[r], t->col[mc->ys[1]].v[r], t->col[mc->ys[2]].v[r],
                   t->col[mc->ys[3]].v[r], &a[i], &b[i]);
        top = isfinite(a[i]) ? fmax(top, a[i]) : top;
    }
    for (size_t i = 0; rc == RD_OK && top > 0 && i < g->n; i++) {
        a[i] /= top;
        b[i] /= top;
    }
    if (rc == RD_OK) {
        /* the semi-minor axis as markers: on a circular whirl it equals the
         * semi-major axis, and markers on the line leave both visible */
        rd_plot_series s[2] = {
            {z, a, g->n, "orbit semi-major axis", RD_PLOT_LINE, 1},
            {z, b, g->n, "semi-minor axis (> 0: forward whirl)", RD_PLOT_POINTS, 2}};
        rd_plot_axes ax = {
            .xlabel = zl, .ylabel = "mode shape (normalised)", .title = title, .legend = true};
        rc = rd_plot_fig_panel(fig, &ax, s, 2);
        rc = rc == RD_EINVAL ? RD_OK : rc;
    }
    free(z);
    free(a);
    free(b);
    return rc;
}

/* The figures of the groups use[0..n) (the modes at one speed), MODES_PER_FIG
 * a page, numbered on from *fig_no. */
static int speed_figures(rd_plot_ctx *c, const modes_cols *mc, const rd_plot_rows *g,
                         const size_t *use, size_t n, int *fig_no)
{
    int rc = RD_OK;
    for (size_t first = 0; rc == RD_OK && first < n; first += MODES_PER_FIG) {
        size_t m = n - first < MODES_PER_FIG ? n - first : MODES_PER_FIG;
        char suffix[32];
        snprintf(suffix, sizeof(suffix), "%d", *fig_no + 1);
        rd_plot_fig fig;
        rc = rd_plot_open_fig(c, &fig, *fig_no ? suffix : NULL, 1, (int)m);
        if (rc != RD_OK)
            return rc;
        (*fig_no)++;
        for (size_t i = 0; rc == RD_OK && i < m; i++) {
            char title[2 * RD_PLOT_LABEL_MAX];
            mode_title(c, mc, g[use[first + i]].row[0], i == 0, title, sizeof(title));
            rc = shape_panel(c, &fig, mc, &g[use[first + i]], title);
        }
        if (rc != RD_OK) {
            rd_plot_fig_abort(&fig);
            return rc;
        }
        rc = rd_plot_close_fig(c, &fig);
    }
    return rc;
}

int rd_plot_draw_modes(rd_plot_ctx *c)
{
    static const char *const yn[4] = {"x_re", "x_im", "y_re", "y_im"};
    modes_cols mc = {.speed = rd_plot_col_need(c->t, "speed"),
                     .mode = rd_plot_col_find(c->t, "mode"),
                     .z = rd_plot_col_need(c->t, "z"),
                     .freq = rd_plot_col_find(c->t, "frequency"),
                     .logdec = rd_plot_col_find(c->t, "log_dec"),
                     .whirl = rd_plot_col_find(c->t, "whirl")};
    bool ok = mc.speed >= 0 && mc.mode >= 0 && mc.z >= 0;
    for (int k = 0; k < 4; k++)
        ok = (mc.ys[k] = rd_plot_col_need(c->t, yn[k])) >= 0 && ok;
    if (!ok)
        return RD_EINVAL;
    if (mc.freq >= 0 && !c->t->col[mc.freq].v)
        mc.freq = -1;
    if (mc.logdec >= 0 && !c->t->col[mc.logdec].v)
        mc.logdec = -1;
    int keys[2] = {mc.speed, mc.mode};
    rd_plot_rows *g = NULL;
    size_t ng = 0, nsp = 0;
    int rc = rd_plot_group(c->t, keys, 2, &g, &ng), fig_no = 0;
    size_t *use = rc == RD_OK ? malloc((ng + 1) * sizeof(size_t)) : NULL;
    rc = rc == RD_OK && !use ? RD_ENOMEM : rc;
    /* the speeds in file order, the modes of each */
    for (size_t k = 0; rc == RD_OK && k < ng; k++) {
        const char *sp = rd_csv_cell(&c->t->csv, g[k].row[0], (size_t)mc.speed);
        bool seen = false;
        for (size_t q = 0; q < k && !seen; q++)
            seen = strcmp(rd_csv_cell(&c->t->csv, g[q].row[0], (size_t)mc.speed), sp) == 0;
        if (seen)
            continue;
        if (nsp++ == MAX_SHAPE_SPEEDS) {
            rd_plot_table_msg(c->t, RD_SEV_NOTE, "mode shapes drawn at the first %d speeds",
                              MAX_SHAPE_SPEEDS);
            break;
        }
        size_t n = 0;
        for (size_t q = k; q < ng && n < MAX_MODE_PANELS; q++)
            if (strcmp(rd_csv_cell(&c->t->csv, g[q].row[0], (size_t)mc.speed), sp) == 0)
                use[n++] = q;
        rc = speed_figures(c, &mc, g, use, n, &fig_no);
    }
    free(use);
    rd_plot_rows_free(g, ng);
    return rc;
}
