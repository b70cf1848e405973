/* plot.h - figures for result CSVs with PLplot (netlist-schema §7, toolchain.md PLplot).
 *
 * rd_plot_result() reads a result CSV (header `name[unit]`) and draws the
 * figure(s) of its kind next to it: same base name, extension of the format.
 * The lower-level calls (rd_plot_lines, rd_plot_scatter, rd_plot_contour and
 * the rd_plot_fig_* panel API) draw arbitrary data for direct use.
 *
 * PLplot has one global stream, so one figure is open at a time and the
 * calls are not thread-safe. The device is checked with plgDevs() before
 * plinit(), because plinit() with an unknown device reads stdin and exit()s
 * the process (toolchain.md). Nothing here exits or reads stdin. Figures are
 * written under a temporary name and renamed into place (schema §1).
 */
#ifndef RD_PLOT_H
#define RD_PLOT_H

#include <stdbool.h>
#include <stddef.h>

#include "base/diag.h"

typedef enum { RD_PLOT_PNG = 0, RD_PLOT_SVG, RD_PLOT_PDF } rd_plot_format;

struct rd_plot_layout;

typedef struct rd_plot_opts {
    rd_plot_format format; /* [RD_PLOT_PNG] */
    const char *out_dir;   /* folder of the figures; NULL = the CSV's folder */
    const char *title;     /* title prefix (netlist / analysis name); NULL = CSV base name */
    /* display unit of lengths: "m", "mm", "um", or NULL / "auto" = the prefix
     * chosen from the data of each axis (rd_plot_unit_choose) [auto] */
    const char *length_unit;
    const char *speed_unit; /* display unit of speeds and frequencies: "rad/s" or "rpm" */
    int width, height;      /* page size in pixels [1000 x 750] */
    bool quiet;             /* true: no "wrote FILE" lines to the sink */
    /* Axis ranges in display units; a NaN bound (the default) = from the data. */
    double x_range[2], y_range[2];
    bool log_x, log_y; /* force logarithmic axes on every line panel */
    /* Comma-separated column names (without units) the multi-column kinds draw
     * (transient, parameter_sweep, bifurcation, unbalance signals, sweep
     * panels); NULL = every one. An unknown name is an error. */
    const char *columns;
    bool order_axis; /* spectrum, waterfall: x axis in orders of the running speed (f / w) */
    /* Errors, warnings, notes and "wrote FILE" lines; zeroed (the default):
     * told nowhere. */
    rd_sink sink;
    /* Called with the final name of every figure written (e.g. to list it in
     * summary.json); NULL = none. path is only valid during the call. */
    void (*on_file)(void *ctx, const char *path);
    void *on_file_ctx;
    /* Called after every line panel is drawn with its layout (tests check
     * legends, labels and ranges from it); NULL = none. */
    void (*on_panel)(void *ctx, const struct rd_plot_layout *layout);
    void *on_panel_ctx;
} rd_plot_opts;

typedef enum {
    RD_PLOT_LINE = 0,   /* solid line */
    RD_PLOT_DASHED,     /* dashed line (backward whirl, model curves) */
    RD_PLOT_POINTS,     /* markers only (Poincaré sections, data) */
    RD_PLOT_LINE_POINTS /* solid line with markers */
} rd_plot_style;

typedef struct rd_plot_series {
    const double *x, *y; /* n values each, in display units; non-finite points are skipped */
    size_t n;
    const char *label; /* legend text; NULL = not in the legend */
    rd_plot_style style;
    int color; /* palette index 1..9; 0 = next colour in turn */
} rd_plot_series;

typedef struct rd_plot_axes {
    const char *xlabel, *ylabel, *title; /* NULL = empty */
    bool logx, logy;                     /* logarithmic axes (values <= 0 are skipped) */
    bool equal;                          /* same scale on both axes (orbits) */
    bool legend;                         /* draw a legend of the labelled series */
} rd_plot_axes;

/* A filled quadrilateral with vertical sides of a panel (world coordinates,
 * display units), drawn under the series (a shaft section, tapered or not, a
 * disc): rd_plot_extra.rects. A rectangle has y0b = y0 and y1b = y1. */
typedef struct rd_plot_rect {
    double x0, x1, y0, y1; /* the side at x0 from y0 to y1 */
    double y0b, y1b;       /* the side at x1 from y0b to y1b */
    int color;             /* palette index 1..9, or a fill RD_PLOT_FILL_* */
    const char *what;      /* what it shows, "KIND:BLOCK" (not drawn; tests read it) */
} rd_plot_rect;

#define RD_PLOT_FILL_WHITE 13 /* the page's white (a bore) */
#define RD_PLOT_FILL_BLUE 14  /* light steel blue (shaft sections) */
#define RD_PLOT_FILL_LIGHT 15 /* light grey (discs) */

/* A text of a panel at (x, y) (world coordinates), horizontally centred on x
 * with its baseline at y: rd_plot_extra.texts (node numbers). */
typedef struct rd_plot_text {
    double x, y;
    const char *text;
} rd_plot_text;

/* What a panel may draw beside its series (rd_plot_fig_panel_ex): a colour
 * scale and text tags. Arrays are indexed by series (ns entries); a NULL
 * array or entry = none for that series. */
typedef struct rd_plot_extra {
    /* Per-point colour values (cval[k] has s[k].n entries, e.g. log
     * decrements): the markers of series k are filled from a colour scale
     * (red = lowest to blue = highest finite value) with a colour bar labelled
     * clabel right of the panel; a line style still draws its line. */
    const double *const *cval;
    const char *clabel;
    /* Per-point text written beside the markers of series k (tags[k][i];
     * NULL entries skipped), e.g. the values of critical speeds. */
    const char *const *const *tags;
    /* Filled rectangles under the series and texts over them (nrects,
     * ntexts; NULL = none), e.g. the rotor drawing's sections and node
     * numbers. They do not widen the ranges: the series must cover them. */
    const rd_plot_rect *rects;
    size_t nrects;
    const rd_plot_text *texts;
    size_t ntexts;
    /* Per series: what it shows, "KIND:BLOCK" (not drawn; tests read it); NULL = none. */
    const char *const *what;
} rd_plot_extra;

/* What a line panel drew, in the panel's world coordinates (display units;
 * log10 of the value on a logarithmic axis): rd_plot_opts.on_panel. */
typedef struct rd_plot_layout {
    const char *xlabel, *ylabel, *title; /* as drawn ("" when none) */
    double xlo, xhi, ylo, yhi;           /* the axis ranges */
    bool logx, logy, equal;
    bool x_given, y_given;     /* the range came from rd_plot_opts (a kind's band or the user) */
    bool legend;               /* a legend box was drawn: */
    double lx0, lx1, ly0, ly1; /* its extent */
    const rd_plot_series *s;   /* the series drawn (only valid during the call) */
    size_t ns;
    const rd_plot_extra *extra; /* the colour values and tags drawn (NULL = none) */
    double clo, chi;            /* the colour scale's range (extra->cval) */
    /* The viewport on the page [mm]: a world unit is (vx1 - vx0) / (xhi - xlo)
     * mm wide, so equal axes have the same mm per unit on x and y. */
    double vx0, vx1, vy0, vy1;
    /* The frame on the page in pixels (PNG; from the top left corner): px0,
     * px1 the columns of xlo, xhi; py0, py1 the rows of ylo, yhi (py0 > py1). */
    double px0, px1, py0, py1;
    /* A filled contour panel (rd_plot_fig_contour; NULL gz otherwise): the
     * grid gx[gnx], gy[gny], gz[i * gny + j] as given, the colour bar's
     * label, and its levels' range [clo, chi]; s, ns, extra are the lines and
     * texts drawn over it (rd_plot_fig_contour_ex; no legend). */
    const double *gx, *gy, *gz;
    size_t gnx, gny;
    const char *zlabel;
} rd_plot_layout;

/* rd_plot_unit_choose - the display unit of values in SI unit `unit` whose
 * largest magnitude is maxabs (SI): a prefix that puts it in [1, 1000)
 * (m -> nm, µm, mm, m; N -> N, kN, MN; Pa -> Pa, kPa, MPa, GPa; N/m, N*s/m,
 * N*m, A/m, J alike), rad -> deg, rad/s -> rpm when opts->speed_unit says so,
 * lengths in opts->length_unit when it is not "auto". Writes the unit shown
 * (static text, "" for a unitless column) to *shown; returns the factor from SI.
 * maxabs <= 0 or not finite: the unprefixed unit (mm for lengths). */
double rd_plot_unit_choose(const rd_plot_opts *opts, const char *unit, double maxabs,
                           const char **shown);

/* rd_plot_maxabs - the largest finite |v[i]| of n values (0 when none). */
double rd_plot_maxabs(const double *v, size_t n);

/* rd_plot_nice_step - a tick step of 1, 2 or 5 x 10^k giving about `ticks`
 * intervals over span (> 0); 1 for a span that is not positive and finite. */
double rd_plot_nice_step(double span, int ticks);

/* rd_plot_format_tick - value as a tick label with the decimals the step
 * needs and no exponent ("0.25", "9600", "-0"-free) into out[len]. */
void rd_plot_format_tick(double value, double step, char *out, size_t len);

/* rd_plot_legend_corner - where a legend of size w x h (fractions of the
 * panel's width and height) goes so that it covers no point and no segment of
 * the ns series, given the panel ranges (same coordinates as the series after
 * the log transform: pass logx/logy). Returns 0 top right, 1 top left,
 * 2 bottom right, 3 bottom left, or -1 when every corner is covered (then
 * rd_plot_legend_headroom gives the taller y range that frees the top). */
int rd_plot_legend_corner(const rd_plot_series *s, size_t ns, bool logx, bool logy, double xlo,
                          double xhi, double ylo, double yhi, double w, double h);

/* rd_plot_legend_headroom - the upper y bound that leaves the top h (fraction
 * of the panel height, plus a pad) above every point of [ylo, yhi]. */
double rd_plot_legend_headroom(double ylo, double yhi, double h);

/* rd_plot_layout_clear - true when the layout's legend box (if any) holds no
 * point and is crossed by no drawn segment of its series; tests call it. */
bool rd_plot_layout_clear(const rd_plot_layout *l);

/* One open figure (a page of nx x ny panels). Opaque fields: use the calls. */
typedef struct rd_plot_fig {
    char *path;  /* final file name (owned) */
    char *tmp;   /* temporary file PLplot writes (owned) */
    int npanels; /* panels drawn so far */
    int status;  /* first error seen while drawing */
    int ncolor;  /* automatic colours handed out in the current panel */
    rd_plot_opts opts;
} rd_plot_fig;

/* rd_plot_opts_default - fill opts with the defaults documented above. */
void rd_plot_opts_default(rd_plot_opts *opts);

/* rd_plot_format_parse - "png", "svg" or "pdf" (case-sensitive) into *fmt.
 * Returns RD_OK or RD_EINVAL for any other text (nothing is printed). */
int rd_plot_format_parse(const char *text, rd_plot_format *fmt);

/* rd_plot_format_ext - file extension without the dot ("png", "svg", "pdf"). */
const char *rd_plot_format_ext(rd_plot_format fmt);

/* rd_plot_device_available - true when this PLplot has the output device
 * `name` (e.g. "pngcairo"), from plgDevs(); never initialises PLplot. */
bool rd_plot_device_available(const char *name);

/* rd_plot_device_for - the PLplot device used for fmt (pngcairo; svg or
 * svgcairo; pdfcairo), or NULL when none of them is installed. */
const char *rd_plot_device_for(rd_plot_format fmt);

/* rd_plot_infer_kind - the kind of a result CSV from its column names
 * (without units), e.g. "transient" for a first column `time`. names[ncol].
 * Returns a static string, or NULL when no kind matches. */
const char *rd_plot_infer_kind(const char *const *names, size_t ncol);

/* A kind of result figure (plot_registry.c). draw is internal (plot_impl.h). */
struct rd_plot_ctx;
typedef struct rd_plot_kind {
    const char *name; /* `--kind`, `plots: [KINDS]`, rd_plot_result's kind */
    const char *doc;  /* one line: what is drawn */
    int (*draw)(struct rd_plot_ctx *c);
} rd_plot_kind;

/* rd_plot_kinds - the table of the kinds rd_plot_result draws, ended by an
 * entry with a NULL name (static; never NULL). */
const rd_plot_kind *rd_plot_kinds(void);

/* rd_plot_kind_find - the kind named name, or NULL. */
const rd_plot_kind *rd_plot_kind_find(const char *name);

/* rd_plot_kind_known - true when kind is one of the kinds rd_plot_result draws. */
bool rd_plot_kind_known(const char *kind);

/* rd_plot_result - read the result CSV csv_path and draw the figures of
 * `kind` (a name of rd_plot_kinds(); NULL = inferred from the header). opts NULL = defaults.
 * Figures are BASE.EXT, plus BASE_SUFFIX.EXT for further figures (orbits,
 * polar plots). Returns RD_OK, RD_EINVAL (bad CSV, unknown kind, bad option),
 * RD_EUNSUP (device not installed), RD_EIO or RD_ENOMEM; the reason goes to
 * opts->sink. */
int rd_plot_result(const char *csv_path, const char *kind, const rd_plot_opts *opts);

/* rd_plot_fig_open - start a figure of nx x ny panels written to path (its
 * folders are created). opts NULL = defaults (format, size). Returns RD_OK,
 * RD_EUNSUP (no device for the format), RD_EINVAL or RD_EIO. On RD_OK the
 * figure must be ended with rd_plot_fig_close or rd_plot_fig_abort. */
int rd_plot_fig_open(rd_plot_fig *fig, const char *path, const rd_plot_opts *opts, int nx, int ny);

/* rd_plot_fig_panel - draw the next panel: axes ax, ns series s. Ranges
 * come from the finite data. Returns RD_OK or RD_EINVAL (no finite point);
 * an empty panel is still drawn so that the page layout stays. */
int rd_plot_fig_panel(rd_plot_fig *fig, const rd_plot_axes *ax, const rd_plot_series *s, size_t ns);

/* rd_plot_fig_panel_ex - rd_plot_fig_panel with a colour scale and tags
 * (ex NULL = rd_plot_fig_panel). Same returns. */
int rd_plot_fig_panel_ex(rd_plot_fig *fig, const rd_plot_axes *ax, const rd_plot_series *s,
                         size_t ns, const rd_plot_extra *ex);

/* rd_plot_fig_contour - draw the next panel as a filled contour map of
 * z[i*ny + j] = f(x[i], y[j]) (x, y ascending) with a colour bar labelled
 * zlabel. Non-finite z are drawn as the lowest level. RD_OK or RD_EINVAL. */
int rd_plot_fig_contour(rd_plot_fig *fig, const rd_plot_axes *ax, const double *x, size_t nx,
                        const double *y, size_t ny, const double *z, const char *zlabel);

/* rd_plot_fig_contour_ex - rd_plot_fig_contour with ns line series s drawn
 * over the map (world coordinates, as the grid; e.g. a waterfall's order
 * lines; they do not widen the ranges: clip them to the grid) and ex's texts
 * (ex NULL = none). Same returns. */
int rd_plot_fig_contour_ex(rd_plot_fig *fig, const rd_plot_axes *ax, const double *x, size_t nx,
                           const double *y, size_t ny, const double *z, const char *zlabel,
                           const rd_plot_series *s, size_t ns, const rd_plot_extra *ex);

/* rd_plot_fig_close - end the page (plend) and rename the file into place.
 * Returns the first drawing error, else RD_OK or RD_EIO. Releases fig. */
int rd_plot_fig_close(rd_plot_fig *fig);

/* rd_plot_fig_abort - end the page and delete the temporary file. */
void rd_plot_fig_abort(rd_plot_fig *fig);

/* rd_plot_lines - one-panel figure of ns line series (see rd_plot_fig_panel). */
int rd_plot_lines(const char *path, const rd_plot_opts *opts, const rd_plot_axes *ax,
                  const rd_plot_series *s, size_t ns);

/* rd_plot_scatter - as rd_plot_lines, every series drawn as markers. */
int rd_plot_scatter(const char *path, const rd_plot_opts *opts, const rd_plot_axes *ax,
                    const rd_plot_series *s, size_t ns);

/* rd_plot_contour - one-panel figure of rd_plot_fig_contour. */
int rd_plot_contour(const char *path, const rd_plot_opts *opts, const rd_plot_axes *ax,
                    const double *x, size_t nx, const double *y, size_t ny, const double *z,
                    const char *zlabel);

#endif
