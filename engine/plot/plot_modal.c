/* plot_modal.c - figures of modal analyses (schema §7 `modal`): the Campbell
 * diagram with the 1x line and forward critical speeds, frequencies and
 * damping ratios vs speed, and mode shapes along the shaft axis.
 */
#include "plot/plot_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

#define MAX_TRACKS 40 /* Campbell curves drawn; more tracks are left out with a note */
#define MAX_MODE_PANELS 8

/* Majority whirl of a track: 'f' forward, 'b' backward, 'm' mixed/unknown. */
static char track_whirl(const rd_plot_table *t, int wc, const rd_plot_rows *g)
{
    size_t nf = 0, nb = 0;
    for (size_t i = 0; wc >= 0 && i < g->n; i++) {
        const char *w = rd_csv_cell(&t->csv, g->row[i], (size_t)wc);
        nf += strcmp(w, "forward") == 0;
        nb += strcmp(w, "backward") == 0;
    }
    return 2 * nf > g->n ? 'f' : 2 * nb > g->n ? 'b' : 'm';
}

/* Forward 1x crossings f(Ω) = Ω of one track, linear between samples (the
 * resolution of the speed grid; summary.json holds the refined values). */
static size_t crossings(const double *x, const double *y, size_t n, double *cx, size_t cap)
{
    size_t m = 0;
    for (size_t i = 1; i < n && m < cap; i++) {
        double d0 = y[i - 1] - x[i - 1], d1 = y[i] - x[i];
        if (!isfinite(d0) || !isfinite(d1) || d0 * d1 > 0.0 || d0 == d1)
            continue;
        double s = d0 / (d0 - d1);
        cx[m++] = x[i - 1] + s * (x[i] - x[i - 1]);
    }
    return m;
}

typedef struct campbell_buf {
    rd_plot_series s[MAX_TRACKS + 2];
    char label[MAX_TRACKS][64];
    double *xy[2 * MAX_TRACKS];
    double line_x[2], line_y[2];
    double *crit;
    size_t ns, ncrit;
} campbell_buf;

static const char *ordinal(int k)
{
    static const char *const name[] = {"1st", "2nd", "3rd", "4th",  "5th",  "6th",
                                       "7th", "8th", "9th", "10th", "11th", "12th"};
    return k >= 1 && k <= 12 ? name[k - 1] : "higher";
}

/* Rank of track g among the tracks of the same whirl, by frequency at the
 * lowest speed of the file (1 = lowest): the k-th forward / backward mode. */
static int track_rank(const rd_plot_table *t, int wc, const double *y, const rd_plot_rows *g,
                      size_t ig, size_t ng)
{
    char w = track_whirl(t, wc, &g[ig]);
    double f0 = y[g[ig].row[0]];
    int rank = 1;
    for (size_t k = 0; k < ng && k < MAX_TRACKS; k++)
        if (k != ig && track_whirl(t, wc, &g[k]) == w &&
            (y[g[k].row[0]] < f0 || (y[g[k].row[0]] == f0 && k < ig)))
            rank++;
    return rank;
}

static int campbell_track(const rd_plot_ctx *c, campbell_buf *b, const double *x, const double *y,
                          const rd_plot_rows *g, int wc, int rank)
{
    size_t k = b->ns;
    double *gx = malloc((g->n + 1) * sizeof(double)), *gy = malloc((g->n + 1) * sizeof(double));
    b->xy[2 * k] = gx;
    b->xy[2 * k + 1] = gy;
    if (!gx || !gy)
        return RD_ENOMEM;
    rd_plot_gather(x, g, gx);
    rd_plot_gather(y, g, gy);
    char w = track_whirl(c->t, wc, g);
    /* named by mode: the k-th forward or backward whirl mode by frequency at
     * the lowest speed (the track number of the CSV is only an index) */
    snprintf(b->label[k], sizeof(b->label[k]), "%s %s", ordinal(rank),
             w == 'f'   ? "forward"
             : w == 'b' ? "backward"
                        : "mode (mixed whirl)");
    b->s[k] = (rd_plot_series){
        gx, gy, g->n, b->label[k], w == 'b' ? RD_PLOT_DASHED : RD_PLOT_LINE, (int)(k % 8) + 1};
    if (w == 'f')
        b->ncrit += crossings(gx, gy, g->n, b->crit + b->ncrit, c->t->nrow - b->ncrit);
    b->ns++;
    return RD_OK;
}

static int campbell_draw(rd_plot_ctx *c, campbell_buf *b, const char *xl, const char *yl)
{
    char title[RD_PLOT_LABEL_MAX];
    rd_plot_fig fig;
    int rc = rd_plot_open_fig(c, &fig, NULL, 1, 1);
    if (rc != RD_OK)
        return rc;
    rd_plot_title(c, "Campbell diagram", title, sizeof(title));
    rd_plot_axes ax = {xl, yl, title, false, false, false, true};
    rc = rd_plot_fig_panel(&fig, &ax, b->s, b->ns);
    if (rc != RD_OK && rc != RD_EINVAL) {
        rd_plot_fig_abort(&fig);
        return rc;
    }
    return rd_plot_close_fig(c, &fig);
}

/* The refined critical speeds of NAME_peaks.csv (an_modal.c) beside
 * NAME_campbell.csv, into crit (display units, at most cap); 0 when there is
 * no such file (a Campbell CSV plotted by itself). */
static size_t refined_criticals(const rd_plot_ctx *c, double *crit, size_t cap)
{
    static const char tail[] = "_campbell.csv";
    size_t len = c->csv_path ? strlen(c->csv_path) : 0, lt = sizeof(tail) - 1, n = 0;
    if (len <= lt || strcmp(c->csv_path + len - lt, tail) != 0)
        return 0;
    char *path = malloc(len + 1);
    if (!path)
        return 0;
    snprintf(path, len + 1, "%.*s_peaks.csv", (int)(len - lt), c->csv_path);
    FILE *fp = fopen(path, "r");
    rd_plot_table t;
    rd_sink quiet = {0};
    if (fp && (fclose(fp), rd_plot_table_read(&t, path, &quiet) == RD_OK)) {
        int sc = rd_plot_col_find(&t, "speed");
        const char *shown;
        double xs = rd_plot_disp_scale(c->opts, "rad/s", 0.0, &shown);
        for (size_t r = 0; sc >= 0 && t.col[sc].v && r < t.nrow && n < cap; r++)
            crit[n++] = t.col[sc].v[r] * xs;
        rd_plot_table_free(&t);
    }
    free(path);
    return n;
}

int rd_plot_draw_campbell(rd_plot_ctx *c)
{
    int sc = rd_plot_col_need(c->t, "speed"), fc = rd_plot_col_need(c->t, "frequency");
    int tc = rd_plot_col_find(c->t, "track"), wc = rd_plot_col_find(c->t, "whirl");
    if (tc < 0)
        rd_plot_table_msg(c->t, RD_SEV_ERROR, "no column 'track'");
    if (sc < 0 || fc < 0 || tc < 0)
        return RD_EINVAL;
    char xl[RD_PLOT_LABEL_MAX], yl[RD_PLOT_LABEL_MAX];
    campbell_buf *b = calloc(1, sizeof(*b));
    double *x = rd_plot_col_disp(c, sc, xl), *y = rd_plot_col_disp(c, fc, yl);
    rd_plot_rows *g = NULL;
    size_t ng = 0;
    int rc = b && x && y ? rd_plot_group(c->t, &tc, 1, &g, &ng) : RD_ENOMEM;
    if (rc == RD_OK && !(b->crit = malloc((c->t->nrow + 1) * sizeof(double))))
        rc = RD_ENOMEM;
    if (rc == RD_OK && ng > MAX_TRACKS)
        rd_plot_table_msg(c->t, RD_SEV_NOTE, "only the first %d of %zu tracks are drawn",
                          MAX_TRACKS, ng);
    for (size_t k = 0; rc == RD_OK && k < ng && k < MAX_TRACKS; k++)
        rc = campbell_track(c, b, x, y, &g[k], wc, track_rank(c->t, wc, y, g, k, ng));
    if (rc == RD_OK) {
        /* 1x line: frequency = speed; both columns are rad/s, shown in the same unit. */
        double lo = INFINITY, hi = -INFINITY;
        for (size_t r = 0; r < c->t->nrow; r++)
            if (isfinite(x[r]))
                lo = fmin(lo, x[r]), hi = fmax(hi, x[r]);
        b->line_x[0] = b->line_y[0] = lo;
        b->line_x[1] = b->line_y[1] = hi;
        b->s[b->ns++] = (rd_plot_series){b->line_x, b->line_y, 2, "1x", RD_PLOT_DASHED, 9};
        /* the modal analysis's refined values when they are beside the CSV, else the
         * crossings of the grid's tracks */
        size_t nref = refined_criticals(c, b->crit, c->t->nrow);
        if (nref)
            b->ncrit = nref;
        if (b->ncrit)
            b->s[b->ns++] = (rd_plot_series){
                b->crit,        b->crit,
                b->ncrit,       nref ? "critical speeds (refined)" : "forward critical speeds",
                RD_PLOT_POINTS, 8};
        rc = campbell_draw(c, b, xl, yl);
    }
    if (b) {
        for (size_t k = 0; k < 2 * MAX_TRACKS; k++)
            free(b->xy[k]);
        free(b->crit);
    }
    free(b);
    free(x);
    free(y);
    rd_plot_rows_free(g, ng);
    return rc;
}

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
