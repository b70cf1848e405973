/* plot_draw.c - PLplot figures: device check, pages, line/scatter/contour panels.
 *
 * toolchain.md (PLplot 5.15): plsdev/plsfnam/plsetopt/plscolbg before plinit;
 * one plend() per figure; plinit() with an unknown device prompts on stdin and
 * exit()s, and plexit() always exits, so every condition that would make
 * PLplot give up (device, unwritable file, empty ranges) is checked first.
 */
#define _POSIX_C_SOURCE 200809L
#include "plot/plot.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/fileio.h"
#include "base/rd_status.h"
#include "base/rd_string.h"

#define RD_PLOT_MAX_PANELS 8    /* per side of a page */
#define RD_PLOT_AXIS_COLOR 1    /* cmap0 index of axes and text */
#define RD_PLOT_NCOLORS 9       /* user colours 1..9 = cmap0 2..10 */
#define RD_PLOT_SYMBOL "\u25CF" /* black circle (UTF-8 text, cairo and svg fonts) */
#define RD_PLOT_GRID_COLOR 11   /* light grey */

static bool g_fig_open;  /* PLplot has one stream: one figure at a time */
static int g_plot_abort; /* set by the plabort handler while a figure is open */
/* The open figure's sink, for the plabort handler: PLplot's handler gets no
 * context pointer, and there is one stream, so one figure's sink at a time. */
static rd_sink g_abort_sink;

/* Colour-blind safe palette (Okabe-Ito) plus grey and dark red. */
static const int g_palette[RD_PLOT_NCOLORS][3] = {{0, 114, 178},   {213, 94, 0},  {0, 158, 115},
                                                  {204, 121, 167}, {230, 159, 0}, {86, 180, 233},
                                                  {128, 128, 128}, {153, 0, 0},   {0, 0, 0}};

void rd_plot_opts_default(rd_plot_opts *opts)
{
    memset(opts, 0, sizeof(*opts));
    opts->format = RD_PLOT_PNG;
    opts->length_unit = "mm";
    opts->speed_unit = "rad/s";
    opts->width = 1000;
    opts->height = 750;
}

int rd_plot_format_parse(const char *text, rd_plot_format *fmt)
{
    static const char *names[] = {"png", "svg", "pdf"};
    for (int i = 0; i < 3; i++) {
        if (text && strcmp(text, names[i]) == 0) {
            *fmt = (rd_plot_format)i;
            return RD_OK;
        }
    }
    return RD_EINVAL;
}

const char *rd_plot_format_ext(rd_plot_format fmt)
{
    switch (fmt) {
    case RD_PLOT_SVG: return "svg";
    case RD_PLOT_PDF: return "pdf";
    default: return "png";
    }
}

bool rd_plot_device_available(const char *name)
{
    /* plgDevs takes the capacity in *n and returns the count (toolchain.md). */
    enum { CAP = 128 };
    PLCHAR_VECTOR menu_buf[CAP], dev_buf[CAP];
    PLCHAR_VECTOR *menu = menu_buf, *devs = dev_buf;
    int n = CAP;
    if (!name)
        return false;
    plgDevs(&menu, &devs, &n);
    for (int i = 0; i < n && i < CAP; i++)
        if (devs[i] && strcmp(devs[i], name) == 0)
            return true;
    return false;
}

const char *rd_plot_device_for(rd_plot_format fmt)
{
    /* The native svg driver keeps text as text; svgcairo is the fallback. */
    static const char *png[] = {"pngcairo", NULL};
    static const char *svg[] = {"svg", "svgcairo", NULL};
    static const char *pdf[] = {"pdfcairo", NULL};
    const char **list = fmt == RD_PLOT_SVG ? svg : fmt == RD_PLOT_PDF ? pdf : png;
    for (; *list; list++)
        if (rd_plot_device_available(*list))
            return *list;
    return NULL;
}

static void on_plabort(PLCHAR_VECTOR msg)
{
    /* plabort is PLplot's non-fatal error path (bad arguments). */
    rd_sink_emit(&g_abort_sink, RD_SEV_INFO, NULL, 0, 0, "plot: %s", msg ? msg : "PLplot error");
    g_plot_abort = RD_EINVAL;
}

static void set_palette(void)
{
    plscmap0n(16);
    plscol0(0, 255, 255, 255);
    plscol0(RD_PLOT_AXIS_COLOR, 0, 0, 0);
    for (int i = 0; i < RD_PLOT_NCOLORS; i++)
        plscol0(i + 2, g_palette[i][0], g_palette[i][1], g_palette[i][2]);
    plscol0(RD_PLOT_GRID_COLOR, 210, 210, 210);
}

/* A writable temporary file must exist before plinit: plOpenFile retries a
 * failing fopen ten times and then calls plexit(), which exits. */
static int make_tmp(rd_plot_fig *fig, const char *path)
{
    char *dir = rd_path_dir(path);
    if (!dir)
        return RD_ENOMEM;
    int rc = rd_mkdirs(dir, &fig->opts.sink);
    free(dir);
    if (rc != RD_OK)
        return rc;
    size_t n = strlen(path) + 32;
    fig->path = rd_strdup(path);
    fig->tmp = malloc(n);
    if (!fig->path || !fig->tmp)
        return RD_ENOMEM;
    snprintf(fig->tmp, n, "%s.tmp%ld", path, (long)getpid());
    FILE *fp;
    if (rd_out_create(path, fig->tmp, "wb", &fig->opts.sink, &fp) != RD_OK)
        return RD_EIO;
    fclose(fp);
    return RD_OK;
}

static void fig_release(rd_plot_fig *fig)
{
    free(fig->path);
    free(fig->tmp);
    fig->path = fig->tmp = NULL;
}

int rd_plot_fig_open(rd_plot_fig *fig, const char *path, const rd_plot_opts *opts, int nx, int ny)
{
    assert(!g_fig_open && "one PLplot figure at a time");
    memset(fig, 0, sizeof(*fig));
    if (opts)
        fig->opts = *opts;
    else
        rd_plot_opts_default(&fig->opts);
    if (!path || !*path || nx < 1 || ny < 1 || nx > RD_PLOT_MAX_PANELS || ny > RD_PLOT_MAX_PANELS)
        return RD_EINVAL;
    const char *dev = rd_plot_device_for(fig->opts.format);
    if (!dev) {
        rd_sink_emit(&fig->opts.sink, RD_SEV_ERROR, NULL, 0, 0,
                     "no PLplot device for %s output (install plplot-driver-cairo)",
                     rd_plot_format_ext(fig->opts.format));
        return RD_EUNSUP;
    }
    int rc = make_tmp(fig, path);
    if (rc != RD_OK) {
        if (fig->tmp)
            remove(fig->tmp);
        fig_release(fig);
        return rc;
    }
    int w = fig->opts.width > 0 ? fig->opts.width : 1000;
    int h = fig->opts.height > 0 ? fig->opts.height : 750;
    char geom[48];
    snprintf(geom, sizeof(geom), "%dx%d", w, h);
    g_plot_abort = RD_OK;
    g_abort_sink = fig->opts.sink;
    plsabort(on_plabort);
    plsdev(dev);
    plsfnam(fig->tmp);
    plsetopt("geometry", geom);
    set_palette();
    plssub(nx, ny);
    plinit();
    g_fig_open = true;
    return RD_OK;
}

static void end_page(rd_plot_fig *fig)
{
    assert(g_fig_open);
    plend();
    plsabort(NULL);
    g_abort_sink = (rd_sink){0};
    g_fig_open = false;
    if (fig->status == RD_OK)
        fig->status = g_plot_abort;
}

int rd_plot_fig_close(rd_plot_fig *fig)
{
    end_page(fig);
    int rc = fig->status;
    struct stat st;
    if (rc == RD_OK && (stat(fig->tmp, &st) != 0 || st.st_size == 0)) {
        rd_sink_emit(&fig->opts.sink, RD_SEV_ERROR, NULL, 0, 0, "PLplot wrote nothing to '%s'",
                     fig->path);
        rc = RD_EIO;
    }
    if (rc == RD_OK && rename(fig->tmp, fig->path) != 0) {
        rd_sink_emit(&fig->opts.sink, RD_SEV_ERROR, NULL, 0, 0, "cannot write '%s': %s", fig->path,
                     strerror(errno));
        rc = RD_EIO;
    }
    if (rc != RD_OK)
        remove(fig->tmp);
    else if (fig->opts.on_file)
        fig->opts.on_file(fig->opts.on_file_ctx, fig->path);
    fig_release(fig);
    return rc;
}

void rd_plot_fig_abort(rd_plot_fig *fig)
{
    if (!fig->tmp)
        return;
    end_page(fig);
    remove(fig->tmp);
    fig_release(fig);
}

/* ---- ranges ------------------------------------------------------------ */

typedef struct range {
    double lo, hi;
    size_t n;
} range;

static bool usable(double v, bool logv)
{
    return isfinite(v) && (!logv || v > 0.0);
}

static double tr(double v, bool logv)
{
    return logv ? log10(v) : v;
}

static void range_add(range *r, double v)
{
    if (r->n == 0 || v < r->lo)
        r->lo = v;
    if (r->n == 0 || v > r->hi)
        r->hi = v;
    r->n++;
}

/* Widen an empty or degenerate range so that plenv accepts it (plenv
 * plaborts on xmin == xmax), then add a 4 % margin for the curves. */
static void range_finish(range *r, bool margin)
{
    if (r->n == 0) {
        r->lo = 0.0;
        r->hi = 1.0;
        return;
    }
    double span = r->hi - r->lo;
    if (!(span > 1e-12 * fmax(fabs(r->lo), fabs(r->hi)))) {
        double d = fabs(r->lo) > 0 ? 0.05 * fabs(r->lo) : 1.0;
        r->lo -= d;
        r->hi += d;
        return;
    }
    if (margin) {
        r->lo -= 0.04 * span;
        r->hi += 0.04 * span;
    }
}

static void series_ranges(const rd_plot_axes *ax, const rd_plot_series *s, size_t ns, range *rx,
                          range *ry)
{
    memset(rx, 0, sizeof(*rx));
    memset(ry, 0, sizeof(*ry));
    for (size_t k = 0; k < ns; k++) {
        for (size_t i = 0; i < s[k].n; i++) {
            double x = s[k].x[i], y = s[k].y[i];
            if (!usable(x, ax->logx) || !usable(y, ax->logy))
                continue;
            range_add(rx, tr(x, ax->logx));
            range_add(ry, tr(y, ax->logy));
        }
    }
}

/* ---- series ------------------------------------------------------------ */

static int series_color(rd_plot_fig *fig, const rd_plot_series *s)
{
    if (s->color >= 1 && s->color <= RD_PLOT_NCOLORS)
        return s->color + 1;
    return (fig->ncolor++ % RD_PLOT_NCOLORS) + 2;
}

static void draw_run(const double *x, const double *y, PLINT n, rd_plot_style st)
{
    if (n <= 0)
        return;
    if (st != RD_PLOT_POINTS && n >= 2) {
        pllsty(st == RD_PLOT_DASHED ? 2 : 1);
        plwidth(2.0);
        plline(n, x, y);
        pllsty(1);
        plwidth(1.0);
    }
    if (st == RD_PLOT_POINTS || st == RD_PLOT_LINE_POINTS || n == 1) {
        plschr(0.0, 0.5);
        plstring(n, x, y, RD_PLOT_SYMBOL);
        plschr(0.0, 1.0);
    }
}

/* Draw one series, split at non-finite points so that gaps stay gaps. */
static int draw_series(const rd_plot_axes *ax, const rd_plot_series *s, int color, double *bx,
                       double *by)
{
    PLINT m = 0;
    plcol0(color);
    for (size_t i = 0; i <= s->n; i++) {
        bool ok = i < s->n && usable(s->x[i], ax->logx) && usable(s->y[i], ax->logy);
        if (ok) {
            bx[m] = tr(s->x[i], ax->logx);
            by[m] = tr(s->y[i], ax->logy);
            m++;
        } else {
            draw_run(bx, by, m, s->style);
            m = 0;
        }
    }
    return RD_OK;
}

static void draw_legend(const rd_plot_series *s, size_t ns, const int *colors)
{
    enum { MAXL = 16 };
    PLINT opt[MAXL], tcol[MAXL], lcol[MAXL], lsty[MAXL], scol[MAXL], snum[MAXL];
    PLFLT lw[MAXL], ssc[MAXL];
    PLCHAR_VECTOR text[MAXL], sym[MAXL];
    PLINT n = 0;
    for (size_t k = 0; k < ns && n < MAXL; k++) {
        if (!s[k].label)
            continue;
        bool pts = s[k].style == RD_PLOT_POINTS || s[k].style == RD_PLOT_LINE_POINTS;
        bool line = s[k].style != RD_PLOT_POINTS;
        opt[n] = (line ? PL_LEGEND_LINE : 0) | (pts ? PL_LEGEND_SYMBOL : 0);
        tcol[n] = RD_PLOT_AXIS_COLOR;
        lcol[n] = scol[n] = colors[k];
        lsty[n] = s[k].style == RD_PLOT_DASHED ? 2 : 1;
        lw[n] = 2.0;
        ssc[n] = 0.5;
        snum[n] = 3;
        text[n] = s[k].label;
        sym[n] = RD_PLOT_SYMBOL;
        n++;
    }
    if (n == 0)
        return;
    PLFLT w, h;
    plcol0(RD_PLOT_AXIS_COLOR);
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, 0, 0.0, 0.0, 0.08, 0,
             RD_PLOT_AXIS_COLOR, 1, 0, 0, n, opt, 0.8, 0.6, 1.5, 0.0, tcol, text, NULL, NULL, NULL,
             NULL, lcol, lsty, lw, scol, ssc, snum, sym);
}

static void draw_frame(const rd_plot_axes *ax, range rx, range ry)
{
    PLINT axis = (ax->logx ? 10 : 0) + (ax->logy ? 20 : 0);
    plcol0(RD_PLOT_AXIS_COLOR);
    plschr(0.0, 0.9);
    plenv(rx.lo, rx.hi, ry.lo, ry.hi, ax->equal ? 1 : 0, axis);
    /* A light grid at the major ticks, drawn under the curves. */
    plcol0(RD_PLOT_GRID_COLOR);
    plbox(ax->logx ? "gl" : "g", 0.0, 0, ax->logy ? "gl" : "g", 0.0, 0);
    plcol0(RD_PLOT_AXIS_COLOR);
    pllab(ax->xlabel ? ax->xlabel : "", ax->ylabel ? ax->ylabel : "", ax->title ? ax->title : "");
}

int rd_plot_fig_panel(rd_plot_fig *fig, const rd_plot_axes *ax, const rd_plot_series *s, size_t ns)
{
    assert(g_fig_open && ax && (s || ns == 0));
    range rx, ry;
    series_ranges(ax, s, ns, &rx, &ry);
    int rc = rx.n == 0 ? RD_EINVAL : RD_OK;
    range_finish(&rx, false);
    range_finish(&ry, true);
    draw_frame(ax, rx, ry);
    fig->npanels++;
    fig->ncolor = 0;
    size_t nmax = 0;
    for (size_t k = 0; k < ns; k++)
        nmax = s[k].n > nmax ? s[k].n : nmax;
    double *bx = malloc((nmax + 1) * sizeof(double));
    double *by = malloc((nmax + 1) * sizeof(double));
    int *colors = malloc((ns + 1) * sizeof(int));
    if (!bx || !by || !colors) {
        rc = RD_ENOMEM;
        goto out;
    }
    for (size_t k = 0; k < ns; k++) {
        colors[k] = series_color(fig, &s[k]);
        draw_series(ax, &s[k], colors[k], bx, by);
    }
    if (ax->legend)
        draw_legend(s, ns, colors);
out:
    free(bx);
    free(by);
    free(colors);
    if (rc == RD_ENOMEM && fig->status == RD_OK)
        fig->status = rc; /* an empty panel (RD_EINVAL) is reported but not fatal */
    return rc;
}

/* ---- contour ----------------------------------------------------------- */

static void draw_colorbar(const PLFLT *clevel, PLINT nlev, const char *zlabel)
{
    PLINT label_opts[1] = {PL_COLORBAR_LABEL_BOTTOM};
    PLCHAR_VECTOR labels[1] = {zlabel ? zlabel : ""};
    PLCHAR_VECTOR axis_opts[1] = {"bcvtm"};
    PLFLT ticks[1] = {0.0};
    PLINT sub_ticks[1] = {0};
    PLINT n_values[1] = {nlev};
    const PLFLT *values[1] = {clevel};
    PLFLT w, h;
    plcol0(RD_PLOT_AXIS_COLOR);
    plschr(0.0, 0.7);
    plcolorbar(&w, &h, PL_COLORBAR_SHADE | PL_COLORBAR_SHADE_LABEL, 0, 0.01, 0.0, 0.03, 0.85, 0,
               RD_PLOT_AXIS_COLOR, 1, 0.0, 0.0, 0, 0.0, 1, label_opts, labels, 1, axis_opts, ticks,
               sub_ticks, n_values, values);
    plschr(0.0, 1.0);
}

/* Copy z into PLplot's row-pointer layout, non-finite values replaced by the
 * lowest level, and return its finite range. */
static PLFLT **grid_copy(const double *z, size_t nx, size_t ny, range *rz)
{
    PLFLT **a = malloc(nx * sizeof(*a));
    PLFLT *buf = malloc(nx * ny * sizeof(*buf));
    if (!a || !buf) {
        free(a);
        free(buf);
        return NULL;
    }
    memset(rz, 0, sizeof(*rz));
    for (size_t k = 0; k < nx * ny; k++)
        if (isfinite(z[k]))
            range_add(rz, z[k]);
    range_finish(rz, false);
    for (size_t i = 0; i < nx; i++) {
        a[i] = buf + i * ny;
        for (size_t j = 0; j < ny; j++)
            a[i][j] = isfinite(z[i * ny + j]) ? z[i * ny + j] : rz->lo;
    }
    return a;
}

int rd_plot_fig_contour(rd_plot_fig *fig, const rd_plot_axes *ax, const double *x, size_t nx,
                        const double *y, size_t ny, const double *z, const char *zlabel)
{
    enum { NLEV = 21 };
    assert(g_fig_open && ax);
    if (!x || !y || !z || nx < 2 || ny < 2) {
        range r0 = {0, 1, 0};
        draw_frame(ax, r0, r0);
        fig->npanels++;
        return RD_EINVAL;
    }
    range rx = {x[0], x[nx - 1], 2}, ry = {y[0], y[ny - 1], 2}, rz;
    range_finish(&rx, false);
    range_finish(&ry, false);
    PLFLT **a = grid_copy(z, nx, ny, &rz);
    if (!a) {
        fig->status = RD_ENOMEM;
        return RD_ENOMEM;
    }
    PLFLT clevel[NLEV];
    for (int k = 0; k < NLEV; k++)
        clevel[k] = rz.lo + (rz.hi - rz.lo) * k / (NLEV - 1);
    PLcGrid cg = {(PLFLT *)x, (PLFLT *)y, NULL, (PLINT)nx, (PLINT)ny, 0};
    draw_frame(ax, rx, ry);
    plshades((PLFLT_MATRIX)a, (PLINT)nx, (PLINT)ny, NULL, rx.lo, rx.hi, ry.lo, ry.hi, clevel, NLEV,
             0.0, 0, 0.0, plfill, 1, pltr1, &cg);
    plcol0(RD_PLOT_AXIS_COLOR);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    draw_colorbar(clevel, NLEV, zlabel);
    fig->npanels++;
    free(a[0]);
    free(a);
    return RD_OK;
}

/* ---- one-panel figures ------------------------------------------------- */

int rd_plot_lines(const char *path, const rd_plot_opts *opts, const rd_plot_axes *ax,
                  const rd_plot_series *s, size_t ns)
{
    rd_plot_fig fig;
    int rc = rd_plot_fig_open(&fig, path, opts, 1, 1);
    if (rc != RD_OK)
        return rc;
    int prc = rd_plot_fig_panel(&fig, ax, s, ns);
    rc = rd_plot_fig_close(&fig);
    return rc != RD_OK ? rc : prc;
}

int rd_plot_scatter(const char *path, const rd_plot_opts *opts, const rd_plot_axes *ax,
                    const rd_plot_series *s, size_t ns)
{
    rd_plot_series *pts = malloc((ns + 1) * sizeof(*pts));
    if (!pts)
        return RD_ENOMEM;
    for (size_t k = 0; k < ns; k++) {
        pts[k] = s[k];
        pts[k].style = RD_PLOT_POINTS;
    }
    int rc = rd_plot_lines(path, opts, ax, pts, ns);
    free(pts);
    return rc;
}

int rd_plot_contour(const char *path, const rd_plot_opts *opts, const rd_plot_axes *ax,
                    const double *x, size_t nx, const double *y, size_t ny, const double *z,
                    const char *zlabel)
{
    rd_plot_fig fig;
    int rc = rd_plot_fig_open(&fig, path, opts, 1, 1);
    if (rc != RD_OK)
        return rc;
    int prc = rd_plot_fig_contour(&fig, ax, x, nx, y, ny, z, zlabel);
    rc = rd_plot_fig_close(&fig);
    return rc != RD_OK ? rc : prc;
}
