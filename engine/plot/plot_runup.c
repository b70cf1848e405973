/* plot_runup.c - figures of a run-up (schema §7 `runup`): its time traces
 * and the waterfall (cascade) of the whirl spectra of successive windows.
 */
#include "plot/plot_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

/* ---- time traces ------------------------------------------------------- */

int rd_plot_draw_runup(rd_plot_ctx *c)
{
    /* no orbit figure: the speed changes all along, so no window is steady */
    return rd_plot_time_traces(c, "run-up time traces");
}

/* ---- waterfall --------------------------------------------------------- */

/* Lines below WF_FLOOR of the highest are the floor of the colour scale
 * (60 dB) and outside the band drawn, as the spectrum kind does. */
#define WF_FLOOR 1e-3

typedef struct wf_grid {
    size_t nf, nw;   /* frequency bins per window, windows */
    double *f, *w;   /* nf frequencies, nw window speeds (display units, ascending) */
    double *a;       /* a[i * nw + j]: amplitude at f[i] in window j (SI) */
    size_t ilo, ihi; /* the band holding the energy: bins ilo..ihi */
} wf_grid;

static void wf_free(wf_grid *g)
{
    free(g->f);
    free(g->w);
    free(g->a);
}

/* The long table (rows window by window, each with the same ascending
 * frequencies) as a grid; RD_EINVAL when the windows do not share one set
 * of bins or fewer than two windows are there. */
static int wf_read(const rd_plot_ctx *c, int sc, int fc, int ac, double fs, double ws, wf_grid *g)
{
    const rd_plot_table *t = c->t;
    memset(g, 0, sizeof(*g));
    size_t nf = 0;
    while (nf < t->nrow && t->col[sc].v[nf] == t->col[sc].v[0])
        nf++;
    if (nf < 2 || t->nrow % nf != 0 || t->nrow / nf < 2)
        return RD_EINVAL;
    g->nf = nf;
    g->nw = t->nrow / nf;
    g->f = malloc(nf * sizeof(double));
    g->w = malloc(g->nw * sizeof(double));
    g->a = malloc(nf * g->nw * sizeof(double));
    if (!g->f || !g->w || !g->a)
        return RD_ENOMEM;
    /* a run-down has falling speeds: the rows of the colour map go upwards */
    bool down = t->col[sc].v[t->nrow - 1] < t->col[sc].v[0];
    for (size_t j = 0; j < g->nw; j++) {
        size_t jj = down ? g->nw - 1 - j : j;
        g->w[jj] = t->col[sc].v[j * nf] * ws;
        for (size_t i = 0; i < nf; i++) {
            size_t r = j * nf + i;
            if (t->col[fc].v[r] != t->col[fc].v[i])
                return RD_EINVAL;
            g->a[i * g->nw + jj] = t->col[ac].v[r];
        }
    }
    for (size_t i = 0; i < nf; i++)
        g->f[i] = t->col[fc].v[i] * fs;
    for (size_t j = 1; j < g->nw; j++)
        if (!(g->w[j] > g->w[j - 1]))
            return RD_EINVAL;
    return RD_OK;
}

/* The bins of the band: every bin above WF_FLOOR of the top in any window,
 * widened by 10 % of the band either side (as the spectrum kind). */
static void wf_band(wf_grid *g)
{
    double top = rd_plot_maxabs(g->a, g->nf * g->nw);
    size_t lo = g->nf, hi = 0;
    for (size_t i = 0; i < g->nf; i++)
        for (size_t j = 0; j < g->nw; j++)
            if (g->a[i * g->nw + j] >= WF_FLOOR * top) {
                lo = i < lo ? i : lo;
                hi = i > hi ? i : hi;
            }
    if (lo > hi) {
        lo = 0;
        hi = g->nf - 1;
    }
    size_t pad = (hi - lo) / 10 + 1;
    g->ilo = lo > pad ? lo - pad : 0;
    g->ihi = hi + pad < g->nf ? hi + pad : g->nf - 1;
    if (g->ihi == g->ilo)
        g->ihi = g->ilo + 1 < g->nf ? g->ilo + 1 : g->ilo;
}

int rd_plot_draw_waterfall(rd_plot_ctx *c)
{
    int sc = rd_plot_col_need(c->t, "speed"), fc = rd_plot_col_need(c->t, "frequency"),
        ac = rd_plot_col_need(c->t, "amplitude");
    if (sc < 0 || fc < 0 || ac < 0)
        return RD_EINVAL;
    const char *fu, *su;
    double fs = rd_plot_disp_scale(c->opts, c->t->col[fc].unit, rd_plot_col_maxabs(c->t, fc), &fu);
    double ws = rd_plot_disp_scale(c->opts, c->t->col[sc].unit, rd_plot_col_maxabs(c->t, sc), &su);
    wf_grid g;
    int rc = wf_read(c, sc, fc, ac, fs, ws, &g);
    if (rc == RD_EINVAL)
        rd_plot_table_msg(c->t, RD_SEV_ERROR,
                          "a waterfall needs two or more windows of the same frequency bins");
    if (rc != RD_OK) {
        wf_free(&g);
        return rc;
    }
    wf_band(&g);
    size_t nx = g.ihi - g.ilo + 1;
    double top = rd_plot_maxabs(g.a, g.nf * g.nw);
    double *z = malloc(nx * g.nw * sizeof(double));
    rc = z ? RD_OK : RD_ENOMEM;
    /* amplitude in dB of the highest line, floored at WF_FLOOR (-60 dB) */
    for (size_t i = 0; z && i < nx; i++)
        for (size_t j = 0; j < g.nw; j++) {
            double a = g.a[(g.ilo + i) * g.nw + j];
            z[i * g.nw + j] = 20 * log10(fmax(a, WF_FLOOR * top) / top);
        }
    char xl[RD_PLOT_LABEL_MAX], yl[RD_PLOT_LABEL_MAX], title[RD_PLOT_LABEL_MAX];
    snprintf(xl, sizeof(xl), "whirl frequency [%s] (> 0: forward)", fu);
    snprintf(yl, sizeof(yl), "speed [%s]", su);
    rd_plot_title(c, "waterfall of the run-up spectra (0 dB: the highest line)", title,
                  sizeof(title));
    rd_plot_axes ax = {.xlabel = xl, .ylabel = yl, .title = title};
    rd_plot_fig fig;
    if (rc == RD_OK)
        rc = rd_plot_open_fig(c, &fig, NULL, 1, 1);
    if (rc == RD_OK) {
        rc = rd_plot_fig_contour(&fig, &ax, g.f + g.ilo, nx, g.w, g.nw, z, "amplitude [dB]");
        if (rc == RD_OK)
            rc = rd_plot_close_fig(c, &fig);
        else
            rd_plot_fig_abort(&fig);
    }
    free(z);
    wf_free(&g);
    return rc;
}
