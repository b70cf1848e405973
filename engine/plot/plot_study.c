/* plot_study.c - the figures of a study table (analyses/study_table.h):
 * columns point, the inputs, status, the results, message. Per numeric
 * result one figure BASE_RESULT: the result against each input (markers),
 * then its histogram over the points (sqrt(n) bins, 5 to 30). */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"
#include "plot/plot_impl.h"

static int histogram(rd_plot_fig *fig, const double *y, size_t n, const char *label)
{
    double lo = INFINITY, hi = -INFINITY;
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(y[i])) {
            lo = y[i] < lo ? y[i] : lo;
            hi = y[i] > hi ? y[i] : hi;
            m++;
        }
    if (m == 0)
        return RD_EINVAL;
    size_t nb = (size_t)ceil(sqrt((double)m));
    nb = nb < 5 ? 5 : nb > 30 ? 30 : nb;
    if (hi <= lo) { /* all equal: one bin around the value */
        double w = lo != 0 ? fabs(lo) * 1e-3 : 1e-12;
        lo -= w;
        hi += w;
    }
    double *cnt = calloc(nb, sizeof(*cnt)), *xs = malloc((2 * nb + 2) * sizeof(*xs)),
           *ys = malloc((2 * nb + 2) * sizeof(*ys));
    int rc = cnt && xs && ys ? RD_OK : RD_ENOMEM;
    if (rc == RD_OK) {
        double w = (hi - lo) / (double)nb;
        for (size_t i = 0; i < n; i++)
            if (isfinite(y[i])) {
                size_t b = (size_t)((y[i] - lo) / w);
                cnt[b < nb ? b : nb - 1] += 1;
            }
        /* the outline of the bars as one step line from 0 to 0 */
        size_t k = 0;
        xs[k] = lo;
        ys[k++] = 0;
        for (size_t b = 0; b < nb; b++) {
            xs[k] = lo + (double)b * w;
            ys[k++] = cnt[b];
            xs[k] = lo + (double)(b + 1) * w;
            ys[k++] = cnt[b];
        }
        xs[k] = hi;
        ys[k++] = 0;
        rd_plot_series s = {.x = xs, .y = ys, .n = k, .style = RD_PLOT_LINE};
        rd_plot_axes ax = {.xlabel = label, .ylabel = "points", .title = "histogram"};
        rc = rd_plot_fig_panel(fig, &ax, &s, 1);
    }
    free(cnt);
    free(xs);
    free(ys);
    return rc;
}

/* The figure of result column r against the inputs 1..ninp. */
static int result_figure(rd_plot_ctx *c, int r, int ninp)
{
    char ylab[RD_PLOT_LABEL_MAX], xlab[RD_PLOT_LABEL_MAX], title[RD_PLOT_LABEL_MAX];
    double *y = rd_plot_col_disp(c, r, ylab);
    if (!y)
        return RD_ENOMEM;
    int np = ninp + 1, nx = np < 2 ? np : 2, ny = (np + nx - 1) / nx;
    rd_plot_fig fig;
    int rc = rd_plot_open_fig(c, &fig, c->t->col[r].name, nx, ny);
    bool opened = rc == RD_OK;
    for (int j = 1; rc == RD_OK && j <= ninp; j++) {
        double *x = rd_plot_col_disp(c, j, xlab);
        if (!x) {
            rc = RD_ENOMEM;
            break;
        }
        rd_plot_series s = {.x = x, .y = y, .n = c->t->nrow, .style = RD_PLOT_POINTS};
        rd_plot_axes ax = {.xlabel = xlab, .ylabel = ylab};
        if (j == 1) { /* the result's name only: a whole title does not fit a panel */
            snprintf(title, sizeof(title), "%s", c->t->col[r].name);
            ax.title = title;
        }
        rc = rd_plot_fig_panel(&fig, &ax, &s, 1);
        free(x);
        if (rc == RD_EINVAL) /* no finite point: the empty panel keeps the layout */
            rc = RD_OK;
    }
    if (rc == RD_OK) {
        rc = histogram(&fig, y, c->t->nrow, ylab);
        if (rc == RD_EINVAL)
            rc = RD_OK;
    }
    free(y);
    if (!opened)
        return rc;
    if (rc == RD_OK)
        return rd_plot_close_fig(c, &fig);
    rd_plot_fig_abort(&fig);
    return rc;
}

int rd_plot_draw_study(rd_plot_ctx *c)
{
    int st = rd_plot_col_find(c->t, "status");
    if (st < 2 || strcmp(c->t->col[0].name, "point") != 0) {
        rd_plot_table_msg(c->t, RD_SEV_ERROR,
                          "a study table has the columns point, inputs, status, results");
        return RD_EINVAL;
    }
    int rc = RD_OK, drawn = 0;
    for (int r = st + 1; rc == RD_OK && r < (int)c->t->ncol; r++) {
        if (!c->t->col[r].v)
            continue;
        rc = result_figure(c, r, st - 1);
        drawn++;
    }
    if (rc == RD_OK && drawn == 0) {
        rd_plot_table_msg(c->t, RD_SEV_ERROR, "no numeric result columns to plot");
        return RD_EINVAL;
    }
    return rc;
}
