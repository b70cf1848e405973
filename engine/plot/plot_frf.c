/* plot_frf.c - figures of the `frequency_response` analysis (netlist-schema
 * §9): a Bode plot (receptance amplitude, log y, and phase lag against the
 * excitation frequency) and a polar plot (Re, Im of the receptance), a curve
 * per output and spin speed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"
#include "plot/plot_impl.h"

#define FRF_MAX 16 /* outputs per figure */

/* The outputs: columns OUT.amplitude with OUT.phase, OUT.re, OUT.im. */
static size_t frf_outputs(const rd_plot_table *t, int (*col)[4])
{
    static const char *const sfx[4] = {".amplitude", ".phase", ".re", ".im"};
    size_t n = 0;
    for (int k = rd_plot_col_suffix(t, ".amplitude", 0); k >= 0 && n < FRF_MAX;
         k = rd_plot_col_suffix(t, ".amplitude", k + 1)) {
        const size_t len = strlen(t->col[k].name) - strlen(".amplitude");
        bool ok = t->col[k].v && !t->col[k].deselected;
        for (int j = 0; j < 4 && ok; j++) {
            char name[RD_PLOT_NAME_MAX + 16];
            snprintf(name, sizeof(name), "%.*s%s", (int)len, t->col[k].name, sfx[j]);
            col[n][j] = rd_plot_col_find(t, name);
            ok = col[n][j] >= 0 && t->col[col[n][j]].v;
        }
        n += ok;
    }
    return n;
}

static int bode(rd_plot_ctx *c, int fc, const rd_plot_rows *g, size_t ng, const int *key,
                int (*col)[4], size_t n)
{
    int amp[FRF_MAX], ph[FRF_MAX];
    for (size_t k = 0; k < n; k++) {
        amp[k] = col[k][0];
        ph[k] = col[k][1];
    }
    rd_plot_fig fig;
    char title[RD_PLOT_LABEL_MAX];
    int rc = rd_plot_open_fig(c, &fig, NULL, 1, 2);
    if (rc != RD_OK)
        return rc;
    rd_plot_title(c, "frequency response (Bode)", title, sizeof(title));
    rd_plot_panel_spec p = {.xcol = fc,
                            .ycols = amp,
                            .nyc = n,
                            .groups = g,
                            .ng = ng,
                            .keys = key,
                            .nkeys = ng > 1 ? 1 : 0,
                            .style = RD_PLOT_LINE};
    p.ax.title = title;
    p.ax.logy = true;
    p.ax.legend = ng > 1 || n > 1;
    rc = rd_plot_cols_panel(c, &fig, &p);
    if (rc == RD_OK) {
        p.ycols = ph;
        p.ax.title = NULL;
        p.ax.logy = false;
        p.ax.legend = false;
        p.ax.ylabel = "phase lag [deg]";
        rc = rd_plot_cols_panel(c, &fig, &p);
    }
    if (rc != RD_OK) {
        rd_plot_fig_abort(&fig);
        return rc;
    }
    return rd_plot_close_fig(c, &fig);
}

static int polar(rd_plot_ctx *c, const rd_plot_rows *g, size_t ng, const int *key, int (*col)[4],
                 size_t n)
{
    const size_t ns = n * ng;
    rd_plot_series *s = calloc(ns + 1, sizeof(*s));
    double **mem = calloc(2 * ns + 1, sizeof(double *));
    char(*lab)[RD_PLOT_LABEL_MAX] = calloc(ns + 1, sizeof(*lab));
    int re[FRF_MAX];
    for (size_t k = 0; k < n; k++)
        re[k] = col[k][2];
    /* a prefix for the numerator of the receptance unit ("m" of "m/N"):
     * the largest |Re|, |Im| of the outputs */
    double top = 0.0;
    for (size_t k = 0; k < n; k++)
        top = fmax(top,
                   fmax(rd_plot_col_maxabs(c->t, col[k][2]), rd_plot_col_maxabs(c->t, col[k][3])));
    char num[32], shown_u[64];
    const char *unit = c->t->col[re[0]].unit, *slash = strchr(unit, '/'), *shown;
    snprintf(num, sizeof(num), "%.*s", slash ? (int)(slash - unit) : (int)strlen(unit), unit);
    const double sc = rd_plot_disp_scale(c->opts, num, top, &shown);
    snprintf(shown_u, sizeof(shown_u), "%s%s", shown, slash ? slash : "");
    shown = shown_u;
    int rc = s && mem && lab ? RD_OK : RD_ENOMEM;
    for (size_t gi = 0; rc == RD_OK && gi < ng; gi++)
        for (size_t k = 0; rc == RD_OK && k < n; k++) {
            const size_t i = gi * n + k;
            double *x = mem[2 * i] = malloc((g[gi].n + 1) * sizeof(double));
            double *y = mem[2 * i + 1] = malloc((g[gi].n + 1) * sizeof(double));
            if (!x || !y) {
                rc = RD_ENOMEM;
                break;
            }
            rd_plot_gather(c->t->col[col[k][2]].v, &g[gi], x);
            rd_plot_gather(c->t->col[col[k][3]].v, &g[gi], y);
            for (size_t r = 0; r < g[gi].n; r++) {
                x[r] *= sc;
                y[r] *= sc;
            }
            char grp[RD_PLOT_LABEL_MAX] = "";
            if (ng > 1)
                rd_plot_group_label(c, key, 1, g[gi].row[0], grp, sizeof(grp));
            snprintf(lab[i], sizeof(lab[i]), "%.*s%s%s",
                     (int)(strlen(c->t->col[col[k][0]].name) - strlen(".amplitude")),
                     c->t->col[col[k][0]].name, ng > 1 ? ", " : "", grp);
            s[i] = (rd_plot_series){x, y, g[gi].n, lab[i], RD_PLOT_LINE, (int)(i % 9) + 1};
        }
    rd_plot_fig fig;
    if (rc == RD_OK)
        rc = rd_plot_open_fig(c, &fig, "polar", 1, 1);
    if (rc == RD_OK) {
        char xl[RD_PLOT_LABEL_MAX], yl[RD_PLOT_LABEL_MAX], title[RD_PLOT_LABEL_MAX];
        snprintf(xl, sizeof(xl), "Re [%s]", shown);
        snprintf(yl, sizeof(yl), "Im [%s]", shown);
        rd_plot_title(c, "polar plot (receptance)", title, sizeof(title));
        rd_plot_axes ax = {xl, yl, title, false, false, true, ns > 1};
        rc = rd_plot_fig_panel(&fig, &ax, s, ns);
        if (rc == RD_OK || rc == RD_EINVAL)
            rc = rd_plot_close_fig(c, &fig);
        else
            rd_plot_fig_abort(&fig);
    }
    for (size_t i = 0; mem && i < 2 * ns; i++)
        free(mem[i]);
    free(mem);
    free(s);
    free(lab);
    return rc;
}

int rd_plot_draw_frf(rd_plot_ctx *c)
{
    int fc = rd_plot_col_need(c->t, "frequency"), key[1] = {rd_plot_col_need(c->t, "speed")};
    int col[FRF_MAX][4];
    size_t n = frf_outputs(c->t, col);
    if (fc < 0 || key[0] < 0 || n == 0) {
        if (n == 0)
            rd_plot_table_msg(c->t, RD_SEV_ERROR,
                              "no OUT.amplitude, .phase, .re, .im column quadruple");
        return RD_EINVAL;
    }
    rd_plot_rows *g = NULL;
    size_t ng = 0;
    int rc = rd_plot_group(c->t, key, 1, &g, &ng);
    if (rc == RD_OK)
        rc = bode(c, fc, g, ng, key, col, n);
    if (rc == RD_OK)
        rc = polar(c, g, ng, key, col, n);
    rd_plot_rows_free(g, ng);
    return rc;
}
