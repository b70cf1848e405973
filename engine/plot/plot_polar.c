/* plot_polar.c - the polar plot of an unbalance response (schema §7,
 * `unbalance`): the phasor A e^{-i phi} of every signal (phi = lag behind the
 * force) on equal axes, joined along speed, with the speed written at a few
 * points.
 *
 * Across a lightly damped resonance the phase turns by pi within about two
 * half-power bandwidths, so a speed grid coarser than that joins points on
 * opposite sides of the circle by a chord that is no response at all. The
 * analysis therefore writes NAME_curve.csv (the grid plus points across every
 * refined peak, an_unbalance.c) and the line is drawn through it, the grid
 * points as markers. Without that file (a CSV plotted by itself) the line is
 * broken wherever the grid turns the phase by more than MAX_TURN, and a note
 * says so.
 */
#include "plot/plot_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

#define RD_PI 3.14159265358979323846
#define MAX_SIGNALS 16         /* as the Bode panels */
#define MAX_TURN (RD_PI / 6.0) /* largest phase step joined by a line: 30 deg */
#define NTAGS 5                /* speed labels on the first signal's curve */
#define TAG_LEN 32

/* The sibling NAME_curve.csv of the plotted CSV, read into t; false when
 * there is none (or it cannot be read: then the grid alone is drawn). */
static bool read_curve(const rd_plot_ctx *c, rd_plot_table *t)
{
    size_t len = c->csv_path ? strlen(c->csv_path) : 0;
    if (len < 5 || strcmp(c->csv_path + len - 4, ".csv") != 0)
        return false;
    char *path = malloc(len + 8);
    if (!path)
        return false;
    snprintf(path, len + 8, "%.*s_curve.csv", (int)(len - 4), c->csv_path);
    FILE *fp = fopen(path, "r");
    bool ok = false;
    if (fp) {
        fclose(fp);
        rd_sink quiet = {0};
        ok = rd_plot_table_read(t, path, &quiet) == RD_OK;
    }
    free(path);
    return ok;
}

/* The curve table's numeric column named like column col of the result, or -1. */
static int curve_col(const rd_plot_table *curve, const rd_plot_table *t, int col)
{
    int k = rd_plot_col_find(curve, t->col[col].name);
    return k >= 0 && curve->col[k].v ? k : -1;
}

/* One signal's phasor points x + i y = a sc e^{-i phi} of n rows; with
 * breaks, a NaN point between rows whose lag differs by more than MAX_TURN
 * (counted in *nbreak). x, y have room for 2 n points; returns the count. */
static size_t phasor(const double *a, const double *phi, size_t n, double sc, bool breaks,
                     double *x, double *y, size_t *nbreak)
{
    size_t m = 0;
    for (size_t r = 0; r < n; r++) {
        if (breaks && r > 0 && fabs(phi[r] - phi[r - 1]) > MAX_TURN) {
            x[m] = y[m] = NAN;
            m++;
            (*nbreak)++;
        }
        x[m] = a[r] * sc * cos(phi[r]);
        y[m++] = -a[r] * sc * sin(phi[r]);
    }
    return m;
}

/* Speed labels along the first curve: its largest amplitude and the points
 * at fractions of its length, skipping a point within 8 % of the length of
 * one already labelled. tags[i] point into buf; the labelled points are
 * copied to mx, my (NTAGS slots) as black markers; returns their count. */
static size_t speed_tags(const rd_plot_ctx *c, const rd_plot_series *s, const double *speed,
                         const char **tags, char (*buf)[TAG_LEN], double *mx, double *my)
{
    static const double frac[NTAGS - 1] = {0.1, 0.3, 0.7, 0.9};
    double *arc = malloc((s->n + 1) * sizeof(double));
    if (!arc || s->n == 0) {
        free(arc);
        return 0;
    }
    size_t imax = 0, pick[NTAGS], np = 0;
    arc[0] = 0;
    for (size_t i = 0; i < s->n; i++) {
        bool ok = isfinite(s->x[i]) && i > 0 && isfinite(s->x[i - 1]);
        if (i > 0)
            arc[i] = arc[i - 1] + (ok ? hypot(s->x[i] - s->x[i - 1], s->y[i] - s->y[i - 1]) : 0);
        if (isfinite(s->x[i]) &&
            hypot(s->x[i], s->y[i]) > hypot(s->x[imax], s->y[imax]) * (1 + 1e-12))
            imax = i;
    }
    double total = arc[s->n - 1];
    pick[np++] = imax;
    for (size_t f = 0; f < NTAGS - 1 && total > 0; f++) {
        size_t best = 0;
        for (size_t i = 0; i < s->n; i++)
            if (isfinite(s->x[i]) &&
                fabs(arc[i] - frac[f] * total) < fabs(arc[best] - frac[f] * total))
                best = i;
        /* not within 8 % of the length, nor within 12 % of the largest
         * radius on the page, of a point already labelled */
        bool near = false;
        double rmax = hypot(s->x[imax], s->y[imax]);
        for (size_t q = 0; q < np; q++)
            near |= fabs(arc[pick[q]] - arc[best]) < 0.08 * total ||
                    hypot(s->x[pick[q]] - s->x[best], s->y[pick[q]] - s->y[best]) < 0.12 * rmax;
        if (!near)
            pick[np++] = best;
    }
    const char *shown;
    double ws = rd_plot_disp_scale(c->opts, "rad/s", 0.0, &shown);
    for (size_t q = 0; q < np; q++) {
        snprintf(buf[q], TAG_LEN, "%.4g %s", speed[pick[q]] * ws, shown);
        tags[pick[q]] = buf[q];
        mx[q] = s->x[pick[q]];
        my[q] = s->y[pick[q]];
    }
    free(arc);
    return np;
}

typedef struct polar_buf {
    rd_plot_series s[2 * MAX_SIGNALS + 1];
    double *mem[4 * MAX_SIGNALS + 2];
    char label[MAX_SIGNALS][RD_PLOT_NAME_MAX];
    size_t ns, nmem;
} polar_buf;

static double *pb_alloc(polar_buf *b, size_t n)
{
    double *p = malloc((n + 1) * sizeof(double));
    if (p)
        b->mem[b->nmem++] = p;
    return p;
}

/* The series of signal k: the line (through the curve table when there is
 * one, else the grid with breaks) and, with a curve, the grid's markers. */
static int add_signal(polar_buf *b, const rd_plot_table *t, const rd_plot_table *curve, int ac,
                      int pc, double sc, size_t k, size_t *nbreak)
{
    const rd_plot_table *lt = curve ? curve : t;
    int la = curve ? curve_col(curve, t, ac) : ac, lp = curve ? curve_col(curve, t, pc) : pc;
    double *x = pb_alloc(b, 2 * lt->nrow), *y = pb_alloc(b, 2 * lt->nrow);
    if (!x || !y)
        return RD_ENOMEM;
    size_t m = phasor(lt->col[la].v, lt->col[lp].v, lt->nrow, sc, !curve, x, y, nbreak);
    int color = (int)(k % 9) + 1;
    /* the legend names the signal ("disc.x"): the axes say it is the amplitude */
    const char *nm = t->col[ac].name;
    snprintf(b->label[k], RD_PLOT_NAME_MAX, "%.*s", (int)(strlen(nm) - strlen(".amplitude")), nm);
    b->s[b->ns++] =
        (rd_plot_series){x, y, m, b->label[k], curve ? RD_PLOT_LINE : RD_PLOT_LINE_POINTS, color};
    if (!curve)
        return RD_OK;
    double *gx = pb_alloc(b, 2 * t->nrow), *gy = pb_alloc(b, 2 * t->nrow);
    if (!gx || !gy)
        return RD_ENOMEM;
    size_t none = 0;
    m = phasor(t->col[ac].v, t->col[pc].v, t->nrow, sc, false, gx, gy, &none);
    b->s[b->ns++] = (rd_plot_series){gx, gy, m, NULL, RD_PLOT_POINTS, color};
    return RD_OK;
}

/* Whether the curve table has every signal's two columns and a speed. */
static bool curve_usable(const rd_plot_table *curve, const rd_plot_table *t, const int *amp,
                         const int *ph, size_t n)
{
    int sc = rd_plot_col_find(curve, "speed");
    bool ok = sc >= 0 && curve->col[sc].v && curve->nrow >= 2;
    for (size_t k = 0; ok && k < n; k++)
        ok = curve_col(curve, t, amp[k]) >= 0 && curve_col(curve, t, ph[k]) >= 0;
    return ok;
}

/* The speeds of the first line series' points (a NaN at each break). */
static double *line_speeds(const rd_plot_table *lt, bool breaks, const double *phi)
{
    int sc = rd_plot_col_find(lt, "speed");
    double *w = malloc((2 * lt->nrow + 1) * sizeof(double));
    if (!w)
        return NULL;
    size_t m = 0;
    for (size_t r = 0; r < lt->nrow; r++) {
        if (breaks && r > 0 && fabs(phi[r] - phi[r - 1]) > MAX_TURN)
            w[m++] = NAN;
        w[m++] = sc >= 0 && lt->col[sc].v ? lt->col[sc].v[r] : NAN;
    }
    return w;
}

static int draw(rd_plot_ctx *c, polar_buf *b, const char *shown, const char **tags, size_t n)
{
    char xl[RD_PLOT_LABEL_MAX], yl[RD_PLOT_LABEL_MAX], title[RD_PLOT_LABEL_MAX];
    snprintf(xl, sizeof(xl), "Re [%s]", shown);
    snprintf(yl, sizeof(yl), "Im [%s]", shown);
    rd_plot_title(c, "polar plot of the unbalance response (labels: speed)", title, sizeof(title));
    rd_plot_axes ax = {xl, yl, title, false, false, true, n > 1};
    const char *const *tag_of[2 * MAX_SIGNALS + 1] = {tags};
    rd_plot_extra ex = {.tags = tag_of};
    rd_plot_fig fig;
    int rc = rd_plot_open_fig(c, &fig, "polar", 1, 1);
    if (rc != RD_OK)
        return rc;
    rc = rd_plot_fig_panel_ex(&fig, &ax, b->s, b->ns, &ex);
    rc = rc == RD_EINVAL ? RD_OK : rc;
    if (rc != RD_OK) {
        rd_plot_fig_abort(&fig);
        return rc;
    }
    return rd_plot_close_fig(c, &fig);
}

bool rd_plot_unbalance_curve(const rd_plot_ctx *c, const int *amp, const int *ph, size_t n,
                             rd_plot_table *curve, int *camp, int *cph)
{
    if (!read_curve(c, curve))
        return false;
    if (!curve_usable(curve, c->t, amp, ph, n)) {
        rd_plot_table_free(curve);
        return false;
    }
    for (size_t k = 0; k < n; k++) {
        camp[k] = curve_col(curve, c->t, amp[k]);
        cph[k] = curve_col(curve, c->t, ph[k]);
    }
    return true;
}

int rd_plot_unbalance_polar(rd_plot_ctx *c, const int *amp, const int *ph, size_t n)
{
    rd_plot_table curve;
    int camp[MAX_SIGNALS], cph[MAX_SIGNALS];
    bool have =
        rd_plot_unbalance_curve(c, amp, ph, n < MAX_SIGNALS ? n : MAX_SIGNALS, &curve, camp, cph);
    /* one unit for the grid and the curve (whose refined peak is the larger) */
    double m = 0;
    for (size_t k = 0; k < n; k++) {
        m = fmax(m, rd_plot_col_maxabs(c->t, amp[k]));
        if (have)
            m = fmax(m, rd_plot_col_maxabs(&curve, curve_col(&curve, c->t, amp[k])));
    }
    const char *shown;
    double sc = rd_plot_disp_scale(c->opts, c->t->col[amp[0]].unit, m, &shown);
    polar_buf *b = calloc(1, sizeof(*b));
    size_t nbreak = 0;
    int rc = b ? RD_OK : RD_ENOMEM;
    for (size_t k = 0; rc == RD_OK && k < n && k < MAX_SIGNALS; k++)
        rc = add_signal(b, c->t, have ? &curve : NULL, amp[k], ph[k], sc, k, &nbreak);
    const rd_plot_table *lt = have ? &curve : c->t;
    const char **tags = rc == RD_OK ? calloc(b->s[0].n + 1, sizeof(char *)) : NULL;
    double *w =
        tags ? line_speeds(lt, !have, lt->col[have ? curve_col(&curve, c->t, ph[0]) : ph[0]].v)
             : NULL;
    char buf[NTAGS][TAG_LEN];
    double mx[NTAGS], my[NTAGS];
    if (rc == RD_OK && w) {
        size_t nt = speed_tags(c, &b->s[0], w, tags, buf, mx, my);
        b->s[b->ns++] = (rd_plot_series){mx, my, nt, NULL, RD_PLOT_POINTS, 9};
    }
    if (rc == RD_OK && nbreak > 0)
        rd_plot_table_msg(c->t, RD_SEV_NOTE,
                          "polar plot: the speed grid turns the phase by more than 30 deg at %zu "
                          "step(s); the line is broken there (no chord across the resonance). "
                          "The analysis's NAME_curve.csv next to the CSV gives the refined curve",
                          nbreak);
    if (rc == RD_OK)
        rc = draw(c, b, shown, tags, n);
    free(w);
    free(tags);
    for (size_t k = 0; b && k < b->nmem; k++)
        free(b->mem[k]);
    free(b);
    if (have)
        rd_plot_table_free(&curve);
    return rc;
}
