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

/* Orders drawn as lines over the map: 1x (synchronous, the unbalance) and 2x
 * (misalignment, a cracked shaft), forward. */
#define WF_NORDER 2

/* The map on the order axis: every window resampled at orders o (the band's
 * orders: from the bins above WF_FLOOR, plus 10 %) by linear interpolation of
 * its spectrum at f = o w (NaN outside the window's bins); z gets the dB of
 * the highest line, nx orders to *o (malloc'ed). */
static int wf_orders(const wf_grid *g, double fs, double ws, double top, double **o, double **z,
                     size_t *nx)
{
    double olo = INFINITY, ohi = -INFINITY;
    for (size_t i = 0; i < g->nf; i++)
        for (size_t j = 0; j < g->nw; j++)
            if (g->a[i * g->nw + j] >= WF_FLOOR * top && g->w[j] != 0) {
                double r = (g->f[i] / fs) / (g->w[j] / ws);
                olo = fmin(olo, r);
                ohi = fmax(ohi, r);
            }
    if (!(ohi > olo))
        return RD_EINVAL;
    double pad = 0.1 * (ohi - olo);
    olo -= pad;
    ohi += pad;
    size_t n = 2 * (g->ihi - g->ilo + 1);
    n = n < 64 ? 64 : n > 512 ? 512 : n;
    *o = malloc(n * sizeof(double));
    *z = malloc(n * g->nw * sizeof(double));
    if (!*o || !*z)
        return RD_ENOMEM;
    *nx = n;
    for (size_t k = 0; k < n; k++) {
        (*o)[k] = olo + (ohi - olo) * (double)k / (double)(n - 1);
        for (size_t j = 0; j < g->nw; j++) {
            double f = (*o)[k] * g->w[j] / ws * fs, a = NAN; /* display frequency */
            for (size_t i = 0; i + 1 < g->nf && !isfinite(a); i++)
                if (f >= g->f[i] && f <= g->f[i + 1]) {
                    double t = (f - g->f[i]) / (g->f[i + 1] - g->f[i]);
                    a = (1 - t) * g->a[i * g->nw + j] + t * g->a[(i + 1) * g->nw + j];
                }
            (*z)[k * g->nw + j] = isfinite(a) ? 20 * log10(fmax(a, WF_FLOOR * top) / top) : NAN;
        }
    }
    return RD_OK;
}

/* The lines of orders 1..WF_NORDER over the map [xlo, xhi] x [w0, w1]: on the
 * order axis x = k, else x = k w (frequency and speed in one display unit
 * after fs / ws); each clipped to the map, two points per line in xy
 * (4 * WF_NORDER), with a "kx" text at its top end. Returns the count. */
static size_t wf_order_lines(bool order, double xlo, double xhi, double w0, double w1, double fs,
                             double ws, double *xy, rd_plot_series *s, rd_plot_text *tx,
                             char (*lab)[8])
{
    size_t n = 0;
    for (int k = 1; k <= WF_NORDER; k++) {
        double ya = w0, yb = w1, xa, xb;
        if (order) {
            if (k < xlo || k > xhi)
                continue;
            xa = xb = k;
        } else {
            double m = k * fs / ws; /* display frequency per display speed */
            ya = fmax(w0, xlo / m);
            yb = fmin(w1, xhi / m);
            if (!(yb > ya))
                continue;
            xa = m * ya;
            xb = m * yb;
        }
        double *p = xy + 4 * n;
        p[0] = xa, p[1] = xb, p[2] = ya, p[3] = yb;
        snprintf(lab[n], 8, "%dx", k);
        s[n] = (rd_plot_series){p, p + 2, 2, NULL, RD_PLOT_DASHED, 9};
        double dx = 0.03 * (xhi - xlo);
        tx[n] = (rd_plot_text){xb + (xb + dx < xhi ? dx : -dx), yb - 0.05 * (w1 - w0), lab[n]};
        n++;
    }
    return n;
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
    const bool order = c->opts->order_axis;
    size_t nx = g.ihi - g.ilo + 1;
    double top = rd_plot_maxabs(g.a, g.nf * g.nw), *x = NULL, *z = NULL;
    if (order) {
        rc = wf_orders(&g, fs, ws, top, &x, &z, &nx);
    } else {
        z = malloc(nx * g.nw * sizeof(double));
        rc = z ? RD_OK : RD_ENOMEM;
        /* amplitude in dB of the highest line, floored at WF_FLOOR (-60 dB) */
        for (size_t i = 0; z && i < nx; i++)
            for (size_t j = 0; j < g.nw; j++) {
                double a = g.a[(g.ilo + i) * g.nw + j];
                z[i * g.nw + j] = 20 * log10(fmax(a, WF_FLOOR * top) / top);
            }
    }
    const double *gx = order ? x : g.f + g.ilo;
    char xl[RD_PLOT_LABEL_MAX], yl[RD_PLOT_LABEL_MAX], title[RD_PLOT_LABEL_MAX];
    if (order)
        snprintf(xl, sizeof(xl), "order (whirl frequency / speed; > 0: forward)");
    else
        snprintf(xl, sizeof(xl), "whirl frequency [%s] (> 0: forward)", fu);
    snprintf(yl, sizeof(yl), "speed [%s]", su);
    rd_plot_title(c, "waterfall of the run-up spectra (0 dB: the highest line; dashed: 1x, 2x)",
                  title, sizeof(title));
    rd_plot_axes ax = {.xlabel = xl, .ylabel = yl, .title = title};
    double xy[4 * WF_NORDER];
    rd_plot_series ls[WF_NORDER];
    rd_plot_text tx[WF_NORDER];
    char lab[WF_NORDER][8];
    size_t nl = rc == RD_OK ? wf_order_lines(order, gx[0], gx[nx - 1], g.w[0], g.w[g.nw - 1], fs,
                                             ws, xy, ls, tx, lab)
                            : 0;
    rd_plot_extra ex = {.texts = tx, .ntexts = nl};
    rd_plot_fig fig;
    if (rc == RD_OK)
        rc = rd_plot_open_fig(c, &fig, NULL, 1, 1);
    if (rc == RD_OK) {
        rc = rd_plot_fig_contour_ex(&fig, &ax, gx, nx, g.w, g.nw, z, "amplitude [dB]", ls, nl, &ex);
        if (rc == RD_OK)
            rc = rd_plot_close_fig(c, &fig);
        else
            rd_plot_fig_abort(&fig);
    }
    if (rc == RD_EINVAL && order)
        rd_plot_table_msg(c->t, RD_SEV_ERROR,
                          "waterfall: no line above the floor for an order axis");
    free(x);
    free(z);
    wf_free(&g);
    return rc;
}
