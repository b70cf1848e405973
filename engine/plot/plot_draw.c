/* plot_draw.c - PLplot figures: device check, pages, line/scatter/contour panels.
 *
 * toolchain.md (PLplot 5.15): plsdev/plsfnam/plsetopt/plscolbg before plinit;
 * one plend() per figure; plinit() with an unknown device prompts on stdin and
 * exit()s, and plexit() always exits, so every condition that would make
 * PLplot give up (device, unwritable file, empty ranges) is checked first.
 */
#define _POSIX_C_SOURCE 200809L
#include "plot/plot_impl.h"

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
/* The figure whose decimation was told already (one note per figure). */
static const rd_plot_fig *g_noted;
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
    opts->length_unit = NULL; /* auto: a prefix per axis from the data */
    opts->speed_unit = "rad/s";
    opts->x_range[0] = opts->x_range[1] = NAN;
    opts->y_range[0] = opts->y_range[1] = NAN;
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
    plscol0(RD_PLOT_FILL_WHITE, 255, 255, 255);
    plscol0(RD_PLOT_FILL_BLUE, 198, 219, 239);
    plscol0(RD_PLOT_FILL_LIGHT, 225, 225, 225);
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
    g_noted = NULL;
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

/* complete_file - whether the file at path ends as a whole file of its
 * format does: PNG with its IEND chunk (and CRC), SVG with </svg>, PDF with
 * %%EOF. PLplot's cairo driver does not report write errors, so a full disk
 * or a file-size limit leaves a truncated figure that only this shows. */
static bool complete_file(const char *path, rd_plot_format fmt)
{
    static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
    unsigned char tail[64];
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return false;
    long size = fseek(fp, 0, SEEK_END) == 0 ? ftell(fp) : -1;
    size_t n = size > 0 ? (size_t)(size < 64 ? size : 64) : 0;
    bool ok = n > 0 && fseek(fp, -(long)n, SEEK_END) == 0 && fread(tail, 1, n, fp) == n;
    fclose(fp);
    if (!ok)
        return false;
    while (
        fmt != RD_PLOT_PNG && n > 0 &&
        (tail[n - 1] == '\n' || tail[n - 1] == '\r' || tail[n - 1] == ' ' || tail[n - 1] == '\t'))
        n--;
    if (fmt == RD_PLOT_PNG)
        return n >= 12 && memcmp(tail + n - 12, iend, 12) == 0;
    if (fmt == RD_PLOT_SVG)
        return n >= 6 && memcmp(tail + n - 6, "</svg>", 6) == 0;
    return n >= 5 && memcmp(tail + n - 5, "%%EOF", 5) == 0;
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
    } else if (rc == RD_OK && !complete_file(fig->tmp, fig->opts.format)) {
        rd_sink_emit(&fig->opts.sink, RD_SEV_ERROR, NULL, 0, 0,
                     "cannot write '%s': the %s file is incomplete (%lld bytes written; disk "
                     "full or a file-size limit?)",
                     fig->path, rd_plot_format_ext(fig->opts.format), (long long)st.st_size);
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

/* Widen an empty or degenerate range so that plwind accepts it (it
 * plaborts on xmin == xmax), then add a 4 % margin so that no curve or
 * marker lies on the frame. */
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

/* Lines of more points than this are decimated for drawing: cairo's cost
 * grows with the crossings of the segments (a 200,000-row noisy CSV took 73 s
 * to plot), and a 1000-pixel-wide figure cannot show more than a few
 * thousand distinct points anyway. */
#define RD_PLOT_MAX_DRAWN 8000
#define RD_PLOT_BUCKETS 2000

/* decimate - shrink the run x, y (n points, in place) for drawing and
 * return its new length. x non-decreasing (a time series, a sweep): per
 * bucket of n/RD_PLOT_BUCKETS consecutive points, the points of smallest and
 * largest y in their order, so every peak and the envelope stay exactly as
 * drawn (min/max decimation); otherwise (an orbit) every k-th point. */
static PLINT decimate(double *x, double *y, PLINT n)
{
    bool monotone = true;
    for (PLINT i = 1; i < n && monotone; i++)
        monotone = x[i] >= x[i - 1];
    PLINT m = 0;
    if (!monotone) {
        PLINT k = (n + RD_PLOT_MAX_DRAWN - 1) / RD_PLOT_MAX_DRAWN;
        for (PLINT i = 0; i < n; i += k, m++) {
            x[m] = x[i];
            y[m] = y[i];
        }
        if (x[m - 1] != x[n - 1] || y[m - 1] != y[n - 1]) { /* keep the last point */
            x[m] = x[n - 1];
            y[m++] = y[n - 1];
        }
        return m;
    }
    for (PLINT b = 0; b < RD_PLOT_BUCKETS; b++) {
        PLINT lo = (PLINT)((long long)n * b / RD_PLOT_BUCKETS);
        PLINT hi = (PLINT)((long long)n * (b + 1) / RD_PLOT_BUCKETS);
        PLINT imin = lo, imax = lo;
        for (PLINT i = lo; i < hi; i++) {
            imin = y[i] < y[imin] ? i : imin;
            imax = y[i] > y[imax] ? i : imax;
        }
        PLINT first = imin < imax ? imin : imax, second = imin < imax ? imax : imin;
        double x1 = x[first], y1 = y[first], x2 = x[second], y2 = y[second];
        x[m] = x1; /* m <= 2 b < lo: the bucket's points are read before */
        y[m++] = y1;
        if (second != first) {
            x[m] = x2;
            y[m++] = y2;
        }
    }
    return m;
}

/* draw_run - a run of finite points; returns how many were left out by
 * decimation (0 when none). */
static PLINT draw_run(double *x, double *y, PLINT n, rd_plot_style st)
{
    PLINT dropped = 0;
    if (n <= 0)
        return 0;
    if (n > RD_PLOT_MAX_DRAWN && (st == RD_PLOT_LINE || st == RD_PLOT_DASHED)) {
        PLINT m = decimate(x, y, n);
        dropped = n - m;
        n = m;
    }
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
    return dropped;
}

/* Draw one series, split at non-finite points so that gaps stay gaps;
 * returns the number of points decimation left out. */
static size_t draw_series(const rd_plot_axes *ax, const rd_plot_series *s, int color, double *bx,
                          double *by)
{
    PLINT m = 0;
    size_t dropped = 0;
    plcol0(color);
    for (size_t i = 0; i <= s->n; i++) {
        bool ok = i < s->n && usable(s->x[i], ax->logx) && usable(s->y[i], ax->logy);
        if (ok) {
            bx[m] = tr(s->x[i], ax->logx);
            by[m] = tr(s->y[i], ax->logy);
            m++;
        } else {
            dropped += (size_t)draw_run(bx, by, m, s->style);
            m = 0;
        }
    }
    return dropped;
}

/* ---- frame ------------------------------------------------------------- */

#define LEGEND_TEXT_SCALE 0.8
#define LEGEND_SPACING 1.5
#define LEGEND_PLOT_WIDTH 0.08
#define LEGEND_OFFSET 0.6
#define LEGEND_MAX 16

/* The panel's viewport in mm from the subpage's lower left corner: margins
 * in character heights for the tick labels and axis labels (8 left, 4 right,
 * 5 below and above), and for equal axes the largest box of the data's
 * aspect centred in them. */
typedef struct viewport {
    double x0, x1, y0, y1;
} viewport;

static viewport panel_viewport(bool equal, bool cbar, range rx, range ry)
{
    PLFLT def, ht, sx0, sx1, sy0, sy1;
    plgchr(&def, &ht);
    plgspa(&sx0, &sx1, &sy0, &sy1);
    viewport v = {8.0 * ht, (sx1 - sx0) - 4.0 * ht, 5.0 * ht, (sy1 - sy0) - 5.0 * ht};
    if (cbar) /* room for a colour bar with its tick labels and label */
        v.x1 -= 12.0 * (v.x1 - v.x0) / 100.0;
    if (equal) {
        double dx = rx.hi - rx.lo, dy = ry.hi - ry.lo;
        double scale = fmax(dx / (v.x1 - v.x0), dy / (v.y1 - v.y0));
        double cx = 0.5 * (v.x0 + v.x1), cy = 0.5 * (v.y0 + v.y1);
        v.x0 = cx - 0.5 * dx / scale;
        v.x1 = cx + 0.5 * dx / scale;
        v.y0 = cy - 0.5 * dy / scale;
        v.y1 = cy + 0.5 * dy / scale;
    }
    return v;
}

typedef struct tick_steps {
    double x, y;
} tick_steps;

static void tick_label(PLINT axis, PLFLT value, PLCHAR_NC_VECTOR label, PLINT length,
                       PLPointer data)
{
    const tick_steps *st = data;
    rd_plot_format_tick(value, axis == PL_X_AXIS ? st->x : st->y, label, (size_t)length);
}

/* Tick intervals on an axis drawn len mm long in a subpage span mm long:
 * 6 on a full-size axis, fewer on an axis that equal scales narrowed (an
 * orbit or polar plot taller than wide), so that the labels do not run into
 * each other. */
static int axis_ticks(double len, double span)
{
    int n = span > 0 ? (int)floor(6.0 * len / (0.85 * span) + 0.5) : 6;
    return n < 2 ? 2 : n > 6 ? 6 : n;
}

/* The tick steps of the last frame drawn: read by tick_label while plbox
 * runs, and by the contour panel redrawing the ticks over its shades. */
static tick_steps g_steps;

static void draw_frame(const rd_plot_axes *ax, range rx, range ry, viewport v)
{
    tick_steps *const st = &g_steps;
    plcol0(RD_PLOT_AXIS_COLOR);
    plsvpa(v.x0, v.x1, v.y0, v.y1);
    plwind(rx.lo, rx.hi, ry.lo, ry.hi);
    PLFLT sx0, sx1, sy0, sy1;
    plgspa(&sx0, &sx1, &sy0, &sy1);
    st->x = ax->logx ? 0.0 : rd_plot_nice_step(rx.hi - rx.lo, axis_ticks(v.x1 - v.x0, sx1 - sx0));
    st->y = ax->logy ? 0.0 : rd_plot_nice_step(ry.hi - ry.lo, axis_ticks(v.y1 - v.y0, sy1 - sy0));
    /* a light grid at the major ticks, under the curves */
    plcol0(RD_PLOT_GRID_COLOR);
    plbox(ax->logx ? "gl" : "g", st->x, 0, ax->logy ? "gl" : "g", st->y, 0);
    plcol0(RD_PLOT_AXIS_COLOR);
    /* tick labels of linear axes by tick_label: the decimals the step needs and
     * never PLplot's "(x10^k)" multiplier (the unit prefix carries the scale) */
    plslabelfunc(tick_label, st);
    plbox(ax->logx ? "bcnstl" : "bcnsto", st->x, 0, ax->logy ? "bcnstvl" : "bcnstvo", st->y, 0);
    plslabelfunc(NULL, NULL);
    pllab(ax->xlabel ? ax->xlabel : "", ax->ylabel ? ax->ylabel : "", ax->title ? ax->title : "");
}

/* ---- legend ------------------------------------------------------------ */

typedef struct legend_items {
    PLINT opt[LEGEND_MAX], tcol[LEGEND_MAX], lcol[LEGEND_MAX], lsty[LEGEND_MAX];
    PLINT scol[LEGEND_MAX], snum[LEGEND_MAX];
    PLFLT lw[LEGEND_MAX], ssc[LEGEND_MAX];
    PLCHAR_VECTOR text[LEGEND_MAX], sym[LEGEND_MAX];
    PLINT n;
} legend_items;

static void legend_collect(const rd_plot_series *s, size_t ns, const int *colors, legend_items *L)
{
    L->n = 0;
    for (size_t k = 0; k < ns && L->n < LEGEND_MAX; k++) {
        if (!s[k].label)
            continue;
        PLINT n = L->n++;
        bool pts = s[k].style == RD_PLOT_POINTS || s[k].style == RD_PLOT_LINE_POINTS;
        bool line = s[k].style != RD_PLOT_POINTS;
        L->opt[n] = (line ? PL_LEGEND_LINE : 0) | (pts ? PL_LEGEND_SYMBOL : 0);
        L->tcol[n] = RD_PLOT_AXIS_COLOR;
        L->lcol[n] = L->scol[n] = colors ? colors[k] : RD_PLOT_AXIS_COLOR;
        L->lsty[n] = s[k].style == RD_PLOT_DASHED ? 2 : 1;
        L->lw[n] = 2.0;
        L->ssc[n] = 0.5;
        L->snum[n] = 3;
        L->text[n] = s[k].label;
        L->sym[n] = RD_PLOT_SYMBOL;
    }
}

static PLINT corner_position(int c);

/* The legend's size as fractions of the viewport v. PLplot measures a
 * legend only while drawing it (its string measure is not exported), so it
 * is drawn once in the background colour on the still empty panel, before
 * the grid and the curves: white on white leaves no trace, and pllegend
 * returns the exact size of the legend drawn later with the same text. */
static void legend_measure(const legend_items *L, viewport v, double *w, double *h)
{
    PLINT white[LEGEND_MAX];
    for (PLINT k = 0; k < L->n; k++)
        white[k] = 0;
    PLFLT lw, lh;
    plsvpa(v.x0, v.x1, v.y0, v.y1);
    plwind(0.0, 1.0, 0.0, 1.0);
    plcol0(0);
    pllegend(&lw, &lh, 0, corner_position(0), 0.02, 0.02, LEGEND_PLOT_WIDTH, 0, 0, 1, 0, 0, L->n,
             L->opt, LEGEND_OFFSET, LEGEND_TEXT_SCALE, LEGEND_SPACING, 0.0, white, L->text, NULL,
             NULL, NULL, NULL, white, L->lsty, L->lw, white, L->ssc, L->snum, L->sym);
    plcol0(RD_PLOT_AXIS_COLOR);
    *w = lw;
    *h = lh;
}

static PLINT corner_position(int c)
{
    PLINT p = PL_POSITION_INSIDE | PL_POSITION_VIEWPORT;
    p |= (c == 0 || c == 2) ? PL_POSITION_RIGHT : PL_POSITION_LEFT;
    p |= (c == 0 || c == 1) ? PL_POSITION_TOP : PL_POSITION_BOTTOM;
    return p;
}

static void draw_legend(legend_items *L, int corner, double *w, double *h)
{
    PLFLT lw, lh;
    plcol0(RD_PLOT_AXIS_COLOR);
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, corner_position(corner), 0.02,
             0.02, LEGEND_PLOT_WIDTH, 0, RD_PLOT_AXIS_COLOR, 1, 0, 0, L->n, L->opt, LEGEND_OFFSET,
             LEGEND_TEXT_SCALE, LEGEND_SPACING, 0.0, L->tcol, L->text, NULL, NULL, NULL, NULL,
             L->lcol, L->lsty, L->lw, L->scol, L->ssc, L->snum, L->sym);
    *w = lw;
    *h = lh;
}

/* ---- panel ------------------------------------------------------------- */

/* The figure's range options override the data's (display units). */
static void range_override(range *r, const double *opt, bool logv)
{
    for (int k = 0; k < 2; k++) {
        double v = opt[k];
        if (!isfinite(v) || (logv && v <= 0.0))
            continue;
        if (k == 0)
            r->lo = tr(v, logv);
        else
            r->hi = tr(v, logv);
    }
    if (!(r->hi > r->lo)) /* a reversed or empty option range: back to the data */
        r->hi = r->lo + 1.0;
}

static bool any_points(const rd_plot_series *s, size_t ns)
{
    for (size_t k = 0; k < ns; k++)
        if (s[k].style == RD_PLOT_POINTS || s[k].style == RD_PLOT_LINE_POINTS)
            return true;
    return false;
}

typedef struct panel_geom {
    range rx, ry;
    viewport v;
    double px[2], py[2]; /* the frame in pixels from the top left (rd_plot_layout) */
    int corner;          /* -1 = no legend */
    double lw, lh;
} panel_geom;

/* Ranges, viewport and legend corner of a panel: the legend goes to the
 * first free corner; when none is free the y range grows to free the top. */
static void panel_layout(const rd_plot_fig *fig, const rd_plot_axes *ax, const rd_plot_series *s,
                         size_t ns, bool cbar, legend_items *L, panel_geom *g)
{
    series_ranges(ax, s, ns, &g->rx, &g->ry);
    range_finish(&g->rx, any_points(s, ns));
    range_finish(&g->ry, true);
    range_override(&g->rx, fig->opts.x_range, ax->logx);
    range_override(&g->ry, fig->opts.y_range, ax->logy);
    g->v = panel_viewport(ax->equal, cbar, g->rx, g->ry);
    g->corner = -1;
    if (!ax->legend || L->n == 0)
        return;
    legend_measure(L, g->v, &g->lw, &g->lh);
    g->corner = rd_plot_legend_corner(s, ns, ax->logx, ax->logy, g->rx.lo, g->rx.hi, g->ry.lo,
                                      g->ry.hi, g->lw, g->lh);
    if (g->corner >= 0)
        return;
    bool fixed_top = isfinite(fig->opts.y_range[1]);
    for (int it = 0; it < 3 && g->corner < 0 && !fixed_top; it++) {
        g->ry.hi = rd_plot_legend_headroom(g->ry.lo, g->ry.hi, g->lh);
        g->v = panel_viewport(ax->equal, cbar, g->rx, g->ry);
        legend_measure(L, g->v, &g->lw, &g->lh);
        g->corner = rd_plot_legend_corner(s, ns, ax->logx, ax->logy, g->rx.lo, g->rx.hi, g->ry.lo,
                                          g->ry.hi, g->lw, g->lh);
    }
    if (g->corner < 0)
        g->corner = 0; /* a user's y range: the legend where it was asked to be */
}

/* The frame of the current viewport in pixels of the page (PNG rows from the
 * top), from its normalised device coordinates. */
static void frame_pixels(const rd_plot_fig *fig, panel_geom *g)
{
    PLFLT x0, x1, y0, y1;
    plgvpd(&x0, &x1, &y0, &y1);
    double w = fig->opts.width > 0 ? fig->opts.width : 1000;
    double h = fig->opts.height > 0 ? fig->opts.height : 750;
    g->px[0] = x0 * w;
    g->px[1] = x1 * w;
    g->py[0] = (1.0 - y0) * h;
    g->py[1] = (1.0 - y1) * h;
}

static void draw_rects(const rd_plot_rect *r, size_t n)
{
    for (size_t k = 0; r && k < n; k++) {
        PLFLT x[4] = {r[k].x0, r[k].x1, r[k].x1, r[k].x0};
        PLFLT y[4] = {r[k].y0, r[k].y0b, r[k].y1b, r[k].y1};
        int c = r[k].color;
        plcol0(c >= 1 && c <= RD_PLOT_NCOLORS ? c + 1 : c);
        plfill(4, x, y);
    }
    plcol0(RD_PLOT_AXIS_COLOR);
}

static void draw_texts(const rd_plot_text *t, size_t n)
{
    plcol0(RD_PLOT_AXIS_COLOR);
    for (size_t k = 0; t && k < n; k++)
        if (t[k].text && isfinite(t[k].x) && isfinite(t[k].y))
            plptex(t[k].x, t[k].y, 1.0, 0.0, 0.5, t[k].text);
}

static void report_layout(const rd_plot_fig *fig, const rd_plot_axes *ax, const rd_plot_series *s,
                          size_t ns, const panel_geom *g, double lw, double lh,
                          const rd_plot_extra *ex, double clo, double chi)
{
    if (!fig->opts.on_panel)
        return;
    rd_plot_layout l = {.xlabel = ax->xlabel ? ax->xlabel : "",
                        .ylabel = ax->ylabel ? ax->ylabel : "",
                        .title = ax->title ? ax->title : "",
                        .xlo = g->rx.lo,
                        .xhi = g->rx.hi,
                        .ylo = g->ry.lo,
                        .yhi = g->ry.hi,
                        .logx = ax->logx,
                        .logy = ax->logy,
                        .equal = ax->equal,
                        .x_given = isfinite(fig->opts.x_range[0]) || isfinite(fig->opts.x_range[1]),
                        .y_given = isfinite(fig->opts.y_range[0]) || isfinite(fig->opts.y_range[1]),
                        .legend = g->corner >= 0,
                        .s = s,
                        .ns = ns,
                        .extra = ex,
                        .clo = clo,
                        .chi = chi,
                        .vx0 = g->v.x0,
                        .vx1 = g->v.x1,
                        .vy0 = g->v.y0,
                        .vy1 = g->v.y1,
                        .px0 = g->px[0],
                        .px1 = g->px[1],
                        .py0 = g->py[0],
                        .py1 = g->py[1]};
    if (g->corner >= 0) {
        double b[4];
        rd_plot_corner_box(g->corner, g->rx.lo, g->rx.hi, g->ry.lo, g->ry.hi, lw, lh, b);
        l.lx0 = b[0];
        l.lx1 = b[1];
        l.ly0 = b[2];
        l.ly1 = b[3];
    }
    fig->opts.on_panel(fig->opts.on_panel_ctx, &l);
}

int rd_plot_fig_panel(rd_plot_fig *fig, const rd_plot_axes *ax, const rd_plot_series *s, size_t ns)
{
    return rd_plot_fig_panel_ex(fig, ax, s, ns, NULL);
}

int rd_plot_fig_panel_ex(rd_plot_fig *fig, const rd_plot_axes *ax_in, const rd_plot_series *s,
                         size_t ns, const rd_plot_extra *ex)
{
    assert(g_fig_open && ax_in && (s || ns == 0));
    rd_plot_axes axv = *ax_in, *ax = &axv;
    ax->logx = ax->logx || fig->opts.log_x;
    ax->logy = ax->logy || fig->opts.log_y;
    range rx, ry;
    series_ranges(ax, s, ns, &rx, &ry);
    int rc = rx.n == 0 ? RD_EINVAL : RD_OK;
    fig->ncolor = 0;
    size_t nmax = 0;
    for (size_t k = 0; k < ns; k++)
        nmax = s[k].n > nmax ? s[k].n : nmax;
    double *bx = malloc((nmax + 1) * sizeof(double));
    double *by = malloc((nmax + 1) * sizeof(double));
    int *colors = malloc((ns + 1) * sizeof(int));
    legend_items *L = calloc(1, sizeof(*L));
    if (!bx || !by || !colors || !L) {
        rc = RD_ENOMEM;
        goto out;
    }
    for (size_t k = 0; k < ns; k++)
        colors[k] = series_color(fig, &s[k]);
    legend_collect(s, ns, colors, L);
    pladv(0);
    plschr(0.0, 0.9);
    panel_geom g;
    const double *const *cval = ex ? ex->cval : NULL;
    bool cbar = cval && ex->clabel;
    panel_layout(fig, ax, s, ns, cbar, L, &g);
    draw_frame(ax, g.rx, g.ry, g.v);
    frame_pixels(fig, &g);
    if (ex)
        draw_rects(ex->rects, ex->nrects);
    fig->npanels++;
    size_t dropped = 0, total = 0;
    double clo = 0, chi = 1;
    rd_plot_cscale_range(s, cval, ns, &clo, &chi);
    for (size_t k = 0; k < ns; k++) {
        rd_plot_series sk = s[k];
        bool colored = cval && cval[k];
        if (colored) /* the markers from the colour scale, over the line */
            sk.style = sk.style == RD_PLOT_LINE_POINTS ? RD_PLOT_LINE : sk.style;
        if (!colored || sk.style != RD_PLOT_POINTS)
            dropped += draw_series(ax, &sk, colors[k], bx, by);
        if (colored)
            rd_plot_cscale_marks(&s[k], cval[k], ax->logx, ax->logy, clo, chi);
        total += s[k].n;
    }
    for (size_t k = 0, row = 0; ex && ex->tags && k < ns; k++)
        if (ex->tags[k])
            rd_plot_tags_draw(&s[k], ex->tags[k], (int)row++, ax->logx, ax->logy, g.rx.lo, g.rx.hi,
                              g.ry.lo, g.ry.hi);
    if (dropped > 0 && g_noted != fig && (g_noted = fig))
        rd_sink_emit(&fig->opts.sink, RD_SEV_NOTE, NULL, 0, 0,
                     "%s: %zu points drawn as %zu (lines decimated for drawing: min/max per "
                     "bucket of a time axis, every k-th point of an orbit; the data are unchanged)",
                     fig->path, total, total - dropped);
    if (ex)
        draw_texts(ex->texts, ex->ntexts);
    double lw = 0, lh = 0;
    /* the panel's text size again: the markers and tags of plot_cscale.c end
     * at the default size, and the legend must be drawn at the size it was
     * measured at (else it outgrows the corner it was placed in) */
    plschr(0.0, 0.9);
    if (g.corner >= 0)
        draw_legend(L, g.corner, &lw, &lh);
    if (cbar)
        rd_plot_cscale_bar(clo, chi, ex->clabel);
    report_layout(fig, ax, s, ns, &g, lw, lh, ex, clo, chi);
out:
    free(bx);
    free(by);
    free(colors);
    free(L);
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

typedef struct contour_grid {
    const double *x, *y, *z;
    size_t nx, ny;
    const char *zlabel;
    const rd_plot_series *s; /* the lines over it */
    size_t ns;
    const rd_plot_extra *ex;
} contour_grid;

/* The layout of a contour panel to rd_plot_opts.on_panel: its ranges, frame,
 * the grid and the colour levels' range. */
static void report_contour(const rd_plot_fig *fig, const rd_plot_axes *ax, range rx, range ry,
                           viewport v, const range *rz, contour_grid cg)
{
    if (!fig->opts.on_panel)
        return;
    panel_geom g = {.rx = rx, .ry = ry, .v = v, .corner = -1};
    frame_pixels(fig, &g);
    rd_plot_layout l = {.xlabel = ax->xlabel ? ax->xlabel : "",
                        .ylabel = ax->ylabel ? ax->ylabel : "",
                        .title = ax->title ? ax->title : "",
                        .xlo = rx.lo,
                        .xhi = rx.hi,
                        .ylo = ry.lo,
                        .yhi = ry.hi,
                        .clo = rz->lo,
                        .chi = rz->hi,
                        .vx0 = v.x0,
                        .vx1 = v.x1,
                        .vy0 = v.y0,
                        .vy1 = v.y1,
                        .px0 = g.px[0],
                        .px1 = g.px[1],
                        .py0 = g.py[0],
                        .py1 = g.py[1],
                        .gx = cg.x,
                        .gy = cg.y,
                        .gz = cg.z,
                        .gnx = cg.nx,
                        .gny = cg.ny,
                        .zlabel = cg.zlabel ? cg.zlabel : "",
                        .s = cg.s,
                        .ns = cg.ns,
                        .extra = cg.ex};
    fig->opts.on_panel(fig->opts.on_panel_ctx, &l);
}

/* Lines over the shades (world coordinates of the map) and the texts of ex. */
static void contour_overlay(rd_plot_fig *fig, const rd_plot_axes *ax, const rd_plot_series *s,
                            size_t ns, const rd_plot_extra *ex)
{
    for (size_t k = 0; k < ns; k++) {
        double *bx = malloc((s[k].n + 1) * sizeof(double)),
               *by = malloc((s[k].n + 1) * sizeof(double));
        if (bx && by)
            draw_series(ax, &s[k], series_color(fig, &s[k]), bx, by);
        else
            fig->status = RD_ENOMEM;
        free(bx);
        free(by);
    }
    if (ex)
        draw_texts(ex->texts, ex->ntexts);
}

int rd_plot_fig_contour(rd_plot_fig *fig, const rd_plot_axes *ax, const double *x, size_t nx,
                        const double *y, size_t ny, const double *z, const char *zlabel)
{
    return rd_plot_fig_contour_ex(fig, ax, x, nx, y, ny, z, zlabel, NULL, 0, NULL);
}

int rd_plot_fig_contour_ex(rd_plot_fig *fig, const rd_plot_axes *ax, const double *x, size_t nx,
                           const double *y, size_t ny, const double *z, const char *zlabel,
                           const rd_plot_series *s, size_t ns, const rd_plot_extra *ex)
{
    enum { NLEV = 21 };
    assert(g_fig_open && ax);
    if (!x || !y || !z || nx < 2 || ny < 2) {
        range r0 = {0, 1, 0};
        pladv(0);
        draw_frame(ax, r0, r0, panel_viewport(false, false, r0, r0));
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
    pladv(0);
    plschr(0.0, 0.9);
    viewport v = panel_viewport(false, true, rx, ry);
    draw_frame(ax, rx, ry, v);
    plshades((PLFLT_MATRIX)a, (PLINT)nx, (PLINT)ny, NULL, rx.lo, rx.hi, ry.lo, ry.hi, clevel, NLEV,
             0.0, 0, 0.0, plfill, 1, pltr1, &cg);
    plcol0(RD_PLOT_AXIS_COLOR);
    /* the frame and ticks again over the shades, at the frame's steps
     * (PLplot's own steps would add labels between ours) */
    plbox("bcst", g_steps.x, 0, "bcstv", g_steps.y, 0);
    fig->ncolor = 0;
    contour_overlay(fig, ax, s, ns, ex);
    draw_colorbar(clevel, NLEV, zlabel);
    fig->npanels++;
    report_contour(fig, ax, rx, ry, v, &rz, (contour_grid){x, y, z, nx, ny, zlabel, s, ns, ex});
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
