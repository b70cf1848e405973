/* plot_modal.c - figures of modal analyses (schema §7 `modal`): frequencies
 * and damping ratios vs speed, and mode shapes along the shaft axis (the
 * Campbell diagram is in plot_campbell.c).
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

/* ---- modes: shapes along z at the first speed of the file ---------------- */

static int mode_panels(rd_plot_ctx *c, rd_plot_rows *g, size_t ng, const int *keys, const int *ys)
{
    const char *speed0 = rd_csv_cell(&c->t->csv, 0, (size_t)keys[0]);
    size_t use[MAX_MODE_PANELS], n = 0;
    for (size_t k = 0; k < ng && n < MAX_MODE_PANELS; k++)
        if (strcmp(rd_csv_cell(&c->t->csv, g[k].row[0], (size_t)keys[0]), speed0) == 0)
            use[n++] = k;
    rd_plot_fig fig;
    int rc = rd_plot_open_fig(c, &fig, NULL, n > 1 ? 2 : 1, (int)((n + 1) / 2));
    for (size_t i = 0; rc == RD_OK && i < n; i++) {
        char what[RD_PLOT_LABEL_MAX], title[RD_PLOT_LABEL_MAX];
        rd_plot_group_label(c, keys, 2, g[use[i]].row[0], what, sizeof(what));
        rd_plot_title(c, what, title, sizeof(title));
        rd_plot_panel_spec p = {.xcol = keys[2],
                                .ycols = ys,
                                .nyc = 4,
                                .groups = &g[use[i]],
                                .ng = 1,
                                .style = RD_PLOT_LINE_POINTS};
        p.ax.title = title;
        p.ax.ylabel = "mode shape (normalised)";
        rc = rd_plot_cols_panel(c, &fig, &p);
        if (rc != RD_OK)
            rd_plot_fig_abort(&fig);
    }
    return rc == RD_OK ? rd_plot_close_fig(c, &fig) : rc;
}

int rd_plot_draw_modes(rd_plot_ctx *c)
{
    static const char *const yn[4] = {"x_re", "x_im", "y_re", "y_im"};
    int keys[3] = {rd_plot_col_need(c->t, "speed"), rd_plot_col_find(c->t, "mode"),
                   rd_plot_col_need(c->t, "z")};
    int ys[4];
    bool ok = keys[0] >= 0 && keys[1] >= 0 && keys[2] >= 0;
    for (int k = 0; k < 4; k++)
        ok = (ys[k] = rd_plot_col_need(c->t, yn[k])) >= 0 && ok;
    if (!ok)
        return RD_EINVAL;
    rd_plot_rows *g = NULL;
    size_t ng = 0;
    int rc = rd_plot_group(c->t, keys, 2, &g, &ng);
    if (rc == RD_OK)
        rc = mode_panels(c, g, ng, keys, ys);
    rd_plot_rows_free(g, ng);
    return rc;
}
