/* plot_cscale.c - a colour scale on line panels: markers filled by a value per
 * point (the log decrement of a Campbell diagram), its colour bar, and text
 * tags beside markers (the values of critical speeds).
 *
 * The scale is PLplot's cmap1, set here to a ramp from red (lowest value: the
 * least damped mode) through orange and green to blue (highest), the colours
 * of the Okabe-Ito palette the line colours use (plot_draw.c), so the figure
 * stays readable with the common colour-vision deficiencies.
 */
#include "plot/plot_impl.h"

#include <math.h>
#include <plplot.h>
#include <stdio.h>

#define CSCALE_AXIS_COLOR 1 /* cmap0 index of axes and text (plot_draw.c) */
#define CSCALE_SYMBOL "\u25CF"

void rd_plot_cscale_range(const rd_plot_series *s, const double *const *cval, size_t ns, double *lo,
                          double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t k = 0; cval && k < ns; k++)
        for (size_t i = 0; cval[k] && i < s[k].n; i++)
            if (isfinite(cval[k][i])) {
                *lo = fmin(*lo, cval[k][i]);
                *hi = fmax(*hi, cval[k][i]);
            }
    if (!(*hi >= *lo)) { /* no finite value */
        *lo = 0.0;
        *hi = 1.0;
    } else if (!(*hi - *lo > 1e-12 * fmax(fabs(*lo), fabs(*hi)))) {
        double d = *lo != 0.0 ? 0.05 * fabs(*lo) : 1.0; /* one value: a range around it */
        *lo -= d;
        *hi += d;
    }
}

static void cscale_set(void)
{
    /* red (213, 94, 0), orange (230, 159, 0), green (0, 158, 115), blue (0, 114, 178) */
    PLFLT pos[4] = {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0};
    PLFLT r[4] = {213 / 255.0, 230 / 255.0, 0.0, 0.0};
    PLFLT g[4] = {94 / 255.0, 159 / 255.0, 158 / 255.0, 114 / 255.0};
    PLFLT b[4] = {0.0, 0.0, 115 / 255.0, 178 / 255.0};
    plscmap1n(256);
    plscmap1l(1, 4, pos, r, g, b, NULL);
}

void rd_plot_cscale_marks(const rd_plot_series *s, const double *cval, bool logx, bool logy,
                          double lo, double hi)
{
    cscale_set();
    plschr(0.0, 0.55);
    for (size_t i = 0; cval && i < s->n; i++) {
        double x = s->x[i], y = s->y[i], c = cval[i];
        if (!isfinite(x) || !isfinite(y) || (logx && x <= 0) || (logy && y <= 0))
            continue;
        PLFLT px = logx ? log10(x) : x, py = logy ? log10(y) : y;
        if (isfinite(c))
            plcol1(fmin(1.0, fmax(0.0, (c - lo) / (hi - lo))));
        else
            plcol0(CSCALE_AXIS_COLOR); /* no value: drawn black */
        plstring(1, &px, &py, CSCALE_SYMBOL);
    }
    plschr(0.0, 1.0);
    plcol0(CSCALE_AXIS_COLOR);
}

void rd_plot_tags_draw(const rd_plot_series *s, const char *const *tags, int row, bool logx,
                       bool logy, double xlo, double xhi, double ylo, double yhi)
{
    plcol0(CSCALE_AXIS_COLOR);
    plschr(0.0, 0.7);
    double dx = 0.012 * (xhi - xlo), dy = 0.02 * (yhi - ylo);
    for (size_t i = 0; tags && i < s->n; i++) {
        double x = s->x[i], y = s->y[i];
        if (!tags[i] || !isfinite(x) || !isfinite(y) || (logx && x <= 0) || (logy && y <= 0))
            continue;
        x = logx ? log10(x) : x;
        y = logy ? log10(y) : y;
        /* right of the marker, or left of it in the right fifth of the panel,
         * and below it in the top tenth, so the text stays in the frame */
        bool left = x > xhi - 0.2 * (xhi - xlo);
        double ty = y > yhi - 0.1 * (yhi - ylo) ? y - 2.0 * dy : y + dy;
        /* the tags of a second tagged series below their markers (a forward and
         * a backward critical speed of an isotropic rotor nearly coincide), or
         * above the first series' tags where below would leave the frame */
        if (row % 2)
            ty = y - 3.5 * dy > ylo ? y - 2.5 * dy : y + 3.5 * dy;
        plptex(left ? x - dx : x + dx, ty, 1.0, 0.0, left ? 1.0 : 0.0, tags[i]);
    }
    plschr(0.0, 1.0);
}

/* The colour bar right of the viewport: a gradient over [lo, hi] with 1-2-5
 * ticks labelled without exponent (rd_plot_format_tick). */
static void bar_label(PLINT axis, PLFLT value, PLCHAR_NC_VECTOR label, PLINT length, PLPointer data)
{
    (void)axis;
    rd_plot_format_tick(value, *(const double *)data, label, (size_t)length);
}

void rd_plot_cscale_bar(double lo, double hi, const char *label)
{
    static double step; /* read by bar_label while plcolorbar runs (one stream) */
    step = rd_plot_nice_step(hi - lo, 5);
    cscale_set();
    PLINT label_opts[1] = {PL_COLORBAR_LABEL_RIGHT};
    PLCHAR_VECTOR labels[1] = {label ? label : ""};
    PLCHAR_VECTOR axis_opts[1] = {"bcvtmo"};
    PLFLT ticks[1] = {step};
    PLINT sub_ticks[1] = {0};
    PLFLT vals[2] = {lo, hi};
    PLINT n_values[1] = {2};
    const PLFLT *values[1] = {vals};
    PLFLT w, h;
    plcol0(CSCALE_AXIS_COLOR);
    plschr(0.0, 0.75);
    plslabelfunc(bar_label, &step);
    plcolorbar(&w, &h, PL_COLORBAR_GRADIENT, PL_POSITION_RIGHT | PL_POSITION_VIEWPORT, 0.02, 0.0,
               0.03, 0.9, 0, CSCALE_AXIS_COLOR, 1, 0.0, 0.0, 0, 0.0, 1, label_opts, labels, 1,
               axis_opts, ticks, sub_ticks, n_values, values);
    plslabelfunc(NULL, NULL);
    plschr(0.0, 1.0);
}
