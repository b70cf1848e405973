/* plot_branch.c - the `continuation` and `stability_map` plot kinds
 * (docs/periodic.md §5-6).
 *
 * continuation: amplitude against the continued quantity (the first column),
 * stable parts solid and unstable parts dashed (the `stable` column), and
 * the points of NAME_bifurcations.csv next to the CSV as markers, one legend
 * entry per kind. stability_map: the grid points (speed across, the
 * parameter up) as markers coloured by `class` (stable, or the kind of the
 * critical multiplier where unstable, or no orbit).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"
#include "plot/plot_impl.h"

/* path of NAME_bifurcations.csv for NAME.csv, malloc'd. */
static char *bif_path(const char *csv)
{
    size_t n = strlen(csv);
    const char *dot = n > 4 && strcmp(csv + n - 4, ".csv") == 0 ? csv + n - 4 : csv + n;
    char *p = malloc(n + 32);
    if (p)
        snprintf(p, n + 32, "%.*s_bifurcations.csv", (int)(dot - csv), csv);
    return p;
}

/* Markers of the bifurcations table bt (first column x, `amplitude` y) into
 * s, one series per kind (x, y buffers in xy, 2 * rows); their count. */
static size_t bif_series(const rd_plot_ctx *c, const rd_plot_table *bt, double xs, double ys,
                         rd_plot_series *s, size_t cap, double *xy, char (*labels)[64])
{
    int kc = rd_plot_col_find(bt, "kind"), ac = rd_plot_col_find(bt, "amplitude");
    if (kc < 0 || ac < 0 || !bt->col[0].v || !bt->col[ac].v)
        return 0;
    (void)c;
    size_t ns = 0, used = 0;
    for (size_t r = 0; r < bt->nrow; r++) {
        const char *kind = rd_csv_cell(&bt->csv, r, (size_t)kc);
        bool seen = false;
        for (size_t q = 0; q < r && !seen; q++)
            seen = strcmp(rd_csv_cell(&bt->csv, q, (size_t)kc), kind) == 0;
        if (seen || ns == cap)
            continue;
        snprintf(labels[ns], 64, "%s", kind);
        double *x = xy + used, *y = xy + bt->nrow + used;
        size_t n = 0;
        for (size_t q = r; q < bt->nrow; q++)
            if (strcmp(rd_csv_cell(&bt->csv, q, (size_t)kc), kind) == 0) {
                x[n] = bt->col[0].v[q] * xs;
                y[n] = bt->col[ac].v[q] * ys;
                n++;
            }
        used += n;
        s[ns] = (rd_plot_series){x, y, n, labels[ns], RD_PLOT_POINTS, (int)(3 + ns % 7)};
        ns++;
    }
    return ns;
}

int rd_plot_draw_continuation(rd_plot_ctx *c)
{
    const rd_plot_table *t = c->t;
    int ac = rd_plot_col_need(t, "amplitude"), sc = rd_plot_col_need(t, "stable");
    if (ac < 0 || sc < 0 || !t->col[0].v)
        return RD_EINVAL;
    char xl[RD_PLOT_LABEL_MAX], yl[RD_PLOT_LABEL_MAX], title[RD_PLOT_LABEL_MAX];
    double *x = rd_plot_col_disp(c, 0, xl), *y = rd_plot_col_disp(c, ac, yl);
    const char *shown;
    double xs = rd_plot_disp_scale(c->opts, t->col[0].unit, rd_plot_col_maxabs(t, 0), &shown);
    double ys = rd_plot_disp_scale(c->opts, t->col[ac].unit, rd_plot_col_maxabs(t, ac), &shown);
    rd_plot_table bt = {0};
    char *bp = c->csv_path ? bif_path(c->csv_path) : NULL;
    bool have_b = bp && rd_plot_table_read(&bt, bp, &(rd_sink){0}) == RD_OK;
    size_t nb = have_b ? bt.nrow : 0, cap = t->nrow + 16;
    rd_plot_series *s = malloc(cap * sizeof(*s));
    double *bxy = malloc((2 * nb + 2) * sizeof(double));
    char(*labels)[64] = malloc(8 * sizeof(*labels));
    int rc = x && y && s && bxy && labels ? RD_OK : RD_ENOMEM;
    size_t ns = 0;
    /* runs of equal stability, each sharing its first point with the run before */
    for (size_t r = 0; rc == RD_OK && r < t->nrow;) {
        bool st = t->col[sc].v[r] > 0.5;
        size_t e = r + 1;
        while (e < t->nrow && (t->col[sc].v[e] > 0.5) == st)
            e++;
        size_t b0 = r > 0 ? r - 1 : r;
        bool first = true;
        for (size_t q = 0; q < ns && first; q++)
            first = s[q].style != (st ? RD_PLOT_LINE : RD_PLOT_DASHED);
        s[ns++] = (rd_plot_series){x + b0,
                                   y + b0,
                                   e - b0,
                                   first ? (st ? "stable" : "unstable") : NULL,
                                   st ? RD_PLOT_LINE : RD_PLOT_DASHED,
                                   st ? 1 : 2};
        r = e;
    }
    if (rc == RD_OK && have_b)
        ns += bif_series(c, &bt, xs, ys, s + ns, 8, bxy, labels);
    rd_plot_fig fig;
    if (rc == RD_OK)
        rc = rd_plot_open_fig(c, &fig, NULL, 1, 1);
    if (rc == RD_OK) {
        rd_plot_title(c, "branch of periodic orbits (solid stable, dashed unstable)", title,
                      sizeof title);
        rd_plot_axes ax = {.xlabel = xl, .ylabel = yl, .title = title, .legend = true};
        rc = rd_plot_fig_panel(&fig, &ax, s, ns);
        if (rc == RD_OK)
            rc = rd_plot_close_fig(c, &fig);
        else
            rd_plot_fig_abort(&fig);
    }
    if (have_b)
        rd_plot_table_free(&bt);
    free(bp);
    free(x);
    free(y);
    free(s);
    free(bxy);
    free(labels);
    return rc;
}

int rd_plot_draw_stability_map(rd_plot_ctx *c)
{
    const rd_plot_table *t = c->t;
    int wc = rd_plot_col_need(t, "speed"), kc = rd_plot_col_find(t, "class");
    if (wc < 0 || kc < 0 || !t->col[0].v) {
        rd_plot_table_msg(t, RD_SEV_ERROR, "stability_map needs PARAM, speed and class columns");
        return RD_EINVAL;
    }
    char xl[RD_PLOT_LABEL_MAX], yl[RD_PLOT_LABEL_MAX], title[RD_PLOT_LABEL_MAX];
    double *p = rd_plot_col_disp(c, 0, yl), *w = rd_plot_col_disp(c, wc, xl);
    double *xy = malloc((2 * t->nrow + 2) * sizeof(double));
    rd_plot_series s[8];
    char labels[8][64];
    int rc = p && w && xy ? RD_OK : RD_ENOMEM;
    size_t ns = 0, used = 0;
    for (size_t r = 0; rc == RD_OK && r < t->nrow; r++) {
        const char *cls = rd_csv_cell(&t->csv, r, (size_t)kc);
        bool seen = false;
        for (size_t q = 0; q < r && !seen; q++)
            seen = strcmp(rd_csv_cell(&t->csv, q, (size_t)kc), cls) == 0;
        if (seen || ns == 8)
            continue;
        snprintf(labels[ns], 64, "%s", cls);
        double *x = xy + used, *y = xy + t->nrow + used;
        size_t n = 0;
        for (size_t q = r; q < t->nrow; q++)
            if (strcmp(rd_csv_cell(&t->csv, q, (size_t)kc), cls) == 0) {
                x[n] = w[q];
                y[n] = p[q];
                n++;
            }
        used += n;
        s[ns] = (rd_plot_series){x,
                                 y,
                                 n,
                                 labels[ns],
                                 RD_PLOT_POINTS,
                                 strcmp(cls, "stable") == 0 ? 3 : (int)(4 + ns % 6)};
        ns++;
    }
    rd_plot_fig fig;
    if (rc == RD_OK)
        rc = rd_plot_open_fig(c, &fig, NULL, 1, 1);
    if (rc == RD_OK) {
        rd_plot_title(c, "stability of the period-1 orbit", title, sizeof title);
        rd_plot_axes ax = {.xlabel = xl, .ylabel = yl, .title = title, .legend = true};
        rc = rd_plot_fig_panel(&fig, &ax, s, ns);
        if (rc == RD_OK)
            rc = rd_plot_close_fig(c, &fig);
        else
            rd_plot_fig_abort(&fig);
    }
    free(p);
    free(w);
    free(xy);
    return rc;
}
