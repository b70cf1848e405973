/* plot_field.c - pressure-field maps of an MRD (schema §7 `NAME_field.csv`:
 * case columns, then theta[rad], z[m], p[Pa]): one filled-contour figure per
 * case (current, eccentricity ratio), BASE.EXT, BASE_2.EXT, ...
 */
#include "plot/plot_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

#define MAX_FIELD_FIGS 6 /* maps per CSV; a sweep over many cases keeps the first six */
#define MAX_KEYS 16

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Sorted distinct finite values of v[rows] into out; returns the count. */
static size_t uniq(const double *v, const rd_plot_rows *g, double *out)
{
    size_t n = 0;
    for (size_t i = 0; i < g->n; i++)
        if (isfinite(v[g->row[i]]))
            out[n++] = v[g->row[i]];
    qsort(out, n, sizeof(double), cmp_double);
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (m == 0 || out[i] != out[m - 1])
            out[m++] = out[i];
    return m;
}

static size_t locate(const double *grid, size_t n, double v)
{
    const double *p = bsearch(&v, grid, n, sizeof(double), cmp_double);
    return p ? (size_t)(p - grid) : n;
}

typedef struct field_grid {
    double *th, *z, *p; /* nth, nz, nth * nz: p[i * nz + j] = p(th[i], z[j]) */
    size_t nth, nz;
} field_grid;

/* Scatter the group's rows onto the (theta, z) grid; cells without a row
 * stay NaN (drawn as the lowest level). */
static int grid_fill(const double *th, const double *z, const double *p, const rd_plot_rows *g,
                     field_grid *fg)
{
    fg->th = malloc((g->n + 1) * sizeof(double));
    fg->z = malloc((g->n + 1) * sizeof(double));
    if (!fg->th || !fg->z)
        return RD_ENOMEM;
    fg->nth = uniq(th, g, fg->th);
    fg->nz = uniq(z, g, fg->z);
    fg->p = malloc((fg->nth * fg->nz + 1) * sizeof(double));
    if (!fg->p)
        return RD_ENOMEM;
    for (size_t k = 0; k < fg->nth * fg->nz; k++)
        fg->p[k] = NAN;
    for (size_t r = 0; r < g->n; r++) {
        size_t row = g->row[r];
        size_t i = locate(fg->th, fg->nth, th[row]), j = locate(fg->z, fg->nz, z[row]);
        if (i < fg->nth && j < fg->nz)
            fg->p[i * fg->nz + j] = p[row];
    }
    return RD_OK;
}

static void grid_free(field_grid *fg)
{
    free(fg->th);
    free(fg->z);
    free(fg->p);
    memset(fg, 0, sizeof(*fg));
}

typedef struct field_cols {
    double *th, *z, *p;
    char lth[RD_PLOT_LABEL_MAX], lz[RD_PLOT_LABEL_MAX], lp[RD_PLOT_LABEL_MAX];
    int keys[MAX_KEYS];
    size_t nk;
} field_cols;

static int field_map(rd_plot_ctx *c, const field_cols *fc, const rd_plot_rows *g, size_t idx)
{
    field_grid fg = {0};
    int rc = grid_fill(fc->th, fc->z, fc->p, g, &fg);
    if (rc == RD_OK && (fg.nth < 2 || fg.nz < 2)) {
        rd_plot_table_msg(c->t, RD_SEV_ERROR,
                          "a pressure map needs at least 2 theta and 2 z values");
        rc = RD_EINVAL;
    }
    char suffix[32], what[RD_PLOT_LABEL_MAX], title[2 * RD_PLOT_LABEL_MAX];
    rd_plot_fig fig;
    if (rc == RD_OK) {
        snprintf(suffix, sizeof(suffix), "%zu", idx + 1);
        rc = rd_plot_open_fig(c, &fig, idx ? suffix : NULL, 1, 1);
    }
    if (rc == RD_OK) {
        what[0] = '\0';
        if (fc->nk)
            rd_plot_group_label(c, fc->keys, fc->nk, g->row[0], what, sizeof(what));
        char head[RD_PLOT_LABEL_MAX + 16];
        snprintf(head, sizeof(head), "film pressure%s%s", *what ? ", " : "", what);
        rd_plot_title(c, head, title, sizeof(title));
        rd_plot_axes ax = {fc->lth, fc->lz, title, false, false, false, false};
        rc = rd_plot_fig_contour(&fig, &ax, fg.th, fg.nth, fg.z, fg.nz, fg.p, fc->lp);
        if (rc == RD_OK)
            rc = rd_plot_close_fig(c, &fig);
        else
            rd_plot_fig_abort(&fig);
    }
    grid_free(&fg);
    return rc;
}

int rd_plot_draw_field(rd_plot_ctx *c)
{
    int tc = rd_plot_col_need(c->t, "theta"), zc = rd_plot_col_need(c->t, "z");
    int pc = rd_plot_col_need(c->t, "p");
    if (tc < 0 || zc < 0 || pc < 0)
        return RD_EINVAL;
    field_cols fc = {0};
    for (int k = 0; k < tc && fc.nk < MAX_KEYS; k++)
        fc.keys[fc.nk++] = k;
    fc.th = rd_plot_col_disp(c, tc, fc.lth);
    fc.z = rd_plot_col_disp(c, zc, fc.lz);
    fc.p = rd_plot_col_disp(c, pc, fc.lp);
    rd_plot_rows all = {c->t->nrow, NULL}, *g = NULL;
    size_t ng = 0;
    int rc = fc.th && fc.z && fc.p ? RD_OK : RD_ENOMEM;
    if (rc == RD_OK && fc.nk)
        rc = rd_plot_group(c->t, fc.keys, fc.nk, &g, &ng);
    if (rc == RD_OK && !fc.nk) {
        all.row = malloc((c->t->nrow + 1) * sizeof(size_t));
        rc = all.row ? RD_OK : RD_ENOMEM;
        for (size_t r = 0; rc == RD_OK && r < c->t->nrow; r++)
            all.row[r] = r;
        g = &all;
        ng = 1;
    }
    if (rc == RD_OK && ng > MAX_FIELD_FIGS)
        rd_plot_table_msg(c->t, RD_SEV_NOTE, "maps drawn for the first %d of %zu cases",
                          MAX_FIELD_FIGS, ng);
    for (size_t k = 0; rc == RD_OK && k < ng && k < MAX_FIELD_FIGS; k++)
        rc = field_map(c, &fc, &g[k], k);
    if (g == &all)
        free(all.row);
    else
        rd_plot_rows_free(g, ng);
    free(fc.th);
    free(fc.z);
    free(fc.p);
    return rc;
}
